//! Analytic integration of the density-emitter model along one ray piece (paper §2–§3,
//! eqs. 2–3; DESIGN.md "Cloud optics").
//!
//! On a piece of world length `L` inside one band, with `f` linear from `f_a` to `f_b`, the
//! density `ρ(f)` is linear along the ray, so the optical depth is exactly the trapezoid
//! `D_c = s·σ_c·L·(ρ(f_a) + ρ(f_b))/2`, the transmittance is `T_c = exp(−D_c)` and the emitted
//! light is `I_c = (C_c/σ_c)·(1 − T_c)`. With grey σ a single `expm1` gives both `T` and
//! `1 − T` for all three channels. Limits are guarded: `L → 0` or `ρ → 0` give `I = 0, T = 1`
//! exactly (and `1 − T` is computed as `−expm1(−D)`, accurate for tiny `D`), `σ_c = 0` gives
//! the limit `I_c = C_c·s·L·ρ̄`, and a huge or infinite `D` gives `T = 0, I = C/σ` without NaN.
//!
//! The exponential is `expm1_nonpositive`, a branch-free Cody–Waite + polynomial `expm1`
//! within 2 ulp of libm's (tested), so loops over fragments vectorize. `BandKernel` holds a
//! grey-σ band's constants (density slope, `s·σ`, `1/σ`) for the tile loop's batches.

use crate::slicing::for_each_piece;
use crate::transfer::{Band, ColorMode, TransferFunction};

/// Light emitted towards the eye by a ray piece and the piece's transmittance, per channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// `I`: linear RGB light leaving the front of the piece.
    pub emitted: [f64; 3],
    /// `T`: the fraction of light from behind that passes through.
    pub transmittance: [f64; 3],
}

impl Segment {
    /// An empty piece: no light, full transmittance.
    pub const EMPTY: Segment = Segment {
        emitted: [0.0; 3],
        transmittance: [1.0; 3],
    };

    /// This piece followed (further from the eye) by `behind`: front-to-back `over`.
    #[must_use]
    #[inline]
    pub fn then(self, behind: Segment) -> Segment {
        Segment {
            emitted: std::array::from_fn(|c| {
                self.emitted[c] + self.transmittance[c] * behind.emitted[c]
            }),
            transmittance: std::array::from_fn(|c| self.transmittance[c] * behind.transmittance[c]),
        }
    }
}

/// Integrates one piece that lies in `band`: world length `length`, `f` from `f_a` to `f_b`.
///
/// ```
/// use tetcloud_render::{integrate_band, Band, ColorMode};
/// // A constant slab: T = exp(−s·ρ·d).
/// let band = Band::new([0.0, 1.0], [1.0, 1.0, 1.0], [2.0, 2.0]);
/// let seg = integrate_band(&band, 0.5, ColorMode::Constant, 3.0, 0.2, 0.7);
/// assert!((seg.transmittance[0] - (-3.0f64).exp()).abs() < 1e-15);
/// assert!((seg.emitted[1] - (1.0 - (-3.0f64).exp())).abs() < 1e-15);
/// ```
#[must_use]
#[inline]
pub fn integrate_band(
    band: &Band,
    density_scale: f64,
    mode: ColorMode,
    length: f64,
    f_a: f64,
    f_b: f64,
) -> Segment {
    let rho_mean = 0.5 * (band.density_at(f_a) + band.density_at(f_b));
    // Optical depth for σ = 1; a NaN from a degenerate piece is dropped too.
    let depth = density_scale * length * rho_mean.max(0.0);
    if depth.is_nan() || depth <= 0.0 {
        return Segment::EMPTY;
    }
    let color = match mode {
        ColorMode::Constant => band.color,
        ColorMode::Mixture => band.color_at(0.5 * (f_a + f_b)),
    };
    match band.sigma {
        Some(s) if !(s[0] == s[1] && s[1] == s[2]) => {
            let mut seg = Segment::EMPTY;
            for c in 0..3 {
                let (i, t) = emit(color[c], s[c], depth);
                seg.emitted[c] = i;
                seg.transmittance[c] = t;
            }
            seg
        }
        grey => {
            let sigma = grey.map_or(1.0, |s| s[0]);
            if sigma == 0.0 {
                return Segment {
                    emitted: color.map(|c| c * depth),
                    transmittance: [1.0; 3],
                };
            }
            // One transcendental call for all three channels.
            let em1 = expm1_nonpositive(-sigma * depth); // T − 1
            let k = -em1 / sigma;
            Segment {
                emitted: color.map(|c| c * k),
                transmittance: [1.0 + em1; 3],
            }
        }
    }
}

