//! Isosurfaces checked against what they must be: closed 2-manifolds of the right genus on
//! sphere and torus fields, vertices on the isovalue, triangles facing increasing values,
//! the sphere's area converging to 4πr², exact ties on lattices, independent levels,
//! bit-identical output at any thread count.

#![allow(clippy::unwrap_used)]

use std::collections::{HashMap, HashSet};

use proptest::prelude::*;
use tetcloud_geom::simplex::tet_gradient;
use tetcloud_geom::{DVec3, TetMesh, FACE_VERTICES, NO_NEIGHBOR};
use tetcloud_isosurface::{Estimator, ExtractOptions, Isosurface, IsosurfaceError, Ties, Topology};
use tetcloud_testkit::random_points;

/// A generic centre, so no symmetry of the cube lines up with the sphere.
const CENTRE: DVec3 = DVec3::new(0.0131, -0.0207, 0.0073);

/// The bound on [`interpolated_error`], in units of `ε·(|f_a| + |f_b|)`: the crossing's own
/// rounding (t, then p) and the projection's.
const ROUNDING: f64 = 4.0;

fn delaunay(points: Vec<DVec3>) -> TetMesh {
    tetcloud_delaunay::triangulate(points).unwrap().mesh
}

fn sphere_field(mesh: &TetMesh) -> Vec<f64> {
    mesh.points.iter().map(|p| (*p - CENTRE).length()).collect()
}

/// Distance to the unit circle in z = 0, as in `data/torus.csv` but unsmoothed.
fn torus_distance(p: DVec3) -> f64 {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    ((rho - 1.0).powi(2) + p.z * p.z).sqrt()
}

/// What an independent check finds: counts of boundary edges and of defects, and `V − E + F`.
#[derive(Debug, PartialEq, Eq)]
struct Independent {
    boundary_edges: usize,
    /// Edges in more than two triangles or twice in one direction, vertices whose link is not
    /// one cycle or one path, and repeated vertex sets.
    defects: usize,
    euler: i64,
}

/// Checks `triangles` with hash maps and link walks, sharing no code with `Topology`.
fn independent(triangles: &[[u32; 3]]) -> Independent {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    let mut sets = HashSet::new();
    let mut defects = 0;
    let mut links: HashMap<u32, Vec<(u32, u32)>> = HashMap::new();
    for t in triangles {
        let mut s = *t;
        s.sort_unstable();
        if !sets.insert(s) || s[0] == s[1] || s[1] == s[2] {
            defects += 1;
        }
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            links
                .entry(t[k])
                .or_default()
                .push((t[(k + 1) % 3], t[(k + 2) % 3]));
        }
    }
    let mut undirected: HashMap<(u32, u32), usize> = HashMap::new();
    for (&(a, b), &n) in &directed {
        if n > 1 {
            defects += 1;
        }
        *undirected.entry((a.min(b), a.max(b))).or_default() += n;
    }
    let mut boundary_edges = 0;
    for &n in undirected.values() {
        match n {
            1 => boundary_edges += 1,
            2 => {}
            _ => defects += 1,
        }
    }
    // The link of each vertex: successor map b → c over its triangles (v, b, c).
    for link in links.values() {
        let next: HashMap<u32, u32> = link.iter().copied().collect();
        if next.len() != link.len() {
            defects += 1;
            continue;
        }
        let targets: HashSet<u32> = next.values().copied().collect();
        // A path starts at a vertex nobody points to; a cycle anywhere.
        let starts: Vec<u32> = next
            .keys()
            .filter(|k| !targets.contains(k))
            .copied()
            .collect();
        let start = match starts.len() {
            0 => link[0].0,
            1 => starts[0],
            _ => {
                defects += 1;
                continue;
            }
        };
        let (mut v, mut steps) = (start, 0);
        while let Some(&w) = next.get(&v) {
            steps += 1;
            v = w;
            if v == start || steps > link.len() {
                break;
            }
        }
        if steps != link.len() {
            defects += 1;
        }
    }
    let vertices: HashSet<u32> = triangles.iter().flatten().copied().collect();
    Independent {
        boundary_edges,
        defects,
        euler: vertices.len() as i64 - undirected.len() as i64 + triangles.len() as i64,
    }
}

