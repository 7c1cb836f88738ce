//! The field map: `|B|` over a plane as a heatmap on a logarithmic colour
//! scale, with the field's direction as arrows, the windings outlined, and
//! a colour bar.

use super::scale::{LEVELS, LogAxis, NO_FIELD, level_colour};
use super::windings::clip_windings;
use crate::error::{Error, Result};
use crate::magnet::map::{FieldMap, Rect};
use crate::plot::axes::{AXIS_TICKS, TickLabels, draw_axes};
use crate::plot::colour::draw_colour_bar;
use crate::plot::grid::{draw_cells, edges, pixel_edges};
use crate::plot::render::{DrawResult, FONT, Picture, PictureFile, msg, titled, write_picture};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Size of the field map in pixels (width, height).
const MAP_SIZE: (u32, u32) = (900, 780);
/// Width of the y label area of the map (px).
const Y_LABELS: i32 = 62;
/// Height of the x label area of the map and of the colour bar (px).
const X_LABELS: i32 = 55;
/// Margin above the map and the colour bar (px).
const TOP: i32 = 8;
/// Margin left of the map (px).
const LEFT: i32 = 6;
/// Margin right of the map (px).
const RIGHT: i32 = 14;
/// Width of the colour bar's area, labels included (px).
const BAR_WIDTH: i32 = 150;

/// Draws the field over a plane to `path`: `|B|` (mT) as a heatmap on a
/// logarithmic colour scale (viridis, with a colour bar labelled
/// "|B| (mT), log scale" at both ends, three significant digits, and at
/// round values between), the in-plane direction of the
/// field as arrows of one length on a subgrid of about 15 x 15 points
/// (a small circle where the field is normal to the plane), and the winding
/// cross-sections outlined in black with their coil names beside them.
/// Cells without a field (inside a winding) are light grey.
///
/// The axes are the plane's picture coordinates in mm, labelled from
/// [`Plane::names`](crate::magnet::map::Plane::names) (`"x (mm)"`,
/// `"y (mm)"` for the xy plane), at equal scales: the plot area of a square
/// map is square. Each grid point is a cell whose edges are the midpoints
/// between neighbouring grid values. The colour scale spans from the largest
/// `|B|` down to the smallest nonzero one, but at most three decades;
/// weaker fields take the darkest colour.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document, both 900 x 780 px unless `file` asks
/// another size ([`crate::plot::PictureSize`]). The file is written
/// atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a grid coordinate, field component or winding
/// corner is NaN or infinite (nothing is written); [`Error::InvalidInput`]
/// if a grid is empty or not strictly increasing, the number of field values
/// is not `u.len() * v.len()`, or a winding's corners are not ordered;
/// [`Error::Io`] if rendering or writing fails.
pub fn field_map<'a>(file: impl Into<PictureFile<'a>>, map: &FieldMap, title: &str) -> Result<()> {
    write_picture(file.into(), &MapPicture::new(map, title)?)
}

/// A field map checked and reduced to what the picture needs (lengths in
/// mm, fields in mT).
pub(super) struct MapPicture {
    pub(super) title: String,
    /// Axis labels, `"x (mm)"`.
    pub(super) u_desc: String,
    pub(super) v_desc: String,
    /// Grid coordinates (mm).
    pub(super) u: Vec<f64>,
    pub(super) v: Vec<f64>,
    /// Cell edges (mm).
    pub(super) u_edges: Vec<f64>,
    pub(super) v_edges: Vec<f64>,
    /// Colour level of each cell (index `j * u.len() + i`), `None` without
    /// a field.
    pub(super) levels: Vec<Option<u8>>,
    /// In-plane field direction `(b_u, b_v)` of each cell, unnormalised
    /// (zero when the field is normal to the plane), `None` without a field.
    pub(super) directions: Vec<Option<(f64, f64)>>,
    /// The colour axis.
    pub(super) scale: LogAxis,
    /// Winding cross-sections (mm), clipped to the map, with coil names.
    pub(super) windings: Vec<(String, Rect)>,
}

