//! The default transfer function: bands placed by the value distribution, in the mapped
//! coordinate of [`crate::mapping`].
//!
//! # Design
//!
//! * **Range from quantiles.** The ramp runs from the median of the mapped values `t`
//!   **weighted by volume** (each vertex by a quarter of the volume of the tetrahedra around
//!   it: a quantile of the field over the data's hull rather than over the samples) to the
//!   larger of the volume-weighted and the plain 99.5th percentile. Where samples cluster
//!   (dense casts, particle clusters, a DTFE density's peaks) the plain median would sit in a
//!   tiny share of the volume and the cloud would be a few specks; the plain upper quantile
//!   still reaches into the peaks, which hold many samples in little volume. The upper quantile
//!   keeps so that one extreme value cannot stretch the ramp until every cell is
//!   transparent (the failure of a min/max ramp on heavy-tailed data). Values above the 99.5th
//!   percentile get one more band at the ramp's top colour and density; values below the
//!   median are transparent, so the upper half of the distribution shows as a cloud inside
//!   the data's hull.
//! * **Bands evenly spaced in `t`** between those quantiles: colours and densities are linear
//!   in the mapped value, which the legend shows with evenly spaced ticks on its axis. (Bands
//!   at quantiles would equalise the histogram but make the colour scale non-uniform.)
//! * **Sequential or diverging.** Linear and log mappings get one ramp from deep red through
//!   orange to pale yellow, density rising from 0 at the median to 1. A symmetric-log mapping
//!   (signed data) gets two ramps, built the same way from each sign's magnitudes: warm for
//!   positive values, cool (deep blue to pale cyan) for negative ones, both transparent near 0.
//! * **Colour modes.** In [`ColorMode::Constant`] each band has the mean of its ends' colours
//!   and the ramp has [`CONSTANT_BANDS`] narrower bands; in [`ColorMode::Mixture`] colours
//!   blend across [`MIXTURE_BANDS`] bands. Density is continuous across band edges either way.
//! * **Density scale (exposure).** At least `8 / diagonal` per world unit (a ray along the
//!   whole diagonal at the densest value accumulates 8 optical depths), raised so that the
//!   field's volume-weighted mean density `ρ̄` gives a ray across the box (`diagonal/√3`)
//!   about [`MEAN_OPTICAL_DEPTH`] — for data whose bright part fills little of the volume
//!   (clustered particles) — but by at most [`MAX_EXPOSURE_BOOST`] times. For ordinary data
//!   `ρ̄ ≈ 0.2–0.3` and the two agree.
//!
//! Band edges are interpolated without overflow, so values anywhere in the `f64` range work.

use anyhow::bail;
use tetcloud_render::{Band, ColorMode, TransferError, TransferFunction};

/// Bands of one ramp in [`ColorMode::Mixture`].
pub const MIXTURE_BANDS: usize = 4;
/// Bands of one ramp in [`ColorMode::Constant`].
pub const CONSTANT_BANDS: usize = 8;

/// The lower quantile of the ramp.
pub const RAMP_LO_QUANTILE: f64 = 0.5;
/// The upper quantile of the ramp.
pub const RAMP_HI_QUANTILE: f64 = 0.995;

/// The optical depth the mean density gives a ray across the box.
pub const MEAN_OPTICAL_DEPTH: f64 = 1.2;
/// The exposure is raised by at most this factor over `8 / diagonal`.
pub const MAX_EXPOSURE_BOOST: f64 = 10.0;

/// Warm palette, linear RGB, from the ramp's bottom to its top.
const WARM: [[f64; 3]; 5] = [
    [0.25, 0.02, 0.10],
    [0.75, 0.12, 0.10],
    [1.0, 0.45, 0.08],
    [1.0, 0.78, 0.30],
    [1.0, 0.97, 0.80],
];

/// Cool palette for negative values of a diverging ramp.
const COOL: [[f64; 3]; 5] = [
    [0.02, 0.05, 0.25],
    [0.04, 0.20, 0.70],
    [0.10, 0.50, 1.0],
    [0.40, 0.80, 1.0],
    [0.85, 0.97, 1.0],
];

/// Quantile `q` of sorted data (nearest rank).
#[must_use]
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

