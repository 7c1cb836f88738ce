//! General pictures of measured or computed numbers: x-y charts
//! ([`xy_chart`]) with lines, dashed lines or markers with error bars,
//! shaded x-bands and horizontal reference lines; and histograms
//! ([`histogram`]) with vertical marker lines (mean, quantiles, a measured
//! value). Both are 900 x 600 px with the legend in the upper right corner.
//!
//! When the y range comes from the data, its top is raised just enough that
//! nothing under the legend is covered by it. With fixed ranges the data
//! are clipped to the plot area.

use super::axes::{AXIS_TICKS, decimals, tick_label};
use super::render::{DrawResult, FONT, Picture, msg, write_picture};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

/// Size of the pictures in pixels (width, height).
const SIZE: (u32, u32) = (900, 600);
/// Margin added on each side of a range taken from the data, as a fraction
/// of its span.
const MARGIN: f64 = 0.05;
/// Radius of a marker (px).
const MARKER_RADIUS: i32 = 4;
/// Half-length of an error bar's cap (px).
const CAP: i32 = 4;
/// Opacity of the shaded bands.
const BAND_ALPHA: f64 = 0.2;
/// Most bins of a histogram.
const MAX_BINS: usize = 1000;
/// Font size of the legend (px).
const LEGEND_FONT: u32 = 15;
/// Space between the legend's frame and its contents (px); plotters'
/// default.
const LEGEND_MARGIN: i32 = 10;
/// Width of the sample drawn before each legend label (px); plotters'
/// default.
const LEGEND_SAMPLE: i32 = 30;
/// Distance of the legend from the plot area's corner (px), fixed by
/// plotters.
const LEGEND_INSET: i32 = 5;
/// Least free space between the legend and the data below it (px).
const LEGEND_GAP: i32 = 6;
/// Colour of the reference lines and their labels.
const REFERENCE: RGBColor = RGBColor(70, 70, 70);
/// Fill of the histogram bars.
const BAR_FILL: RGBColor = RGBColor(160, 190, 225);
/// Outline of the histogram bars.
const BAR_EDGE: RGBColor = RGBColor(40, 70, 160);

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

/// Draws `chart` to `path`, 900 x 600 px, with a legend in the upper right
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
pub fn xy_chart(path: &Path, chart: &Chart) -> Result<()> {
    let figure = Figure::chart(chart)?;
    write_picture(path, &figure)
}

/// Draws a histogram of `values` to `path`, 900 x 600 px: `bins` equal bins
/// (1 to 1000) over [min, max] of the values (the maximum falls in the last
/// bin; a single distinct value gets one bin of width 1 % of |value|, or 1
/// for zero), outlined bars, counts on the y axis, and vertical marker
/// lines `markers` (x, label, rgb), e.g. mean, 5 % and 95 % quantiles, a
/// measured value. The legend in the upper right corner gives the number of
/// values and bins and the markers with a non-empty label.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document. The file is written atomically.
///
/// # Errors
/// [`Error::InvalidInput`] if `values` is empty, `bins` is out of range or
/// the values span too wide a range to draw; [`Error::NonFinite`] if a value
/// or a marker's x is NaN or infinite; nothing is written in these cases.
/// [`Error::Io`] if rendering or writing fails.
pub fn histogram(
    path: &Path,
    title: &str,
    x_label: &str,
    values: &[f64],
    bins: usize,
    markers: &[(f64, String, (u8, u8, u8))],
) -> Result<()> {
    let figure = Figure::histogram(title, x_label, values, bins, markers)?;
    write_picture(path, &figure)
}

/// One histogram bar: its x interval and count.
struct Bar {
    /// Left edge.
    lo: f64,
    /// Right edge.
    hi: f64,
    /// Number of values in the bin.
    count: usize,
}

/// What a legend entry shows before its label.
enum Sample {
    /// A solid line of this colour.
    Line(RGBColor),
    /// A dashed line of this colour.
    Dashed(RGBColor),
    /// A marker of this colour, with a vertical error bar if `true`.
    Marker(RGBColor, bool),
    /// A histogram bar.
    Bar,
    /// A marker line of a histogram (drawn horizontally in the legend).
    Rule(RGBColor),
}

