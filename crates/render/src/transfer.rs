//! The transfer function: bands of the scalar `f` mapped to colour, density and extinction
//! (DESIGN.md "Cloud optics", paper §2–§3).
//!
//! A band covers `[f_lo, f_hi)` with a linear-RGB colour `C`, a density that runs linearly
//! from `ρ_lo` at `f_lo` to `ρ_hi` at `f_hi`, and an optional per-channel extinction `σ`
//! (default grey 1). Outside every band `ρ = 0`. Bands are sorted and may touch but not
//! overlap, so a value belongs to at most one band. The global `density_scale s` is per world
//! unit.
//!
//! With [`ColorMode::Mixture`] (the paper's mixture option, §3) a band's colour also runs
//! linearly from `color` to `color_hi`, and a ray piece uses the average colour along it;
//! [`ColorMode::Constant`] keeps `C` constant per band, which makes the integral exact.

use thiserror::Error;

/// One band of the transfer function.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// `[f_lo, f_hi)`.
    pub range: [f64; 2],
    /// Linear-RGB emitted colour `C` (at `f_lo` in mixture mode).
    pub color: [f64; 3],
    /// Colour at `f_hi` in [`ColorMode::Mixture`]; `None` means `color`.
    pub color_hi: Option<[f64; 3]>,
    /// `[ρ_lo, ρ_hi]`: density at `f_lo` and at `f_hi`.
    pub density: [f64; 2],
    /// Per-channel extinction `σ`; `None` means grey 1.
    pub sigma: Option<[f64; 3]>,
}

impl Band {
    /// A grey-σ band with constant colour.
    #[must_use]
    pub fn new(range: [f64; 2], color: [f64; 3], density: [f64; 2]) -> Self {
        Self {
            range,
            color,
            color_hi: None,
            density,
            sigma: None,
        }
    }

    /// Density `ρ(f)`, linear across the band (not clamped: callers pass `f` in the band).
    #[must_use]
    #[inline]
    pub fn density_at(&self, f: f64) -> f64 {
        let [lo, hi] = self.range;
        let x = (f - lo) / (hi - lo);
        self.density[0] + (self.density[1] - self.density[0]) * x
    }

    /// Colour at `f` in mixture mode (linear from `color` to `color_hi`).
    #[must_use]
    #[inline]
    pub fn color_at(&self, f: f64) -> [f64; 3] {
        match self.color_hi {
            None => self.color,
            Some(hi) => {
                let [a, b] = self.range;
                let x = ((f - a) / (b - a)).clamp(0.0, 1.0);
                std::array::from_fn(|c| self.color[c] + (hi[c] - self.color[c]) * x)
            }
        }
    }
}

/// How colour varies inside a band.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColorMode {
    /// `C` constant per band: the analytic integral is exact.
    #[default]
    Constant,
    /// `C` linear across the band (`color` → `color_hi`); pieces use their average colour.
    Mixture,
}

/// A transfer function that cannot be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TransferError {
    /// A band's numbers are NaN or infinite.
    #[error("band {band}: {what} is not finite")]
    NotFinite {
        /// Band index.
        band: usize,
        /// Which field.
        what: &'static str,
    },
    /// `f_lo >= f_hi`.
    #[error("band {band}: range [{lo}, {hi}) is empty (need lo < hi)")]
    EmptyRange {
        /// Band index.
        band: usize,
        /// `f_lo`.
        lo: f64,
        /// `f_hi`.
        hi: f64,
    },
    /// Bands overlap or are not sorted by range.
    #[error("band {band} starts at {lo}, before band {prev} ends at {prev_hi}: bands must be sorted and must not overlap")]
    Overlap {
        /// Band index.
        band: usize,
        /// Its `f_lo`.
        lo: f64,
        /// The previous band.
        prev: usize,
        /// The previous band's `f_hi`.
        prev_hi: f64,
    },
    /// Negative density, colour or σ, or a negative density scale.
    #[error("{what} is negative")]
    Negative {
        /// Which value.
        what: String,
    },
}

/// Bands, the global density scale and the colour mode; validated on construction.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    bands: Vec<Band>,
    density_scale: f64,
    mode: ColorMode,
    /// Sorted, deduplicated band boundaries.
    breaks: Vec<f64>,
}

