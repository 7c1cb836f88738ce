//! The windings on the field map: their cross-sections clipped to the
//! map, outlined in black, with the coil names beside them.

use super::map::{MapPicture, invalid};
use crate::error::{Error, Result};
use crate::magnet::map::{FieldMap, Rect};
use crate::plot::render::{DrawResult, FONT, msg};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A rectangle in backend pixels `(x0, y0, x1, y1)`, `(x0, y0)` its upper
/// left corner.
pub(super) type PixelBox = (i32, i32, i32, i32);

/// The winding cross-sections of `map` in mm, checked and clipped to the
/// map's extent `(ue0, ue1)` x `(ve0, ve1)` (mm), with their coil names;
/// those wholly outside are left out.
pub(super) fn clip_windings(
    map: &FieldMap,
    (ue0, ue1): (f64, f64),
    (ve0, ve1): (f64, f64),
) -> Result<Vec<(String, Rect)>> {
    let mut windings = Vec::new();
    for (name, r) in &map.windings {
        let corners = [r.0, r.1, r.2, r.3];
        if corners.iter().any(|c| !c.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "winding corner".to_string(),
                context: format!("coil {name} of the field map"),
            });
        }
        if r.0 > r.2 || r.1 > r.3 {
            return Err(invalid(format!(
                "winding of coil {name}: corners ({}, {}) and ({}, {}) are not ordered",
                r.0, r.1, r.2, r.3
            )));
        }
        let r = (
            (r.0 * 1e3).max(ue0),
            (r.1 * 1e3).max(ve0),
            (r.2 * 1e3).min(ue1),
            (r.3 * 1e3).min(ve1),
        );
        if r.0 < r.2 && r.1 < r.3 {
            windings.push((name.clone(), r));
        }
    }
    Ok(windings)
}

/// The cross-section `r` (mm) in backend pixels of `chart`.
pub(super) fn pixel_box<DB: DrawingBackend, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    r: &Rect,
) -> PixelBox
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let (x0, y0) = chart.backend_coord(&(r.0, r.3));
    let (x1, y1) = chart.backend_coord(&(r.2, r.1));
    (x0, y0, x1, y1)
}

impl MapPicture {
    /// Outlines the windings in black and writes the coil names beside
    /// them, outside each cross-section on its side away from the centre
    /// (inside the plot area), on a pale box so that they read over any
    /// colour.
    pub(super) fn draw_windings<DB: DrawingBackend, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> DrawResult
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let (u0, u1, v0, v1) = self.extent();
        let (ax0, ay0) = chart.backend_coord(&(u0, v1));
        let (ax1, ay1) = chart.backend_coord(&(u1, v0));
        let style = TextStyle::from((FONT, 18).into_font()).color(&BLACK);
        for (_, r) in &self.windings {
            let (x0, y0, x1, y1) = pixel_box(chart, r);
            // A closed path rather than a rectangle: the SVG backend
            // ignores the stroke width of rectangles.
            root.draw(&PathElement::new(
                vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
                BLACK.stroke_width(2),
            ))
            .map_err(msg)?;
        }
        for (name, r) in &self.windings {
            let (tw, th) = root.estimate_text_size(name, &style).map_err(msg)?;
            let (tw, th) = (tw as i32, th as i32);
            let (lx, ly) = label_position(r, pixel_box(chart, r), (tw, th), (ax0, ay0, ax1, ay1));
            root.draw(&Rectangle::new(
                [(lx - 3, ly - 2), (lx + tw + 3, ly + th + 2)],
                WHITE.mix(0.8).filled(),
            ))
            .map_err(msg)?;
            root.draw_text(name, &style.pos(Pos::new(HPos::Left, VPos::Top)), (lx, ly))
                .map_err(msg)?;
        }
        Ok(())
    }
}

/// The upper left corner (px) of the name, `tw` x `th` px, of the winding
/// `r` (mm), drawn at `(x0, y0, x1, y1)` on a plot area `(ax0, ay0, ax1,
/// ay1)`: beside the cross-section on its side away from the centre (above
/// or below one long along u, left or right of one long along v), on the
/// other side if that leaves the plot area, and kept inside it.
fn label_position(
    r: &Rect,
    (x0, y0, x1, y1): PixelBox,
    (tw, th): (i32, i32),
    (ax0, ay0, ax1, ay1): PixelBox,
) -> (i32, i32) {
    let gap = 5;
    let (cx, cy) = ((x0 + x1) / 2, (y0 + y1) / 2);
    // Long along u: above or below; long along v: left or right.
    let (mut lx, mut ly);
    if r.2 - r.0 >= r.3 - r.1 {
        lx = cx - tw / 2;
        let above = y0 - gap - th;
        let below = y1 + gap;
        ly = if (r.1 + r.3) / 2.0 >= 0.0 {
            above
        } else {
            below
        };
        if ly < ay0 || ly + th > ay1 {
            ly = if ly == above { below } else { above };
        }
    } else {
        ly = cy - th / 2;
        let right_side = x1 + gap;
        let left_side = x0 - gap - tw;
        lx = if (r.0 + r.2) / 2.0 >= 0.0 {
            right_side
        } else {
            left_side
        };
        if lx < ax0 || lx + tw > ax1 {
            lx = if lx == right_side {
                left_side
            } else {
                right_side
            };
        }
    }
    lx = lx.clamp(ax0 + 2, (ax1 - tw - 2).max(ax0 + 2));
    ly = ly.clamp(ay0 + 2, (ay1 - th - 2).max(ay0 + 2));
    (lx, ly)
}