/// The topology agrees with the independent check, and is a closed manifold with `χ`.
fn assert_closed(triangles: &[[u32; 3]], chi: i64) {
    let t = Topology::of(triangles);
    let ind = independent(triangles);
    assert_eq!(
        ind,
        Independent {
            boundary_edges: 0,
            defects: 0,
            euler: chi
        },
        "{t:?}"
    );
    assert!(t.is_closed_manifold(), "{t:?}");
    assert_eq!(t.euler_characteristic(), chi, "{t:?}");
}

/// The largest error of the field interpolated at a vertex (along its mesh edge: the vertex is
/// projected on the edge, and the ends' values interpolated linearly) against its isovalue, in
/// units of the rounding `ε·(|f_a| + |f_b|)`. Also checks that every vertex lies on its edge
/// and inside the triangle's tetrahedron's edges.
fn interpolated_error(mesh: &TetMesh, f: &[f64], s: &Isosurface) -> f64 {
    let mut worst: f64 = 0.0;
    for (v, &[a, b]) in s.vertex_edges.iter().enumerate() {
        let (fa, fb) = (f[a as usize], f[b as usize]);
        let (pa, pb, q) = (
            mesh.points[a as usize],
            mesh.points[b as usize],
            s.positions[v],
        );
        let g = if a == b {
            assert_eq!(q, pa, "a tied vertex is its mesh vertex");
            fa
        } else {
            assert!(a < b);
            let t = (q - pa).dot(pb - pa) / (pb - pa).length_squared();
            assert!((-1e-15..=1.0 + 1e-15).contains(&t));
            let off = (q - (pa + (pb - pa) * t)).length();
            assert!(
                off <= 4.0 * f64::EPSILON * pa.abs().max(pb.abs()).max_element(),
                "off its edge"
            );
            fa + (fb - fa) * t
        };
        let unit = f64::EPSILON * (fa.abs() + fb.abs());
        worst = worst.max(if unit > 0.0 {
            (g - s.values[v]).abs() / unit
        } else {
            (g - s.values[v]).abs()
        });
    }
    for (tri, &t) in s.triangles.iter().zip(&s.triangle_tets) {
        let tet = mesh.tets[t as usize];
        for &v in tri {
            let e = s.vertex_edges[v as usize];
            assert!(
                tet.contains(&e[0]) && tet.contains(&e[1]),
                "vertex not on its tetrahedron"
            );
        }
    }
    worst
}

#[test]
fn sphere_is_closed_with_euler_characteristic_two() {
    for (seed, n) in [(1, 1000), (2, 3000), (3, 20_000)] {
        let mesh = delaunay(random_points(seed, n, 1.0, DVec3::ZERO));
        let f = sphere_field(&mesh);
        let s = Isosurface::extract(&mesh, &f, &[0.5]).unwrap();
        assert!(s.num_triangles() > 100);
        assert_closed(&s.triangles, 2);
        assert_eq!(s.topology().components, 1);
        assert!(s.values.iter().all(|&v| v == 0.5));
        assert!(s.triangle_levels.iter().all(|&l| l == 0));
    }
}