impl MapPicture {
    /// Checks `map` (see [`field_map`]) and reduces it to mm, colour levels,
    /// in-plane directions and windings clipped to the map.
    fn new(map: &FieldMap, title: &str) -> Result<MapPicture> {
        let (nu, nv) = (map.u.len(), map.v.len());
        let u_edges = edges("field map", "u", &map.u)?;
        let v_edges = edges("field map", "v", &map.v)?;
        if nu.checked_mul(nv) != Some(map.field.len()) {
            return Err(invalid(format!(
                "{} field values do not fill a grid of {nu} x {nv} points",
                map.field.len()
            )));
        }
        let (b_min, b_max) = field_range(map)?;
        let scale = LogAxis::new(b_min, b_max);
        let levels = map
            .field
            .iter()
            .map(|b| b.map(|b| scale.level(b.norm() * 1e3)))
            .collect();
        let directions = in_plane_directions(map);
        let mm = |x: &f64| x * 1e3;
        let (u_edges, v_edges): (Vec<f64>, Vec<f64>) = (
            u_edges.iter().map(mm).collect(),
            v_edges.iter().map(mm).collect(),
        );
        let windings = clip_windings(map, (u_edges[0], u_edges[nu]), (v_edges[0], v_edges[nv]))?;
        let (un, vn) = map.plane.names();
        Ok(MapPicture {
            title: title.to_string(),
            u_desc: format!("{un} (mm)"),
            v_desc: format!("{vn} (mm)"),
            u: map.u.iter().map(mm).collect(),
            v: map.v.iter().map(mm).collect(),
            u_edges,
            v_edges,
            levels,
            directions,
            scale,
            windings,
        })
    }

    /// The map's extent `(u0, u1, v0, v1)`: the outer cell edges (mm).
    pub(super) fn extent(&self) -> Rect {
        let (u0, u1) = (self.u_edges[0], self.u_edges[self.u_edges.len() - 1]);
        let (v0, v1) = (self.v_edges[0], self.v_edges[self.v_edges.len() - 1]);
        (u0, u1, v0, v1)
    }
}

/// `Error::InvalidInput` for the field map.
pub(super) fn invalid(message: String) -> Error {
    Error::InvalidInput {
        name: "field map".to_string(),
        message,
    }
}

/// The smallest nonzero `|B|` (infinity if there is none) and the largest
/// (mT) of the map's field; an error if a field is not finite.
fn field_range(map: &FieldMap) -> Result<(f64, f64)> {
    let nu = map.u.len();
    let mut b_max = 0.0f64;
    let mut b_min = f64::INFINITY;
    for (k, b) in map.field.iter().enumerate() {
        let Some(b) = b else { continue };
        let norm = b.norm() * 1e3;
        if !(b.iter().all(|c| c.is_finite()) && norm.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "magnetic field".to_string(),
                context: format!(
                    "(u, v) = ({} mm, {} mm) of the field map",
                    map.u[k % nu] * 1e3,
                    map.v[k / nu] * 1e3
                ),
            });
        }
        b_max = b_max.max(norm);
        if norm > 0.0 {
            b_min = b_min.min(norm);
        }
    }
    Ok((b_min, b_max))
}

/// The in-plane field `(b_u, b_v)` of each cell, zero where the field is
/// normal to the plane, `None` without a field.
fn in_plane_directions(map: &FieldMap) -> Vec<Option<(f64, f64)>> {
    let (iu, iv) = map.plane.axes();
    map.field
        .iter()
        .map(|b| {
            b.map(|b| {
                let (bu, bv) = (b[iu], b[iv]);
                // Normal to the plane (to rounding): no direction.
                if bu.hypot(bv) <= 1e-9 * b.norm() {
                    (0.0, 0.0)
                } else {
                    (bu, bv)
                }
            })
        })
        .collect()
}

