//! Floating-point helpers on simplices: signed volume, circumsphere, planes, barycentrics.
//! Exact decisions belong to [`crate::predicates`]; these give magnitudes.

use glam::{DMat3, DVec3};

/// Signed volume `(b − a) × (c − a) · (d − a) / 6`.
#[must_use]
#[inline]
pub fn signed_volume(p: [DVec3; 4]) -> f64 {
    (p[1] - p[0]).cross(p[2] - p[0]).dot(p[3] - p[0]) / 6.0
}

/// A sphere given by centre and squared radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: DVec3,
    /// Squared radius.
    pub radius_squared: f64,
}

/// Circumsphere of a tetrahedron, computed relative to its first vertex for accuracy.
/// Returns `None` for a flat tetrahedron.
///
/// ```
/// use tetcloud_geom::{simplex::circumsphere, DVec3};
/// let s = circumsphere([DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z]).unwrap();
/// assert!((s.center - DVec3::splat(0.5)).length() < 1e-15);
/// assert!((s.radius_squared - 0.75).abs() < 1e-15);
/// ```
#[must_use]
pub fn circumsphere(p: [DVec3; 4]) -> Option<Sphere> {
    let a = p[1] - p[0];
    let b = p[2] - p[0];
    let c = p[3] - p[0];
    let det = 2.0 * a.dot(b.cross(c));
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let offset = (a.length_squared() * b.cross(c)
        + b.length_squared() * c.cross(a)
        + c.length_squared() * a.cross(b))
        / det;
    Some(Sphere {
        center: p[0] + offset,
        radius_squared: offset.length_squared(),
    })
}

/// Barycentric coordinates of `q` in tetrahedron `p` (they sum to 1). `None` if flat.
#[must_use]
pub fn barycentric(p: [DVec3; 4], q: DVec3) -> Option<[f64; 4]> {
    let v = 6.0 * signed_volume(p);
    if v == 0.0 || !v.is_finite() {
        return None;
    }
    let sub = |i: usize| {
        let mut r = p;
        r[i] = q;
        6.0 * signed_volume(r) / v
    };
    let (l1, l2, l3) = (sub(1), sub(2), sub(3));
    Some([1.0 - l1 - l2 - l3, l1, l2, l3])
}

/// Plane `n·x = offset` through three points, with `n = (b − a) × (c − a)` (not normalized).
#[must_use]
#[inline]
pub fn plane_through(a: DVec3, b: DVec3, c: DVec3) -> (DVec3, f64) {
    let n = (b - a).cross(c - a);
    (n, n.dot(a))
}

/// Gradient of the linear function taking values `f` at the corners `p` of a tetrahedron
/// (paper §4: one linear interpolant per cell); `None` when the tetrahedron is flat or the
/// result is not finite.
///
/// ```
/// use tetcloud_geom::{simplex::tet_gradient, DVec3};
/// let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let g = tet_gradient(p, p.map(|q| 2.0 * q.x - q.z)).unwrap();
/// assert_eq!(g, DVec3::new(2.0, 0.0, -1.0));
/// ```
#[must_use]
pub fn tet_gradient(p: [DVec3; 4], f: [f64; 4]) -> Option<DVec3> {
    let (e1, e2, e3) = (p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    let (c23, c31, c12) = (e2.cross(e3), e3.cross(e1), e1.cross(e2));
    let det = e1.dot(c23);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let g = ((f[1] - f[0]) * c23 + (f[2] - f[0]) * c31 + (f[3] - f[0]) * c12) / det;
    g.is_finite().then_some(g)
}

/// In-plane gradient of the linear function taking values `f` at the corners `p` of a
/// triangle: the gradient with no component along the triangle's normal, `(Δf₁ e₂×n + Δf₂
/// n×e₁) / |n|²` with `e_i = p_i − p_0`, `n = e₁×e₂`. `None` for a degenerate triangle.
///
/// Two tetrahedra sharing a face get the same bits from it when they pass the corners in the
/// same order, which is what makes a field evaluated on a shared face agree on both sides.
///
/// ```
/// use tetcloud_geom::{simplex::triangle_gradient, DVec3};
/// let p = [DVec3::ZERO, DVec3::X, DVec3::Y];
/// let g = triangle_gradient(p, p.map(|q| 3.0 * q.x - q.y + 7.0 * q.z)).unwrap();
/// assert_eq!(g, DVec3::new(3.0, -1.0, 0.0));
/// ```
#[must_use]
pub fn triangle_gradient(p: [DVec3; 3], f: [f64; 3]) -> Option<DVec3> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let n = e1.cross(e2);
    let nn = n.length_squared();
    if nn == 0.0 || !nn.is_finite() {
        return None;
    }
    let g = ((f[1] - f[0]) * e2.cross(n) + (f[2] - f[0]) * n.cross(e1)) / nn;
    g.is_finite().then_some(g)
}

