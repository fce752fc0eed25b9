//! Exact sign of a plane normal against a direction: the orthographic counterpart of
//! `orient3d`.
//!
//! [`orient3d_direction`]`(a, b, c, d)` is the exact sign of `((b − a) × (c − a)) · d`: on which
//! side of the oriented plane `abc` the *direction* `d` points. An orthographic eye sits at
//! `−t·d` for `t → ∞`, so `orient3d(a, b, c, eye)` tends to `−orient3d_direction(a, b, c, d)`.
//! `a + d` is not representable in general, so this cannot be reduced to `orient3d`.
//!
//! Staging, cheapest first:
//!
//! 1. a floating-point filter: the determinant on the rounded differences `b − a`, `c − a`
//!    with the bound `8ε · permanent` (each of the six monomials `d_i·u_j·w_k` passes through at
//!    most seven roundings: two differences, the product, the subtraction, the scaling by `d_i`
//!    and two additions, so its relative error is below `(1 + ε)⁷ − 1 < 7.01ε`; the computed
//!    permanent is within `(1 + ε)⁸` of the exact one). Outside `[1e-280, 1e280]` the filter
//!    abstains, so underflow and overflow never fake a sign;
//! 2. exact expansion arithmetic (Shewchuk 1997): each difference as a two-term expansion, each
//!    monomial as a sum of exact products, accumulated with `grow_expansion`, whose result is a
//!    non-overlapping expansion whose largest component carries the sign.

use crate::{DVec3, Orientation};

/// Filter constant: `8ε` with `ε = 2⁻⁵³`, rounded up.
const DIRECTION_BOUND: f64 = 8.9e-16;
const FILTER_MIN: f64 = 1e-280;
const FILTER_MAX: f64 = 1e280;

/// Exact sign of `((b − a) × (c − a)) · d`.
///
/// Positive when `d` points to the side the right-hand normal of `abc` points to, the same
/// convention as [`crate::orient3d`] for the point `a + d`.
///
/// ```
/// use tetcloud_geom::{DVec3, Orientation};
/// use tetcloud_geom::orient3d_direction;
/// let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
/// assert_eq!(orient3d_direction(a, b, c, DVec3::Z), Orientation::Positive);
/// assert_eq!(orient3d_direction(a, b, c, DVec3::new(1.0, 2.0, 0.0)), Orientation::Zero);
/// // 0.1 + 0.2 ≠ 0.3 in f64, and the answer is exact about it.
/// let d = DVec3::new(0.1, 0.2, -0.3);
/// let s = orient3d_direction(DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0), d);
/// assert_eq!(s, Orientation::Negative);
/// ```
#[must_use]
pub fn orient3d_direction(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> Orientation {
    let u = b - a;
    let w = c - a;
    let nx = u.y * w.z - u.z * w.y;
    let ny = u.z * w.x - u.x * w.z;
    let nz = u.x * w.y - u.y * w.x;
    let det = d.x * nx + d.y * ny + d.z * nz;
    let permanent = d.x.abs() * ((u.y * w.z).abs() + (u.z * w.y).abs())
        + d.y.abs() * ((u.z * w.x).abs() + (u.x * w.z).abs())
        + d.z.abs() * ((u.x * w.y).abs() + (u.y * w.x).abs());
    if permanent > FILTER_MIN && permanent < FILTER_MAX {
        let bound = DIRECTION_BOUND * permanent;
        if det > bound {
            return Orientation::Positive;
        }
        if det < -bound {
            return Orientation::Negative;
        }
    }
    exact_direction_sign(a, b, c, d)
}

/// `(x, y)` with `x + y = a + b` exactly and `x = fl(a + b)` (Knuth's two-sum).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let x = a + b;
    let bv = x - a;
    let av = x - bv;
    (x, (a - av) + (b - bv))
}

/// `(x, y)` with `x + y = a·b` exactly (fused multiply-add gives the rounding error).
#[inline]
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let x = a * b;
    (x, a.mul_add(b, -x))
}

