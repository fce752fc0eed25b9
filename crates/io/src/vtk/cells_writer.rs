//! Writing a mesh of tetrahedra or hexahedra with several point-data arrays (a scalar value
//! and, say, its gradient as a 3-component vector) as a VTK XML unstructured grid, in the
//! layout of [`write_vtu`](super::write_vtu): raw appended little-endian `Float64` arrays,
//! `Int64` connectivity and offsets, `UInt64` block headers, bit-exact round trips.

use std::io::Write;
use std::path::Path;

use tetcloud_geom::DVec3;

use super::xml::escape_attr;
use super::{io_error, WriteError};
use crate::atomic_write;

/// The cells of a [`write_vtu_cells`] grid, all of one type.
#[derive(Clone, Copy, Debug)]
pub enum VtuCells<'a> {
    /// `VTK_TETRA` (10), positively oriented.
    Tetrahedra(&'a [[u32; 4]]),
    /// `VTK_HEXAHEDRON` (12) in VTK's point order (bottom quad counter-clockwise seen from
    /// above, point `i + 4` above point `i`).
    Hexahedra(&'a [[u32; 8]]),
}

impl VtuCells<'_> {
    fn len(&self) -> usize {
        match self {
            Self::Tetrahedra(c) => c.len(),
            Self::Hexahedra(c) => c.len(),
        }
    }

    fn points_per_cell(&self) -> usize {
        match self {
            Self::Tetrahedra(_) => 4,
            Self::Hexahedra(_) => 8,
        }
    }

    fn vtk_type(&self) -> u8 {
        match self {
            Self::Tetrahedra(_) => 10,
            Self::Hexahedra(_) => 12,
        }
    }

    fn ids(&self, cell: usize) -> &[u32] {
        match self {
            Self::Tetrahedra(c) => &c[cell],
            Self::Hexahedra(c) => &c[cell],
        }
    }
}

/// One point-data array: `components` numbers per point, point after point.
#[derive(Clone, Copy, Debug)]
pub struct PointArray<'a> {
    /// The array's name.
    pub name: &'a str,
    /// Numbers per point (1 for a scalar, 3 for a vector).
    pub components: usize,
    /// `components × points` numbers.
    pub data: &'a [f64],
}

