//! Histograms: the checks of [`histogram`], the binning of the values,
//! the legend, and the drawing of the bars and the vertical marker lines.

use super::figure::{Figure, Plane, ranges, rgb};
use super::legend::Sample;
use super::range::{MARGIN, distinct, extent, padded};
use crate::error::{Error, Result};
use crate::plot::render::{DrawResult, PictureFile, msg, write_picture};
use plotters::prelude::*;

/// Most bins of a histogram.
const MAX_BINS: usize = 1000;
/// Fill of the histogram bars.
pub(super) const BAR_FILL: RGBColor = RGBColor(160, 190, 225);
/// Outline of the histogram bars.
pub(super) const BAR_EDGE: RGBColor = RGBColor(40, 70, 160);

/// A vertical marker line of a histogram: its x, its label (left out of
/// the legend if empty) and its rgb colour.
pub type Marker = (f64, String, (u8, u8, u8));

/// A value with its spread on a histogram, e.g. a measurement: a line at
/// `value` over a band shaded from `value - sd` to `value + sd`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// The value, in the units of the x axis.
    pub value: f64,
    /// Its standard deviation, >= 0, in the units of the x axis.
    pub sd: f64,
    /// Its legend label (e.g. `measured 5.4 ± 0.7 Hz`).
    pub label: String,
    /// Its rgb colour.
    pub colour: (u8, u8, u8),
}

/// Draws a histogram of `values` to `file`, 900 x 600 px unless `file`
/// asks another size: `bins` equal bins
/// (1 to 1000) over [min, max] of the values (the maximum falls in the last
/// bin; a single distinct value gets one bin of width 1 % of |value|, or 1
/// for zero), outlined bars, counts on the y axis, and vertical marker
/// lines `markers` (x, label, rgb), e.g. mean, 5 % and 95 % quantiles, a
/// measured value. The legend, below the plot so that it covers no data,
/// gives the number of values and bins and the markers with a non-empty
/// label.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document. The file is written atomically.
/// [`Histogram`] adds lines that do not widen the x range and notes.
///
/// # Errors
/// [`Error::InvalidInput`] if `values` is empty, `bins` is out of range or
/// the values span too wide a range to draw; [`Error::NonFinite`] if a value
/// or a marker's x is NaN or infinite; nothing is written in these cases.
/// [`Error::Io`] if rendering or writing fails.
pub fn histogram<'a>(
    file: impl Into<PictureFile<'a>>,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
    markers: &[Marker],
) -> Result<()> {
    let h = Histogram {
        title: title.to_string(),
        x_label: x_label.to_string(),
        bins,
        markers: markers.to_vec(),
        ..Histogram::default()
    };
    h.write(file, values)
}

/// A histogram as [`histogram`] draws it, with three additions: `spreads`,
/// values drawn with their ± sd band, `edges`, marker lines that do not
/// widen the x range, and `notes`, lines of text at the end of the legend.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Histogram {
    /// Title above the plot.
    pub title: String,
    /// Description of the x axis.
    pub x_label: String,
    /// Number of equal bins, 1 to 1000.
    pub bins: usize,
    /// Vertical marker lines; the x range holds the values and all of them.
    pub markers: Vec<Marker>,
    /// Values with their ± sd bands (listed after the markers); the x
    /// range holds the bands.
    pub spreads: Vec<Spread>,
    /// Vertical lines drawn, and listed in the legend, only if they fall
    /// inside the x range that the values and `markers` set (e.g. the lower
    /// edge of a band that reaches far below the values).
    pub edges: Vec<Marker>,
    /// Lines of text after the legend's entries, with nothing drawn before
    /// them (e.g. counts of values left out).
    pub notes: Vec<String>,
}

impl Histogram {
    /// Draws the histogram of `values` to `path`, as [`histogram`] does
    /// (same format, checks and errors; an edge's x must be finite too).
    pub fn write<'a>(&self, file: impl Into<PictureFile<'a>>, values: &[f64]) -> Result<()> {
        let figure = Figure::histogram(self, values)?;
        write_picture(file.into(), &figure)
    }
}

/// One histogram bar: its x interval and count.
pub(super) struct Bar {
    /// Left edge.
    pub(super) lo: f64,
    /// Right edge.
    pub(super) hi: f64,
    /// Number of values in the bin.
    pub(super) count: usize,
}

impl<'a> Figure<'a> {
    /// Checks the input of a histogram and bins the values.
    pub(super) fn histogram(h: &'a Histogram, values: &[f64]) -> Result<Figure<'a>> {
        check_histogram(values, h.bins, h.markers.iter().chain(&h.edges))?;
        check_spreads(&h.spreads)?;
        let bars = bin(values, h.bins)?;
        let edges = [bars[0].lo, bars[bars.len() - 1].hi];
        let spread_ends = h
            .spreads
            .iter()
            .flat_map(|s| [s.value - s.sd, s.value + s.sd]);
        let x_span = extent(
            edges
                .into_iter()
                .chain(h.markers.iter().map(|m| m.0))
                .chain(spread_ends)
                .map(|x| (x, 0.0)),
        )
        .expect("two edges");
        let x = padded("x", x_span)?;
        let mut vlines = h.markers.clone();
        vlines.extend(h.spreads.iter().map(|s| (s.value, String::new(), s.colour)));
        let edges: Vec<Marker> = h
            .edges
            .iter()
            .filter(|m| x.contains(&m.0))
            .cloned()
            .collect();
        vlines.extend(edges.iter().cloned());
        let top = bars.iter().map(|b| b.count).max().unwrap_or(0) as f64;
        let legend = histogram_legend(values.len(), bars.len(), h, &edges);
        Ok(Figure {
            title: &h.title,
            x_label: &h.x_label,
            y_label: "count",
            series: &[],
            bands: h
                .spreads
                .iter()
                .map(|s| (s.value - s.sd, s.value + s.sd, rgb(s.colour)))
                .collect(),
            hlines: &[],
            bars,
            vlines,
            x,
            y: 0.0..top * (1.0 + MARGIN),
            y_auto: true,
            y_counts: true,
            legend_below: true,
            legend,
        })
    }

    /// The histogram bars, filled and outlined.
    pub(super) fn draw_bars<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
        let bars = self.bars.iter().filter(|b| b.count > 0);
        let corners = |b: &Bar| [(b.lo, 0.0), (b.hi, b.count as f64)];
        chart
            .draw_series(
                bars.clone()
                    .map(|b| Rectangle::new(corners(b), BAR_FILL.filled())),
            )
            .map_err(msg)?;
        chart
            .draw_series(bars.map(|b| Rectangle::new(corners(b), BAR_EDGE.stroke_width(1))))
            .map_err(msg)?;
        Ok(())
    }