/// Adds `b` to the non-overlapping expansion `e` (increasing magnitude, no zeros), keeping
/// those invariants (Shewchuk's `GROW-EXPANSION` with zero elimination).
fn grow_expansion(e: &mut Vec<f64>, b: f64) {
    let mut q = b;
    let mut k = 0;
    for i in 0..e.len() {
        let (sum, err) = two_sum(q, e[i]);
        q = sum;
        if err != 0.0 {
            e[k] = err;
            k += 1;
        }
    }
    e.truncate(k);
    if q != 0.0 {
        e.push(q);
    }
}

fn sign_of_expansion(e: &[f64]) -> Orientation {
    match e.last() {
        Some(&x) if x > 0.0 => Orientation::Positive,
        Some(&x) if x < 0.0 => Orientation::Negative,
        _ => Orientation::Zero,
    }
}

/// `⌊log₂ |x|⌋` for a finite non-zero `x` (subnormals included).
fn exponent(x: f64) -> i32 {
    let e = ((x.to_bits() >> 52) & 0x7ff) as i32;
    if e == 0 {
        exponent(x * 2f64.powi(600)) - 600
    } else {
        e - 1023
    }
}

/// `x · 2^k`, exact when the result is a normal number (applied in steps so that the factor
/// itself never overflows).
fn scale2(mut x: f64, mut k: i32) -> f64 {
    while k > 600 {
        x *= 2f64.powi(600);
        k -= 600;
    }
    while k < -600 {
        x *= 2f64.powi(-600);
        k += 600;
    }
    x * 2f64.powi(k)
}

/// Exponent that brings the largest magnitude in `xs` to `[1, 2)`; 0 if all are zero.
fn normalizer(xs: &[f64]) -> i32 {
    xs.iter()
        .filter(|x| **x != 0.0)
        .map(|&x| -exponent(x))
        .min()
        .unwrap_or(0)
}

