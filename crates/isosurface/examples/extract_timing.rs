//! Times isosurface extraction on a Delaunay mesh of seeded uniform points, phase by phase:
//! `cargo run --release -p tetcloud-isosurface --example extract_timing -- [POINTS] [RUNS]`
//! (default 160000 points, about 1M tetrahedra, and 5 runs; prints the minimum of each).
#![allow(missing_docs)]

use std::time::Instant;

use tetcloud_geom::DVec3;
use tetcloud_gradient::{vertex_gradients, Estimator};
use tetcloud_isosurface::{Isosurface, Ties};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(160_000);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let points = tetcloud_testkit::random_points(160, n, 1.0, DVec3::ZERO);
    let mesh = tetcloud_delaunay::triangulate(points)
        .expect("triangulable")
        .mesh;
    let centre = DVec3::new(0.0131, -0.0207, 0.0073);
    let f: Vec<f64> = mesh.points.iter().map(|p| (*p - centre).length()).collect();
    let time = |what: &str, run: &mut dyn FnMut()| {
        let mut best = f64::INFINITY;
        for _ in 0..runs {
            let t = Instant::now();
            run();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{what}: {:.2} ms", best * 1e3);
    };
    println!("{} points, {} tets", mesh.num_vertices(), mesh.num_tets());
    for e in [Estimator::LeastSquares, Estimator::Average] {
        time(&format!("vertex gradients ({e:?})"), &mut || {
            std::hint::black_box(vertex_gradients(&mesh, &f, e).expect("valid"));
        });
    }
    let g = vertex_gradients(&mesh, &f, Estimator::default()).expect("valid");
    time("extract, gradients given", &mut || {
        std::hint::black_box(
            Isosurface::extract_with_gradients(&mesh, &f, &[0.5], &g, Ties::Collapse)
                .expect("valid"),
        );
    });
    time("extract (default estimator)", &mut || {
        std::hint::black_box(Isosurface::extract(&mesh, &f, &[0.5]).expect("valid"));
    });
    let s = Isosurface::extract(&mesh, &f, &[0.5]).expect("valid");
    println!(
        "{} triangles, {} vertices",
        s.num_triangles(),
        s.num_vertices()
    );
}
