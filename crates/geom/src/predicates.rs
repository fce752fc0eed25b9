//! Exact geometric predicates with typed signs and symbolic perturbation.
//!
//! Every predicate is staged, cheapest first:
//!
//! 1. a *semi-static float filter*: the determinant in plain `f64` plus an error bound computed
//!    from the largest coordinate differences (Meyer & Pion's scheme, with Shewchuk's stage-A
//!    constants times the permanent's bound, so the bound is rigorous for the evaluation order
//!    used here);
//! 2. an *exact small-integer stage*: when every coordinate difference is computed without
//!    rounding and all of them are integer multiples of one power of two within a few tens
//!    of bits (lattices with integer or dyadic spacing, the paper's main case, and quantized
//!    data), the determinant is evaluated exactly in `i64`/`i128`. This settles the exact
//!    zeros of cospherical lattice cells in a few nanoseconds instead of expansion arithmetic;
//!    When the differences are exact but span more bits (up to 62, as on grids with decimal
//!    spacing such as `i/49`, whose boxes are still exactly cospherical), `insphere` is
//!    evaluated in 384-bit integers: no expansion arithmetic and no large scratch buffers;
//! 3. `robust` (Shewchuk's adaptive predicates): stage A with the exact permanent, stage B on
//!    the rounded differences (which is already exact, and returns exact zeros, when the
//!    differences have no rounding error, as on lattices with integer or dyadic spacing),
//!    stage C, and only then full expansion arithmetic.
//!
//! This module is the only caller of `robust`. `robust` uses the opposite orientation sign to
//! ours (see the crate docs), which is undone here and nowhere else.
//!
//! [`insphere_sos`] adds Simulation of Simplicity (Edelsbrunner & Mücke 1990): the lifted
//! coordinate `|p|²` of every point is raised by `ε^(N − rank)`, so the point of highest rank
//! carries the most significant perturbation. The lifted 5×5 determinant is linear in that
//! column, so its perturbed sign is the sign of the first non-zero cofactor, taken in
//! descending rank: an `orient3d` of the other four points. Ranks are the points' input
//! indices, so degenerate inputs get a result that does not depend on insertion order.

use glam::DVec3;
use robust::Coord3D;

use crate::bigint::I384;

/// The sign of `orient3d(a, b, c, d)`: on which side of the oriented plane `abc` `d` lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// `d` is below `abc` (negative signed volume).
    Negative,
    /// The four points are coplanar.
    Zero,
    /// `d` is on the side of the right-hand normal of `abc` (positive signed volume).
    Positive,
}

/// Where a query point lies with respect to a sphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SphereSide {
    /// Strictly inside.
    Inside,
    /// Exactly on the sphere (never returned by [`insphere_sos`]).
    On,
    /// Strictly outside.
    Outside,
}

/// Shewchuk's `O3DERRBOUND_A` (7 + 56ε)ε times 6, the bound of the permanent by
/// `mx·my·mz`, rounded up.
const ORIENT3D_STATIC_BOUND: f64 = 9.4e-15;
/// Shewchuk's `ISPERRBOUND_A` (16 + 224ε)ε times 24, the bound of the permanent by
/// `(mx² + my² + mz²)·mx·my·mz`, rounded up.
const INSPHERE_STATIC_BOUND: f64 = 8.6e-14;
/// Below this the error bound itself could be computed in subnormal range; above
/// [`FILTER_MAX`] it could overflow. Either way the filter abstains.
const FILTER_MIN: f64 = 1e-280;
const FILTER_MAX: f64 = 1e280;