/// The exact stage. The sign of `det[b − a, c − a, d]` is unchanged by scaling the points by
/// one power of two, `d` by another, and then `b − a` and `c − a` by a third, so inputs are
/// normalized to magnitudes near 1 first: no difference overflows, no product underflows
/// (unless coordinates within one input span more than ~2⁹⁰⁰, where the negligible terms could
/// underflow). Then every difference becomes a two-term expansion, every monomial
/// `±d_i·u_j·w_k` is expanded into products of doubles split exactly, and all are summed into
/// one expansion.
#[cold]
fn exact_direction_sign(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> Orientation {
    let k = normalizer(&[a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z]);
    let s = |p: DVec3| DVec3::new(scale2(p.x, k), scale2(p.y, k), scale2(p.z, k));
    let (a, b, c) = (s(a), s(b), s(c));
    let kd = normalizer(&[d.x, d.y, d.z]);
    let dd = [scale2(d.x, kd), scale2(d.y, kd), scale2(d.z, kd)];
    let diff = |p: f64, q: f64| {
        let x = p - q;
        let bv = p - x;
        let av = x + bv;
        [x, (p - av) + (bv - q)]
    };
    let mut u = [diff(b.x, a.x), diff(b.y, a.y), diff(b.z, a.z)];
    let mut w = [diff(c.x, a.x), diff(c.y, a.y), diff(c.z, a.z)];
    for v in [&mut u, &mut w] {
        let kv = normalizer(&v.iter().map(|p| p[0]).collect::<Vec<_>>());
        for p in v.iter_mut() {
            *p = [scale2(p[0], kv), scale2(p[1], kv)];
        }
    }
    let mut sum = Vec::with_capacity(32);
    // n_i = u_j w_k − u_k w_j for (i, j, k) cyclic; the determinant is Σ_i d_i n_i.
    for (i, &di) in dd.iter().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        for (p, q, sign) in [(j, k, 1.0), (k, j, -1.0)] {
            for &up in &u[p] {
                for &wq in &w[q] {
                    let (hi, lo) = two_product(up, wq);
                    for part in [hi, lo] {
                        let (x, y) = two_product(part, sign * di);
                        grow_expansion(&mut sum, x);
                        grow_expansion(&mut sum, y);
                    }
                }
            }
        }
    }
    sign_of_expansion(&sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact integer reference for small dyadic inputs.
    fn reference(a: [i64; 3], b: [i64; 3], c: [i64; 3], d: [i64; 3]) -> Orientation {
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]].map(i128::from);
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]].map(i128::from);
        let d = d.map(i128::from);
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        match (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]).signum() {
            1 => Orientation::Positive,
            -1 => Orientation::Negative,
            _ => Orientation::Zero,
        }
    }

    #[test]
    fn exact_stage_matches_integer_reference_on_cancelling_inputs() {
        // Large offsets with tiny differences defeat the filter and make the differences
        // themselves inexact in f64 — but exact in the expansion stage.
        let big = 1i64 << 52;
        let cases = [
            (
                [big, big, big],
                [big + 1, big, big],
                [big, big + 1, big],
                [0, 0, 1],
            ),
            ([big, 0, 0], [big + 3, 1, 0], [big + 6, 2, 0], [0, 0, 1]),
            ([-big, 5, 7], [big, 6, 8], [big, 7, 9], [1, -1, 1]),
            ([1, 2, 3], [4, 5, 6], [7, 8, 10], [1, 1, 1]),
        ];
        for (a, b, c, d) in cases {
            let f = |p: [i64; 3]| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            assert_eq!(
                exact_direction_sign(f(a), f(b), f(c), f(d)),
                reference(a, b, c, d),
                "{a:?} {b:?} {c:?} {d:?}"
            );
            assert_eq!(
                orient3d_direction(f(a), f(b), f(c), f(d)),
                reference(a, b, c, d)
            );
        }
    }

    #[test]
    fn differences_that_round_are_handled() {
        // b − a is not representable: 1e16 + 1 − 1e16.
        let a = DVec3::new(1e16, 0.0, 0.0);
        let b = DVec3::new(-1.0, 1.0, 0.0);
        let c = DVec3::new(1e16, 0.0, 1.0);
        // u = (−1e16 − 1, 1, 0), w = (0, 0, 1): n = (1, 1e16 + 1, 0).
        // d = (1e16 + 1 ... ) cannot be written; use d = (−(1e16), 1, 0):
        // n·d = −1e16 + 1e16 + 1 = 1 > 0, invisible to a float evaluation.
        let d = DVec3::new(-1e16, 1.0, 0.0);
        assert_eq!(orient3d_direction(a, b, c, d), Orientation::Positive);
        assert_eq!(orient3d_direction(a, b, c, -d), Orientation::Negative);
    }

    #[test]
    fn tiny_and_huge_magnitudes_abstain_from_the_filter() {
        let s = 1e-200;
        let (a, b, c) = (DVec3::ZERO, DVec3::X * s, DVec3::Y * s);
        assert_eq!(
            orient3d_direction(a, b, c, DVec3::Z * s),
            Orientation::Positive
        );
        let h = 1e150;
        let (a, b, c) = (DVec3::ZERO, DVec3::X * h, DVec3::Y * h);
        assert_eq!(
            orient3d_direction(a, b, c, -DVec3::Z * h),
            Orientation::Negative
        );
        // Opposite huge coordinates: b − a overflows in plain f64.
        let m = f64::MAX / 2.0;
        let (a, b, c) = (
            DVec3::new(-m, 0.0, 0.0),
            DVec3::new(m, 0.0, 0.0),
            DVec3::new(-m, m, 0.0),
        );
        assert_eq!(orient3d_direction(a, b, c, DVec3::Z), Orientation::Positive);
        // A tiny face far from the origin, with a subnormal direction.
        let (a, b, c) = (
            DVec3::splat(1e10),
            DVec3::splat(1e10) + DVec3::X * 1e-6,
            DVec3::splat(1e10) + DVec3::Y * 1e-6,
        );
        let d = DVec3::new(1e-310, -2e-310, 3e-310);
        assert_eq!(orient3d_direction(a, b, c, d), Orientation::Positive);
    }
}
