//! Axis labelling shared by the heatmaps and the strobe: tick labels of
//! one form along an axis, and the labelled, framed axes of a chart.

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

/// Labels the axes of a heatmap chart over `x` x `y` with the same number
/// of decimals on every tick, and frames its plot area.
pub(super) fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    descs: (&str, &str),
) -> DrawResult {
    let x_dec = decimals(&RangedCoordf64::from(x.clone()).key_points(AXIS_TICKS));
    let y_dec = decimals(&RangedCoordf64::from(y.clone()).key_points(AXIS_TICKS));
    let x_fmt = |v: &f64| format!("{v:.x_dec$}");
    let y_fmt = |v: &f64| format!("{v:.y_dec$}");
    framed_axes(root, chart, (x, y), descs, AXIS_TICKS, (&x_fmt, &y_fmt))
}

/// A tick label formatter.
pub(super) type TickFormat<'f> = dyn Fn(&f64) -> String + 'f;

/// Draws the axes of `chart` over `x` x `y` (`AXIS_TICKS` ticks on x,
/// `y_ticks` on y, labels from `formats`), named by `descs`, and frames
/// the plot area: the axes of every chart of the crate.
pub(super) fn framed_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
    y_ticks: usize,
    (x_fmt, y_fmt): (&TickFormat<'_>, &TickFormat<'_>),
) -> DrawResult {
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(AXIS_TICKS)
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
