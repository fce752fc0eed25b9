//! Delaunay, visibility order, render and isosurface extraction on arbitrary point sets
//! ([`check`]), decoded by [`point_set`]: general points, all on a line, all on a plane,
//! lattices, many duplicates, and up to a million copies of one point, with coordinates
//! and values from [`Input::number`] (NaN, ±∞, subnormals, 1e300, 1e8 offsets, 1e-6 and
//! 1e6 spacings).

use tetcloud_delaunay::{check_delaunay, check_topology, triangulate, DelaunayError};
use tetcloud_geom::{DVec3, TetMesh};
use tetcloud_isosurface::{Isosurface, IsosurfaceError};
use tetcloud_render::{
    Band, Camera, ColorMode, Contour, Projection, RenderError, Surfaces, TransferFunction,
    Transparency,
};

use crate::frame::{checked_order, render_checked, view_of};
use crate::input::Input;

/// The most points of a general, line, plane or duplicate set (the million copies are
/// separate), so that an iteration stays fast.
pub const MAX_POINTS: usize = 40;

/// The image size of the check's frame.
pub const PIXELS: u32 = 10;

/// A decoded point set with one value per point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSet {
    /// The points, duplicates and all.
    pub points: Vec<DVec3>,
    /// One value per point.
    pub values: Vec<f64>,
}

fn vec3(input: &mut Input<'_>) -> DVec3 {
    DVec3::new(input.number(), input.number(), input.number())
}

fn small3(input: &mut Input<'_>) -> DVec3 {
    DVec3::new(input.small(), input.small(), input.small())
}

/// A point set: the first byte picks the shape, the next bytes its parameters and points.
pub fn point_set(input: &mut Input<'_>) -> PointSet {
    let shape = input.u8();
    let n = input.choose(MAX_POINTS + 1);
    let points: Vec<DVec3> = match shape % 6 {
        // General points.
        0 => (0..n).map(|_| vec3(input)).collect(),
        // All on one line.
        1 => {
            let (a, d) = (vec3(input), vec3(input));
            (0..n).map(|_| a + d * input.small()).collect()
        }
        // All in one plane.
        2 => {
            let (a, u, v) = (vec3(input), vec3(input), vec3(input));
            (0..n)
                .map(|_| a + u * input.small() + v * input.small())
                .collect()
        }
        // A lattice (cospherical everywhere), origin and spacing from the numbers.
        3 => {
            let dims = [(); 3].map(|()| 1 + input.choose(4));
            let (origin, spacing) = (vec3(input), vec3(input));
            let mut p = Vec::new();
            for k in 0..dims[2] {
                for j in 0..dims[1] {
                    for i in 0..dims[0] {
                        p.push(origin + DVec3::new(i as f64, j as f64, k as f64) * spacing);
                    }
                }
            }
            p
        }
        // A few distinct points, repeated in any order.
        4 => {
            let distinct: Vec<DVec3> = (0..1 + input.choose(8)).map(|_| small3(input)).collect();
            (0..n)
                .map(|_| distinct[input.choose(distinct.len())])
                .collect()
        }
        // Many copies of one point (a million at the top), and a few others.
        _ => {
            let exponent = input.u8();
            let copies = if exponent == 0xff {
                1 << 20
            } else {
                1 << (exponent % 12)
            };
            let p = vec3(input);
            let mut points = vec![p; copies];
            points.extend((0..n % 6).map(|_| small3(input)));
            points
        }
    };
    let values = values(input, &points);
    PointSet { points, values }
}

/// One value per point: constant, linear in the position, each its own number, or linear
/// with one NaN.
fn values(input: &mut Input<'_>, points: &[DVec3]) -> Vec<f64> {
    let mode = input.u8();
    let big = points.len() > 4 * MAX_POINTS;
    match mode % 4 {
        0 => vec![input.number(); points.len()],
        2 if !big => points.iter().map(|_| input.number()).collect(),
        m => {
            let (g, c) = (small3(input), input.number());
            let mut v: Vec<f64> = points.iter().map(|p| g.dot(*p) + c).collect();
            if m == 3 && !v.is_empty() {
                let k = input.choose(v.len());
                v[k] = f64::NAN;
            }
            v
        }
    }
}

/// What [`triangulate`] must refuse, if anything: non-finite or too large coordinates first,
/// then a too small extent.
fn check_refusal(points: &[DVec3], e: &DelaunayError) {
    let message = e.to_string();
    assert!(!message.is_empty());
    // A walk that does not end is a bug, not a refusal.
    assert!(
        !matches!(e, DelaunayError::LocationDidNotEnd { .. }),
        "{message}"
    );
    let non_finite = points.iter().position(|p| !p.is_finite());
    match e {
        DelaunayError::NonFinite { index, .. } => assert_eq!(Some(*index), non_finite),
        _ => assert_eq!(non_finite, None, "{message}"),
    }
    if let DelaunayError::TooFewPoints { distinct } = e {
        let mut keys: Vec<[u64; 3]> = points
            .iter()
            .map(|p| p.to_array().map(|c| (c + 0.0).to_bits()))
            .collect();
        keys.sort_unstable();
        keys.dedup();
        assert!(
            keys.len() < 4 || *distinct < 4,
            "{message}: {} distinct",
            keys.len()
        );
    }
}

