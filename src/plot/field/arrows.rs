//! The field's direction on the map: arrows of one length on a subgrid of
//! the cells, in black or white to stand out from the cell beneath.

use super::map::MapPicture;
use super::scale::level_colour;
use super::windings::pixel_box;
use crate::plot::render::{DrawResult, msg};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

/// About this many field arrows along each axis of the map.
const ARROWS: usize = 15;

/// A winding cross-section in backend pixels `(x0, y0, x1, y1)`, as floats.
type Keepout = (f64, f64, f64, f64);

impl MapPicture {
    /// Draws the in-plane field direction as arrows of one length, centred
    /// on the points of a subgrid of about [`ARROWS`] x [`ARROWS`], black
    /// over light cells and white over dark ones; a small circle where the
    /// field is normal to the plane; nothing where there is no field or the
    /// arrow would reach into a winding.
    pub(super) fn draw_arrows<DB: DrawingBackend, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
        px: &[i32],
        py: &[i32],
    ) -> DrawResult
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let (nu, nv) = (self.u.len(), self.v.len());
        let (iu, su) = subgrid(nu);
        let (iv, sv) = subgrid(nv);
        let Some(size) = ArrowSize::new(px, py, (su, sv)) else {
            return Ok(());
        };
        // Winding cross-sections in pixels: arrows reaching into one are
        // left out rather than drawn over the outline.
        let boxes: Vec<Keepout> = self
            .windings
            .iter()
            .map(|(_, r)| {
                let (x0, y0, x1, y1) = pixel_box(chart, r);
                (f64::from(x0), f64::from(y0), f64::from(x1), f64::from(y1))
            })
            .collect();
        for &j in &iv {
            for &i in &iu {
                let k = j * nu + i;
                let (Some(direction), Some(level)) = (self.directions[k], self.levels[k]) else {
                    continue;
                };
                let ink = ink(level);
                let centre = chart.backend_coord(&(self.u[i], self.v[j]));
                draw_arrow(root, &size, centre, direction, ink, &boxes)?;
            }
        }
        Ok(())
    }
}

/// The size of the arrows (px).
struct ArrowSize {
    /// Length, tail to tip.
    length: f64,
    /// Length of the head.
    head: f64,
}

impl ArrowSize {
    /// Arrows three quarters of the pixel spacing of the subgrid, `su` and
    /// `sv` cells along the axes with cell edges `px` and `py`, but at most
    /// 40 px; `None` (no arrows) if that is under 4 px.
    fn new(px: &[i32], py: &[i32], (su, sv): (usize, usize)) -> Option<ArrowSize> {
        // Pixel spacing of the arrows along each axis.
        let cell = |p: &[i32], s: usize| {
            f64::from((p[p.len() - 1] - p[0]).abs()) / (p.len() - 1) as f64 * s as f64
        };
        let length = (0.75 * cell(px, su).min(cell(py, sv))).min(40.0);
        if length < 4.0 {
            return None;
        }
        let head = (0.35 * length).max(4.0);
        Some(ArrowSize { length, head })
    }
}

/// The colour of an arrow over a cell of colour level `level`: black over
/// light cells, white over dark ones.
fn ink(level: u8) -> RGBColor {
    let c = level_colour(level);
    let luminance = 0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2);
    if luminance > 110.0 { BLACK } else { WHITE }
}

/// Whether the pixel `(x, y)` lies in one of `boxes` (or within a pixel of
/// it).
fn in_winding(boxes: &[Keepout], (x, y): (f64, f64)) -> bool {
    boxes
        .iter()
        .any(|b| x >= b.0 - 1.0 && x <= b.2 + 1.0 && y >= b.1 - 1.0 && y <= b.3 + 1.0)
}

/// One arrow of `size` in `ink`, centred at the pixel `(cx, cy)` along the
/// in-plane field `(bu, bv)`; a small circle if that is zero; nothing if an
/// end would lie in one of `boxes`.
fn draw_arrow<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    size: &ArrowSize,
    (cx, cy): (i32, i32),
    (bu, bv): (f64, f64),
    ink: RGBColor,
    boxes: &[Keepout],
) -> DrawResult {
    let (length, head) = (size.length, size.head);
    let norm = bu.hypot(bv);
    if norm == 0.0 {
        root.draw(&Circle::new((cx, cy), 3, ink.stroke_width(1)))
            .map_err(msg)?;
        return Ok(());
    }
    // Pixel y grows downward.
    let (dx, dy) = (bu / norm, -bv / norm);
    let (cx, cy) = (f64::from(cx), f64::from(cy));
    let tail = (cx - dx * length / 2.0, cy - dy * length / 2.0);
    let tip = (cx + dx * length / 2.0, cy + dy * length / 2.0);
    if in_winding(boxes, tail) || in_winding(boxes, tip) {
        return Ok(());
    }
    let base = (tip.0 - dx * head, tip.1 - dy * head);
    let (nx, ny) = (-dy * head * 0.45, dx * head * 0.45);
    let p = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
    root.draw(&PathElement::new(
        vec![p(tail.0, tail.1), p(base.0, base.1)],
        ink.stroke_width(2),
    ))
    .map_err(msg)?;
    root.draw(&Polygon::new(
        vec![
            p(tip.0, tip.1),
            p(base.0 + nx, base.1 + ny),
            p(base.0 - nx, base.1 - ny),
        ],
        ink.filled(),
    ))
    .map_err(msg)
}

/// Indices of about [`ARROWS`] evenly spaced points of an axis of `n`
/// grid points, centred on the axis, and their spacing in grid steps.
fn subgrid(n: usize) -> (Vec<usize>, usize) {
    let step = ((n as f64 / ARROWS as f64).round() as usize).max(1);
    let count = (n / step).max(1);
    let offset = (n - 1 - (count - 1) * step) / 2;
    ((0..count).map(|k| offset + k * step).collect(), step)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arrow_subgrid_is_centred() {
        assert_eq!(subgrid(121), ((0..15).map(|k| 4 + 8 * k).collect(), 8));
        assert_eq!(subgrid(21).0.len(), 21);
        assert_eq!(subgrid(1), (vec![0], 1));
        let (idx, step) = subgrid(200);
        assert_eq!(step, 13);
        assert_eq!(idx[0] + idx[idx.len() - 1], 199 - 1);
    }
}
