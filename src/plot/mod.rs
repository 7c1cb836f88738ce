//! Pictures, as SVG or PNG: the velocity map of a sweep over (ratio,
//! frequency) with the reversal curve on top ([`velocity_map`]), the
//! magnet's field over a plane ([`field_map`]) and the field at the centre
//! over one period of the drive ([`field_period`]).
//!
//! Built only with the `plot` feature (on by default through `cli`). Text
//! is set in DejaVu Sans, embedded in the crate (`data/fonts`), so the
//! pictures look the same on every machine and need no system fonts.
//!
//! The format follows the extension: `.png` (any case) gives a PNG bitmap,
//! anything else an SVG document. Files are written atomically
//! ([`crate::io::atomic_write`]): a failed render never leaves a partial
//! picture.

mod chart;
mod field;
mod indent;
mod swim;
mod velocity;

pub use chart::{Chart, Series, SeriesStyle, histogram, xy_chart};
pub use field::{field_map, field_period};
pub use indent::indentation_curve;
pub use swim::swim_strobe;
pub use velocity::{velocity_map, velocity_map_titled};

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;
use std::sync::OnceLock;

/// Font family used for all text; registered from the embedded font.
const FONT: &str = "sans-serif";
/// DejaVu Sans, embedded so that no system font is needed.
const FONT_BYTES: &[u8] = include_bytes!("../../data/fonts/DejaVuSans.ttf");
/// Largest number of tick labels on each axis of a chart.
const AXIS_TICKS: usize = 10;

/// A rendering failure inside plotters, as a message.
type DrawResult = std::result::Result<(), String>;

/// A picture that can be drawn on any plotters backend.
trait Picture {
    /// Size in pixels (width, height).
    fn size(&self) -> (u32, u32);
    /// Draws the whole picture on `root` (which starts at pixel (0, 0)).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Renders `picture` to `path`, as PNG if the extension is `png` (any case)
/// and as SVG otherwise, and writes the file atomically.
fn write_picture(path: &Path, picture: &impl Picture) -> Result<()> {
    register_font().map_err(|m| plot_error(path, m))?;
    let png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    let bytes = if png {
        render_png(path, picture)?
    } else {
        render_svg(path, picture)?.into_bytes()
    };
    crate::io::atomic_write(path, |out| {
        out.write_all(&bytes).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })
    })
}

/// Registers the embedded font with plotters, once per process.
fn register_font() -> std::result::Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err("the embedded font DejaVuSans.ttf could not be loaded".to_string())
    }
}

/// A rendering failure, reported against the output file.
fn plot_error(path: &Path, message: String) -> Error {
    Error::Io {
        path: path.to_owned(),
        source: std::io::Error::other(message),
    }
}

/// Turns any displayable error (plotters' errors) into a message.
fn msg<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Renders an SVG document in memory.
fn render_svg(path: &Path, picture: &impl Picture) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, picture.size()).into_drawing_area();
        picture.draw(&root).map_err(|m| plot_error(path, m))?;
        root.present().map_err(|e| plot_error(path, msg(e)))?;
    }
    Ok(svg)
}

/// Renders into an RGB buffer in memory and encodes it as PNG.
fn render_png(path: &Path, picture: &impl Picture) -> Result<Vec<u8>> {
    let (w, h) = picture.size();
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        picture.draw(&root).map_err(|m| plot_error(path, m))?;
        root.present().map_err(|e| plot_error(path, msg(e)))?;
    }
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| plot_error(path, msg(e)))?;
        writer
            .write_image_data(&rgb)
            .map_err(|e| plot_error(path, msg(e)))?;
    }
    Ok(bytes)
}

/// Cell edges of a grid axis: midpoints between neighbours, half a spacing
/// beyond the ends; a single value gets a cell 1% of its size (or 0.01).
/// `input` names the input in errors (`sweep`, `field map`).
fn edges(input: &str, name: &str, values: &[f64]) -> Result<Vec<f64>> {
    for (i, &v) in values.iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: format!("{name} grid value"),
                context: format!("index {i}"),
            });
        }
        if i > 0 && v <= values[i - 1] {
            return Err(Error::InvalidInput {
                name: input.to_string(),
                message: format!(
                    "{name} values must be strictly increasing ({v} follows {})",
                    values[i - 1]
                ),
            });
        }
    }
    let n = values.len();
    if n == 0 {
        return Err(Error::InvalidInput {
            name: input.to_string(),
            message: format!("no {name} values"),
        });
    }
    if n == 1 {
        let v = values[0];
        let w = if v != 0.0 { 0.01 * v.abs() } else { 0.01 };
        return Ok(vec![v - w / 2.0, v + w / 2.0]);
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(values[0] - (values[1] - values[0]) / 2.0);
    e.extend(values.windows(2).map(|w| w[0] + (w[1] - w[0]) / 2.0));
    e.push(values[n - 1] + (values[n - 1] - values[n - 2]) / 2.0);
    Ok(e)
}

