//! The axes of a chart or histogram: tick labels of one form along an axis
//! (fixed decimals, or exponents where those would be long) and the framed
//! plot area.

use super::figure::Plane;
use crate::plot::axes::{AXIS_TICKS, decimals, framed_axes, tick_label};
use crate::plot::render::DrawResult;
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

/// Labels the axes with `y_ticks` ticks on y (and the usual number on x),
/// all labels of an axis in the same form, and frames the plot area; as
/// the heatmaps' `draw_axes`, with exponent notation where fixed decimals
/// would make long labels.
pub(super) fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Plane<'_, DB>,
    (x, y): (Range<f64>, Range<f64>),
    descs: (&str, &str),
    y_ticks: usize,
) -> DrawResult {
    let x_fmt = tick_format(&RangedCoordf64::from(x.clone()).key_points(AXIS_TICKS));
    let y_fmt = tick_format(&RangedCoordf64::from(y.clone()).key_points(y_ticks));
    framed_axes(root, chart, (x, y), descs, y_ticks, (&x_fmt, &y_fmt))
}

/// The tick label format of an axis with the ticks `ticks`: the same
/// number of decimals on all ([`decimals`]) if that keeps them at most 8
/// characters long, otherwise [`tick_label`] (exponent notation). Ticks
/// that are zero up to float noise print as zero.
fn tick_format(ticks: &[f64]) -> impl Fn(&f64) -> String + use<> {
    let scale = ticks.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let snap = move |v: f64| if v.abs() <= 1e-9 * scale { 0.0 } else { v };
    let snapped: Vec<f64> = ticks.iter().map(|&t| snap(t)).collect();
    let d = decimals(&snapped);
    let fixed = snapped.iter().all(|t| format!("{t:.d$}").len() <= 8);
    move |v: &f64| {
        let v = snap(*v);
        if fixed {
            format!("{v:.d$}")
        } else {
            tick_label(v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_tick_labels_switch_to_exponents() {
        let f = tick_format(&[0.0, 0.5, 1.0]);
        assert_eq!(f(&0.5), "0.5");
        let f = tick_format(&[1e-6, 2e-6, 3e-6]);
        assert_eq!(f(&2e-6), "0.000002");
        let f = tick_format(&[1.5e-7, 2.5e-7]);
        assert_eq!(f(&2.5e-7), "2.500e-7");
        let f = tick_format(&[-0.1, 0.1 - 0.1 + 1e-18, 0.1]);
        assert_eq!(f(&1e-18), "0.0");
    }
}
