//! Wall-clock timing of the power sort on the Delaunay mesh of a lattice (every cube's eight
//! corners cospherical: ties everywhere), beside random points of about the same tet count,
//! minimum over repeated runs, with the time per million tets.
//!
//! `cargo run --release -p tetcloud-order --example order_lattice_timing -- [n] [repeats]`
//! (an n³ lattice; default 60, about 1.1M tets).
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_order::{PowerSort, SortDirection};

fn min_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn time(name: &str, mesh: &TetMesh, repeats: usize) -> f64 {
    let t = Instant::now();
    let sorter = PowerSort::new(mesh).expect("valid");
    let prepare = t.elapsed().as_secs_f64() * 1e3;
    let mut per_mtet = 0.0f64;
    for (view_name, view) in &common::timing_views() {
        // The views are around the unit cube's centre; lattices are scaled into [-1, 1]³ too.
        let stats = sorter
            .order(view, SortDirection::FrontToBack)
            .expect("acyclic")
            .stats;
        let ms = min_ms(repeats, || {
            std::hint::black_box(
                sorter
                    .order(view, SortDirection::FrontToBack)
                    .expect("acyclic"),
            );
        });
        let m = ms / (mesh.num_tets() as f64 / 1e6);
        per_mtet = per_mtet.max(m);
        println!("{name} {view_name}: {ms:.1} ms ({m:.1} ms per 1M tets)  {stats:?}");
    }
    println!(
        "{name}: {} tets, prepare {prepare:.1} ms, worst {per_mtet:.1} ms per 1M tets",
        mesh.num_tets()
    );
    per_mtet
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(60);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(7);
    println!(
        "{} rayon threads, min of {repeats}",
        rayon::current_num_threads()
    );
    let step = 2.0 / (n - 1) as f64;
    let lattice: Vec<DVec3> = (0..n * n * n)
        .map(|i| {
            DVec3::new((i % n) as f64, ((i / n) % n) as f64, (i / (n * n)) as f64) * step
                - DVec3::ONE
        })
        .collect();
    let lattice_mesh = tetcloud_delaunay::triangulate(lattice).expect("mesh").mesh;
    // Random points giving about as many tets (6.7 per point).
    let m = lattice_mesh.num_tets() * 10 / 67;
    let mut r = ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<DVec3> = (0..m)
        .map(|_| DVec3::new(r.gen(), r.gen(), r.gen()) * 2.0 - DVec3::ONE)
        .collect();
    let random_mesh = tetcloud_delaunay::triangulate(pts).expect("mesh").mesh;
    let random = time("random", &random_mesh, repeats);
    let lattice = time("lattice", &lattice_mesh, repeats);
    println!(
        "lattice / random per tet (worst view): {:.2}x",
        lattice / random
    );
}