    /// The histogram's vertical marker lines, over the full height.
    pub(super) fn draw_vlines<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
        let (x, y) = ranges(chart);
        for &(v, _, colour) in self
            .vlines
            .iter()
            .filter(|m| (x.start..=x.end).contains(&m.0))
        {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    [(v, y.start), (v, y.end)],
                    rgb(colour).stroke_width(2),
                )))
                .map_err(msg)?;
        }
        Ok(())
    }
}

/// `Error::InvalidInput` for a histogram.
fn invalid(message: String) -> Error {
    Error::InvalidInput {
        name: "histogram".to_string(),
        message,
    }
}

/// Checks everything the histogram's documentation promises to refuse,
/// but for the span of the values (see [`bin`]).
fn check_histogram<'m>(
    values: &[f64],
    bins: usize,
    markers: impl Iterator<Item = &'m Marker>,
) -> Result<()> {
    if values.is_empty() {
        return Err(invalid("no values to count".to_string()));
    }
    if !(1..=MAX_BINS).contains(&bins) {
        return Err(invalid(format!("bins = {bins}: expected 1 to {MAX_BINS}")));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(Error::NonFinite {
            quantity: "histogram value".to_string(),
            context: format!("value {} ({})", i + 1, values[i]),
        });
    }
    for (k, (x, label, _)) in markers.enumerate() {
        if !x.is_finite() {
            return Err(Error::NonFinite {
                quantity: "histogram marker".to_string(),
                context: format!("marker {} ('{label}') at x = {x}", k + 1),
            });
        }
    }
    Ok(())
}

/// Checks that every spread has a finite value and a finite sd >= 0.
fn check_spreads(spreads: &[Spread]) -> Result<()> {
    for (k, s) in spreads.iter().enumerate() {
        if !(s.value.is_finite() && s.sd.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "histogram spread".to_string(),
                context: format!("spread {} ('{}'): {} ± {}", k + 1, s.label, s.value, s.sd),
            });
        }
        if s.sd < 0.0 {
            return Err(invalid(format!(
                "spread {} ('{}') has sd {} < 0",
                k + 1,
                s.label,
                s.sd
            )));
        }
    }
    Ok(())
}

/// The bars of a histogram of the (finite, at least one) `values`: `bins`
/// equal bins over [min, max], the maximum in the last one; a single
/// distinct value gets one bin of width 1 % of |value|, or 1 for zero.
/// An error if the values span too wide a range to draw.
fn bin(values: &[f64], bins: usize) -> Result<Vec<Bar>> {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = hi - lo;
    if !span.is_finite() {
        return Err(invalid(format!(
            "the values span [{lo:e}, {hi:e}], too wide a range to draw"
        )));
    }
    if !distinct(lo, hi) {
        let w = if lo != 0.0 { 0.01 * lo.abs() } else { 1.0 };
        return Ok(vec![Bar {
            lo: lo - w / 2.0,
            hi: lo + w / 2.0,
            count: values.len(),
        }]);
    }
    let mut counts = vec![0usize; bins];
    for &v in values {
        // The maximum belongs to the last bin.
        let i = ((v - lo) / span * bins as f64).floor() as usize;
        counts[i.min(bins - 1)] += 1;
    }
    let edge = |i: usize| {
        if i == bins {
            hi
        } else {
            lo + span * i as f64 / bins as f64
        }
    };
    Ok(counts
        .iter()
        .enumerate()
        .map(|(i, &count)| Bar {
            lo: edge(i),
            hi: edge(i + 1),
            count,
        })
        .collect())
}

/// The legend of a histogram `h` of `n_values` values in `n_bins` bins:
/// the counts, the markers with a non-empty label, the spreads, the
/// `edges` inside the x range, then the notes.
fn histogram_legend(
    n_values: usize,
    n_bins: usize,
    h: &Histogram,
    edges: &[Marker],
) -> Vec<(String, Sample)> {
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let mut legend = vec![(
        format!("{} in {}", plural(n_values, "value"), plural(n_bins, "bin")),
        Sample::Bar,
    )];
    let labelled = |m: &&Marker| !m.1.is_empty();
    let rule = |m: &Marker| (m.1.clone(), Sample::Rule(rgb(m.2)));
    legend.extend(h.markers.iter().filter(labelled).map(rule));
    legend.extend(
        h.spreads
            .iter()
            .map(|s| (s.label.clone(), Sample::Spread(rgb(s.colour)))),
    );
    legend.extend(edges.iter().filter(labelled).map(rule));
    legend.extend(h.notes.iter().map(|n| (n.clone(), Sample::Text)));
    legend
}
