//! Probing: a linear field is returned exactly at random interior points, points outside the
//! hull give NaN, points exactly on faces, edges and vertices are found in a cell that
//! contains them.

use proptest::prelude::*;
use rand::Rng;
use tetcloud_geom::{orient3d, DVec3, Orientation, TetMesh, FACE_VERTICES};
use tetcloud_probe::{Location, Probe};

fn config(cases: u32) -> proptest::test_runner::Config {
    tetcloud_testkit::proptest_config(cases, 0x0000_9e0b)
}

/// Whether `q` is in the closed tetrahedron `t`, exactly.
fn contains(mesh: &TetMesh, t: u32, q: DVec3) -> bool {
    (0..4).all(|i| {
        let [a, b, c] = FACE_VERTICES[i].map(|s| mesh.points[mesh.tets[t as usize][s] as usize]);
        orient3d(a, b, c, q) != Orientation::Positive
    })
}

proptest! {
    #![proptest_config(config(32))]

    #[test]
    fn linear_fields_are_exact_inside_and_nan_outside(
        seed in any::<u64>(),
        n in 8usize..400,
        scale in prop::sample::select(vec![1e-3, 1.0, 1e4]),
        offset in prop::sample::select(vec![0.0, 7.5, -3e4]),
    ) {
        let pts = tetcloud_testkit::random_points(seed, n, scale, DVec3::splat(offset));
        let Ok(tri) = tetcloud_delaunay::triangulate(pts) else { return Ok(()) };
        let mesh = tri.mesh;
        let g = DVec3::new(0.7, -2.5, 1.25);
        let c = 3.0;
        let f = |p: DVec3| c + g.dot(p - DVec3::splat(offset));
        let values: Vec<f64> = mesh.points.iter().map(|&p| f(p)).collect();
        let probe = Probe::new(&mesh, &values).unwrap();
        let magnitude = c.abs() + g.abs().element_sum() * scale;
        let mut r = tetcloud_testkit::rng(seed ^ 0x55);
        let mut inside = 0;
        for _ in 0..200 {
            let q = DVec3::splat(offset) + DVec3::new(r.gen(), r.gen(), r.gen()) * scale;
            let s = probe.sample(q);
            match s.location {
                Location::Inside { tet } => {
                    inside += 1;
                    prop_assert!(contains(&mesh, tet, q));
                    let err = (s.value - f(q)).abs();
                    prop_assert!(err <= 1e-12 * magnitude, "value error {err:e} at {q} (scale {magnitude:e})");
                    prop_assert!((s.gradient - g).length() <= 1e-6 * g.length(), "gradient {} vs {g}", s.gradient);
                }
                Location::Outside => {
                    prop_assert!(s.value.is_nan() && s.gradient.is_nan());
                    // Outside means outside: no tetrahedron contains q.
                    prop_assert!((0..mesh.num_tets() as u32).all(|t| !contains(&mesh, t, q)));
                }
            }
        }
        prop_assert!(inside > 0 || n < 20);
        let far = DVec3::splat(offset + 3.0 * scale);
        prop_assert!(probe.sample(far).value.is_nan());
        prop_assert_eq!(probe.sample(DVec3::splat(f64::NAN)).location, Location::Outside);
    }
}

/// On a lattice (integer coordinates), points exactly on vertices, edges and faces.
#[test]
fn points_on_vertices_edges_and_faces_are_found() {
    let pts: Vec<DVec3> = (0..64)
        .map(|i| DVec3::new(f64::from(i % 4), f64::from((i / 4) % 4), f64::from(i / 16)))
        .collect();
    let mesh = tetcloud_delaunay::triangulate(pts).unwrap().mesh;
    let f: Vec<f64> = mesh
        .points
        .iter()
        .map(|p| 1.0 + p.x - 2.0 * p.y + 0.5 * p.z)
        .collect();
    let probe = Probe::new(&mesh, &f).unwrap();
    let exact = |q: DVec3| 1.0 + q.x - 2.0 * q.y + 0.5 * q.z;
    let mut queries: Vec<DVec3> = mesh.points.clone();
    // Edge midpoints, face points (half-integers on lattice planes), and the hull faces.
    for i in 0..7 {
        for j in 0..7 {
            for k in [0.0, 1.5, 3.0] {
                queries.push(DVec3::new(f64::from(i) * 0.5, f64::from(j) * 0.5, k));
            }
        }
    }
    for q in queries {
        let s = probe.sample(q);
        let Location::Inside { tet } = s.location else {
            panic!("{q} is in the closed hull but was reported outside");
        };
        assert!(contains(&mesh, tet, q));
        assert!(
            (s.value - exact(q)).abs() <= 1e-14,
            "{q}: {} vs {}",
            s.value,
            exact(q)
        );
    }
    // Just outside each hull face.
    for q in [
        DVec3::new(-1e-9, 1.0, 1.0),
        DVec3::new(1.0, 3.0 + 1e-9, 1.0),
        DVec3::new(1.0, 1.0, -1e-300),
    ] {
        assert_eq!(probe.sample(q).location, Location::Outside, "{q}");
    }
}

#[test]
fn vertex_gradients_are_interpolated_when_asked() {
    let pts = tetcloud_testkit::random_points(3, 200, 1.0, DVec3::ZERO);
    let mesh = tetcloud_delaunay::triangulate(pts).unwrap().mesh;
    let g = DVec3::new(1.0, 2.0, 3.0);
    let f: Vec<f64> = mesh.points.iter().map(|p| g.dot(*p)).collect();
    let probe = Probe::new(&mesh, &f)
        .unwrap()
        .with_vertex_gradients(tetcloud_gradient::Estimator::LeastSquares)
        .unwrap();
    let s = probe.sample(DVec3::splat(0.5));
    // Least squares reproduces a linear field's gradient at every vertex.
    assert!((s.smooth_gradient.unwrap() - g).length() < 1e-9);
    assert!(probe
        .sample(DVec3::splat(5.0))
        .smooth_gradient
        .unwrap()
        .is_nan());
}

#[test]
fn bad_meshes_are_refused() {
    use tetcloud_probe::ProbeError;
    let empty = TetMesh::default();
    assert_eq!(Probe::new(&empty, &[]).unwrap_err(), ProbeError::Empty);
    let mesh = TetMesh::from_tets(
        vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
        vec![[0, 1, 2, 3]],
    );
    assert!(matches!(
        Probe::new(&mesh, &[0.0]),
        Err(ProbeError::ValueCount { .. })
    ));
    let broken = TetMesh::from_tets(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2, 7]]);
    assert!(matches!(
        Probe::new(&broken, &[0.0; 3]),
        Err(ProbeError::BadVertex { vertex: 7, .. })
    ));
}
