//! Contour surfaces: watertight opaque surfaces, nested glass in both compositing directions,
//! box splitting, clip planes, and the independent surface-aware ray marcher.

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_render::{
    render_appearance, Appearance, Compositing, Contour, Image, RenderOptions, Surfaces,
    TransferFunction, Transparency,
};

use crate::support::{rng, tet_order, RefCamera, Viewpoint};
use rand::Rng;

/// A Delaunay mesh of `n` seeded random points in `[-1, 1]³` plus the cube's corners.
pub fn delaunay_cube(n: usize, seed: u64) -> TetMesh {
    let mut r = rng(seed);
    let mut pts: Vec<DVec3> = (0..n)
        .map(|_| {
            DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            )
        })
        .collect();
    for k in 0..8 {
        pts.push(DVec3::new(
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        ));
    }
    tetcloud_delaunay::triangulate(pts).unwrap().mesh
}

pub fn empty_tf() -> TransferFunction {
    TransferFunction::new(vec![], 1.0, tetcloud_render::ColorMode::Constant).unwrap()
}

pub fn order_for(mesh: &TetMesh, cam: &RefCamera) -> Vec<u32> {
    let vp = match cam.fov_y {
        Some(_) => Viewpoint::Eye(cam.eye),
        None => Viewpoint::Direction(cam.target - cam.eye),
    };
    tet_order(mesh, vp)
}

pub fn draw(
    mesh: &TetMesh,
    values: &[f64],
    gradients: Option<&[DVec3]>,
    cam: &RefCamera,
    tf: &TransferFunction,
    surfaces: &Surfaces,
    options: &RenderOptions,
) -> Image {
    let order = order_for(mesh, cam);
    let look = Appearance {
        transfer: tf,
        surfaces,
        gradients,
    };
    render_appearance(mesh, values, &order, &cam.camera(), &look, options, None)
        .unwrap()
        .image
}

/// Closest distance from the line `o + t·d` (`t ≥ 0`, `d` unit) to `c`.
fn ray_distance(o: DVec3, d: DVec3, c: DVec3) -> f64 {
    let t = (c - o).dot(d).max(0.0);
    (o + t * d - c).length()
}

pub fn random_view(r: &mut impl Rng, perspective: bool, size: u32) -> RefCamera {
    let dir = DVec3::new(
        r.gen_range(-1.0..1.0),
        r.gen_range(-1.0..1.0),
        r.gen_range(-1.0..1.0),
    )
    .normalize();
    let up = DVec3::new(
        r.gen_range(-1.0..1.0),
        r.gen_range(-1.0..1.0),
        r.gen_range(-1.0..1.0),
    );
    let target = DVec3::new(
        r.gen_range(-0.1..0.1),
        r.gen_range(-0.1..0.1),
        r.gen_range(-0.1..0.1),
    );
    RefCamera {
        eye: target + dir * r.gen_range(3.0..6.0),
        target,
        up,
        fov_y: perspective.then(|| r.gen_range(20.0..45.0)),
        ortho_height: 1.6,
        width: size,
        height: size,
    }
}

/// `f = |p|` on a random Delaunay cloud, opaque contour 0.5, with and without a cloud: every pixel whose
/// ray passes well inside the sphere (the piecewise-linear surface is within 0.06 of it on
/// this mesh) has alpha exactly 1, from many views, perspective and orthographic; without a
/// cloud, every ray that misses the sphere by as much has alpha exactly 0. Not one pinhole.
#[test]
fn opaque_contour_is_watertight() {
    let mesh = delaunay_cube(3000, 17);
    let values: Vec<f64> = mesh.points.iter().map(|p| p.length()).collect();
    let surfaces = Surfaces::new(
        vec![Contour::new(
            0.5,
            [0.8, 0.7, 0.6],
            Transparency::Opacity(1.0),
        )],
        vec![],
        vec![],
        [0.0, 2.0],
    )
    .unwrap();
    // Without a cloud (the general path) and inside one grey band (the fused kernels, which
    // leave the crossing lanes to the layer path).
    let cloud = TransferFunction::new(
        vec![tetcloud_render::Band::new(
            [0.0, 2.0],
            [0.9, 0.5, 0.2],
            [0.2, 0.6],
        )],
        1.0,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let mut r = rng(5);
    let (mut inside, mut outside) = (0usize, 0usize);
    for view in 0..24 {
        let tf = if view < 12 { empty_tf() } else { cloud.clone() };
        let cam = random_view(&mut r, view % 2 == 0, 48);
        let img = draw(
            &mesh,
            &values,
            None,
            &cam,
            &tf,
            &surfaces,
            &RenderOptions::default(),
        );
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (o, d) = cam.ray(i, j);
                let dist = ray_distance(o, d, DVec3::ZERO);
                let a = img.alpha(i, j);
                if dist < 0.44 {
                    assert_eq!(
                        a, 1.0,
                        "view {view} {cam:?}: pinhole at ({i}, {j}), d = {dist}"
                    );
                    inside += 1;
                } else if dist > 0.56 && view < 12 {
                    assert_eq!(
                        a, 0.0,
                        "view {view}: stray surface at ({i}, {j}), d = {dist}"
                    );
                    outside += 1;
                }
            }
        }
    }
    assert!(inside > 3000 && outside > 3000, "{inside} {outside}");
}

