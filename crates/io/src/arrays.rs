//! Choosing the value array by name, converting cell data to point data, and the checks every
//! reader makes on what it returns (finite coordinates and values, indices in range, lattice
//! spacings made positive).

use tetcloud_geom::DVec3;

use crate::dataset::{CellType, SampleType, ValueLocation};
use crate::error::{Ctx, Location, Problem, ReadError};

/// Point or cell data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Centering {
    Point,
    Cell,
}

/// A decoded 1-component array.
#[derive(Clone, Debug)]
pub(crate) struct Picked {
    pub name: String,
    pub sample_type: SampleType,
    pub values: Vec<f64>,
    pub centering: Centering,
    /// Where the array starts, for messages about its values.
    pub at: Location,
}

/// Decides, array by array as a reader meets them, which one becomes the value, so that only
/// candidates are decoded. With a name, the point array of that name wins over a cell array
/// of that name; without one, the first 1-component point array, else the first 1-component
/// cell array.
pub(crate) struct Selector<'a> {
    wanted: Option<&'a str>,
    /// Every array met: name, components, centering.
    seen: Vec<(String, usize, Centering)>,
    point: Option<Picked>,
    cell: Option<Picked>,
}

impl<'a> Selector<'a> {
    pub fn new(wanted: Option<&'a str>) -> Self {
        Self {
            wanted,
            seen: Vec::new(),
            point: None,
            cell: None,
        }
    }

    /// Records an array; `true` when the reader should decode it and [`offer`](Self::offer)
    /// it.
    pub fn wants(&mut self, name: &str, components: usize, centering: Centering) -> bool {
        self.seen.push((name.to_owned(), components, centering));
        if components != 1 {
            return false;
        }
        let free = match centering {
            Centering::Point => self.point.is_none(),
            Centering::Cell => self.cell.is_none(),
        };
        match self.wanted {
            Some(w) => free && name == w,
            None => {
                free && (centering == Centering::Point
                    || !self
                        .seen
                        .iter()
                        .any(|s| s.1 == 1 && s.2 == Centering::Point))
            }
        }
    }

    pub fn offer(&mut self, picked: Picked) {
        match picked.centering {
            Centering::Point => self.point = Some(picked),
            Centering::Cell => self.cell = Some(picked),
        }
    }

    /// The chosen array, or why there is none.
    pub fn finish(self, ctx: &Ctx<'_>) -> Result<Picked, ReadError> {
        if let Some(p) = self.point.or(self.cell) {
            return Ok(p);
        }
        let at = Location::File;
        if let Some(w) = self.wanted {
            if let Some((name, components, _)) = self.seen.iter().find(|s| s.0 == w) {
                return Err(ctx.err(
                    at,
                    Problem::NotScalar {
                        name: name.clone(),
                        components: *components,
                    },
                ));
            }
            let mut available: Vec<String> = Vec::new();
            for centering in [Centering::Point, Centering::Cell] {
                for (name, _, c) in &self.seen {
                    if *c == centering && !available.contains(name) {
                        available.push(name.clone());
                    }
                }
            }
            return Err(ctx.err(
                at,
                Problem::MissingArray {
                    wanted: w.to_owned(),
                    available,
                },
            ));
        }
        Err(ctx.err(at, Problem::NoScalarData))
    }
}

/// Checks the chosen values (finite, as many as expected) and turns cell data into point data
/// with `cells_of` (which lists each cell's points); returns the values and where they were.
pub(crate) fn point_values<I, C>(
    ctx: &Ctx<'_>,
    picked: Picked,
    num_points: usize,
    num_cells: usize,
    cells: C,
) -> Result<(Vec<f64>, ValueLocation), ReadError>
where
    C: FnOnce() -> I,
    I: Iterator<Item = Vec<usize>>,
{
    let expected = match picked.centering {
        Centering::Point => num_points,
        Centering::Cell => num_cells,
    };
    if picked.values.len() != expected {
        return Err(ctx.err(
            picked.at,
            Problem::CountMismatch {
                what: format!(
                    "the number of values in the array {:?} ({} data)",
                    picked.name,
                    match picked.centering {
                        Centering::Point => "point",
                        Centering::Cell => "cell",
                    }
                ),
                expected: expected as u64,
                found: picked.values.len() as u64,
            },
        ));
    }
    if let Some(index) = first_non_finite(picked.sample_type, &picked.values) {
        return Err(ctx.err(
            picked.at,
            Problem::NonFinite {
                what: "value",
                index,
                text: picked.values[index].to_string(),
            },
        ));
    }
    match picked.centering {
        Centering::Point => Ok((picked.values, ValueLocation::Points)),
        Centering::Cell => {
            let mut sum = vec![0.0; num_points];
            let mut count = vec![0u32; num_points];
            for (cell, points) in cells().enumerate() {
                for p in points {
                    sum[p] += picked.values[cell];
                    count[p] += 1;
                }
            }
            if let Some(point) = count.iter().position(|&c| c == 0) {
                return Err(ctx.err(
                    Location::File,
                    Problem::IsolatedPoint {
                        name: picked.name,
                        point,
                    },
                ));
            }
            for (s, &c) in sum.iter_mut().zip(&count) {
                *s /= f64::from(c);
            }
            Ok((sum, ValueLocation::CellsAveraged))
        }
    }
}

