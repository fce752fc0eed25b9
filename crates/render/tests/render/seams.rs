//! A cube of tetrahedra with a constant field must give exactly the analytic
//! `1 − exp(−s·ρ·L)` at every pixel, from any viewpoint: a lost or doubled pixel along a
//! shared face or edge shows up as an error of the size of a whole cell's contribution.

use tetcloud_geom::DVec3;
use tetcloud_render::{render, Band, ColorMode, RenderOptions, TransferFunction};

use crate::support::{kuhn_mesh, ray_box, tet_order, RefCamera, Viewpoint};

const RHO: f64 = 0.7;
const S: f64 = 1.3;
const C: [f64; 3] = [1.0, 0.6, 0.3];

fn check(n: usize, cam: RefCamera) {
    let mesh = kuhn_mesh(n, -1.0, 1.0, 0.0, 0);
    let values = vec![0.5; mesh.points.len()];
    let tf = TransferFunction::new(
        vec![Band::new([0.0, 1.0], C, [RHO, RHO])],
        S,
        ColorMode::Constant,
    )
    .unwrap();
    let vp = match cam.fov_y {
        Some(_) => Viewpoint::Eye(cam.eye),
        None => Viewpoint::Direction(cam.target - cam.eye),
    };
    let order = tet_order(&mesh, vp);
    let opts = RenderOptions {
        termination: 0.0,
        ..RenderOptions::default()
    };
    let img = render(&mesh, &values, &order, &cam.camera(), &tf, &opts)
        .unwrap()
        .image;
    let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
    let mut worst = 0.0f64;
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (o, d) = cam.ray(i, j);
            // A ray running exactly inside a hull face is ambiguous; skip it.
            if (0..3).any(|a| d[a] == 0.0 && (o[a] == -1.0 || o[a] == 1.0)) {
                continue;
            }
            let len = ray_box(o, d, lo, hi).map_or(0.0, |(a, b)| b - a);
            let t = (-S * RHO * len).exp();
            let got = img.color(i, j);
            let e = (got[0] - C[0] * (1.0 - t)).abs();
            if e > 1e-9 && std::env::var_os("SEAM_DEBUG").is_some() {
                eprintln!(
                    "pixel ({i}, {j}) got {:?} want {} len {len}",
                    got,
                    C[0] * (1.0 - t)
                );
            }
            for k in 0..3 {
                worst = worst.max((got[k] - C[k] * (1.0 - t)).abs());
                worst = worst.max((img.transmittance(i, j)[k] - t).abs());
            }
        }
    }
    assert!(worst < 1e-9, "{cam:?}: worst pixel error {worst:e}");
}

fn persp(eye: DVec3, w: u32, h: u32) -> RefCamera {
    RefCamera {
        eye,
        target: DVec3::new(0.05, -0.02, 0.03),
        up: DVec3::Z,
        fov_y: Some(45.0),
        ortho_height: 0.0,
        width: w,
        height: h,
    }
}

#[test]
fn constant_cube_from_many_angles() {
    let mut rng = crate::support::rng(7);
    use rand::Rng;
    for _ in 0..12 {
        let d = DVec3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        )
        .normalize();
        let r = rng.gen_range(2.5..6.0);
        check(3, persp(d * r, 41, 33));
        check(
            3,
            RefCamera {
                fov_y: None,
                ortho_height: 3.6,
                ..persp(d * r, 37, 29)
            },
        );
    }
}

#[test]
fn constant_cube_exactly_aligned_views() {
    // Rays exactly in lattice planes (odd sizes put pixel centres on x = 0 and z = 0) and
    // eyes exactly on face planes (x = 0, and x = y, a Kuhn diagonal plane).
    let aligned = |eye: DVec3, fov: Option<f64>| RefCamera {
        eye,
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: fov,
        ortho_height: 2.6,
        width: 31,
        height: 31,
    };
    for fov in [Some(50.0), None] {
        check(2, aligned(DVec3::new(0.0, -4.0, 0.0), fov));
        check(2, aligned(DVec3::new(0.0, -4.0, 1.5), fov));
        check(2, aligned(DVec3::new(3.0, 3.0, 2.0), fov));
        check(2, aligned(DVec3::new(4.0, 0.0, 0.0), fov));
    }
}

#[test]
fn constant_cube_eye_inside() {
    for eye in [
        DVec3::new(0.1, 0.2, -0.3),
        DVec3::ZERO,
        DVec3::new(0.0, 0.0, 0.5),
        DVec3::new(-0.9, 0.4, 0.2),
    ] {
        for target in [DVec3::new(1.0, 0.3, 0.2), DVec3::new(-0.2, -1.0, 0.4)] {
            let cam = RefCamera {
                eye,
                target,
                up: DVec3::Z,
                fov_y: Some(90.0),
                ortho_height: 0.0,
                width: 33,
                height: 27,
            };
            check(2, cam);
        }
    }
    // Orthographic from inside: rays start on the eye plane, which cuts cells.
    let cam = RefCamera {
        eye: DVec3::new(0.1, 0.05, 0.0),
        target: DVec3::new(1.0, 0.3, 0.1),
        up: DVec3::Z,
        fov_y: None,
        ortho_height: 2.5,
        width: 33,
        height: 27,
    };
    check(2, cam);
}
