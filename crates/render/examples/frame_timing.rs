//! Times frames of the benchmark scenes without criterion, for quick A/B runs and for
//! `valgrind --tool=cachegrind` (collect only `render_with_progress`).
//!
//! `cargo run --release -p tetcloud-render --example frame_timing -- [paper|big|small] [runs]`
//! prints the minimum frame time over `runs` (default 20) and the frame's counters.
//! `SAMPLES=n` takes n×n rays per pixel. `CONTOUR=1` adds the bench's translucent lit contour surface at `f = 0.5` (vertex gradients
//! by least squares); `OUT=file.png` writes the last frame.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Instant;

use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{
    render_appearance, Appearance, Background, ColorMode, Contour, Light, RenderOptions, Surfaces,
    Transparency,
};

#[path = "../benches/common/scenes.rs"]
mod scenes;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = args.get(1).map_or("paper", String::as_str);
    let runs: usize = args.get(2).map_or(20, |s| s.parse().unwrap());
    let (pts, eye, size) = match scene {
        "big" => (scenes::random_points(), scenes::BIG_EYE, 1024),
        "small" => (scenes::lattice_points(9), scenes::PAPER_EYE, 200),
        _ => (scenes::lattice_points(17), scenes::PAPER_EYE, 500),
    };
    let (mesh, values) = scenes::mesh(pts);
    let sorter = PowerSort::new(&mesh).unwrap();
    let view = View::perspective(eye).unwrap();
    let (mut best_order, mut sorted) = (f64::INFINITY, None);
    // ORDER_RUNS=n: time the visibility order alone n times (for profiling it).
    let order_runs = std::env::var("ORDER_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(runs.max(1));
    for _ in 0..order_runs {
        let t = Instant::now();
        let o = sorter.order(&view, SortDirection::FrontToBack).unwrap();
        best_order = best_order.min(t.elapsed().as_secs_f64());
        sorted = Some(o);
    }
    let sorted = sorted.unwrap();
    println!("order: min {:.2} ms; {:?}", best_order * 1e3, sorted.stats);
    let order = sorted.cells;
    let cam = scenes::camera(eye, size);
    // MIXTURE=1: the mixture option (the general path, no depth runs).
    let mode = if std::env::var("MIXTURE").is_ok() {
        ColorMode::Mixture
    } else {
        ColorMode::Constant
    };
    // BANDS=n: n bands over [median, max] like the command line's default (a red-to-yellow
    // palette; colour ramps across each band with MIXTURE=1).
    let tf = match std::env::var("BANDS")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        Some(n) => scenes::palette_transfer(&values, n, mode),
        None => scenes::transfer(mode),
    };
    let mut opts = RenderOptions::default();
    if let Some(ts) = std::env::var("TILE").ok().and_then(|s| s.parse().ok()) {
        opts.tile_size = ts;
    }
    // SAMPLES=n: n×n rays per pixel.
    if let Some(n) = std::env::var("SAMPLES").ok().and_then(|s| s.parse().ok()) {
        opts.samples = n;
    }
    // FAST=1: the approximate mode, and its error against the exact mode.
    let contour = std::env::var("CONTOUR").is_ok();
    let surfaces = if contour {
        let mut c = Contour::new(0.5, [0.9, 0.9, 1.0], Transparency::Opacity(0.5));
        (c.ka, c.kd, c.ks, c.shininess) = (0.1, 0.7, 0.4, 40.0);
        let light = Light {
            direction: tetcloud_geom::DVec3::new(-1.0, -1.0, -2.0),
            color: [1.0; 3],
        };
        Surfaces::new(vec![c], vec![light], vec![], [0.0, 1.0]).unwrap()
    } else {
        Surfaces::none()
    };
    let gradients = contour.then(|| {
        tetcloud_gradient::vertex_gradients(
            &mesh,
            &values,
            match std::env::var("GRAD").as_deref() {
                Ok("average") => tetcloud_gradient::Estimator::Average,
                Ok("volume") => tetcloud_gradient::Estimator::VolumeWeighted,
                _ => tetcloud_gradient::Estimator::LeastSquares,
            },
        )
        .unwrap()
    });
    let look = Appearance {
        transfer: &tf,
        surfaces: &surfaces,
        gradients: gradients.as_deref(),
    };
    let render = |opts: &RenderOptions| {
        render_appearance(&mesh, &values, &order, &cam, &look, opts, None).unwrap()
    };
    let exact = (std::env::var("FAST").is_ok() && runs > 0).then(|| render(&opts));
    opts.fast = exact.is_some();
    if runs == 0 {
        return; // setup only: the baseline for instruction counts of one frame
    }
    let (mut best, mut best_setup, mut best_tiles) = (f64::INFINITY, 0.0, 0.0);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let out = render(&opts);
        let s = t.elapsed().as_secs_f64();
        if std::env::var("EACH").is_ok() {
            eprintln!(
                "frame {:.2} ms (tiles {:.2})",
                s * 1e3,
                out.stats.tiles_seconds * 1e3
            );
        }
        if s < best {
            best = s;
            best_setup = out.stats.setup_seconds;
            best_tiles = out.stats.tiles_seconds;
        }
        last = Some(out);
    }
    let out = last.unwrap();
    let st = out.stats;
    let mut sum = [0.0f64; 4];
    for j in 0..size {
        for i in 0..size {
            let c = out.image.rgba(i, j);
            for k in 0..4 {
                sum[k] += f64::from(c[k]);
            }
        }
    }
    println!(
        "{scene}: {} tets, {} transparent, {} outside, {} with layers, {} cell-tiles, {} fragments",
        st.cells,
        st.culled_transparent,
        st.culled_outside,
        st.layered_cells,
        st.cell_tiles,
        st.fragments
    );
    println!(
        "min frame {:.2} ms over {runs} runs (setup {:.2} ms, tiles {:.2} ms); {:.1} Mfrag/s",
        best * 1e3,
        best_setup * 1e3,
        best_tiles * 1e3,
        st.fragments as f64 / best / 1e6
    );
    println!("image sums {sum:?}");
    if let Ok(path) = std::env::var("OUT") {
        let png = out
            .image
            .to_png_bytes(&Background::Color([0.0; 3]))
            .unwrap();
        std::fs::write(&path, png).unwrap();
        println!("wrote {path}");
    }
    if let Some(exact) = exact {
        let (mut max, mut sq, mut n) = (0.0f64, 0.0f64, 0usize);
        for j in 0..size {
            for i in 0..size {
                let (a, b) = (out.image.rgba(i, j), exact.image.rgba(i, j));
                for k in 0..4 {
                    let d = f64::from(a[k]) - f64::from(b[k]);
                    max = max.max(d.abs());
                    sq += d * d;
                    n += 1;
                }
            }
        }
        println!(
            "fast vs exact (linear premultiplied RGBA, x255): max {:.2}, RMSE {:.3}",
            max * 255.0,
            (sq / n as f64).sqrt() * 255.0
        );
    }
}