fn glass(value: f64, color: [f64; 3], kappa: f64) -> Contour {
    Contour::new(value, color, Transparency::Glass(kappa))
}

fn max_diff(a: &Image, b: &Image) -> f64 {
    let mut worst = 0.0f64;
    for j in 0..a.height() {
        for i in 0..a.width() {
            let (ca, cb) = (a.color(i, j), b.color(i, j));
            for k in 0..3 {
                worst = worst.max((ca[k] - cb[k]).abs());
            }
            worst = worst.max((a.alpha(i, j) - b.alpha(i, j)).abs());
        }
    }
    worst
}

/// Two nested glass spheres of different colours inside a thin cloud: front-to-back equals
/// back-to-front, and the inner sphere shows through the outer one.
#[test]
fn nested_glass_spheres_composite_in_both_directions() {
    let mesh = delaunay_cube(2500, 3);
    let values: Vec<f64> = mesh.points.iter().map(|p| p.length()).collect();
    let gradients: Vec<DVec3> = mesh
        .points
        .iter()
        .map(|p| p.normalize_or(DVec3::Z))
        .collect();
    let tf = TransferFunction::new(
        vec![tetcloud_render::Band::new(
            [0.0, 0.9],
            [0.2, 0.3, 0.8],
            [0.6, 0.1],
        )],
        1.0,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let both = Surfaces::new(
        vec![
            glass(0.35, [1.0, 0.2, 0.1], 0.6),
            glass(0.7, [0.3, 0.9, 1.0], 0.3),
        ],
        vec![tetcloud_render::Light {
            direction: DVec3::new(-1.0, 0.5, -2.0),
            color: [1.0; 3],
        }],
        vec![],
        [0.0, 2.0],
    )
    .unwrap();
    let outer_only = Surfaces::new(
        vec![glass(0.7, [0.3, 0.9, 1.0], 0.3)],
        both.lights().to_vec(),
        vec![],
        [0.0, 2.0],
    )
    .unwrap();
    let mut r = rng(11);
    for view in 0..4 {
        let cam = random_view(&mut r, view % 2 == 0, 40);
        let f2b = RenderOptions {
            termination: 0.0,
            ..RenderOptions::default()
        };
        let b2f = RenderOptions {
            compositing: Compositing::BackToFront,
            ..RenderOptions::default()
        };
        let a = draw(&mesh, &values, Some(&gradients), &cam, &tf, &both, &f2b);
        let b = draw(&mesh, &values, Some(&gradients), &cam, &tf, &both, &b2f);
        let diff = max_diff(&a, &b);
        assert!(
            diff < 1e-12,
            "view {view}: front-to-back vs back-to-front {diff:e}"
        );
        // The inner sphere changes the centre of the picture by a visible amount.
        let c = draw(
            &mesh,
            &values,
            Some(&gradients),
            &cam,
            &tf,
            &outer_only,
            &f2b,
        );
        let (ci, cj) = (cam.width / 2, cam.height / 2);
        let (x, y) = (a.color(ci, cj), c.color(ci, cj));
        assert!(
            (x[0] - y[0]).abs() > 0.02,
            "view {view}: inner sphere not visible {x:?} {y:?}"
        );
    }
}

/// A linear field makes every contour a plane and every estimator's normal exact, so the
/// renderer can be compared with the independent marcher on mixed surfaces — glass, constant
/// opacity, fully opaque — inside a banded cloud whose breaks include the contour values,
/// with several lights or none (the head light), perspective and orthographic.
#[test]
fn surfaces_match_the_independent_marcher() {
    use crate::support::{march_surfaces, RefSurfaces, TetLocator};
    let mesh = delaunay_cube(400, 23);
    let a = DVec3::new(0.45, -0.3, 0.25);
    let values: Vec<f64> = mesh.points.iter().map(|&p| 0.5 + a.dot(p)).collect();
    let gradients = vec![a; mesh.points.len()];
    let mut low = tetcloud_render::Band::new([0.0, 0.4], [1.0, 0.4, 0.1], [0.2, 0.9]);
    low.sigma = Some([0.6, 1.0, 1.4]);
    let tf = TransferFunction::new(
        vec![
            low,
            tetcloud_render::Band::new([0.4, 0.62], [0.2, 0.8, 0.3], [0.5, 0.5]),
            tetcloud_render::Band::new([0.62, 1.2], [0.3, 0.3, 1.0], [0.8, 0.1]),
        ],
        1.5,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let mut half = Contour::new(0.62, [0.9, 0.9, 0.2], Transparency::Opacity(0.45));
    half.ks = 0.6;
    half.shininess = 12.0;
    let mut solid = Contour::new(0.95, [0.8, 0.3, 0.7], Transparency::Opacity(1.0));
    solid.ka = 0.3;
    let contours = vec![glass(0.25, [0.6, 0.9, 1.0], 0.4), half, solid];
    let lights = vec![
        tetcloud_render::Light {
            direction: DVec3::new(-1.0, -0.4, -1.5),
            color: [0.9, 0.85, 0.8],
        },
        tetcloud_render::Light {
            direction: DVec3::new(0.7, 1.0, -0.2),
            color: [0.3, 0.35, 0.5],
        },
    ];
    let mut worst_all = 0.0f64;
    for (lights, eye, fov) in [
        (lights.clone(), DVec3::new(2.6, -3.1, 1.9), Some(38.0)),
        (lights.clone(), DVec3::new(-2.0, -1.0, 3.5), None),
        (vec![], DVec3::new(0.4, 3.4, -1.5), Some(34.0)),
    ] {
        let surfaces = Surfaces::new(contours.clone(), lights.clone(), vec![], [0.0, 1.0]).unwrap();
        let cam = RefCamera {
            eye,
            target: DVec3::new(0.05, 0.0, -0.05),
            up: DVec3::Z,
            fov_y: fov,
            ortho_height: 2.9,
            width: 40,
            height: 32,
        };
        let img = draw(
            &mesh,
            &values,
            Some(&gradients),
            &cam,
            &tf,
            &surfaces,
            &RenderOptions {
                termination: 0.0,
                ..RenderOptions::default()
            },
        );
        let grad = move |_x: DVec3| a;
        let fwd = (cam.target - cam.eye).normalize();
        let refs = RefSurfaces {
            contours: surfaces.contours(),
            lights: &lights,
            clips: &[],
            gradient: &grad,
            forward: fwd,
        };
        let mut loc = TetLocator::new(&mesh, &values);
        let mut worst = 0.0f64;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (o, d) = cam.ray(i, j);
                let (c, t) = march_surfaces(&mut loc, &tf, &refs, o, d, 4e-4);
                let got = img.color(i, j);
                for k in 0..3 {
                    worst = worst.max((got[k] - c[k]).abs());
                }
                let a_ref = 1.0 - (t[0] + t[1] + t[2]) / 3.0;
                worst = worst.max((img.alpha(i, j) - a_ref).abs());
            }
        }
        eprintln!(
            "surfaces vs marcher, {fov:?}, {} lights: max abs error {worst:.2e}",
            lights.len()
        );
        worst_all = worst_all.max(worst);
    }
    // Measured: 4.8e-4, 1.6e-4, 5.9e-4 (the marcher's midpoint steps); the bound follows them.
    assert!(worst_all < 1e-3, "max abs error {worst_all:e}");
}

