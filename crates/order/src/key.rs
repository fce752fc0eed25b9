//! Power keys with rigorous error bounds: the floating-point circumcentre, the view-free power
//! and, per view, a bound on how far each computed key can be from the exact one.
//!
//! **Belongs in `tetcloud-geom`** next to `circumsphere` (it is a circumcentre with a forward
//! error bound); it lives here until the geom owner takes it, like [`crate::exact`].
//!
//! # What is bounded
//!
//! With `O` the (floating-point) bounding-box centre, `a' = a − O` for the tet's first vertex
//! `a`, `c = C − O` for the *exact* circumcentre `C` and `V' = V − O` for the exact eye, the
//! exact perspective key is `k* = 2a'·c − |a'|² − 2V'·c = g(V, A) − |V'|²` (the dropped
//! `|V'|²` is the same for every tet). [`tet_key`] returns the computed `Ĉ' ≈ c`, the computed
//! power `p̂ = 2â'·Ĉ' − |â'|²` and `E ≥ ‖Ĉ' − c‖∞`; [`KeyBound`] turns `E` into `B ≥ |k̂ − k*|`
//! for the computed key `k̂ = p̂ − 2V̂'·Ĉ'` of one view. For an orthographic direction `d` the
//! key is `d·Ĉ'` and the bound is on `|d·Ĉ' − d·c|`.
//!
//! # The circumcentre bound
//!
//! `x = C − a = N / D` with `u, v, w` the edge vectors from `a`,
//! `N = |u|²(v×w) + |v|²(w×u) + |w|²(u×v)` and `D = 2 u·(v×w)`. The edges are scaled by one
//! power of two so that their largest component is in `[1, 2)` (exact; the computed `x` is the
//! same as unscaled whenever nothing under- or overflows). In that frame (standard model,
//! `ε = 2⁻⁵³`):
//!
//! * every one of the 18 degree-4 monomials of `N_i` carries at most 12 rounding factors (4
//!   from its inputs `fl(b − a)`, 3 from `|u|²`, 2 from the cross product, 1 from the product,
//!   2 from the final sum), so `|N̂_i − N_i| ≤ γ₁₂ Ñ_i ≤ 13ε Ñ̂_i`, `Ñ` being `N` with every
//!   monomial replaced by its absolute value;
//! * each of the 6 monomials of `D` carries at most 8 (3 inputs, 2 cross, 1 product, 2 sum):
//!   `|D̂ − D| ≤ 9ε D̃̂`;
//! * with `ρ = e_D / |D̂| < ½`, `|N̂_i/D̂ − N_i/D| ≤ (e_N,i/|D̂| + |N̂_i/D̂| ρ) / (1 − ρ)`, plus
//!   `ε|x̂_i|` for the division's own rounding.
//!
//! Every magnitude in that frame is below 300, so an underflow anywhere (absolute error at most
//! `2⁻¹⁰⁷⁴` per operation, amplified by at most `10⁴`) is covered by an absolute `10⁻²⁹⁰` added to
//! `e_N` and `e_D`. Then `Ĉ' = fl(â' + x̂)` adds `ε‖â'‖∞` (rounding `a − O`) and `ε‖Ĉ'‖∞`. The
//! bound's own floating-point evaluation is covered by a relative margin of `10⁻¹⁰` (it is at
//! most ~40ε) and an absolute margin of a few subnormal units. A tet whose edges are outside
//! `[2⁻¹⁰⁰⁰, 2¹⁰⁰⁰]`, or whose `ρ ≥ ½`, gets `E = ∞`: its faces are always tested exactly.
//!
//! # The key bound
//!
//! With `H₁ ≥ ‖â'‖₁` for every vertex (from the bounding box), `V₁ = ‖2V̂'‖₁` and
//! `C∞ = ‖Ĉ'‖∞`, expanding `k̂ − k*` term by term (the power's evaluation `γ₄`, the rounding of
//! `a − O` and of `V − O`, the dot product `γ₃`, the final subtraction) gives
//!
//! `|k̂ − k*| ≤ E (2H₁ + V₁)(1 + ε)² + ε (10.1 H₁ C∞ + 6.1 H₁² + 4.1 V₁ C∞) + ε|k̂|`,
//!
//! which [`KeyBound`] evaluates with rounded-up constants. Orthographically,
//! `|fl(d·Ĉ') − d·c| ≤ ‖d‖₁ (E + 3.01ε C∞)`.