impl TransferFunction {
    /// Validates and builds a transfer function.
    ///
    /// ```
    /// use tetcloud_render::{Band, ColorMode, TransferFunction};
    /// let tf = TransferFunction::new(
    ///     vec![Band::new([0.2, 0.6], [1.0, 0.5, 0.2], [0.0, 1.0])], 4.0, ColorMode::Constant,
    /// ).unwrap();
    /// assert_eq!(tf.band_index(0.3), Some(0));
    /// assert_eq!(tf.band_index(0.6), None); // half-open
    /// ```
    pub fn new(
        bands: Vec<Band>,
        density_scale: f64,
        mode: ColorMode,
    ) -> Result<Self, TransferError> {
        if !density_scale.is_finite() {
            return Err(TransferError::NotFinite {
                band: 0,
                what: "density_scale",
            });
        }
        if density_scale < 0.0 {
            return Err(TransferError::Negative {
                what: "density_scale".into(),
            });
        }
        for (k, b) in bands.iter().enumerate() {
            let fields: [(&'static str, &[f64]); 5] = [
                ("range", &b.range),
                ("color", &b.color),
                ("color_hi", b.color_hi.as_ref().map_or(&[], |c| c)),
                ("density", &b.density),
                ("sigma", b.sigma.as_ref().map_or(&[], |c| c)),
            ];
            for (what, xs) in fields {
                if xs.iter().any(|x| !x.is_finite()) {
                    return Err(TransferError::NotFinite { band: k, what });
                }
                if what != "range" && xs.iter().any(|&x| x < 0.0) {
                    return Err(TransferError::Negative {
                        what: format!("band {k}: {what}"),
                    });
                }
            }
            if b.range[0] >= b.range[1] {
                return Err(TransferError::EmptyRange {
                    band: k,
                    lo: b.range[0],
                    hi: b.range[1],
                });
            }
            if k > 0 && b.range[0] < bands[k - 1].range[1] {
                return Err(TransferError::Overlap {
                    band: k,
                    lo: b.range[0],
                    prev: k - 1,
                    prev_hi: bands[k - 1].range[1],
                });
            }
        }
        let mut breaks: Vec<f64> = bands.iter().flat_map(|b| b.range).collect();
        breaks.dedup();
        Ok(Self {
            bands,
            density_scale,
            mode,
            breaks,
        })
    }

    /// The bands, sorted by range.
    #[must_use]
    pub fn bands(&self) -> &[Band] {
        &self.bands
    }

    /// Global density scale `s`, per world unit.
    #[must_use]
    pub fn density_scale(&self) -> f64 {
        self.density_scale
    }

    /// The colour mode.
    #[must_use]
    pub fn mode(&self) -> ColorMode {
        self.mode
    }

    /// All band boundaries, sorted and deduplicated: where cells are split (paper §5).
    #[must_use]
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// The band containing `f` (`f_lo ≤ f < f_hi`), if any.
    #[must_use]
    #[inline]
    pub fn band_index(&self, f: f64) -> Option<usize> {
        // Bands are sorted: the candidate is the last band with f_lo <= f.
        let k = self.bands.partition_point(|b| b.range[0] <= f);
        let k = k.checked_sub(1)?;
        (f < self.bands[k].range[1]).then_some(k)
    }

    /// Whether `ρ = 0` everywhere on `[lo, hi]` (so a cell with that value range is invisible).
    #[must_use]
    pub fn is_transparent_on(&self, lo: f64, hi: f64) -> bool {
        if self.density_scale == 0.0 {
            return true;
        }
        !self.bands.iter().any(|b| {
            b.range[0] <= hi && lo < b.range[1] && (b.density[0] > 0.0 || b.density[1] > 0.0)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        let b = |lo, hi| Band::new([lo, hi], [1.0; 3], [1.0, 1.0]);
        assert!(
            TransferFunction::new(vec![b(0.0, 1.0), b(1.0, 2.0)], 1.0, ColorMode::Constant).is_ok()
        );
        assert!(matches!(
            TransferFunction::new(vec![b(0.0, 1.0), b(0.5, 2.0)], 1.0, ColorMode::Constant),
            Err(TransferError::Overlap { band: 1, .. })
        ));
        assert!(matches!(
            TransferFunction::new(vec![b(1.0, 1.0)], 1.0, ColorMode::Constant),
            Err(TransferError::EmptyRange { .. })
        ));
        assert!(TransferFunction::new(vec![b(0.0, f64::NAN)], 1.0, ColorMode::Constant).is_err());
        let mut neg = b(0.0, 1.0);
        neg.density = [-1.0, 0.0];
        assert!(TransferFunction::new(vec![neg], 1.0, ColorMode::Constant).is_err());
    }

    #[test]
    fn band_lookup_and_transparency() {
        let mut zero = Band::new([1.0, 2.0], [1.0; 3], [0.0, 0.0]);
        zero.sigma = Some([1.0, 2.0, 3.0]);
        let tf = TransferFunction::new(
            vec![
                Band::new([0.0, 1.0], [1.0; 3], [0.0, 1.0]),
                zero,
                Band::new([3.0, 4.0], [1.0; 3], [1.0, 1.0]),
            ],
            1.0,
            ColorMode::Constant,
        )
        .unwrap();
        assert_eq!(tf.breaks(), &[0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(tf.band_index(-0.1), None);
        assert_eq!(tf.band_index(0.0), Some(0));
        assert_eq!(tf.band_index(1.0), Some(1));
        assert_eq!(tf.band_index(2.5), None);
        assert_eq!(tf.band_index(3.99), Some(2));
        assert_eq!(tf.band_index(4.0), None);
        assert!(tf.is_transparent_on(1.2, 2.9));
        assert!(!tf.is_transparent_on(1.2, 3.0));
        assert!(!tf.is_transparent_on(0.5, 0.6));
        assert!(tf.is_transparent_on(4.0, 9.0));
    }
}