#[inline]
fn coord(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

#[inline]
fn sign_of(det: f64) -> Orientation {
    if det > 0.0 {
        Orientation::Positive
    } else if det < 0.0 {
        Orientation::Negative
    } else {
        Orientation::Zero
    }
}

/// `robust`'s orient3d determinant `det(a − d, b − d, c − d)`, filtered. Its sign is the
/// *opposite* of our orientation.
#[inline]
fn orient3d_raw(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    let ad = a - d;
    let bd = b - d;
    let cd = c - d;
    // Shewchuk's evaluation order, for which his error constant holds.
    let det = ad.z * (bd.x * cd.y - cd.x * bd.y)
        + bd.z * (cd.x * ad.y - ad.x * cd.y)
        + cd.z * (ad.x * bd.y - bd.x * ad.y);
    let m = ad.abs().max(bd.abs()).max(cd.abs());
    let scale = m.x * m.y * m.z;
    if scale > FILTER_MIN && scale < FILTER_MAX {
        let eps = ORIENT3D_STATIC_BOUND * scale;
        if det > eps || det < -eps {
            return det;
        }
    }
    if let Some(det) = orient3d_small_int([ad, bd, cd], [a, b, c], d) {
        return det;
    }
    if let Some(det) = orient3d_wide_int([ad, bd, cd], [a, b, c], d) {
        return det;
    }
    robust::orient3d(coord(a), coord(b), coord(c), coord(d))
}

/// `robust`'s insphere determinant, filtered: positive when `e` is inside the sphere of a
/// tetrahedron that is positive in *robust's* convention (negative in ours).
#[inline]
fn insphere_raw(a: DVec3, b: DVec3, c: DVec3, d: DVec3, e: DVec3) -> f64 {
    insphere_raw_bounded(a, b, c, d, e, f64::INFINITY)
}

/// [`insphere_raw`] with a precomputed static error bound tried first (see
/// [`InsphereFilter`]); `f64::INFINITY` disables it.
#[inline]
fn insphere_raw_bounded(
    a: DVec3,
    b: DVec3,
    c: DVec3,
    d: DVec3,
    e: DVec3,
    static_bound: f64,
) -> f64 {
    let ae = a - e;
    let be = b - e;
    let ce = c - e;
    let de = d - e;
    let ab = ae.x * be.y - be.x * ae.y;
    let bc = be.x * ce.y - ce.x * be.y;
    let cd = ce.x * de.y - de.x * ce.y;
    let da = de.x * ae.y - ae.x * de.y;
    let ac = ae.x * ce.y - ce.x * ae.y;
    let bd = be.x * de.y - de.x * be.y;
    let abc = ae.z * bc - be.z * ac + ce.z * ab;
    let bcd = be.z * cd - ce.z * bd + de.z * bc;
    let cda = ce.z * da + de.z * ac + ae.z * cd;
    let dab = de.z * ab + ae.z * bd + be.z * da;
    let alift = ae.length_squared();
    let blift = be.length_squared();
    let clift = ce.length_squared();
    let dlift = de.length_squared();
    let det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
    if det > static_bound || det < -static_bound {
        return det;
    }
    let m = ae.abs().max(be.abs()).max(ce.abs()).max(de.abs());
    let scale = m.x * m.y * m.z * m.length_squared();
    if scale > FILTER_MIN && scale < FILTER_MAX {
        let eps = INSPHERE_STATIC_BOUND * scale;
        if det > eps || det < -eps {
            return det;
        }
    }
    if let Some(det) = insphere_small_int([ae, be, ce, de], [a, b, c, d], e) {
        return det;
    }
    if let Some(det) = insphere_wide_int([ae, be, ce, de], [a, b, c, d], e) {
        return det;
    }
    robust::insphere(coord(a), coord(b), coord(c), coord(d), coord(e))
}

/// Whether `x − y` was computed without rounding (the tail of Knuth's two-diff is zero).
#[inline]
fn exact_difference(x: f64, y: f64, diff: f64) -> bool {
    let y_virtual = x - diff;
    let x_virtual = diff + y_virtual;
    (x - x_virtual) + (y_virtual - y) == 0.0
}

/// The differences `p[i] − q`, already computed, scaled exactly to integers of magnitude
/// below `2^max_bits`, if they all were exact and fit; `None` otherwise.
///
/// The scale is the power of two that brings the largest difference just below
/// `2^max_bits`; every difference must then be an integer, which holds exactly when all of
/// them are multiples of a common power of two spanning at most `max_bits` bits.
#[inline]
fn small_ints<const N: usize>(
    diffs: [DVec3; N],
    p: [DVec3; N],
    q: DVec3,
    max_bits: i32,
) -> Option<[[i64; 3]; N]> {
    let mut largest = DVec3::ZERO;
    for d in &diffs {
        largest = largest.max(d.abs());
    }
    let m = largest.max_element();
    if m == 0.0 {
        return Some([[0; 3]; N]);
    }
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i32;
    if biased == 0 {
        return None; // subnormal: leave it to robust
    }
    // m < 2^(biased − 1022), so m·scale < 2^max_bits. The power of two is built from its
    // bits (max_bits + 1022 − biased stays in the normal exponent range for the inputs
    // that get here: m is at least 2^-1022 and max_bits ≤ 62).
    let exponent = max_bits + 1022 - biased;
    if !(-1022..=1023).contains(&exponent) {
        return None;
    }
    let scale = f64::from_bits(((exponent + 1023) as u64) << 52);
    let mut out = [[0i64; 3]; N];
    for i in 0..N {
        let scaled = diffs[i] * scale;
        for k in 0..3 {
            // |scaled| < 2^62 fits i64; the round trip is exact iff scaled is an integer.
            let int = scaled[k] as i64;
            if int as f64 != scaled[k] || !exact_difference(p[i][k], q[k], diffs[i][k]) {
                return None;
            }
            out[i][k] = int;
        }
    }
    Some(out)
}

/// `det(ad, bd, cd)` exactly for exact differences spanning at most 62 bits, in 384-bit
/// integers (|det| < 6·2^186).
#[cold]
fn orient3d_wide_int(diffs: [DVec3; 3], p: [DVec3; 3], d: DVec3) -> Option<f64> {
    let [a, b, c] = small_ints(diffs, p, d, 62)?;
    let w = i128::from;
    let m = |x: i64, y: i64, z: i64, v: i64| w(x) * w(y) - w(z) * w(v);
    let term = |z: i64, minor: i128| I384::from_i128(minor).mul_i128(w(z));
    let det = term(a[2], m(b[0], c[1], c[0], b[1]))
        .add(term(b[2], m(c[0], a[1], a[0], c[1])))
        .add(term(c[2], m(a[0], b[1], b[0], a[1])));
    Some(f64::from(det.signum()))
}

/// robust's insphere determinant exactly, for exact differences spanning at most 62 bits
/// (|det| < 4·2^125.6·2^188.6 < 2^317), in 384-bit integers: the common case of grids with
/// decimal spacing (`i/49` rounded), whose boxes are exactly cospherical but whose
/// coordinates are not small integers.
#[cold]
fn insphere_wide_int(diffs: [DVec3; 4], p: [DVec3; 4], e: DVec3) -> Option<f64> {
    let [a, b, c, d] = small_ints(diffs, p, e, 62)?;
    let w = i128::from;
    let m2 = |u: [i64; 3], v: [i64; 3]| w(u[0]) * w(v[1]) - w(v[0]) * w(u[1]);
    let (ab, bc, cd, da, ac, bd) = (m2(a, b), m2(b, c), m2(c, d), m2(d, a), m2(a, c), m2(b, d));
    let big = I384::from_i128;
    let term = |z: i64, m: i128| big(m).mul_i128(w(z));
    let abc = term(a[2], bc).sub(term(b[2], ac)).add(term(c[2], ab));
    let bcd = term(b[2], cd).sub(term(c[2], bd)).add(term(d[2], bc));
    let cda = term(c[2], da).add(term(d[2], ac)).add(term(a[2], cd));
    let dab = term(d[2], ab).add(term(a[2], bd)).add(term(b[2], da));
    let lift = |u: [i64; 3]| w(u[0]) * w(u[0]) + w(u[1]) * w(u[1]) + w(u[2]) * w(u[2]);
    let det = abc
        .mul_i128(lift(d))
        .sub(dab.mul_i128(lift(c)))
        .add(cda.mul_i128(lift(b)))
        .sub(bcd.mul_i128(lift(a)));
    Some(f64::from(det.signum()))
}

#[inline]
fn sign_f64(v: i128) -> f64 {
    v.signum() as f64
}

/// `det(ad, bd, cd)` exactly, for differences of at most 40 bits (|det| < 6·2^120).
#[inline]
fn orient3d_small_int(diffs: [DVec3; 3], p: [DVec3; 3], d: DVec3) -> Option<f64> {
    let [a, b, c] = small_ints(diffs, p, d, 40)?;
    let m = |x: i64, y: i64, z: i64, w: i64| {
        i128::from(x) * i128::from(y) - i128::from(z) * i128::from(w)
    };
    let det = i128::from(a[2]) * m(b[0], c[1], c[0], b[1])
        + i128::from(b[2]) * m(c[0], a[1], a[0], c[1])
        + i128::from(c[2]) * m(a[0], b[1], b[0], a[1]);
    Some(sign_f64(det))
}

/// robust's insphere determinant exactly, for differences of at most 22 bits
/// (|det| < 4·3·2^44·6·2^66 < 2^117).
#[inline]
fn insphere_small_int(diffs: [DVec3; 4], p: [DVec3; 4], e: DVec3) -> Option<f64> {
    let [a, b, c, d] = small_ints(diffs, p, e, 22)?;
    // 2x2 minors fit in i64 (< 2^45); 3x3 minors and the result need i128.
    let m2 = |u: [i64; 3], v: [i64; 3]| u[0] * v[1] - v[0] * u[1];
    let (ab, bc, cd, da, ac, bd) = (m2(a, b), m2(b, c), m2(c, d), m2(d, a), m2(a, c), m2(b, d));
    let w = i128::from;
    let abc = w(a[2]) * w(bc) - w(b[2]) * w(ac) + w(c[2]) * w(ab);
    let bcd = w(b[2]) * w(cd) - w(c[2]) * w(bd) + w(d[2]) * w(bc);
    let cda = w(c[2]) * w(da) + w(d[2]) * w(ac) + w(a[2]) * w(cd);
    let dab = w(d[2]) * w(ab) + w(a[2]) * w(bd) + w(b[2]) * w(da);
    let lift = |u: [i64; 3]| w(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    let det = (lift(d) * abc - lift(c) * dab) + (lift(b) * cda - lift(a) * bcd);
    Some(sign_f64(det))
}

/// A fully static filter for many `insphere` calls on points inside one box (Meyer & Pion's
/// static stage): every coordinate difference is at most the box's largest side `E`, so
/// `8.6e-14 · 3E⁵` bounds the rounding error of every determinant, and a determinant above it
/// is decided without computing a per-call bound. Anything else goes through the full
/// [`insphere`] chain, so the answer is always exact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InsphereFilter {
    bound: f64,
}

impl InsphereFilter {
    /// The filter for points whose bounding box has largest side `extent`. Outside the range
    /// where the bound is representable it never decides (every call takes the full chain).
    #[must_use]
    pub fn for_extent(extent: f64) -> Self {
        let scale = 3.0 * extent.powi(5);
        let bound = if scale.is_finite() && scale > FILTER_MIN && scale < FILTER_MAX {
            // 1% over the bound covers the rounding in computing it.
            INSPHERE_STATIC_BOUND * scale * 1.01
        } else {
            f64::INFINITY
        };
        InsphereFilter { bound }
    }

    /// [`insphere`] for points inside the box this filter was made for.
    #[must_use]
    #[inline]
    pub fn insphere(&self, a: DVec3, b: DVec3, c: DVec3, d: DVec3, e: DVec3) -> SphereSide {
        side_of(insphere_raw_bounded(a, b, c, d, e, self.bound))
    }
}

/// Exact orientation of `d` relative to the oriented plane through `a`, `b`, `c`.
///
/// ```
/// use tetcloud_geom::{orient3d, DVec3, Orientation};
/// let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
/// assert_eq!(orient3d(a, b, c, DVec3::Z), Orientation::Positive);
/// assert_eq!(orient3d(a, b, c, -DVec3::Z), Orientation::Negative);
/// assert_eq!(orient3d(a, b, c, DVec3::new(0.3, 0.3, 0.0)), Orientation::Zero);
/// ```
#[must_use]
#[inline]
pub fn orient3d(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> Orientation {
    // robust is positive when d is *below* abc: swap.
    sign_of(-orient3d_raw(a, b, c, d))
}

/// Exact position of `e` relative to the circumsphere of the positively oriented tetrahedron
/// `(a, b, c, d)` (see [`orient3d`]). For a negatively oriented tetrahedron the answer is
/// mirrored; for a flat one it is meaningless.
///
/// ```
/// use tetcloud_geom::{insphere, DVec3, SphereSide};
/// let t = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
/// assert_eq!(insphere(t[0], t[1], t[2], t[3], DVec3::splat(0.25)), SphereSide::Inside);
/// assert_eq!(insphere(t[0], t[1], t[2], t[3], DVec3::new(1.0, 1.0, 1.0)), SphereSide::On);
/// assert_eq!(insphere(t[0], t[1], t[2], t[3], DVec3::splat(2.0)), SphereSide::Outside);
/// ```
#[must_use]
#[inline]
pub fn insphere(a: DVec3, b: DVec3, c: DVec3, d: DVec3, e: DVec3) -> SphereSide {
    side_of(insphere_raw(a, b, c, d, e))
}

/// robust's insphere sign for our positive orientation: the raw determinant is negative
/// inside.
#[inline]
fn side_of(det: f64) -> SphereSide {
    if det < 0.0 {
        SphereSide::Inside
    } else if det > 0.0 {
        SphereSide::Outside
    } else {
        SphereSide::On
    }
}

/// [`insphere`] under Simulation of Simplicity: never [`SphereSide::On`].
///
/// `p[0..4]` is a positively oriented, non-flat tetrahedron and `p[4]` the query point;
/// `rank` gives each point's perturbation priority (distinct; higher is more significant).
/// When the five points are exactly cospherical, the point of highest rank is treated as
/// slightly *outside* the sphere of the other four (its lifted coordinate is raised).
///
/// ```
/// use tetcloud_geom::{insphere_sos, DVec3, SphereSide};
/// // Five corners of a cube are cospherical.
/// let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 1.0, 1.0)];
/// assert_eq!(insphere_sos(p, [0, 1, 2, 3, 4]), SphereSide::Outside);
/// // The answer is decided by ranks, never `On`.
/// assert_ne!(insphere_sos(p, [4, 1, 2, 3, 0]), SphereSide::On);
/// ```
#[must_use]
pub fn insphere_sos(p: [DVec3; 5], rank: [u32; 5]) -> SphereSide {
    let det = insphere_raw(p[0], p[1], p[2], p[3], p[4]);
    let det = if det != 0.0 {
        det
    } else {
        perturbed_insphere_sign(&p, rank)
    };
    // Same sign convention as `insphere`: the raw determinant is negative inside.
    if det < 0.0 {
        SphereSide::Inside
    } else {
        SphereSide::Outside
    }
}

/// The perturbed answer of [`insphere_sos`] for five points already known to be exactly
/// cospherical ([`insphere`] returned [`SphereSide::On`]): skips re-evaluating the
/// determinant, which on such input takes `robust`'s slowest path.
#[must_use]
pub fn resolve_cospherical(p: [DVec3; 5], rank: [u32; 5]) -> SphereSide {
    if perturbed_insphere_sign(&p, rank) < 0.0 {
        SphereSide::Inside
    } else {
        SphereSide::Outside
    }
}

/// Sign (±1) of the lifted determinant `det[x y z (|p|²+ε_i) 1]` when its unperturbed value
/// is zero: the cofactor of the lifted column for the most significant point whose
/// cofactor does not vanish.
#[cold]
fn perturbed_insphere_sign(p: &[DVec3; 5], rank: [u32; 5]) -> f64 {
    let mut rows = [0usize, 1, 2, 3, 4];
    rows.sort_unstable_by(|&i, &j| rank[j].cmp(&rank[i]));
    for &i in &rows {
        let mut others = [DVec3::ZERO; 4];
        let mut k = 0;
        for (j, &q) in p.iter().enumerate() {
            if j != i {
                others[k] = q;
                k += 1;
            }
        }
        // The minor without row i and the lifted column is robust's orient3d of the other
        // four rows in order; the cofactor sign is (−1)^(i + 3).
        let minor = orient3d_raw(others[0], others[1], others[2], others[3]);
        if minor != 0.0 {
            return if i % 2 == 1 { minor } else { -minor };
        }
    }
    // Unreachable for a non-flat tetrahedron p[0..4]: its own minor (i = 4) is non-zero.
    // A flat input gets a deterministic answer rather than a panic.
    1.0
}

/// Exact orientation of the 2D triangle `(a, b, c)`: positive when counter-clockwise.
#[must_use]
#[inline]
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Orientation {
    let c2 = |p: [f64; 2]| robust::Coord { x: p[0], y: p[1] };
    sign_of(robust::orient2d(c2(a), c2(b), c2(c)))
}

/// Whether three points lie on one line, decided exactly (all three coordinate-plane
/// projections are degenerate).
#[must_use]
pub fn collinear(a: DVec3, b: DVec3, c: DVec3) -> bool {
    let xy = |p: DVec3| [p.x, p.y];
    let yz = |p: DVec3| [p.y, p.z];
    let zx = |p: DVec3| [p.z, p.x];
    orient2d(xy(a), xy(b), xy(c)) == Orientation::Zero
        && orient2d(yz(a), yz(b), yz(c)) == Orientation::Zero
        && orient2d(zx(a), zx(b), zx(c)) == Orientation::Zero
}

#[cfg(test)]
mod tests;
