//! Vertex gradients on a rectilinear lattice by finite differences (paper §6: "estimated
//! from finite differences of the values of f at adjacent vertices").
//!
//! Along each axis, with signed gaps `h₋ = x_i − x_{i−1}` and `h₊ = x_{i+1} − x_i`:
//!
//! * inside, the three-point central difference
//!   `f' ≈ (h₋²·(f_{i+1} − f_i) + h₊²·(f_i − f_{i−1})) / (h₋·h₊·(h₋ + h₊))`, which is
//!   `(f_{i+1} − f_{i−1}) / 2h` on even spacing and exact on quadratics on uneven spacing
//!   (second order);
//! * at the first and last point, the one-sided difference `(f_1 − f_0) / (x_1 − x_0)` (first
//!   order, exact on linear fields);
//! * along an axis with a single point, 0.
//!
//! The gaps are signed, so decreasing (flipped) axes give the gradient in world coordinates.
//! Every estimate is exact on a linear field up to rounding. Values are x fastest, as in
//! `tetcloud_geom::cells::LatticeCells`.

use rayon::prelude::*;
use tetcloud_geom::DVec3;

use crate::GradientError;

/// The derivative along one axis at index `i` of `n` points (see the module docs); `at(k)`
/// is the value at index `k` along the axis.
#[inline]
fn derivative(coords: &[f64], i: usize, at: impl Fn(usize) -> f64) -> f64 {
    let n = coords.len();
    if n < 2 {
        return 0.0;
    }
    if i == 0 {
        return (at(1) - at(0)) / (coords[1] - coords[0]);
    }
    if i + 1 == n {
        return (at(n - 1) - at(n - 2)) / (coords[n - 1] - coords[n - 2]);
    }
    let (hm, hp) = (coords[i] - coords[i - 1], coords[i + 1] - coords[i]);
    let (fm, f0, fp) = (at(i - 1), at(i), at(i + 1));
    (hm * hm * (fp - f0) + hp * hp * (f0 - fm)) / (hm * hp * (hm + hp))
}

/// The gradient at every point of the lattice with coordinates `axes` (x, y, z) and `values`
/// (x fastest), by finite differences (module docs).
///
/// # Errors
///
/// [`GradientError::ValueCount`] when `values` does not have one value per point,
/// [`GradientError::NonFiniteValue`] for a NaN or infinite value,
/// [`GradientError::BadAxis`] for an axis whose coordinates are not finite and strictly
/// monotone.
///
/// ```
/// use tetcloud_geom::DVec3;
/// use tetcloud_gradient::lattice_gradients;
/// let (xs, ys, zs) = (vec![0.0, 1.0, 3.0], vec![2.0, 1.0], vec![0.0]);
/// let mut values = Vec::new();
/// for &z in &zs {
///     for &y in &ys {
///         for &x in &xs {
///             values.push(2.0 * x - y + 5.0 * z);
///         }
///     }
/// }
/// let g = lattice_gradients([&xs, &ys, &zs], &values).unwrap();
/// assert!(g.iter().all(|&g| g == DVec3::new(2.0, -1.0, 0.0)));
/// ```
pub fn lattice_gradients(axes: [&[f64]; 3], values: &[f64]) -> Result<Vec<DVec3>, GradientError> {
    for (axis, coords) in axes.iter().enumerate() {
        let increasing = coords.len() < 2 || coords[1] > coords[0];
        let bad = coords.iter().enumerate().find(|&(k, c)| {
            !c.is_finite()
                || (k > 0 && (coords[k] > coords[k - 1]) != increasing)
                || (k > 0 && coords[k] == coords[k - 1])
        });
        if let Some((index, _)) = bad {
            return Err(GradientError::BadAxis { axis, index });
        }
    }
    let [nx, ny, nz] = axes.map(<[f64]>::len);
    let n = nx * ny * nz;
    if values.len() != n {
        return Err(GradientError::ValueCount {
            expected: n,
            got: values.len(),
        });
    }
    if let Some(v) = values.iter().position(|f| !f.is_finite()) {
        return Err(GradientError::NonFiniteValue { vertex: v });
    }
    let mut out = vec![DVec3::ZERO; n];
    if n == 0 {
        return Ok(out);
    }
    let index = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    out.par_chunks_mut(nx).enumerate().for_each(|(row, g)| {
        let (j, k) = (row % ny, row / ny);
        for (i, g) in g.iter_mut().enumerate() {
            *g = DVec3::new(
                derivative(axes[0], i, |a| values[index(a, j, k)]),
                derivative(axes[1], j, |b| values[index(i, b, k)]),
                derivative(axes[2], k, |c| values[index(i, j, c)]),
            );
        }
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(axes: [&[f64]; 3], f: impl Fn(DVec3) -> f64) -> Vec<f64> {
        let mut v = Vec::new();
        for &z in axes[2] {
            for &y in axes[1] {
                for &x in axes[0] {
                    v.push(f(DVec3::new(x, y, z)));
                }
            }
        }
        v
    }

    #[test]
    fn quadratics_are_exact_inside_on_uneven_and_flipped_axes() {
        let xs = [0.0, 0.5, 2.0, 2.25, 4.0];
        let ys = [3.0, 1.0, 0.5, -2.0];
        let zs = [-1.0, 0.0, 0.125];
        let f = |p: DVec3| p.x * p.x - 3.0 * p.y * p.y + 0.5 * p.z * p.z + p.x - p.z;
        let df = |p: DVec3| DVec3::new(2.0 * p.x + 1.0, -6.0 * p.y, p.z - 1.0);
        let axes: [&[f64]; 3] = [&xs, &ys, &zs];
        let g = lattice_gradients(axes, &grid(axes, f)).unwrap();
        for (k, &z) in zs.iter().enumerate() {
            for (j, &y) in ys.iter().enumerate() {
                for (i, &x) in xs.iter().enumerate() {
                    let got = g[i + 5 * (j + 4 * k)];
                    let want = df(DVec3::new(x, y, z));
                    let interior = [i > 0 && i < 4, j > 0 && j < 3, k > 0 && k < 2];
                    for a in 0..3 {
                        if interior[a] {
                            assert!((got[a] - want[a]).abs() < 1e-12, "{i} {j} {k} axis {a}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn linear_fields_are_exact_everywhere_and_bad_input_is_an_error() {
        let xs = [1.0, 0.0, -0.5];
        let ys = [0.0, 2.0];
        let zs = [0.0, 1.0, 4.0];
        let axes: [&[f64]; 3] = [&xs, &ys, &zs];
        let a = DVec3::new(0.25, -1.5, 2.0);
        let g = lattice_gradients(axes, &grid(axes, |p| a.dot(p) + 3.0)).unwrap();
        assert!(
            g.iter().all(|g| (*g - a).abs().max_element() < 1e-14),
            "{g:?}"
        );
        assert!(matches!(
            lattice_gradients(axes, &[0.0; 3]),
            Err(GradientError::ValueCount {
                expected: 18,
                got: 3
            })
        ));
        let bad: [&[f64]; 3] = [&[0.0, 1.0, 1.0], &ys, &zs];
        assert!(matches!(
            lattice_gradients(bad, &[0.0; 18]),
            Err(GradientError::BadAxis { axis: 0, index: 2 })
        ));
        let mut nan = grid(axes, |p| p.x);
        nan[4] = f64::NAN;
        assert!(matches!(
            lattice_gradients(axes, &nan),
            Err(GradientError::NonFiniteValue { vertex: 4 })
        ));
    }
}
