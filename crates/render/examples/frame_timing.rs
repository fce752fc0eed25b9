//! Times frames of the benchmark scenes without criterion, for quick A/B runs and for
//! `valgrind --tool=cachegrind` (collect only `render_with_progress`).
//!
//! `cargo run --release -p tetcloud-render --example frame_timing -- [paper|big|small] [runs]`
//! prints the minimum frame time over `runs` (default 20) and the frame's counters.

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::DVec3;
use tetcloud_order::{PowerSort, SortDirection, View};
use tetcloud_render::{
    render, Band, Camera, ColorMode, Projection, RenderOptions, TransferFunction,
};

fn torus(p: DVec3) -> f64 {
    let d2 = ((p.x * p.x + p.y * p.y).sqrt() - 0.5).powi(2) + p.z * p.z;
    (-d2 / 0.1).exp()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scene = args.get(1).map_or("paper", String::as_str);
    let runs: usize = args.get(2).map_or(20, |s| s.parse().unwrap());
    let (pts, eye, size) = match scene {
        "big" => {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let pts: Vec<DVec3> = (0..160_000)
                .map(|_| {
                    DVec3::new(
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    )
                })
                .collect();
            (pts, DVec3::new(0.73, -4.14, 2.6), 1024)
        }
        _ => {
            let n = if scene == "small" { 9 } else { 17 };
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
            let size = if scene == "small" { 200 } else { 500 };
            let eye = DVec3::new(0.729_322_346_201_107_5, -4.136_192_562_651_273, 2.6);
            (pts, eye, size)
        }
    };
    let tri = tetcloud_delaunay::triangulate(pts).unwrap();
    let mesh = tri.mesh;
    let values: Vec<f64> = mesh.points.iter().map(|&p| torus(p)).collect();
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
    let cam = Camera::new(
        eye,
        DVec3::ZERO,
        DVec3::Z,
        Projection::Perspective {
            fov_y_degrees: 30.0,
        },
        size,
        size,
    )
    .unwrap();
    let tf = TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        2.0,
        // MIXTURE=1: the mixture option (the general path, no depth runs).
        if std::env::var("MIXTURE").is_ok() {
            ColorMode::Mixture
        } else {
            ColorMode::Constant
        },
    )
    .unwrap();
    let mut opts = RenderOptions::default();
    if let Some(ts) = std::env::var("TILE").ok().and_then(|s| s.parse().ok()) {
        opts.tile_size = ts;
    }
    // FAST=1: the approximate mode, and its error against the exact mode.
    let exact = (std::env::var("FAST").is_ok() && runs > 0)
        .then(|| render(&mesh, &values, &order, &cam, &tf, &opts).unwrap());
    opts.fast = exact.is_some();
    if runs == 0 {
        return; // setup only: the baseline for instruction counts of one frame
    }
    let (mut best, mut best_setup, mut best_tiles) = (f64::INFINITY, 0.0, 0.0);
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        let out = render(&mesh, &values, &order, &cam, &tf, &opts).unwrap();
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
        "{scene}: {} tets, {} transparent, {} outside, {} cell-tiles, {} fragments",
        st.cells, st.culled_transparent, st.culled_outside, st.cell_tiles, st.fragments
    );
    println!(
        "min frame {:.2} ms over {runs} runs (setup {:.2} ms, tiles {:.2} ms); {:.1} Mfrag/s",
        best * 1e3,
        best_setup * 1e3,
        best_tiles * 1e3,
        st.fragments as f64 / best / 1e6
    );
    println!("image sums {sum:?}");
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
