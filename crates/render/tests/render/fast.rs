//! The approximate mode (`RenderOptions::fast`, Shirley–Tuchman interpolation) against the
//! exact mode: close on smooth data, exact to first order in thin media, seamless, and exact
//! fallbacks where the tent does not apply.

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_render::{render, Band, ColorMode, Image, RenderOptions, TransferFunction};

use crate::reference::test_tf;
use crate::support::{kuhn_mesh, ray_box, tet_order, RefCamera, Viewpoint};

fn torus(p: DVec3) -> f64 {
    let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
    (-d2 / 0.1).exp()
}

fn cam(eye: DVec3, fov: Option<f64>, size: u32) -> RefCamera {
    RefCamera {
        eye,
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: fov,
        ortho_height: 2.6,
        width: size,
        height: size,
    }
}

/// The fast and the exact image, tents for cells of any size (the tests of the tent itself).
fn both(mesh: &TetMesh, values: &[f64], c: &RefCamera, tf: &TransferFunction) -> (Image, Image) {
    both_capped(mesh, values, c, tf, u32::MAX)
}

/// The fast image with tents only for cells up to `cap` pixels on screen, and the exact one.
fn both_capped(
    mesh: &TetMesh,
    values: &[f64],
    c: &RefCamera,
    tf: &TransferFunction,
    cap: u32,
) -> (Image, Image) {
    let vp = match c.fov_y {
        Some(_) => Viewpoint::Eye(c.eye),
        None => Viewpoint::Direction(c.target - c.eye),
    };
    let order = tet_order(mesh, vp);
    let go = |fast| {
        let options = RenderOptions {
            fast,
            fast_max_cell_pixels: cap,
            ..RenderOptions::default()
        };
        render(mesh, values, &order, &c.camera(), tf, &options)
            .unwrap()
            .image
    };
    (go(true), go(false))
}

/// Max abs and RMSE over the colour and alpha channels.
fn errors(a: &Image, b: &Image) -> (f64, f64) {
    let (mut max, mut sq, mut n) = (0.0f64, 0.0, 0.0);
    for j in 0..a.height() {
        for i in 0..a.width() {
            let (ca, cb) = (a.color(i, j), b.color(i, j));
            let mut d = [0.0; 4];
            for k in 0..3 {
                d[k] = ca[k] - cb[k];
            }
            d[3] = a.alpha(i, j) - b.alpha(i, j);
            for x in d {
                assert!(x.is_finite());
                max = max.max(x.abs());
                sq += x * x;
                n += 1.0;
            }
        }
    }
    (max, (sq / n).sqrt())
}

/// The paper's torus on a coarse 9³ lattice (cells ~15 px wide), one band. Measured when
/// this test was written: max 15.8/255, RMSE 1.78/255 in perspective, 18.9 and 1.95 in
/// orthographic (the 17³ paper scene at 500²: 10.0 and 0.83, README). The bounds are those
/// numbers with 50% headroom, to catch a broken tent rather than to grade the method; and the
/// two modes must differ (the fast one is an approximation).
#[test]
fn fast_mode_is_close_to_exact_on_the_torus() {
    let mesh = kuhn_mesh(8, -1.0, 1.0, 0.0, 0);
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p)).collect();
    let tf = TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        2.0,
        ColorMode::Constant,
    )
    .unwrap();
    for c in [
        cam(DVec3::new(0.73, -4.14, 2.6), Some(30.0), 120),
        cam(DVec3::new(2.0, -3.0, 2.5), None, 120),
    ] {
        let (fast, exact) = both(&mesh, &values, &c, &tf);
        let (max, rmse) = errors(&fast, &exact);
        eprintln!(
            "fast vs exact, {:?}: max {:.2}/255, RMSE {:.3}/255",
            c.fov_y,
            max * 255.0,
            rmse * 255.0
        );
        assert!(max > 1e-6, "the approximation should differ somewhere");
        assert!(max * 255.0 < 28.0 && rmse * 255.0 < 3.0, "{max} {rmse}");
    }
}

