//! The power sort's contract, checked exactly: every interior face is respected, on lattices
//! (ties), spheres and slabs (slivers), random, scaled and translated point sets, from eyes
//! outside, inside, on face planes, far away, and orthographic directions. Edelsbrunner's
//! lemma is checked against an exact rational evaluation of `g`.

mod common;

use common::*;
use num_traits::Zero;
use proptest::prelude::*;
use proptest::test_runner::Config;
use tetcloud_geom::{insphere, DVec3, Orientation, SphereSide, TetMesh};
use tetcloud_order::{check_order, OrderError, PowerSort, SortAlgorithm, SortDirection, View};
use tetcloud_testkit::exact::{circumcenter, dot, qv, sub, Q};

/// Sorts `mesh` for every view in `views`, in both directions and with both sort algorithms,
/// and checks each result exactly. Returns the total number of repaired violations.
fn sort_and_check(mesh: &TetMesh, views: &[View]) -> usize {
    let mut repaired = 0;
    let radix = PowerSort::new(mesh).expect("valid mesh");
    let cmp = PowerSort::new(mesh)
        .expect("valid mesh")
        .with_algorithm(SortAlgorithm::ParallelComparison);
    for view in views {
        let a = radix
            .order(view, SortDirection::FrontToBack)
            .expect("acyclic");
        check_order(mesh, view, &a.cells, SortDirection::FrontToBack)
            .unwrap_or_else(|e| panic!("{view:?}: {e}"));
        repaired += a.stats.violations;
        let b = cmp
            .order(view, SortDirection::BackToFront)
            .expect("acyclic");
        check_order(mesh, view, &b.cells, SortDirection::BackToFront)
            .unwrap_or_else(|e| panic!("{view:?}: {e}"));
        let mut rev = b.cells.clone();
        rev.reverse();
        assert_eq!(rev, a.cells, "both algorithms give one order");
    }
    repaired
}

fn views_for(mesh: &TetMesh, seed: u64) -> Vec<View> {
    let mut v: Vec<View> = eyes(mesh, seed)
        .into_iter()
        .map(|eye| View::Perspective { eye })
        .collect();
    v.extend(
        directions(seed)
            .into_iter()
            .map(|direction| View::Orthographic { direction }),
    );
    v
}

fn delaunay(points: Vec<DVec3>) -> TetMesh {
    tetcloud_delaunay::triangulate(points)
        .expect("triangulable")
        .mesh
}

// ---------------------------------------------------------------------------------------
// Exact rational oracle for g.

/// `(g(V, A))` for a perspective eye; `(d·C, |C|² − r²)` for an orthographic one (compared
/// lexicographically, the limit of `g` as the eye recedes along `−d`).
fn exact_key(view: &View, c: &[Q; 3], p0: DVec3) -> (Q, Q) {
    let a = qv(p0);
    let ca = sub(&a, c);
    let r2 = dot(&ca, &ca);
    match *view {
        View::Perspective { eye } => {
            let vc = sub(&qv(eye), c);
            (dot(&vc, &vc) - r2, Q::zero())
        }
        View::Orthographic { direction } => (dot(&qv(direction), c), dot(c, c) - r2),
    }
}

/// What [`check_lemma`] did: interior faces checked (tie-free), faces skipped because their
/// two cells share a circumsphere, and face–view comparisons made.
#[derive(Debug)]
struct LemmaCount {
    faces: usize,
    ties: usize,
    checks: usize,
}

impl LemmaCount {
    /// Every interior face was either checked from every view or skipped as a tie, and at
    /// least `min_faces` were checked.
    fn assert_covers(&self, mesh: &TetMesh, views: &[View], min_faces: usize) {
        assert_eq!(
            self.faces + self.ties,
            interior_faces(mesh).len(),
            "{self:?}"
        );
        assert_eq!(self.checks, self.faces * views.len(), "{self:?}");
        assert!(
            self.faces >= min_faces,
            "only {} faces checked (of {}), wanted {min_faces}",
            self.faces,
            self.faces + self.ties
        );
    }
}