/// Boxes holding a contour are split by the odd/even rule: the surface a box lattice shows
/// (no cloud) is the one of the same lattice cut into five tetrahedra per box, and it is
/// watertight; boxes without a contour stay whole (the cloud-only counts do not change).
#[test]
fn split_boxes_match_the_five_tet_lattice_and_are_watertight() {
    use crate::support::box_order;
    use tetcloud_geom::lattice::five_tet_lattice;
    let n = 9;
    let coords: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
        .collect();
    let lattice =
        tetcloud_geom::CellMesh::lattice([coords.clone(), coords.clone(), coords.clone()]).unwrap();
    let cells = lattice.lattice_cells().unwrap();
    let tets = five_tet_lattice(
        [n - 1; 3],
        DVec3::splat(2.0 / (n - 1) as f64),
        DVec3::splat(-1.0),
    );
    let field = |p: &DVec3| (*p - DVec3::new(0.05, -0.03, 0.02)).length();
    let lv: Vec<f64> = lattice.points().iter().map(field).collect();
    let tv: Vec<f64> = tets.points.iter().map(field).collect();
    let grad = |p: &DVec3| (*p - DVec3::new(0.05, -0.03, 0.02)).normalize_or(DVec3::Z);
    let lg: Vec<DVec3> = lattice.points().iter().map(grad).collect();
    let tg: Vec<DVec3> = tets.points.iter().map(grad).collect();
    let surfaces = Surfaces::new(
        vec![
            glass(0.3, [1.0, 0.3, 0.2], 0.5),
            Contour::new(0.6, [0.7, 0.8, 0.9], Transparency::Opacity(1.0)),
        ],
        vec![tetcloud_render::Light {
            direction: DVec3::new(-0.3, 1.0, -1.0),
            color: [1.0; 3],
        }],
        vec![],
        [0.0, 2.0],
    )
    .unwrap();
    let tf = empty_tf();
    let mut r = rng(2);
    for view in 0..4 {
        let cam = random_view(&mut r, view % 2 == 1, 40);
        let vp = match cam.fov_y {
            Some(_) => Viewpoint::Eye(cam.eye),
            None => Viewpoint::Direction(cam.target - cam.eye),
        };
        let lorder = box_order(cells.dims(), [&coords, &coords, &coords], vp, |i, j, k| {
            cells.cell_index([i, j, k])
        });
        let look = Appearance {
            transfer: &tf,
            surfaces: &surfaces,
            gradients: Some(&lg),
        };
        let opts = RenderOptions::default();
        let boxes = render_appearance(&lattice, &lv, &lorder, &cam.camera(), &look, &opts, None)
            .unwrap()
            .image;
        let five = draw(&tets, &tv, Some(&tg), &cam, &tf, &surfaces, &opts);
        let diff = max_diff(&boxes, &five);
        assert!(
            diff < 1e-9,
            "view {view}: split boxes vs five-tet lattice {diff:e}"
        );
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (o, d) = cam.ray(i, j);
                if ray_distance(o, d, DVec3::new(0.05, -0.03, 0.02)) < 0.5 {
                    assert_eq!(boxes.alpha(i, j), 1.0, "view {view}: pinhole at ({i}, {j})");
                }
            }
        }
    }
}

