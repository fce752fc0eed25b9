//! Property tests: the validators on random and degenerate point sets, brute-force empty
//! spheres on small sets, and insertion-order independence in general position.

use proptest::prelude::*;
use proptest::test_runner::Config;
use rand::Rng;
use tetcloud_delaunay::{
    check_delaunay, check_topology, triangulate, DelaunayError, Triangulation,
};
use tetcloud_geom::{insphere, DVec3, SphereSide};

/// Seeded and CI-sized by default; `TETCLOUD_SOAK_CASES=N` and `TETCLOUD_SOAK_SEED=S` run a
/// longer soak with another seed.
fn config(cases: u32) -> Config {
    tetcloud_testkit::proptest_config(cases, 0x7e7c_10d0)
}

use tetcloud_testkit::rng;

/// `n` points uniform in the unit cube.
fn uniform(n: usize, seed: u64) -> Vec<DVec3> {
    tetcloud_testkit::random_points(seed, n, 0.5, DVec3::splat(0.5))
}

fn lattice(nx: usize, ny: usize, nz: usize, jitter: f64, seed: u64) -> Vec<DVec3> {
    let mut r = rng(seed);
    let mut pts = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let p = DVec3::new(i as f64, j as f64, k as f64);
                let d = DVec3::new(
                    r.gen_range(-1.0..1.0),
                    r.gen_range(-1.0..1.0),
                    r.gen_range(-1.0..1.0),
                );
                pts.push(p + d * jitter);
            }
        }
    }
    pts
}

/// `n` points on the unit sphere (rounded, so nearly cospherical).
fn sphere(n: usize, seed: u64) -> Vec<DVec3> {
    tetcloud_testkit::sphere_points(seed, n, 1.0)
}

/// Exactly cospherical points: integer solutions of x² + y² + z² = 25·k².
fn integer_sphere(r2: i64) -> Vec<DVec3> {
    let r = (r2 as f64).sqrt() as i64 + 1;
    let mut pts = Vec::new();
    for x in -r..=r {
        for y in -r..=r {
            for z in -r..=r {
                if x * x + y * y + z * z == r2 {
                    pts.push(DVec3::new(x as f64, y as f64, z as f64));
                }
            }
        }
    }
    pts
}

fn slabs(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = rng(seed);
    (0..n)
        .map(|i| DVec3::new(r.gen(), r.gen(), if i % 2 == 0 { 0.0 } else { 1.0 }))
        .collect()
}

fn clusters(n: usize, seed: u64) -> Vec<DVec3> {
    let mut r = rng(seed);
    let centres: Vec<DVec3> = (0..5)
        .map(|_| DVec3::new(r.gen(), r.gen(), r.gen()) * 100.0)
        .collect();
    (0..n)
        .map(|i| {
            let d = DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            );
            centres[i % 5] + d * 1e-3
        })
        .collect()
}

fn validate(pts: &[DVec3]) -> Triangulation {
    let tri = triangulate(pts.to_vec()).expect("triangulation");
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("delaunay");
    assert_eq!(tri.mesh.num_vertices() + tri.duplicates.len(), pts.len());
    for (v, &i) in tri.input_index.iter().enumerate() {
        assert_eq!(tri.mesh.points[v], pts[i as usize]);
    }
    tri
}

/// No input point strictly inside any circumsphere, by brute force over all pairs.
fn brute_force_empty_spheres(tri: &Triangulation, pts: &[DVec3]) {
    for t in 0..tri.mesh.num_tets() {
        let p = tri.mesh.tet_points(t);
        for &q in pts {
            assert_ne!(
                insphere(p[0], p[1], p[2], p[3], q),
                SphereSide::Inside,
                "tet {t}"
            );
        }
    }
}

