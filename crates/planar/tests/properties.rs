//! The 2D path's contract (issue 10, "Verification"): linear interpolation is exact on a
//! planar linear field; natural neighbours are C¹ away from the data points; isolines lie on
//! their level; coplanar 3D points are detected exactly and projected isometrically.

use proptest::prelude::*;
use rand::Rng;
use tetcloud_geom::predicates::orient2d;
use tetcloud_geom::{DVec3, Orientation};
use tetcloud_planar::{
    detect_plane, isolines_linear, isolines_on_grid, Grid, Interpolation, PlanarMesh,
};

fn config(cases: u32) -> proptest::test_runner::Config {
    tetcloud_testkit::proptest_config(cases, 0x0002_d0a7)
}

fn random_points(seed: u64, n: usize, scale: f64, offset: [f64; 2]) -> Vec<[f64; 2]> {
    let mut r = tetcloud_testkit::rng(seed);
    (0..n)
        .map(|_| {
            [
                offset[0] + scale * r.gen::<f64>(),
                offset[1] + scale * r.gen::<f64>(),
            ]
        })
        .collect()
}

/// A random point inside a random triangle of the mesh (a convex combination of its corners).
fn interior_points(mesh: &PlanarMesh, seed: u64, n: usize) -> Vec<[f64; 2]> {
    let mut r = tetcloud_testkit::rng(seed);
    let p = mesh.points();
    let tris = mesh.triangles();
    (0..n)
        .map(|_| {
            let t = tris[r.gen_range(0..tris.len())];
            let (mut a, mut b) = (r.gen::<f64>(), r.gen::<f64>());
            if a + b > 1.0 {
                (a, b) = (1.0 - a, 1.0 - b);
            }
            let [p0, p1, p2] = t.map(|v| p[v as usize]);
            std::array::from_fn(|k| p0[k] + a * (p1[k] - p0[k]) + b * (p2[k] - p0[k]))
        })
        .collect()
}

/// Whether `q` is strictly inside the convex hull, by exact `orient2d` against its edges.
fn strictly_inside_hull(mesh: &PlanarMesh, q: [f64; 2]) -> bool {
    let p = mesh.points();
    let hull = mesh.hull();
    (0..hull.len()).all(|k| {
        let (a, b) = (p[hull[k] as usize], p[hull[(k + 1) % hull.len()] as usize]);
        orient2d(a, b, q) == Orientation::Positive
    })
}

