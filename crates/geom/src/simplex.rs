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