/// Values sorted with their weights (non-negative; all 1 when `weights` is `None` or does
/// not match), and the cumulative weight at each.
struct Weighted {
    values: Vec<f64>,
    cumulative: Vec<f64>,
}

impl Weighted {
    fn new(t: impl Iterator<Item = (f64, f64)>) -> Self {
        let mut pairs: Vec<(f64, f64)> = t.collect();
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut acc = 0.0;
        let cumulative = pairs
            .iter()
            .map(|&(_, w)| {
                acc += if w.is_finite() && w > 0.0 { w } else { 0.0 };
                acc
            })
            .collect();
        Self {
            values: pairs.into_iter().map(|(v, _)| v).collect(),
            cumulative,
        }
    }

    /// The smallest value whose cumulative weight reaches `q` of the total (nearest rank
    /// without weights).
    fn quantile(&self, q: f64) -> f64 {
        let total = self.cumulative.last().copied().unwrap_or(0.0);
        if total.is_nan() || total <= 0.0 {
            return quantile(&self.values, q);
        }
        let k = self.cumulative.partition_point(|&c| c < q * total);
        self.values[k.min(self.values.len() - 1)]
    }
}

/// `a + (b − a)·t` without overflow for any finite `a`, `b` and `t` in `[0, 1]`.
fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a * (1.0 - t) + b * t
}

/// The palette's colour at `s` in `[0, 1]`.
fn palette_at(p: &[[f64; 3]; 5], s: f64) -> [f64; 3] {
    let x = s.clamp(0.0, 1.0) * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    std::array::from_fn(|c| lerp(p[k][c], p[k + 1][c], f))
}

/// One ramp: `n` bands from `lo` (density 0) to `hi` (density 1) plus a saturated band up to
/// `top` when `top > hi`; `palette` runs from `lo` to `hi`. With `flip` the ramp is mirrored
/// (`lo` is the high end of the range, density grows towards smaller values).
struct Ramp<'p> {
    lo: f64,
    hi: f64,
    top: f64,
    palette: &'p [[f64; 3]; 5],
}

impl Ramp<'_> {
    /// Bands in increasing order of `t` (before mirroring).
    fn bands(&self, n: usize, mode: ColorMode) -> Vec<Band> {
        let mut out: Vec<Band> = (0..n)
            .map(|k| {
                let (s0, s1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
                let (c0, c1) = (palette_at(self.palette, s0), palette_at(self.palette, s1));
                let (color, color_hi) = match mode {
                    ColorMode::Mixture => (c0, Some(c1)),
                    ColorMode::Constant => (std::array::from_fn(|c| 0.5 * (c0[c] + c1[c])), None),
                };
                let b = if k + 1 == n {
                    self.hi
                } else {
                    lerp(self.lo, self.hi, s1)
                };
                Band {
                    range: [lerp(self.lo, self.hi, s0), b],
                    color,
                    color_hi,
                    density: [s0, s1],
                    sigma: None,
                }
            })
            .collect();
        if self.top > self.hi {
            let c = self.palette[4];
            out.push(Band {
                range: [self.hi, self.top],
                color: c,
                color_hi: (mode == ColorMode::Mixture).then_some(c),
                density: [1.0, 1.0],
                sigma: None,
            });
        }
        out
    }
}

/// `[lo, hi, top]` of a ramp over sorted `t` (from [`RAMP_LO_QUANTILE`] to
/// [`RAMP_HI_QUANTILE`], up to just past the maximum), or an error when the maximum is the
/// largest finite number. Constant data get a narrow band around the value.
fn ramp_range(w: &Weighted) -> anyhow::Result<[f64; 3]> {
    let sorted = &w.values;
    let (min, max) = (sorted[0], sorted[sorted.len() - 1]);
    let mut lo = w.quantile(RAMP_LO_QUANTILE);
    let mut hi = quantile(sorted, RAMP_HI_QUANTILE).max(w.quantile(RAMP_HI_QUANTILE));
    if hi <= lo {
        hi = max;
    }
    if hi <= lo {
        // Constant (or nearly constant) data: one band around the value.
        let pad = max.abs().max(1.0) * 1e-6;
        lo = min - pad;
        hi = max + pad;
        if !lo.is_finite() {
            lo = min.next_down();
        }
        if !hi.is_finite() {
            hi = max;
        }
    }
    // The top band reaches just past the maximum (bands are half-open).
    let edge = |x: f64| match x + (x - lo) * 1e-9 {
        e if e.is_finite() && e > x => e,
        _ => x.next_up(),
    };
    let top = edge(max.max(hi));
    if !top.is_finite() {
        bail!(
            "the values reach {max:?}, the largest finite number: no band of the default transfer function can hold them; give [[cloud.band]] ranges or rescale the values"
        );
    }
    if hi >= max {
        hi = top;
    }
    Ok([lo, hi, top])
}