/// The three-band test transfer function (dense, per-channel σ in one band, breaks inside
/// many cells), constant and mixture colours: cells across breaks are exact, the others
/// interpolate `I` and `T` (or the depth), and the error stays bounded. Measured: max 6.0 and
/// 8.9/255, RMSE 0.41 and 0.52/255; bounds with 50% headroom.
#[test]
fn fast_mode_with_several_bands_and_coloured_sigma() {
    let mesh = kuhn_mesh(6, -1.0, 1.0, 0.2, 7);
    let values: Vec<f64> = mesh
        .points
        .iter()
        .map(|&p| (-(p - DVec3::new(0.2, -0.1, 0.1)).length_squared() / 0.6).exp() + 0.1 * p.z)
        .collect();
    for mode in [ColorMode::Constant, ColorMode::Mixture] {
        let tf = test_tf(mode);
        let c = cam(DVec3::new(2.5, -3.0, 1.8), Some(40.0), 80);
        let (fast, exact) = both(&mesh, &values, &c, &tf);
        let (max, rmse) = errors(&fast, &exact);
        eprintln!(
            "fast vs exact, 3 bands, {mode:?}: max {:.2}/255, RMSE {:.3}/255",
            max * 255.0,
            rmse * 255.0
        );
        assert!(max > 1e-6, "the approximation should differ somewhere");
        assert!(max * 255.0 < 13.5 && rmse * 255.0 < 0.8, "{max} {rmse}");
    }
}

/// A constant field on a cube in orthographic views, where the thickness is exactly linear
/// over each tent triangle: interpolating the optical depth (grey band, constant colour) is
/// then exact, so every pixel's alpha is the analytic `1 − e^{−sρL}` to 1e-9, as in the exact
/// mode's seam test — no seams, no gaps, no double counting along shared edges. Shirley and
/// Tuchman's interpolation of `I` and `T` (forced here by the mixture option) is exact only to
/// first order, `1 − e^{−D} ≈ D`: in a thin medium (`D ≤ 3e-4`) it agrees to 1e-3 relative.
#[test]
fn constant_cube_orthographic_is_exact_and_seamless() {
    let mesh = kuhn_mesh(4, -1.0, 1.0, 0.15, 21);
    let values = vec![0.5; mesh.points.len()];
    for (s, mode, tol) in [
        (0.8, ColorMode::Constant, 1e-9),
        (1e-4, ColorMode::Mixture, 1e-3),
    ] {
        let tf = TransferFunction::new(
            vec![Band::new([0.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0])],
            s,
            mode,
        )
        .unwrap();
        for eye in [DVec3::new(2.0, -3.0, 2.5), DVec3::new(-1.0, 0.4, 3.0)] {
            let c = cam(eye, None, 64);
            let (fast, exact) = both(&mesh, &values, &c, &tf);
            let mut covered = 0;
            for j in 0..c.height {
                for i in 0..c.width {
                    let (o, d) = c.ray(i, j);
                    let len = ray_box(o, d, DVec3::splat(-1.0), DVec3::splat(1.0))
                        .map_or(0.0, |(a, b)| b - a);
                    let analytic = -(-s * len).exp_m1();
                    let (af, ae) = (fast.alpha(i, j), exact.alpha(i, j));
                    assert!((ae - analytic).abs() <= 1e-9, "exact {ae} vs {analytic}");
                    assert!(
                        (af - analytic).abs() <= tol * analytic + 1e-12,
                        "{mode:?} pixel ({i}, {j}): fast {af}, analytic {analytic}"
                    );
                    covered += usize::from(analytic > 0.0);
                }
            }
            assert!(covered > 1000);
        }
    }
}

/// With the eye inside the mesh, cells that contain it or reach behind it are rendered
/// exactly and the others by their tents (one band over all values, so every cell is
/// homogeneous); the image stays finite and bounded by the exact one. Measured: max 25.2/255,
/// RMSE 7.8/255 — the cells next to the eye are huge on screen, where interpolating in
/// screen space is worst; bounds with 50% headroom.
#[test]
fn eye_inside_falls_back_to_exact_cells() {
    let mesh = kuhn_mesh(5, -1.0, 1.0, 0.2, 5);
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p)).collect();
    let tf = TransferFunction::new(
        vec![Band::new([0.0, 1.01], [1.0, 0.6, 0.25], [0.2, 1.0])],
        2.0,
        ColorMode::Constant,
    )
    .unwrap();
    let mut c = cam(DVec3::new(0.05, -0.1, 0.2), Some(80.0), 64);
    c.target = DVec3::new(1.0, 0.4, 0.1);
    let (fast, exact) = both(&mesh, &values, &c, &tf);
    let (max, rmse) = errors(&fast, &exact);
    eprintln!(
        "fast vs exact, eye inside: max {:.2}/255, RMSE {:.3}/255",
        max * 255.0,
        rmse * 255.0
    );
    assert!(max > 1e-6, "the approximation should differ somewhere");
    assert!(max * 255.0 < 38.0 && rmse * 255.0 < 11.7, "{max} {rmse}");
}