/// The tetrahedra as sorted sets of input indices, for comparing triangulations.
fn tet_set(tri: &Triangulation) -> Vec<[u32; 4]> {
    let mut s: Vec<[u32; 4]> = tri
        .mesh
        .tets
        .iter()
        .map(|t| {
            let mut v = t.map(|w| tri.input_index[w as usize]);
            v.sort_unstable();
            v
        })
        .collect();
    s.sort_unstable();
    s
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn uniform_points(n in 4usize..400, seed in any::<u64>()) {
        let pts = uniform(n, seed);
        let tri = validate(&pts);
        brute_force_empty_spheres(&tri, &pts);
    }

    #[test]
    fn lattices_with_and_without_jitter(nx in 2usize..7, ny in 2usize..7, nz in 2usize..7,
                                        jitter in prop_oneof![Just(0.0), Just(1e-12), 0.0..0.3],
                                        seed in any::<u64>()) {
        let pts = lattice(nx, ny, nz, jitter, seed);
        let tri = validate(&pts);
        brute_force_empty_spheres(&tri, &pts);
    }

    #[test]
    fn points_on_a_sphere(n in 5usize..300, seed in any::<u64>()) {
        validate(&sphere(n, seed));
    }

    #[test]
    fn coplanar_slabs(n in 6usize..300, seed in any::<u64>()) {
        validate(&slabs(n, seed));
    }

    #[test]
    fn clustered_points(n in 10usize..400, seed in any::<u64>()) {
        validate(&clusters(n, seed));
    }

    #[test]
    fn duplicates_are_skipped_and_reported(n in 4usize..200, dups in 1usize..50, seed in any::<u64>()) {
        let mut pts = uniform(n, seed);
        let mut r = rng(seed ^ 1);
        for _ in 0..dups {
            let p = pts[r.gen_range(0..n)];
            pts.push(p);
        }
        let tri = validate(&pts);
        prop_assert_eq!(tri.duplicates.len(), dups);
        for &(d, k) in &tri.duplicates {
            prop_assert_eq!(pts[d as usize], pts[k as usize]);
        }
    }

    #[test]
    fn huge_tiny_and_translated_coordinates(n in 4usize..200, seed in any::<u64>(),
            transform in prop_oneof![Just((1e-9, 0.0)), Just((1e9, 0.0)), Just((1.0, 1e6)), Just((1e-9, 1e-3)), Just((1e-25, 0.0)), Just((1e25, 0.0))],
            lattice_input in any::<bool>()) {
        let base = if lattice_input { lattice(4, 4, 3, 0.0, seed) } else { uniform(n, seed) };
        let (scale, shift) = transform;
        let pts: Vec<DVec3> = base.iter().map(|&p| p * scale + DVec3::splat(shift)).collect();
        validate(&pts);
    }

    #[test]
    fn general_position_result_is_independent_of_input_order(n in 5usize..300, seed in any::<u64>()) {
        let pts = uniform(n, seed);
        let a = triangulate(pts.clone()).expect("a");
        let mut perm: Vec<usize> = (0..n).collect();
        let mut r = rng(seed ^ 2);
        for i in (1..n).rev() {
            perm.swap(i, r.gen_range(0..=i));
        }
        let shuffled: Vec<DVec3> = perm.iter().map(|&i| pts[i]).collect();
        let b = triangulate(shuffled).expect("b");
        let mapped: Vec<[u32; 4]> = {
            let mut s: Vec<[u32; 4]> = tet_set(&b)
                .into_iter()
                .map(|t| { let mut v = t.map(|w| perm[w as usize] as u32); v.sort_unstable(); v })
                .collect();
            s.sort_unstable();
            s
        };
        prop_assert_eq!(tet_set(&a), mapped);
    }
}

#[test]
fn cospherical_integer_sphere() {
    // 30 integer points on the sphere of radius 5 (squared radius 25): every 4 of them are
    // cospherical with every fifth.
    let pts = integer_sphere(25);
    assert!(pts.len() >= 30);
    validate(&pts);
    let pts = integer_sphere(50 * 50);
    validate(&pts);
}

#[test]
fn paper_lattices() {
    // The paper's 17×17×27 grid (a smaller slice of it keeps CI quick) and a 16³ lattice.
    let tri = validate(&lattice(17, 17, 9, 0.0, 0));
    assert!(tri.mesh.num_tets() >= 16 * 16 * 8 * 5);
    validate(&lattice(16, 16, 16, 0.0, 0));
}

