//! Times isosurface extraction (level 0.5) on a Delaunay mesh of seeded uniform points in
//! `[-1, 1]³` with the distance to a point near the centre as the value, or on a `.vtu` file
//! written by `tetcloud mesh`:
//! `cargo run --release -p tetcloud-isosurface --example extract_timing -- [POINTS|MESH.vtu] [RUNS]`
//! (default 160000 points, about 1M tetrahedra, and 5 runs; prints the minimum of each, in
//! one process after a first untimed run, as `benches/vtk_contour.py` times VTK).
#![allow(missing_docs)]

use std::time::Instant;

use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_gradient::{vertex_gradients, Estimator};
use tetcloud_isosurface::{Isosurface, Ties};

fn main() {
    let mut args = std::env::args().skip(1);
    let source = args.next().unwrap_or_else(|| "160000".to_owned());
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let (mesh, f) = if let Ok(n) = source.parse::<usize>() {
        let points = tetcloud_testkit::random_points(160, n, 1.0, DVec3::ZERO);
        let mesh = tetcloud_delaunay::triangulate(points)
            .expect("triangulable")
            .mesh;
        let centre = DVec3::new(0.0131, -0.0207, 0.0073);
        let f: Vec<f64> = mesh.points.iter().map(|p| (*p - centre).length()).collect();
        (mesh, f)
    } else {
        let grid = tetcloud_io::vtk::read_vtu(std::path::Path::new(&source)).expect("a .vtu file");
        (TetMesh::from_tets(grid.points, grid.tets), grid.values)
    };
    let time = |what: &str, run: &mut dyn FnMut()| {
        run();
        let mut best = f64::INFINITY;
        for _ in 0..runs {
            let t = Instant::now();
            run();
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("{what}: {:.2} ms", best * 1e3);
    };
    println!("{} points, {} tets", mesh.num_vertices(), mesh.num_tets());
    // `EXTRACT_ONLY=1`: time only the whole extraction (for profiling).
    if std::env::var_os("EXTRACT_ONLY").is_some() {
        time("extract (default estimator)", &mut || {
            std::hint::black_box(Isosurface::extract(&mesh, &f, &[0.5]).expect("valid"));
        });
        return;
    }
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
