//! Geometric helpers the renderer needs that `tetcloud-geom` does not have yet.
//!
//! Candidates for moving into `geom` (they are pure geometry): [`polygon_normal`] (Newell's
//! method) and [`tet_gradient`] (the linear interpolant's gradient; `tetcloud-gradient` owns the
//! per-tet gradient of the pipeline, this is the same formula on one cell).

use tetcloud_geom::DVec3;

/// Newell's area-weighted normal of a planar (or nearly planar) polygon, computed relative to
/// its first vertex; its length is twice the polygon's area.
#[must_use]
pub fn polygon_normal(p: &[DVec3]) -> DVec3 {
    let o = p[0];
    let mut n = DVec3::ZERO;
    for k in 1..p.len().saturating_sub(1) {
        n += (p[k] - o).cross(p[k + 1] - o);
    }
    n
}

/// Gradient of the linear function taking values `f` at the corners `p` of a tetrahedron;
/// `None` when the tetrahedron is flat.
#[must_use]
pub fn tet_gradient(p: [DVec3; 4], f: [f64; 4]) -> Option<DVec3> {
    let (e1, e2, e3) = (p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    let det = e1.dot(e2.cross(e3));
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let g = ((f[1] - f[0]) * e2.cross(e3)
        + (f[2] - f[0]) * e3.cross(e1)
        + (f[3] - f[0]) * e1.cross(e2))
        / det;
    Some(g)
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
    }

    #[test]
    fn newell_of_square() {
        let n = polygon_normal(&[DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y]);
        assert!((n - DVec3::new(0.0, 0.0, 2.0)).length() < 1e-15);
    }
}
