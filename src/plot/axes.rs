//! The axes of every chart of the crate (heatmaps, strobe, indentation
//! curve, x-y charts and histograms): tick labels of one form along an
//! axis, under one of two policies ([`TickLabels`]), and the labelled,
//! framed plot area.

use super::render::{DrawResult, FONT, msg};
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;

/// Largest number of tick labels on each axis of a chart.
pub(super) const AXIS_TICKS: usize = 10;

/// A tick label: round values print without noise (`0.005`, `20`, `-2`).
pub(super) fn tick_label(v: f64) -> String {
    let s = format!("{v}");
    if s.len() <= 8 { s } else { format!("{v:.3e}") }
}

/// `v` with `digits` significant digits, without trailing zeros
/// (`1.82`, `-0.5`, `1230`).
pub(super) fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    tick_label(s.parse().unwrap_or(v))
}

/// The number of decimals that shows every tick of an axis exactly (up to
/// float noise), so that all labels of an axis have the same form.
pub(super) fn decimals(ticks: &[f64]) -> usize {
    ticks
        .iter()
        .map(|&t| {
            let clean: f64 = format!("{t:.9e}").parse().unwrap_or(t);
            (0..12)
                .find(|&d| format!("{clean:.d$}").parse::<f64>().ok() == Some(clean))
                .unwrap_or(12)
        })
        .max()
        .unwrap_or(0)
}

/// How the tick labels of an axis are formatted; every label of an axis
/// has the same form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TickLabels {
    /// The same number of decimals on every tick, the fewest that show
    /// them all ([`decimals`]): the heatmaps, the strobe and the
    /// indentation curve.
    Decimals,
    /// Ticks that are zero up to float noise (at most `1e-9` times the
    /// largest tick's size) print as zero; then as
    /// [`TickLabels::Decimals`] if that keeps every label at most 8
    /// characters long, otherwise [`tick_label`] (exponent notation): the
    /// x-y charts and histograms.
    Compact,
}

/// The tick label format of an axis with the ticks `ticks` under the
/// policy `labels`.
fn tick_format(ticks: &[f64], labels: TickLabels) -> impl Fn(&f64) -> String + use<> {
    let compact = labels == TickLabels::Compact;
    let scale = ticks.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let snap = move |v: f64| {
        if compact && v.abs() <= 1e-9 * scale {
            0.0
        } else {
            v
        }
    };
    let snapped: Vec<f64> = ticks.iter().map(|&t| snap(t)).collect();
    let d = decimals(&snapped);
    let fixed = !compact || snapped.iter().all(|t| format!("{t:.d$}").len() <= 8);
    move |v: &f64| {
        let v = snap(*v);
        if fixed {
            format!("{v:.d$}")
        } else {
            tick_label(v)
        }
    }
}

/// Draws the axes of `chart` over `x` x `y` (`AXIS_TICKS` ticks on x,
/// `y_ticks` on y, labels formatted as `labels` says), named by `descs`,
/// and frames the plot area: the axes of every chart of the crate.
pub(super) fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
    y_ticks: usize,
    labels: TickLabels,
) -> DrawResult {
    // About 50 px a tick label, so that a narrow panel's do not run
    // together ("-150-100-50").
    let width_px = chart.plotting_area().dim_in_pixel().0 as usize;
    let x_ticks = AXIS_TICKS.min((width_px / 50).max(3));
    let x_fmt = tick_format(&RangedCoordf64::from(x.clone()).key_points(x_ticks), labels);
    let y_fmt = tick_format(&RangedCoordf64::from(y.clone()).key_points(y_ticks), labels);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(x_ticks)
        .y_labels(y_ticks)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .set_all_tick_mark_size(5)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 18))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(msg)?;
    let (px0, py0) = chart.backend_coord(&(x.start, y.end));
    let (px1, py1) = chart.backend_coord(&(x.end, y.start));
    root.draw(&Rectangle::new([(px0, py0), (px1, py1)], BLACK))
        .map_err(msg)
}

/// Draws the series labels of `chart` at `position`, in a white box with a
/// black frame (the legend of the heatmaps, the strobe, the indentation
/// curve and the field period).
pub(super) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .draw()
        .map_err(msg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_keep_every_tick_in_one_form() {
        let f = tick_format(&[0.0, 0.25, 0.5], TickLabels::Decimals);
        assert_eq!(f(&0.5), "0.50");
        let f = tick_format(&[1.5e-7, 2.5e-7], TickLabels::Decimals);
        assert_eq!(f(&2.5e-7), "0.00000025");
        let f = tick_format(&[-0.1, 0.1 - 0.1 + 1e-18, 0.1], TickLabels::Decimals);
        assert_eq!(f(&1e-18), "0.000000000000");
    }

    #[test]
    fn long_tick_labels_switch_to_exponents() {
        let f = tick_format(&[0.0, 0.5, 1.0], TickLabels::Compact);
        assert_eq!(f(&0.5), "0.5");
        let f = tick_format(&[1e-6, 2e-6, 3e-6], TickLabels::Compact);
        assert_eq!(f(&2e-6), "0.000002");
        let f = tick_format(&[1.5e-7, 2.5e-7], TickLabels::Compact);
        assert_eq!(f(&2.5e-7), "2.500e-7");
        let f = tick_format(&[-0.1, 0.1 - 0.1 + 1e-18, 0.1], TickLabels::Compact);
        assert_eq!(f(&1e-18), "0.0");
    }
}
