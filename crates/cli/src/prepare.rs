//! From a point file to what the renderer needs: load the samples, decide the shown shape
//! ([`crate::shape`]), tetrahedralize in world coordinates, and take the values — the value
//! column's, or the DTFE density ([`crate::dtfe`]) when the file has no value column or
//! `--value dtfe` asks for it.

use std::time::Instant;

use anyhow::Context;
use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_io::ValueColumn;

use crate::input::{load_points_with, InputArgs};
use crate::shape::{self, Shape, ShapeArgs};

/// The `--value` that asks for the DTFE density.
pub const DTFE_VALUE: &str = "dtfe";

/// The legend title of DTFE densities.
pub const DTFE_TITLE: &str = "DTFE density";

/// A mesh ready to render, with what the annotations and the report need.
pub struct Prepared {
    /// The tetrahedralization in world coordinates.
    pub mesh: TetMesh,
    /// Values per mesh vertex, data units.
    pub values: Vec<f64>,
    /// The value's name (the column's, or [`DTFE_TITLE`]).
    pub value_name: String,
    /// Whether the values are DTFE densities.
    pub dtfe: bool,
    /// x, y, z column names.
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
    /// Points loaded (after merging).
    pub num_points: usize,
    /// Seconds spent loading.
    pub load_s: f64,
    /// Seconds spent tetrahedralizing.
    pub tet_s: f64,
}

/// The volume each vertex stands for: a quarter of the volume of the tetrahedra around it
/// (they add up to the hull's volume).
#[must_use]
pub fn vertex_volumes(mesh: &TetMesh) -> Vec<f64> {
    let mut w = vec![0.0; mesh.num_vertices()];
    for (t, tet) in mesh.tets.iter().enumerate() {
        let v = mesh.tet_volume(t).abs() / 4.0;
        for &k in tet {
            w[k as usize] += v;
        }
    }
    w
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

/// Loads, shapes and tetrahedralizes the input (module doc), printing what was decided.
///
/// # Errors
/// Loading, `--geo` and tetrahedralization errors, with the file named.
pub fn prepare(input: &InputArgs, shape_args: &ShapeArgs) -> anyhow::Result<Prepared> {
    let t = Instant::now();
    let dtfe_asked = wants_dtfe(input);
    let column = if dtfe_asked {
        ValueColumn::Ignored
    } else {
        ValueColumn::Optional
    };
    let mut cloud = load_points_with(input, column)?;
    let load_s = t.elapsed().as_secs_f64();
    let names = shape::axis_names(&cloud.coordinate_names, [&input.x, &input.y, &input.z]);
    let shape = shape::decide_for(&input.path, &cloud.points, &names, shape_args)?;
    for line in &shape.report {
        eprintln!("{line}");
    }
    let (data_lo, data_hi) = bounds(cloud.points.iter().map(|&p| shape.data_coords(p)));
    shape::apply(&mut cloud.points, &shape);

    let t = Instant::now();
    let num_points = cloud.points.len();
    let tri = tetcloud_delaunay::triangulate(std::mem::take(&mut cloud.points))
        .with_context(|| format!("cannot tetrahedralize {}", input.path.display()))?;
    let tet_s = t.elapsed().as_secs_f64();
    let dtfe = dtfe_asked || cloud.value_name.is_empty();
    let (values, value_name) = if dtfe {
        // Densities per unit of the data's own volume: undo the view's rescaling (not the
        // km of --geo, whose unit is the one meant).
        let base = shape.geo.map_or(DVec3::ONE, |g| {
            let [kx, ky] = g.km_per_degree();
            DVec3::new(kx, ky, 1.0)
        });
        let k = (shape.factors / base).abs();
        let per_data_volume = k.x * k.y * k.z;
        let rho: Vec<f64> = crate::dtfe::density(&tri.mesh)
            .into_iter()
            .map(|r| r * per_data_volume)
            .collect();
        eprintln!(
            "values: {DTFE_TITLE} (Schaap & van de Weygaert 2000: 4 / volume of each point's star, points per unit volume{}){}",
            if shape.geo.is_some() { " of km² × z unit" } else { "" },
            if cloud.merged_duplicates > 0 {
                format!("; the {} merged duplicate rows count once", cloud.merged_duplicates)
            } else {
                String::new()
            }
        );
        (rho, DTFE_TITLE.to_string())
    } else {
        let v = tri
            .input_index
            .iter()
            .map(|&i| cloud.values[i as usize])
            .collect();
        (v, cloud.value_name.clone())
    };
    let (world_lo, world_hi) = bounds(tri.mesh.points.iter().copied());
    Ok(Prepared {
        mesh: tri.mesh,
        values,
        value_name,
        dtfe,
        names,
        shape,
        data_lo,
        data_hi,
        world_lo,
        world_hi,
        merged_duplicates: cloud.merged_duplicates,
        num_points,
        load_s,
        tet_s,
    })
}
