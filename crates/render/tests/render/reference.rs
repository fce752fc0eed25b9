//! The rendered image against an independent brute-force ray marcher (support::march: point
//! location by barycentrics, fine midpoint steps, its own camera code), to 2e-3 per channel.

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_render::{render, Band, ColorMode, Image, RenderOptions, TransferFunction};

use crate::support::{
    box_order, kuhn_mesh, march, tet_order, Field, RefCamera, TetLocator, Viewpoint,
};

const TOL: f64 = 2e-3;
const STEP: f64 = 2e-4;

fn field(p: DVec3) -> f64 {
    let r = (p - DVec3::new(0.2, -0.1, 0.1)).length_squared();
    (-r / 0.6).exp() + 0.15 * (3.0 * p.y).sin() + 0.1 * p.z
}

pub fn test_tf(mode: ColorMode) -> TransferFunction {
    let mut mid = Band::new([0.5, 0.8], [0.2, 0.9, 0.4], [1.0, 0.5]);
    mid.sigma = Some([0.5, 1.0, 2.0]);
    mid.color_hi = Some([0.9, 0.9, 0.1]);
    let mut low = Band::new([0.2, 0.5], [1.0, 0.3, 0.1], [0.2, 1.0]);
    low.color_hi = Some([0.4, 0.3, 0.8]);
    TransferFunction::new(
        vec![low, mid, Band::new([0.8, 2.0], [0.3, 0.4, 1.0], [0.5, 1.5])],
        2.0,
        mode,
    )
    .unwrap()
}

fn compare(img: &Image, cam: &RefCamera, field: &mut dyn Field, tf: &TransferFunction) -> f64 {
    let mut worst = 0.0f64;
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (o, d) = cam.ray(i, j);
            let (c, t) = march(field, tf, o, d, STEP);
            let got = img.color(i, j);
            let a_ref = 1.0 - (t[0] + t[1] + t[2]) / 3.0;
            worst = worst.max((img.alpha(i, j) - a_ref).abs());
            for k in 0..3 {
                worst = worst.max((got[k] - c[k]).abs());
            }
        }
    }
    worst
}

fn check_tets(mesh: &TetMesh, cam: RefCamera, mode: ColorMode) -> f64 {
    check_tets_tol(mesh, cam, mode, TOL)
}

fn check_tets_tol(mesh: &TetMesh, cam: RefCamera, mode: ColorMode, tol: f64) -> f64 {
    let values: Vec<f64> = mesh.points.iter().map(|&p| field(p)).collect();
    let tf = test_tf(mode);
    let vp = match cam.fov_y {
        Some(_) => Viewpoint::Eye(cam.eye),
        None => Viewpoint::Direction(cam.target - cam.eye),
    };
    let order = tet_order(mesh, vp);
    let img = render(
        mesh,
        &values,
        &order,
        &cam.camera(),
        &tf,
        &RenderOptions::default(),
    )
    .unwrap()
    .image;
    let mut loc = TetLocator::new(mesh, &values);
    let worst = compare(&img, &cam, &mut loc, &tf);
    assert!(worst <= tol, "{cam:?} {mode:?}: max abs error {worst:e}");
    worst
}

fn cam(eye: DVec3, fov: Option<f64>) -> RefCamera {
    RefCamera {
        eye,
        target: DVec3::new(0.1, 0.0, -0.05),
        up: DVec3::Z,
        fov_y: fov,
        ortho_height: 2.8,
        width: 36,
        height: 28,
    }
}

#[test]
fn random_mesh_perspective_and_orthographic() {
    let mesh = kuhn_mesh(4, -1.0, 1.0, 0.2, 11);
    check_tets(
        &mesh,
        cam(DVec3::new(2.5, -3.0, 1.8), Some(40.0)),
        ColorMode::Constant,
    );
    check_tets(
        &mesh,
        cam(DVec3::new(-2.0, -2.5, -1.5), None),
        ColorMode::Constant,
    );
}

