//! Inputs that the hostile-input checks (`crates/hostile`, the `points` fuzz target and its
//! proptest equivalent) found failing, kept as named tests.

use tetcloud_delaunay::{check_delaunay, check_topology, triangulate};
use tetcloud_geom::DVec3;

fn bits(p: [u64; 3]) -> DVec3 {
    DVec3::from_array(p.map(f64::from_bits))
}

/// Four nearly coplanar points at 1e8 (exact volume 2.8e-6 against coordinates of 1e8): the
/// tetrahedron is right, but `check_delaunay`'s float volume sum used to call it an overlap
/// (`Volume { tets: 3.8e7, hull: 2.2e7 }`), its tolerance scaled by the noisy volumes
/// themselves instead of by the rounding error's bound.
#[test]
fn volume_check_of_a_flat_tet_at_1e8() {
    let points = vec![
        bits([
            4730986895511650304,
            4726483295884279808,
            4530839991990218125,
        ]),
        bits([
            4738316373166391296,
            4737168216739020800,
            4541027782865676528,
        ]),
        bits([
            4726550404748279808,
            4726483295884279808,
            4726483295884279808,
        ]),
        bits([4726483295884279808, 0, 0]),
    ];
    let tri = triangulate(points).expect("four affinely independent points");
    assert_eq!(tri.mesh.num_tets(), 1);
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("a single positive tetrahedron is valid");
}

/// A 2×4×4 lattice whose x coordinates are −40 and 2.4e-306 (found by the `points`
/// proptest): the exact predicates' products of the tiny coordinate underflowed, and the
/// result held a flat tetrahedron. Such coordinates are now refused, naming the point; with
/// the tiny coordinate at 0 the lattice is tetrahedralized validly.
#[test]
fn subnormal_products_are_refused_not_miscomputed() {
    let lattice = |tiny: f64| -> Vec<DVec3> {
        let mut p = Vec::new();
        for z in [
            37.333333333333336,
            -9.666666666666664,
            -56.666666666666664,
            -103.66666666666666,
        ] {
            for y in [-3.9e7, -3.899989e7, -3.899978e7, -3.899967e7] {
                for x in [tiny, -40.0] {
                    p.push(DVec3::new(x, y, z));
                }
            }
        }
        p
    };
    let e = triangulate(lattice(2.380_829_028_602_705_5e-306)).expect_err("tiny coordinate");
    assert!(
        matches!(
            e,
            tetcloud_delaunay::DelaunayError::TooTiny { index: 0, .. }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("round it to 0"), "{e}");
    let tri = triangulate(lattice(0.0)).expect("a lattice");
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("Delaunay");
}

/// Points in unit-sized data whose z coordinates are noise around 1e-305 (a plane with
/// subnormal jitter; found by the `points` proptest, which also found such an axis making
/// the point location walk cycle): refused before any insertion.
#[test]
fn subnormal_noise_on_an_axis_is_refused() {
    let points: Vec<DVec3> = (0..27)
        .map(|i| {
            let noise = if i % 2 == 0 { 1e-305 } else { -3e-305 };
            DVec3::new(f64::from(i % 3), f64::from((i / 3) % 3), noise)
        })
        .collect();
    assert!(matches!(
        triangulate(points),
        Err(tetcloud_delaunay::DelaunayError::TooTiny { index: 0, .. })
    ));
}

/// A million copies of `(-1e-4, -1e-4, -1e-4)` and four other points, two of them on the
/// copies' line `x = y = z` (the `points` fuzz target's timeout, minimized: over 10 s under
/// the fuzzer). Each copy was located by a walk whose orientation tests were exactly zero
/// around the copy, the predicates' slow exact path; copies next to each other in the
/// insertion order are now recognized by comparison. The result is unchanged: five
/// vertices, every copy a duplicate of the kept one.
#[test]
fn a_million_copies_on_a_line_are_duplicates_without_walks() {
    let copy = DVec3::splat(-1e-4);
    let mut points = vec![copy; 1 << 20];
    points.extend([
        DVec3::splat(-100.0),
        DVec3::new(-100.0, -2.0, -1.0),
        DVec3::splat(-1.0),
        DVec3::new(-1.0, -1.0, -3.0),
    ]);
    let tri = triangulate(points.clone()).expect("five distinct points");
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("Delaunay");
    assert_eq!(tri.mesh.points.len(), 5);
    assert_eq!(tri.duplicates.len(), (1 << 20) - 1);
    let kept: Vec<u32> = tri.input_index.clone();
    for &(dropped, k) in &tri.duplicates {
        assert_eq!(points[dropped as usize], points[k as usize]);
        assert!(kept.contains(&k), "{k} is not a mesh vertex");
    }
}

/// Copies of the origin written as `0.0` and `-0.0` in a cube's corners: one vertex (the
/// comparison of neighbours in the insertion order treats them as equal, as the walk does).
#[test]
fn signed_zero_copies_are_one_vertex() {
    let mut points: Vec<DVec3> = (0..8)
        .map(|k| DVec3::new(f64::from(k & 1), f64::from((k >> 1) & 1), f64::from(k >> 2)))
        .collect();
    for k in 0..100 {
        let z = if k % 2 == 0 { 0.0 } else { -0.0 };
        points.push(DVec3::new(z, -z, z));
    }
    let tri = triangulate(points).expect("a cube");
    check_topology(&tri.mesh).expect("topology");
    check_delaunay(&tri.mesh).expect("Delaunay");
    assert_eq!(tri.mesh.points.len(), 8);
    assert_eq!(tri.duplicates.len(), 100);
}