/// A checked chart or histogram with its ranges, ready to draw.
struct Figure<'a> {
    /// Title above the plot.
    title: &'a str,
    /// Axis descriptions.
    x_label: &'a str,
    y_label: &'a str,
    /// The x-y series (none for a histogram).
    series: &'a [Series],
    /// Shaded x-bands, ends in order.
    bands: Vec<(f64, f64, RGBColor)>,
    /// Horizontal reference lines.
    hlines: &'a [(f64, String)],
    /// Histogram bars (none for an x-y chart).
    bars: Vec<Bar>,
    /// Vertical marker lines of a histogram.
    vlines: &'a [(f64, String, (u8, u8, u8))],
    /// The plotted x range.
    x: Range<f64>,
    /// The plotted y range, before any room is made for the legend.
    y: Range<f64>,
    /// Whether `y` came from the data (and may be raised for the legend).
    y_auto: bool,
    /// Whether y is a count (integer ticks only).
    y_counts: bool,
    /// Legend entries, in order.
    legend: Vec<(String, Sample)>,
}

impl<'a> Figure<'a> {
    /// Checks `c` and works out its ranges.
    fn chart(c: &'a Chart) -> Result<Figure<'a>> {
        check_chart(c)?;
        let err = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        let x = match c.x_range {
            Some((lo, hi)) => lo..hi,
            None => {
                let points = c.series.iter().flat_map(|s| {
                    (s.points.iter().enumerate()).map(|(i, p)| (p.0, err(&s.x_err, i)))
                });
                let bands = c.bands.iter().flat_map(|b| [(b.0, 0.0), (b.1, 0.0)]);
                padded(
                    "x",
                    extent(points.chain(bands)).expect("checked: some point"),
                )?
            }
        };
        let y = match c.y_range {
            Some((lo, hi)) => lo..hi,
            None => {
                // Only points that show in the x range set the y range.
                let shown = |only_in_x: bool| {
                    let x = &x;
                    c.series
                        .iter()
                        .flat_map(move |s| {
                            s.points.iter().enumerate().filter_map(move |(i, p)| {
                                let xe = err(&s.x_err, i);
                                let inside = p.0 + xe >= x.start && p.0 - xe <= x.end;
                                (inside || !only_in_x).then(|| (p.1, err(&s.y_err, i)))
                            })
                        })
                        .chain(c.hlines.iter().map(|h| (h.0, 0.0)))
                };
                let span = extent(shown(true)).or_else(|| extent(shown(false)));
                padded("y", span.expect("checked: some point"))?
            }
        };
        let legend = c
            .series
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
            .collect();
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
            vlines: &[],
            x,
            y,
            y_auto: c.y_range.is_none(),
            y_counts: false,
            legend,
        })
    }

    /// Checks the input of a histogram and bins the values.
    fn histogram(
        title: &'a str,
        x_label: &'a str,
        values: &[f64],
        bins: usize,
        markers: &'a [(f64, String, (u8, u8, u8))],
    ) -> Result<Figure<'a>> {
        let bad = |message: String| Error::InvalidInput {
            name: "histogram".to_string(),
            message,
        };
        if values.is_empty() {
            return Err(bad("no values to count".to_string()));
        }
        if !(1..=MAX_BINS).contains(&bins) {
            return Err(bad(format!("bins = {bins}: expected 1 to {MAX_BINS}")));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "histogram value".to_string(),
                context: format!("value {} ({})", i + 1, values[i]),
            });
        }
        for (k, (x, label, _)) in markers.iter().enumerate() {
            if !x.is_finite() {
                return Err(Error::NonFinite {
                    quantity: "histogram marker".to_string(),
                    context: format!("marker {} ('{label}') at x = {x}", k + 1),
                });
            }
        }
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let span = hi - lo;
        if !span.is_finite() {
            return Err(bad(format!(
                "the values span [{lo:e}, {hi:e}], too wide a range to draw"
            )));
        }
        let bars = if distinct(lo, hi) {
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
            counts
                .iter()
                .enumerate()
                .map(|(i, &count)| Bar {
                    lo: edge(i),
                    hi: edge(i + 1),
                    count,
                })
                .collect()
        } else {
            let w = if lo != 0.0 { 0.01 * lo.abs() } else { 1.0 };
            vec![Bar {
                lo: lo - w / 2.0,
                hi: lo + w / 2.0,
                count: values.len(),
            }]
        };
        let edges = [bars[0].lo, bars[bars.len() - 1].hi];
        let x_span = extent(
            edges
                .into_iter()
                .chain(markers.iter().map(|m| m.0))
                .map(|x| (x, 0.0)),
        )
        .expect("two edges");
        let x = padded("x", x_span)?;
        let top = bars.iter().map(|b| b.count).max().unwrap_or(0) as f64;
        let n_bins = bars.len();
        let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
        let mut legend = vec![(
            format!(
                "{} in {}",
                plural(values.len(), "value"),
                plural(n_bins, "bin")
            ),
            Sample::Bar,
        )];
        legend.extend(
            markers
                .iter()
                .filter(|m| !m.1.is_empty())
                .map(|m| (m.1.clone(), Sample::Rule(rgb(m.2)))),
        );
        Ok(Figure {
            title,
            x_label,
            y_label: "count",
            series: &[],
            bands: Vec::new(),
            hlines: &[],
            bars,
            vlines: markers,
            x,
            y: 0.0..top * (1.0 + MARGIN),
            y_auto: true,
            y_counts: true,
            legend,
        })
    }

    /// The size (px) of the legend as plotters lays it out, `None` if it
    /// has no entries.
    fn legend_size(&self) -> std::result::Result<Option<(i32, i32)>, String> {
        if self.legend.is_empty() {
            return Ok(None);
        }
        let font: TextStyle = (FONT, LEGEND_FONT).into_font().into();
        let mut text = MultiLineText::<(i32, i32), &str>::new((0, 0), &font);
        for (label, _) in &self.legend {
            text.push_line(label.as_str());
        }
        let (w, h) = text.estimate_dimension().map_err(msg)?;
        Ok(Some((
            w + LEGEND_SAMPLE + 2 * LEGEND_MARGIN,
            h + 2 * LEGEND_MARGIN,
        )))
    }

    /// The y range `y`, its top raised so that the legend, of `legend`
    /// px in the upper right corner of a plot area of `area` px, clears
    /// everything drawn beneath it.
    ///
    /// With the range [y0, y1], a value t is at the fraction
    /// (y1 - t) / (y1 - y0) of the height from the top. It clears the
    /// legend's bottom at the fraction f if y1 >= (t - f y0) / (1 - f).
    fn clear_legend(&self, y: Range<f64>, area: (u32, u32), legend: (i32, i32)) -> Range<f64> {
        let (w, h) = (f64::from(area.0.max(1)), f64::from(area.1.max(1)));
        let f = f64::from(LEGEND_INSET + legend.1 + LEGEND_GAP) / h;
        if f >= 0.6 {
            // A legend this tall cannot be cleared without squashing the data.
            return y;
        }
        let left = f64::from(area.0 as i32 - LEGEND_INSET - legend.0 - LEGEND_GAP) / w;
        let x_cut = self.x.start + (self.x.end - self.x.start) * left.max(0.0);
        match self.top_right_of(x_cut) {
            Some(t) if t > y.start => y.start..y.end.max((t - f * y.start) / (1.0 - f)),
            _ => y,
        }
    }

    /// The highest y drawn at x >= `x_cut` (inside the x range): points with
    /// their error bars, lines where they cross `x_cut`, reference lines and
    /// bars. `None` if nothing is drawn there.
    fn top_right_of(&self, x_cut: f64) -> Option<f64> {
        let x_end = self.x.end;
        let err = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        let mut top = f64::NEG_INFINITY;
        for s in self.series {
            for (i, &(x, y)) in s.points.iter().enumerate() {
                let xe = err(&s.x_err, i);
                if x + xe >= x_cut && x - xe <= x_end {
                    top = top.max(y + err(&s.y_err, i));
                }
            }
            if s.style != SeriesStyle::Markers {
                for w in s.points.windows(2) {
                    let ((xa, ya), (xb, yb)) = (w[0], w[1]);
                    if (xa - x_cut) * (xb - x_cut) < 0.0 {
                        top = top.max(ya + (yb - ya) * (x_cut - xa) / (xb - xa));
                    }
                }
            }
        }
        for &(y, _) in self.hlines {
            top = top.max(y);
        }
        for b in self.bars.iter().filter(|b| b.hi >= x_cut && b.count > 0) {
            top = top.max(b.count as f64);
        }
        top.is_finite().then_some(top)
    }

    /// Shades the bands over the full height of the plot.
    fn draw_bands<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
        let (x, y) = ranges(chart);
        for &(lo, hi, colour) in &self.bands {
            let (lo, hi) = (lo.max(x.start), hi.min(x.end));
            if lo < hi {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(lo, y.start), (hi, y.end)],
                        colour.mix(BAND_ALPHA).filled(),
                    )))
                    .map_err(msg)?;
            }
        }
        Ok(())
    }

    /// The histogram bars, filled and outlined.
    fn draw_bars<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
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

    /// The dotted reference lines inside the y range, with their labels.
    fn draw_hlines<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
        let (x, y) = ranges(chart);
        let style = TextStyle::from((FONT, 14).into_font())
            .color(&REFERENCE)
            .pos(Pos::new(HPos::Left, VPos::Bottom));
        for (v, label) in self
            .hlines
            .iter()
            .filter(|h| (y.start..=y.end).contains(&h.0))
        {
            chart
                .draw_series(DashedLineSeries::new(
                    [(x.start, *v), (x.end, *v)],
                    2,
                    4,
                    REFERENCE.stroke_width(2),
                ))
                .map_err(msg)?;
            if !label.is_empty() {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at((x.start, *v))
                            + Text::new(label.clone(), (6, -4), style.clone()),
                    ))
                    .map_err(msg)?;
            }
        }
        Ok(())
    }

    /// The histogram's vertical marker lines, over the full height.
    fn draw_vlines<DB: DrawingBackend>(&self, chart: &mut Plane<'_, DB>) -> DrawResult {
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

    /// The legend in the upper right corner, white behind it.
    fn draw_legend<'b, DB: DrawingBackend + 'b>(&self, chart: &mut Plane<'b, DB>) -> DrawResult {
        for (label, sample) in &self.legend {
            let entry = chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(msg)?
                .label(label.as_str());
            let line = |c: RGBColor| {
                move |(x, y)| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(2))
            };
            match *sample {
                Sample::Line(c) | Sample::Rule(c) => {
                    entry.legend(line(c));
                }
                Sample::Dashed(c) => {
                    entry.legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new([(0, 0), (9, 0)], c.stroke_width(2))
                            + PathElement::new([(15, 0), (24, 0)], c.stroke_width(2))
                    });
                }
                Sample::Marker(c, false) => {
                    entry.legend(move |(x, y)| Circle::new((x + 12, y), MARKER_RADIUS, c.filled()));
                }
                Sample::Marker(c, true) => {
                    entry.legend(move |(x, y)| {
                        EmptyElement::at((x + 12, y))
                            + PathElement::new([(0, -7), (0, 7)], c.stroke_width(1))
                            + PathElement::new([(-CAP, -7), (CAP, -7)], c.stroke_width(1))
                            + PathElement::new([(-CAP, 7), (CAP, 7)], c.stroke_width(1))
                            + Circle::new((0, 0), MARKER_RADIUS, c.filled())
                    });
                }
                Sample::Bar => {
                    entry.legend(|(x, y)| {
                        EmptyElement::at((x, y))
                            + Rectangle::new([(2, -6), (22, 6)], BAR_FILL.filled())
                            + Rectangle::new([(2, -6), (22, 6)], BAR_EDGE.stroke_width(1))
                    });
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(LEGEND_MARGIN)
            .legend_area_size(LEGEND_SAMPLE)
            .background_style(WHITE)
            .border_style(BLACK)
            .label_font((FONT, LEGEND_FONT))
            .draw()
            .map_err(msg)
    }
}

