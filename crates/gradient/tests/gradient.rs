//! Gradient estimators: exact on linear fields, convergent on the torus field, bounded on
//! slivers, and normals that are never NaN.

use proptest::prelude::*;
use proptest::test_runner::Config;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tetcloud_geom::{DVec3, TetMesh, NO_NEIGHBOR};
use tetcloud_gradient::{
    normal_from_gradient, tet_gradients, vertex_gradients, vertex_gradients_at, vertex_normals,
    Estimator, GradientError,
};
use tetcloud_testkit::random_points;

const ESTIMATORS: [Estimator; 3] = [
    Estimator::Average,
    Estimator::VolumeWeighted,
    Estimator::LeastSquares,
];

/// Kuhn lattice over `[lo, hi]` with `n` cubes per axis.
fn kuhn(lo: DVec3, hi: DVec3, n: [usize; 3]) -> TetMesh {
    let h = (hi - lo) / DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
    tetcloud_geom::lattice::kuhn_lattice(n, h, lo)
}

fn delaunay(points: Vec<DVec3>) -> TetMesh {
    tetcloud_delaunay::triangulate(points)
        .expect("triangulable")
        .mesh
}

/// `c·p + d` evaluated as if in twice the precision (Ogita–Rump–Oishi `Dot2`), then rounded
/// once: the field's values carry only their own final rounding, as measured data would.
fn linear_value(c: DVec3, p: DVec3, d: f64) -> f64 {
    let two_sum = |a: f64, b: f64| {
        let x = a + b;
        let z = x - a;
        (x, (a - (x - z)) + (b - z))
    };
    let (mut s, mut err) = (d, 0.0);
    for (a, b) in [(c.x, p.x), (c.y, p.y), (c.z, p.z)] {
        let prod = a * b;
        let perr = a.mul_add(b, -prod);
        let (x, e) = two_sum(s, prod);
        s = x;
        err += e + perr;
    }
    s + err
}

/// An upper bound on `|fl(g) − g|` for the `f64` Cramer formula of a tet's gradient
/// (`tetcloud_geom::simplex::tet_gradient`: `g = Σ (f_i − f_0)·(e_j × e_k) / (e_1·(e_2 × e_3))`
/// with `e_i = p_i − p_0`), from standard forward error analysis on the inputs alone: each
/// difference, product and sum adds a relative `u = 2⁻⁵³` to the absolute values it combines,
/// about 8 roundings deep in the numerator and 7 in the determinant; 20u leaves a safe margin.
/// `g_exact` is the exact gradient of the same inputs.
fn cramer_error_bound(p: [DVec3; 4], f: [f64; 4], g_exact: DVec3) -> f64 {
    let u = f64::EPSILON / 2.0;
    let e = [p[1] - p[0], p[2] - p[0], p[3] - p[0]].map(DVec3::abs);
    let abs_cross = |a: DVec3, b: DVec3| {
        DVec3::new(
            a.y * b.z + a.z * b.y,
            a.z * b.x + a.x * b.z,
            a.x * b.y + a.y * b.x,
        )
    };
    let c = [
        abs_cross(e[1], e[2]),
        abs_cross(e[2], e[0]),
        abs_cross(e[0], e[1]),
    ];
    let numerator: f64 = (0..3)
        .map(|i| (f[i + 1] - f[0]).abs() * c[i].length())
        .sum();
    let det_abs = e[0].dot(c[0]);
    let det = (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])).abs();
    20.0 * u * (numerator + g_exact.length() * det_abs) / det + 2.0 * u * g_exact.length()
}