/// A clip plane: the clipped cloud and the surfaces behind it equal the independent marcher
/// restricted to the kept half-space; with `cap`, every ray entering the kept part of the
/// mesh through the plane meets an opaque face coloured by `f` there.
#[test]
fn clip_planes_match_the_marcher_and_caps_are_opaque() {
    use crate::support::{march_surfaces, ray_box, RefSurfaces, TetLocator};
    use tetcloud_render::{surfaces::cap_color, ClipPlane};
    let mesh = delaunay_cube(500, 31);
    let a = DVec3::new(0.3, 0.35, -0.2);
    let values: Vec<f64> = mesh.points.iter().map(|&p| 0.5 + a.dot(p)).collect();
    let gradients = vec![a; mesh.points.len()];
    let tf = TransferFunction::new(
        vec![
            tetcloud_render::Band::new([0.0, 0.5], [1.0, 0.5, 0.2], [0.3, 1.2]),
            tetcloud_render::Band::new([0.5, 1.2], [0.2, 0.6, 1.0], [0.9, 0.4]),
        ],
        1.3,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let clip = ClipPlane {
        point: DVec3::new(0.1, 0.0, 0.0),
        normal: DVec3::new(-1.0, -0.4, 0.2),
        cap: false,
    };
    let eye = DVec3::new(-2.8, -2.2, 1.6);
    let cam = RefCamera {
        eye,
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: Some(36.0),
        ortho_height: 2.0,
        width: 40,
        height: 32,
    };
    let opts = RenderOptions {
        termination: 0.0,
        ..RenderOptions::default()
    };
    // Measured: 6.0e-5 with constant opacity; 1.07e-3 with glass, whose transmittance is
    // interpolated from the polygon's corners (paper §6) while the marcher takes each
    // pixel's own V·N — at its worst on a crossing 2e-4 from the hull.
    let kinds = [
        (Transparency::Opacity(0.5), 2e-4),
        (Transparency::Glass(0.3), 1.5e-3),
    ];
    for (kind, bound) in kinds {
        let contours = vec![Contour::new(0.7, [0.9, 0.9, 0.6], kind)];
        let surfaces = Surfaces::new(contours.clone(), vec![], vec![clip], [0.0, 1.0]).unwrap();
        let img = draw(
            &mesh,
            &values,
            Some(&gradients),
            &cam,
            &tf,
            &surfaces,
            &opts,
        );
        let grad = move |_x: DVec3| a;
        let refs = RefSurfaces {
            contours: surfaces.contours(),
            lights: &[],
            clips: &[clip],
            gradient: &grad,
            forward: (cam.target - cam.eye).normalize(),
        };
        let mut loc = TetLocator::new(&mesh, &values);
        let mut worst = 0.0f64;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (o, d) = cam.ray(i, j);
                let (c, t) = march_surfaces(&mut loc, &tf, &refs, o, d, 1e-4);
                let got = img.color(i, j);
                for k in 0..3 {
                    worst = worst.max((got[k] - c[k]).abs());
                }
                worst = worst.max((img.alpha(i, j) - (1.0 - (t[0] + t[1] + t[2]) / 3.0)).abs());
            }
        }
        eprintln!("clipped cloud vs marcher, {kind:?}: max abs error {worst:.2e}");
        assert!(
            worst < bound,
            "clipped cloud vs marcher, {kind:?}: {worst:e}"
        );
    }
    let contours = vec![glass(0.7, [0.9, 0.9, 0.6], 0.3)];

    // Keep the other side, with a cap: the eye is now on the discarded side, and rays that
    // reach the plane inside the cube enter the kept part there and stop at the cap,
    // coloured by f at that point.
    let capped = ClipPlane {
        normal: -clip.normal,
        cap: true,
        ..clip
    };
    let surfaces = Surfaces::new(contours, vec![], vec![capped], [0.0, 1.0]).unwrap();
    let img = draw(
        &mesh,
        &values,
        Some(&gradients),
        &cam,
        &tf,
        &surfaces,
        &opts,
    );
    let n_unit = capped.normal.normalize();
    let mut caps = 0;
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (o, d) = cam.ray(i, j);
            let denom = d.dot(capped.normal);
            if denom <= 0.0 {
                continue;
            }
            let t = (capped.point - o).dot(capped.normal) / denom;
            let x = o + t * d;
            let inside =
                x.abs().max_element() < 0.98 && ray_box(o, d, DVec3::NEG_ONE, DVec3::ONE).is_some();
            if !inside {
                continue;
            }
            caps += 1;
            assert_eq!(img.alpha(i, j), 1.0, "cap pixel ({i}, {j}) not opaque");
            // The cap layer (ka 0.35, kd 0.65, no specular) under the head light L = −forward.
            let v = -d;
            let nn = if n_unit.dot(v) < 0.0 { -n_unit } else { n_unit };
            let l = -(cam.target - cam.eye).normalize();
            let col = cap_color(0.5 + a.dot(x), [0.0, 1.0]);
            let got = img.color(i, j);
            for k in 0..3 {
                let want = 0.35 * col[k] + 0.65 * nn.dot(l).max(0.0) * col[k];
                assert!(
                    (got[k] - want).abs() < 1e-9,
                    "cap colour at ({i}, {j}): {got:?}"
                );
            }
        }
    }
    assert!(caps > 100, "{caps} cap pixels");
}

