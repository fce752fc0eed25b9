//! Gradients on ~1M tetrahedra (a 55³ Kuhn lattice, 998k tets): per-tet gradients and each
//! vertex estimator.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
use tetcloud_gradient::{tet_gradients, vertex_gradients, Estimator};

fn lattice(n: usize) -> TetMesh {
    let mut points = Vec::new();
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                points.push(DVec3::new(i as f64, j as f64, k as f64) / n as f64 * 3.2 - 1.6);
            }
        }
    }
    let v = |c: [usize; 3]| (c[0] + (n + 1) * (c[1] + (n + 1) * c[2])) as u32;
    let mut tets = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                for p in [
                    [0, 1, 2],
                    [0, 2, 1],
                    [1, 0, 2],
                    [1, 2, 0],
                    [2, 0, 1],
                    [2, 1, 0],
                ] {
                    let mut c = [i, j, k];
                    let mut t = [v(c); 4];
                    for (s, &a) in p.iter().enumerate() {
                        c[a] += 1;
                        t[s + 1] = v(c);
                    }
                    tets.push(t);
                }
            }
        }
    }
    let neighbors = vec![[NO_NEIGHBOR; 4]; tets.len()];
    TetMesh {
        points,
        tets,
        neighbors,
    }
}

fn bench(c: &mut Criterion) {
    let mesh = lattice(55);
    let f: Vec<f64> = mesh
        .points
        .iter()
        .map(|p| {
            let rho = (p.x * p.x + p.y * p.y).sqrt();
            (-((rho - 1.0).powi(2) + p.z * p.z) / 0.1225).exp()
        })
        .collect();
    let mut g = c.benchmark_group("gradient_1M_tets");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    g.bench_function("tet_gradients", |b| {
        b.iter(|| tet_gradients(black_box(&mesh), black_box(&f)).expect("valid"))
    });
    for e in [
        Estimator::Average,
        Estimator::VolumeWeighted,
        Estimator::LeastSquares,
    ] {
        g.bench_function(format!("vertex_gradients {e:?}"), |b| {
            b.iter(|| vertex_gradients(black_box(&mesh), black_box(&f), e).expect("valid"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
