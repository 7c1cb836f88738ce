//! The colour scale of the field map: `|B|` on a logarithmic axis with
//! round ticks, quantised to levels of the viridis scale.

use crate::plot::colour::ramp;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use std::ops::Range;

/// Colour levels of the map: `|B|` is quantised to `LEVELS + 1` colours.
pub(super) const LEVELS: f64 = 255.0;
/// The colour scale spans at most this many decades below the largest
/// `|B|`; weaker fields (near the field's zeros) take the lowest colour.
const MAX_DECADES: f64 = 3.0;
/// Colour of cells without a field (inside a winding).
pub(super) const NO_FIELD: RGBColor = RGBColor(215, 215, 215);
/// The sequential colour scale (matplotlib's viridis, sampled at ten
/// points), dark purple for weak fields to yellow for strong ones.
const VIRIDIS: [(f64, (u8, u8, u8)); 10] = [
    (0.0, (68, 1, 84)),
    (1.0 / 9.0, (72, 40, 120)),
    (2.0 / 9.0, (62, 73, 137)),
    (3.0 / 9.0, (49, 104, 142)),
    (4.0 / 9.0, (38, 130, 142)),
    (5.0 / 9.0, (31, 158, 137)),
    (6.0 / 9.0, (53, 183, 121)),
    (7.0 / 9.0, (110, 206, 88)),
    (8.0 / 9.0, (181, 222, 43)),
    (1.0, (253, 231, 37)),
];

/// The colour of a level.
pub(super) fn level_colour(level: u8) -> RGBColor {
    ramp(&VIRIDIS, f64::from(level) / LEVELS)
}

/// Least distance of a round tick from an end of the colour axis, as a
/// fraction of its length: closer ones would crowd the end's label.
const END_GAP: f64 = 0.07;

/// The colour axis of the field map: `|B|` (mT), logarithmic, from
/// `10^lo` to `10^hi`, with ticks at both ends and at round values.
#[derive(Debug, Clone)]
pub(super) struct LogAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl LogAxis {
    /// The axis for fields from `b_min` (the smallest nonzero one, or
    /// infinity) to `b_max` (mT): at most [`MAX_DECADES`] decades, and at
    /// least a decade centred on a field that is the same everywhere.
    pub(super) fn new(b_min: f64, b_max: f64) -> LogAxis {
        let (lo, hi) = if b_max > 0.0 && b_min.is_finite() {
            let hi = b_max.log10();
            let lo = b_min.log10().max(hi - MAX_DECADES);
            if hi - lo < 1.0 {
                let mid = (hi + lo) / 2.0;
                (mid - 0.5, mid + 0.5)
            } else {
                (lo, hi)
            }
        } else {
            // No field at all: an arbitrary decade.
            (0.0, 1.0)
        };
        let span = hi - lo;
        let inside = |t: &f64| {
            let l = t.log10();
            l - lo >= END_GAP * span && hi - l >= END_GAP * span
        };
        let mut ticks = vec![10f64.powf(lo)];
        ticks.extend(log_ticks(lo, hi).into_iter().filter(inside));
        ticks.push(10f64.powf(hi));
        LogAxis { lo, hi, ticks }
    }

    /// The label of tick `b` (mT): an end of the axis with three
    /// significant digits, a round value as it is.
    pub(super) fn label(&self, b: f64) -> String {
        let end = [self.b_lo(), self.b_hi()]
            .iter()
            .any(|e| (b - e).abs() <= 1e-9 * e);
        if end {
            crate::plot::axes::significant(b, 3)
        } else {
            crate::plot::axes::tick_label(b)
        }
    }

    /// Position of `b` (mT) on the axis, in `[0, 1]`.
    fn fraction(&self, b: f64) -> f64 {
        if b > 0.0 {
            ((b.log10() - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Quantised colour level of `b` (mT).
    pub(super) fn level(&self, b: f64) -> u8 {
        (self.fraction(b) * LEVELS).round() as u8
    }

    /// The weakest field on the axis (mT).
    pub(super) fn b_lo(&self) -> f64 {
        10f64.powf(self.lo)
    }

    /// The strongest field on the axis (mT).
    pub(super) fn b_hi(&self) -> f64 {
        10f64.powf(self.hi)
    }
}

impl Ranged for LogAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        limit.0 + (f64::from(limit.1 - limit.0) * self.fraction(*value)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.b_lo()..self.b_hi()
    }
}

/// Round ticks for a logarithmic axis from `10^lo` to `10^hi`: every
/// integer times a power of ten over less than half a decade, 1, 2 and 5
/// over up to four decades, powers of ten above (every other one beyond
/// eight decades).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let mantissas: &[f64] = if span < 0.5 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else if span <= 4.0 + 1e-9 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let step = if span > 8.0 { 2 } else { 1 };
    let (k0, k1) = (lo.floor() as i32, hi.ceil() as i32);
    let mut ticks = Vec::new();
    for k in (k0..=k1).filter(|k| (k - k0) % step == 0) {
        for &m in mantissas {
            // Divide by a power of ten for negative exponents: 5 / 10^3 is
            // exactly 0.005 when printed, 5 * 10^-3 is not.
            let v = if k >= 0 {
                m * 10f64.powi(k)
            } else {
                m / 10f64.powi(-k)
            };
            let l = v.log10();
            if l >= lo - 1e-9 && l <= hi + 1e-9 {
                ticks.push(v);
            }
        }
    }
    ticks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_round_and_inside() {
        assert_eq!(
            log_ticks(-1.43, 1.57),
            [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
        );
        assert_eq!(log_ticks(-3.2, 1.9), [0.001, 0.01, 0.1, 1.0, 10.0]);
        assert_eq!(log_ticks(1.0, 1.4), [10.0, 20.0]);
        assert_eq!(log_ticks(0.05, 0.4), [2.0]);
    }

    /// Regression: the log colour bar had no labels at its ends.
    #[test]
    fn the_log_axis_labels_both_ends_and_keeps_round_ticks_off_them() {
        let axis = LogAxis::new(1e-6, 57.9);
        let labels: Vec<String> = axis.ticks.iter().map(|&t| axis.label(t)).collect();
        assert_eq!(labels.first().map(String::as_str), Some("0.0579"));
        assert_eq!(labels.last().map(String::as_str), Some("57.9"));
        // 50 is within 7 % of the axis of 57.9: left out; 0.1 and 20 stay.
        assert!(!labels.contains(&"50".to_string()), "{labels:?}");
        assert!(labels.contains(&"0.1".to_string()) && labels.contains(&"20".to_string()));
    }
}