/// The fast mode against the independent marcher on three small scenes (40×32 pixels, a few
/// hundred tetrahedra, so cells are large on screen): perspective from outside, orthographic,
/// and the eye inside the hull; one grey band (the optical depth is interpolated) and the
/// three-band test transfer function (`I` and `T` are, where cells stay in one band). With
/// the default cap (tents only for cells up to 16 pixels on screen) these are the error
/// bounds README and `--fast` quote, measured (linear RGBA, max and mean over pixels and
/// channels) — one band: max 0.074 / 0.101 / 0.034, mean 0.0024 / 0.0032 / 0.0035; three
/// bands: max 0.018 / 0.048 / 0.014, mean 0.00013 / 0.00024 / 0.00009. Without the cap the eye
/// inside gave max 0.136, mean 0.0126. The bounds are the measurements rounded up in their
/// second digit.
#[test]
fn fast_mode_error_against_the_marcher() {
    use crate::contours::delaunay_cube;
    use crate::support::{march, TetLocator};
    let mesh = delaunay_cube(300, 13);
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p * 0.8)).collect();
    let one = TransferFunction::new(
        vec![Band::new([0.05, 1.01], [1.0, 0.6, 0.25], [0.1, 1.0])],
        2.5,
        ColorMode::Constant,
    )
    .unwrap();
    let three = test_tf(ColorMode::Constant);
    // (transfer function, scene, eye, fov, target, max bound, mean bound)
    let cases = [
        (
            &one,
            "perspective",
            DVec3::new(2.4, -2.8, 1.9),
            Some(38.0),
            DVec3::ZERO,
            0.075,
            0.0025,
        ),
        (
            &one,
            "orthographic",
            DVec3::new(-2.0, -2.5, 2.2),
            None,
            DVec3::ZERO,
            0.11,
            0.0033,
        ),
        (
            &one,
            "eye inside",
            DVec3::new(0.1, -0.6, 0.2),
            Some(80.0),
            DVec3::new(0.3, 1.0, 0.1),
            0.034,
            0.0035,
        ),
        (
            &three,
            "perspective",
            DVec3::new(2.4, -2.8, 1.9),
            Some(38.0),
            DVec3::ZERO,
            0.019,
            0.00014,
        ),
        (
            &three,
            "orthographic",
            DVec3::new(-2.0, -2.5, 2.2),
            None,
            DVec3::ZERO,
            0.048,
            0.00025,
        ),
        (
            &three,
            "eye inside",
            DVec3::new(0.1, -0.6, 0.2),
            Some(80.0),
            DVec3::new(0.3, 1.0, 0.1),
            0.014,
            0.0001,
        ),
    ];
    for (tf, name, eye, fov, target, max_bound, mean_bound) in cases {
        let c = RefCamera {
            eye,
            target,
            up: DVec3::Z,
            fov_y: fov,
            ortho_height: 2.6,
            width: 40,
            height: 32,
        };
        let cap = RenderOptions::default().fast_max_cell_pixels;
        let (img, _) = both_capped(&mesh, &values, &c, tf, cap);
        let mut loc = TetLocator::new(&mesh, &values);
        let (mut max, mut sum, mut n) = (0.0f64, 0.0, 0.0);
        for j in 0..c.height {
            for i in 0..c.width {
                let (o, d) = c.ray(i, j);
                let (col, t) = march(&mut loc, tf, o, d, 2e-4);
                let got = img.color(i, j);
                let mut e = [0.0; 4];
                for k in 0..3 {
                    e[k] = (got[k] - col[k]).abs();
                }
                e[3] = (img.alpha(i, j) - (1.0 - (t[0] + t[1] + t[2]) / 3.0)).abs();
                for x in e {
                    max = max.max(x);
                    sum += x;
                    n += 1.0;
                }
            }
        }
        let mean = sum / n;
        eprintln!(
            "fast vs marcher, {} bands, {name}: max {max:.4}, mean {mean:.5}",
            tf.bands().len()
        );
        assert!(
            max < max_bound && mean < mean_bound,
            "{name}: max {max}, mean {mean}"
        );
    }
}
