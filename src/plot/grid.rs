//! Heatmap grids: the cell edges of a grid axis, their pixel positions on
//! a chart, and the cells themselves, drawn as merged rectangles.

use super::render::{DrawResult, msg};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

/// Cell edges of a grid axis: midpoints between neighbours, half a spacing
/// beyond the ends; a single value gets a cell 1% of its size (or 0.01).
/// `input` names the input in errors (`sweep`, `field map`).
pub(super) fn edges(input: &str, name: &str, values: &[f64]) -> Result<Vec<f64>> {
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

/// The backend pixel positions of cell edges along x and y of `chart`.
pub(super) fn pixel_edges<DB: DrawingBackend, X, Y>(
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
pub(super) fn draw_cells<DB: DrawingBackend>(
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
