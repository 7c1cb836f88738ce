//! The x-y chart: its public description ([`Chart`], [`Series`],
//! [`SeriesStyle`]), the checks of [`xy_chart`] and the ranges and legend
//! worked out from the data.

use super::figure::{Figure, rgb};
use super::legend::Sample;
use super::range::{extent, padded};
use crate::error::{Error, Result};
use crate::plot::render::{PictureFile, write_picture};
use std::ops::Range;

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeriesStyle {
    /// A solid polyline through the points, 2 px wide.
    Line,
    /// A dashed polyline through the points, 2 px wide.
    Dashed,
    /// A filled circle (radius 4 px) at each point, no line.
    Markers,
}

/// One data series of an x-y chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text; empty to leave the series out of the legend.
    pub label: String,
    /// The points (x, y), in the units of the chart's axes.
    pub points: Vec<(f64, f64)>,
    /// Horizontal error bars: empty, or one symmetric half-width (>= 0, in
    /// x units) per point. Drawn as lines with short caps.
    pub x_err: Vec<f64>,
    /// Vertical error bars: empty, or one symmetric half-width (>= 0, in y
    /// units) per point.
    pub y_err: Vec<f64>,
    /// Line, dashed line or markers.
    pub style: SeriesStyle,
    /// Colour of the line or markers and of the error bars (RGB).
    pub colour: (u8, u8, u8),
}

/// An x-y chart: series, shaded x-bands (e.g. frequency windows), horizontal
/// reference lines.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Description of the x axis, with its unit (`frequency (Hz)`).
    pub x_label: String,
    /// Description of the y axis, with its unit.
    pub y_label: String,
    /// The data series, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Shaded vertical bands (x_lo, x_hi, rgb colour), drawn behind the
    /// series, light (alpha 0.2). The ends may be given in either order.
    pub bands: Vec<(f64, f64, (u8, u8, u8))>,
    /// Legend text of the bands, in the order of `bands` (after the
    /// series' entries, each with a swatch of its band's shade); a band
    /// without a label, or with an empty one, has no entry.
    pub band_labels: Vec<String>,
    /// Horizontal dotted reference lines at these y values (e.g. y = 0, a
    /// target frequency), with an optional label (empty for none) written
    /// above the line's left end.
    pub hlines: Vec<(f64, String)>,
    /// Fixed x range (lo, hi), lo < hi; `None` = from the data (points with
    /// their error bars, and bands) with 5 % margin.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (lo, hi), lo < hi; `None` = from the data (points with
    /// their error bars inside the x range, and hlines) with 5 % margin.
    pub y_range: Option<(f64, f64)>,
}

/// Draws `chart` to `file`, 900 x 600 px unless `file` asks another size, with a legend in the upper right
/// corner of the series with a non-empty label.
///
/// Series are drawn in order over the shaded bands and the reference
/// lines: [`SeriesStyle::Markers`] as circles of radius 4 px,
/// [`SeriesStyle::Line`] and [`SeriesStyle::Dashed`] as polylines 2 px wide
/// (a lone point as a dot); error bars, of any style, as lines with short
/// caps. Anything outside fixed ranges is clipped. Tick labels have the same
/// number of decimals along an axis, or exponent notation when that would
/// make them long.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document. The file is written atomically.
///
/// # Errors
/// [`Error::InvalidInput`] if there is nothing to draw (no series with
/// points), an error-bar vector is neither empty nor one per point or has a
/// negative entry, a fixed range is empty or reversed, or the data span too
/// wide a range to draw; [`Error::NonFinite`] if a coordinate, error bar,
/// band edge, reference line or range end is NaN or infinite; nothing is
/// written in these cases. [`Error::Io`] if rendering or writing fails.
pub fn xy_chart<'a>(file: impl Into<PictureFile<'a>>, chart: &Chart) -> Result<()> {
    let figure = Figure::chart(chart)?;
    write_picture(file.into(), &figure)
}

