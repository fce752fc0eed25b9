//! Triangulation time at 10³ … 10⁶ points, uniform and lattice (seeded inputs).
//! `cargo bench -p tetcloud-delaunay` (add `-- uniform/1000000` to pick one).
#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use rand::{Rng, SeedableRng};
use tetcloud_geom::DVec3;

fn uniform(n: usize) -> Vec<DVec3> {
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(12345);
    (0..n)
        .map(|_| DVec3::new(r.gen(), r.gen(), r.gen()))
        .collect()
}

fn lattice(n: usize) -> Vec<DVec3> {
    let s = (n as f64).cbrt().round() as usize;
    (0..s * s * s)
        .map(|i| DVec3::new((i % s) as f64, ((i / s) % s) as f64, (i / s / s) as f64))
        .collect()
}

fn bench(c: &mut Criterion) {
    for (name, make) in [
        ("uniform", uniform as fn(usize) -> Vec<DVec3>),
        ("lattice", lattice),
    ] {
        let mut group = c.benchmark_group(name);
        group.sampling_mode(SamplingMode::Flat);
        for n in [1_000usize, 10_000, 100_000, 1_000_000] {
            let pts = make(n);
            group.throughput(Throughput::Elements(pts.len() as u64));
            group.sample_size(if n >= 100_000 { 10 } else { 30 });
            group.bench_with_input(BenchmarkId::from_parameter(n), &pts, |b, pts| {
                b.iter(|| tetcloud_delaunay::triangulate(pts.clone()).expect("triangulate"));
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
