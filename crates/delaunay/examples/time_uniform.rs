//! Times the triangulation of uniform random points: `cargo run --release --example
//! time_uniform -- 1000000`.

use rand::{Rng, SeedableRng};
use tetcloud_geom::DVec3;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let kind = std::env::args().nth(2).unwrap_or_else(|| "uniform".into());
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let pts: Vec<DVec3> = if kind == "lattice" {
        let s = (n as f64).cbrt().round() as usize;
        (0..s * s * s)
            .map(|i| DVec3::new((i % s) as f64, ((i / s) % s) as f64, (i / s / s) as f64))
            .collect()
    } else {
        (0..n)
            .map(|_| DVec3::new(r.gen(), r.gen(), r.gen()))
            .collect()
    };
    let t = std::time::Instant::now();
    let tri = tetcloud_delaunay::triangulate(pts).expect("triangulate");
    println!(
        "{} points, {} tets: sort {:.3} s, insert {:.3} s, total {:.3} s",
        tri.mesh.num_vertices(),
        tri.mesh.num_tets(),
        tri.sort_time.as_secs_f64(),
        tri.insert_time.as_secs_f64(),
        t.elapsed().as_secs_f64()
    );
}