impl<'a> Figure<'a> {
    /// Checks `c` and works out its ranges.
    pub(super) fn chart(c: &'a Chart) -> Result<Figure<'a>> {
        check_chart(c)?;
        let x = match c.x_range {
            Some((lo, hi)) => lo..hi,
            None => data_x_range(c)?,
        };
        let y = match c.y_range {
            Some((lo, hi)) => lo..hi,
            None => data_y_range(c, &x)?,
        };
        Ok(Figure {
            title: &c.title,
            x_label: &c.x_label,
            y_label: &c.y_label,
            series: &c.series,
            bands: c
                .bands
                .iter()
                .map(|&(a, b, colour)| (a.min(b), a.max(b), rgb(colour)))
                .collect(),
            hlines: &c.hlines,
            bars: Vec::new(),
            vlines: Vec::new(),
            x,
            y,
            y_auto: c.y_range.is_none(),
            y_counts: false,
            legend_below: false,
            legend: chart_legend(c),
        })
    }
}

/// The half-width of error bar `i` of `bars`, 0 without error bars.
pub(super) fn half_width(bars: &[f64], i: usize) -> f64 {
    bars.get(i).copied().unwrap_or(0.0)
}

/// The x range from the data: the points with their error bars, and the
/// bands, with a margin.
fn data_x_range(c: &Chart) -> Result<Range<f64>> {
    let points = c
        .series
        .iter()
        .flat_map(|s| (s.points.iter().enumerate()).map(|(i, p)| (p.0, half_width(&s.x_err, i))));
    let bands = c.bands.iter().flat_map(|b| [(b.0, 0.0), (b.1, 0.0)]);
    padded(
        "x",
        extent(points.chain(bands)).expect("checked: some point"),
    )
}

/// The y range from the data: the points with their error bars that show
/// in the x range `x` (all points if none does), and the reference lines,
/// with a margin.
fn data_y_range(c: &Chart, x: &Range<f64>) -> Result<Range<f64>> {
    // Only points that show in the x range set the y range.
    let shown = |only_in_x: bool| {
        c.series
            .iter()
            .flat_map(move |s| {
                s.points.iter().enumerate().filter_map(move |(i, p)| {
                    let xe = half_width(&s.x_err, i);
                    let inside = p.0 + xe >= x.start && p.0 - xe <= x.end;
                    (inside || !only_in_x).then(|| (p.1, half_width(&s.y_err, i)))
                })
            })
            .chain(c.hlines.iter().map(|h| (h.0, 0.0)))
    };
    let span = extent(shown(true)).or_else(|| extent(shown(false)));
    padded("y", span.expect("checked: some point"))
}

/// The legend entries of the series with a label and points, in order,
/// then those of the labelled bands.
fn chart_legend(c: &Chart) -> Vec<(String, Sample)> {
    let bands = c
        .bands
        .iter()
        .zip(&c.band_labels)
        .filter(|(_, label)| !label.is_empty())
        .map(|(b, label)| (label.clone(), Sample::Shade(rgb(b.2))));
    c.series
        .iter()
        .filter(|s| !s.label.is_empty() && !s.points.is_empty())
        .map(|s| {
            let colour = rgb(s.colour);
            let sample = match s.style {
                SeriesStyle::Line => Sample::Line(colour),
                SeriesStyle::Dashed => Sample::Dashed(colour),
                SeriesStyle::Markers => Sample::Marker(colour, !s.y_err.is_empty()),
            };
            (s.label.clone(), sample)
        })
        .chain(bands)
        .collect()
}

/// `Error::InvalidInput` for a chart.
fn invalid(message: String) -> Error {
    Error::InvalidInput {
        name: "chart".to_string(),
        message,
    }
}

/// Checks everything the chart's documentation promises to refuse.
fn check_chart(c: &Chart) -> Result<()> {
    if c.series.iter().all(|s| s.points.is_empty()) {
        return Err(invalid(format!(
            "nothing to draw: none of the {} series has points",
            c.series.len()
        )));
    }
    for (k, s) in c.series.iter().enumerate() {
        check_series(k, s)?;
    }
    for (k, &(lo, hi, _)) in c.bands.iter().enumerate() {
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "band edge".to_string(),
                context: format!("band {} ({lo}, {hi})", k + 1),
            });
        }
    }
    for (k, (v, label)) in c.hlines.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: "reference line".to_string(),
                context: format!("line {} ('{label}') at y = {v}", k + 1),
            });
        }
    }
    for (axis, range) in [("x_range", c.x_range), ("y_range", c.y_range)] {
        if let Some((lo, hi)) = range {
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(Error::NonFinite {
                    quantity: format!("chart {axis}"),
                    context: format!("({lo}, {hi})"),
                });
            }
            if lo >= hi {
                return Err(invalid(format!(
                    "{axis} ({lo}, {hi}) is empty or reversed: expected lo < hi"
                )));
            }
        }
    }
    Ok(())
}

/// Checks series `k` (from 0): finite points, and error bars that are
/// none or one per point, finite and not negative.
fn check_series(k: usize, s: &Series) -> Result<()> {
    let which = format!("series {} ('{}')", k + 1, s.label);
    for (i, &(x, y)) in s.points.iter().enumerate() {
        if !(x.is_finite() && y.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "chart point".to_string(),
                context: format!("{which}, point {} ({x}, {y})", i + 1),
            });
        }
    }
    for (axis, err) in [("x", &s.x_err), ("y", &s.y_err)] {
        if !err.is_empty() && err.len() != s.points.len() {
            return Err(invalid(format!(
                "{which}: {} {axis} error bars for {} points (give none or one per point)",
                err.len(),
                s.points.len()
            )));
        }
        for (i, &e) in err.iter().enumerate() {
            if !e.is_finite() {
                return Err(Error::NonFinite {
                    quantity: format!("{axis} error bar"),
                    context: format!("{which}, point {} ({e})", i + 1),
                });
            }
            if e < 0.0 {
                return Err(invalid(format!(
                    "{which}: {axis} error bar {e} of point {} is negative",
                    i + 1
                )));
            }
        }
    }
    Ok(())
}
