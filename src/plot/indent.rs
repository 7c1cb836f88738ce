//! The load-displacement curve of a nanoindentation with its fitted
//! unloading law, the unloading tangent and the contact depth.

use super::axes::{AXIS_TICKS, TickLabels, draw_axes, draw_legend};
use super::render::{DrawResult, Picture, PictureFile, msg, titled, write_picture};
use crate::data::indent::IndentResult;
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

/// Size of the picture in pixels (width, height).
const SIZE: (u32, u32) = (800, 600);
/// Points along the drawn fitted law.
const FIT_SAMPLES: usize = 200;
/// The fitted law is drawn down to this fraction of the maximum load.
const FIT_FLOOR: f64 = 0.2;
/// Metres to nanometres.
const NM: f64 = 1e9;
/// Newtons to micronewtons.
const UN: f64 = 1e6;
/// The fitted law's colour.
const FIT_RED: RGBColor = RGBColor(200, 30, 30);
/// The measured curve's colour.
const MEASURED: RGBColor = RGBColor(40, 70, 160);

/// Draws a load-displacement curve to `path`: depths `depth_m` (m) and
/// loads `load_n` (N), plotted in nm and uN, with the result of its
/// analysis on top: the fitted unloading law `P = alpha (h - h_f)^m` (thick
/// red, from the depth where it reaches 20 % of the maximum load up to the
/// maximum depth), the unloading tangent of slope `S` through
/// `(h_max, P_max)` down to zero load (dashed) and the contact depth `h_c`
/// (vertical dotted line), with a legend.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document, both 800 x 600 px unless `file` asks
/// another size ([`crate::plot::PictureSize`]). The file is written
/// atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a depth, load or value of `result` is NaN or
/// infinite (nothing is written); [`Error::InvalidInput`] if the lengths of
/// `depth_m` and `load_n` differ or there are fewer than 2 points, or the
/// result has no positive maximum load or stiffness; [`Error::Io`] if
/// rendering or writing fails.
pub fn indentation_curve<'a>(
    file: impl Into<PictureFile<'a>>,
    depth_m: &[f64],
    load_n: &[f64],
    result: &IndentResult,
    title: &str,
) -> Result<()> {
    let curve = Curve::new(depth_m, load_n, result, title)?;
    write_picture(file.into(), &curve)
}

/// A curve and its analysis, checked and converted to nm and uN.
struct Curve {
    /// The measured points (nm, uN).
    points: Vec<(f64, f64)>,
    /// The fitted law over the fitted range (nm, uN).
    fit: Vec<(f64, f64)>,
    /// The fit exponent `m`.
    m: f64,
    /// The tangent from `(h_max, P_max)` down to zero load (nm, uN).
    tangent: [(f64, f64); 2],
    /// Unloading stiffness (uN/nm = kN/m).
    stiffness: f64,
    /// Contact depth (nm).
    contact_depth: f64,
    /// The plotted ranges (nm, uN).
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    /// The title.
    title: String,
}

impl Curve {
    /// Checks the curve and its analysis (see [`indentation_curve`]) and
    /// works out the drawn lines and the plotted ranges in nm and uN.
    fn new(depth_m: &[f64], load_n: &[f64], r: &IndentResult, title: &str) -> Result<Curve> {
        check_points(depth_m, load_n)?;
        check_result(r)?;
        let points: Vec<(f64, f64)> = depth_m
            .iter()
            .zip(load_n)
            .map(|(&h, &p)| (h * NM, p * UN))
            .collect();
        let h_min = depth_m.iter().copied().fold(f64::INFINITY, f64::min);
        let h_top = depth_m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let p_min = load_n.iter().copied().fold(f64::INFINITY, f64::min);
        let p_top = load_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let fit = fitted_law(r, h_min);

        let h_zero = r.max_depth - r.max_load / r.stiffness;
        let tangent = [(r.max_depth * NM, r.max_load * UN), (h_zero * NM, 0.0)];
        let (x, y) = plotted_ranges((h_min, h_top), (p_min, p_top), h_zero, r);
        Ok(Curve {
            points,
            fit,
            m: r.fit.2,
            tangent,
            stiffness: r.stiffness * UN / NM,
            contact_depth: r.contact_depth * NM,
            x,
            y,
            title: title.to_string(),
        })
    }
}

