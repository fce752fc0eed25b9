//! How values are mapped before they reach the renderer: linearly, on a log scale, or on a
//! symmetric log scale; and the automatic choice between them.
//!
//! # Design
//!
//! The renderer's field is linear inside each tetrahedron and its transfer function is a list
//! of bands in the field's own units (DESIGN.md, "Cloud optics"). A log mapping is therefore
//! applied to the **vertex values**: the renderer sees `t = log10(v)` (or the symmetric log)
//! and its bands and contours are given in `t`. This interpolates `log v` linearly inside a
//! cell — geometric interpolation between the vertices — which is what a log scale means for a
//! field that spans decades (the linear interpolant of `1` and `1e9` is `5e8` at the midpoint,
//! which would paint every cell touching a peak as if it were the peak). The legend is built in
//! data units on the matching log axis (`tetcloud_annotate::Scale::Log` / `SymLog`), whose
//! coordinate is the same `t` up to a constant factor, so its colours are the renderer's.
//!
//! The alternative — bands placed at log-spaced data values with the field kept linear — was
//! rejected: inside a band the density would still be linear in `v`, so a band spanning a
//! decade would put nine tenths of its ramp in its top tenth of `log v`.
//!
//! # The automatic choice ([`choose`])
//!
//! The *span* of the data is `log10(max|v| / q05)`, where `q05` is the 5th percentile of the
//! non-zero magnitudes `|v|` (a low quantile rather than the minimum, so that a few tiny
//! values do not make ordinary data look logarithmic):
//!
//! * span ≤ [`DECADES_FOR_LOG`] (3 decades), or an upper half spanning at most
//!   [`UPPER_DECADES_FOR_LOG`] (2 decades, `max|v| ≤ 100·median|v|`): **linear**. The second
//!   test keeps fields with a long *lower* tail linear — a Gaussian bump such as the torus test
//!   field spans 7 decades down to its far corners, but its bright half is linear in look;
//!   a log scale is for a heavy *upper* tail (densities with a median in the tens and peaks
//!   at 1e9), where a linear ramp leaves everything but the peaks transparent;
//! * otherwise, no negative values: **log**, `t = log10(max(v, floor))` with `floor` one
//!   decade below the smallest positive value, so zeros sit below every band (transparent);
//! * otherwise (signed and heavy-tailed): **symmetric log**,
//!   `t = sign(v)·log10(1 + |v|/c)` with `c = q05`: linear within `±c`, logarithmic beyond.

use anyhow::bail;
use clap::ValueEnum;
use serde::Deserialize;

/// Above this many decades of spread the automatic choice leaves the linear mapping…
pub const DECADES_FOR_LOG: f64 = 3.0;
/// … when the upper half (median to maximum magnitude) also spans more than this.
pub const UPPER_DECADES_FOR_LOG: f64 = 2.0;

/// The mapping asked for on the command line (`--scale-values`) or in a scene file
/// (`[cloud] map`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapName {
    /// Values as they are.
    Linear,
    /// `log10(v)`: for positive values spanning decades.
    Log,
    /// `sign(v)·log10(1 + |v|/c)`: for signed values spanning decades.
    Symlog,
}

impl MapName {
    /// The name as written on the command line and in scene files.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            MapName::Linear => "linear",
            MapName::Log => "log",
            MapName::Symlog => "symlog",
        }
    }
}

/// A monotone map from data values `v` to the renderer's field `t`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum ValueMap {
    /// `t = v`.
    #[default]
    Linear,
    /// `t = log10(max(v, floor))`.
    Log {
        /// Values at or below it (zeros, negatives) map to `log10(floor)`.
        floor: f64,
    },
    /// `t = sign(v)·log10(1 + |v|/linthresh)`.
    SymLog {
        /// Where the linear part near zero ends (`> 0`).
        linthresh: f64,
    },
}

impl ValueMap {
    /// `t` of a data value.
    #[must_use]
    pub fn forward(&self, v: f64) -> f64 {
        match *self {
            ValueMap::Linear => v,
            ValueMap::Log { floor } => v.max(floor).log10(),
            ValueMap::SymLog { linthresh } => v.signum() * (v.abs() / linthresh).ln_1p() / LN_10,
        }
    }

    /// The data value of `t` (the inverse of [`forward`](Self::forward) above the floor).
    #[must_use]
    pub fn inverse(&self, t: f64) -> f64 {
        match *self {
            ValueMap::Linear => t,
            ValueMap::Log { .. } => 10f64.powf(t),
            ValueMap::SymLog { linthresh } => t.signum() * linthresh * (t.abs() * LN_10).exp_m1(),
        }
    }

    /// The legend axis that shows data units with this mapping's spacing.
    #[must_use]
    pub fn legend_scale(&self) -> tetcloud_annotate::Scale {
        match *self {
            ValueMap::Linear => tetcloud_annotate::Scale::Linear,
            ValueMap::Log { .. } => tetcloud_annotate::Scale::Log,
            ValueMap::SymLog { linthresh } => tetcloud_annotate::Scale::SymLog { linthresh },
        }
    }

