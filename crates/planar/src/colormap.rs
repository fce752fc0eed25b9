//! Values to colours: a list of bands `[lo, hi)`, each with a linear-RGB colour at each end,
//! linear in between (in linear light, as the legend of `tetcloud-annotate` draws its bands, so
//! the map and its legend agree).
//!
//! A 3D scene's transfer function gives the bands (its band colours, as the cloud shows them);
//! without one, [`ColorMap::viridis`] spreads the viridis map (van der Walt & Smith, matplotlib's
//! default: perceptually uniform, readable in grey and by colour-blind readers) over the data
//! range. Values outside every band have no colour: the map shows the background there.

/// One band: values `[lo, hi)` coloured from `color_lo` to `color_hi` (linear RGB, `0..1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorBand {
    /// Lower value.
    pub lo: f64,
    /// Upper value.
    pub hi: f64,
    /// Linear-RGB colour at `lo`.
    pub color_lo: [f64; 3],
    /// Linear-RGB colour at `hi`.
    pub color_hi: [f64; 3],
}

impl ColorBand {
    /// The colour at `v` (clamped to the band).
    #[must_use]
    pub fn at(&self, v: f64) -> [f64; 3] {
        let t = ((v - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        let t = if t.is_nan() { 0.0 } else { t };
        std::array::from_fn(|k| self.color_lo[k] + (self.color_hi[k] - self.color_lo[k]) * t)
    }
}

/// Sorted, non-empty bands.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorMap {
    bands: Vec<ColorBand>,
}

/// viridis at fractions `0, 1/8, …, 1` (sRGB code values).
const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x28, 0x78],
    [0x3e, 0x49, 0x89],
    [0x31, 0x68, 0x8e],
    [0x26, 0x82, 0x8e],
    [0x1f, 0x9e, 0x89],
    [0x35, 0xb7, 0x79],
    [0x6e, 0xce, 0x58],
    [0xfd, 0xe7, 0x25],
];

/// sRGB code value to linear light.
#[must_use]
pub fn srgb_to_linear(c: u8) -> f64 {
    let x = f64::from(c) / 255.0;
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

impl ColorMap {
    /// The bands with finite, increasing ends, sorted by `lo` (others are dropped).
    #[must_use]
    pub fn new(mut bands: Vec<ColorBand>) -> Self {
        bands.retain(|b| b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi);
        bands.sort_by(|a, b| a.lo.total_cmp(&b.lo));
        Self { bands }
    }

    /// viridis over `[lo, hi]` in 8 linear pieces (a constant field, `lo == hi`, gets a unit
    /// range around its value).
    ///
    /// ```
    /// use tetcloud_planar::ColorMap;
    /// let map = ColorMap::viridis(10.0, 20.0);
    /// assert_eq!(map.bands().len(), 8);
    /// assert!(map.color(20.0).is_some()); // the top of the range is coloured
    /// assert_eq!(map.color(20.5), None);
    /// ```
    #[must_use]
    pub fn viridis(lo: f64, hi: f64) -> Self {
        let (lo, hi) = if lo < hi {
            (lo, hi)
        } else {
            (lo - 0.5, lo + 0.5)
        };
        let lin = |c: [u8; 3]| c.map(srgb_to_linear);
        let n = VIRIDIS.len() - 1;
        let at = |k: usize| {
            if k == n {
                hi
            } else {
                lo + (hi - lo) * k as f64 / n as f64
            }
        };
        Self::new(
            (0..n)
                .map(|k| ColorBand {
                    lo: at(k),
                    hi: at(k + 1),
                    color_lo: lin(VIRIDIS[k]),
                    color_hi: lin(VIRIDIS[k + 1]),
                })
                .collect(),
        )
    }

    /// The bands, sorted.
    #[must_use]
    pub fn bands(&self) -> &[ColorBand] {
        &self.bands
    }

    /// The colour of `f`: its band's (`lo ≤ f < hi`), or, at a band's upper end that no band
    /// starts from, that band's `color_hi` (so the top of the data range is coloured).
    #[must_use]
    pub fn color(&self, f: f64) -> Option<[f64; 3]> {
        let k = self.bands.partition_point(|b| b.lo <= f);
        if let Some(b) = k.checked_sub(1).map(|k| &self.bands[k]) {
            if f < b.hi {
                return Some(b.at(f));
            }
            if f == b.hi {
                return Some(b.color_hi);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_are_half_open_except_at_an_upper_end() {
        let red = [1.0, 0.0, 0.0];
        let blue = [0.0, 0.0, 1.0];
        let map = ColorMap::new(vec![
            ColorBand {
                lo: 2.0,
                hi: 3.0,
                color_lo: blue,
                color_hi: blue,
            },
            ColorBand {
                lo: 0.0,
                hi: 2.0,
                color_lo: red,
                color_hi: blue,
            },
            ColorBand {
                lo: 5.0,
                hi: f64::NAN,
                color_lo: red,
                color_hi: red,
            },
        ]);
        assert_eq!(map.bands().len(), 2);
        assert_eq!(map.color(-0.1), None);
        assert_eq!(map.color(0.0), Some(red));
        assert_eq!(map.color(1.0), Some([0.5, 0.0, 0.5]));
        assert_eq!(map.color(2.0), Some(blue));
        assert_eq!(map.color(3.0), Some(blue));
        assert_eq!(map.color(3.5), None);
        assert_eq!(map.color(f64::NAN), None);
    }

    #[test]
    fn viridis_runs_dark_to_bright() {
        let map = ColorMap::viridis(0.0, 1.0);
        let luminance = |c: [f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut last = -1.0;
        for k in 0..=100 {
            let l = luminance(map.color(f64::from(k) / 100.0).unwrap());
            assert!(l > last, "viridis brightens monotonically");
            last = l;
        }
        assert_eq!(ColorMap::viridis(3.0, 3.0).bands()[0].lo, 2.5);
    }
}