#[test]
fn vertices_lie_on_the_isovalue_of_the_interpolated_field() {
    let mesh = delaunay(random_points(4, 5000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    let s = Isosurface::extract(&mesh, &f, &[0.31, 0.5, 0.77]).unwrap();
    let err = interpolated_error(&mesh, &f, &s);
    println!("worst interpolated error: {err:.2} ε(|f_a| + |f_b|)");
    assert!(err <= ROUNDING, "{err}");
    // Each vertex's edge straddles its isovalue.
    for (v, &[a, b]) in s.vertex_edges.iter().enumerate() {
        let (fa, fb) = (f[a as usize], f[b as usize]);
        assert!(fa.min(fb) < s.values[v] && s.values[v] <= fa.max(fb));
    }
}

#[test]
fn triangles_and_normals_face_increasing_values() {
    let mesh = delaunay(random_points(5, 8000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    for estimator in [
        Estimator::Average,
        Estimator::VolumeWeighted,
        Estimator::LeastSquares,
    ] {
        let options = ExtractOptions {
            estimator,
            ..ExtractOptions::default()
        };
        let s = Isosurface::extract_with(&mesh, &f, &[0.5], &options).unwrap();
        for (tri, &t) in s.triangles.iter().zip(&s.triangle_tets) {
            let tet = mesh.tets[t as usize];
            let g = tet_gradient(
                tet.map(|v| mesh.points[v as usize]),
                tet.map(|v| f[v as usize]),
            )
            .unwrap();
            let p = tri.map(|v| s.positions[v as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            assert!(
                n.dot(g) > 0.0,
                "triangle against its tetrahedron's gradient"
            );
            // The exact field's gradient points radially outwards.
            let centroid = (p[0] + p[1] + p[2]) / 3.0;
            assert!(n.dot(centroid - CENTRE) > 0.0, "triangle facing inwards");
        }
        for (n, p) in s.normals.iter().zip(&s.positions) {
            assert!((n.length() - 1.0).abs() < 1e-15);
            assert!(n.dot((*p - CENTRE).normalize()) > 0.5, "{estimator:?}");
        }
    }
}

#[test]
fn sphere_area_converges_to_four_pi_r_squared() {
    let r: f64 = 0.5;
    let exact = 4.0 * std::f64::consts::PI * r * r;
    println!("| points | triangles | area | relative error |");
    println!("|---|---|---|---|");
    let mut errors = Vec::new();
    for (seed, n) in [(11, 1_000), (12, 8_000), (13, 64_000), (14, 512_000)] {
        let mesh = delaunay(random_points(seed, n, 1.0, DVec3::ZERO));
        let f = sphere_field(&mesh);
        let s = Isosurface::extract(&mesh, &f, &[r]).unwrap();
        assert_closed(&s.triangles, 2);
        let err = (s.area() - exact).abs() / exact;
        println!(
            "| {n} | {} | {:.6} | {err:.3e} |",
            s.num_triangles(),
            s.area()
        );
        errors.push(err);
    }
    // Second order: the error falls about 4× per halving of the spacing (8× the points).
    // Measured (these seeds): 5.08e-2, 1.37e-2, 3.18e-3, 7.84e-4 (ratios 3.7, 4.3, 4.1).
    for w in errors.windows(2) {
        assert!(w[1] < w[0] / 3.0, "{errors:?}");
    }
    assert!(errors[0] < 0.06 && errors[3] < 1e-3, "{errors:?}");
}

#[test]
fn torus_has_euler_characteristic_zero() {
    let mesh = delaunay(random_points(6, 20_000, 1.6, DVec3::ZERO));
    let f: Vec<f64> = mesh.points.iter().map(|&p| torus_distance(p)).collect();
    let s = Isosurface::extract(&mesh, &f, &[0.3]).unwrap();
    assert_closed(&s.triangles, 0);
    assert_eq!(s.topology().components, 1);
}

#[test]
fn levels_do_not_interact() {
    let mesh = delaunay(random_points(7, 4000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    let levels = [0.6, 0.3, 0.45];
    let all = Isosurface::extract(&mesh, &f, &levels).unwrap();
    assert_eq!(all.levels, levels);
    let mut offset = 0;
    for (k, &c) in levels.iter().enumerate() {
        let one = Isosurface::extract(&mesh, &f, &[c]).unwrap();
        let range = all.level_triangles(k);
        assert_eq!(range.len(), one.num_triangles());
        let shifted: Vec<[u32; 3]> = one
            .triangles
            .iter()
            .map(|t| t.map(|v| v + offset))
            .collect();
        assert_eq!(all.triangles[range.clone()], shifted[..]);
        let vr = offset as usize..offset as usize + one.num_vertices();
        assert_eq!(all.positions[vr.clone()], one.positions[..]);
        assert_eq!(all.normals[vr.clone()], one.normals[..]);
        assert!(all.values[vr].iter().all(|&v| v == c));
        assert_closed(&all.triangles[range], 2);
        offset += one.num_vertices() as u32;
    }
    // Nested spheres: every level is its own closed component.
    assert_eq!(all.topology().components, 3);
    assert_eq!(all.topology().euler_characteristic(), 6);
}

/// All the bits of a surface.
fn bits(s: &Isosurface) -> Vec<u64> {
    let mut out: Vec<u64> = s
        .positions
        .iter()
        .chain(&s.normals)
        .flat_map(|p| p.to_array())
        .chain(s.values.iter().copied())
        .map(f64::to_bits)
        .collect();
    out.extend(s.triangles.iter().flatten().map(|&v| u64::from(v)));
    out.extend(s.vertex_edges.iter().flatten().map(|&v| u64::from(v)));
    out.extend(s.triangle_levels.iter().map(|&v| u64::from(v)));
    out.extend(s.triangle_tets.iter().map(|&v| u64::from(v)));
    out
}

#[test]
fn bit_identical_at_any_thread_count() {
    let mesh = delaunay(random_points(8, 30_000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    let lattice = kuhn(12);
    let g = integer_sphere(&lattice);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let a = Isosurface::extract(&mesh, &f, &[0.25, 0.5]).unwrap();
            let b = Isosurface::extract(&lattice, &g, &[16.0, 25.0]).unwrap();
            (bits(&a), bits(&b))
        })
    };
    let one = run(1);
    assert!(!one.0.is_empty() && !one.1.is_empty());
    for threads in [2, 3, 8] {
        assert!(run(threads) == one, "{threads} threads differ from one");
    }
}

/// A Kuhn lattice with integer coordinates in `[-n/2, n/2]³`.
fn kuhn(n: usize) -> TetMesh {
    tetcloud_geom::lattice::kuhn_lattice([n; 3], DVec3::ONE, DVec3::splat(-(n as f64) / 2.0))
}

/// `x² + y² + z²` on integer points: many vertices tie with integer isovalues (25 = 3² + 4²
/// = 5², …).
fn integer_sphere(mesh: &TetMesh) -> Vec<f64> {
    mesh.points.iter().map(|p| p.length_squared()).collect()
}

#[test]
fn lattice_ties_stay_manifold_and_collapse_zero_area_triangles() {
    let mesh = kuhn(14);
    let f = integer_sphere(&mesh);
    for level in [4.0, 9.0, 16.0, 25.0, 27.0, 36.0] {
        let ties = f.iter().filter(|&&v| v == level).count();
        assert!(ties >= 6, "level {level} has {ties} ties");
        let keep = Isosurface::extract_with(
            &mesh,
            &f,
            &[level],
            &ExtractOptions {
                ties: Ties::Keep,
                ..ExtractOptions::default()
            },
        )
        .unwrap();
        assert_closed(&keep.triangles, 2);
        let zero_area = |s: &Isosurface| {
            (0..s.num_triangles())
                .filter(|&t| s.triangle_area(t) == 0.0)
                .count()
        };
        assert!(
            zero_area(&keep) > 0,
            "level {level}: the tie rule alone leaves none?"
        );
        let s = Isosurface::extract(&mesh, &f, &[level]).unwrap();
        assert_closed(&s.triangles, 2);
        assert_eq!(zero_area(&s), 0, "level {level}");
        assert!((s.area() - keep.area()).abs() < 1e-12 * keep.area());
        assert!(interpolated_error(&mesh, &f, &s) <= ROUNDING);
        // Tied vertices are mesh vertices, exactly.
        let pinned = s.vertex_edges.iter().filter(|e| e[0] == e[1]).count();
        assert_eq!(pinned, ties);
        for (v, e) in s.vertex_edges.iter().enumerate() {
            if e[0] == e[1] {
                assert_eq!(s.positions[v], mesh.points[e[0] as usize]);
            }
        }
    }
}

#[test]
fn a_maximum_at_the_isovalue_leaves_nothing_after_collapse() {
    let mesh = kuhn(6);
    let f: Vec<f64> = mesh.points.iter().map(|p| -p.length_squared()).collect();
    let options = |ties| ExtractOptions {
        ties,
        ..ExtractOptions::default()
    };
    let keep = Isosurface::extract_with(&mesh, &f, &[0.0], &options(Ties::Keep)).unwrap();
    // The tie rule's surface: a closed sphere of zero size around the origin.
    assert_closed(&keep.triangles, 2);
    assert_eq!(keep.area(), 0.0);
    let s = Isosurface::extract_with(&mesh, &f, &[0.0], &options(Ties::Collapse)).unwrap();
    assert_eq!(s.num_triangles(), 0);
    assert_eq!(s.num_vertices(), 0);
}

#[test]
fn a_saddle_at_the_isovalue_stays_manifold() {
    // x² + y² − z² = 0 is a double cone, pinched at the origin (a tie).
    let mesh = kuhn(10);
    let origin = mesh.points.iter().position(|p| *p == DVec3::ZERO).unwrap() as u32;
    let f: Vec<f64> = mesh
        .points
        .iter()
        .map(|p| p.x * p.x + p.y * p.y - p.z * p.z)
        .collect();
    for ties in [Ties::Keep, Ties::Collapse] {
        let options = ExtractOptions {
            ties,
            ..ExtractOptions::default()
        };
        let s = Isosurface::extract_with(&mesh, &f, &[0.0], &options).unwrap();
        let t = s.topology();
        assert!(t.is_manifold(), "{ties:?}: {t:?}");
        let ind = independent(&s.triangles);
        assert_eq!(ind.defects, 0, "{ties:?}");
        assert!(t.boundary_edges > 0);
        assert!(interpolated_error(&mesh, &f, &s) <= ROUNDING);
        let zero_area = (0..s.num_triangles())
            .filter(|&t| s.triangle_area(t) == 0.0)
            .count();
        let collapsed = s.vertex_edges.iter().filter(|e| e[0] == e[1]).count();
        println!("{ties:?}: {zero_area} zero-area triangles, {collapsed} collapsed ties");
        if ties == Ties::Collapse {
            // The other ties on the cone merge; the apex's two crossings (one on each nappe,
            // on the edges to (0, 0, ±1)) would pinch, so they stay apart, both at the origin.
            assert_eq!(zero_area, 0);
            assert!(collapsed > 0);
            assert!(!s.vertex_edges.contains(&[origin, origin]));
            let at_apex = s.positions.iter().filter(|p| **p == DVec3::ZERO).count();
            assert_eq!(at_apex, 2);
        }
    }
}

#[test]
fn levels_outside_the_data_give_nothing() {
    let mesh = kuhn(4);
    let f = integer_sphere(&mesh);
    let s = Isosurface::extract(&mesh, &f, &[-1.0, 1e9]).unwrap();
    assert_eq!(s.num_triangles(), 0);
    assert_eq!(s.levels, vec![-1.0, 1e9]);
    // At the minimum exactly, every vertex is above: nothing either.
    let s = Isosurface::extract(&mesh, &f, &[0.0]).unwrap();
    assert_eq!(s.num_triangles(), 0);
}

#[test]
fn bad_input_is_an_error() {
    let mesh = kuhn(2);
    let f = integer_sphere(&mesh);
    let err = |r: Result<Isosurface, IsosurfaceError>| r.unwrap_err();
    assert!(matches!(
        err(Isosurface::extract(&mesh, &f[1..], &[1.0])),
        IsosurfaceError::ValueCount { .. }
    ));
    let mut nan = f.clone();
    nan[3] = f64::NAN;
    assert!(matches!(
        err(Isosurface::extract(&mesh, &nan, &[1.0])),
        IsosurfaceError::NonFiniteValue { vertex: 3, .. }
    ));
    let e = err(Isosurface::extract(&mesh, &f, &[1.0, f64::INFINITY]));
    assert!(matches!(
        e,
        IsosurfaceError::NonFiniteLevel { index: 1, .. }
    ));
    assert_eq!(e.to_string(), "isovalue number 1 is not finite (inf)");
    let mut broken = mesh.clone();
    broken.tets[0][2] = 999;
    assert!(matches!(
        err(Isosurface::extract(&broken, &f, &[1.0])),
        IsosurfaceError::BadVertex {
            tet: 0,
            vertex: 999,
            ..
        }
    ));
    assert!(matches!(
        err(Isosurface::extract_with_gradients(
            &mesh,
            &f,
            &[1.0],
            &[],
            Ties::Keep
        )),
        IsosurfaceError::GradientCount { .. }
    ));
}

#[test]
fn zero_gradients_fall_back_to_face_normals() {
    let mesh = delaunay(random_points(9, 2000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    let zero = vec![DVec3::ZERO; mesh.num_vertices()];
    let s = Isosurface::extract_with_gradients(&mesh, &f, &[0.5], &zero, Ties::Collapse).unwrap();
    for (n, p) in s.normals.iter().zip(&s.positions) {
        assert!((n.length() - 1.0).abs() < 1e-15);
        assert!(n.dot((*p - CENTRE).normalize()) > 0.5);
    }
}

/// The hull faces and hull edges of `mesh`, as sorted vertex sets.
fn hull(mesh: &TetMesh) -> (HashSet<[u32; 3]>, HashSet<[u32; 2]>) {
    let mut faces = HashSet::new();
    let mut edges = HashSet::new();
    for (t, nb) in mesh.neighbors.iter().enumerate() {
        for (i, &n) in nb.iter().enumerate() {
            if n == NO_NEIGHBOR {
                let mut f = FACE_VERTICES[i].map(|k| mesh.tets[t][k]);
                f.sort_unstable();
                faces.insert(f);
                for (a, b) in [(0, 1), (0, 2), (1, 2)] {
                    edges.insert([f[a], f[b]]);
                }
            }
        }
    }
    (faces, edges)
}

/// Every boundary edge of `s` runs across a hull face of the mesh (or along a hull edge).
fn assert_boundary_on_hull(mesh: &TetMesh, s: &Isosurface) {
    let (faces, edges) = hull(mesh);
    let mut count: HashMap<[u32; 2], usize> = HashMap::new();
    for t in &s.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *count.entry([a.min(b), a.max(b)]).or_default() += 1;
        }
    }
    for (e, _) in count.iter().filter(|(_, &n)| n == 1) {
        let mut ids: Vec<u32> = e.iter().flat_map(|&v| s.vertex_edges[v as usize]).collect();
        ids.sort_unstable();
        ids.dedup();
        let on_hull = match ids[..] {
            [a, b, c] => faces.contains(&[a, b, c]),
            [a, b] => edges.contains(&[a, b]),
            _ => false,
        };
        assert!(on_hull, "boundary edge {e:?} over mesh vertices {ids:?}");
    }
}

proptest! {
    #![proptest_config(tetcloud_testkit::proptest_config(48, 0x15_0501))]

    /// Any level on a random cloud: a manifold whose boundary lies on the hull, with vertices
    /// on the isovalue.
    #[test]
    fn random_clouds_and_levels(seed in 0u64..1_000_000, n in 20usize..600, c in -0.2..1.9f64) {
        let mesh = delaunay(random_points(seed, n, 1.0, DVec3::ZERO));
        let f = sphere_field(&mesh);
        let s = Isosurface::extract(&mesh, &f, &[c]).unwrap();
        prop_assert!(s.topology().is_manifold(), "{:?}", s.topology());
        prop_assert_eq!(independent(&s.triangles).defects, 0);
        assert_boundary_on_hull(&mesh, &s);
        prop_assert!(interpolated_error(&mesh, &f, &s) <= ROUNDING);
    }

    /// Small integer values on a lattice, integer levels: ties everywhere, with both tie
    /// treatments.
    #[test]
    fn lattice_with_small_integer_values(
        n in 2usize..7,
        values in proptest::collection::vec(0i32..4, 512),
        level in 0i32..5,
        keep in any::<bool>(),
    ) {
        let mesh = kuhn(n);
        let f: Vec<f64> = (0..mesh.num_vertices()).map(|v| f64::from(values[v % values.len()])).collect();
        let options = ExtractOptions {
            ties: if keep { Ties::Keep } else { Ties::Collapse },
            ..ExtractOptions::default()
        };
        let s = Isosurface::extract_with(&mesh, &f, &[f64::from(level)], &options).unwrap();
        prop_assert!(s.topology().is_manifold(), "{:?}", s.topology());
        prop_assert_eq!(independent(&s.triangles).defects, 0);
        assert_boundary_on_hull(&mesh, &s);
        prop_assert!(interpolated_error(&mesh, &f, &s) <= ROUNDING);
    }
}

#[test]
fn estimating_only_the_needed_gradients_changes_no_bit() {
    let mesh = delaunay(random_points(10, 6000, 1.0, DVec3::ZERO));
    let f = sphere_field(&mesh);
    for estimator in [
        Estimator::Average,
        Estimator::VolumeWeighted,
        Estimator::LeastSquares,
    ] {
        let all = tetcloud_gradient::vertex_gradients(&mesh, &f, estimator).unwrap();
        let given =
            Isosurface::extract_with_gradients(&mesh, &f, &[0.2, 0.5], &all, Ties::Collapse)
                .unwrap();
        let options = ExtractOptions {
            estimator,
            ties: Ties::Collapse,
        };
        let estimated = Isosurface::extract_with(&mesh, &f, &[0.2, 0.5], &options).unwrap();
        assert!(bits(&given) == bits(&estimated), "{estimator:?}");
    }
}