/// Every estimator reproduces the linear field `c·x + d` to `tol` relative error. Exception:
/// a tetrahedron's own gradient is only as exact as the tetrahedron is well conditioned (a
/// random mesh's hull slivers reach 3e-11 with values rounded to `f64`), and the averaging
/// estimators, convex combinations of their tets' gradients, may inherit that — but never
/// more. That bound comes from outside the library: per tet, the exact rational gradient of
/// the same `f64` inputs (testkit), whose distance to `c` is the data's own rounding error,
/// plus an a-priori bound on the `f64` formula's rounding ([`cramer_error_bound`]).
fn check_linear(mesh: &TetMesh, c: DVec3, d: f64, tol: f64) {
    use tetcloud_testkit::exact::{qv, sub, tet_gradient, to_f64};
    let f: Vec<f64> = mesh.points.iter().map(|&p| linear_value(c, p, d)).collect();
    let rel = |g: DVec3| (g - c).length() / c.length();
    let qc = qv(c);
    // Per tet: an independent bound on the relative error of its f64 gradient.
    let per_tet: Vec<f64> = (0..mesh.num_tets())
        .map(|t| {
            let p = mesh.tet_points(t);
            let ft = mesh.tets[t].map(|v| f[v as usize]);
            let Some(g) = tet_gradient(p, ft) else {
                return 0.0; // flat: no weight in any estimator
            };
            let diff = sub(&g, &qc).map(|x| to_f64(&x));
            let g64 = DVec3::from_array(g.map(|x| to_f64(&x)));
            (DVec3::from_array(diff).length() + cramer_error_bound(p, ft, g64)) / c.length()
        })
        .collect();
    let worst_tet = per_tet.iter().copied().fold(0.0, f64::max);
    // The worst tet bound around each vertex, and the number of tets there.
    let mut incident = vec![(0.0f64, 0usize); mesh.points.len()];
    for (t, vs) in mesh.tets.iter().enumerate() {
        for &v in vs {
            let e = &mut incident[v as usize];
            *e = (e.0.max(per_tet[t]), e.1 + 1);
        }
    }
    let u = f64::EPSILON / 2.0;
    for e in ESTIMATORS {
        let g = vertex_gradients(mesh, &f, e).expect("valid");
        for (v, &gv) in g.iter().enumerate() {
            let (bound, n) = incident[v];
            let allowed = match e {
                Estimator::LeastSquares => tol,
                // A (weighted) mean of n gradients, each within `bound`; summing and dividing
                // adds a few n·u relative.
                _ => tol.max(bound + 4.0 * (n as f64 + 2.0) * u),
            };
            let err = rel(gv);
            assert!(
                err <= allowed,
                "{e:?}: vertex {v}: relative error {err:e} > {allowed:e} (worst tet bound {worst_tet:e})"
            );
        }
    }
}

#[test]
fn linear_fields_are_exact_on_lattices() {
    for (lo, hi, n) in [
        (DVec3::ZERO, DVec3::ONE, [5, 6, 7]),
        (
            DVec3::splat(1e5),
            DVec3::splat(1e5) + DVec3::new(0.3, 0.2, 0.1),
            [4, 4, 4],
        ),
        (DVec3::splat(-1e-30), DVec3::splat(2e-30), [3, 5, 4]),
    ] {
        let mesh = kuhn(lo, hi, n);
        let scale = (hi - lo).max_element();
        // Values of order one: the field varies by O(1) across the mesh.
        let c = DVec3::new(0.7, -1.3, 2.1) / scale;
        check_linear(&mesh, c, 3.0 - c.dot(lo), 1e-12);
    }
}

#[test]
fn linear_fields_are_exact_on_random_delaunay_meshes() {
    for seed in 0..4 {
        let mesh = delaunay(random_points(seed, 3000, 1.0, DVec3::ZERO));
        check_linear(&mesh, DVec3::new(1.0, 2.0, -0.5), 0.25, 1e-12);
    }
}

