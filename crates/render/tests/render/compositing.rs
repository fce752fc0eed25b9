//! Front-to-back and back-to-front agree; early termination saves work within its bound;
//! 1 and N threads agree bit for bit.

use tetcloud_geom::DVec3;
use tetcloud_render::{
    render, Band, ColorMode, Compositing, Image, RenderOptions, TransferFunction,
};

use crate::reference::test_tf;
use crate::support::{kuhn_mesh, tet_order, RefCamera, Viewpoint};

fn scene() -> (tetcloud_geom::TetMesh, Vec<f64>, Vec<u32>, RefCamera) {
    let mesh = kuhn_mesh(5, -1.0, 1.0, 0.2, 3);
    let values: Vec<f64> = mesh.points.iter().map(|p| 1.2 - 0.6 * p.length()).collect();
    let cam = RefCamera {
        eye: DVec3::new(2.0, -3.0, 1.5),
        target: DVec3::ZERO,
        up: DVec3::Z,
        fov_y: Some(40.0),
        ortho_height: 0.0,
        width: 70,
        height: 50,
    };
    let order = tet_order(&mesh, Viewpoint::Eye(cam.eye));
    (mesh, values, order, cam)
}

#[test]
fn front_to_back_equals_back_to_front() {
    let (mesh, values, order, cam) = scene();
    let tf = test_tf(ColorMode::Constant);
    let c = cam.camera();
    for termination in [0.0, 1e-4] {
        let ftb = RenderOptions {
            termination,
            ..RenderOptions::default()
        };
        let btf = RenderOptions {
            compositing: Compositing::BackToFront,
            ..ftb
        };
        let a = render(&mesh, &values, &order, &c, &tf, &ftb).unwrap().image;
        let b = render(&mesh, &values, &order, &c, &tf, &btf).unwrap().image;
        let mut worst = 0.0f64;
        for j in 0..cam.height {
            for i in 0..cam.width {
                let (x, y) = (a.rgba(i, j), b.rgba(i, j));
                for k in 0..4 {
                    worst = worst.max(f64::from((x[k] - y[k]).abs()));
                }
            }
        }
        assert!(worst < 1e-5, "termination {termination}: {worst:e}");
    }
}

fn max_abs_difference(a: &Image, b: &Image) -> f64 {
    let mut worst = 0.0f64;
    for j in 0..a.height() {
        for i in 0..a.width() {
            let (x, y) = (a.rgba(i, j), b.rgba(i, j));
            for k in 0..4 {
                worst = worst.max(f64::from((x[k] - y[k]).abs()));
            }
        }
    }
    worst
}

/// A dense cloud (optical depth up to ~50 through the cube) drives `T_acc` below the
/// threshold on most rays: front to back with termination integrates fewer fragments than
/// without, and the image differs from the unterminated one (and from back to front) by at
/// most what hides behind a terminated pixel, `threshold · max(C/σ)` (DESIGN.md; the composite
/// module's docs), in every channel including alpha. Both colour modes, and σ that is not grey.
#[test]
fn early_termination_saves_work_within_its_bound() {
    let (mesh, values, order, cam) = scene();
    let c = cam.camera();
    let threshold = 1e-4;
    let mut red = Band::new([0.2, 0.7], [0.9, 0.3, 0.1], [2.0, 4.0]);
    red.sigma = Some([0.5, 1.0, 2.0]);
    red.color_hi = Some([0.2, 0.9, 0.5]);
    let blue = Band::new([0.7, 1.3], [0.1, 0.2, 1.0], [4.0, 6.0]);
    for mode in [ColorMode::Constant, ColorMode::Mixture] {
        let tf = TransferFunction::new(vec![red, blue], 8.0, mode).unwrap();
        // max over bands and channels of C/σ (colour at either end in mixture mode).
        let emission_max = 0.9f64 / 0.5;
        let with = RenderOptions {
            termination: threshold,
            ..RenderOptions::default()
        };
        let without = RenderOptions {
            termination: 0.0,
            ..RenderOptions::default()
        };
        let btf = RenderOptions {
            compositing: Compositing::BackToFront,
            ..without
        };
        let a = render(&mesh, &values, &order, &c, &tf, &with).unwrap();
        let b = render(&mesh, &values, &order, &c, &tf, &without).unwrap();
        let r = render(&mesh, &values, &order, &c, &tf, &btf).unwrap();
        // Most covered pixels see T_acc below the threshold in every channel.
        let (mut opaque, mut covered) = (0, 0);
        for j in 0..cam.height {
            for i in 0..cam.width {
                let t = b.image.transmittance(i, j);
                covered += usize::from(t.iter().any(|&x| x < 1.0));
                opaque += usize::from(t.iter().all(|&x| x < threshold));
            }
        }
        eprintln!(
            "{mode:?}: {opaque} of {covered} covered pixels below the threshold; fragments {} with termination, {} without",
            a.stats.fragments, b.stats.fragments
        );
        assert!(
            opaque * 2 > covered,
            "{mode:?}: only {opaque} of {covered} terminate"
        );
        assert!(
            a.stats.fragments * 10 < b.stats.fragments * 9,
            "{mode:?}: termination saved too little: {} vs {} fragments",
            a.stats.fragments,
            b.stats.fragments
        );
        let bound = threshold * emission_max.max(1.0) + 1e-6;
        let (d_ftb, d_btf) = (
            max_abs_difference(&a.image, &b.image),
            max_abs_difference(&a.image, &r.image),
        );
        eprintln!(
            "{mode:?}: terminated vs not {d_ftb:e}, vs back to front {d_btf:e} (bound {bound:e})"
        );
        assert!(d_ftb > 0.0, "{mode:?}: termination changed nothing");
        assert!(
            d_ftb <= bound && d_btf <= bound,
            "{mode:?}: {d_ftb:e}, {d_btf:e} > {bound:e}"
        );
        assert!(max_abs_difference(&b.image, &r.image) < 1e-5, "{mode:?}");
    }
}

/// Every path — general, both fused kernels, the fast mode's tents — gives the same bits at
/// any thread count.
#[test]
fn bit_identical_at_one_and_many_threads() {
    let (mesh, values, order, cam) = scene();
    let c = cam.camera();
    for (mode, fast) in [
        (ColorMode::Mixture, false),
        (ColorMode::Constant, false),
        (ColorMode::Constant, true),
        (ColorMode::Mixture, true),
    ] {
        let tf = test_tf(mode);
        let opts = RenderOptions {
            tile_size: 16,
            fast,
            ..RenderOptions::default()
        };
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    render(&mesh, &values, &order, &c, &tf, &opts)
                        .unwrap()
                        .image
                })
        };
        let one = run(1);
        assert!(
            one == run(4),
            "{mode:?} fast={fast}: images differ, 1 and 4 threads"
        );
        assert!(
            one == run(3),
            "{mode:?} fast={fast}: images differ, 1 and 3 threads"
        );
    }
}

#[test]
fn bad_input_is_an_error() {
    let (mesh, values, order, cam) = scene();
    let tf = test_tf(ColorMode::Constant);
    let c = cam.camera();
    let o = RenderOptions::default();
    assert!(render(&mesh, &values[1..], &order, &c, &tf, &o).is_err());
    let mut nan = values.clone();
    nan[3] = f64::NAN;
    assert!(render(&mesh, &nan, &order, &c, &tf, &o).is_err());
    assert!(render(&mesh, &values, &[0, 0], &c, &tf, &o).is_err());
    assert!(render(&mesh, &values, &[u32::MAX], &c, &tf, &o).is_err());
    assert!(render(&mesh, &values, &[], &c, &tf, &o).is_ok());
}