impl Picture for Figure<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let body = root.titled(self.title, (FONT, 22)).map_err(msg)?;
        let legend = self.legend_size()?;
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
        axes(
            root,
            &mut chart,
            (self.x.clone(), y),
            (self.x_label, self.y_label),
            y_ticks,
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
type Plane<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart over `x` x `y` on `body`, with room for the axis labels.
fn plane<DB: DrawingBackend>(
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
fn ranges<DB: DrawingBackend>(chart: &Plane<'_, DB>) -> (Range<f64>, Range<f64>) {
    (chart.x_range(), chart.y_range())
}

/// Draws one series, clipped to the plot area: error bars, then the line
/// or markers.
fn draw_series<DB: DrawingBackend>(chart: &mut Plane<'_, DB>, s: &Series) -> DrawResult {
    let (x, y) = ranges(chart);
    let colour = rgb(s.colour);
    let bar = colour.stroke_width(1);
    for (i, &(px, py)) in s.points.iter().enumerate() {
        // (error bars, direction of the bar, half of its caps in px)
        let both = [
            (&s.x_err, (1.0, 0.0), (0, CAP)),
            (&s.y_err, (0.0, 1.0), (CAP, 0)),
        ];
        for (err, (dx, dy), (cx, cy)) in both {
            let e = err.get(i).copied().unwrap_or(0.0);
            if e == 0.0 {
                continue;
            }
            let a = (px - e * dx, py - e * dy);
            let b = (px + e * dx, py + e * dy);
            let Some((t0, t1)) = clip(a, b, &x, &y) else {
                continue;
            };
            let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            chart
                .draw_series(std::iter::once(PathElement::new([at(t0), at(t1)], bar)))
                .map_err(msg)?;
            // A cap only at an end that is not clipped.
            let ends = [(t0 == 0.0, a), (t1 == 1.0, b)];
            for (_, end) in ends.into_iter().filter(|e| e.0) {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(end) + PathElement::new([(-cx, -cy), (cx, cy)], bar),
                    ))
                    .map_err(msg)?;
            }
        }
    }
    let inside = |p: &&(f64, f64)| within(**p, &x, &y);
    match s.style {
        SeriesStyle::Markers => {
            chart
                .draw_series(
                    s.points
                        .iter()
                        .filter(inside)
                        .map(|&p| Circle::new(p, MARKER_RADIUS, colour.filled())),
                )
                .map_err(msg)?;
        }
        SeriesStyle::Line | SeriesStyle::Dashed => {
            if let [p] = s.points.as_slice() {
                if inside(&p) {
                    chart
                        .draw_series(std::iter::once(Circle::new(*p, 2, colour.filled())))
                        .map_err(msg)?;
                }
            }
            for run in clipped_runs(&s.points, &x, &y) {
                let style = colour.stroke_width(2);
                if s.style == SeriesStyle::Line {
                    chart
                        .draw_series(LineSeries::new(run, style))
                        .map_err(msg)?;
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(run, 8, 5, style))
                        .map_err(msg)?;
                }
            }
        }
    }
    Ok(())
}