/// Edelsbrunner's lemma on every tie-free interior face, exactly: the cell on the eye's side
/// has the smaller `g`; on the face's plane the two `g` are equal.
fn check_lemma(mesh: &TetMesh, views: &[View]) -> LemmaCount {
    let centers: Vec<[Q; 3]> = (0..mesh.num_tets())
        .map(|t| circumcenter(mesh.tet_points(t)))
        .collect();
    let (mut checks, mut faces, mut ties) = (0, 0, 0);
    for (t, i, n) in interior_faces(mesh) {
        let far = mesh.tets[n]
            .iter()
            .copied()
            .find(|v| !mesh.tets[t].contains(v))
            .expect("neighbour has a far vertex");
        let pt = mesh.tet_points(t);
        let tie = insphere(pt[0], pt[1], pt[2], pt[3], mesh.points[far as usize]) == SphereSide::On;
        if tie {
            ties += 1;
            continue;
        }
        faces += 1;
        let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
        for view in views {
            let gt = exact_key(view, &centers[t], pt[0]);
            let gn = exact_key(view, &centers[n], mesh.tet_points(n)[0]);
            match view.side_of(a, b, c) {
                Orientation::Negative => assert!(gt < gn, "face {t}/{i}: {view:?}"),
                Orientation::Positive => assert!(gn < gt, "face {t}/{i}: {view:?}"),
                Orientation::Zero => {
                    if let View::Perspective { .. } = view {
                        assert!(gt == gn, "on the plane g ties: face {t}/{i}");
                    }
                }
            }
            checks += 1;
        }
    }
    LemmaCount {
        faces,
        ties,
        checks,
    }
}

// ---------------------------------------------------------------------------------------
// Named cases.

#[test]
fn kuhn_lattice_from_many_eyes() {
    for (spacing, origin) in [
        (DVec3::ONE, DVec3::ZERO),
        (DVec3::splat(0.1), DVec3::ZERO),
        (DVec3::new(0.3, 0.7, 1.1), DVec3::splat(1e6)),
        (DVec3::splat(1e-90), DVec3::splat(-3e-89)),
    ] {
        let mesh = kuhn_lattice([4, 3, 5], spacing, origin);
        let mut views = views_for(&mesh, 11);
        // Eyes on lattice planes and on cube diagonals: maximal ties.
        let s = spacing;
        for e in [
            DVec3::new(2.0, 1.5, 2.5),
            DVec3::new(-3.0, -3.0, -3.0),
            DVec3::new(2.0, 2.0, -1.0),
            DVec3::new(1.0, 1.0, 1.0),
            DVec3::new(10.0, 1.0, 2.0),
        ] {
            views.push(View::Perspective {
                eye: origin + e * s,
            });
        }
        sort_and_check(&mesh, &views);
    }
}

#[test]
fn five_tet_lattice_from_many_eyes() {
    for (spacing, origin) in [
        (DVec3::ONE, DVec3::ZERO),
        (DVec3::splat(0.1), DVec3::splat(-7.3)),
    ] {
        let mesh = five_tet_lattice([4, 4, 3], spacing, origin);
        let mut views = views_for(&mesh, 5);
        views.push(View::Perspective {
            eye: origin + DVec3::new(2.0, 2.0, 1.5) * spacing,
        });
        sort_and_check(&mesh, &views);
    }
}

#[test]
fn lemma_holds_exactly_on_random_delaunay_meshes() {
    for seed in 0..4 {
        let pts = random_points(seed, 40, 1.0, DVec3::ZERO);
        let mesh = delaunay(pts);
        let views = views_for(&mesh, seed + 100);
        let count = check_lemma(&mesh, &views);
        // 40 random points: about 150 interior faces, none tied.
        count.assert_covers(&mesh, &views, 100);
        assert_eq!(count.ties, 0);
        sort_and_check(&mesh, &views);
    }
}

#[test]
fn lemma_holds_exactly_on_brute_force_meshes() {
    let mut faces = 0;
    for seed in 0..6 {
        let pts = random_points(seed, 11, 1.0, DVec3::new(3.0, -2.0, 1.0));
        // Random points are in general position: the brute force always succeeds.
        let mesh = brute_delaunay(pts).expect("a tiling of random points");
        let views = views_for(&mesh, seed);
        let count = check_lemma(&mesh, &views);
        count.assert_covers(&mesh, &views, 1);
        faces += count.faces;
        sort_and_check(&mesh, &views);
    }
    eprintln!("brute-force meshes: {faces} interior faces checked");
    assert!(faces >= 6 * 8, "{faces}");
}

