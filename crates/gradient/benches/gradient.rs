//! Gradients on ~1M tetrahedra (a 55³ Kuhn lattice, 998k tets): per-tet gradients and each
//! vertex estimator.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_gradient::{tet_gradients, vertex_gradients, Estimator};

fn lattice(n: usize) -> TetMesh {
    let h = 3.2 / n as f64;
    tetcloud_geom::lattice::kuhn_lattice([n; 3], DVec3::splat(h), DVec3::splat(-1.6))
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