/// The polyline through `points` clipped to `x` x `y`, as the runs of
/// connected pieces inside.
fn clipped_runs(points: &[(f64, f64)], x: &Range<f64>, y: &Range<f64>) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    // Whether the last run ends at the previous point itself.
    let mut open = false;
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        match clip(a, b, x, y) {
            Some((t0, t1)) => {
                let at = |t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                if !(open && t0 == 0.0) {
                    runs.push(vec![if t0 == 0.0 { a } else { at(t0) }]);
                }
                let run = runs.last_mut().expect("a run was just pushed");
                if t1 == 1.0 {
                    run.push(b);
                } else {
                    run.push(at(t1));
                }
                open = t1 == 1.0;
            }
            None => open = false,
        }
    }
    runs
}

/// Whether `p` lies in the closed rectangle `x` x `y`.
fn within(p: (f64, f64), x: &Range<f64>, y: &Range<f64>) -> bool {
    (x.start..=x.end).contains(&p.0) && (y.start..=y.end).contains(&p.1)
}

/// Clips the segment from `a` to `b` to the rectangle `x` x `y`
/// (Liang-Barsky): the parameters `(t0, t1)`, 0 <= t0 <= t1 <= 1, of the
/// part inside, `None` if none is. The point at t is a + t (b - a); t0 is
/// exactly 0 and t1 exactly 1 where an end is inside.
fn clip(a: (f64, f64), b: (f64, f64), x: &Range<f64>, y: &Range<f64>) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    // Inside the boundary k if p t <= q.
    for (p, q) in [
        (-dx, a.0 - x.start),
        (dx, x.end - a.0),
        (-dy, a.1 - y.start),
        (dy, y.end - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

/// Labels the axes with `y_ticks` ticks on y (and the usual number on x),
/// all labels of an axis in the same form, and frames the plot area; as
/// the heatmaps' `draw_axes`, with exponent notation where fixed decimals
/// would make long labels.
fn axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Plane<'_, DB>,
    (x, y): (Range<f64>, Range<f64>),
    (x_desc, y_desc): (&str, &str),
    y_ticks: usize,
) -> DrawResult {
    let x_fmt = tick_format(&RangedCoordf64::from(x.clone()).key_points(AXIS_TICKS));
    let y_fmt = tick_format(&RangedCoordf64::from(y.clone()).key_points(y_ticks));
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

/// Checks everything the chart's documentation promises to refuse.
fn check_chart(c: &Chart) -> Result<()> {
    let bad = |message: String| Error::InvalidInput {
        name: "chart".to_string(),
        message,
    };
    if c.series.iter().all(|s| s.points.is_empty()) {
        return Err(bad(format!(
            "nothing to draw: none of the {} series has points",
            c.series.len()
        )));
    }
    for (k, s) in c.series.iter().enumerate() {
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
                return Err(bad(format!(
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
                    return Err(bad(format!(
                        "{which}: {axis} error bar {e} of point {} is negative",
                        i + 1
                    )));
                }
            }
        }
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
                return Err(bad(format!(
                    "{axis} ({lo}, {hi}) is empty or reversed: expected lo < hi"
                )));
            }
        }
    }
    Ok(())
}

