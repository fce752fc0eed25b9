//! One isovalue from a ~1M-tetrahedron Delaunay mesh (160k uniform points in a cube, the
//! distance field of a sphere of radius 0.5 about a point near the centre): the whole
//! extraction with the default gradient estimator, the extraction with the vertex gradients
//! given, and the gradients alone for reference.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use tetcloud_geom::DVec3;
use tetcloud_gradient::{vertex_gradients, Estimator};
use tetcloud_isosurface::{Isosurface, Ties};

fn bench(c: &mut Criterion) {
    let points = tetcloud_testkit::random_points(160, 160_000, 1.0, DVec3::ZERO);
    let mesh = tetcloud_delaunay::triangulate(points)
        .expect("triangulable")
        .mesh;
    let centre = DVec3::new(0.0131, -0.0207, 0.0073);
    let f: Vec<f64> = mesh.points.iter().map(|p| (*p - centre).length()).collect();
    let gradients = vertex_gradients(&mesh, &f, Estimator::default()).expect("valid");
    let s = Isosurface::extract(&mesh, &f, &[0.5]).expect("valid");
    eprintln!(
        "{} tets -> {} triangles, {} vertices",
        mesh.num_tets(),
        s.num_triangles(),
        s.num_vertices()
    );
    let mut g = c.benchmark_group("isosurface_1M_tets");
    g.sample_size(20).measurement_time(Duration::from_secs(5));
    g.bench_function("extract (with LeastSquares gradients)", |b| {
        b.iter(|| Isosurface::extract(black_box(&mesh), black_box(&f), &[0.5]).expect("valid"))
    });
    g.bench_function("extract (gradients given)", |b| {
        b.iter(|| {
            Isosurface::extract_with_gradients(
                black_box(&mesh),
                black_box(&f),
                &[0.5],
                &gradients,
                Ties::Collapse,
            )
            .expect("valid")
        })
    });
    g.bench_function("vertex gradients alone", |b| {
        b.iter(|| vertex_gradients(black_box(&mesh), black_box(&f), Estimator::default()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