/// The camera of the check: the first byte picks perspective or orthographic, the eye is
/// the box's centre plus a decoded offset (inside, outside, far away, on a face plane).
fn camera(input: &mut Input<'_>, mesh: &TetMesh) -> Option<Camera> {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &p in &mesh.points {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let centre = lo * 0.5 + hi * 0.5;
    let size = (hi - lo).max_element();
    let kind = input.u8();
    let offset = small3(input) * (size / 16.0);
    let offset = if offset == DVec3::ZERO {
        DVec3::new(1.0, -2.0, 0.5) * size
    } else {
        offset
    };
    let projection = if kind & 1 == 0 {
        Projection::Perspective {
            fov_y_degrees: 10.0 + f64::from(kind % 150),
        }
    } else {
        Projection::Orthographic { height: size * 2.0 }
    };
    let up = if kind & 2 == 0 { DVec3::Z } else { DVec3::X };
    Camera::new(centre + offset, centre, up, projection, PIXELS, PIXELS).ok()
}

/// Bands over the value range: one grey band, two coloured ones, or none.
fn transfer(input: &mut Input<'_>, values: &[f64]) -> TransferFunction {
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (lo, hi) = if lo < hi { (lo, hi) } else { (-1.0, 1.0) };
    let mid = lo * 0.5 + hi * 0.5;
    let mode = if input.u8() & 1 == 0 {
        ColorMode::Constant
    } else {
        ColorMode::Mixture
    };
    let scale = [0.0, 1.0, 1e6, 1e300][input.choose(4)];
    let bands = match input.choose(3) {
        0 => vec![],
        1 => vec![Band::new([lo, hi.next_up()], [1.0; 3], [0.5, 1.0])],
        _ => vec![
            Band {
                color_hi: Some([0.2, 0.4, 1.0]),
                sigma: Some([0.0, 1.0, 1e3]),
                ..Band::new([lo, mid], [1.0, 0.2, 0.1], [0.0, 1.0])
            },
            Band::new([mid, hi.next_up()], [0.1, 1.0, 0.2], [1.0, 0.0]),
        ],
    };
    TransferFunction::new(bands.clone(), scale, mode)
        .or_else(|_| TransferFunction::new(vec![], 1.0, mode))
        .expect("an empty transfer function is valid")
}

/// Decodes a point set and a view from `data` and runs the pipeline: triangulate (refusals
/// must be the documented ones), the exact validators, the power-sort order verified face
/// by face, a frame with a contour (finite, or refused for a non-finite value), and the
/// isosurface (consistent, or refused for a non-finite value).
///
/// # Panics
/// When a property fails: that is a bug.
pub fn check(data: &[u8]) {
    let mut input = Input::new(data);
    let set = point_set(&mut input);
    let tri = match triangulate(set.points.clone()) {
        Ok(t) => t,
        Err(e) => return check_refusal(&set.points, &e),
    };
    let mesh = &tri.mesh;
    check_topology(mesh).expect("check_topology");
    check_delaunay(mesh).expect("check_delaunay");
    assert_eq!(tri.input_index.len(), mesh.points.len());
    assert_eq!(
        tri.input_index.len() + tri.duplicates.len(),
        set.points.len()
    );
    let values: Vec<f64> = tri
        .input_index
        .iter()
        .map(|&i| set.values[i as usize])
        .collect();
    let non_finite = values.iter().position(|v| !v.is_finite());

    let Some(camera) = camera(&mut input, mesh) else {
        return;
    };
    let order = checked_order(mesh, &view_of(&camera));
    let transfer = transfer(&mut input, &values);
    let level = values
        .get(input.choose(values.len()))
        .copied()
        .unwrap_or(0.0);
    let level = if level.is_finite() { level } else { 0.0 };
    let transparency = match input.choose(3) {
        0 => Transparency::Opacity(1.0),
        1 => Transparency::Opacity(0.5),
        _ => Transparency::Glass(0.3),
    };
    let surfaces = Surfaces::new(
        vec![Contour::new(level, [0.9, 0.9, 1.0], transparency)],
        vec![],
        vec![],
        [0.0, 1.0],
    )
    .expect("a valid contour");
    let gradients =
        tetcloud_gradient::vertex_gradients(mesh, &values, tetcloud_gradient::Estimator::default());
    match (&gradients, non_finite) {
        (Ok(_), None) | (Err(_), Some(_)) => {}
        (g, k) => panic!(
            "gradients {:?} with a non-finite value at {k:?}",
            g.as_ref().err()
        ),
    }
    let samples = 1 + u32::from(input.u8() % 2);
    let rendered = render_checked(
        mesh,
        &values,
        &order,
        &camera,
        &transfer,
        &surfaces,
        gradients.as_deref().ok(),
        samples,
    );
    match (rendered, non_finite) {
        (Ok(_), None) => {}
        (Err(RenderError::NotFinite { vertex, .. }), Some(k)) => assert_eq!(vertex, k),
        (r, k) => panic!("render {:?} with a non-finite value at {k:?}", r.err()),
    }
    check_isosurface(mesh, &values, level, non_finite);
}

fn check_isosurface(mesh: &TetMesh, values: &[f64], level: f64, non_finite: Option<usize>) {
    match (Isosurface::extract(mesh, values, &[level]), non_finite) {
        (Ok(s), None) => {
            assert!(s.positions.iter().all(|p| p.is_finite()));
            assert!(s.normals.iter().all(|n| n.is_finite()));
            assert_eq!(s.triangles.len(), s.triangle_levels.len());
            assert_eq!(s.triangles.len(), s.triangle_tets.len());
            let n = s.num_vertices() as u32;
            assert!(s.triangles.iter().flatten().all(|&v| v < n));
            let _ = s.topology();
        }
        (Err(IsosurfaceError::NonFiniteValue { vertex, .. }), Some(k)) => assert_eq!(vertex, k),
        (r, k) => panic!("isosurface {:?} with a non-finite value at {k:?}", r.err()),
    }
}