    /// Its name.
    #[must_use]
    pub fn name(&self) -> MapName {
        match self {
            ValueMap::Linear => MapName::Linear,
            ValueMap::Log { .. } => MapName::Log,
            ValueMap::SymLog { .. } => MapName::Symlog,
        }
    }

    /// `t` for every value.
    #[must_use]
    pub fn apply(&self, values: &[f64]) -> Vec<f64> {
        values.iter().map(|&v| self.forward(v)).collect()
    }
}

const LN_10: f64 = std::f64::consts::LN_10;

/// The mapping chosen for a data set, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    /// The mapping.
    pub map: ValueMap,
    /// One line for the user: which mapping, why, and how to override it.
    pub reason: String,
}

/// How the values spread: what [`choose`] decides on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
    /// The smallest positive value, if any.
    pub min_positive: Option<f64>,
    /// The 5th percentile of the non-zero magnitudes, if any value is non-zero.
    pub q05_magnitude: Option<f64>,
    /// `log10(max|v| / q05_magnitude)`; 0 when every value is zero.
    pub decades: f64,
    /// `log10(max|v| / median of the non-zero |v|)`; 0 when every value is zero.
    pub upper_decades: f64,
}

impl Spread {
    /// The spread of `values` (finite, at least one).
    #[must_use]
    pub fn of(values: &[f64]) -> Self {
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut min_positive: Option<f64> = None;
        let mut magnitudes: Vec<f64> = Vec::with_capacity(values.len());
        for &v in values {
            min = min.min(v);
            max = max.max(v);
            if v > 0.0 {
                min_positive = Some(min_positive.map_or(v, |m| m.min(v)));
            }
            if v != 0.0 {
                magnitudes.push(v.abs());
            }
        }
        let (q05, median) = if magnitudes.is_empty() {
            (None, None)
        } else {
            magnitudes.sort_unstable_by(f64::total_cmp);
            let n = magnitudes.len() - 1;
            (Some(magnitudes[n / 20]), Some(magnitudes[n / 2]))
        };
        let top = min.abs().max(max.abs());
        let decades = q05.map_or(0.0, |q| (top / q).log10().max(0.0));
        let upper_decades = median.map_or(0.0, |q| (top / q).log10().max(0.0));
        Self {
            min,
            max,
            min_positive,
            q05_magnitude: q05,
            decades,
            upper_decades,
        }
    }
}

/// The value mapping for a scene: `requested` (the command line's `--scale-values`), else
/// the scene's `[cloud] map`, else chosen from the data ([`choose`]). The command line and
/// the Python package both take it, so they map alike.
///
/// # Errors
/// As [`choose`].
pub fn choose_for_scene(
    values: &[f64],
    requested: Option<MapName>,
    scene: &crate::scene::SceneFile,
) -> anyhow::Result<Choice> {
    let (requested, source) = match (requested, scene.map_name()) {
        (Some(m), _) => (Some(m), "--scale-values"),
        (None, Some(m)) => (Some(m), "[cloud] map of the scene file"),
        (None, None) => (None, ""),
    };
    choose(values, requested, source)
}

/// The mapping for `values` (finite, at least one): `requested` if given (named in the
/// reason as coming from `source`), otherwise the automatic choice of the module doc.
///
/// # Errors
/// A log mapping asked for on values with nothing positive.
pub fn choose(values: &[f64], requested: Option<MapName>, source: &str) -> anyhow::Result<Choice> {
    if values.is_empty() {
        return Ok(Choice {
            map: ValueMap::Linear,
            reason: "value mapping: linear (no values)".into(),
        });
    }
    let s = Spread::of(values);
    let span = format!(
        "{:.1} decades from the 5th percentile of |value| {} to {}",
        s.decades,
        short(s.q05_magnitude.unwrap_or(0.0)),
        short(s.min.abs().max(s.max.abs()))
    );
    let log_map = |s: &Spread| -> anyhow::Result<ValueMap> {
        match s.min_positive {
            Some(p) => Ok(ValueMap::Log { floor: p / 10.0 }),
            None => bail!(
                "a log value mapping needs positive values, but the largest value is {}; use --scale-values symlog or linear",
                s.max
            ),
        }
    };
    let symlog_map = |s: &Spread| ValueMap::SymLog {
        linthresh: s.q05_magnitude.unwrap_or(1.0),
    };
    if let Some(name) = requested {
        let map = match name {
            MapName::Linear => ValueMap::Linear,
            MapName::Log => log_map(&s)?,
            MapName::Symlog => symlog_map(&s),
        };
        return Ok(Choice {
            map,
            reason: format!(
                "value mapping: {} ({source}; the values span {span})",
                name.as_str()
            ),
        });
    }
    let (map, why) = if s.decades <= DECADES_FOR_LOG {
        (
            ValueMap::Linear,
            format!("the values span {span}, at most {DECADES_FOR_LOG}"),
        )
    } else if s.upper_decades <= UPPER_DECADES_FOR_LOG {
        (
            ValueMap::Linear,
            format!(
                "the values span {span}, but their upper half only {:.1} (no heavy upper tail)",
                s.upper_decades
            ),
        )
    } else if s.min >= 0.0 {
        (
            log_map(&s)?,
            format!(
                "the values are non-negative and span {span}, more than {DECADES_FOR_LOG}, {:.1} of them above the median",
                s.upper_decades
            ),
        )
    } else {
        (
            symlog_map(&s),
            format!(
                "the values are signed and span {span}, more than {DECADES_FOR_LOG}; linear within ±{}",
                short(s.q05_magnitude.unwrap_or(1.0))
            ),
        )
    };
    Ok(Choice {
        map,
        reason: format!(
            "value mapping: {} ({why}; --scale-values linear|log|symlog to override)",
            map.name().as_str()
        ),
    })
}

