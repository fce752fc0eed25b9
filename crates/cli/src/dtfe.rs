//! Density from the points alone: the Delaunay Tessellation Field Estimator (DTFE; Schaap &
//! van de Weygaert 2000, *A&A* 363, L29).
//!
//! Every point carries unit mass. The density at a vertex is `(D + 1) / V*` with `D = 3` and
//! `V*` the volume of its *star* (the tetrahedra around it); linear interpolation inside each
//! tetrahedron then conserves mass exactly: `∫ρ dV = Σ_t V_t·mean(ρ at its vertices) =
//! Σ_v ρ_v·V*_v / 4 = N`.
//!
//! **Hull vertices.** A vertex on the convex hull has only part of a star, so the plain
//! estimate overstates its density (by about 1.5× on the hull of uniform points: twice the solid-angle estimate below).
//! Extrapolating the star by the solid angle the mesh fills around the vertex (`4π/Ω`)
//! overshoots the other way (about 0.73×: hull triangles are larger than interior ones, as
//! no points outside cut them). So a hull vertex takes the mean of the densities of its
//! interior neighbours along mesh edges (an edge counted once per tetrahedron that holds it);
//! a hull vertex with no interior neighbour (a mesh with no interior vertex, a hull corner
//! cut off by its hull neighbours) keeps the solid-angle estimate `Ω/(π·V*)`. The tests
//! check uniform points: hull and interior medians agree to within 25%. Mass is then no
//! longer conserved exactly near the hull (the test: within 2% for 20,000 points).
//!
//! **Duplicates.** The loader merges exact duplicates (and near ones with `--merge-tolerance`)
//! into one point, which then counts once: a merged point's mass is 1, not the number of rows.
//!
//! **Units.** The densities are per unit volume of the world (shown) coordinates; the caller
//! converts them to data units when the view rescaled the axes.

use tetcloud_geom::{simplex::solid_angle, TetMesh, NO_NEIGHBOR};

/// The DTFE density at every vertex of `mesh` (module doc), in vertex order.
#[must_use]
pub fn density(mesh: &TetMesh) -> Vec<f64> {
    let n = mesh.num_vertices();
    let mut star = vec![0.0f64; n];
    let mut angle = vec![0.0f64; n];
    let mut on_hull = vec![false; n];
    for (t, tet) in mesh.tets.iter().enumerate() {
        let p = mesh.tet_points(t);
        let v = mesh.tet_volume(t).abs();
        for (k, &vertex) in tet.iter().enumerate() {
            star[vertex as usize] += v;
            angle[vertex as usize] += solid_angle(p, k);
        }
        for (f, &nb) in mesh.neighbors[t].iter().enumerate() {
            if nb == NO_NEIGHBOR {
                for (k, &vertex) in tet.iter().enumerate() {
                    if k != f {
                        on_hull[vertex as usize] = true;
                    }
                }
            }
        }
    }
    // 4/V* inside; Ω/(π·V*) = 4·(Ω/4π)/V* on the hull, until replaced below.
    let mut rho: Vec<f64> = (0..n)
        .map(|i| {
            if star[i] <= 0.0 {
                0.0
            } else if on_hull[i] {
                angle[i] / (std::f64::consts::PI * star[i])
            } else {
                4.0 / star[i]
            }
        })
        .collect();
    let mut sum = vec![0.0f64; n];
    let mut count = vec![0u32; n];
    for tet in &mesh.tets {
        for &a in tet {
            for &b in tet {
                let (a, b) = (a as usize, b as usize);
                if on_hull[a] && !on_hull[b] {
                    sum[a] += rho[b];
                    count[a] += 1;
                }
            }
        }
    }
    for i in 0..n {
        if count[i] > 0 {
            rho[i] = sum[i] / f64::from(count[i]);
        }
    }
    rho
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use tetcloud_geom::DVec3;

    fn mesh_of(points: Vec<DVec3>) -> (TetMesh, Vec<DVec3>) {
        let tri = tetcloud_delaunay::triangulate(points).unwrap();
        let pts = tri.mesh.points.clone();
        (tri.mesh, pts)
    }

    #[test]
    fn uniform_points_have_density_n() {
        let n = 20_000;
        let mut rng = ChaCha8Rng::seed_from_u64(2000);
        let pts: Vec<DVec3> = (0..n)
            .map(|_| DVec3::new(rng.gen(), rng.gen(), rng.gen()))
            .collect();
        let (mesh, pts) = mesh_of(pts);
        let rho = density(&mesh);
        let inner = |p: &DVec3| p.min_element() > 0.1 && p.max_element() < 0.9;
        // The mean density of the field over the cells away from the hull (mass over volume
        // of the interpolated field there).
        let (mut mass, mut volume) = (0.0, 0.0);
        for t in 0..mesh.num_tets() {
            if mesh.tet_points(t).iter().all(inner) {
                let v = mesh.tet_volume(t).abs();
                mass += v * mesh.tets[t].iter().map(|&k| rho[k as usize]).sum::<f64>() / 4.0;
                volume += v;
            }
        }
        let rel = mass / volume / n as f64 - 1.0;
        assert!(
            rel.abs() < 0.03,
            "interior mean density {} vs N = {n} ({rel:+.3})",
            mass / volume
        );
        // Hull vertices take their interior neighbours' densities: their median is near the
        // interior vertices' median, not 1.5 times it.
        let median = |keep: &dyn Fn(&DVec3) -> bool| {
            let mut v: Vec<f64> = pts
                .iter()
                .zip(&rho)
                .filter(|(p, _)| keep(p))
                .map(|(_, &r)| r)
                .collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let hull = |p: &DVec3| p.min_element() < 0.01 || p.max_element() > 0.99;
        let ratio = median(&hull) / median(&inner);
        assert!(
            (0.8..1.25).contains(&ratio),
            "hull / interior medians {ratio}"
        );
        // The whole field's mass is N (exactly, up to rounding).
        let total: f64 = (0..mesh.num_tets())
            .map(|t| {
                let m: f64 = mesh.tets[t].iter().map(|&v| rho[v as usize]).sum::<f64>() / 4.0;
                m * mesh.tet_volume(t).abs()
            })
            .sum();
        assert!((total / n as f64 - 1.0).abs() < 0.02, "mass {total}");
    }

    #[test]
    fn twice_the_points_show_twice_the_density() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut pts = Vec::new();
        // 6000 points in x < 0.5, 12000 in x > 0.5.
        for k in 0..18_000 {
            let x: f64 = rng.gen::<f64>() * 0.5 + if k < 6000 { 0.0 } else { 0.5 };
            pts.push(DVec3::new(x, rng.gen(), rng.gen()));
        }
        let (mesh, pts) = mesh_of(pts);
        let rho = density(&mesh);
        let median_in = |x0: f64, x1: f64| {
            let mut v: Vec<f64> = pts
                .iter()
                .zip(&rho)
                .filter(|(p, _)| {
                    p.x > x0 && p.x < x1 && p.y > 0.1 && p.y < 0.9 && p.z > 0.1 && p.z < 0.9
                })
                .map(|(_, &r)| r)
                .collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (sparse, dense) = (median_in(0.1, 0.4), median_in(0.6, 0.9));
        let ratio = dense / sparse;
        assert!((ratio - 2.0).abs() < 0.1, "{dense} / {sparse} = {ratio}");
    }
}
