//! Quick wall-clock timing of the power sort and MPVO on a random Delaunay mesh, minimum over
//! repeated runs (the shared machine is noisy; criterion's means are not robust to that).
//!
//! `cargo run --release -p tetcloud-order --example order_timing -- [points] [repeats]`
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{simplex::circumsphere, DVec3};
use tetcloud_order::{CellMesh, Mpvo, PowerSort, SortAlgorithm, SortDirection};

fn min_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(155_000);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(15);
    let mut r = ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<DVec3> = (0..n)
        .map(|_| DVec3::new(r.gen(), r.gen(), r.gen()) * 2.0 - DVec3::ONE)
        .collect();
    let mesh = tetcloud_delaunay::triangulate(pts).expect("mesh").mesh;
    println!(
        "{} tets, {} rayon threads, min of {repeats}",
        mesh.num_tets(),
        rayon::current_num_threads()
    );
    let t = Instant::now();
    let sorter = PowerSort::new(&mesh).expect("valid");
    println!("prepare: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let views = common::timing_views();
    for alg in [SortAlgorithm::Radix, SortAlgorithm::ParallelComparison] {
        let s = sorter.clone().with_algorithm(alg);
        for (name, view) in &views {
            let stats = s
                .order(view, SortDirection::FrontToBack)
                .expect("acyclic")
                .stats;
            let ms = min_ms(repeats, || {
                std::hint::black_box(s.order(view, SortDirection::FrontToBack).expect("acyclic"));
            });
            println!("power {alg:?} {name}: {ms:.1} ms  {stats:?}");
        }
    }
    let spheres: Vec<(DVec3, f64)> = (0..mesh.num_tets())
        .map(|t| {
            let s = circumsphere(mesh.tet_points(t)).expect("non-flat");
            (s.center, s.radius_squared)
        })
        .collect();
    let eye = DVec3::new(3.0, 2.0, 2.5);
    let ms = min_ms(repeats, || {
        let keys: Vec<f64> = spheres
            .iter()
            .map(|(c, r2)| (eye - *c).length_squared() - r2)
            .collect();
        let mut idx: Vec<u32> = (0..keys.len() as u32).collect();
        idx.sort_unstable_by(|&a, &b| keys[a as usize].total_cmp(&keys[b as usize]));
        std::hint::black_box(idx);
    });
    println!("baseline keys + sort_unstable_by: {ms:.1} ms");
    let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
    let mpvo = Mpvo::new(&cells);
    for (name, view) in &views {
        let ms = min_ms(repeats, || {
            std::hint::black_box(
                mpvo.order(view, SortDirection::FrontToBack)
                    .expect("acyclic"),
            );
        });
        println!("mpvo tets {name}: {ms:.1} ms");
    }
}
