//! Value axes and their tick values: nice 1–2–5 steps, decades on log scales, and compact
//! labels.
//!
//! A [`ValueAxis`] maps values on a [`Scale`] to a fraction `0..1` of a bar or an edge. Its
//! [`ticks`](ValueAxis::ticks) are chosen for a given maximum count:
//!
//! * **linear**: the smallest step `m·10^k`, `m ∈ {1, 2, 5}`, that gives at most that many
//!   multiples of the step inside the range (Heckbert's "nice numbers");
//! * **log**: the decades `10^k` inside the range, every second, third (`1e-3, 1, 1e3`), fifth
//!   … decade when there are too many; within less than two decades the `1, 2, 5` multiples, and linear ticks when
//!   even those are fewer than two;
//! * **symmetric log**: `0` and `±10^k` outside the linear threshold, thinned the same way
//!   from each side's largest decade down.
//!
//! Labels are the shortest honest strings: tick values are multiples of the step, printed with
//! exactly the digits the step needs, the same for every tick (`0.3`, never
//! `0.30000000000000004`; `0.8 1.0`; zero is `0`); exponent form
//! (`2.5e4`, `1e-6`) once the values reach `1e4` or stay below `1e-3` and it is no longer. Log
//! decades read `0.01 0.1 1 10 100 1e3 1e4`. All labels use the ASCII `-`.
//!
//! Ranges are sanitised rather than rejected: bounds are clamped to `±1e300` (so spans stay
//! finite), swapped when reversed, and a range thinner than `1e-12` of its magnitude is a
//! single value with one tick. Nothing here panics on NaN: a non-finite bound gives no axis.

/// How values map to positions along a legend bar.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Scale {
    /// Position proportional to the value.
    #[default]
    Linear,
    /// Position proportional to `log10(value)`; values `≤ 0` cannot be shown (a range reaching
    /// down to them starts at `1e-6` of its top instead).
    Log,
    /// `sign(v)·log10(1 + |v|/linthresh)`: linear near zero, logarithmic beyond `linthresh`,
    /// for signed data spanning decades.
    SymLog {
        /// Where the linear part ends (`> 0`; otherwise `1e-3` of the range's magnitude).
        linthresh: f64,
    },
}

/// Tick values with their labels, in increasing order of value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Ticks {
    /// The values.
    pub values: Vec<f64>,
    /// One label per value.
    pub labels: Vec<String>,
}

/// The largest magnitude a bound may have; beyond it spans would overflow.
const LIMIT: f64 = 1e300;

/// A sanitised value range on a scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValueAxis {
    scale: Scale,
    lo: f64,
    hi: f64,
}

impl ValueAxis {
    /// The axis from `lo` to `hi` on `scale`, or `None` when a bound is NaN or infinite.
    ///
    /// ```
    /// use tetcloud_annotate::{Scale, ValueAxis};
    /// let axis = ValueAxis::new(Scale::Linear, 0.0, 1.0).unwrap();
    /// assert_eq!(axis.ticks(6).labels, ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    /// let log = ValueAxis::new(Scale::Log, 1e-2, 1e4).unwrap();
    /// assert_eq!(log.ticks(7).labels, ["0.01", "0.1", "1", "10", "100", "1e3", "1e4"]);
    /// assert!(ValueAxis::new(Scale::Linear, f64::NAN, 1.0).is_none());
    /// ```
    #[must_use]
    pub fn new(scale: Scale, lo: f64, hi: f64) -> Option<Self> {
        if !lo.is_finite() || !hi.is_finite() {
            return None;
        }
        let (mut lo, mut hi) = (lo.clamp(-LIMIT, LIMIT), hi.clamp(-LIMIT, LIMIT));
        if lo > hi {
            std::mem::swap(&mut lo, &mut hi);
        }
        let scale = match scale {
            Scale::Linear => Scale::Linear,
            Scale::Log if hi <= 0.0 => Scale::Linear,
            Scale::Log => {
                if lo <= 0.0 {
                    lo = hi / 1e6;
                }
                Scale::Log
            }
            Scale::SymLog { linthresh } => {
                let magnitude = lo.abs().max(hi.abs());
                let c = if linthresh.is_finite() && linthresh > 0.0 {
                    linthresh
                } else if magnitude > 0.0 {
                    magnitude * 1e-3
                } else {
                    1.0
                };
                Scale::SymLog { linthresh: c }
            }
        };
        let magnitude = lo.abs().max(hi.abs());
        if hi - lo <= magnitude * 1e-12 {
            let mid = lo / 2.0 + hi / 2.0;
            lo = mid;
            hi = mid;
        }
        Some(Self { scale, lo, hi })
    }