#[test]
fn lemma_holds_on_lattice_faces_between_cubes() {
    // Within a cube every pair ties; between cubes the lemma is strict.
    let mesh = kuhn_lattice([2, 2, 2], DVec3::splat(0.25), DVec3::splat(0.125));
    let views = views_for(&mesh, 3);
    let count = check_lemma(&mesh, &views);
    // 8 cubes of 6 Kuhn tets: 6 faces inside each cube (around its diagonal, all tied), and
    // 12 inner squares of 2 triangles between cubes.
    count.assert_covers(&mesh, &views, 24);
    assert_eq!((count.faces, count.ties), (24, 8 * 6), "{count:?}");
}

#[test]
fn random_delaunay_thousands_of_points_and_near_edge_on_eyes() {
    let mut repaired = 0;
    for seed in 0..3 {
        let mesh = delaunay(random_points(seed, 3000, 1.0, DVec3::ZERO));
        let mut views = views_for(&mesh, seed);
        // Eyes just off face planes: near-ties everywhere near the eye.
        for (t, i, _) in interior_faces(&mesh).into_iter().step_by(997).take(4) {
            let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
            views.push(View::Perspective {
                eye: a + (b - a) * 3.0 + (c - a) * 2.0,
            });
        }
        repaired += sort_and_check(&mesh, &views);
    }
    eprintln!("repaired violations over all views: {repaired}");
}

#[test]
fn spheres_slabs_and_extreme_scales() {
    let cases: Vec<Vec<DVec3>> = vec![
        sphere_points(1, 400, 1.0),
        sphere_points(2, 300, 1e-25),
        slab_points(3, 500, 1e-6),
        slab_points(4, 300, 1e-12),
        random_points(5, 400, 1e25, DVec3::ZERO),
        random_points(6, 400, 1.0, DVec3::splat(1e7)),
        random_points(7, 400, 1e-3, DVec3::new(-5e4, 3e4, 1e4)),
    ];
    for (k, pts) in cases.into_iter().enumerate() {
        let mesh = delaunay(pts);
        let views = views_for(&mesh, k as u64);
        sort_and_check(&mesh, &views);
    }
}

#[test]
fn eye_exactly_on_face_planes_and_at_vertices() {
    let mesh = delaunay(random_points(9, 500, 1.0, DVec3::ZERO));
    let mut views = Vec::new();
    for (t, i, _) in interior_faces(&mesh).into_iter().step_by(50) {
        let [a, ..] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
        views.push(View::Perspective { eye: a });
    }
    for v in mesh.points.iter().step_by(37) {
        views.push(View::Perspective { eye: *v });
    }
    sort_and_check(&mesh, &views);
}

#[test]
fn orthographic_along_face_planes() {
    // Directions lying exactly in lattice face planes and along face diagonals.
    let mesh = kuhn_lattice([3, 3, 3], DVec3::splat(0.1), DVec3::ZERO);
    let views: Vec<View> = [
        DVec3::X,
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
        DVec3::new(0.0, 1.0, 1.0),
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(-1.0, 1.0, 1.0),
        DVec3::new(1e-300, 1.0, 0.0),
    ]
    .into_iter()
    .map(|direction| View::Orthographic { direction })
    .collect();
    sort_and_check(&mesh, &views);
}

#[test]
fn bad_views_and_meshes_are_errors() {
    let mesh = kuhn_lattice([1, 1, 1], DVec3::ONE, DVec3::ZERO);
    let s = PowerSort::new(&mesh).expect("valid");
    let bad = [
        View::Perspective {
            eye: DVec3::new(f64::NAN, 0.0, 0.0),
        },
        View::Perspective {
            eye: DVec3::splat(f64::INFINITY),
        },
        View::Orthographic {
            direction: DVec3::ZERO,
        },
    ];
    for v in bad {
        assert!(s.order(&v, SortDirection::FrontToBack).is_err());
    }
    let mut broken = mesh.clone();
    broken.neighbors[0][0] = 1000;
    assert!(matches!(
        PowerSort::new(&broken),
        Err(OrderError::BadAdjacency { .. })
    ));
    let mut flat = mesh.clone();
    flat.points[flat.tets[0][3] as usize] = flat.points[flat.tets[0][0] as usize];
    assert!(PowerSort::new(&flat).is_err());
    let mut nan = mesh.clone();
    nan.points[0].x = f64::NAN;
    assert!(matches!(
        PowerSort::new(&nan),
        Err(OrderError::NonFinitePoint { .. })
    ));
    let empty = TetMesh::default();
    let s = PowerSort::new(&empty).expect("empty is fine");
    let o = s
        .order(
            &View::Perspective { eye: DVec3::ZERO },
            SortDirection::FrontToBack,
        )
        .expect("empty");
    assert!(o.cells.is_empty());
}