/// `Error::InvalidInput` for the indentation curve.
fn invalid(message: String) -> Error {
    Error::InvalidInput {
        name: "indentation curve".to_string(),
        message,
    }
}

/// Checks that there are as many depths as loads, at least 2, all finite.
fn check_points(depth_m: &[f64], load_n: &[f64]) -> Result<()> {
    if depth_m.len() != load_n.len() {
        return Err(invalid(format!(
            "{} depths but {} loads",
            depth_m.len(),
            load_n.len()
        )));
    }
    if depth_m.len() < 2 {
        return Err(invalid(format!(
            "needs at least 2 points, got {}",
            depth_m.len()
        )));
    }
    for (i, (&h, &p)) in depth_m.iter().zip(load_n).enumerate() {
        if !(h.is_finite() && p.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "depth or load".to_string(),
                context: format!("point {} (depth {h}, load {p})", i + 1),
            });
        }
    }
    Ok(())
}

/// Checks that every value of the analysis `r` is finite and its maximum
/// load and stiffness positive.
fn check_result(r: &IndentResult) -> Result<()> {
    let (alpha, h_f, m) = r.fit;
    let values = [
        ("maximum load", r.max_load),
        ("maximum depth", r.max_depth),
        ("fit alpha", alpha),
        ("fit h_f", h_f),
        ("fit m", m),
        ("stiffness", r.stiffness),
        ("contact depth", r.contact_depth),
    ];
    for (name, v) in values {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: name.to_string(),
                context: "indentation result".to_string(),
            });
        }
    }
    if r.max_load <= 0.0 || r.stiffness <= 0.0 {
        return Err(invalid(format!(
            "maximum load {:e} N and stiffness {:e} N/m must be positive",
            r.max_load, r.stiffness
        )));
    }
    Ok(())
}

/// The fitted law of `r` sampled over its fitted range (nm, uN): from the
/// depth where it reaches 20 % of the maximum load (if it does; not below
/// `h_f` or the shallowest depth `h_min`, m) up to the maximum depth.
fn fitted_law(r: &IndentResult, h_min: f64) -> Vec<(f64, f64)> {
    let (alpha, h_f, m) = r.fit;
    // The fitted range: from 20 % of the maximum load (where the law
    // reaches it, if it does) up to the maximum depth.
    let law = |h: f64| alpha * (h - h_f).max(0.0).powf(m);
    let floor_depth = if alpha > 0.0 && m > 0.0 {
        h_f + (FIT_FLOOR * r.max_load / alpha).powf(1.0 / m)
    } else {
        h_f
    };
    let h_start = if floor_depth.is_finite() {
        floor_depth
    } else {
        h_f
    }
    .max(h_f)
    .max(h_min)
    .min(r.max_depth);
    (0..=FIT_SAMPLES)
        .map(|i| {
            let h = h_start + (r.max_depth - h_start) * i as f64 / FIT_SAMPLES as f64;
            (h * NM, law(h) * UN)
        })
        .filter(|&(_, p)| p.is_finite())
        .collect()
}

/// The plotted ranges (nm, uN) for depths `(h_min, h_top)` and loads
/// `(p_min, p_top)` (m, N), the tangent's zero-load depth `h_zero` (m) and
/// the analysis `r`: from zero, or a little below the data if they go
/// below zero, to a little above everything, with room above the curve
/// for the legend.
fn plotted_ranges(
    (h_min, h_top): (f64, f64),
    (p_min, p_top): (f64, f64),
    h_zero: f64,
    r: &IndentResult,
) -> (Range<f64>, Range<f64>) {
    let x_lo = h_min.min(h_zero).min(r.contact_depth).min(0.0) * NM;
    let x_hi = h_top.max(r.max_depth).max(r.contact_depth) * NM;
    let y_lo = p_min.min(0.0) * UN;
    let y_hi = p_top.max(r.max_load) * UN;
    let pad = |lo: f64, hi: f64, below: f64, above: f64| {
        let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
        (lo - below * span)..(hi + above * span)
    };
    let x = pad(x_lo, x_hi, 0.0, 0.05);
    // Room above the curve for the legend.
    let y = pad(y_lo, y_hi, 0.0, 0.08);
    let x = if x_lo < 0.0 {
        pad(x_lo, x_hi, 0.03, 0.05)
    } else {
        x
    };
    let y = if y_lo < 0.0 {
        pad(y_lo, y_hi, 0.03, 0.08)
    } else {
        y
    };
    (x, y)
}