proptest! {
    #![proptest_config(config(48))]

    /// Both interpolants reproduce a linear field f = c + g·(s, t) at random interior points,
    /// to rounding (relative to the field's magnitude over the box).
    #[test]
    fn linear_fields_are_reproduced(
        seed in any::<u64>(),
        n in 3usize..300,
        scale in prop::sample::select(vec![1e-6, 1.0, 1e3, 1e6]),
        offset in prop::sample::select(vec![0.0, -3.0, 4.5e5]),
        g in prop::array::uniform2(-10.0f64..10.0),
        c in -100.0f64..100.0,
    ) {
        let pts = random_points(seed, n, scale, [offset, offset * 0.5]);
        let f = |p: [f64; 2]| c + g[0] * (p[0] - offset) + g[1] * (p[1] - offset * 0.5);
        let values: Vec<f64> = pts.iter().map(|&p| f(p)).collect();
        let mesh = PlanarMesh::new(&pts, &values);
        prop_assume!(mesh.is_ok(), "degenerate sample set");
        let Ok(mesh) = mesh else { return Ok(()) };
        let magnitude = c.abs() + (g[0].abs() + g[1].abs()) * scale;
        for method in [Interpolation::Linear, Interpolation::NaturalNeighbor] {
            let eval = mesh.evaluator(method);
            for q in interior_points(&mesh, seed ^ 1, 50) {
                let v = eval.value(q);
                if v.is_none() {
                    // Rounding the convex combination can push it out of a hull sliver:
                    // allowed only if it is, exactly, not strictly inside the hull.
                    prop_assert!(!strictly_inside_hull(&mesh, q), "{method:?} at {q:?} inside the hull gave None");
                    continue;
                }
                let err = (v.unwrap_or(f64::NAN) - f(q)).abs();
                prop_assert!(err <= 1e-12 * magnitude, "{method:?}: error {err:e} at {q:?} (scale {magnitude:e})");
            }
            // Outside the hull: no value.
            let (lo, hi) = mesh.bounds();
            prop_assert_eq!(eval.value([hi[0] + scale, lo[1]]), None);
            prop_assert_eq!(eval.value([f64::NAN, lo[1]]), None);
        }
    }

    /// Linear isolines: every vertex, evaluated by the linear interpolant, is on the level.
    #[test]
    fn linear_isolines_lie_on_their_level(seed in any::<u64>(), n in 3usize..200) {
        let pts = random_points(seed, n, 1.0, [0.0, 0.0]);
        let mut r = tetcloud_testkit::rng(seed ^ 7);
        let values: Vec<f64> = pts.iter().map(|p| (4.0 * p[0]).sin() + p[1] * p[1] + 0.1 * r.gen::<f64>()).collect();
        let Ok(mesh) = PlanarMesh::new(&pts, &values) else { return Ok(()) };
        let [lo, hi] = mesh.value_range();
        let levels: Vec<f64> = (1..8).map(|k| lo + (hi - lo) * f64::from(k) / 8.0).collect();
        let eval = mesh.evaluator(Interpolation::Linear);
        let mut checked = 0;
        let pts = mesh.points();
        // Rounding the vertex position by an ulp moves it across a sliver triangle, where the
        // interpolant is steep: the tolerance is the conditioning, |∇f| · ulp, plus rounding.
        let vals = mesh.values();
        let steepest = mesh.triangles().iter().filter_map(|t| {
            tetcloud_geom::simplex::triangle_gradient(
                t.map(|v| DVec3::new(pts[v as usize][0], pts[v as usize][1], 0.0)),
                t.map(|v| vals[v as usize]),
            )
        }).map(|g| g.length()).fold(0.0, f64::max);
        let tolerance = 1e-12 * (hi - lo) + 8.0 * f64::EPSILON * steepest;
        let centroid = pts.iter().fold([0.0, 0.0], |c, p| [c[0] + p[0], c[1] + p[1]]).map(|c| c / pts.len() as f64);
        for line in isolines_linear(&mesh, &levels) {
            for seg in &line.segments {
                for p in seg {
                    // A vertex on a hull edge may round to just outside the hull: evaluate it
                    // 1e-13 of the way towards the interior (which moves the field by at most
                    // 1e-13 · distance · |∇f|, added to the tolerance).
                    let mut tolerance = tolerance;
                    let v = eval.value(*p).or_else(|| {
                        let d = ((centroid[0] - p[0]).powi(2) + (centroid[1] - p[1]).powi(2)).sqrt();
                        tolerance += 1e-13 * d * steepest;
                        eval.value(std::array::from_fn(|k| p[k] + 1e-13 * (centroid[k] - p[k])))
                    });
                    prop_assert!(v.is_some(), "an isoline vertex {p:?} is outside the hull");
                    let err = (v.unwrap_or(f64::NAN) - line.level).abs();
                    prop_assert!(err <= tolerance, "off the level by {err:e} (tolerance {tolerance:e})");
                    checked += 1;
                }
            }
        }
        prop_assert!(checked > 0 || n < 6);
    }
}

/// The linear isolines of one level form closed loops or end on the hull: every vertex is
/// shared by exactly two segments unless it is on a hull edge (watertight: shared edges give
/// the same bits in both triangles).
#[test]
fn linear_isolines_are_watertight() {
    let pts = random_points(11, 400, 2.0, [-1.0, -1.0]);
    let values: Vec<f64> = pts.iter().map(|p| p[0] * p[0] + p[1] * p[1]).collect();
    let mesh = PlanarMesh::new(&pts, &values).unwrap();
    let line = &isolines_linear(&mesh, &[0.5])[0];
    let mut ends: std::collections::HashMap<[u64; 2], usize> = Default::default();
    for seg in &line.segments {
        for p in seg {
            *ends.entry(p.map(f64::to_bits)).or_default() += 1;
        }
    }
    // The circle of radius √0.5 lies inside the hull of points in [−1, 1]²: all loops close.
    assert!(line.segments.len() > 20);
    assert!(
        ends.values().all(|&c| c == 2),
        "open ends: {:?}",
        ends.values().filter(|&&c| c != 2).count()
    );
}