/// The index of the first NaN or infinity: none for integer samples; for floats, a branchless
/// pass (it vectorizes) before looking for the position.
pub(crate) fn first_non_finite(ty: SampleType, values: &[f64]) -> Option<usize> {
    if ty.is_integer() || values.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return None;
    }
    values.iter().position(|v| !v.is_finite())
}

/// The cells of a structured grid of `dims` points as point lists, VTK's way: along an axis
/// with one point, the cells are flat (one layer), so a `n × m × 1` grid has
/// `(n − 1)(m − 1)` cells.
pub(crate) fn structured_cells(dims: [usize; 3]) -> impl Iterator<Item = Vec<usize>> {
    let cells = dims.map(|n| n.saturating_sub(1).max(1));
    let span = move |axis: usize, c: usize| c..(c + 2).min(dims[axis]);
    (0..cells[2]).flat_map(move |k| {
        (0..cells[1]).flat_map(move |j| {
            (0..cells[0]).map(move |i| {
                let mut pts = Vec::with_capacity(8);
                for kk in span(2, k) {
                    for jj in span(1, j) {
                        for ii in span(0, i) {
                            pts.push(ii + dims[0] * (jj + dims[1] * kk));
                        }
                    }
                }
                pts
            })
        })
    })
}

/// The number of cells of a structured grid as VTK counts them (see [`structured_cells`]).
pub(crate) fn structured_cell_count(dims: [usize; 3]) -> usize {
    dims.iter().map(|&n| n.saturating_sub(1).max(1)).product()
}

/// Grid dimensions from the file: each at least 1, the product fitting in memory.
pub(crate) fn check_dims(
    ctx: &Ctx<'_>,
    at: Location,
    dims: [u64; 3],
    what: &'static str,
) -> Result<[usize; 3], ReadError> {
    if dims.contains(&0) {
        return Err(ctx.err(
            at,
            Problem::EmptyGrid {
                dims: dims.to_vec(),
                what,
            },
        ));
    }
    let total = dims.iter().try_fold(1u64, |acc, &d| acc.checked_mul(d));
    match total {
        Some(t) if t <= u64::from(u32::MAX) => Ok(dims.map(|d| d as usize)),
        _ => Err(ctx.unsupported(
            at,
            format!(
                "a grid of {} × {} × {} points ({what})",
                dims[0], dims[1], dims[2]
            ),
            "tetcloud reads grids of at most 2³² points",
        )),
    }
}

/// Points from the file: all finite.
pub(crate) fn check_points(ctx: &Ctx<'_>, at: Location, points: &[DVec3]) -> Result<(), ReadError> {
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        let p = points[index];
        return Err(ctx.err(
            at,
            Problem::NonFinite {
                what: "point",
                index,
                text: format!("{} {} {}", p.x, p.y, p.z),
            },
        ));
    }
    Ok(())
}

/// Cells from VTK's flat arrays: a supported type for each, the right number of points, every
/// index in range. `offsets` has one entry per cell plus a leading 0.
pub(crate) fn check_cells(
    ctx: &Ctx<'_>,
    at: Location,
    num_points: usize,
    connectivity: &[i64],
    offsets: &[usize],
    types: &[i64],
) -> Result<(Vec<u32>, Vec<CellType>), ReadError> {
    let mut cell_types = Vec::with_capacity(types.len());
    for (cell, &t) in types.iter().enumerate() {
        let ty = CellType::from_vtk(t)
            .ok_or_else(|| ctx.err(at, Problem::UnsupportedCellType { cell, cell_type: t }))?;
        let found = offsets[cell + 1] - offsets[cell];
        if found != ty.num_points() {
            return Err(ctx.err(
                at,
                Problem::CellSize {
                    cell,
                    cell_type: ty.name(),
                    expected: ty.num_points(),
                    found,
                },
            ));
        }
        cell_types.push(ty);
    }
    let mut conn = Vec::with_capacity(connectivity.len());
    let mut cell = 0;
    for (k, &index) in connectivity.iter().enumerate() {
        while offsets[cell + 1] <= k {
            cell += 1;
        }
        match usize::try_from(index) {
            Ok(i) if i < num_points => conn.push(i as u32),
            _ => {
                return Err(ctx.err(
                    at,
                    Problem::PointIndexOutOfRange {
                        cell,
                        index,
                        points: num_points,
                    },
                ))
            }
        }
    }
    Ok((conn, cell_types))
}