/// `(I, T)` of one channel with colour `c`, extinction `sigma`, σ-free optical depth `depth`.
#[inline]
fn emit(c: f64, sigma: f64, depth: f64) -> (f64, f64) {
    if sigma == 0.0 {
        return (c * depth, 1.0);
    }
    let em1 = expm1_nonpositive(-sigma * depth);
    (-em1 * c / sigma, 1.0 + em1)
}

/// `e^x − 1` for `x ≤ 0` (and `−∞`), to within 2 ulp of `f64::exp_m1`, without a libm call
/// and without branches, so that loops over many fragments vectorize.
///
/// Cody–Waite reduction `x = k·ln 2 + r`, `|r| ≤ ln 2 / 2`, a degree-13 Taylor polynomial for
/// `e^r − 1` (truncation below 2e-17 relative), then `e^x − 1 = 2^k·(e^r − 1) + (2^k − 1)`,
/// which is exact in its last step for `k = 0` (so tiny optical depths keep full relative
/// accuracy, as with `expm1`). Below `x = −40`, `e^x < 5e-18` is below half an ulp of 1 and
/// the result is `−1` either way; NaN also gives `−1` (callers drop NaN depths first).
#[must_use]
#[inline]
pub(crate) fn expm1_nonpositive(x: f64) -> f64 {
    // One implementation: the lane version on a splat (the same instructions at one width).
    expm1_nonpositive_lanes(wide::f64x4::splat(x)).to_array()[0]
}

/// [`expm1_nonpositive`] on four lanes.
#[must_use]
#[inline(always)]
pub(crate) fn expm1_nonpositive_lanes(x: wide::f64x4) -> wide::f64x4 {
    use wide::{f64x4 as V, u64x4 as U};
    // `max` with the constant second maps NaN to −40.
    let x = x.fast_max(V::splat(-40.0));
    let t = x * V::splat(EXPM1_INV_LN2) + V::splat(EXPM1_ROUND);
    let k = t - V::splat(EXPM1_ROUND);
    let r = (x - k * V::splat(EXPM1_LN2_HI)) - k * V::splat(EXPM1_LN2_LO);
    let c = EXPM1_TAYLOR.map(V::splat);
    // Estrin's scheme: four dependent steps instead of Horner's twelve (its latency bounds
    // the mixture option's pixel pass).
    let r2 = r * r;
    let r4 = r2 * r2;
    let b0 = (c[0] + c[1] * r) + (c[2] + c[3] * r) * r2;
    let b1 = (c[4] + c[5] * r) + (c[6] + c[7] * r) * r2;
    let b2 = (c[8] + c[9] * r) + (c[10] + c[11] * r) * r2;
    let q = (b0 + b1 * r4) + b2 * (r4 * r4);
    let p = r + r2 * q;
    // 2^k from the integer in t's low bits (k ∈ [−58, 0], so the exponent stays normal).
    let k_bits = t.to_bits() - U::splat(EXPM1_ROUND.to_bits());
    let scale = V::from_bits((k_bits + U::splat(1023)) << 52u32);
    scale * p + (scale - V::ONE)
}

// fdlibm's split of ln 2: EXPM1_LN2_HI has 32 trailing zero bits, so k·LN2_HI is exact.
const EXPM1_LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const EXPM1_LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
const EXPM1_INV_LN2: f64 = std::f64::consts::LOG2_E;
/// Adding 1.5·2^52 rounds to an integer held in the low mantissa bits.
const EXPM1_ROUND: f64 = 6_755_399_441_055_744.0;
/// 1/n! for n = 2 up to 13: `q(r) = Σ EXPM1_TAYLOR[i]·r^i`, `e^r − 1 = r + r²·q(r)`.
const EXPM1_TAYLOR: [f64; 12] = [
    0.5,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// See [`BandKernel::depth_constants`]: `depth = depth_scale·L·max(0, density_lo +
/// density_step·((f̄ − range_lo)·inv_width))`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DepthConstants {
    pub density_lo: f64,
    pub density_step: f64,
    pub range_lo: f64,
    pub inv_width: f64,
    pub depth_scale: f64,
}

