//! The checked figure behind both x-y charts and histograms, the plane it
//! is drawn on, and the order in which its parts are drawn.

use super::histogram::Bar;
use super::legend::Sample;
use super::series::draw_series;
use super::xy::Series;
use crate::plot::axes::{AXIS_TICKS, TickLabels, draw_axes};
use crate::plot::render::{DrawResult, Picture, msg, titled};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

/// Size of the pictures in pixels (width, height).
const SIZE: (u32, u32) = (900, 600);

/// A checked chart or histogram with its ranges, ready to draw.
pub(super) struct Figure<'a> {
    /// Title above the plot.
    pub(super) title: &'a str,
    /// Axis descriptions.
    pub(super) x_label: &'a str,
    pub(super) y_label: &'a str,
    /// The x-y series (none for a histogram).
    pub(super) series: &'a [Series],
    /// Shaded x-bands, ends in order.
    pub(super) bands: Vec<(f64, f64, RGBColor)>,
    /// Horizontal reference lines.
    pub(super) hlines: &'a [(f64, String)],
    /// Histogram bars (none for an x-y chart).
    pub(super) bars: Vec<Bar>,
    /// Vertical marker lines of a histogram.
    pub(super) vlines: Vec<super::histogram::Marker>,
    /// The plotted x range.
    pub(super) x: Range<f64>,
    /// The plotted y range, before any room is made for the legend.
    pub(super) y: Range<f64>,
    /// Whether `y` came from the data (and may be raised for the legend).
    pub(super) y_auto: bool,
    /// Whether y is a count (integer ticks only).
    pub(super) y_counts: bool,
    /// Whether the legend goes below the plot (else in its upper right
    /// corner).
    pub(super) legend_below: bool,
    /// Legend entries, in order.
    pub(super) legend: Vec<(String, Sample)>,
}

impl Picture for Figure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let titled_body = titled(root, self.title, 22)?;
        let (body, legend) = if self.legend_below {
            let (h, rows) = self.legend_below_height(&titled_body)?;
            let split = titled_body.dim_in_pixel().1 as i32 - h;
            let (top, bottom) = titled_body.split_vertically(split.max(0));
            self.draw_legend_below(&bottom, rows)?;
            (top, None)
        } else {
            (titled_body, self.legend_size()?)
        };
        let y = match legend {
            Some(size) if self.y_auto => {
                // Building a chart draws nothing: this one only measures
                // the plot area.
                let probe = plane(&body, self.x.clone(), self.y.clone())?;
                let area = probe.plotting_area().dim_in_pixel();
                self.clear_legend(self.y.clone(), area, size)
            }
            _ => self.y.clone(),
        };
        let mut chart = plane(&body, self.x.clone(), y.clone())?;
        self.draw_bands(&mut chart)?;
        // Counts get integer ticks only: at most one label per unit.
        let y_ticks = if self.y_counts && y.end < AXIS_TICKS as f64 {
            y.end.floor() as usize + 1
        } else {
            AXIS_TICKS
        };
        draw_axes(
            root,
            &mut chart,
            (self.x.clone(), y),
            (self.x_label, self.y_label),
            y_ticks,
            TickLabels::Compact,
        )?;
        self.draw_bars(&mut chart)?;
        self.draw_hlines(&mut chart)?;
        for s in self.series {
            draw_series(&mut chart, s)?;
        }
        self.draw_vlines(&mut chart)?;
        if legend.is_some() {
            self.draw_legend(&mut chart)?;
        }
        Ok(())
    }
}

/// A chart over linear f64 axes.
pub(super) type Plane<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart over `x` x `y` on `body`, with room for the axis labels.
pub(super) fn plane<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    x: Range<f64>,
    y: Range<f64>,
) -> std::result::Result<Plane<'_, DB>, String> {
    ChartBuilder::on(body)
        .margin_top(8)
        .margin_right(24)
        .margin_left(6)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(msg)
}

/// The x and y ranges of `chart`.
pub(super) fn ranges<DB: DrawingBackend>(chart: &Plane<'_, DB>) -> (Range<f64>, Range<f64>) {
    (chart.x_range(), chart.y_range())
}

/// A colour given as (r, g, b).
pub(super) fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}
