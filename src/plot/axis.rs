//! Axes of a plot panel: linear ("nice" 1-2-5 ticks) and logarithmic (decade ticks) maps from
//! data onto pixels.

/// Number of tick intervals aimed at on an automatic linear axis.
const TARGET_TICKS: usize = 5;
/// Most decade ticks on a log axis (more decades are ticked every second, third, ... decade).
const MAX_DECADE_TICKS: i32 = 8;

/// An axis range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// From the data, widened to the enclosing nice ticks (decades on a log axis).
    Auto,
    /// Exactly `[min, max]` (data outside is clipped; both positive on a log axis).
    Fixed(f64, f64),
}

/// How an axis maps data onto pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AxisScale {
    /// Linear.
    #[default]
    Linear,
    /// Base-10 logarithmic: only positive data are drawn (others break the line).
    Log,
}

impl AxisScale {
    /// The name written in the SVG (`linear`, `log`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Log => "log",
        }
    }

    /// Whether `v` can be drawn on this axis.
    pub fn accepts(self, v: f64) -> bool {
        v.is_finite() && (self == Self::Linear || v > 0.0)
    }
}

/// A map from a data interval onto a pixel interval, linear or in log10 of the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    /// Data interval `(min, max)`.
    pub data: (f64, f64),
    /// Pixel positions of `data.0` and `data.1`.
    pub px: (f64, f64),
    /// Linear or logarithmic.
    pub kind: AxisScale,
}

impl Scale {
    /// Pixel position of `v`.
    pub fn map(&self, v: f64) -> f64 {
        let f = |x: f64| if self.kind == AxisScale::Log { x.log10() } else { x };
        self.px.0 + (f(v) - f(self.data.0)) / (f(self.data.1) - f(self.data.0)) * (self.px.1 - self.px.0)
    }
}

/// Tick values at a "nice" step (1, 2 or 5 × 10ᵏ) giving about `target` intervals, from the
/// largest multiple of the step ≤ `min` to the smallest ≥ `max`. `min < max`, both finite.
pub fn nice_ticks(min: f64, max: f64, target: usize) -> Vec<f64> {
    let step = nice_step((max - min) / target.max(1) as f64);
    let (first, last) = ((min / step).floor() as i64, (max / step).ceil() as i64);
    // Rounding k · step to the step's decimals removes binary noise (0.30000000000000004).
    let decimals = (-step.log10().floor()).max(0.0) as i32 + 1;
    let p = 10f64.powi(decimals);
    (first..=last).map(|k| ((k as f64 * step) * p).round() / p).collect()
}

/// Decade ticks `10^k` from the decade at or below `min` to the one at or above `max`
/// (`0 < min < max`), every n-th decade when there are more than `MAX_DECADE_TICKS`.
pub fn decade_ticks(min: f64, max: f64) -> Vec<f64> {
    let first = min.log10().floor() as i32;
    let last = (max.log10().ceil() as i32).max(first + 1);
    let every = ((last - first + MAX_DECADE_TICKS - 1) / MAX_DECADE_TICKS).max(1);
    let mut ticks = Vec::new();
    let mut k = first;
    loop {
        ticks.push(10f64.powi(k));
        if k >= last {
            return ticks;
        }
        k += every;
    }
}

