//! Frame benchmarks: the paper's scene (torus field on a 17³ lattice, Delaunay, 500×500) and
//! a seeded 1M-tet random Delaunay mesh at 1024×1024 (run with `TETCLOUD_BENCH_BIG=1`).
//! The visibility order is computed once outside the timed loop; the frame's own order time
//! is measured by `tetcloud render --timings`.

#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use tetcloud_render::{render, ColorMode, RenderOptions, TransferFunction};

#[path = "common/scenes.rs"]
mod scenes;

fn paper_scene(c: &mut Criterion) {
    let (mesh, values) = scenes::mesh(scenes::lattice_points(17));
    let order = scenes::order(&mesh, scenes::PAPER_EYE);
    let cam = scenes::camera(scenes::PAPER_EYE, 500);
    let tf = scenes::transfer(ColorMode::Constant);
    let opts = RenderOptions::default();
    let st = render(&mesh, &values, &order, &cam, &tf, &opts)
        .unwrap()
        .stats;
    eprintln!(
        "paper scene: {} tets, {} drawn, {} fragments",
        st.cells,
        st.cells - st.culled_transparent - st.culled_outside,
        st.fragments
    );
    c.bench_function("torus17_500x500", |b| {
        b.iter(|| render(&mesh, &values, &order, &cam, &tf, &opts).unwrap())
    });
    let fast = RenderOptions { fast: true, ..opts };
    c.bench_function("torus17_500x500_fast", |b| {
        b.iter(|| render(&mesh, &values, &order, &cam, &tf, &fast).unwrap())
    });
    let mixture =
        TransferFunction::new(tf.bands().to_vec(), tf.density_scale(), ColorMode::Mixture).unwrap();
    c.bench_function("torus17_500x500_mixture", |b| {
        b.iter(|| render(&mesh, &values, &order, &cam, &mixture, &opts).unwrap())
    });
}

fn big_scene(c: &mut Criterion) {
    if std::env::var_os("TETCLOUD_BENCH_BIG").is_none() {
        return;
    }
    let (mesh, values) = scenes::mesh(scenes::random_points());
    let order = scenes::order(&mesh, scenes::BIG_EYE);
    let cam = scenes::camera(scenes::BIG_EYE, 1024);
    let tf = scenes::transfer(ColorMode::Constant);
    let opts = RenderOptions::default();
    let st = render(&mesh, &values, &order, &cam, &tf, &opts)
        .unwrap()
        .stats;
    eprintln!("big scene: {} tets, {} fragments", st.cells, st.fragments);
    let mut g = c.benchmark_group("big");
    g.sample_size(10);
    g.bench_function("random_1m_tets_1024", |b| {
        b.iter(|| render(&mesh, &values, &order, &cam, &tf, &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, paper_scene, big_scene);
criterion_main!(benches);