/// A band prepared for integrating many fragments at once (the grey-σ case, `σ > 0`): the
/// density as `ρ(f) = ρ_lo + (ρ_hi − ρ_lo)·(f − f_lo)·(1/(f_hi − f_lo))` and the optical-depth
/// factor `s·σ`, so that a batch of fragments costs a few multiply-adds and one branch-free
/// [`expm1_nonpositive`] each.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BandKernel {
    band: Band,
    inv_width: f64,
    density_step: f64,
    /// `s·σ`.
    depth_scale: f64,
    inv_sigma: f64,
    /// `σ` and `s` themselves, for [`integrate_band`]'s formulas.
    sigma: f64,
    density_scale: f64,
}

impl BandKernel {
    /// The kernel of `band`, or `None` when it needs the general path (per-channel or zero σ).
    pub fn new(band: &Band, density_scale: f64) -> Option<Self> {
        let sigma = match band.sigma {
            None => 1.0,
            Some(s) if s[0] == s[1] && s[1] == s[2] && s[0] > 0.0 => s[0],
            Some(_) => return None,
        };
        Some(Self {
            band: *band,
            inv_width: 1.0 / (band.range[1] - band.range[0]),
            density_step: band.density[1] - band.density[0],
            depth_scale: density_scale * sigma,
            inv_sigma: 1.0 / sigma,
            sigma,
            density_scale,
        })
    }

    /// Whether a piece with `f` running from `f_a` to `f_b` lies inside the band (so it is
    /// not split), exactly as [`integrate_segment`] decides.
    #[inline]
    pub fn contains(&self, f_a: f64, f_b: f64) -> bool {
        let (lo, hi) = if f_a <= f_b { (f_a, f_b) } else { (f_b, f_a) };
        lo >= self.band.range[0] && hi < self.band.range[1]
    }

    /// `T − 1 = expm1(−s·σ·L·ρ̄)` for each fragment (`0` for degenerate ones, as in
    /// [`integrate_band`]).
    pub fn expm1_depths(&self, length: &[f64], f_a: &[f64], f_b: &[f64], out: &mut [f64]) {
        self.depths(length, f_a, f_b, out);
        for o in out.iter_mut() {
            *o = expm1_nonpositive(-*o);
        }
    }

    /// The optical depth `s·σ·L·ρ̄` of each fragment (`0` for degenerate ones, as in
    /// [`integrate_band`]); a loop without branches or calls, so it vectorizes.
    pub fn depths(&self, length: &[f64], f_a: &[f64], f_b: &[f64], out: &mut [f64]) {
        let n = out.len();
        let (length, f_a, f_b) = (&length[..n], &f_a[..n], &f_b[..n]);
        for i in 0..n {
            out[i] = self.depth(length[i], f_a[i], f_b[i]);
        }
    }

    /// The optical depth `s·σ·L·ρ̄` of one piece in the band (`0` for a degenerate one).
    #[inline(always)]
    pub fn depth(&self, length: f64, f_a: f64, f_b: f64) -> f64 {
        let rho_mean = self.band.density[0]
            + self.density_step * ((0.5 * (f_a + f_b) - self.band.range[0]) * self.inv_width);
        let depth = self.depth_scale * length * rho_mean.max(0.0);
        // NaN (a degenerate piece) and non-positive depths give an empty piece.
        if depth > 0.0 {
            depth
        } else {
            0.0
        }
    }

    /// The constants of [`BandKernel::depth`], for lane-parallel copies of it.
    #[inline]
    pub fn depth_constants(&self) -> DepthConstants {
        DepthConstants {
            density_lo: self.band.density[0],
            density_step: self.density_step,
            range_lo: self.band.range[0],
            inv_width: self.inv_width,
            depth_scale: self.depth_scale,
        }
    }

    /// The band.
    #[inline]
    pub fn band(&self) -> &Band {
        &self.band
    }

    /// `s`, the transfer function's density scale.
    #[inline]
    pub fn density_scale(&self) -> f64 {
        self.density_scale
    }