/// Natural-neighbour isolines traced on a grid lie on the level of the natural-neighbour
/// interpolant itself (the crossing points are refined onto it).
#[test]
fn natural_isolines_lie_on_their_level() {
    let pts = random_points(5, 150, 1.0, [0.0, 0.0]);
    let values: Vec<f64> = pts
        .iter()
        .map(|p| (5.0 * p[0]).sin() * (3.0 * p[1]).cos())
        .collect();
    let mesh = PlanarMesh::new(&pts, &values).unwrap();
    let eval = mesh.evaluator(Interpolation::NaturalNeighbor);
    let grid = Grid {
        origin: [0.0, 0.0],
        step: [1.0 / 80.0, 1.0 / 80.0],
        nx: 81,
        ny: 81,
    };
    let field: Vec<Option<f64>> = (0..81 * 81)
        .map(|k| eval.value(grid.node(k % 81, k / 81)))
        .collect();
    let levels = [-0.5, -0.1, 0.0, 0.3, 0.6];
    let lines = isolines_on_grid(&grid, &field, &levels, &|p| eval.value(p));
    let mut worst = 0.0f64;
    let mut count = 0;
    for line in &lines {
        assert!(
            !line.segments.is_empty(),
            "level {} drew nothing",
            line.level
        );
        for seg in &line.segments {
            for p in seg {
                let v = eval
                    .value(*p)
                    .expect("isoline vertices are inside the hull");
                worst = worst.max((v - line.level).abs());
                count += 1;
            }
        }
    }
    assert!(count > 500);
    assert!(worst <= 1e-13, "worst distance from the level: {worst:e}");
}

