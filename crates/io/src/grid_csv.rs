//! [`detect_lattice`]: recognising scattered samples that are really a complete regular
//! lattice (model output exported as `x,y,z,value` rows), so they can skip the Delaunay stage.
//!
//! # The rule
//!
//! The points form a lattice when, exactly:
//!
//! 1. the sets of distinct x, y and z coordinates (compared as `f64`, so `-0.0 == 0.0`) have
//!    sizes `nx`, `ny`, `nz`, each at least 2, with `nx · ny · nz` equal to the number of
//!    points;
//! 2. every combination `(x_i, y_j, z_k)` is one of the points, exactly once;
//! 3. along each axis the sorted coordinates `c_0 < … < c_{m−1}` are equally spaced: with
//!    `h = (c_{m−1} − c_0)/(m − 1)`, every `c_i` is within `8·ε·max(|c_0|, |c_{m−1}|)` of
//!    `c_0 + i·h` (`ε = 2⁻⁵²`: about eight units in the last place of the larger end), and
//!    `h` is more than 64 times that tolerance.
//!
//! Rule 3 accepts coordinates written as rounded decimals (`−1.6, −1.4, …, 1.6` is not exactly
//! equally spaced in binary) and rejects any real irregularity: a plane moved by a millionth
//! of the spacing, or a graded mesh. The lattice's points are `origin + (i, j, k) ⊙ spacing`,
//! which can differ from the file's coordinates by that rounding; the values are the file's,
//! reordered x fastest.

use tetcloud_geom::DVec3;

use crate::dataset::{Lattice, SampleType, ValueLocation};
use crate::PointCloud;

/// The distinct coordinates along one axis, sorted, if they are equally spaced (rule 3 of the
/// [module doc](self)): `(coordinates, first, spacing)`.
fn axis(points: &[DVec3], axis: usize) -> Option<(Vec<f64>, f64, f64)> {
    let mut c: Vec<f64> = points.iter().map(|p| p[axis]).collect();
    if c.iter().any(|v| !v.is_finite()) {
        return None;
    }
    c.sort_unstable_by(f64::total_cmp);
    c.dedup_by(|a, b| a == b);
    let m = c.len();
    if m < 2 {
        return None;
    }
    let (first, last) = (c[0], c[m - 1]);
    let h = (last - first) / (m - 1) as f64;
    let tol = 8.0 * f64::EPSILON * first.abs().max(last.abs());
    if !h.is_finite() || h <= 64.0 * tol {
        return None;
    }
    let even = c
        .iter()
        .enumerate()
        .all(|(i, &v)| (v - (first + i as f64 * h)).abs() <= tol);
    even.then_some((c, first, h))
}

/// The lattice the points form, with `values` reordered x fastest, or `None` when they do
/// not form a complete, equally spaced lattice by the rule of the [module doc](self).
/// The result's `value_name` is `"value"` and its `path` empty;
/// [`PointCloud::to_lattice`] fills them in.
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_io::detect_lattice;
/// let mut points = Vec::new();
/// let mut values = Vec::new();
/// for (x, y, z) in [(0.1, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.5, 0.0), (0.1, 0.5, 0.0),
///                   (0.0, 0.0, 1.0), (0.1, 0.0, 1.0), (0.0, 0.5, 1.0), (0.1, 0.5, 1.0)] {
///     points.push(DVec3::new(x, y, z));
///     values.push(x + y + z);
/// }
/// let lattice = detect_lattice(&points, &values).expect("a 2 × 2 × 2 lattice");
/// assert_eq!(lattice.dims, [2, 2, 2]);
/// assert_eq!(lattice.spacing, DVec3::new(0.1, 0.5, 1.0));
/// assert_eq!(lattice.values[1], 0.1); // the point (0.1, 0, 0)
/// points.pop();
/// values.pop();
/// assert!(detect_lattice(&points, &values).is_none());
/// ```
#[must_use]
pub fn detect_lattice(points: &[DVec3], values: &[f64]) -> Option<Lattice> {
    if points.len() != values.len() || points.len() < 8 {
        return None;
    }
    let (xs, x0, hx) = axis(points, 0)?;
    let (ys, y0, hy) = axis(points, 1)?;
    let (zs, z0, hz) = axis(points, 2)?;
    let dims = [xs.len(), ys.len(), zs.len()];
    let total = dims[0].checked_mul(dims[1])?.checked_mul(dims[2])?;
    if total != points.len() {
        return None;
    }
    let find = |c: &[f64], v: f64| {
        c.binary_search_by(|p| p.total_cmp(&v)).ok().or_else(|| {
            // -0.0 and 0.0 are one coordinate; the sorted list holds whichever came first.
            (v == 0.0)
                .then(|| c.binary_search_by(|p| p.total_cmp(&-v)).ok())
                .flatten()
        })
    };
    let mut out = vec![0.0; total];
    let mut seen = vec![false; total];
    for (p, &v) in points.iter().zip(values) {
        let index = find(&xs, p.x)? + dims[0] * (find(&ys, p.y)? + dims[1] * find(&zs, p.z)?);
        if std::mem::replace(&mut seen[index], true) {
            return None;
        }
        out[index] = v;
    }
    Some(Lattice {
        dims,
        origin: DVec3::new(x0, y0, z0),
        spacing: DVec3::new(hx, hy, hz),
        values: out,
        value_name: "value".to_owned(),
        sample_type: SampleType::F64,
        value_location: ValueLocation::Points,
        flipped: [false; 3],
        path: std::path::PathBuf::new(),
    })
}

impl PointCloud {
    /// The cloud as a [`Lattice`] when its points form one ([`detect_lattice`]), with the
    /// value's name and the file's path.
    #[must_use]
    pub fn to_lattice(&self) -> Option<Lattice> {
        let mut lattice = detect_lattice(&self.points, &self.values)?;
        lattice.value_name.clone_from(&self.value_name);
        lattice.path.clone_from(&self.path);
        Some(lattice)
    }
}