/// The default transfer function (module doc) for the mapped values `t` with their volume
/// `weights` (`None`: equal weights): `diverging` for a symmetric-log mapping; `scale`
/// overrides the density scale, `diagonal` is the world box's.
///
/// # Errors
/// When there are no values, or they reach the largest finite number (no finite band can
/// hold the maximum).
pub fn default_transfer(
    t: &[f64],
    weights: Option<&[f64]>,
    diverging: bool,
    diagonal: f64,
    scale: Option<f64>,
    mode: ColorMode,
) -> anyhow::Result<TransferFunction> {
    let n = match mode {
        ColorMode::Mixture => MIXTURE_BANDS,
        ColorMode::Constant => CONSTANT_BANDS,
    };
    default_transfer_with_bands(t, weights, diverging, diagonal, scale, mode, n)
}

/// [`default_transfer`] with `n` bands per ramp (at least 1) instead of the mode's default
/// (for measurements).
///
/// # Errors
/// As [`default_transfer`].
pub fn default_transfer_with_bands(
    t: &[f64],
    weights: Option<&[f64]>,
    diverging: bool,
    diagonal: f64,
    scale: Option<f64>,
    mode: ColorMode,
    n: usize,
) -> anyhow::Result<TransferFunction> {
    if t.is_empty() {
        bail!("no values to build a transfer function from");
    }
    let n = n.max(1);
    let weights = weights.filter(|w| w.len() == t.len());
    let weight = |k: usize| weights.map_or(1.0, |w| w[k]);
    let pairs = || t.iter().enumerate().map(|(k, &v)| (v, weight(k)));
    let mut bands = Vec::new();
    let negatives = Weighted::new(pairs().filter(|p| p.0 < 0.0).map(|(v, w)| (-v, w)));
    let positives = Weighted::new(pairs().filter(|p| p.0 > 0.0));
    if diverging && !negatives.values.is_empty() && !positives.values.is_empty() {
        // Negative side: the ramp over |t|, mirrored to increasing t.
        let [lo, hi, top] = ramp_range(&negatives)?;
        let ramp = Ramp {
            lo,
            hi,
            top,
            palette: &COOL,
        };
        let mut neg: Vec<Band> = ramp
            .bands(n, mode)
            .into_iter()
            .map(|b| Band {
                range: [-b.range[1], -b.range[0]],
                color: b.color_hi.unwrap_or(b.color),
                color_hi: b.color_hi.map(|_| b.color),
                density: [b.density[1], b.density[0]],
                sigma: None,
            })
            .collect();
        neg.reverse();
        bands.extend(neg);
        let [lo, hi, top] = ramp_range(&positives)?;
        bands.extend(
            Ramp {
                lo,
                hi,
                top,
                palette: &WARM,
            }
            .bands(n, mode),
        );
    } else {
        let [lo, hi, top] = ramp_range(&Weighted::new(pairs()))?;
        bands = Ramp {
            lo,
            hi,
            top,
            palette: &WARM,
        }
        .bands(n, mode);
    }
    let scale = scale.unwrap_or_else(|| exposure(&bands, t, weights, diagonal.max(1e-12)));
    TransferFunction::new(bands, scale, mode).map_err(|e| anyhow::anyhow!(band_message(&e)))
}