use tetcloud_geom::DVec3;

/// Unit roundoff `2⁻⁵³`.
const EPS: f64 = f64::EPSILON * 0.5;
/// Relative margin for the rounding of the bound computations themselves.
const MARGIN: f64 = 1.0 + 1e-10;
/// Absolute slack in the normalized frame for underflow (see the module docs).
const TINY: f64 = 1e-290;
/// Absolute slack in world units: a few subnormal units per operation.
const SUBNORMAL_SLACK: f64 = 64.0 * f64::from_bits(1);

/// A tet's view-free key data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TetKey {
    /// `Ĉ' ≈ C − O`.
    pub center: DVec3,
    /// `p̂ ≈ |C − O|² − r²`, the power of `O`.
    pub power: f64,
    /// `E ≥ ‖Ĉ' − (C − O)‖∞` (possibly `∞`).
    pub center_error: f64,
}

/// `2^k` for `|k| ≤ 1022`.
fn pow2(k: i32) -> f64 {
    debug_assert!(k.abs() <= 1022);
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// The circumcentre, power and centre error bound of tet `p` relative to `origin` (see the
/// module docs); `None` if the float computation finds it flat or overflowing.
#[must_use]
pub(crate) fn tet_key(p: [DVec3; 4], origin: DVec3) -> Option<TetKey> {
    let u = p[1] - p[0];
    let v = p[2] - p[0];
    let w = p[3] - p[0];
    let a = p[0] - origin;
    let s = u.abs().max(v.abs()).max(w.abs()).max_element();
    if !s.is_finite() || s == 0.0 {
        return None;
    }
    let k = ((s.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let (x, error) = if (-1000..=1000).contains(&k) {
        let f = pow2(-k);
        let (x, e) = normalized_offset(u * f, v * f, w * f)?;
        let back = pow2(k);
        (x * back, e * back)
    } else {
        // Extreme edge lengths: plain formula, no bound (always tested exactly).
        let (x, _) = normalized_offset(u, v, w)?;
        (x, f64::INFINITY)
    };
    let center = a + x;
    let power = 2.0 * a.dot(center) - a.length_squared();
    if !center.is_finite() || !power.is_finite() {
        return None;
    }
    let center_error = (error + EPS * (a.abs().max_element() + center.abs().max_element()))
        * MARGIN
        + SUBNORMAL_SLACK;
    Some(TetKey {
        center,
        power,
        center_error: if center_error.is_nan() {
            f64::INFINITY
        } else {
            center_error
        },
    })
}

/// The stand-in key of a tetrahedron whose float circumsphere [`tet_key`] cannot give (a valid
/// but nearly flat cell: the denominator rounds to zero or the centre overflows): its centroid
/// as a sphere of radius 0, so the key is the squared distance from the eye to the centroid,
/// with an infinite error bound. Every face of the cell then gets the exact test, and the
/// repair puts the cell where the exact constraints say; `None` if even that overflows.
#[must_use]
pub(crate) fn centroid_key(p: [DVec3; 4], origin: DVec3) -> Option<TetKey> {
    let center = (p[0] + p[1] + p[2] + p[3]) * 0.25 - origin;
    let power = center.length_squared();
    (center.is_finite() && power.is_finite()).then_some(TetKey {
        center,
        power,
        center_error: f64::INFINITY,
    })
}

/// `x = N / D` for edges `u, v, w` (normalized: largest component in `[1, 2)`), and a bound on
/// `‖x̂ − x‖∞` for the exact offset of the exact (unrounded, unscaled-then-scaled) edges; `∞`
/// when the denominator is too uncertain. `None` when `D̂` is zero or not finite.
fn normalized_offset(u: DVec3, v: DVec3, w: DVec3) -> Option<(DVec3, f64)> {
    let cross = |a: DVec3, b: DVec3| {
        DVec3::new(
            a.y * b.z - a.z * b.y,
            a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x,
        )
    };
    let abs_cross = |a: DVec3, b: DVec3| {
        DVec3::new(
            (a.y * b.z).abs() + (a.z * b.y).abs(),
            (a.z * b.x).abs() + (a.x * b.z).abs(),
            (a.x * b.y).abs() + (a.y * b.x).abs(),
        )
    };
    let len2 = |a: DVec3| a.x * a.x + a.y * a.y + a.z * a.z;
    let dot = |a: DVec3, b: DVec3| a.x * b.x + a.y * b.y + a.z * b.z;
    let (cvw, cwu, cuv) = (cross(v, w), cross(w, u), cross(u, v));
    let (lu, lv, lw) = (len2(u), len2(v), len2(w));
    let d = 2.0 * dot(u, cvw);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let n = lu * cvw + lv * cwu + lw * cuv;
    let x = n / d;
    let acvw = abs_cross(v, w);
    let n_abs = lu * acvw + lv * abs_cross(w, u) + lw * abs_cross(u, v);
    let d_abs = 2.0 * dot(u.abs(), acvw);
    let e_n = n_abs * (13.0 * EPS) + DVec3::splat(TINY);
    let e_d = d_abs * (9.0 * EPS) + TINY;
    let dd = d.abs();
    let rho = e_d / dd;
    if rho.is_nan() || rho >= 0.5 {
        return Some((x, f64::INFINITY));
    }
    let xa = x.abs();
    let e = (e_n / dd + xa * ((1.0 + EPS) * rho)) / (1.0 - rho) + xa * (EPS * (1.0 + EPS));
    Some((x, e.max_element() * MARGIN))
}

/// Per-view constants of the key bound: `B = E·s_error + C∞·s_center + s_const + |k̂|·ε' + slack`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct KeyBound {
    s_error: f64,
    s_center: f64,
    s_const: f64,
    s_key: f64,
}

impl KeyBound {
    /// For the perspective key `p̂ − v2·Ĉ'`, `v2 = 2(V − O)` as computed; `h1 ≥ ‖â'‖₁` for
    /// every tet.
    pub(crate) fn perspective(v2: DVec3, h1: f64) -> Self {
        let v1 = v2.abs().element_sum();
        KeyBound {
            s_error: (2.0 * h1 + v1) * (1.0 + 4.0 * EPS) * MARGIN,
            s_center: EPS * (11.0 * h1 + 5.0 * v1) * MARGIN,
            s_const: EPS * 7.0 * h1 * h1 * MARGIN,
            s_key: EPS * MARGIN,
        }
    }

    /// For the orthographic key `d·Ĉ'`.
    pub(crate) fn orthographic(d: DVec3) -> Self {
        let d1 = d.abs().element_sum();
        KeyBound {
            s_error: d1 * (1.0 + 4.0 * EPS) * MARGIN,
            s_center: d1 * 3.1 * EPS * MARGIN,
            s_const: 0.0,
            s_key: 0.0,
        }
    }

    /// `B ≥ |k̂ − k*|` for a tet with centre error `e` and centre `c` whose computed key is
    /// `key`.
    #[inline]
    pub(crate) fn bound(&self, e: f64, c: DVec3, key: f64) -> f64 {
        if !key.is_finite() {
            return f64::INFINITY;
        }
        let c_inf = c.x.abs().max(c.y.abs()).max(c.z.abs());
        e * self.s_error
            + c_inf * self.s_center
            + self.s_const
            + key.abs() * self.s_key
            + SUBNORMAL_SLACK
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::{Signed, ToPrimitive};
    use tetcloud_testkit::exact::{circumcenter as exact_center, dot, q, qv, sub, Q};

    /// `|a − b| ≤ bound`, exactly.
    fn within(a: &Q, b: &Q, bound: f64) -> bool {
        (a - b).abs() <= q(bound)
    }

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// Random tets, slivers (a fourth vertex pushed towards the plane of the other three by
    /// `10⁻ᵏ`), near-flat needles and extreme scales and offsets: the computed centre and both
    /// kinds of key are within their bounds of the exact rational values.
    #[test]
    fn bounds_hold_against_exact_rationals() {
        let mut seed = 42;
        let mut checked = 0;
        let mut finite = 0;
        let mut worst = 0.0f64;
        for case in 0..600 {
            let scale = [1.0, 1e-3, 1e7, 3e-40, 1e40][case % 5];
            let offset = [0.0, 1.0, -1e3, 1e6][(case / 5) % 4] * scale;
            let mut p: [DVec3; 4] = std::array::from_fn(|_| {
                DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * scale
                    + DVec3::splat(offset)
            });
            let flatness = [1.0, 1e-3, 1e-8, 1e-13, 1e-15][(case / 20) % 5];
            // Pull p3 towards the plane of p0, p1, p2.
            let mid = (p[0] + p[1] + p[2]) / 3.0;
            p[3] = mid + (p[3] - mid) * flatness;
            let origin = DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * scale
                + DVec3::splat(offset);
            let Some(key) = tet_key(p, origin) else {
                continue;
            };
            let c = exact_center(p);
            let o = qv(origin);
            let cp = sub(&c, &o);
            let hat = qv(key.center);
            if key.center_error.is_finite() {
                finite += 1;
                for i in 0..3 {
                    let err = (&hat[i] - &cp[i]).abs().to_f64().unwrap_or(0.0);
                    worst = worst.max(err / key.center_error);
                }
                for i in 0..3 {
                    assert!(
                        within(&hat[i], &cp[i], key.center_error),
                        "case {case}: centre component {i} off by {} > {}",
                        (&hat[i] - &cp[i]).abs().to_f64().unwrap_or(f64::NAN),
                        key.center_error
                    );
                }
            }
            let a = sub(&qv(p[0]), &o);
            let h1 = p
                .iter()
                .map(|&x| (x - origin).abs().element_sum())
                .fold(0.0, f64::max)
                * (1.0 + 1e-12);
            let eye =
                origin + DVec3::new(lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)) * scale * 5.0;
            let v2 = 2.0 * (eye - origin);
            let k_hat = key.power - v2.dot(key.center);
            let vp = sub(&qv(eye), &o);
            let two = q(2.0);
            let k_exact = &two * dot(&a, &cp) - dot(&a, &a) - &two * dot(&vp, &cp);
            let b = KeyBound::perspective(v2, h1).bound(key.center_error, key.center, k_hat);
            if b.is_finite() {
                assert!(
                    within(&q(k_hat), &k_exact, b),
                    "case {case}: perspective key"
                );
            }
            let d = DVec3::new(lcg(&mut seed), lcg(&mut seed), 0.3);
            let kd = d.dot(key.center);
            let bd = KeyBound::orthographic(d).bound(key.center_error, key.center, kd);
            if bd.is_finite() {
                assert!(
                    within(&q(kd), &dot(&qv(d), &cp), bd),
                    "case {case}: ortho key"
                );
            }
            checked += 1;
        }
        assert!(checked > 500 && finite > 400, "{checked} {finite}");
        // The bound is rigorous, not absurdly loose: some centre error reaches a visible
        // fraction of it.
        eprintln!("largest centre error / bound: {worst:.3e}");
        assert!(worst > 1e-3, "{worst}");
    }
}