/// The smallest interval holding `value +- half_width` for all the pairs,
/// `None` if there are none.
fn extent(pairs: impl Iterator<Item = (f64, f64)>) -> Option<(f64, f64)> {
    pairs.fold(None, |acc, (v, e)| {
        let (lo, hi) = acc.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
        Some((lo.min(v - e), hi.max(v + e)))
    })
}

/// Whether `lo < hi` by more than float noise.
fn distinct(lo: f64, hi: f64) -> bool {
    hi - lo > 1e-12 * lo.abs().max(hi.abs())
}

/// The range `[lo, hi]` widened by 5 % of its span on each side; a single
/// value (up to float noise) gets a range 10 % of its size wide (or 1 for
/// zero). `axis` names the axis in the error.
fn padded(axis: &str, (lo, hi): (f64, f64)) -> Result<Range<f64>> {
    let (a, b) = if distinct(lo, hi) {
        let m = MARGIN * (hi - lo);
        (lo - m, hi + m)
    } else {
        let mid = lo / 2.0 + hi / 2.0;
        let half = if mid != 0.0 { 0.05 * mid.abs() } else { 0.5 };
        (mid - half, mid + half)
    };
    if a.is_finite() && b.is_finite() && a < b {
        Ok(a..b)
    } else {
        Err(Error::InvalidInput {
            name: "chart".to_string(),
            message: format!("the {axis} values span [{lo:e}, {hi:e}], too wide a range to draw"),
        })
    }
}

/// A colour given as (r, g, b).
fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_inner_segments_and_cuts_crossing_ones() {
        let (x, y) = (0.0..1.0, 0.0..1.0);
        assert_eq!(clip((0.2, 0.2), (0.8, 0.8), &x, &y), Some((0.0, 1.0)));
        assert_eq!(clip((-1.0, 0.5), (3.0, 0.5), &x, &y), Some((0.25, 0.5)));
        assert_eq!(clip((2.0, 2.0), (3.0, 3.0), &x, &y), None);
        assert_eq!(clip((-1.0, 0.5), (0.5, 2.0), &x, &y), None);
        // Up, out and back in: two runs, the inner ends kept exactly.
        let points = [(0.1, 0.1), (0.5, 2.0), (0.9, 0.1), (0.95, 0.2)];
        let runs = clipped_runs(&points, &x, &y);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0][0], (0.1, 0.1));
        assert_eq!(runs[1].len(), 3);
        assert_eq!(runs[1][1..], [(0.9, 0.1), (0.95, 0.2)]);
    }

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