impl Picture for MapPicture {
    fn size(&self) -> (u32, u32) {
        MAP_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let body = titled(root, &self.title, 22)?;
        let (chart_area, bar_area) = self.layout(&body);
        self.draw_map(root, &chart_area)?;
        self.draw_scale(root, &bar_area)
    }
}

impl MapPicture {
    /// The areas of the map (with its labels) and of the colour bar on
    /// `body`: the map's plot area at equal scales on both axes (a square
    /// map has a square plot area), as large as fits, the two centred
    /// together.
    fn layout<DB: DrawingBackend>(
        &self,
        body: &DrawingArea<DB, Shift>,
    ) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
        let (bw, bh) = body.dim_in_pixel();
        let (bw, bh) = (bw as i32, bh as i32);
        let avail_w = f64::from(bw - BAR_WIDTH - Y_LABELS - LEFT - RIGHT);
        let avail_h = f64::from(bh - X_LABELS - TOP);
        let (u0, u1, v0, v1) = self.extent();
        // Equal scales on both axes: a square map has a square plot area.
        let scale = (avail_w / (u1 - u0)).min(avail_h / (v1 - v0));
        let pw = ((u1 - u0) * scale).floor().max(1.0) as i32;
        let ph = ((v1 - v0) * scale).floor().max(1.0) as i32;
        let chart_w = pw + Y_LABELS + LEFT + RIGHT;
        let chart_h = ph + X_LABELS + TOP;
        let x_off = ((bw - chart_w - BAR_WIDTH) / 2).max(0);
        let chart_area = body.clone().shrink((x_off, 0), (chart_w, chart_h));
        let bar_area = body
            .clone()
            .shrink((x_off + chart_w, 0), (BAR_WIDTH, chart_h));
        (chart_area, bar_area)
    }

    /// The map on `area`: the `|B|` cells (grey without a field), the
    /// arrows, the windings and the axes.
    fn draw_map<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult {
        let (u0, u1, v0, v1) = self.extent();
        let mut chart = ChartBuilder::on(area)
            .margin_top(TOP)
            .margin_left(LEFT)
            .margin_right(RIGHT)
            .x_label_area_size(X_LABELS)
            .y_label_area_size(Y_LABELS)
            .build_cartesian_2d(u0..u1, v0..v1)
            .map_err(msg)?;

        // |B| cells, None in grey.
        let (px, py) = pixel_edges(&chart, &self.u_edges, &self.v_edges);
        let nu = self.u.len();
        draw_cells(root, &px, &py, |i, j| {
            Some(self.levels[j * nu + i].map_or(NO_FIELD, level_colour))
        })?;
        self.draw_arrows(root, &chart, &px, &py)?;
        self.draw_windings(root, &chart)?;

        draw_axes(
            root,
            &mut chart,
            (u0..u1, v0..v1),
            (self.u_desc.as_str(), self.v_desc.as_str()),
            AXIS_TICKS,
            TickLabels::Decimals,
        )
    }

    /// The colour bar on `area`, as tall as the map's plot area, labelled
    /// at the round ticks of the colour axis.
    fn draw_scale<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult {
        let mut bar = ChartBuilder::on(area)
            .margin_top(TOP)
            .margin_left(14)
            .margin_right(6)
            .x_label_area_size(X_LABELS)
            .right_y_label_area_size(64)
            .build_cartesian_2d(0f64..1f64, self.scale.clone())
            .map_err(msg)?;
        let (bx0, by0) = bar.backend_coord(&(0.0, self.scale.b_hi()));
        let (bx1, by1) = bar.backend_coord(&(1.0, self.scale.b_lo()));
        draw_colour_bar(root, (bx0, by0), (bx1, by1), |t| {
            level_colour((t * LEVELS).round() as u8)
        })?;
        let fmt = |b: &f64| self.scale.label(*b);
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .x_labels(0)
            .y_labels(30)
            .set_all_tick_mark_size(5)
            .y_label_formatter(&fmt)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .y_desc("|B| (mT), log scale")
            .draw()
            .map_err(msg)?;
        Ok(())
    }
}