/// `samples = 4`: each pixel averages 16 stratified rays. A linear field's contour plane
/// `z = 0.1` fills the cube's cross-section, so a pixel's alpha is exactly the share of its
/// sub-pixel rays that meet the plane inside the cube — computed here from the camera formula.
#[test]
fn samples_average_stratified_rays() {
    let mesh = delaunay_cube(200, 41);
    let values: Vec<f64> = mesh.points.iter().map(|p| p.z).collect();
    let surfaces = Surfaces::new(
        vec![Contour::new(0.1, [1.0; 3], Transparency::Opacity(1.0))],
        vec![],
        vec![],
        [0.0, 1.0],
    )
    .unwrap();
    let tf = empty_tf();
    for fov in [Some(32.0), None] {
        let cam = RefCamera {
            eye: DVec3::new(0.7, -1.1, 4.0),
            target: DVec3::new(0.02, 0.01, 0.0),
            up: DVec3::Y,
            fov_y: fov,
            ortho_height: 2.7,
            width: 24,
            height: 20,
        };
        let opts = RenderOptions {
            samples: 4,
            ..RenderOptions::default()
        };
        let img = draw(&mesh, &values, None, &cam, &tf, &surfaces, &opts);
        let fine = RefCamera {
            width: cam.width * 4,
            height: cam.height * 4,
            ..cam
        };
        let mut fractional = 0;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let mut hits = 0;
                for b in 0..4 {
                    for a in 0..4 {
                        let (o, d) = fine.ray(4 * i + a, 4 * j + b);
                        let t = (0.1 - o.z) / d.z;
                        let x = o + t * d;
                        hits += usize::from(t > 0.0 && x.x.abs() < 1.0 && x.y.abs() < 1.0);
                    }
                }
                let want = hits as f64 / 16.0;
                let got = img.alpha(i, j);
                assert!(
                    (got - want).abs() < 1e-12,
                    "{fov:?} ({i}, {j}): alpha {got} vs {want}"
                );
                fractional += usize::from(hits % 16 != 0);
            }
        }
        assert!(fractional > 20, "{fractional} edge pixels");
    }
}

