//! Which vertex-gradient estimator gives the best contour normals: the angular error of the
//! shading normal on a sphere field over random Delaunay points, measured where the renderer
//! uses it — at points of the contour surface, with the vertex gradients interpolated
//! barycentrically inside the tetrahedron that holds the point (as `tetcloud-render` does).
//! The test prints the table quoted in the crate docs.

#![allow(missing_docs, clippy::unwrap_used)]

use rand::Rng;
use tetcloud_geom::{simplex::barycentric, DVec3, TetMesh};
use tetcloud_gradient::{vertex_gradients, Estimator};

/// Mean, 95th-percentile and largest angle (degrees) between the interpolated gradient and the true
/// sphere normal at `samples` random points of the level set `|p| = r` of the piecewise-linear
/// field (each point found on a random tetrahedron edge that crosses the level).
fn contour_normal_errors(mesh: &TetMesh, gradients: &[DVec3], r: f64) -> (f64, f64, f64) {
    let values: Vec<f64> = mesh.points.iter().map(|p| p.length()).collect();
    let mut angles = Vec::new();
    for (t, tet) in mesh.tets.iter().enumerate() {
        let f = tet.map(|v| values[v as usize]);
        let (lo, hi) = f
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if !(lo < r && r <= hi) {
            continue;
        }
        // The centroid of the contour polygon's corners: a point of the PL surface inside t.
        let p = mesh.tet_points(t);
        let (mut sum, mut n) = (DVec3::ZERO, 0.0);
        for a in 0..4 {
            for b in a + 1..4 {
                if (f[a] < r) != (f[b] < r) {
                    let s = (r - f[a]) / (f[b] - f[a]);
                    sum += p[a] + s * (p[b] - p[a]);
                    n += 1.0;
                }
            }
        }
        let x = sum / n;
        let Some(l) = barycentric(p, x) else { continue };
        let g: DVec3 = (0..4).map(|k| l[k] * gradients[tet[k] as usize]).sum();
        let truth = x.normalize();
        let cos = (g.normalize().dot(truth)).clamp(-1.0, 1.0);
        angles.push(cos.acos().to_degrees());
    }
    angles.sort_by(f64::total_cmp);
    let mean = angles.iter().sum::<f64>() / angles.len() as f64;
    let p95 = angles[(angles.len() as f64 * 0.95) as usize];
    (mean, p95, angles[angles.len() - 1])
}

/// The point sets: uniform random in a cube, and a lattice jittered by 1e-6 of its spacing
/// (Delaunay full of slivers).
fn point_sets() -> Vec<(String, Vec<DVec3>)> {
    let mut sets = Vec::new();
    for (n, seed) in [(4_000usize, 1u64), (32_000, 2)] {
        let mut rng = tetcloud_testkit::rng(seed);
        let pts = (0..n)
            .map(|_| {
                DVec3::new(
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                )
            })
            .collect();
        sets.push((format!("{n} uniform"), pts));
    }
    let mut rng = tetcloud_testkit::rng(3);
    let m = 21;
    let h = 2.0 / (m - 1) as f64;
    let mut pts = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                let jitter = DVec3::new(
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                ) * (1e-6 * h);
                pts.push(
                    DVec3::new(
                        -1.0 + h * i as f64,
                        -1.0 + h * j as f64,
                        -1.0 + h * k as f64,
                    ) + jitter,
                );
            }
        }
    }
    sets.push((format!("{} lattice, jitter 1e-6", m * m * m), pts));
    sets
}

#[test]
fn the_default_estimator_gives_the_best_contour_normals() {
    println!("| points | estimator | mean angle (deg) | 95th percentile | max |");
    println!("|---|---|---|---|---|");
    let mut score = std::collections::HashMap::new();
    for (name, pts) in point_sets() {
        let mesh = tetcloud_delaunay::triangulate(pts).unwrap().mesh;
        let values: Vec<f64> = mesh.points.iter().map(|p| p.length()).collect();
        for e in [
            Estimator::Average,
            Estimator::VolumeWeighted,
            Estimator::LeastSquares,
        ] {
            let g = vertex_gradients(&mesh, &values, e).unwrap();
            let (mean, p95, max) = contour_normal_errors(&mesh, &g, 0.5);
            println!("| {name} | {e:?} | {mean:.2} | {p95:.2} | {max:.1} |");
            let s: &mut [f64; 2] = score.entry(e).or_insert([0.0; 2]);
            *s = [s[0].max(mean), s[1].max(p95)];
        }
    }
    // No estimator wins everywhere: the plain average is best on uniform points and useless
    // next to slivers, volume weighting the reverse. The default must be the one whose worst
    // case over these point sets is best, for the mean and for the 95th percentile.
    for k in 0..2 {
        let best = score
            .iter()
            .min_by(|a, b| a.1[k].total_cmp(&b.1[k]))
            .map(|(e, _)| *e);
        assert_eq!(best, Some(Estimator::default()), "statistic {k}: {score:?}");
    }
}