    /// The scale after sanitising (a log scale over non-positive values is linear).
    #[must_use]
    pub fn scale(&self) -> Scale {
        self.scale
    }

    /// The lower bound.
    #[must_use]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// The upper bound.
    #[must_use]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// Whether the range is a single value.
    #[must_use]
    pub fn is_single_value(&self) -> bool {
        self.lo == self.hi
    }

    /// The scale's coordinate of `v`: `v`, `log10 v` or the symmetric log.
    pub(crate) fn forward(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            // Non-positive values cannot be shown: they sit at the bottom.
            Scale::Log if v <= 0.0 => self.lo.log10(),
            Scale::Log => v.log10(),
            Scale::SymLog { linthresh } => {
                let x = v.abs() / linthresh;
                // ln(1 + x) = ln|v| − ln(c) once x overflows.
                let t = if x.is_finite() {
                    x.ln_1p()
                } else {
                    v.abs().ln() - linthresh.ln()
                };
                v.signum() * t
            }
        }
    }

    fn inverse(&self, t: f64) -> f64 {
        match self.scale {
            Scale::Linear => t,
            Scale::Log => 10f64.powf(t),
            Scale::SymLog { linthresh } => {
                let e = t.abs().exp_m1();
                // c·(e^t − 1) ≈ e^(t + ln c) once e^t overflows.
                let m = if e.is_finite() {
                    linthresh * e
                } else {
                    (t.abs() + linthresh.ln()).exp()
                };
                t.signum() * m
            }
        }
    }

    /// Where `v` sits: `0` at `lo`, `1` at `hi` (outside `[0, 1]` beyond them; `0.5` for a
    /// single-value range).
    #[must_use]
    pub fn fraction(&self, v: f64) -> f64 {
        if self.is_single_value() {
            return 0.5;
        }
        let (a, b) = (self.forward(self.lo), self.forward(self.hi));
        (self.forward(v) - a) / (b - a)
    }

    /// The value at fraction `t` (the inverse of [`fraction`](Self::fraction)).
    #[must_use]
    pub fn value_at(&self, t: f64) -> f64 {
        let (a, b) = (self.forward(self.lo), self.forward(self.hi));
        self.inverse(a + (b - a) * t)
    }

    /// At most `max_count` (at least 1) tick values inside the range, with their labels.
    #[must_use]
    pub fn ticks(&self, max_count: usize) -> Ticks {
        let max_count = max_count.max(1);
        if self.is_single_value() {
            return Ticks {
                values: vec![self.lo],
                labels: vec![format_value(self.lo)],
            };
        }
        match self.scale {
            Scale::Linear => linear_ticks(self.lo, self.hi, max_count),
            Scale::Log => self.log_ticks(max_count),
            Scale::SymLog { linthresh } => self.symlog_ticks(linthresh, max_count),
        }
    }

    fn log_ticks(&self, max_count: usize) -> Ticks {
        let (k0, k1) = (decade_ceil(self.lo), decade_floor(self.hi));
        if k1 - k0 >= 2 || (k1 > k0 && self.sub_decade().len() > max_count) {
            // Every decade, or every 2nd, 3rd (1e-3, 1, 1e3: the SI steps), 5th, 10th …
            // decade, counted from 10^0, for the smallest stride that fits.
            let mut stride = 1i32;
            loop {
                let kept: Vec<i32> = (k0..=k1).filter(|k| k.rem_euclid(stride) == 0).collect();
                if kept.len() <= max_count.max(2) && kept.len() >= 2 {
                    return Ticks {
                        values: kept.iter().map(|&k| pow10(k)).collect(),
                        labels: kept.iter().map(|&k| format_power(1, k)).collect(),
                    };
                }
                if kept.len() < 2 || stride > k1 - k0 {
                    // No multiple of the stride left twice: the two ends.
                    return Ticks {
                        values: vec![pow10(k0), pow10(k1)],
                        labels: vec![format_power(1, k0), format_power(1, k1)],
                    };
                }
                stride = next_decade_stride(stride);
            }
        }
        // At most two decades: 1, 2, 5 times the powers of ten inside the range.
        let sub = self.sub_decade();
        if sub.len() >= 2 && sub.len() <= max_count {
            return Ticks {
                values: sub.iter().map(|&(m, k)| f64::from(m) * pow10(k)).collect(),
                labels: sub.iter().map(|&(m, k)| format_power(m, k)).collect(),
            };
        }
        linear_ticks(self.lo, self.hi, max_count)
    }

    /// `(m, k)` with `m·10^k` inside the range, `m ∈ {1, 2, 5}`.
    fn sub_decade(&self) -> Vec<(u8, i32)> {
        let mut sub = Vec::new();
        for k in decade_floor(self.lo)..=decade_floor(self.hi) {
            for m in [1u8, 2, 5] {
                let v = f64::from(m) * pow10(k);
                if v >= self.lo * (1.0 - 1e-12) && v <= self.hi * (1.0 + 1e-12) {
                    sub.push((m, k));
                }
            }
        }
        sub
    }

    fn symlog_ticks(&self, linthresh: f64, max_count: usize) -> Ticks {
        // Candidates: 0 and ±10^k from the threshold's decade outwards, inside the range; on
        // each side every decade, or every 2nd, 3rd, 5th … counted down from that side's
        // largest, so the ends of the range are marked.
        let k0 = decade_ceil(linthresh);
        let top = decade_floor(self.lo.abs().max(self.hi.abs()).max(linthresh));
        let neg: Vec<i32> = (k0..=top).filter(|&k| -pow10(k) >= self.lo).collect();
        let pos: Vec<i32> = (k0..=top).filter(|&k| pow10(k) <= self.hi).collect();
        let zero = self.lo <= 0.0 && self.hi >= 0.0;
        let max_count = max_count.max(2);
        let mut stride = 1i32;
        let (n, p) = loop {
            let side = |ks: &[i32]| -> Vec<i32> {
                let Some(&t) = ks.last() else {
                    return Vec::new();
                };
                ks.iter()
                    .copied()
                    .filter(|k| (t - k) % stride == 0)
                    .collect()
            };
            let (n, p) = (side(&neg), side(&pos));
            if n.len() + p.len() + usize::from(zero) <= max_count || stride > top - k0 {
                break (n, p);
            }
            stride = next_decade_stride(stride);
        };
        let mut values = Vec::new();
        let mut labels = Vec::new();
        for &k in n.iter().rev() {
            values.push(-pow10(k));
            labels.push(format!("-{}", format_power(1, k)));
        }
        // Zero, unless only the two ends fit.
        if zero && n.len() + p.len() < max_count {
            values.push(0.0);
            labels.push("0".to_string());
        }
        for &k in &p {
            values.push(pow10(k));
            labels.push(format_power(1, k));
        }
        if values.len() < 2 {
            return linear_ticks(self.lo, self.hi, max_count);
        }
        Ticks { values, labels }
    }
}