/// The linear interpolant of vectors `v` given at the corners `p` of a tetrahedron, as the
/// matrix `M` with `v(x) = v₀ + M·(x − p₀)` (barycentric interpolation written as one affine
/// map, so that evaluating it costs one matrix–vector product). `None` when the tetrahedron is
/// flat.
///
/// ```
/// use tetcloud_geom::{simplex::vector_interpolant, DVec3};
/// let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// let v = [DVec3::ZERO, DVec3::Y, DVec3::X, DVec3::Z];
/// let m = vector_interpolant(p, v).unwrap();
/// assert_eq!(m * DVec3::new(0.5, 0.0, 0.0), DVec3::new(0.0, 0.5, 0.0));
/// ```
#[must_use]
pub fn vector_interpolant(p: [DVec3; 4], v: [DVec3; 4]) -> Option<DMat3> {
    let e = DMat3::from_cols(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    let det = e.determinant();
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let d = DMat3::from_cols(v[1] - v[0], v[2] - v[0], v[3] - v[0]);
    let m = d * e.inverse();
    m.is_finite().then_some(m)
}

/// Newell's area-weighted normal of a planar (or nearly planar) polygon, computed relative to
/// its first vertex; its length is twice the polygon's area.
#[must_use]
pub fn polygon_normal(p: &[DVec3]) -> DVec3 {
    let Some(&o) = p.first() else {
        return DVec3::ZERO;
    };
    let mut n = DVec3::ZERO;
    for k in 1..p.len().saturating_sub(1) {
        n += (p[k] - o).cross(p[k + 1] - o);
    }
    n
}

/// The solid angle (steradians) of tetrahedron `p` at its vertex `k`, by Van Oosterom &
/// Strackee (1983): `tan(Ω/2) = |a·(b×c)| / (abc + (a·b)c + (a·c)b + (b·c)a)` with `a, b, c`
/// the edges from the vertex. The four of a tetrahedron sum to less than `2π`; the angles of
/// the tetrahedra around an interior vertex of a mesh sum to `4π`.
///
/// ```
/// use tetcloud_geom::{simplex::solid_angle, DVec3};
/// // The corner of a cube: an eighth of the sphere.
/// let w = solid_angle([DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z], 0);
/// assert!((w - std::f64::consts::PI / 2.0).abs() < 1e-14);
/// ```
#[must_use]
pub fn solid_angle(p: [DVec3; 4], k: usize) -> f64 {
    let o = p[k];
    let mut e = [DVec3::ZERO; 3];
    let mut n = 0;
    for (i, q) in p.iter().enumerate() {
        if i != k {
            e[n] = *q - o;
            n += 1;
        }
    }
    let [a, b, c] = e;
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let num = a.dot(b.cross(c)).abs();
    let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    2.0 * num.atan2(den)
}

/// The six dihedral angles (radians) of tetrahedron `p`, one per edge, from the unit normals
/// of the two faces that meet there: `π − angle(n_i, n_j)` for outward normals. `None` if flat.
#[must_use]
pub fn dihedral_angles(p: [DVec3; 4]) -> Option<[f64; 6]> {
    let v = signed_volume(p);
    if v == 0.0 || !v.is_finite() {
        return None;
    }
    // Outward normal of the face opposite vertex i.
    let normal = |i: usize| -> Option<DVec3> {
        let f: Vec<DVec3> = (0..4).filter(|&j| j != i).map(|j| p[j]).collect();
        let n = (f[1] - f[0]).cross(f[2] - f[0]);
        let n = if n.dot(p[i] - f[0]) > 0.0 { -n } else { n };
        n.try_normalize()
    };
    let n = [normal(0)?, normal(1)?, normal(2)?, normal(3)?];
    let mut out = [0.0; 6];
    let mut k = 0;
    for i in 0..4 {
        for j in i + 1..4 {
            out[k] = std::f64::consts::PI - n[i].dot(n[j]).clamp(-1.0, 1.0).acos();
            k += 1;
        }
    }
    Some(out)
}

/// The radius ratio `3·r_in / R_circ` of tetrahedron `p`: 1 for the regular tetrahedron,
/// towards 0 for slivers and needles. `None` if flat.
///
/// ```
/// use tetcloud_geom::{simplex::radius_ratio, DVec3};
/// let s = 1.0 / 2f64.sqrt();
/// let regular = [
///     DVec3::new(1.0, 0.0, -s), DVec3::new(-1.0, 0.0, -s),
///     DVec3::new(0.0, 1.0, s), DVec3::new(0.0, -1.0, s),
/// ];
/// assert!((radius_ratio(regular).unwrap() - 1.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn radius_ratio(p: [DVec3; 4]) -> Option<f64> {
    let v = signed_volume(p).abs();
    let sphere = circumsphere(p)?;
    let area = |a: DVec3, b: DVec3, c: DVec3| 0.5 * (b - a).cross(c - a).length();
    let faces = area(p[1], p[2], p[3])
        + area(p[0], p[2], p[3])
        + area(p[0], p[1], p[3])
        + area(p[0], p[1], p[2]);
    let r_in = 3.0 * v / faces;
    let r = 3.0 * r_in / sphere.radius_squared.sqrt();
    r.is_finite().then_some(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_reproduces_linear_function() {
        let g = DVec3::new(0.3, -1.2, 2.0);
        let p = [
            DVec3::new(0.1, 0.0, 0.2),
            DVec3::X,
            DVec3::new(0.2, 1.1, 0.0),
            DVec3::new(0.0, 0.3, 0.9),
        ];
        let f = p.map(|q| 0.7 + g.dot(q));
        assert!((tet_gradient(p, f).unwrap() - g).length() < 1e-14);
        assert_eq!(tet_gradient([DVec3::ZERO; 4], [0.0; 4]), None);
    }

    #[test]
    fn triangle_gradient_is_in_plane_and_reproduces_values() {
        let p = [
            DVec3::new(0.3, 0.1, -0.2),
            DVec3::new(1.4, 0.5, 0.3),
            DVec3::new(-0.2, 1.1, 0.9),
        ];
        let g3 = DVec3::new(0.7, -2.0, 1.3);
        let f = p.map(|q| 0.25 + g3.dot(q));
        let g = triangle_gradient(p, f).unwrap();
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        assert!(g.dot(n).abs() < 1e-13);
        for k in 1..3 {
            assert!((g.dot(p[k] - p[0]) - (f[k] - f[0])).abs() < 1e-13);
        }
        assert_eq!(
            triangle_gradient([DVec3::ZERO, DVec3::X, DVec3::X * 2.0], [0.0; 3]),
            None
        );
    }

    #[test]
    fn vector_interpolant_reproduces_corners() {
        let p = [
            DVec3::new(0.1, 0.0, 0.2),
            DVec3::X,
            DVec3::new(0.2, 1.1, 0.0),
            DVec3::new(0.0, 0.3, 0.9),
        ];
        let v = [
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(-1.0, 0.5, 0.0),
            DVec3::new(0.0, 0.0, 4.0),
            DVec3::new(2.0, -3.0, 1.0),
        ];
        let m = vector_interpolant(p, v).unwrap();
        for k in 0..4 {
            assert!((v[0] + m * (p[k] - p[0]) - v[k]).length() < 1e-13);
        }
        assert_eq!(vector_interpolant([DVec3::ZERO; 4], v), None);
    }

    #[test]
    fn angles_of_the_corner_tetrahedron() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        let a = dihedral_angles(p).unwrap();
        let right = std::f64::consts::FRAC_PI_2;
        // Three right angles at the origin's edges, three of acos(1/√3) at the others.
        let mut sorted = a;
        sorted.sort_by(f64::total_cmp);
        for x in &sorted[..3] {
            assert!((x - (1.0 / 3f64.sqrt()).acos()).abs() < 1e-12, "{a:?}");
        }
        for x in &sorted[3..] {
            assert!((x - right).abs() < 1e-12, "{a:?}");
        }
        let total: f64 = (0..4).map(|k| solid_angle(p, k)).sum();
        assert!(total < 2.0 * std::f64::consts::PI);
        assert_eq!(
            dihedral_angles([DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::X + DVec3::Y]),
            None
        );
    }

    #[test]
    fn newell_of_square() {
        let n = polygon_normal(&[DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]);
        assert!((n - DVec3::new(0.0, 0.0, 2.0)).length() < 1e-15);
    }

    #[test]
    fn barycentric_reproduces_point() {
        let p = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.1, 0.0),
            DVec3::new(0.3, 1.5, 0.2),
            DVec3::new(0.1, 0.4, 3.0),
        ];
        let q = DVec3::new(0.4, 0.5, 0.6);
        let l = barycentric(p, q).unwrap();
        let r = p[0] * l[0] + p[1] * l[1] + p[2] * l[2] + p[3] * l[3];
        assert!((r - q).length() < 1e-14);
    }
}