/// A number in 4 significant digits.
#[must_use]
pub fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_data_stays_linear() {
        let temps: Vec<f64> = (0..1000)
            .map(|i| 4.0 + 26.0 * f64::from(i) / 999.0)
            .collect();
        let c = choose(&temps, None, "").unwrap();
        assert_eq!(c.map, ValueMap::Linear);
        assert!(
            c.reason.starts_with("value mapping: linear"),
            "{}",
            c.reason
        );
        // Signed, not heavy-tailed (magnitudes -0.8 .. 6.4 like earthquake magnitudes).
        let mags: Vec<f64> = (0..1000)
            .map(|i| -0.8 + 7.2 * f64::from(i) / 999.0)
            .collect();
        assert_eq!(choose(&mags, None, "").unwrap().map, ValueMap::Linear);
    }

    #[test]
    fn a_long_lower_tail_stays_linear() {
        // exp(-x²) sampled on a line: down to 1e-7, median ~0.03.
        let v: Vec<f64> = (0..1000)
            .map(|i| (-(4.0 * f64::from(i) / 999.0).powi(2)).exp())
            .collect();
        let c = choose(&v, None, "").unwrap();
        assert_eq!(c.map, ValueMap::Linear, "{}", c.reason);
        assert!(c.reason.contains("no heavy upper tail"), "{}", c.reason);
    }

    #[test]
    fn decades_of_positive_values_map_on_a_log_scale() {
        // 0 and 1 .. 1e9 log-uniformly.
        let mut v: Vec<f64> = (0..1000)
            .map(|i| 10f64.powf(9.0 * f64::from(i) / 999.0))
            .collect();
        v.push(0.0);
        let c = choose(&v, None, "").unwrap();
        assert_eq!(c.map, ValueMap::Log { floor: 0.1 });
        assert!(c.reason.contains("more than 3"), "{}", c.reason);
        assert_eq!(c.map.forward(1e6), 6.0);
        assert_eq!(c.map.forward(0.0), -1.0);
        assert!((c.map.inverse(3.0) - 1e3).abs() < 1e-9);
        assert_eq!(c.map.legend_scale(), tetcloud_annotate::Scale::Log);
    }

    #[test]
    fn signed_heavy_tails_map_on_a_symmetric_log_scale() {
        let v: Vec<f64> = (0..1000)
            .map(|i| {
                let m = 10f64.powf(6.0 * f64::from(i) / 999.0);
                if i % 2 == 0 {
                    m
                } else {
                    -m
                }
            })
            .collect();
        let c = choose(&v, None, "").unwrap();
        let ValueMap::SymLog { linthresh } = c.map else {
            panic!("{c:?}")
        };
        assert!(linthresh > 1.0 && linthresh < 3.0, "{linthresh}");
        for x in [-1e6, -5.0, 0.0, 0.3, 7e5] {
            let t = c.map.forward(x);
            assert!(
                (c.map.inverse(t) - x).abs() <= 1e-9 * x.abs().max(1.0),
                "{x}"
            );
        }
        assert_eq!(c.map.forward(-2.0), -c.map.forward(2.0));
    }

    #[test]
    fn requests_override_and_are_checked() {
        let v = [1.0, 2.0, 3.0];
        let c = choose(&v, Some(MapName::Log), "--scale-values").unwrap();
        assert_eq!(c.map, ValueMap::Log { floor: 0.1 });
        assert!(c.reason.contains("--scale-values"), "{}", c.reason);
        let e = choose(&[-1.0, 0.0], Some(MapName::Log), "x").unwrap_err();
        assert!(e.to_string().contains("needs positive values"), "{e}");
        let heavy: Vec<f64> = (0..100).map(|i| 10f64.powi(i / 10)).collect();
        let c = choose(&heavy, Some(MapName::Linear), "scene").unwrap();
        assert_eq!(c.map, ValueMap::Linear);
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short(29.30606), "29.31");
        assert_eq!(short(0.0012346), "0.001235");
        assert_eq!(short(1.5e9), "1.500e9");
        assert_eq!(short(100.0), "100");
    }
}