    /// The band's grey `σ`.
    #[inline]
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// The band's value range `[lo, hi)`.
    #[inline]
    pub fn range(&self) -> (f64, f64) {
        (self.band.range[0], self.band.range[1])
    }

    /// `1/σ`.
    #[inline]
    pub fn inv_sigma(&self) -> f64 {
        self.inv_sigma
    }

    /// The band's colour.
    #[inline]
    pub fn color(&self) -> [f64; 3] {
        self.band.color
    }

    /// The piece's segment from its `T − 1`.
    #[inline]
    pub fn segment(&self, em1: f64, mode: ColorMode, f_a: f64, f_b: f64) -> Segment {
        let color = match mode {
            ColorMode::Constant => self.band.color,
            ColorMode::Mixture => self.band.color_at(0.5 * (f_a + f_b)),
        };
        let k = -em1 * self.inv_sigma;
        Segment {
            emitted: color.map(|c| c * k),
            transmittance: [1.0 + em1; 3],
        }
    }
}

/// Integrates a ray segment of world length `length` on which `f` runs linearly from `f_in`
/// (entry, nearer the eye) to `f_out`, splitting it where `f` crosses band boundaries and
/// combining the pieces front to back.
///
/// ```
/// use tetcloud_render::{integrate_segment, Band, ColorMode, TransferFunction};
/// let tf = TransferFunction::new(
///     vec![Band::new([0.0, 0.5], [1.0, 0.0, 0.0], [1.0, 1.0]),
///          Band::new([0.5, 1.0], [0.0, 0.0, 1.0], [1.0, 1.0])],
///     1.0, ColorMode::Constant,
/// ).unwrap();
/// let seg = integrate_segment(&tf, 2.0, 0.0, 1.0); // one unit in each band
/// let t1 = (-1.0f64).exp();
/// assert!((seg.emitted[0] - (1.0 - t1)).abs() < 1e-15);
/// assert!((seg.emitted[2] - t1 * (1.0 - t1)).abs() < 1e-15);
/// ```
#[must_use]
#[inline]
pub fn integrate_segment(tf: &TransferFunction, length: f64, f_in: f64, f_out: f64) -> Segment {
    // Fast path: the whole segment inside one band (no split), the common case.
    let (lo, hi) = if f_in <= f_out {
        (f_in, f_out)
    } else {
        (f_out, f_in)
    };
    if let Some(k) = tf.band_index(lo) {
        let band = &tf.bands()[k];
        if hi < band.range[1] {
            return integrate_band(band, tf.density_scale(), tf.mode(), length, f_in, f_out);
        }
    }
    let mut acc = Segment::EMPTY;
    for_each_piece(tf, length, f_in, f_out, |band, len, fa, fb| {
        let seg = integrate_band(
            &tf.bands()[band],
            tf.density_scale(),
            tf.mode(),
            len,
            fa,
            fb,
        );
        acc = acc.then(seg);
    });
    acc
}

