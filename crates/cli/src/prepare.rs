//! From an input file to what the renderer needs: read it ([`crate::dataset`]: any format,
//! detected by content), decide the shown shape of a point cloud ([`crate::shape`]), make the
//! cells in world coordinates, and take the values — the file's, or the DTFE density
//! ([`crate::dtfe`]) when a point file has no value column or `--value dtfe` asks for it.
//!
//! Lattices and mesh files are drawn in their own coordinates: `--geo` and `--scale` apply to
//! point clouds (CSV), and are refused for other inputs rather than silently ignored.

use std::path::Path;
use std::time::Instant;

use tetcloud_geom::DVec3;
use tetcloud_io::{Dataset, PointCloud, ValueColumn};

use crate::dataset::{self, Cells, Input};
use crate::input::InputArgs;
use crate::shape::{self, Shape, ShapeArgs};

/// The `--value` that asks for the DTFE density.
pub const DTFE_VALUE: &str = "dtfe";

/// The legend title of DTFE densities.
pub const DTFE_TITLE: &str = "DTFE density";

/// A file as read, shaped, before its cells are made (the planar path starts here).
pub struct Read {
    /// The file's content; a point cloud's points are in world coordinates.
    pub input: Input,
    /// How data became world coordinates (identity for lattices and meshes).
    pub shape: Shape,
    /// x, y, z names (columns, or `x`, `y`, `z`).
    pub names: [String; 3],
    /// The data's bounding box in data coordinates (longitudes unwrapped).
    pub data_lo: DVec3,
    /// Upper corner.
    pub data_hi: DVec3,
    /// Whether `--value dtfe` asked for densities.
    pub dtfe_asked: bool,
    /// Seconds spent reading.
    pub load_s: f64,
}

/// Cells ready to render, with what the annotations and the report need.
pub struct Prepared {
    /// The cells and their values (data units; DTFE densities when [`Prepared::dtfe`]).
    pub data: dataset::Prepared,
    /// Whether the values are DTFE densities.
    pub dtfe: bool,
    /// x, y, z names.
    pub names: [String; 3],
    /// How data became world coordinates.
    pub shape: Shape,
    /// The data's bounding box in data coordinates (longitudes unwrapped).
    pub data_lo: DVec3,
    /// Upper corner.
    pub data_hi: DVec3,
    /// The world bounding box.
    pub world_lo: DVec3,
    /// Upper corner.
    pub world_hi: DVec3,
    /// Rows merged as duplicates by the loader.
    pub merged_duplicates: usize,
    /// Points (vertices) after merging.
    pub num_points: usize,
    /// Seconds spent loading.
    pub load_s: f64,
    /// Seconds spent making the cells (tetrahedralizing, splitting).
    pub tet_s: f64,
}

impl Prepared {
    /// Values per vertex.
    #[must_use]
    pub fn values(&self) -> &[f64] {
        &self.data.values
    }

    /// The value's name (the column's, the array's, or [`DTFE_TITLE`]).
    #[must_use]
    pub fn value_name(&self) -> &str {
        &self.data.value_name
    }
}

/// Whether `--value` asks for DTFE densities.
#[must_use]
pub fn wants_dtfe(input: &InputArgs) -> bool {
    input
        .value
        .as_deref()
        .is_some_and(|v| v.eq_ignore_ascii_case(DTFE_VALUE))
}

fn bounds(points: impl Iterator<Item = DVec3>) -> (DVec3, DVec3) {
    points.fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(p), hi.max(p)),
    )
}

fn identity_shape() -> Shape {
    Shape {
        factors: DVec3::ONE,
        geo: None,
        report: Vec::new(),
        rescaled: false,
    }
}

