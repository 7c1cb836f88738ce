//! The legend of a chart or histogram: what each entry shows before its
//! label, the legend's size as plotters lays it out, the room made above
//! the data so that it covers nothing, and its drawing.

use super::figure::{Figure, Plane};
use super::histogram::{BAR_EDGE, BAR_FILL};
use super::series::{BAND_ALPHA, CAP, MARKER_RADIUS};
use super::xy::{SeriesStyle, half_width};
use crate::plot::render::{DrawResult, FONT, msg};
use plotters::chart::SeriesAnno;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;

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

/// What a legend entry shows before its label.
pub(super) enum Sample {
    /// A solid line of this colour.
    Line(RGBColor),
    /// A dashed line of this colour.
    Dashed(RGBColor),
    /// A marker of this colour, with a vertical error bar if `true`.
    Marker(RGBColor, bool),
    /// A histogram bar.
    Bar,
    /// A swatch of a shaded band of this colour.
    Shade(RGBColor),
    /// A marker line of a histogram (drawn horizontally in the legend).
    Rule(RGBColor),
    /// A value with its ± sd band on a histogram: a rule on a shade.
    Spread(RGBColor),
    /// Nothing: a line of text.
    Text,
}

impl Figure<'_> {
    /// The size (px) of the legend as plotters lays it out, `None` if it
    /// has no entries.
    pub(super) fn legend_size(&self) -> std::result::Result<Option<(i32, i32)>, String> {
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
    pub(super) fn clear_legend(
        &self,
        y: Range<f64>,
        area: (u32, u32),
        legend: (i32, i32),
    ) -> Range<f64> {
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
        let mut top = f64::NEG_INFINITY;
        for s in self.series {
            for (i, &(x, y)) in s.points.iter().enumerate() {
                let xe = half_width(&s.x_err, i);
                if x + xe >= x_cut && x - xe <= x_end {
                    top = top.max(y + half_width(&s.y_err, i));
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

    /// The legend in the upper right corner, white behind it.
    pub(super) fn draw_legend<'b, DB: DrawingBackend + 'b>(
        &self,
        chart: &mut Plane<'b, DB>,
    ) -> DrawResult {
        for (label, sample) in &self.legend {
            let entry = chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(msg)?
                .label(label.as_str());
            show_sample(entry, sample);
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

/// Height of a row of the legend below a plot (px).
const ROW: i32 = 20;
/// Space between the columns of the legend below a plot (px).
const COLUMN_GAP: i32 = 24;

impl Figure<'_> {
    /// The height (px) of the legend below a plot on `area`, and its rows:
    /// the entries in as many columns (one or two) as fit the width.
    pub(super) fn legend_below_height<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(i32, usize), String> {
        if self.legend.is_empty() {
            return Ok((0, 0));
        }
        let n = self.legend.len();
        let column = self.legend_column(area)?;
        let room = area.dim_in_pixel().0 as i32 - 2 * LEGEND_MARGIN;
        let columns = if 2 * column + COLUMN_GAP <= room && n > 1 {
            2
        } else {
            1
        };
        let rows = n.div_ceil(columns);
        Ok((rows as i32 * ROW + 2 * LEGEND_MARGIN, rows))
    }

    /// The width (px) of a column of the legend: sample and longest label.
    fn legend_column<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<i32, String> {
        let font: TextStyle = (FONT, LEGEND_FONT).into_font().into();
        let mut widest = 0;
        for (label, _) in &self.legend {
            widest = widest.max(area.estimate_text_size(label, &font).map_err(msg)?.0 as i32);
        }
        Ok(LEGEND_SAMPLE + widest)
    }

    /// The legend in `rows` rows on `area` (below the plot), column by
    /// column, left-aligned with the plot's y axis.
    pub(super) fn draw_legend_below<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        rows: usize,
    ) -> DrawResult {
        let column = self.legend_column(area)? + COLUMN_GAP;
        // The plot area starts after the y label area (80 px) and margin.
        let left = 86;
        let font = TextStyle::from((FONT, LEGEND_FONT).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (i, (label, sample)) in self.legend.iter().enumerate() {
            let x = left + column * (i / rows.max(1)) as i32;
            let y = LEGEND_MARGIN + ROW * (i % rows.max(1)) as i32 + ROW / 2;
            draw_sample(area, (x, y), sample)?;
            area.draw(&Text::new(
                label.as_str(),
                (x + LEGEND_SAMPLE, y),
                font.clone(),
            ))
            .map_err(msg)?;
        }
        Ok(())
    }
}

/// Draws `sample` with its left end at `(x, y)` on `area`.
fn draw_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    sample: &Sample,
) -> DrawResult {
    let swatch = [(x + 2, y - 6), (x + 22, y + 6)];
    let rule = |c: RGBColor| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(2));
    match *sample {
        Sample::Bar => {
            area.draw(&Rectangle::new(swatch, BAR_FILL.filled()))
                .map_err(msg)?;
            area.draw(&Rectangle::new(swatch, BAR_EDGE.stroke_width(1)))
                .map_err(msg)
        }
        Sample::Spread(c) => {
            area.draw(&Rectangle::new(swatch, c.mix(BAND_ALPHA).filled()))
                .map_err(msg)?;
            area.draw(&rule(c)).map_err(msg)
        }
        Sample::Shade(c) => area
            .draw(&Rectangle::new(swatch, c.mix(BAND_ALPHA).filled()))
            .map_err(msg),
        Sample::Line(c) | Sample::Rule(c) | Sample::Dashed(c) | Sample::Marker(c, _) => {
            area.draw(&rule(c)).map_err(msg)
        }
        Sample::Text => Ok(()),
    }
}

/// Sets what the legend entry `entry` shows before its label.
fn show_sample<'b, DB: DrawingBackend + 'b>(entry: &mut SeriesAnno<'b, DB>, sample: &Sample) {
    let line =
        |c: RGBColor| move |(x, y)| PathElement::new([(x, y), (x + 24, y)], c.stroke_width(2));
    match *sample {
        Sample::Line(c) | Sample::Rule(c) => {
            entry.legend(line(c));
        }
        Sample::Spread(c) => {
            entry.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(2, -6), (22, 6)], c.mix(BAND_ALPHA).filled())
                    + PathElement::new([(0, 0), (24, 0)], c.stroke_width(2))
            });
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
        Sample::Text => {}
        Sample::Shade(c) => {
            entry.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(2, -6), (22, 6)], c.mix(BAND_ALPHA).filled())
                    + Rectangle::new([(2, -6), (22, 6)], c.mix(0.6).stroke_width(1))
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