/// The smallest of 1, 2, 5, 10 × 10ᵏ not below `raw > 0`.
fn nice_step(raw: f64) -> f64 {
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let nice = if r <= 1.0 {
        1.0
    } else if r <= 2.0 {
        2.0
    } else if r <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// The drawn interval of an axis and its ticks, for data spanning `data` (already restricted to
/// values the scale accepts; `(lo, hi)` with `lo < hi`).
pub fn axis(range: Range, kind: AxisScale, data: (f64, f64)) -> ((f64, f64), Vec<f64>) {
    let fixed = match range {
        Range::Fixed(a, b) if kind.accepts(a) && kind.accepts(b) && a < b => Some((a, b)),
        _ => None,
    };
    match (kind, fixed) {
        (AxisScale::Linear, Some((a, b))) => {
            let eps = 1e-9 * (b - a);
            let ticks = nice_ticks(a, b, TARGET_TICKS).into_iter().filter(|t| *t >= a - eps && *t <= b + eps).collect();
            ((a, b), ticks)
        }
        (AxisScale::Linear, None) => {
            let ticks = nice_ticks(data.0, data.1, TARGET_TICKS);
            ((ticks[0], ticks[ticks.len() - 1]), ticks)
        }
        (AxisScale::Log, Some((a, b))) => {
            let ticks = decade_ticks(a, b).into_iter().filter(|t| *t >= a * (1.0 - 1e-9) && *t <= b * (1.0 + 1e-9));
            ((a, b), ticks.collect())
        }
        (AxisScale::Log, None) => {
            let ticks = decade_ticks(data.0, data.1);
            ((ticks[0].min(data.0), ticks[ticks.len() - 1].max(data.1)), ticks)
        }
    }
}

/// A tick label with as many decimals as the tick step needs (scientific beyond 1e5 / below
/// 1e-4); on a log axis `1e-3`-style powers of ten.
pub fn tick_label(v: f64, step: f64, kind: AxisScale) -> String {
    if kind == AxisScale::Log {
        let k = v.log10().round() as i32;
        return if (0..=3).contains(&k) { format!("{}", 10f64.powi(k)) } else { format!("1e{k}") };
    }
    let v = v + 0.0; // −0 → 0
    let big = v.abs().max(step.abs());
    if big >= 1e5 || step.abs() < 1e-4 {
        return if v == 0.0 { "0".to_owned() } else { format!("{v:.2e}") };
    }
    let decimals = (-step.abs().log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        for (lo, hi) in [(0.0, 7.3), (-0.013, 0.042), (1e-7, 3.3e-7), (-250.0, 12_000.0), (0.999, 1.001), (-3.0, -2.0)]
        {
            let t = nice_ticks(lo, hi, 5);
            let step = t[1] - t[0];
            let mantissa = step / 10f64.powf(step.log10().floor());
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9 || (mantissa - 10.0 * m).abs() < 1e-9),
                "step {step} for [{lo}, {hi}]"
            );
            assert!(t[0] <= lo && *t.last().unwrap() >= hi, "{t:?} for [{lo}, {hi}]");
            assert!((4..=12).contains(&t.len()), "{t:?}");
            for (k, v) in t.iter().enumerate() {
                let expect = t[0] + k as f64 * step;
                assert!((v - expect).abs() <= 1e-9 * step, "{t:?}");
                assert!((v / step - (v / step).round()).abs() < 1e-6, "{v} not a multiple of {step}");
            }
        }
        assert_eq!(nice_ticks(0.0, 7.3, 5), [0.0, 2.0, 4.0, 6.0, 8.0]);
        assert_eq!(nice_ticks(-0.013, 0.042, 5), [-0.02, 0.0, 0.02, 0.04, 0.06]);
    }

    /// Decades enclose the data; a wide range is ticked every few decades; the log map puts
    /// each decade an equal distance apart.
    #[test]
    fn log_axes_tick_decades() {
        assert_eq!(decade_ticks(1.4e-3, 0.3), [1e-3, 1e-2, 1e-1, 1.0]);
        assert_eq!(decade_ticks(1e-4, 1e-4 * 1.5), [1e-4, 1e-3]);
        let wide = decade_ticks(1e-12, 10.0);
        assert!(wide.len() <= 9 && wide[0] <= 1e-12 && *wide.last().unwrap() >= 10.0, "{wide:?}");
        let ((lo, hi), _) = axis(Range::Auto, AxisScale::Log, (2e-4, 0.7));
        assert_eq!((lo, hi), (1e-4, 1.0));
        let s = Scale { data: (1e-4, 1.0), px: (0.0, 400.0), kind: AxisScale::Log };
        assert!((s.map(1e-3) - 100.0).abs() < 1e-9 && (s.map(1e-2) - 200.0).abs() < 1e-9);
        assert_eq!(tick_label(1e-3, 0.0, AxisScale::Log), "1e-3");
        assert_eq!(tick_label(10.0, 0.0, AxisScale::Log), "10");
        assert!(!AxisScale::Log.accepts(0.0) && AxisScale::Linear.accepts(0.0));
    }

    #[test]
    fn linear_labels() {
        assert_eq!(tick_label(-0.0, 0.5, AxisScale::Linear), "0.0");
        assert_eq!(tick_label(0.04, 0.02, AxisScale::Linear), "0.04");
        assert_eq!(tick_label(12000.0, 2000.0, AxisScale::Linear), "12000");
        assert_eq!(tick_label(120000.0, 20000.0, AxisScale::Linear), "1.20e5");
        assert_eq!(tick_label(0.0, 5e-18, AxisScale::Linear), "0");
        assert_eq!(tick_label(-5e-18, 5e-18, AxisScale::Linear), "-5.00e-18");
    }
}