/// The colour at `c` of a scale given as stops `(c, rgb)` with increasing
/// `c`, linearly interpolated and clamped to the end stops.
fn ramp(stops: &[(f64, (u8, u8, u8))], c: f64) -> RGBColor {
    let i = stops
        .windows(2)
        .position(|w| c <= w[1].0)
        .unwrap_or(stops.len() - 2);
    let ((c0, a), (c1, b)) = (stops[i], stops[i + 1]);
    let t = ((c - c0) / (c1 - c0)).clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A tick label: round values print without noise (`0.005`, `20`, `-2`).
fn tick_label(v: f64) -> String {
    let s = format!("{v}");
    if s.len() <= 8 { s } else { format!("{v:.3e}") }
}

/// The number of decimals that shows every tick of an axis exactly (up to
/// float noise), so that all labels of an axis have the same form.
fn decimals(ticks: &[f64]) -> usize {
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

/// The backend pixel positions of cell edges along x and y of `chart`.
fn pixel_edges<DB: DrawingBackend, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_edges: &[f64],
    y_edges: &[f64],
) -> (Vec<i32>, Vec<i32>)
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let px = x_edges
        .iter()
        .map(|&x| chart.backend_coord(&(x, y_edges[0])).0)
        .collect();
    let py = y_edges
        .iter()
        .map(|&y| chart.backend_coord(&(x_edges[0], y)).1)
        .collect();
    (px, py)
}

/// Draws heatmap cells in backend pixels. `px` and `py` are the pixel
/// positions of the cell edges along x and y; `colour(ix, iy)` is the
/// colour of a cell, `None` to leave it undrawn. Runs of cells of the same
/// colour along y are merged into one rectangle and cells narrower than a
/// pixel are skipped, which keeps SVG files of large grids small.
fn draw_cells<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    px: &[i32],
    py: &[i32],
    colour: impl Fn(usize, usize) -> Option<RGBColor>,
) -> DrawResult {
    let ny = py.len() - 1;
    for ix in 0..px.len() - 1 {
        let (xa, xb) = (px[ix], px[ix + 1]);
        if xa == xb {
            continue;
        }
        let mut start = 0;
        while start < ny {
            let c = colour(ix, start);
            let mut end = start + 1;
            while end < ny && colour(ix, end) == c {
                end += 1;
            }
            let (ya, yb) = (py[start], py[end]);
            if let Some(c) = c.filter(|_| ya != yb) {
                root.draw(&Rectangle::new(
                    [(xa.min(xb), ya.min(yb)), (xa.max(xb), ya.max(yb))],
                    c.filled(),
                ))
                .map_err(msg)?;
            }
            start = end;
        }
    }
    Ok(())
}

/// Labels the axes of a heatmap chart over `x` x `y` with the same number
/// of decimals on every tick, and frames its plot area.
fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> std::result::Result<(), String> {
    let x_dec = decimals(&RangedCoordf64::from(x.clone()).key_points(AXIS_TICKS));
    let y_dec = decimals(&RangedCoordf64::from(y.clone()).key_points(AXIS_TICKS));
    let x_fmt = |v: &f64| format!("{v:.x_dec$}");
    let y_fmt = |v: &f64| format!("{v:.y_dec$}");
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(AXIS_TICKS)
        .y_labels(AXIS_TICKS)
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

/// Fills the colour bar `[(x0, y0), (x1, y1)]` (backend pixels, `y0` at
/// the top) with `colour(t)`, `t` from 1 at the top to 0 at the bottom,
/// merging rows of equal colour, and outlines it in black.
fn draw_colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (x0, y0): (i32, i32),
    (x1, y1): (i32, i32),
    colour: impl Fn(f64) -> RGBColor,
) -> DrawResult {
    let height = f64::from((y1 - y0).max(1));
    let mut run_start = y0;
    let mut run_colour = None;
    for py in y0..=y1 {
        let c = (py < y1).then(|| colour(1.0 - (f64::from(py - y0) + 0.5) / height));
        if c != run_colour {
            if let Some(c) = run_colour {
                root.draw(&Rectangle::new([(x0, run_start), (x1, py)], c.filled()))
                    .map_err(msg)?;
            }
            run_start = py;
            run_colour = c;
        }
    }
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK))
        .map_err(msg)
}
