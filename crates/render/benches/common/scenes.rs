//! The benchmark scenes, shared by `benches/render.rs` and `examples/frame_timing.rs`
//! (included by path; not a bench target of its own).

// Each includer uses only some of these.
#![allow(dead_code)]

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{Band, Camera, ColorMode, Projection, TransferFunction};

/// The paper's test field: a torus-shaped Gaussian around the unit-half circle in `z = 0`.
pub fn torus(p: DVec3) -> f64 {
    let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
    (-d2 / 0.1).exp()
}

/// `n³` lattice points spanning `[-1, 1]³` (the paper scene has `n = 17`).
pub fn lattice_points(n: u32) -> Vec<DVec3> {
    let g: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * f64::from(i) / f64::from(n - 1))
        .collect();
    let mut pts = Vec::new();
    for &x in &g {
        for &y in &g {
            for &z in &g {
                pts.push(DVec3::new(x, y, z));
            }
        }
    }
    pts
}

/// The big scene's 160k seeded random points in `[-1, 1]³` (about 1.08M tets).
pub fn random_points() -> Vec<DVec3> {
    tetcloud_testkit::random_points(1, 160_000, 1.0, DVec3::ZERO)
}

/// The paper scene's eye.
pub const PAPER_EYE: DVec3 = DVec3::new(0.729_322_346_201_107_5, -4.136_192_562_651_273, 2.6);

/// The big scene's eye.
pub const BIG_EYE: DVec3 = DVec3::new(0.73, -4.14, 2.6);

/// The Delaunay mesh of `points` and the torus field at its vertices.
pub fn mesh(points: Vec<DVec3>) -> (TetMesh, Vec<f64>) {
    let mesh = tetcloud_delaunay::triangulate(points).unwrap().mesh;
    let values = mesh.points.iter().map(|&p| torus(p)).collect();
    (mesh, values)
}

/// Front-to-back visibility order of `mesh` seen from `eye`.
pub fn order(mesh: &TetMesh, eye: DVec3) -> Vec<u32> {
    PowerSort::new(mesh)
        .unwrap()
        .order(&View::perspective(eye).unwrap(), SortDirection::FrontToBack)
        .unwrap()
        .cells
}

/// A `size × size` camera at `eye` looking at the origin, 30° field of view.
pub fn camera(eye: DVec3, size: u32) -> Camera {
    let projection = Projection::Perspective {
        fov_y_degrees: 30.0,
    };
    Camera::new(eye, DVec3::ZERO, DVec3::Z, projection, size, size).unwrap()
}

/// The bench script's transfer function: one band over `[0.1, 1.01)`, density 0 → 1.
pub fn transfer(mode: ColorMode) -> TransferFunction {
    TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        2.0,
        mode,
    )
    .unwrap()
}

/// `n` bands over `[median, max]` of `values`, density rising 0 → 1, colours from deep red
/// to pale yellow (ramping across each band in mixture mode): the command line's default.
pub fn palette_transfer(values: &[f64], n: usize, mode: ColorMode) -> TransferFunction {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (lo, hi) = (
        sorted[sorted.len() / 2],
        sorted[sorted.len() - 1] * (1.0 + 1e-9),
    );
    let colour = |x: f64| [0.25 + 0.75 * x, 0.02 + 0.95 * x * x, 0.1 + 0.7 * x.powi(3)];
    let bands = (0..n)
        .map(|k| {
            let (a, b) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            let mut band = Band::new([lo + (hi - lo) * a, lo + (hi - lo) * b], colour(a), [a, b]);
            band.color_hi = (mode == ColorMode::Mixture).then(|| colour(b));
            band
        })
        .collect();
    TransferFunction::new(bands, 2.0, mode).unwrap()
}