/// The density scale of the module doc.
fn exposure(bands: &[Band], t: &[f64], weights: Option<&[f64]>, diagonal: f64) -> f64 {
    let base = 8.0 / diagonal;
    let density = |v: f64| {
        bands
            .iter()
            .find(|b| b.range[0] <= v && v < b.range[1])
            .map_or(0.0, |b| {
                let s = (v - b.range[0]) / (b.range[1] - b.range[0]);
                b.density[0] + (b.density[1] - b.density[0]) * s
            })
    };
    let (mut sum, mut total) = (0.0, 0.0);
    for (k, &v) in t.iter().enumerate() {
        let w = weights.map_or(1.0, |w| w[k]);
        if w.is_finite() && w > 0.0 {
            sum += w * density(v);
            total += w;
        }
    }
    let mean = if total > 0.0 { sum / total } else { 0.0 };
    if mean <= 0.0 || !mean.is_finite() {
        return base;
    }
    let wanted = MEAN_OPTICAL_DEPTH / (mean * diagonal / 3f64.sqrt());
    wanted.clamp(base, base * MAX_EXPOSURE_BOOST)
}

/// A transfer-function error in the scene file's terms. The scene's own checks catch every
/// per-band problem first; what is left is the order of bands.
#[must_use]
pub fn band_message(e: &TransferError) -> String {
    match e {
        TransferError::Overlap { band, lo, prev, prev_hi } => format!(
            "cloud.band[{band}].range: expected bands sorted and not overlapping, but it starts at {lo:?}, before cloud.band[{prev}] ends at {prev_hi:?}"
        ),
        TransferError::EmptyRange { band, lo, hi } => {
            format!("cloud.band[{band}].range: expected [lo, hi] with lo < hi, found [{lo:?}, {hi:?}]")
        }
        other => format!("cloud: {other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_extreme_value_does_not_stretch_the_ramp() {
        let mut t: Vec<f64> = (0..1000).map(|i| f64::from(i) / 100.0).collect();
        t.push(1e6);
        let tf = default_transfer(&t, None, false, 1.0, None, ColorMode::Constant).unwrap();
        let b = tf.bands();
        assert_eq!(b.len(), CONSTANT_BANDS + 1);
        assert!((b[0].range[0] - 5.0).abs() < 0.02, "{:?}", b[0]);
        assert!(b[CONSTANT_BANDS - 1].range[1] < 10.0);
        // The saturated top band holds the outlier.
        assert!(tf.band_index(1e6).is_some());
        assert_eq!(b[CONSTANT_BANDS].density, [1.0, 1.0]);
        // Densities are continuous across the ramp.
        for w in b.windows(2) {
            assert_eq!(w[0].range[1], w[1].range[0]);
            assert_eq!(w[0].density[1], w[1].density[0]);
        }
    }

    #[test]
    fn quantiles_are_weighted_by_volume() {
        // 90 samples crowd at 0..0.9 in a tiny volume, 10 spread over the rest at 1..10.
        let t: Vec<f64> = (0..90)
            .map(|i| f64::from(i) / 100.0)
            .chain((1..=10).map(f64::from))
            .collect();
        let w: Vec<f64> = (0..100).map(|i| if i < 90 { 0.001 } else { 1.0 }).collect();
        let plain = default_transfer(&t, None, false, 1.0, None, ColorMode::Mixture).unwrap();
        let weighted =
            default_transfer(&t, Some(&w), false, 1.0, None, ColorMode::Mixture).unwrap();
        assert!(plain.bands()[0].range[0] < 1.0);
        assert_eq!(weighted.bands()[0].range[0], 5.0);
    }

    #[test]
    fn signed_values_get_two_ramps_transparent_near_zero() {
        let t: Vec<f64> = (-500..=500).map(|i| f64::from(i) / 100.0).collect();
        let tf = default_transfer(&t, None, true, 1.0, None, ColorMode::Mixture).unwrap();
        assert!(tf.band_index(0.0).is_none());
        let (neg, pos) = (tf.band_index(-4.5).unwrap(), tf.band_index(4.5).unwrap());
        let (bn, bp) = (&tf.bands()[neg], &tf.bands()[pos]);
        assert!(
            bn.color[2] > bn.color[0],
            "negative values are cool: {bn:?}"
        );
        assert!(
            bp.color[0] > bp.color[2],
            "positive values are warm: {bp:?}"
        );
        // Mirror images in density.
        assert_eq!(tf.bands().len(), 2 * MIXTURE_BANDS + 2);
        assert!(bn.density[0] > bn.density[1] && bp.density[1] > bp.density[0]);
    }
}