/// [`integrate_segment`] with the frame's band kernels: a segment inside one grey band takes
/// the band's precomputed constants and the branch-free exponential; anything else (a split,
/// a per-channel σ) goes the general way.
#[inline]
pub(crate) fn integrate_segment_with(
    tf: &TransferFunction,
    kernels: &[Option<BandKernel>],
    length: f64,
    f_in: f64,
    f_out: f64,
) -> Segment {
    let (lo, hi) = if f_in <= f_out {
        (f_in, f_out)
    } else {
        (f_out, f_in)
    };
    if let Some(k) = tf.band_index(lo) {
        if let (true, Some(kern)) = (hi < tf.bands()[k].range[1], &kernels[k]) {
            let em1 = expm1_nonpositive(-kern.depth(length, f_in, f_out));
            return kern.segment(em1, tf.mode(), f_in, f_out);
        }
    }
    integrate_segment(tf, length, f_in, f_out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expm1_lanes_match_one_lane_at_a_time() {
        let mut x = -45.0f64;
        while x <= 0.0 {
            let xs = [x, x * 0.5, -x * x * 1e-9, -1e-300];
            let v = expm1_nonpositive_lanes(wide::f64x4::new(xs)).to_array();
            for (l, &xl) in xs.iter().enumerate() {
                assert_eq!(v[l].to_bits(), expm1_nonpositive(xl).to_bits(), "{xl}");
            }
            x += 0.013;
        }
        let v = expm1_nonpositive_lanes(wide::f64x4::new([f64::NAN, f64::NEG_INFINITY, -0.0, 0.0]));
        let want = [f64::NAN, f64::NEG_INFINITY, -0.0, 0.0].map(expm1_nonpositive);
        for (got, want) in v.to_array().iter().zip(want) {
            assert_eq!(got.to_bits(), want.to_bits());
        }
    }

    #[test]
    fn fast_expm1_matches_libm() {
        let mut worst = 0.0f64;
        let mut check = |x: f64| {
            let (a, b) = (expm1_nonpositive(x), x.exp_m1());
            let ulp = (b.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            worst = worst.max((a - b).abs() / ulp);
        };
        for k in 0..200_000 {
            check(-40.0 * f64::from(k) / 200_000.0);
        }
        for e in -300..2 {
            for m in [1.0, 1.7, 3.3, 7.9] {
                check(-m * 10f64.powi(e));
            }
        }
        for x in [
            0.0,
            -0.0,
            -f64::MIN_POSITIVE,
            -0.346_573_590_279_972_6,
            -std::f64::consts::LN_2,
        ] {
            check(x);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        assert_eq!(expm1_nonpositive(f64::NEG_INFINITY), -1.0);
        assert_eq!(expm1_nonpositive(-1e300), -1.0);
        assert_eq!(expm1_nonpositive(-0.0), 0.0);
    }

    /// Classical RK4 on the ODE `dτ/dt = s·σ·ρ(t)`, `dI/dt = C·s·ρ(t)·exp(−τ)`, where `ρ` is
    /// evaluated through the band's own density function at `f(t)`.
    fn rk4(band: &Band, s: f64, len: f64, fa: f64, fb: f64, sigma: f64, c: f64) -> (f64, f64) {
        let n = 20_000;
        let h = len / f64::from(n);
        let rho = |t: f64| band.density_at(fa + (fb - fa) * t / len);
        let deriv = |t: f64, tau: f64| (s * sigma * rho(t), c * s * rho(t) * (-tau).exp());
        let (mut tau, mut i) = (0.0f64, 0.0f64);
        for k in 0..n {
            let t = f64::from(k) * h;
            let k1 = deriv(t, tau);
            let k2 = deriv(t + h / 2.0, tau + h / 2.0 * k1.0);
            let k3 = deriv(t + h / 2.0, tau + h / 2.0 * k2.0);
            let k4 = deriv(t + h, tau + h * k3.0);
            tau += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            i += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        (i, (-tau).exp())
    }

    #[test]
    fn matches_quadrature_grey_and_coloured_sigma() {
        let mut band = Band::new([0.1, 0.9], [0.9, 0.5, 0.2], [0.3, 2.5]);
        for sigma in [
            None,
            Some([1.0, 0.5, 2.0]),
            Some([0.7; 3]),
            Some([0.0, 1.0, 3.0]),
        ] {
            band.sigma = sigma;
            for (len, fa, fb) in [
                (1.3, 0.15, 0.85),
                (0.2, 0.8, 0.3),
                (4.0, 0.5, 0.5),
                (1e-7, 0.2, 0.3),
            ] {
                let seg = integrate_band(&band, 1.7, ColorMode::Constant, len, fa, fb);
                for c in 0..3 {
                    let sg = sigma.map_or(1.0, |s| s[c]);
                    let (i, t) = rk4(&band, 1.7, len, fa, fb, sg, band.color[c]);
                    assert!(
                        (seg.emitted[c] - i).abs() < 1e-9,
                        "{sigma:?} {len} I {} vs {i}",
                        seg.emitted[c]
                    );
                    assert!((seg.transmittance[c] - t).abs() < 1e-9, "T");
                }
            }
        }
    }

    #[test]
    fn constant_slab_is_exact() {
        let band = Band::new([0.0, 1.0], [1.0; 3], [0.8, 0.8]);
        for d in [1e-12, 1e-3, 0.5, 3.0, 40.0] {
            let seg = integrate_band(&band, 2.5, ColorMode::Constant, d, 0.3, 0.6);
            let want = 1.0 - (-2.5f64 * 0.8 * d).exp();
            assert!(
                (seg.emitted[0] - want).abs() <= 1e-15 * want.max(1.0),
                "{d}"
            );
            assert!((1.0 - seg.transmittance[0] - want).abs() < 1e-15);
        }
    }

    #[test]
    fn limits_are_guarded() {
        let mut band = Band::new([0.0, 1.0], [1.0, 2.0, 3.0], [0.0, 0.0]);
        assert_eq!(
            integrate_band(&band, 1.0, ColorMode::Constant, 5.0, 0.1, 0.9),
            Segment::EMPTY
        );
        band.density = [1.0, 1.0];
        assert_eq!(
            integrate_band(&band, 1.0, ColorMode::Constant, 0.0, 0.1, 0.9),
            Segment::EMPTY
        );
        for sigma in [None, Some([1.0, 2.0, 0.5])] {
            band.sigma = sigma;
            let seg = integrate_band(&band, 1.0, ColorMode::Constant, f64::INFINITY, 0.1, 0.9);
            assert_eq!(seg.transmittance, [0.0; 3]);
            for c in 0..3 {
                let sg = sigma.map_or(1.0, |s| s[c]);
                assert!((seg.emitted[c] - band.color[c] / sg).abs() < 1e-15);
            }
            let seg = integrate_band(&band, 1.0, ColorMode::Constant, 1e300, 0.1, 0.9);
            assert!(seg.emitted.iter().all(|x| x.is_finite()));
        }
        // NaN length (a degenerate piece) is dropped, not propagated.
        assert_eq!(
            integrate_band(&band, 1.0, ColorMode::Constant, f64::NAN, 0.1, 0.9),
            Segment::EMPTY
        );
    }

    #[test]
    fn split_segment_matches_piecewise_quadrature() {
        // Three bands with density jumps and a gap; f from 1.2 down to -0.1 crosses all.
        let mut b2 = Band::new([0.7, 1.1], [0.1, 0.9, 0.4], [2.0, 0.5]);
        b2.sigma = Some([0.5, 1.0, 1.5]);
        let tf = TransferFunction::new(
            vec![
                Band::new([0.0, 0.3], [1.0, 0.2, 0.1], [0.0, 1.0]),
                Band::new([0.3, 0.6], [0.3, 0.3, 1.0], [3.0, 0.2]),
                b2,
            ],
            1.3,
            ColorMode::Constant,
        )
        .unwrap();
        let (len, f_in, f_out) = (2.5, 1.2, -0.1);
        let seg = integrate_segment(&tf, len, f_in, f_out);
        // Brute force: locate band changes along t by bisection on band_index, then RK4 on
        // each smooth stretch, composited front to back.
        let f = |t: f64| f_in + (f_out - f_in) * t / len;
        let mut cuts = vec![0.0];
        let n = 1000;
        for k in 0..n {
            let (mut a, mut b) = (
                len * f64::from(k) / f64::from(n),
                len * f64::from(k + 1) / f64::from(n),
            );
            if tf.band_index(f(a)) != tf.band_index(f(b)) {
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if tf.band_index(f(m)) == tf.band_index(f(a)) {
                        a = m
                    } else {
                        b = m
                    }
                }
                cuts.push(b);
            }
        }
        cuts.push(len);
        for c in 0..3 {
            let (mut i_acc, mut t_acc) = (0.0, 1.0);
            for w in cuts.windows(2) {
                let mid = f(0.5 * (w[0] + w[1]));
                if let Some(k) = tf.band_index(mid) {
                    let band = &tf.bands()[k];
                    let sg = band.sigma.map_or(1.0, |s| s[c]);
                    let (i, t) = rk4(band, 1.3, w[1] - w[0], f(w[0]), f(w[1]), sg, band.color[c]);
                    i_acc += t_acc * i;
                    t_acc *= t;
                }
            }
            assert!(
                (seg.emitted[c] - i_acc).abs() < 1e-9,
                "{c}: {} vs {i_acc}",
                seg.emitted[c]
            );
            assert!((seg.transmittance[c] - t_acc).abs() < 1e-9);
        }
    }
}