/// Makes every spacing positive by flipping the axes with a negative one (the origin moves to
/// the far end, the values are reversed along the axis). Zero or non-finite spacings and
/// non-finite origins are errors.
pub(crate) fn normalize_lattice(
    ctx: &Ctx<'_>,
    at: Location,
    dims: [usize; 3],
    origin: DVec3,
    spacing: DVec3,
    values: &mut [f64],
) -> Result<(DVec3, DVec3, [bool; 3]), ReadError> {
    const AXES: [&str; 3] = ["x", "y", "z"];
    if !origin.is_finite() {
        return Err(ctx.err(
            at,
            Problem::NonFinite {
                what: "origin",
                index: 0,
                text: format!("{} {} {}", origin.x, origin.y, origin.z),
            },
        ));
    }
    let mut origin = origin.to_array();
    let mut spacing = spacing.to_array();
    let mut flipped = [false; 3];
    for axis in 0..3 {
        let s = spacing[axis];
        if !s.is_finite() || s == 0.0 {
            return Err(ctx.err(
                at,
                Problem::BadSpacing {
                    axis: AXES[axis],
                    value: s,
                },
            ));
        }
        if s < 0.0 {
            origin[axis] += s * (dims[axis] - 1) as f64;
            spacing[axis] = -s;
            flipped[axis] = true;
            flip_axis(dims, axis, values);
        }
    }
    Ok((DVec3::from(origin), DVec3::from(spacing), flipped))
}

/// Reverses the x-fastest `values` along `axis`.
fn flip_axis(dims: [usize; 3], axis: usize, values: &mut [f64]) {
    let stride = match axis {
        0 => 1,
        1 => dims[0],
        _ => dims[0] * dims[1],
    };
    let n = dims[axis];
    for base in 0..values.len() {
        let c = (base / stride) % n;
        if c < n / 2 {
            let other = base + (n - 1 - 2 * c) * stride;
            values.swap(base, other);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Format;
    use std::path::Path;

    #[test]
    fn structured_cells_match_vtk_counts() {
        assert_eq!(structured_cells([3, 2, 2]).count(), 2);
        assert_eq!(structured_cell_count([3, 2, 2]), 2);
        assert_eq!(structured_cells([3, 3, 1]).count(), 4);
        let first: Vec<usize> = structured_cells([3, 2, 2]).next().unwrap_or_default();
        assert_eq!(first, [0, 1, 3, 4, 6, 7, 9, 10]);
        let flat: Vec<usize> = structured_cells([3, 3, 1]).next().unwrap_or_default();
        assert_eq!(flat, [0, 1, 3, 4]);
    }

    #[test]
    fn flipping_keeps_each_point_with_its_value() {
        let ctx = Ctx::new(Path::new("t"), Format::Nrrd);
        let dims = [2, 3, 2];
        let origin = DVec3::new(1.0, 10.0, 0.0);
        let spacing = DVec3::new(1.0, -2.0, -0.5);
        let field = |p: DVec3| p.x + 100.0 * p.y + 10000.0 * p.z;
        let mut values = Vec::new();
        for k in 0..2 {
            for j in 0..3 {
                for i in 0..2 {
                    let p = origin + DVec3::new(i as f64, j as f64, k as f64) * spacing;
                    values.push(field(p));
                }
            }
        }
        let (o, s, flipped) =
            normalize_lattice(&ctx, Location::File, dims, origin, spacing, &mut values)
                .expect("valid");
        assert_eq!(flipped, [false, true, true]);
        assert_eq!(o, DVec3::new(1.0, 6.0, -0.5));
        assert_eq!(s, DVec3::new(1.0, 2.0, 0.5));
        for k in 0..2 {
            for j in 0..3 {
                for i in 0..2 {
                    let p = o + DVec3::new(i as f64, j as f64, k as f64) * s;
                    assert_eq!(values[i + 2 * (j + 3 * k)], field(p));
                }
            }
        }
        let e = normalize_lattice(
            &ctx,
            Location::File,
            dims,
            origin,
            DVec3::new(1.0, 0.0, 1.0),
            &mut values,
        )
        .expect_err("zero spacing");
        assert!(e.to_string().contains("spacing along y is 0"), "{e}");
    }
}
