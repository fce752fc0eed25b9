//! Visibility ordering of ~1M cells: the power sort (keys with error bounds + sort + exact
//! check of the faces the keys cannot vouch for + repair) with both sort algorithms, a plain
//! `sort_unstable_by` baseline on the same keys, and MPVO on tets and on a 100³ hexahedral
//! grid. Measured numbers are in the crate docs; under a noisy shared machine the minimum of
//! `examples/order_timing.rs` is the steadier figure.
#![allow(missing_docs)]

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use tetcloud_geom::{simplex::circumsphere, DVec3};
use tetcloud_order::{CellMesh, Mpvo, PowerSort, SortAlgorithm, SortDirection, View};

fn bench(c: &mut Criterion) {
    // ~155k random points give ~1M Delaunay tets.
    let n_points: usize = std::env::var("ORDER_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(155_000);
    let pts = common::random_points(1, n_points, 1.0, DVec3::ZERO);
    let mesh = tetcloud_delaunay::triangulate(pts).expect("mesh").mesh;
    eprintln!("delaunay mesh: {} tets", mesh.num_tets());
    let views = common::timing_views();
    let mut g = c.benchmark_group("order_1M_tets");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    g.bench_function("prepare (circumspheres, adjacency check)", |b| {
        b.iter(|| PowerSort::new(black_box(&mesh)).expect("valid"))
    });
    for alg in [SortAlgorithm::Radix, SortAlgorithm::ParallelComparison] {
        let sorter = PowerSort::new(&mesh).expect("valid").with_algorithm(alg);
        for (name, view) in &views {
            let o = sorter
                .order(view, SortDirection::FrontToBack)
                .expect("acyclic");
            eprintln!("{alg:?} {name}: {:?}", o.stats);
            g.bench_function(format!("power key+sort+verify {alg:?} {name}"), |b| {
                b.iter(|| {
                    sorter
                        .order(black_box(view), SortDirection::FrontToBack)
                        .expect("acyclic")
                })
            });
        }
    }
    // Baseline: g keys computed plainly, then one sequential sort_unstable_by.
    let spheres: Vec<(DVec3, f64)> = (0..mesh.num_tets())
        .map(|t| {
            let s = circumsphere(mesh.tet_points(t)).expect("non-flat");
            (s.center, s.radius_squared)
        })
        .collect();
    let eye = DVec3::new(3.0, 2.0, 2.5);
    g.bench_function("baseline keys + sort_unstable_by outside", |b| {
        b.iter(|| {
            let keys: Vec<f64> = spheres
                .iter()
                .map(|(c, r2)| (eye - *c).length_squared() - r2)
                .collect();
            let mut idx: Vec<u32> = (0..keys.len() as u32).collect();
            idx.sort_unstable_by(|&a, &b| keys[a as usize].total_cmp(&keys[b as usize]));
            black_box(idx)
        })
    });
    let cells = CellMesh::from_tet_mesh(&mesh).expect("cells");
    let mpvo = Mpvo::new(&cells);
    for (name, view) in &views {
        g.bench_function(format!("mpvo tets {name}"), |b| {
            b.iter(|| {
                mpvo.order(black_box(view), SortDirection::FrontToBack)
                    .expect("acyclic")
            })
        });
    }
    drop(g);

    let mut g = c.benchmark_group("order_1M_hexes");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    let dims = [101, 101, 101];
    let mut gp = Vec::with_capacity(101 * 101 * 101);
    for k in 0..101 {
        for j in 0..101 {
            for i in 0..101 {
                gp.push(DVec3::new(i as f64, j as f64, k as f64) * 0.01);
            }
        }
    }
    let grid = CellMesh::hex_grid(dims, gp).expect("grid");
    let mpvo = Mpvo::new(&grid);
    for (name, view) in [
        (
            "outside",
            View::Perspective {
                eye: DVec3::new(3.0, 2.0, 2.5),
            },
        ),
        (
            "inside",
            View::Perspective {
                eye: DVec3::new(0.505, 0.31, 0.77),
            },
        ),
    ] {
        g.bench_function(format!("mpvo hex {name}"), |b| {
            b.iter(|| {
                mpvo.order(black_box(&view), SortDirection::FrontToBack)
                    .expect("acyclic")
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