/// Sibson's interpolant is C¹ away from the data points, the linear one is not: across the
/// interior Delaunay edges, the one-sided derivatives along the edge normal agree for natural
/// neighbours (their gap shrinks with the step, like O(h)) while the linear interpolant keeps
/// its kinks. And at random points away from the data, central differences with steps h and
/// h/2 agree.
#[test]
fn natural_neighbour_is_c1_away_from_the_data() {
    let pts = random_points(3, 60, 1.0, [0.0, 0.0]);
    let values: Vec<f64> = pts
        .iter()
        .map(|p| (3.0 * p[0]).sin() + p[0] * p[1])
        .collect();
    let mesh = PlanarMesh::new(&pts, &values).unwrap();
    let nn = mesh.evaluator(Interpolation::NaturalNeighbor);
    let linear = mesh.evaluator(Interpolation::Linear);
    let p = mesh.points();
    // Interior edges: shared by two triangles.
    let mut count: std::collections::HashMap<(u32, u32), u32> = Default::default();
    for t in mesh.triangles() {
        for k in 0..3 {
            let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
            *count.entry((a, b)).or_default() += 1;
        }
    }
    let gap = |eval: &tetcloud_planar::Evaluator<'_>, q: [f64; 2], n: [f64; 2], h: f64| {
        let f = |d: f64| eval.value([q[0] + d * n[0], q[1] + d * n[1]]);
        let (fm, f0, fp) = (f(-h)?, f(0.0)?, f(h)?);
        Some(((fp - f0) / h - (f0 - fm) / h).abs())
    };
    let (mut nn_ratio_ok, mut edges, mut linear_kinks) = (0, 0, 0);
    for (&(a, b), &c) in &count {
        if c != 2 {
            continue;
        }
        let (pa, pb) = (p[a as usize], p[b as usize]);
        let d = [pb[0] - pa[0], pb[1] - pa[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let n = [-d[1] / len, d[0] / len];
        let q = [(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0];
        let h = 1e-3 * len;
        let (Some(g1), Some(g2)) = (gap(&nn, q, n, h), gap(&nn, q, n, h / 10.0)) else {
            continue;
        };
        edges += 1;
        // O(h): ten times smaller step, about ten times smaller gap (or at rounding level).
        if g2 <= g1 / 5.0 || g2 < 1e-6 {
            nn_ratio_ok += 1;
        }
        if gap(&linear, q, n, h / 10.0).is_some_and(|g| g > 1e-3) {
            linear_kinks += 1;
        }
    }
    assert!(edges > 50, "{edges} interior edges");
    assert_eq!(
        nn_ratio_ok, edges,
        "natural neighbours: a derivative jump across an edge"
    );
    assert!(
        linear_kinks > edges / 2,
        "the test must see the linear interpolant's kinks ({linear_kinks} of {edges})"
    );

    // Central differences at random points away from the samples.
    let mut r = tetcloud_testkit::rng(9);
    let mut tested = 0;
    while tested < 200 {
        let q = [0.2 + 0.6 * r.gen::<f64>(), 0.2 + 0.6 * r.gen::<f64>()];
        let nearest = p
            .iter()
            .map(|s| ((s[0] - q[0]).powi(2) + (s[1] - q[1]).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        if nearest < 0.02 {
            continue;
        }
        let grad = |h: f64| -> Option<[f64; 2]> {
            let f = |x: f64, y: f64| nn.value([q[0] + x, q[1] + y]);
            Some([
                (f(h, 0.0)? - f(-h, 0.0)?) / (2.0 * h),
                (f(0.0, h)? - f(0.0, -h)?) / (2.0 * h),
            ])
        };
        let (Some(a), Some(b)) = (grad(1e-4), grad(5e-5)) else {
            continue;
        };
        let diff = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let size = (a[0].powi(2) + a[1].powi(2)).sqrt();
        assert!(
            diff <= 1e-3 * (1.0 + size),
            "central differences disagree at {q:?}: {a:?} vs {b:?}"
        );
        tested += 1;
    }
}

/// Points in a tilted plane (integer coordinates, exactly coplanar) are detected; the frame is
/// an isometry, so the 2D triangulation interpolates a 3D linear field exactly; moving one point
/// off the plane by one ulp makes the set non-planar (the detection is exact).
#[test]
fn tilted_coplanar_points_are_detected_and_projected() {
    let mut r = tetcloud_testkit::rng(21);
    // The plane 2x − 3y + 6z = 6k has integer points (x, y) with x ≡ 3y (mod 6)... use
    // z = (x + 2y) / 4 with x, y multiples of 4: exactly representable.
    let pts: Vec<DVec3> = (0..300)
        .map(|_| {
            let (x, y) = (
                4.0 * f64::from(r.gen_range(-50..50)),
                4.0 * f64::from(r.gen_range(-50..50)),
            );
            DVec3::new(x, y, (x + 2.0 * y) / 4.0 + 1000.0)
        })
        .collect();
    let frame = detect_plane(&pts).expect("coplanar");
    let n = DVec3::new(1.0, 2.0, -4.0).normalize();
    assert!(
        (frame.normal.dot(n).abs() - 1.0).abs() < 1e-14,
        "normal {:?}",
        frame.normal
    );
    for pair in pts.windows(2) {
        let (a, b) = (frame.to_plane(pair[0]), frame.to_plane(pair[1]));
        let d2 = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        assert!((d2 - pair[0].distance(pair[1])).abs() <= 1e-12 * 400.0);
        assert!((frame.to_world(a) - pair[0]).length() <= 1e-12 * 1000.0);
    }
    // A 3D linear field, interpolated in the plane's coordinates.
    let g = DVec3::new(0.5, -1.25, 2.0);
    let values: Vec<f64> = pts.iter().map(|p| g.dot(*p)).collect();
    let st: Vec<[f64; 2]> = pts.iter().map(|p| frame.to_plane(*p)).collect();
    let mesh = PlanarMesh::new(&st, &values).unwrap();
    let eval = mesh.evaluator(Interpolation::Linear);
    for q in interior_points(&mesh, 4, 100) {
        let exact = g.dot(frame.to_world(q));
        assert!((eval.value(q).unwrap() - exact).abs() <= 1e-12 * 2000.0);
    }
    let mut off = pts.clone();
    off[17].z = f64::from_bits(off[17].z.to_bits() + 1);
    assert!(detect_plane(&off).is_none());
}
