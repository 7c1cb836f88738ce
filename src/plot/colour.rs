//! Colour scales: interpolation between colour stops, and the colour bar
//! that shows a scale beside a heatmap or a strobe.

use super::render::{DrawResult, msg};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The colour at `c` of a scale given as stops `(c, rgb)` with increasing
/// `c`, linearly interpolated and clamped to the end stops.
pub(super) fn ramp(stops: &[(f64, (u8, u8, u8))], c: f64) -> RGBColor {
    let i = stops
        .windows(2)
        .position(|w| c <= w[1].0)
        .unwrap_or(stops.len() - 2);
    let ((c0, a), (c1, b)) = (stops[i], stops[i + 1]);
    let t = ((c - c0) / (c1 - c0)).clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Fills the colour bar `[(x0, y0), (x1, y1)]` (backend pixels, `y0` at
/// the top) with `colour(t)`, `t` from 1 at the top to 0 at the bottom,
/// merging rows of equal colour, and outlines it in black.
pub(super) fn draw_colour_bar<DB: DrawingBackend>(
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
