//! Per-fragment cost of the default transfer function in both colour modes against one grey
//! band, on the render bench's big scene: a 1M-tet Delaunay mesh of 160k random points in
//! `[-1, 1]³` with the bench's torus field, 1024², the bench's eye (as
//! `crates/render/examples/frame_timing.rs big`).
//!
//! `cargo run --release -p tetcloud-cli --example default_tf_timing -- [runs]` prints, per
//! transfer function (the default's ramp with 1, 2, 4 and 8 bands in each colour mode, plus
//! the saturated top band), the band count, the median frame time over `runs` rounds (default
//! 5; order excluded; the cases interleaved in each round), the fragments and the median ns per
//! fragment of the tile phase (the renderer's `tiles_seconds / fragments`), and the ratio to
//! the one-band frame's.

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
    // Interleaved (every case once per round), so that the shared machine's load drifts over
    // all cases alike; the median per case is quoted.
    let mut frame_s = vec![Vec::new(); cases.len()];
    let mut ns = vec![Vec::new(); cases.len()];
    let mut fragments = vec![0u64; cases.len()];
    for _ in 0..runs {
        for (k, (_, tf)) in cases.iter().enumerate() {
            let look = Appearance {
                transfer: tf,
                surfaces: &surfaces,
                gradients: None,
            };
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
            frame_s[k].push(t.elapsed().as_secs_f64());
            let st = out.stats;
            ns[k].push(st.tiles_seconds * 1e9 / st.fragments.max(1) as f64);
            fragments[k] = st.fragments;
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let base = median(&mut ns[0].clone());
    for (k, (name, tf)) in cases.iter().enumerate() {
        let (frame, per) = (median(&mut frame_s[k]), median(&mut ns[k]));
        println!(
            "{name:>30}: {:>2} bands, frame {frame:.3} s, {} fragments, {per:.1} ns/fragment ({:.2}x one band)",
            tf.bands().len(),
            fragments[k],
            per / base
        );
    }
}