#[test]
fn degenerate_inputs_get_typed_errors() {
    let e = |pts: Vec<DVec3>| triangulate(pts).err();
    assert_eq!(
        e(vec![DVec3::ZERO; 3]),
        Some(DelaunayError::TooFewPoints { distinct: 3 })
    );
    assert_eq!(
        e(vec![DVec3::ONE; 10]),
        Some(DelaunayError::TooFewPoints { distinct: 1 })
    );
    let line: Vec<DVec3> = (0..10).map(|i| DVec3::splat(f64::from(i))).collect();
    assert_eq!(e(line), Some(DelaunayError::AllCollinear { count: 10 }));
    let plane: Vec<DVec3> = (0..20)
        .map(|i| DVec3::new(f64::from(i % 5), f64::from(i / 5), 0.0))
        .collect();
    assert_eq!(e(plane), Some(DelaunayError::AllCoplanar { count: 20 }));
    let mut bad = uniform(10, 1);
    bad[7].y = f64::NAN;
    assert!(matches!(
        e(bad),
        Some(DelaunayError::NonFinite { index: 7, .. })
    ));
    let huge: Vec<DVec3> = uniform(10, 1).iter().map(|&p| p * 1e100).collect();
    assert!(matches!(e(huge), Some(DelaunayError::OutOfRange { .. })));
    let tiny: Vec<DVec3> = uniform(10, 1).iter().map(|&p| p * 1e-120).collect();
    assert!(matches!(e(tiny), Some(DelaunayError::TooSmall { .. })));
    // A nonzero coordinate below MIN_COORDINATE is refused, naming the point; one at it, or
    // zero, is fine.
    let mut near_zero = uniform(10, 1);
    near_zero[3].x = 1e-200;
    assert!(matches!(
        e(near_zero.clone()),
        Some(DelaunayError::TooTiny { index: 3, value }) if value == 1e-200
    ));
    near_zero[3].x = tetcloud_delaunay::MIN_COORDINATE;
    assert!(triangulate(near_zero.clone()).is_ok());
    near_zero[3].x = 0.0;
    assert!(triangulate(near_zero).is_ok());
    let mut inf = uniform(10, 1);
    inf[2].z = f64::INFINITY;
    assert!(matches!(
        e(inf),
        Some(DelaunayError::NonFinite { index: 2, .. })
    ));
}

#[test]
fn medium_uniform_and_lattice() {
    validate(&uniform(20_000, 3));
    validate(&lattice(20, 20, 20, 0.0, 0));
    let shifted: Vec<DVec3> = lattice(12, 12, 12, 0.0, 0)
        .iter()
        .map(|&p| p / 11.0)
        .collect();
    validate(&shifted);
}

/// The validators must fail on broken meshes, or the property tests above prove nothing.
#[test]
fn validators_reject_broken_meshes() {
    use tetcloud_delaunay::ValidationError;
    use tetcloud_geom::{TetMesh, NO_NEIGHBOR};
    // Two tets glued on face (0,1,2): apexes 3 and 4 on either side. With the apexes close to
    // the face and the face wide, the edge flip 2-3 gives the Delaunay mesh; this one is not.
    let points = vec![
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(4.0, 0.0, 0.0),
        DVec3::new(0.0, 4.0, 0.0),
        DVec3::new(1.0, 1.0, 0.2),
        DVec3::new(1.0, 1.0, -0.2),
    ];
    let tets = vec![[0, 1, 2, 3], [0, 2, 1, 4]];
    let neighbors = vec![
        [NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR, 1],
        [NO_NEIGHBOR, NO_NEIGHBOR, NO_NEIGHBOR, 0],
    ];
    let mesh = TetMesh {
        points,
        tets,
        neighbors,
    };
    check_topology(&mesh).expect("valid topology");
    assert!(matches!(
        check_delaunay(&mesh),
        Err(ValidationError::NotDelaunay { .. })
    ));

    let mut asym = mesh.clone();
    asym.neighbors[1][3] = NO_NEIGHBOR;
    assert!(matches!(
        check_topology(&asym),
        Err(ValidationError::Asymmetric { .. })
    ));

    let mut flipped = mesh.clone();
    flipped.tets[0].swap(0, 1);
    assert!(matches!(
        check_topology(&flipped),
        Err(ValidationError::NotPositive { .. })
    ));

    // A real triangulation with one interior tetrahedron cut out: the hole makes the
    // boundary a second sphere, so Euler's relation fails.
    let mut removed = triangulate(uniform(60, 9)).unwrap().mesh;
    let t = removed
        .neighbors
        .iter()
        .position(|n| n.iter().all(|&m| m != NO_NEIGHBOR))
        .unwrap();
    for i in 0..4 {
        let n = removed.neighbors[t][i] as usize;
        let j = removed.back_face(n, t).unwrap();
        removed.neighbors[n][j] = NO_NEIGHBOR;
    }
    removed.tets.remove(t);
    removed.neighbors.remove(t);
    for n in removed.neighbors.iter_mut().flatten() {
        if *n != NO_NEIGHBOR && *n as usize > t {
            *n -= 1;
        }
    }
    assert!(matches!(
        check_topology(&removed),
        Err(ValidationError::Euler { .. })
    ));
}