impl Picture for Curve {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw(root, self)
    }
}

/// A chart over linear f64 axes: depth (nm) and load (uN).
type Plot<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the whole picture on `root` (which must start at pixel (0, 0)).
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &Curve) -> DrawResult {
    root.fill(&WHITE).map_err(msg)?;
    let body = titled(root, c.title.as_str(), 22)?;
    let mut chart = ChartBuilder::on(&body)
        .margin_top(8)
        .margin_right(20)
        .margin_left(6)
        .x_label_area_size(55)
        .y_label_area_size(70)
        .build_cartesian_2d(c.x.clone(), c.y.clone())
        .map_err(msg)?;
    draw_axes(
        root,
        &mut chart,
        (c.x.clone(), c.y.clone()),
        ("depth (nm)", "load (µN)"),
        AXIS_TICKS,
        TickLabels::Decimals,
    )?;
    draw_measured(&mut chart, c)?;
    draw_fit(&mut chart, c)?;
    draw_tangent(&mut chart, c)?;
    draw_contact_depth(&mut chart, c)?;
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

/// The measured curve: a thin line through the points, dots on them.
fn draw_measured<'a, DB: DrawingBackend + 'a>(chart: &mut Plot<'a, DB>, c: &Curve) -> DrawResult {
    chart
        .draw_series(LineSeries::new(
            c.points.iter().copied(),
            MEASURED.stroke_width(1),
        ))
        .map_err(msg)?
        .label("measured")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (24, 0)], MEASURED.stroke_width(1))
                + Circle::new((12, 0), 2, MEASURED.filled())
        });
    chart
        .draw_series(
            c.points
                .iter()
                .map(|&p| Circle::new(p, 2, MEASURED.filled())),
        )
        .map_err(msg)?;
    Ok(())
}

/// The fitted law, thick red.
fn draw_fit<'a, DB: DrawingBackend + 'a>(chart: &mut Plot<'a, DB>, c: &Curve) -> DrawResult {
    chart
        .draw_series(LineSeries::new(
            c.fit.iter().copied(),
            FIT_RED.stroke_width(4),
        ))
        .map_err(msg)?
        .label(format!("fit P = a (h - h_f)^m, m = {:.3}", c.m))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], FIT_RED.stroke_width(4)));
    Ok(())
}

/// The unloading tangent, dashed.
fn draw_tangent<'a, DB: DrawingBackend + 'a>(chart: &mut Plot<'a, DB>, c: &Curve) -> DrawResult {
    chart
        .draw_series(DashedLineSeries::new(
            c.tangent,
            8,
            5,
            BLACK.stroke_width(2),
        ))
        .map_err(msg)?
        .label(format!("unloading stiffness S = {:.4} µN/nm", c.stiffness))
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (9, 0)], BLACK.stroke_width(2))
                + PathElement::new(vec![(15, 0), (24, 0)], BLACK.stroke_width(2))
        });
    Ok(())
}

/// The contact depth, a vertical dotted line over the full height.
fn draw_contact_depth<'a, DB: DrawingBackend + 'a>(
    chart: &mut Plot<'a, DB>,
    c: &Curve,
) -> DrawResult {
    let h_c = c.contact_depth;
    chart
        .draw_series(DashedLineSeries::new(
            [(h_c, c.y.start), (h_c, c.y.end)],
            2,
            4,
            BLACK.stroke_width(2),
        ))
        .map_err(msg)?
        .label(format!("contact depth h_c = {h_c:.1} nm"))
        .legend(|(x, y)| {
            let dot = |dx: i32| Rectangle::new([(dx, -1), (dx + 2, 1)], BLACK.filled());
            EmptyElement::at((x, y)) + dot(1) + dot(6) + dot(11) + dot(16) + dot(21)
        });
    Ok(())
}