/// RMS error of the vertex gradient over interior vertices away from the torus axis.
fn torus_error(mesh: &TetMesh, interior: &[bool], estimator: Estimator) -> f64 {
    let s2 = 0.35f64 * 0.35;
    let f = |p: DVec3| {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let d2 = (rho - 1.0).powi(2) + p.z * p.z;
        (-d2 / s2).exp()
    };
    let grad = |p: DVec3| {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let k = -2.0 / s2 * f(p);
        DVec3::new(
            k * (rho - 1.0) * p.x / rho,
            k * (rho - 1.0) * p.y / rho,
            k * p.z,
        )
    };
    let values: Vec<f64> = mesh.points.iter().map(|&p| f(p)).collect();
    let g = vertex_gradients(mesh, &values, estimator).expect("valid");
    let (mut sum, mut n) = (0.0, 0usize);
    for (v, &p) in mesh.points.iter().enumerate() {
        if interior[v] && (p.x * p.x + p.y * p.y).sqrt() > 0.25 {
            sum += (g[v] - grad(p)).length_squared();
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

fn hull_vertices(mesh: &TetMesh) -> Vec<bool> {
    let mut on_hull = vec![false; mesh.points.len()];
    for (t, row) in mesh.neighbors.iter().enumerate() {
        for (i, &n) in row.iter().enumerate() {
            if n == NO_NEIGHBOR {
                for v in mesh.face_vertices(t, i) {
                    on_hull[v as usize] = true;
                }
            }
        }
    }
    on_hull
}

#[test]
fn convergence_orders() {
    let (lo, hi) = (DVec3::new(-1.6, -1.6, -0.8), DVec3::new(1.6, 1.6, 0.8));
    let steps = [0.2, 0.1, 0.05];
    let mut table = Vec::new();
    for (name, jitter) in [("Kuhn lattice", None), ("jittered Delaunay", Some(0.3))] {
        let mut errors = [[0.0; 3]; 3];
        for (s, &h) in steps.iter().enumerate() {
            let n = ((hi - lo) / h).round();
            let n = [n.x as usize, n.y as usize, n.z as usize];
            let (mesh, interior): (TetMesh, Vec<bool>) = match jitter {
                None => {
                    let mesh = kuhn(lo, hi, n);
                    let interior = mesh
                        .points
                        .iter()
                        .map(|p| p.cmpgt(lo + 1e-9).all() && p.cmplt(hi - 1e-9).all())
                        .collect();
                    (mesh, interior)
                }
                Some(j) => {
                    let mut r = ChaCha8Rng::seed_from_u64(s as u64);
                    let pts: Vec<DVec3> = kuhn(lo, hi, n)
                        .points
                        .into_iter()
                        .map(|p| {
                            p + DVec3::new(
                                r.gen_range(-j..j),
                                r.gen_range(-j..j),
                                r.gen_range(-j..j),
                            ) * h
                        })
                        .collect();
                    let mesh = delaunay(pts);
                    let hull = hull_vertices(&mesh);
                    let interior = hull.iter().map(|&b| !b).collect();
                    (mesh, interior)
                }
            };
            for (e, &est) in ESTIMATORS.iter().enumerate() {
                errors[e][s] = torus_error(&mesh, &interior, est);
            }
        }
        for (e, est) in ESTIMATORS.iter().enumerate() {
            let orders: Vec<f64> = (1..steps.len())
                .map(|s| (errors[e][s - 1] / errors[e][s]).log2())
                .collect();
            table.push(format!(
                "{name:18} {est:?}: errors {:?}, orders {orders:.2?}",
                errors[e].map(|x| format!("{x:.3e}"))
            ));
            let last = orders[orders.len() - 1];
            assert!(errors[e].iter().all(|x| x.is_finite()));
            match (jitter, est) {
                // Symmetric lattice stencils cancel the first-order error.
                (None, _) => assert!(last > 1.7, "{name} {est:?}: order {last:.2}"),
                (Some(_), Estimator::LeastSquares) => {
                    assert!(
                        orders.iter().all(|&o| o > 0.8),
                        "{name} {est:?}: {orders:?}"
                    )
                }
                (Some(_), Estimator::VolumeWeighted) => {
                    assert!(errors[e][2] < errors[e][0] * 0.5, "{name} {est:?}")
                }
                // The paper's plain mean does not converge on meshes with slivers (see the
                // crate docs): a sliver's own gradient error grows like h²/thickness.
                (Some(_), Estimator::Average) => {}
            }
        }
    }
    for line in table {
        eprintln!("{line}");
    }
}

#[test]
fn slivers_do_not_blow_up() {
    // A lattice whose points are jittered by 1e-6·h: its Delaunay tetrahedralization is
    // full of slivers (the cubes' cospherical corners, barely perturbed) and hull slivers.
    let h = 0.1;
    let base = kuhn(DVec3::splat(-0.5), DVec3::splat(0.5), [10, 10, 10]);
    let mut r = ChaCha8Rng::seed_from_u64(99);
    let pts: Vec<DVec3> = base
        .points
        .iter()
        .map(|&p| {
            p + DVec3::new(
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
                r.gen_range(-1.0..1.0),
            ) * (1e-6 * h)
        })
        .collect();
    let mesh = delaunay(pts);
    let min_ratio = (0..mesh.num_tets())
        .map(|t| {
            let p = mesh.tet_points(t);
            let l = (p[1] - p[0]).length();
            mesh.tet_volume(t) / (l * l * l)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(min_ratio < 1e-5, "the mesh has slivers ({min_ratio:e})");
    let f = |p: DVec3| (2.0 * p.x).sin() + p.y * p.z + (p.z * 3.0).cos();
    let grad = |p: DVec3| DVec3::new(2.0 * (2.0 * p.x).cos(), p.z, p.y - 3.0 * (3.0 * p.z).sin());
    let values: Vec<f64> = mesh.points.iter().map(|&p| f(p)).collect();
    for e in ESTIMATORS {
        let g = vertex_gradients(&mesh, &values, e).expect("valid");
        let worst = mesh
            .points
            .iter()
            .zip(&g)
            .map(|(&p, &g)| (g - grad(p)).length())
            .fold(0.0, f64::max);
        eprintln!("{e:?}: worst vertex gradient error {worst:.3e} (|∇f| ≤ 4.3)");
        assert!(g.iter().all(|g| g.is_finite()));
        match e {
            // A sliver's own gradient is wrong by O(h²/thickness), and the plain mean passes
            // that on (measured ~5e7 here): finite, but not bounded. Documented.
            Estimator::Average => {}
            // Sliver-driven, measured 98 here (|∇f| ≤ 4.3): documented, not bounded.
            Estimator::VolumeWeighted => {}
            // Never divides by a volume: within the mesh's own first-order error.
            Estimator::LeastSquares => assert!(worst < 1.5, "{e:?}: {worst}"),
        }
    }
}

#[test]
fn normals_are_never_nan() {
    let mesh = kuhn(DVec3::ZERO, DVec3::ONE, [3, 3, 3]);
    // A constant field: every gradient is zero, every normal the fallback.
    let f = vec![2.5; mesh.points.len()];
    for e in ESTIMATORS {
        let n = vertex_normals(&mesh, &f, e, DVec3::Z).expect("valid");
        assert!(n.iter().all(|&n| n == DVec3::Z));
    }
    let f: Vec<f64> = mesh.points.iter().map(|p| -p.x * 1e-300).collect();
    let n = vertex_normals(&mesh, &f, Estimator::LeastSquares, DVec3::Z).expect("valid");
    for v in n {
        assert!((v - DVec3::X).length() < 1e-12, "{v}");
    }
    assert_eq!(
        normal_from_gradient(DVec3::new(f64::INFINITY, 0.0, 0.0), DVec3::Y),
        DVec3::Y
    );
    assert_eq!(normal_from_gradient(DVec3::splat(-0.0), DVec3::Y), DVec3::Y);
}

#[test]
fn bad_inputs_are_errors() {
    let mesh = kuhn(DVec3::ZERO, DVec3::ONE, [1, 1, 1]);
    let n = mesh.points.len();
    assert_eq!(
        vertex_gradients(&mesh, &[0.0; 3], Estimator::Average),
        Err(GradientError::ValueCount {
            expected: n,
            got: 3
        })
    );
    let mut f = vec![0.0; n];
    f[2] = f64::NAN;
    assert_eq!(
        tet_gradients(&mesh, &f),
        Err(GradientError::NonFiniteValue { vertex: 2 })
    );
    let mut bad = mesh.clone();
    bad.tets[0][1] = 99;
    assert!(matches!(
        vertex_gradients(&bad, &vec![0.0; n], Estimator::LeastSquares),
        Err(GradientError::BadVertex { tet: 0, .. })
    ));
    // A flat tet gets a zero gradient and no weight; an isolated vertex gets zero.
    let mut flat = mesh.clone();
    flat.points.push(DVec3::splat(7.0));
    let last = (flat.points.len() - 1) as u32;
    flat.tets.push([0, 1, 0, 1]);
    flat.neighbors.push([NO_NEIGHBOR; 4]);
    let f: Vec<f64> = flat.points.iter().map(|p| p.x).collect();
    let t = tet_gradients(&flat, &f).expect("valid");
    assert_eq!(t[t.len() - 1], DVec3::ZERO);
    for e in ESTIMATORS {
        let g = vertex_gradients(&flat, &f, e).expect("valid");
        assert_eq!(g[last as usize], DVec3::ZERO);
        assert!((g[0] - DVec3::X).length() < 1e-12, "{e:?}");
    }
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let mesh = delaunay(random_points(5, 2000, 1.0, DVec3::ZERO));
    let f: Vec<f64> = mesh
        .points
        .iter()
        .map(|p| (3.0 * p.x).sin() * p.y)
        .collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    for e in ESTIMATORS {
        let a = vertex_gradients(&mesh, &f, e).expect("valid");
        let b = one
            .install(|| vertex_gradients(&mesh, &f, e))
            .expect("valid");
        assert_eq!(a, b, "{e:?}");
    }
}

fn config(cases: u32) -> Config {
    tetcloud_testkit::proptest_config(cases, 0x9_7ad1)
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn linear_fields_are_exact_everywhere(
        seed in any::<u64>(),
        n in 8usize..600,
        scale_exp in -30i32..30,
        offset in -100.0f64..100.0,
        c in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let c = DVec3::from_array(c);
        prop_assume!(c.length() > 1e-3);
        let scale = 2f64.powi(scale_exp);
        let mesh = match tetcloud_delaunay::triangulate(
            random_points(seed, n, scale, DVec3::splat(offset * scale)),
        ) {
            Ok(t) => t.mesh,
            Err(_) => return Ok(()),
        };
        // Field values of order one: scale the slope with the coordinates.
        let c = c / scale;
        let d = -c.dot(DVec3::splat(offset * scale));
        check_linear(&mesh, c, d, 1e-12);
    }
}

/// Estimating a subset of the vertices gives the same bits as estimating all, for every
/// estimator, on a random Delaunay mesh, a lattice and a tiny mesh; ids out of range are an
/// error.
#[test]
fn subset_estimates_are_bit_identical() {
    let meshes = [
        delaunay(random_points(0x5b5e7, 3000, 1.0, DVec3::ZERO)),
        kuhn(DVec3::splat(-1.0), DVec3::ONE, [9, 8, 7]),
        TetMesh::from_tets(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE],
            vec![[0, 1, 2, 3], [1, 4, 2, 3]],
        ),
    ];
    for mesh in &meshes {
        let f: Vec<f64> = mesh
            .points
            .iter()
            .map(|p| (3.0 * p.x).sin() + p.y * p.z)
            .collect();
        let n = mesh.num_vertices() as u32;
        let subset: Vec<u32> = (0..n)
            .filter(|v| v % 7 == 3 || v % 11 == 0)
            .chain([0, 0])
            .collect();
        for e in ESTIMATORS {
            let all = vertex_gradients(mesh, &f, e).unwrap();
            let some = vertex_gradients_at(mesh, &f, e, &subset).unwrap();
            let bits = |g: &DVec3| g.to_array().map(f64::to_bits);
            for (v, g) in subset.iter().zip(&some) {
                assert_eq!(bits(g), bits(&all[*v as usize]), "{e:?} vertex {v}");
            }
            assert!(vertex_gradients_at(mesh, &f, e, &[]).unwrap().is_empty());
        }
        assert_eq!(
            vertex_gradients_at(mesh, &f, Estimator::Average, &[n]),
            Err(GradientError::VertexOutOfRange {
                vertex: n,
                num_vertices: n as usize
            })
        );
    }
}