/// 1, 2, 3, 5, 10, 20, 30, 50, 100, … (decade strides).
fn next_decade_stride(s: i32) -> i32 {
    let mut p = 1;
    while p * 10 <= s {
        p *= 10;
    }
    match s / p {
        1 => 2 * p,
        2 => 3 * p,
        3 | 4 => 5 * p,
        _ => 10 * p,
    }
}

/// `10^k` for the decades a finite `f64` can hold.
fn pow10(k: i32) -> f64 {
    // Parsing "1e{k}" is exactly rounded, unlike powi for negative k.
    format!("1e{k}").parse().unwrap_or(0.0)
}

/// The decimal exponent of `x > 0` as printed in its shortest round-trip form.
fn decade(x: f64) -> i32 {
    let s = format!("{:e}", x.abs());
    s.rsplit('e')
        .next()
        .and_then(|e| e.parse().ok())
        .unwrap_or(0)
}

/// The largest `k` with `10^k ≤ x` (`x > 0`).
fn decade_floor(x: f64) -> i32 {
    if x > 0.0 {
        decade(x)
    } else {
        0
    }
}

/// The smallest `k` with `10^k ≥ x` (`x > 0`).
fn decade_ceil(x: f64) -> i32 {
    let k = decade_floor(x);
    if pow10(k) < x {
        k + 1
    } else {
        k
    }
}