/// Writes `points`, `cells` and the point-data `arrays` as a `.vtu` file. The first array of
/// one component is marked as the active scalars, the first of three as the active vectors.
///
/// # Errors
///
/// [`WriteError`] when the input is inconsistent (an array of the wrong length, a cell
/// naming a missing point, a non-finite number; checked before any file is created) or
/// writing fails; no file is left at `path` then.
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use tetcloud_geom::DVec3;
/// use tetcloud_io::vtk::{write_vtu_cells, PointArray, VtuCells};
/// use tetcloud_io::{load_any, Dataset, LoadOptions};
/// let points: Vec<DVec3> = (0..8)
///     .map(|n| DVec3::new((n & 1) as f64, ((n >> 1) & 1) as f64, (n >> 2) as f64))
///     .collect();
/// let values: Vec<f64> = points.iter().map(|p| p.x + 2.0 * p.z).collect();
/// let gradient: Vec<f64> = points.iter().flat_map(|_| [1.0, 0.0, 2.0]).collect();
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("box.vtu");
/// write_vtu_cells(&path, &points, VtuCells::Hexahedra(&[[0, 1, 3, 2, 4, 5, 7, 6]]), &[
///     PointArray { name: "f", components: 1, data: &values },
///     PointArray { name: "gradient", components: 3, data: &gradient },
/// ])?;
/// let Dataset::Mesh(mesh) = load_any(&path, &LoadOptions::default())? else { panic!() };
/// assert_eq!(mesh.points, points);
/// assert_eq!(mesh.values, values);
/// assert_eq!(mesh.cell(0), &[0, 1, 3, 2, 4, 5, 7, 6]);
/// # Ok(()) }
/// ```
pub fn write_vtu_cells(
    path: &Path,
    points: &[DVec3],
    cells: VtuCells<'_>,
    arrays: &[PointArray<'_>],
) -> Result<(), WriteError> {
    validate(path, points, cells, arrays)?;
    let n = points.len() as u64;
    let m = cells.len() as u64;
    let k = cells.points_per_cell() as u64;
    // Appended blocks: each array, the points, connectivity, offsets, types; each block is a
    // UInt64 byte count followed by the data.
    let mut sizes: Vec<u64> = arrays.iter().map(|a| 8 * n * a.components as u64).collect();
    sizes.extend([24 * n, 8 * k * m, 8 * m, m]);
    let mut offsets = vec![0u64; sizes.len()];
    for b in 1..sizes.len() {
        offsets[b] = offsets[b - 1] + 8 + sizes[b - 1];
    }
    let names: Vec<String> = arrays.iter().map(|a| escape_attr(a.name)).collect();
    let active = |c: usize| {
        arrays
            .iter()
            .position(|a| a.components == c)
            .map(|i| names[i].clone())
    };
    let mut attrs = String::new();
    if let Some(s) = active(1) {
        attrs.push_str(&format!(" Scalars=\"{s}\""));
    }
    if let Some(v) = active(3) {
        attrs.push_str(&format!(" Vectors=\"{v}\""));
    }
    let na = arrays.len();
    atomic_write(path, |w: &mut dyn Write| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
             header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <UnstructuredGrid>")?;
        writeln!(
            w,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{m}\">"
        )?;
        writeln!(w, "      <PointData{attrs}>")?;
        for (a, array) in arrays.iter().enumerate() {
            writeln!(
                w,
                "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" \
                 format=\"appended\" offset=\"{}\"/>",
                names[a], array.components, offsets[a]
            )?;
        }
        writeln!(w, "      </PointData>")?;
        writeln!(w, "      <Points>")?;
        writeln!(
            w,
            "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" \
             format=\"appended\" offset=\"{}\"/>",
            offsets[na]
        )?;
        writeln!(w, "      </Points>")?;
        writeln!(w, "      <Cells>")?;
        for (b, (ty, array)) in [
            ("Int64", "connectivity"),
            ("Int64", "offsets"),
            ("UInt8", "types"),
        ]
        .into_iter()
        .enumerate()
        {
            writeln!(
                w,
                "        <DataArray type=\"{ty}\" Name=\"{array}\" format=\"appended\" \
                 offset=\"{}\"/>",
                offsets[na + 1 + b]
            )?;
        }
        writeln!(w, "      </Cells>")?;
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </UnstructuredGrid>")?;
        writeln!(w, "  <AppendedData encoding=\"raw\">")?;
        w.write_all(b"   _")?;
        let mut buf: Vec<u8> = Vec::with_capacity(1 << 16);
        let flush = |w: &mut dyn Write, buf: &mut Vec<u8>, force: bool| {
            if force || buf.len() >= 1 << 16 {
                w.write_all(buf)?;
                buf.clear();
            }
            Ok::<(), std::io::Error>(())
        };
        for (a, array) in arrays.iter().enumerate() {
            buf.extend_from_slice(&sizes[a].to_le_bytes());
            for v in array.data {
                buf.extend_from_slice(&v.to_le_bytes());
                flush(w, &mut buf, false)?;
            }
        }
        buf.extend_from_slice(&sizes[na].to_le_bytes());
        for p in points {
            for c in [p.x, p.y, p.z] {
                buf.extend_from_slice(&c.to_le_bytes());
            }
            flush(w, &mut buf, false)?;
        }
        buf.extend_from_slice(&sizes[na + 1].to_le_bytes());
        for c in 0..cells.len() {
            for &v in cells.ids(c) {
                buf.extend_from_slice(&i64::from(v).to_le_bytes());
            }
            flush(w, &mut buf, false)?;
        }
        buf.extend_from_slice(&sizes[na + 2].to_le_bytes());
        for c in 1..=m {
            buf.extend_from_slice(&(k * c).to_le_bytes());
            flush(w, &mut buf, false)?;
        }
        buf.extend_from_slice(&sizes[na + 3].to_le_bytes());
        for _ in 0..m {
            buf.push(cells.vtk_type());
            flush(w, &mut buf, false)?;
        }
        flush(w, &mut buf, true)?;
        writeln!(w)?;
        writeln!(w, "  </AppendedData>")?;
        writeln!(w, "</VTKFile>")?;
        Ok(())
    })
    .map_err(io_error(path))
}

fn validate(
    path: &Path,
    points: &[DVec3],
    cells: VtuCells<'_>,
    arrays: &[PointArray<'_>],
) -> Result<(), WriteError> {
    let n = points.len();
    for a in arrays {
        if a.components == 0 || a.data.len() != n * a.components {
            return Err(WriteError::ArrayLength {
                path: path.to_owned(),
                name: a.name.to_owned(),
                expected: n * a.components.max(1),
                got: a.data.len(),
            });
        }
        if let Some(index) = a.data.iter().position(|v| !v.is_finite()) {
            return Err(WriteError::NonFinite {
                path: path.to_owned(),
                what: "value",
                index: index / a.components,
                text: a.data[index].to_string(),
            });
        }
    }
    if let Some(index) = points.iter().position(|p| !p.is_finite()) {
        let p = points[index];
        return Err(WriteError::NonFinite {
            path: path.to_owned(),
            what: "point",
            index,
            text: format!("{} {} {}", p.x, p.y, p.z),
        });
    }
    for cell in 0..cells.len() {
        if let Some(&vertex) = cells.ids(cell).iter().find(|&&v| v as usize >= n) {
            return Err(WriteError::BadCellVertex {
                path: path.to_owned(),
                cell,
                vertex,
                points: n,
            });
        }
    }
    Ok(())
}