/// Reads and shapes the input (module doc), printing what was decided.
///
/// # Errors
/// Reading and `--geo` errors, with the file named; `--geo`/`--scale` on a lattice or mesh.
pub fn read(input: &InputArgs, shape_args: &ShapeArgs) -> anyhow::Result<Read> {
    let t = Instant::now();
    let dtfe_asked = wants_dtfe(input);
    let column = if dtfe_asked {
        ValueColumn::Ignored
    } else {
        ValueColumn::Optional
    };
    let mut decided: Option<(Shape, [String; 3], DVec3, DVec3)> = None;
    let read = dataset::read_with(input, column, &mut |cloud: &mut PointCloud| {
        let names = shape::axis_names(&cloud.coordinate_names, [&input.x, &input.y, &input.z]);
        let shape = shape::decide_for(&input.path, &cloud.points, &names, shape_args)?;
        for line in &shape.report {
            eprintln!("{line}");
        }
        let (lo, hi) = bounds(cloud.points.iter().map(|&p| shape.data_coords(p)));
        shape::apply(&mut cloud.points, &shape);
        decided = Some((shape, names, lo, hi));
        Ok(())
    })?;
    let load_s = t.elapsed().as_secs_f64();
    let (shape, names, data_lo, data_hi) = match decided {
        Some(d) => d,
        None => {
            if shape_args.geo || shape_args.scale.is_some() || shape_args.z_scale.is_some() {
                anyhow::bail!(
                    "--geo, --scale and --z-scale reshape point clouds (CSV); {} is a {} whose \
                     cells are drawn in its own coordinates",
                    input.path.display(),
                    read.format
                );
            }
            if dtfe_asked {
                anyhow::bail!(
                    "--value dtfe estimates a density from scattered points (CSV); {} is a {}",
                    input.path.display(),
                    read.format
                );
            }
            (
                identity_shape(),
                ["x".into(), "y".into(), "z".into()],
                // Filled in from the cells' points by `finish`.
                DVec3::NAN,
                DVec3::NAN,
            )
        }
    };
    Ok(Read {
        input: read,
        shape,
        names,
        data_lo,
        data_hi,
        dtfe_asked,
        load_s,
    })
}

/// Makes the cells of what [`read`] returned and takes their values (module doc).
///
/// # Errors
/// Tetrahedralization and cell errors, with the file named.
pub fn finish(read: Read, path: &Path) -> anyhow::Result<Prepared> {
    let Read {
        input,
        shape,
        names,
        data_lo,
        data_hi,
        dtfe_asked,
        load_s,
    } = read;
    let merged_duplicates = match &input.data {
        Dataset::Points(c) => c.merged_duplicates,
        _ => 0,
    };
    let mut data = dataset::prepare(input, path, true)?;
    let tet_s = data.mesh_time.as_secs_f64();
    let dtfe =
        matches!(data.cells, Cells::Delaunay(_)) && (dtfe_asked || data.value_name.is_empty());
    if dtfe {
        if let Cells::Delaunay(mesh) = &data.cells {
            // Densities per unit of the data's own volume: undo the view's rescaling (not the
            // km of --geo, whose unit is the one meant).
            let base = shape.geo.map_or(DVec3::ONE, |g| {
                let [kx, ky] = g.km_per_degree();
                DVec3::new(kx, ky, 1.0)
            });
            let k = (shape.factors / base).abs();
            let per_data_volume = k.x * k.y * k.z;
            data.values = crate::dtfe::density(mesh)
                .into_iter()
                .map(|r| r * per_data_volume)
                .collect();
        }
        eprintln!(
            "values: {DTFE_TITLE} (Schaap & van de Weygaert 2000: 4 / volume of each point's star, points per unit volume{}){}",
            if shape.geo.is_some() { " of km² × z unit" } else { "" },
            if merged_duplicates > 0 {
                format!("; the {merged_duplicates} merged duplicate rows count once")
            } else {
                String::new()
            }
        );
        data.value_name = DTFE_TITLE.to_string();
    }
    let (world_lo, world_hi) = bounds(data.points().iter().copied());
    // A lattice's or mesh's data coordinates are its world coordinates.
    let (data_lo, data_hi) = if data_lo.is_nan() {
        (world_lo, world_hi)
    } else {
        (data_lo, data_hi)
    };
    let num_points = data.points().len();
    Ok(Prepared {
        data,
        dtfe,
        names,
        shape,
        data_lo,
        data_hi,
        world_lo,
        world_hi,
        merged_duplicates,
        num_points,
        load_s,
        tet_s,
    })
}

/// [`read`] then [`finish`], for commands without a planar path.
///
/// # Errors
/// As [`read`] and [`finish`].
pub fn prepare(input: &InputArgs, shape_args: &ShapeArgs) -> anyhow::Result<Prepared> {
    let r = read(input, shape_args)?;
    finish(r, &input.path)
}