// ---------------------------------------------------------------------------------------
// Properties.

fn config(cases: u32) -> Config {
    tetcloud_testkit::proptest_config(cases, 0x7e7c_0de5)
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn power_sort_respects_every_face(
        seed in any::<u64>(),
        n in 5usize..400,
        kind in 0u8..5,
        scale_exp in -40i32..40,
        offset in -1e6f64..1e6,
    ) {
        let scale = 2f64.powi(scale_exp) * 1.37;
        let off = DVec3::new(offset, -0.5 * offset, 0.25 * offset) * scale;
        let pts = match kind {
            0 => random_points(seed, n, scale, off),
            1 => sphere_points(seed, n.max(8), scale).into_iter().map(|p| p + off).collect(),
            2 => slab_points(seed, n, 1e-7).into_iter().map(|p| p * scale + off).collect(),
            3 => {
                // A jittered-free lattice with random spacing: cospherical, tied.
                let s = DVec3::new(1.0, 1.3, 0.7) * scale;
                let m = (n as f64).cbrt().ceil() as usize;
                (0..m * m * m)
                    .map(|i| off + DVec3::new((i % m) as f64, ((i / m) % m) as f64, (i / (m * m)) as f64) * s)
                    .collect()
            }
            _ => random_points(seed, n.min(12), scale, off),
        };
        // Inputs without a mesh (too few distinct points, all coplanar) are rejected, so that
        // every counted case sorts a real mesh.
        let mesh = if kind == 4 {
            brute_delaunay(pts)
        } else {
            tetcloud_delaunay::triangulate(pts).ok().map(|t| t.mesh)
        };
        prop_assume!(mesh.as_ref().is_some_and(|m| !interior_faces(m).is_empty()));
        let mesh = mesh.expect("assumed");
        let views = views_for(&mesh, seed ^ 0x5eed);
        sort_and_check(&mesh, &views);
    }
}

proptest! {
    #![proptest_config(config(24))]

    #[test]
    fn lemma_on_small_random_meshes(seed in any::<u64>(), n in 6usize..30) {
        let mesh = delaunay(random_points(seed, n, 1.0, DVec3::ZERO));
        let views = views_for(&mesh, seed);
        let count = check_lemma(&mesh, &views);
        // At least 6 points: at least 3 tets, so 2 interior faces; random, so no ties.
        count.assert_covers(&mesh, &views, 2);
        prop_assert_eq!(count.ties, 0);
    }
}

/// Delaunay meshes of lattices (every cube's tets share one sphere, so they form cospherical
/// clusters ordered directly): the order is exact from eyes inside, outside, on lattice planes
/// (through vertices) and at infinity, for integer and decimal (`i/9`) spacings and a lattice
/// with unequal spacings; the clusters leave (almost) nothing to repair.
#[test]
fn delaunay_lattices_are_ordered_cluster_by_cluster() {
    let lattice = |n: usize, step: DVec3| -> Vec<DVec3> {
        (0..n * n * n)
            .map(|i| DVec3::new((i % n) as f64, ((i / n) % n) as f64, (i / (n * n)) as f64) * step)
            .collect()
    };
    for (n, step) in [
        (6, DVec3::ONE),
        (7, DVec3::splat(1.0 / 9.0)),
        (5, DVec3::new(1.0, 0.5, 2.0)),
    ] {
        let mesh = delaunay(lattice(n, step));
        let mut views = views_for(&mesh, n as u64);
        // Eyes on lattice planes and at a lattice vertex, and axis-aligned directions.
        views.push(View::Perspective {
            eye: step * DVec3::new(2.0, 1.5, -3.0),
        });
        views.push(View::Perspective {
            eye: step * DVec3::new(2.0, 2.0, 2.0),
        });
        views.push(View::Perspective {
            eye: step * DVec3::new(-1.0, 2.0, 0.5),
        });
        views.push(View::Orthographic {
            direction: DVec3::X,
        });
        views.push(View::Orthographic {
            direction: DVec3::new(1.0, 1.0, 0.0),
        });
        let repaired = sort_and_check(&mesh, &views);
        // Before the clusters, a lattice view needed one repair per cube face or so; the
        // clusters' own order leaves only the rare inter-cluster key tie.
        assert!(
            repaired * 20 <= mesh.num_tets() * views.len(),
            "{repaired} violations over {} views of {} tets",
            views.len(),
            mesh.num_tets()
        );
    }
}