/// The mixture option is the paper's approximation (the average colour of a piece instead of
/// the colour varying along it); against the marcher, which integrates the varying colour,
/// it is off where the colour changes fast within one cell. Measured on this coarse mesh
/// (4³ cubes, cells wide against the field's variation): 0.028 on the test transfer function
/// (narrow bands, colour changing across each, a per-channel σ); 0.017 (4/255) on wide bands
/// shaped like the command line's former default (four mixture bands over the upper half of
/// the values). The exact mode's error against the same marcher is below 2e-3. The bounds
/// follow the measurements.
#[test]
fn mixture_mode_is_a_close_approximation() {
    let mesh = kuhn_mesh(4, -1.0, 1.0, 0.2, 11);
    let worst = check_tets_tol(
        &mesh,
        cam(DVec3::new(2.5, 2.0, 2.2), Some(40.0)),
        ColorMode::Mixture,
        0.03,
    );
    eprintln!("mixture mode vs exact marcher, test bands: max abs error {worst:.4}");
    // Wide bands, as the CLI's default builds them: a palette over [median, max].
    let values: Vec<f64> = mesh.points.iter().map(|&p| field(p)).collect();
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    let (lo, hi) = (sorted[sorted.len() / 2], sorted[sorted.len() - 1] + 1e-9);
    let palette = [
        [0.25, 0.02, 0.10],
        [0.75, 0.12, 0.10],
        [1.0, 0.45, 0.08],
        [1.0, 0.78, 0.30],
        [1.0, 0.97, 0.80],
    ];
    let bands = (0..4)
        .map(|k| {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / 4.0,
                lo + (hi - lo) * (k + 1) as f64 / 4.0,
            );
            let mut band = Band::new([a, b], palette[k], [k as f64 / 4.0, (k + 1) as f64 / 4.0]);
            band.color_hi = Some(palette[k + 1]);
            band
        })
        .collect();
    let tf = TransferFunction::new(bands, 3.0, ColorMode::Mixture).unwrap();
    let c = cam(DVec3::new(2.5, 2.0, 2.2), Some(40.0));
    let order = tet_order(&mesh, Viewpoint::Eye(c.eye));
    let img = render(
        &mesh,
        &values,
        &order,
        &c.camera(),
        &tf,
        &RenderOptions::default(),
    )
    .unwrap()
    .image;
    let mut loc = TetLocator::new(&mesh, &values);
    let worst = compare(&img, &c, &mut loc, &tf);
    eprintln!("mixture mode vs exact marcher, wide bands: max abs error {worst:.4}");
    assert!(worst < 0.018, "wide mixture bands: {worst:e}");
}

#[test]
fn lattice_perspective_and_orthographic() {
    let mesh = kuhn_mesh(4, -1.0, 1.0, 0.0, 0);
    check_tets(
        &mesh,
        cam(DVec3::new(0.0, -4.0, 2.0), Some(35.0)),
        ColorMode::Constant,
    );
    check_tets(
        &mesh,
        cam(DVec3::new(3.0, 1.0, 0.5), None),
        ColorMode::Constant,
    );
}

#[test]
fn eye_inside_the_hull() {
    let mesh = kuhn_mesh(4, -1.0, 1.0, 0.2, 5);
    let mut c = cam(DVec3::new(0.05, -0.1, 0.2), Some(80.0));
    c.target = DVec3::new(1.0, 0.4, 0.1);
    check_tets(&mesh, c, ColorMode::Constant);
    // On a lattice vertex of the unjittered mesh: the eye is a vertex of many cells.
    let lattice = kuhn_mesh(4, -1.0, 1.0, 0.0, 0);
    c.eye = DVec3::ZERO;
    check_tets(&lattice, c, ColorMode::Constant);
}

/// A linear field on boxes (where trilinear = linear, so the marcher's field is exact).
struct LinearInBox;
impl Field for LinearInBox {
    fn sample(&mut self, x: DVec3) -> Option<f64> {
        (x.abs().max_element() <= 1.0).then_some(0.3 * x.x - 0.2 * x.y + 0.35 * x.z + 0.7)
    }
    fn bounds(&self) -> (DVec3, DVec3) {
        (DVec3::splat(-1.0), DVec3::splat(1.0))
    }
}

#[test]
fn box_lattice_matches_marcher() {
    let g: Vec<f64> = (0..=4).map(|i| -1.0 + 0.5 * f64::from(i)).collect();
    let lat = tetcloud_geom::CellMesh::lattice([g.clone(), g.clone(), g.clone()]).unwrap();
    let cells = lat.lattice_cells().unwrap();
    let values: Vec<f64> = lat
        .points()
        .iter()
        .map(|&x| LinearInBox.sample(x).unwrap())
        .collect();
    let tf = test_tf(ColorMode::Constant);
    for c in [
        cam(DVec3::new(2.5, -3.0, 1.8), Some(40.0)),
        cam(DVec3::new(-2.0, 2.5, -1.5), None),
    ] {
        let vp = match c.fov_y {
            Some(_) => Viewpoint::Eye(c.eye),
            None => Viewpoint::Direction(c.target - c.eye),
        };
        let order = box_order(cells.dims(), [&g, &g, &g], vp, |i, j, k| {
            cells.cell_index([i, j, k])
        });
        let img = render(
            &lat,
            &values,
            &order,
            &c.camera(),
            &tf,
            &RenderOptions::default(),
        )
        .unwrap()
        .image;
        let worst = compare(&img, &c, &mut LinearInBox, &tf);
        assert!(worst <= TOL, "{c:?}: {worst:e}");
    }
}