/// The lane-parallel crossings (one translucent contour per cell inside one grey band, front
/// to back with depth runs) against the independent marcher, with two lights, in perspective
/// and orthographic views; and the same scene back to front (the per-pixel path) against it.
#[test]
fn lane_crossings_match_the_marcher() {
    use crate::support::{march_surfaces, RefSurfaces, TetLocator};
    let mesh = delaunay_cube(400, 29);
    let a = DVec3::new(-0.35, 0.25, 0.4);
    let values: Vec<f64> = mesh.points.iter().map(|&p| 0.5 + a.dot(p)).collect();
    let gradients = vec![a; mesh.points.len()];
    let tf = TransferFunction::new(
        vec![tetcloud_render::Band::new(
            [-1.0, 2.0],
            [0.9, 0.6, 0.3],
            [0.3, 0.9],
        )],
        1.2,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let mut first = Contour::new(0.3, [0.5, 0.8, 1.0], Transparency::Opacity(0.35));
    (first.ks, first.shininess) = (0.5, 24.0);
    let mut second = Contour::new(0.7, [1.0, 0.6, 0.5], Transparency::Opacity(0.6));
    (second.ks, second.shininess) = (0.3, 7.5); // not an integer: powf per lane
    let lights = vec![
        tetcloud_render::Light {
            direction: DVec3::new(-1.0, -0.3, -1.2),
            color: [0.9, 0.9, 0.8],
        },
        tetcloud_render::Light {
            direction: DVec3::new(0.5, 1.0, 0.1),
            color: [0.2, 0.25, 0.4],
        },
    ];
    let surfaces = Surfaces::new(vec![first, second], lights.clone(), vec![], [0.0, 1.0]).unwrap();
    for (fov, eye) in [
        (Some(36.0), DVec3::new(2.7, -2.9, 1.7)),
        (None, DVec3::new(-2.2, 1.4, 3.1)),
    ] {
        let cam = RefCamera {
            eye,
            target: DVec3::ZERO,
            up: DVec3::Z,
            fov_y: fov,
            ortho_height: 2.9,
            width: 40,
            height: 32,
        };
        let grad = move |_x: DVec3| a;
        let refs = RefSurfaces {
            contours: surfaces.contours(),
            lights: &lights,
            clips: &[],
            gradient: &grad,
            forward: (cam.target - cam.eye).normalize(),
        };
        for compositing in [Compositing::FrontToBack, Compositing::BackToFront] {
            let opts = RenderOptions {
                termination: 0.0,
                compositing,
                ..RenderOptions::default()
            };
            let img = draw(
                &mesh,
                &values,
                Some(&gradients),
                &cam,
                &tf,
                &surfaces,
                &opts,
            );
            let mut loc = TetLocator::new(&mesh, &values);
            let mut worst = 0.0f64;
            for j in 0..cam.height {
                for i in 0..cam.width {
                    let (o, d) = cam.ray(i, j);
                    let (c, t) = march_surfaces(&mut loc, &tf, &refs, o, d, 4e-4);
                    let got = img.color(i, j);
                    for k in 0..3 {
                        worst = worst.max((got[k] - c[k]).abs());
                    }
                    worst = worst.max((img.alpha(i, j) - (1.0 - (t[0] + t[1] + t[2]) / 3.0)).abs());
                }
            }
            // Measured: 8.1e-9 perspective, 3.4e-9 orthographic, both directions (the marcher's
            // midpoint rule is second order on this smooth, break-free band).
            eprintln!("lane crossings vs marcher, {fov:?} {compositing:?}: {worst:.2e}");
            assert!(worst < 1e-7, "{fov:?} {compositing:?}: {worst:e}");
        }
    }
}

/// The surface is smooth across cell faces: with exact vertex gradients on the sphere field,
/// the shaded opaque sphere matches Blinn–Phong of the true sphere normal at the pixel's ray
/// to within the piecewise-linear surface's position error, while flat shading by each
/// tetrahedron's own gradient (facets) is far off — so the comparison can fail. And the
/// surface hides everything behind it: a bright band inside the sphere changes no pixel.
#[test]
fn shading_is_smooth_and_opaque_surfaces_hide_what_is_behind() {
    let mesh = delaunay_cube(6000, 37);
    let values: Vec<f64> = mesh.points.iter().map(|p| p.length()).collect();
    let gradients: Vec<DVec3> = mesh
        .points
        .iter()
        .map(|p| p.normalize_or(DVec3::Z))
        .collect();
    let mut c = Contour::new(0.6, [0.8, 0.6, 0.4], Transparency::Opacity(1.0));
    (c.ka, c.kd, c.ks, c.shininess) = (0.1, 0.8, 0.0, 1.0);
    let light = tetcloud_render::Light {
        direction: DVec3::new(-0.6, 0.8, -1.0),
        color: [1.0; 3],
    };
    let surfaces = Surfaces::new(vec![c], vec![light], vec![], [0.0, 2.0]).unwrap();
    let cam = RefCamera {
        eye: DVec3::new(0.4, -4.0, 1.0),
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: Some(24.0),
        ortho_height: 2.0,
        width: 64,
        height: 64,
    };
    let tf = empty_tf();
    let opts = RenderOptions::default();
    let smooth = draw(
        &mesh,
        &values,
        Some(&gradients),
        &cam,
        &tf,
        &surfaces,
        &opts,
    );
    let flat = draw(&mesh, &values, None, &cam, &tf, &surfaces, &opts);
    let l = -light.direction.normalize();
    let (mut worst_smooth, mut worst_flat, mut n) = (0.0f64, 0.0f64, 0);
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (o, d) = cam.ray(i, j);
            // The true sphere |p| = 0.6, well inside its silhouette.
            let b = o.dot(d);
            let disc = b * b - (o.length_squared() - 0.36);
            if disc < 0.05 {
                continue;
            }
            let x = o + (-b - disc.sqrt()) * d;
            let want = 0.1 * 0.8 + 0.8 * x.normalize().dot(l).max(0.0) * 0.8;
            worst_smooth = worst_smooth.max((smooth.color(i, j)[0] - want).abs());
            worst_flat = worst_flat.max((flat.color(i, j)[0] - want).abs());
            n += 1;
        }
    }
    eprintln!(
        "shading vs the true sphere: smooth {worst_smooth:.4}, flat {worst_flat:.4} ({n} px)"
    );
    // Measured: 0.028 smooth (the piecewise-linear surface sits off the true sphere by up to
    // its interpolation error), 0.118 flat.
    assert!(n > 1000);
    assert!(worst_smooth < 0.03, "smooth shading off by {worst_smooth}");
    assert!(
        worst_flat > 2.0 * worst_smooth,
        "flat {worst_flat} vs smooth {worst_smooth}"
    );

    // A bright, dense band inside the sphere: invisible behind the opaque surface.
    let inside = TransferFunction::new(
        vec![tetcloud_render::Band::new(
            [0.0, 0.6],
            [5.0, 5.0, 5.0],
            [3.0, 3.0],
        )],
        2.0,
        tetcloud_render::ColorMode::Constant,
    )
    .unwrap();
    let hidden = draw(
        &mesh,
        &values,
        Some(&gradients),
        &cam,
        &inside,
        &surfaces,
        &opts,
    );
    assert_eq!(max_diff(&hidden, &smooth), 0.0);
}