/// The smallest nice step `m·10^k`, `m ∈ {1, 2, 5}`, such that `[lo, hi]` holds at most
/// `max_count` of its multiples.
#[must_use]
pub fn nice_step(lo: f64, hi: f64, max_count: usize) -> f64 {
    let span = hi / 2.0 - lo / 2.0; // halves: no overflow
    let intervals = max_count.saturating_sub(1).max(1) as f64;
    let raw = 2.0 * (span / intervals);
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let k = decade(raw);
    for m in [1.0, 2.0, 5.0, 10.0] {
        let step = m * pow10(k);
        if step >= raw * (1.0 - 1e-9) {
            return step;
        }
    }
    10.0 * pow10(k)
}

/// Nice linear ticks on `[lo, hi]`: at most `max_count` multiples of a 1–2–5 step, labelled
/// with the digits that step needs.
///
/// ```
/// use tetcloud_annotate::linear_ticks;
/// assert_eq!(linear_ticks(0.0, 1.0, 11).labels[3], "0.3");
/// assert_eq!(linear_ticks(0.0, 5e4, 6).labels, ["0", "1e4", "2e4", "3e4", "4e4", "5e4"]);
/// assert_eq!(linear_ticks(0.0, 3e-6, 4).labels, ["0", "1e-6", "2e-6", "3e-6"]);
/// assert_eq!(linear_ticks(-20.0, 20.0, 5).labels, ["-20", "-10", "0", "10", "20"]);
/// ```
#[must_use]
pub fn linear_ticks(lo: f64, hi: f64, max_count: usize) -> Ticks {
    if !lo.is_finite() || !hi.is_finite() {
        return Ticks::default();
    }
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let (lo, hi) = (lo.clamp(-LIMIT, LIMIT), hi.clamp(-LIMIT, LIMIT));
    if hi - lo <= lo.abs().max(hi.abs()) * 1e-12 {
        let mid = lo / 2.0 + hi / 2.0;
        return Ticks {
            values: vec![mid],
            labels: vec![format_value(mid)],
        };
    }
    let mut max_count = max_count.max(2);
    loop {
        let step = nice_step(lo, hi, max_count);
        let k0 = (lo / step - 1e-9).ceil();
        let k1 = (hi / step + 1e-9).floor();
        let n = k1 - k0 + 1.0;
        if n.is_nan() || n < 1.0 {
            return Ticks::default();
        }
        if n > max_count as f64 && max_count > 2 {
            // Rounding at the ends let one more multiple in: ask for fewer.
            max_count -= 1;
            continue;
        }
        let n = n.min(1000.0) as usize;
        let values: Vec<f64> = (0..n).map(|i| (k0 + i as f64) * step).collect();
        let labels = format_linear(&values, step);
        return Ticks { values, labels };
    }
}

/// Labels for multiples of `step`: decimals with the step's digits, or exponent form when the
/// values are large (`≥ 1e4`) or small (`< 1e-3`) and that is no longer.
#[must_use]
pub fn format_linear(values: &[f64], step: f64) -> Vec<String> {
    let step_k = decade(step);
    let digits = usize::try_from(-step_k).unwrap_or(0).min(20);
    let is_zero = |v: f64| v.abs() < step.abs() * 1e-6;
    let decimal: Vec<String> = values
        .iter()
        .map(|&v| {
            if is_zero(v) {
                "0".to_string()
            } else {
                format!("{v:.digits$}")
            }
        })
        .collect();
    let max_abs = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(max_abs >= 1e4 || (max_abs > 0.0 && max_abs < 1e-3)) {
        return decimal;
    }
    let exp: Vec<String> = values
        .iter()
        .map(|&v| {
            if is_zero(v) {
                return "0".to_string();
            }
            let d = usize::try_from(decade(v) - step_k).unwrap_or(0).min(20);
            trim_mantissa(&format!("{v:.d$e}"))
        })
        .collect();
    let longest = |xs: &[String]| xs.iter().map(String::len).max().unwrap_or(0);
    if longest(&exp) <= longest(&decimal) {
        exp
    } else {
        decimal
    }
}

