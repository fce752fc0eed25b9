//! Per-fragment cost of the default transfer function in both colour modes against one grey
//! band, on the render bench's big scene: a 1M-tet Delaunay mesh of 160k random points in
//! `[-1, 1]³` with the bench's torus field, 1024², the bench's eye (as
//! `crates/render/examples/frame_timing.rs big`).
//!
//! `cargo run --release -p tetcloud-cli --example default_tf_timing -- [runs]` prints, per
//! transfer function (the default's ramp with 1, 2, 4 and 8 bands in each colour mode, plus
//! the saturated top band), the band count, the minimum frame time over `runs` (default 5; order
//! excluded), the fragments and ns per fragment of the tile phase (the renderer's
//! `tiles_seconds / fragments`), and the ratio to the one-band frame. Run on a quiet machine.

#![allow(missing_docs, clippy::unwrap_used)]

use tetcloud_cli::{defaults, mapping};
use tetcloud_geom::DVec3;
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{
    render_appearance, Appearance, Band, Camera, ColorMode, Projection, RenderOptions, Surfaces,
    TransferFunction,
};

fn torus(p: DVec3) -> f64 {
    let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
    (-d2 / 0.1).exp()
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let points = tetcloud_testkit::random_points(1, 160_000, 1.0, DVec3::ZERO);
    let mesh = tetcloud_delaunay::triangulate(points).unwrap().mesh;
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p)).collect();
    let eye = DVec3::new(0.73, -4.14, 2.6);
    let cam = Camera::new(
        eye,
        DVec3::ZERO,
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 30.0,
        },
        1024,
        1024,
    )
    .unwrap();
    let order = PowerSort::new(&mesh)
        .unwrap()
        .order(&View::perspective(eye).unwrap(), SortDirection::FrontToBack)
        .unwrap()
        .cells;
    let choice = mapping::choose(&values, None, "").unwrap();
    println!("{} tets; {}", mesh.num_tets(), choice.reason);
    let mapped = choice.map.apply(&values);
    let weights = tetcloud_cli::dataset::vertex_volumes(&mesh);
    let diagonal = 2.0 * 3f64.sqrt();
    let one_band = TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        2.0,
        ColorMode::Constant,
    )
    .unwrap();
    let default = |mode, n| {
        defaults::default_transfer_with_bands(
            &mapped,
            Some(&weights),
            false,
            diagonal,
            None,
            mode,
            n,
        )
        .unwrap()
    };
    let mut cases = vec![("one grey band (bench)".to_string(), one_band)];
    for (mode, name) in [
        (ColorMode::Mixture, "mixture"),
        (ColorMode::Constant, "constant"),
    ] {
        for n in [1, 2, 4, 8] {
            cases.push((format!("default, {name}, {n} per ramp"), default(mode, n)));
        }
    }
    let surfaces = Surfaces::none();
    let mut base = None;
    for (name, tf) in &cases {
        let look = Appearance {
            transfer: tf,
            surfaces: &surfaces,
            gradients: None,
        };
        let (mut best, mut best_ns, mut fragments) = (f64::INFINITY, f64::INFINITY, 0);
        for _ in 0..runs {
            let t = std::time::Instant::now();
            let out = render_appearance(
                &mesh,
                &mapped,
                &order,
                &cam,
                &look,
                &RenderOptions::default(),
                None,
            )
            .unwrap();
            best = best.min(t.elapsed().as_secs_f64());
            let st = out.stats;
            best_ns = best_ns.min(st.tiles_seconds * 1e9 / st.fragments.max(1) as f64);
            fragments = st.fragments;
        }
        let ratio = base.map_or(1.0, |b| best_ns / b);
        base.get_or_insert(best_ns);
        println!(
            "{name:>30}: {:>2} bands, frame {best:.3} s, {fragments} fragments, {best_ns:.1} ns/fragment ({ratio:.2}x one band)",
            tf.bands().len()
        );
    }
}
