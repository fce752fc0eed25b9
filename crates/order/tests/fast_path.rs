//! The power sort's fast path: faces certified locally Delaunay whose keys are separated by
//! more than their rigorous error bounds skip the exact side test. These tests aim at the
//! cases where it must *not* skip — eyes on or within rounding of face planes, cospherical
//! lattices, non-Delaunay meshes — and check every result with the exact [`check_order`].
//! They also check that the result does not depend on the number of threads.

mod common;

use common::*;
use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_order::{check_order, OrderError, PowerSort, SortDirection, View};

fn delaunay(points: Vec<DVec3>) -> TetMesh {
    tetcloud_delaunay::triangulate(points)
        .expect("triangulable")
        .mesh
}

/// Orders and checks exactly; returns the number of exact side tests.
fn order_checked(sorter: &PowerSort<'_>, view: &View) -> usize {
    let o = sorter
        .order(view, SortDirection::FrontToBack)
        .expect("acyclic");
    check_order(sorter.mesh(), view, &o.cells, SortDirection::FrontToBack)
        .unwrap_or_else(|e| panic!("{view:?}: {e}"));
    o.stats.exact_tests
}

#[test]
fn generic_views_skip_almost_every_exact_test() {
    let mesh = delaunay(random_points(21, 4000, 1.0, DVec3::ZERO));
    let sorter = PowerSort::new(&mesh).expect("valid");
    assert_eq!(
        sorter.uncertified_faces(),
        0,
        "a Delaunay mesh is certified"
    );
    let faces = interior_faces(&mesh).len();
    for eye in eyes(&mesh, 4) {
        let tests = order_checked(&sorter, &View::Perspective { eye });
        assert!(tests * 100 < faces, "{tests} exact tests of {faces} faces");
    }
    for direction in directions(4) {
        let tests = order_checked(&sorter, &View::Orthographic { direction });
        assert!(tests * 100 < faces, "{tests} exact tests of {faces} faces");
    }
}

#[test]
fn eyes_within_rounding_of_face_planes_are_tested_exactly() {
    let mesh = delaunay(random_points(22, 3000, 1.0, DVec3::ZERO));
    let sorter = PowerSort::new(&mesh).expect("valid");
    let mut views = 0;
    for (t, i, _) in interior_faces(&mesh).into_iter().step_by(211).take(30) {
        let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
        let normal = (b - a).cross(c - a).normalize();
        // On the plane up to rounding, and a hair off it on either side: the two keys agree
        // to within their bounds, so the exact test must decide.
        for offset in [0.0, 1e-17, -1e-17, 1e-15, -3e-16] {
            let eye = a + (b - a) * 1.7 + (c - a) * 0.6 + normal * offset;
            let tests = order_checked(&sorter, &View::Perspective { eye });
            assert!(tests >= 1, "face {t}/{i}, offset {offset}: no exact test");
            views += 1;
        }
        // Exactly on the plane: the eye is a face vertex.
        assert!(order_checked(&sorter, &View::Perspective { eye: a }) >= 1);
    }
    assert_eq!(views, 150);
}

#[test]
fn orthographic_directions_within_rounding_of_face_planes_are_tested_exactly() {
    let mesh = delaunay(random_points(23, 2000, 1.0, DVec3::ZERO));
    let sorter = PowerSort::new(&mesh).expect("valid");
    for (t, i, _) in interior_faces(&mesh).into_iter().step_by(307).take(20) {
        let [a, b, c] = mesh.face_vertices(t, i).map(|v| mesh.points[v as usize]);
        let normal = (b - a).cross(c - a).normalize();
        for offset in [0.0, 1e-16, -1e-16] {
            let direction = (b - a) + normal * offset;
            let tests = order_checked(&sorter, &View::Orthographic { direction });
            assert!(tests >= 1, "face {t}/{i}: no exact test");
        }
    }
}

#[test]
fn cospherical_lattice_faces_are_always_tested_exactly() {
    // Within one cube all six Kuhn tets share a sphere: their keys tie exactly, for every
    // view, so every face inside a cube (9 per cube) must be tested.
    let n = [3, 3, 3];
    let mesh = kuhn_lattice(n, DVec3::splat(0.25), DVec3::ZERO);
    let sorter = PowerSort::new(&mesh).expect("valid");
    let inner = 6 * n[0] * n[1] * n[2];
    for eye in eyes(&mesh, 9) {
        let tests = order_checked(&sorter, &View::Perspective { eye });
        assert!(tests >= inner, "{tests} < {inner}");
    }
}

#[test]
fn faces_that_are_not_locally_delaunay_are_tested_exactly() {
    // A jittered Kuhn lattice keeps valid tets but loses the Delaunay property: the lemma
    // does not apply to some faces, so the key order can be wrong there and must be caught.
    let mut mesh = kuhn_lattice([4, 4, 4], DVec3::ONE, DVec3::ZERO);
    let mut r = rng(5);
    for p in &mut mesh.points {
        use rand::Rng;
        *p += DVec3::new(
            r.gen_range(-0.12..0.12),
            r.gen_range(-0.12..0.12),
            r.gen_range(-0.12..0.12),
        );
    }
    let sorter = PowerSort::new(&mesh).expect("valid");
    let uncertified = sorter.uncertified_faces();
    assert!(uncertified > 0, "jitter should break local Delaunay-ness");
    let (mut ordered, mut violations) = (0, 0);
    for eye in eyes(&mesh, 6) {
        let view = View::Perspective { eye };
        match sorter.order(&view, SortDirection::FrontToBack) {
            Ok(o) => {
                check_order(&mesh, &view, &o.cells, SortDirection::FrontToBack)
                    .unwrap_or_else(|e| panic!("{view:?}: {e}"));
                assert!(o.stats.exact_tests >= uncertified);
                violations += o.stats.violations;
                ordered += 1;
            }
            Err(OrderError::Cycle(_)) => {}
            Err(e) => panic!("{e}"),
        }
    }
    assert!(ordered > 0);
    eprintln!("{uncertified} uncertified faces, {violations} violations repaired");
}

#[test]
fn result_is_identical_on_one_and_several_threads() {
    let mesh = delaunay(random_points(24, 20_000, 1.0, DVec3::ZERO));
    let views = [
        View::Perspective {
            eye: DVec3::new(3.0, 2.0, 2.5),
        },
        View::Perspective {
            eye: DVec3::new(0.1, -0.2, 0.05),
        },
        View::Orthographic {
            direction: DVec3::new(-0.3, 1.0, -0.4),
        },
    ];
    let run = |threads: usize| -> Vec<Vec<u32>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| {
            let sorter = PowerSort::new(&mesh).expect("valid");
            views
                .iter()
                .map(|v| {
                    sorter
                        .order(v, SortDirection::FrontToBack)
                        .expect("acyclic")
                        .cells
                })
                .collect()
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}