/// `m·10^k` for a log-scale tick: plain from `0.01` to `100`, exponent form beyond.
fn format_power(m: u8, k: i32) -> String {
    if (-2..=2).contains(&k) {
        let digits = usize::try_from(-k).unwrap_or(0);
        format!("{:.digits$}", f64::from(m) * pow10(k))
    } else {
        format!("{m}e{k}")
    }
}

/// One value on its own (a single-value range): four significant digits.
pub(crate) fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if (1e-3..1e4).contains(&a) {
        let digits = usize::try_from(3 - decade(a)).unwrap_or(0);
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        trim_mantissa(&format!("{v:.3e}"))
    }
}

/// `2.50e4` → `2.5e4`, `1.0e3` → `1e3`.
fn trim_mantissa(s: &str) -> String {
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        _ => s.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(lo: f64, hi: f64, n: usize) -> Vec<String> {
        linear_ticks(lo, hi, n).labels
    }

    #[test]
    fn linear_steps_are_nice_and_exact() {
        assert_eq!(
            labels(0.0, 1.0, 6),
            ["0", "0.2", "0.4", "0.6", "0.8", "1.0"]
        );
        assert_eq!(
            labels(0.0, 1.0, 11),
            ["0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1.0"]
        );
        assert_eq!(labels(0.13, 0.61, 6), ["0.2", "0.3", "0.4", "0.5", "0.6"]);
        assert_eq!(labels(0.0, 0.2, 5), ["0", "0.05", "0.10", "0.15", "0.20"]);
        assert_eq!(labels(-1.0, 1.0, 5), ["-1.0", "-0.5", "0", "0.5", "1.0"]);
        assert_eq!(
            labels(0.0, 1000.0, 6),
            ["0", "200", "400", "600", "800", "1000"]
        );
        assert_eq!(labels(0.0, 2e4, 5), ["0", "5e3", "1e4", "1.5e4", "2e4"]);
        assert_eq!(
            labels(1e6, 1e6 + 1.0, 3),
            ["1000000.0", "1000000.5", "1000001.0"]
        );
        assert_eq!(labels(0.0, 1e-6, 3), ["0", "5e-7", "1e-6"]);
        assert_eq!(labels(2.5e4, 2.5e4, 3), ["2.5e4"]);
        for n in 2..12 {
            for (lo, hi) in [(0.0, 1.0), (-3.7, 12.9), (1e-9, 3e-9), (0.0, 1e300)] {
                let t = linear_ticks(lo, hi, n);
                assert!(t.values.len() <= n, "{lo} {hi} {n}: {:?}", t.labels);
                assert!(!t.values.is_empty());
                assert!(t.values.iter().all(|v| v.is_finite()));
                let mut uniq = t.labels.clone();
                uniq.dedup();
                assert_eq!(uniq.len(), t.labels.len(), "{:?}", t.labels);
            }
        }
    }

    #[test]
    fn huge_tiny_and_nan_ranges_do_not_panic() {
        assert!(linear_ticks(f64::NAN, 1.0, 5).values.is_empty());
        assert!(linear_ticks(-f64::MAX, f64::MAX, 5).values.len() <= 5);
        assert_eq!(linear_ticks(1.0, 1.0 + 1e-15, 5).labels, ["1"]);
        assert_eq!(linear_ticks(0.0, 0.0, 5).labels, ["0"]);
        let sub = linear_ticks(0.0, f64::MIN_POSITIVE, 3).values.len();
        assert!((1..=3).contains(&sub));
        assert_eq!(
            linear_ticks(5.0, 0.0, 6).labels,
            ["0", "1", "2", "3", "4", "5"]
        );
        for s in [
            Scale::Linear,
            Scale::Log,
            Scale::SymLog {
                linthresh: f64::NAN,
            },
        ] {
            assert!(ValueAxis::new(s, f64::NAN, 1.0).is_none());
            assert!(ValueAxis::new(s, 0.0, f64::INFINITY).is_none());
            for (lo, hi) in [(0.0, 0.0), (-1e308, 1e308), (1e-300, 1e-299), (-5.0, -1.0)] {
                let a = ValueAxis::new(s, lo, hi).unwrap();
                let t = a.ticks(6);
                assert!(
                    !t.values.is_empty() && t.values.len() <= 6,
                    "{s:?} {lo} {hi}"
                );
                assert!(a.fraction(lo).is_finite() && a.value_at(0.5).is_finite());
            }
        }
    }

    #[test]
    fn log_ticks_are_decades() {
        let a = ValueAxis::new(Scale::Log, 1e-6, 1e3).unwrap();
        assert_eq!(
            a.ticks(10).labels,
            ["1e-6", "1e-5", "1e-4", "1e-3", "0.01", "0.1", "1", "10", "100", "1e3"]
        );
        assert_eq!(a.ticks(5).labels, ["1e-6", "1e-4", "0.01", "1", "100"]);
        assert_eq!(a.ticks(4).labels, ["1e-6", "1e-3", "1", "1e3"]);
        let b = ValueAxis::new(Scale::Log, 1.0, 1e9).unwrap();
        assert_eq!(b.ticks(4).labels, ["1", "1e3", "1e6", "1e9"]);
        assert_eq!(b.ticks(3).labels, ["1", "1e5"]);
        let wide = ValueAxis::new(Scale::Log, 1e-6, 1e6).unwrap();
        assert_eq!(wide.ticks(6).labels, ["1e-6", "1e-3", "1", "1e3", "1e6"]);
        let odd = ValueAxis::new(Scale::Log, 10.0, 100.0).unwrap();
        assert_eq!(odd.ticks(5).labels, ["10", "20", "50", "100"]);
        let c = ValueAxis::new(Scale::Log, 3.0, 60.0).unwrap();
        assert_eq!(c.ticks(6).labels, ["5", "10", "20", "50"]);
        let d = ValueAxis::new(Scale::Log, 3.0, 4.0).unwrap();
        assert_eq!(d.ticks(3).labels, ["3.0", "3.5", "4.0"]);
        // Non-positive lower bound: starts at 1e-6 of the top.
        let e = ValueAxis::new(Scale::Log, 0.0, 100.0).unwrap();
        assert_eq!(e.lo(), 1e-4);
        assert!((e.fraction(1.0) - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(
            ValueAxis::new(Scale::Log, -3.0, 0.0).unwrap().scale(),
            Scale::Linear
        );
    }

    #[test]
    fn symlog_ticks_keep_zero() {
        let a = ValueAxis::new(Scale::SymLog { linthresh: 1.0 }, -1e3, 1e4).unwrap();
        assert_eq!(
            a.ticks(10).labels,
            ["-1e3", "-100", "-10", "-1", "0", "1", "10", "100", "1e3", "1e4"]
        );
        assert_eq!(a.ticks(5).labels, ["-1e3", "-1", "0", "10", "1e4"]);
        let v = ValueAxis::new(Scale::SymLog { linthresh: 1e-3 }, -10.0, 10.0).unwrap();
        assert_eq!(v.ticks(6).labels, ["-10", "-0.01", "0", "0.01", "10"]);
        assert_eq!(v.ticks(2).labels, ["-10", "10"]);
        let one_sided = ValueAxis::new(Scale::SymLog { linthresh: 1.0 }, 0.0, 1e6).unwrap();
        assert_eq!(one_sided.ticks(4).labels, ["0", "1", "1e3", "1e6"]);
        let t = a.ticks(4);
        assert!(
            t.labels.contains(&"0".to_string()) && t.values.len() <= 4,
            "{t:?}"
        );
        assert!((a.fraction(0.0) - a.fraction(-0.0)).abs() < 1e-15);
        assert!((a.value_at(a.fraction(-37.0)) + 37.0).abs() < 1e-9);
        // A threshold so small that |v|/c overflows: still finite, still monotonic.
        let wide = ValueAxis::new(Scale::SymLog { linthresh: 1e-300 }, -1e300, 1e300).unwrap();
        let f = [-1e300, -1.0, 0.0, 1e-300, 1.0, 1e300].map(|v| wide.fraction(v));
        assert!(
            f.iter().all(|x| x.is_finite()) && f.windows(2).all(|w| w[0] < w[1]),
            "{f:?}"
        );
        assert!((f[0], f[5]) == (0.0, 1.0));
        assert!((wide.value_at(1.0) / 1e300 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn single_values() {
        assert_eq!(format_value(0.123456), "0.1235");
        assert_eq!(format_value(-42.0), "-42");
        assert_eq!(format_value(123456.0), "1.235e5");
        assert_eq!(format_value(1e-6), "1e-6");
    }
}
