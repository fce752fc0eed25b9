//! Frame benchmarks: the paper's scene (torus field on a 17³ lattice, Delaunay, 500×500) and
//! a seeded 1M-tet random Delaunay mesh at 1024×1024 (run with `TETCLOUD_BENCH_BIG=1`).
//! The visibility order is computed once outside the timed loop; the frame's own order time
//! is measured by `tetcloud render --timings`.

#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{criterion_group, criterion_main, Criterion};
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

fn setup(
    points: Vec<DVec3>,
    eye: DVec3,
    size: u32,
) -> (tetcloud_geom::TetMesh, Vec<f64>, Vec<u32>, Camera) {
    let tri = tetcloud_delaunay::triangulate(points).unwrap();
    let values: Vec<f64> = tri.mesh.points.iter().map(|&p| torus(p)).collect();
    let order = PowerSort::new(&tri.mesh)
        .unwrap()
        .order(&View::perspective(eye).unwrap(), SortDirection::FrontToBack)
        .unwrap()
        .cells;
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
    (tri.mesh, values, order, cam)
}

fn tf() -> TransferFunction {
    TransferFunction::new(
        vec![Band::new([0.1, 1.01], [1.0, 0.6, 0.25], [0.0, 1.0])],
        2.0,
        ColorMode::Constant,
    )
    .unwrap()
}

fn paper_scene(c: &mut Criterion) {
    let g: Vec<f64> = (0..17).map(|i| -1.0 + 2.0 * f64::from(i) / 16.0).collect();
    let mut pts = Vec::new();
    for &x in &g {
        for &y in &g {
            for &z in &g {
                pts.push(DVec3::new(x, y, z));
            }
        }
    }
    let eye = DVec3::new(0.729_322_346_201_107_5, -4.136_192_562_651_273, 2.6);
    let (mesh, values, order, cam) = setup(pts, eye, 500);
    let tf = tf();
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
    let eye = DVec3::new(0.73, -4.14, 2.6);
    let (mesh, values, order, cam) = setup(pts, eye, 1024);
    let tf = tf();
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
