//! Planar 3D points: exact detection and the 2D frame of their plane.
//!
//! [`detect_plane`] decides *exactly* (geom's `orient3d`) whether every point lies in the plane
//! of three of them, and returns a [`PlaneFrame`]: an orthonormal frame `(origin, u, v)` of the
//! plane with normal `n = u × v`. The 2D coordinates of a point are `s = (p − origin)·u`,
//! `t = (p − origin)·v` ([`PlaneFrame::to_plane`]); the frame is an isometry, so lengths, angles
//! and gradients in `(s, t)` are world ones.
//!
//! # The frame (documented, so the axes of a picture can be read)
//!
//! * `n₀`, the unit normal, from the cross product of two long edges of the point set (the
//!   point farthest from the first point, then the one farthest from that line), for accuracy.
//! * `u`: the world axis most parallel to the plane (smallest `|n₀ₖ|`, ties to the lower axis:
//!   x before y before z), projected onto the plane and normalized.
//! * `v`: the next world axis most parallel to the plane, made orthogonal to `n₀` and `u`
//!   (Gram–Schmidt) and normalized.
//! * `n = u × v` (so `(u, v, n)` is right-handed; its sign is not `n₀`'s necessarily).
//! * `origin`: the point of the plane closest to the world origin, `n (n·a)`.
//!
//! So a horizontal plane `z = c` gets `u = x`, `v = y` and `(s, t) = (x, y)` exactly; `x = c`
//! gets `(y, z)` and `y = c` gets `(x, z)`: the map's axes are world axes in data units. A
//! tilted plane gets the frame above; [`PlaneFrame::axis_names`] names its axes.

use tetcloud_geom::{collinear, orient3d, DVec3, Orientation};

/// An orthonormal frame of a plane in 3D (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneFrame {
    /// The point of the plane closest to the world origin.
    pub origin: DVec3,
    /// First in-plane axis (the `s` coordinate).
    pub u: DVec3,
    /// Second in-plane axis (the `t` coordinate).
    pub v: DVec3,
    /// `u × v`.
    pub normal: DVec3,
}

impl PlaneFrame {
    /// The plane `z = 0` with `(s, t) = (x, y)`: the frame of a file without a z column.
    ///
    /// ```
    /// use tetcloud_geom::DVec3;
    /// use tetcloud_planar::PlaneFrame;
    /// let f = PlaneFrame::xy();
    /// assert_eq!(f.to_plane(DVec3::new(3.0, -2.0, 0.0)), [3.0, -2.0]);
    /// ```
    #[must_use]
    pub fn xy() -> Self {
        Self {
            origin: DVec3::ZERO,
            u: DVec3::X,
            v: DVec3::Y,
            normal: DVec3::Z,
        }
    }

    /// The frame of the plane through `a` with unit normal `n` (the rules of the module docs).
    #[must_use]
    pub fn from_normal(a: DVec3, n: DVec3) -> Self {
        let n = n.normalize();
        let mut axes = [0usize, 1, 2];
        // Stable: ties keep x before y before z.
        axes.sort_by(|&i, &j| n[i].abs().total_cmp(&n[j].abs()));
        let e = |k: usize| DVec3::AXES[k];
        let u = (e(axes[0]) - n * n[axes[0]]).normalize();
        let w = e(axes[1]);
        let v = (w - n * n.dot(w) - u * u.dot(w)).normalize();
        let normal = u.cross(v);
        Self {
            origin: normal * normal.dot(a),
            u,
            v,
            normal,
        }
    }

    /// The 2D coordinates `(s, t)` of `p` (its projection onto the plane).
    #[must_use]
    #[inline]
    pub fn to_plane(&self, p: DVec3) -> [f64; 2] {
        let d = p - self.origin;
        [d.dot(self.u), d.dot(self.v)]
    }

    /// The 3D point of the plane with coordinates `(s, t)`.
    #[must_use]
    #[inline]
    pub fn to_world(&self, st: [f64; 2]) -> DVec3 {
        self.origin + self.u * st[0] + self.v * st[1]
    }

    /// The world axis `u` (or `v`) is, if it is one exactly: `Some(0)` for x, … .
    #[must_use]
    pub fn world_axis(axis: DVec3) -> Option<usize> {
        (0..3).find(|&k| axis == DVec3::AXES[k])
    }

    /// Names for the `s` and `t` axes: the coordinate names where `u` or `v` is a world axis
    /// (`names` are the x, y, z names), else `s` / `t` followed by the axis direction, like
    /// `s (0.894, 0, -0.447)`.
    #[must_use]
    pub fn axis_names(&self, names: [&str; 3]) -> [String; 2] {
        let name = |axis: DVec3, letter: &str| match Self::world_axis(axis) {
            Some(k) => names[k].to_owned(),
            None => format!(
                "{letter} ({:.3}, {:.3}, {:.3})",
                axis.x + 0.0,
                axis.y + 0.0,
                axis.z + 0.0
            )
            .replace(".000", ""),
        };
        [name(self.u, "s"), name(self.v, "t")]
    }
}

