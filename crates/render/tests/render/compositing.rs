//! Front-to-back and back-to-front agree; 1 and N threads agree bit for bit.

use tetcloud_geom::DVec3;
use tetcloud_render::{render, ColorMode, Compositing, RenderOptions};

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