/// The frame of the plane holding every point, if they are *exactly* coplanar (exact
/// `orient3d` of each point against three of them) and not all on one line; `None` for points
/// that span a volume, fewer than three distinct points, collinear points or non-finite
/// coordinates (the 3D path reports those).
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_planar::detect_plane;
/// // Points in the tilted plane z = x + 2y.
/// let pts: Vec<DVec3> = (0..20)
///     .map(|i| { let (x, y) = ((i % 5) as f64, (i / 5) as f64); DVec3::new(x, y, x + 2.0 * y) })
///     .collect();
/// let frame = detect_plane(&pts).unwrap();
/// assert!((frame.normal.dot(DVec3::new(1.0, 2.0, -1.0)).abs() - 6f64.sqrt()).abs() < 1e-12);
/// assert!(detect_plane(&[DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z]).is_none());
/// ```
#[must_use]
pub fn detect_plane(points: &[DVec3]) -> Option<PlaneFrame> {
    if points.len() < 3 || points.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let a = points[0];
    let b = *points.iter().max_by(|p, q| {
        (**p - a)
            .length_squared()
            .total_cmp(&(**q - a).length_squared())
    })?;
    if b == a {
        return None;
    }
    let ab = b - a;
    let c = *points.iter().max_by(|p, q| {
        let dp = ab.cross(**p - a).length_squared();
        let dq = ab.cross(**q - a).length_squared();
        dp.total_cmp(&dq)
    })?;
    if collinear(a, b, c) {
        // The farthest point from the line is on it (up to rounding of the distance): check
        // exactly whether any point is off it at all.
        let off = points.iter().find(|&&p| !collinear(a, b, p))?;
        return coplanar_frame(points, a, b, *off);
    }
    coplanar_frame(points, a, b, c)
}

fn coplanar_frame(points: &[DVec3], a: DVec3, b: DVec3, c: DVec3) -> Option<PlaneFrame> {
    if points
        .iter()
        .any(|&p| orient3d(a, b, c, p) != Orientation::Zero)
    {
        return None;
    }
    let n = (b - a).cross(c - a);
    (n.length_squared() > 0.0 && n.is_finite()).then(|| PlaneFrame::from_normal(a, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_aligned_planes_keep_world_coordinates() {
        let z = PlaneFrame::from_normal(DVec3::new(5.0, 6.0, 7.5), DVec3::new(0.0, 0.0, -3.0));
        assert_eq!((z.u, z.v, z.normal), (DVec3::X, DVec3::Y, DVec3::Z));
        assert_eq!(z.origin, DVec3::new(0.0, 0.0, 7.5));
        assert_eq!(z.to_plane(DVec3::new(1.25, -3.5, 7.5)), [1.25, -3.5]);
        let x = PlaneFrame::from_normal(DVec3::new(2.0, 0.0, 0.0), DVec3::X);
        assert_eq!((x.u, x.v), (DVec3::Y, DVec3::Z));
        let y = PlaneFrame::from_normal(DVec3::new(0.0, 2.0, 0.0), DVec3::Y);
        assert_eq!((y.u, y.v, y.normal), (DVec3::X, DVec3::Z, -DVec3::Y));
        assert_eq!(z.axis_names(["lon", "lat", "depth"]), ["lon", "lat"]);
    }

    #[test]
    fn tilted_frames_are_orthonormal_and_named() {
        let f = PlaneFrame::from_normal(DVec3::ONE, DVec3::new(1.0, 2.0, -1.0));
        for (a, b) in [(f.u, f.v), (f.u, f.normal), (f.v, f.normal)] {
            assert!(a.dot(b).abs() < 1e-15);
        }
        assert!((f.u.length() - 1.0).abs() < 1e-15 && (f.v.length() - 1.0).abs() < 1e-15);
        // n = (1, 2, −1)/√6: x is the most parallel axis (|n_x| = |n_z|, x first), then z.
        // u = normalize(x − (x·n) n) = (5, −2, 1)/√30.
        let expected = DVec3::new(5.0, -2.0, 1.0) / 30f64.sqrt();
        assert!((f.u - expected).length() < 1e-15);
        assert!(f.v.y.abs() < 1.0 && f.v.z > 0.0);
        let [s, t] = f.axis_names(["x", "y", "z"]);
        assert_eq!(s, "s (0.913, -0.365, 0.183)");
        assert!(t.starts_with("t ("), "{t}");
    }

    #[test]
    fn degenerate_sets_are_not_planes() {
        assert!(detect_plane(&[]).is_none());
        assert!(detect_plane(&[DVec3::ZERO, DVec3::X]).is_none());
        let line: Vec<DVec3> = (0..5).map(|i| DVec3::splat(f64::from(i))).collect();
        assert!(detect_plane(&line).is_none());
        let nan = [DVec3::ZERO, DVec3::X, DVec3::new(0.0, f64::NAN, 0.0)];
        assert!(detect_plane(&nan).is_none());
        // Collinear start, then one point off the line: a plane.
        let mut pts = line.clone();
        pts.push(DVec3::new(0.0, 1.0, 0.0));
        assert!(detect_plane(&pts).is_some());
    }
}
