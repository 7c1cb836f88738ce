//! Pictures of the magnet's field: the field over a plane of the workspace
//! ([`field_map`]) and the field at the centre over one period of the drive
//! ([`field_period`]).

use super::axes::{AXIS_TICKS, decimals, draw_axes, tick_label};
use super::colour::{draw_colour_bar, ramp};
use super::grid::{draw_cells, edges, pixel_edges};
use super::render::{DrawResult, FONT, Picture, msg, write_picture};
use crate::error::{Error, Result};
use crate::magnet::map::{FieldMap, Rect};
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

/// Size of the field map in pixels (width, height).
const MAP_SIZE: (u32, u32) = (900, 780);
/// Size of the period plot in pixels (width, height).
const PERIOD_SIZE: (u32, u32) = (900, 700);
/// About this many field arrows along each axis of the map.
const ARROWS: usize = 15;
/// Colour levels of the map: `|B|` is quantised to `LEVELS + 1` colours.
const LEVELS: f64 = 255.0;
/// The colour scale spans at most this many decades below the largest
/// `|B|`; weaker fields (near the field's zeros) take the lowest colour.
const MAX_DECADES: f64 = 3.0;
/// Colour of cells without a field (inside a winding).
const NO_FIELD: RGBColor = RGBColor(215, 215, 215);
/// The sequential colour scale (matplotlib's viridis, sampled at ten
/// points), dark purple for weak fields to yellow for strong ones.
const VIRIDIS: [(f64, (u8, u8, u8)); 10] = [
    (0.0, (68, 1, 84)),
    (1.0 / 9.0, (72, 40, 120)),
    (2.0 / 9.0, (62, 73, 137)),
    (3.0 / 9.0, (49, 104, 142)),
    (4.0 / 9.0, (38, 130, 142)),
    (5.0 / 9.0, (31, 158, 137)),
    (6.0 / 9.0, (53, 183, 121)),
    (7.0 / 9.0, (110, 206, 88)),
    (8.0 / 9.0, (181, 222, 43)),
    (1.0, (253, 231, 37)),
];

/// Draws the field over a plane to `path`: `|B|` (mT) as a heatmap on a
/// logarithmic colour scale (viridis, with a colour bar labelled
/// "|B| (mT), log scale" at round values), the in-plane direction of the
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
/// anything else an SVG document, both 900 x 780 px. The file is written
/// atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a grid coordinate, field component or winding
/// corner is NaN or infinite (nothing is written); [`Error::InvalidInput`]
/// if a grid is empty or not strictly increasing, the number of field values
/// is not `u.len() * v.len()`, or a winding's corners are not ordered;
/// [`Error::Io`] if rendering or writing fails.
pub fn field_map(path: &Path, map: &FieldMap, title: &str) -> Result<()> {
    write_picture(path, &MapPicture::new(map, title)?)
}

/// Draws the field at the centre over one period to `path`, in two panels
/// against time (s): above, the direction `phi = atan2(Bx, By)` of the
/// field (deg) as a line, with the commanded angle `commanded_rad`
/// (converted to degrees) dashed over it and a legend; below, `|B|` (mT),
/// on a range padded so that a constant magnitude is a flat line in the
/// middle of the panel.
///
/// The measured angle is unwrapped (no jumps of 360 deg) and shifted by a
/// whole number of turns to start nearest the commanded one; samples where
/// `Bx = By = 0` have no direction and are left out of the angle line.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document, both 900 x 700 px. The file is written
/// atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a time, field component or commanded angle is
/// NaN or infinite (nothing is written); [`Error::InvalidInput`] if the
/// three slices are empty or of different lengths, or the times are not
/// strictly increasing; [`Error::Io`] if rendering or writing fails.
pub fn field_period(
    path: &Path,
    times_s: &[f64],
    fields_t: &[Vector3<f64>],
    commanded_rad: &[f64],
) -> Result<()> {
    write_picture(path, &PeriodPicture::new(times_s, fields_t, commanded_rad)?)
}

/// A field map checked and reduced to what the picture needs (lengths in
/// mm, fields in mT).
struct MapPicture {
    title: String,
    /// Axis labels, `"x (mm)"`.
    u_desc: String,
    v_desc: String,
    /// Grid coordinates (mm).
    u: Vec<f64>,
    v: Vec<f64>,
    /// Cell edges (mm).
    u_edges: Vec<f64>,
    v_edges: Vec<f64>,
    /// Colour level of each cell (index `j * u.len() + i`), `None` without
    /// a field.
    levels: Vec<Option<u8>>,
    /// In-plane field direction `(b_u, b_v)` of each cell, unnormalised
    /// (zero when the field is normal to the plane), `None` without a field.
    directions: Vec<Option<(f64, f64)>>,
    /// The colour axis.
    scale: LogAxis,
    /// Winding cross-sections (mm), clipped to the map, with coil names.
    windings: Vec<(String, Rect)>,
}

impl MapPicture {
    fn new(map: &FieldMap, title: &str) -> Result<MapPicture> {
        let (nu, nv) = (map.u.len(), map.v.len());
        let bad = |message: String| Error::InvalidInput {
            name: "field map".to_string(),
            message,
        };
        let u_edges = edges("field map", "u", &map.u)?;
        let v_edges = edges("field map", "v", &map.v)?;
        if nu.checked_mul(nv) != Some(map.field.len()) {
            return Err(bad(format!(
                "{} field values do not fill a grid of {nu} x {nv} points",
                map.field.len()
            )));
        }
        let (iu, iv) = map.plane.axes();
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
        let scale = LogAxis::new(b_min, b_max);
        let levels = map
            .field
            .iter()
            .map(|b| b.map(|b| scale.level(b.norm() * 1e3)))
            .collect();
        let directions = map
            .field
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
            .collect();
        let mm = |x: &f64| x * 1e3;
        let (u_edges, v_edges): (Vec<f64>, Vec<f64>) = (
            u_edges.iter().map(mm).collect(),
            v_edges.iter().map(mm).collect(),
        );
        let (ue0, ue1) = (u_edges[0], u_edges[nu]);
        let (ve0, ve1) = (v_edges[0], v_edges[nv]);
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
                return Err(bad(format!(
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

    /// The colour of a level.
    fn colour(level: u8) -> RGBColor {
        ramp(&VIRIDIS, f64::from(level) / LEVELS)
    }
}

/// The colour axis of the field map: `|B|` (mT), logarithmic, from
/// `10^lo` to `10^hi`, with ticks at round values.
#[derive(Debug, Clone)]
struct LogAxis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl LogAxis {
    /// The axis for fields from `b_min` (the smallest nonzero one, or
    /// infinity) to `b_max` (mT): at most [`MAX_DECADES`] decades, and at
    /// least a decade centred on a field that is the same everywhere.
    fn new(b_min: f64, b_max: f64) -> LogAxis {
        let (lo, hi) = if b_max > 0.0 && b_min.is_finite() {
            let hi = b_max.log10();
            let lo = b_min.log10().max(hi - MAX_DECADES);
            if hi - lo < 1.0 {
                let mid = (hi + lo) / 2.0;
                (mid - 0.5, mid + 0.5)
            } else {
                (lo, hi)
            }
        } else {
            // No field at all: an arbitrary decade.
            (0.0, 1.0)
        };
        LogAxis {
            lo,
            hi,
            ticks: log_ticks(lo, hi),
        }
    }

    /// Position of `b` (mT) on the axis, in `[0, 1]`.
    fn fraction(&self, b: f64) -> f64 {
        if b > 0.0 {
            ((b.log10() - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Quantised colour level of `b` (mT).
    fn level(&self, b: f64) -> u8 {
        (self.fraction(b) * LEVELS).round() as u8
    }

    fn b_lo(&self) -> f64 {
        10f64.powf(self.lo)
    }

    fn b_hi(&self) -> f64 {
        10f64.powf(self.hi)
    }
}

impl Ranged for LogAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        limit.0 + (f64::from(limit.1 - limit.0) * self.fraction(*value)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.b_lo()..self.b_hi()
    }
}

/// Round ticks for a logarithmic axis from `10^lo` to `10^hi`: every
/// integer times a power of ten over less than half a decade, 1, 2 and 5
/// over up to four decades, powers of ten above (every other one beyond
/// eight decades).
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let mantissas: &[f64] = if span < 0.5 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else if span <= 4.0 + 1e-9 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let step = if span > 8.0 { 2 } else { 1 };
    let (k0, k1) = (lo.floor() as i32, hi.ceil() as i32);
    let mut ticks = Vec::new();
    for k in (k0..=k1).filter(|k| (k - k0) % step == 0) {
        for &m in mantissas {
            // Divide by a power of ten for negative exponents: 5 / 10^3 is
            // exactly 0.005 when printed, 5 * 10^-3 is not.
            let v = if k >= 0 {
                m * 10f64.powi(k)
            } else {
                m / 10f64.powi(-k)
            };
            let l = v.log10();
            if l >= lo - 1e-9 && l <= hi + 1e-9 {
                ticks.push(v);
            }
        }
    }
    ticks
}

impl Picture for MapPicture {
    fn size(&self) -> (u32, u32) {
        MAP_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let body = root.titled(&self.title, (FONT, 22)).map_err(msg)?;
        let (bw, bh) = body.dim_in_pixel();
        let (bw, bh) = (bw as i32, bh as i32);

        // Room around the plot area: label areas and margins.
        let (y_labels, x_labels, top, left, right) = (62, 55, 8, 6, 14);
        let bar_width = 150;
        let avail_w = f64::from(bw - bar_width - y_labels - left - right);
        let avail_h = f64::from(bh - x_labels - top);
        let (u0, u1) = (self.u_edges[0], self.u_edges[self.u_edges.len() - 1]);
        let (v0, v1) = (self.v_edges[0], self.v_edges[self.v_edges.len() - 1]);
        // Equal scales on both axes: a square map has a square plot area.
        let scale = (avail_w / (u1 - u0)).min(avail_h / (v1 - v0));
        let pw = ((u1 - u0) * scale).floor().max(1.0) as i32;
        let ph = ((v1 - v0) * scale).floor().max(1.0) as i32;
        let chart_w = pw + y_labels + left + right;
        let chart_h = ph + x_labels + top;
        let x_off = ((bw - chart_w - bar_width) / 2).max(0);
        let chart_area = body.clone().shrink((x_off, 0), (chart_w, chart_h));
        let bar_area = body
            .clone()
            .shrink((x_off + chart_w, 0), (bar_width, chart_h));

        let mut chart = ChartBuilder::on(&chart_area)
            .margin_top(top)
            .margin_left(left)
            .margin_right(right)
            .x_label_area_size(x_labels)
            .y_label_area_size(y_labels)
            .build_cartesian_2d(u0..u1, v0..v1)
            .map_err(msg)?;

        // |B| cells, None in grey.
        let (px, py) = pixel_edges(&chart, &self.u_edges, &self.v_edges);
        let nu = self.u.len();
        draw_cells(root, &px, &py, |i, j| {
            Some(self.levels[j * nu + i].map_or(NO_FIELD, MapPicture::colour))
        })?;
        self.draw_arrows(root, &chart, &px, &py)?;
        self.draw_windings(root, &chart)?;

        draw_axes(
            root,
            &mut chart,
            (u0..u1, v0..v1),
            (self.u_desc.as_str(), self.v_desc.as_str()),
        )?;

        // The colour bar, as tall as the plot area.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(top)
            .margin_left(14)
            .margin_right(6)
            .x_label_area_size(x_labels)
            .right_y_label_area_size(64)
            .build_cartesian_2d(0f64..1f64, self.scale.clone())
            .map_err(msg)?;
        let (bx0, by0) = bar.backend_coord(&(0.0, self.scale.b_hi()));
        let (bx1, by1) = bar.backend_coord(&(1.0, self.scale.b_lo()));
        draw_colour_bar(root, (bx0, by0), (bx1, by1), |t| {
            MapPicture::colour((t * LEVELS).round() as u8)
        })?;
        let fmt = |b: &f64| tick_label(*b);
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

impl MapPicture {
    /// Draws the in-plane field direction as arrows of one length, centred
    /// on the points of a subgrid of about [`ARROWS`] x [`ARROWS`], black
    /// over light cells and white over dark ones; a small circle where the
    /// field is normal to the plane; nothing where there is no field or the
    /// arrow would reach into a winding.
    fn draw_arrows<DB: DrawingBackend, X, Y>(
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
        // Pixel spacing of the arrows along each axis.
        let cell = |p: &[i32], s: usize| {
            f64::from((p[p.len() - 1] - p[0]).abs()) / (p.len() - 1) as f64 * s as f64
        };
        let length = (0.75 * cell(px, su).min(cell(py, sv))).min(40.0);
        if length < 4.0 {
            return Ok(());
        }
        let head = (0.35 * length).max(4.0);
        // Winding cross-sections in pixels: arrows reaching into one are
        // left out rather than drawn over the outline.
        let boxes: Vec<(f64, f64, f64, f64)> = self
            .windings
            .iter()
            .map(|(_, r)| {
                let (x0, y0) = chart.backend_coord(&(r.0, r.3));
                let (x1, y1) = chart.backend_coord(&(r.2, r.1));
                (f64::from(x0), f64::from(y0), f64::from(x1), f64::from(y1))
            })
            .collect();
        let in_winding = |(x, y): (f64, f64)| {
            boxes
                .iter()
                .any(|b| x >= b.0 - 1.0 && x <= b.2 + 1.0 && y >= b.1 - 1.0 && y <= b.3 + 1.0)
        };
        for &j in &iv {
            for &i in &iu {
                let k = j * nu + i;
                let (Some((bu, bv)), Some(level)) = (self.directions[k], self.levels[k]) else {
                    continue;
                };
                let c = MapPicture::colour(level);
                let luminance =
                    0.2126 * f64::from(c.0) + 0.7152 * f64::from(c.1) + 0.0722 * f64::from(c.2);
                let ink = if luminance > 110.0 { BLACK } else { WHITE };
                let (cx, cy) = chart.backend_coord(&(self.u[i], self.v[j]));
                let norm = bu.hypot(bv);
                if norm == 0.0 {
                    root.draw(&Circle::new((cx, cy), 3, ink.stroke_width(1)))
                        .map_err(msg)?;
                    continue;
                }
                // Pixel y grows downward.
                let (dx, dy) = (bu / norm, -bv / norm);
                let (cx, cy) = (f64::from(cx), f64::from(cy));
                let tail = (cx - dx * length / 2.0, cy - dy * length / 2.0);
                let tip = (cx + dx * length / 2.0, cy + dy * length / 2.0);
                if in_winding(tail) || in_winding(tip) {
                    continue;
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
                .map_err(msg)?;
            }
        }
        Ok(())
    }

    /// Outlines the windings in black and writes the coil names beside
    /// them, outside each cross-section on its side away from the centre
    /// (inside the plot area), on a pale box so that they read over any
    /// colour.
    fn draw_windings<DB: DrawingBackend, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    ) -> DrawResult
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let (u0, u1) = (self.u_edges[0], self.u_edges[self.u_edges.len() - 1]);
        let (v0, v1) = (self.v_edges[0], self.v_edges[self.v_edges.len() - 1]);
        let (ax0, ay0) = chart.backend_coord(&(u0, v1));
        let (ax1, ay1) = chart.backend_coord(&(u1, v0));
        let style = TextStyle::from((FONT, 18).into_font()).color(&BLACK);
        for (_, r) in &self.windings {
            let (x0, y0) = chart.backend_coord(&(r.0, r.3));
            let (x1, y1) = chart.backend_coord(&(r.2, r.1));
            // A closed path rather than a rectangle: the SVG backend
            // ignores the stroke width of rectangles.
            root.draw(&PathElement::new(
                vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)],
                BLACK.stroke_width(2),
            ))
            .map_err(msg)?;
        }
        for (name, r) in &self.windings {
            let (x0, y0) = chart.backend_coord(&(r.0, r.3));
            let (x1, y1) = chart.backend_coord(&(r.2, r.1));
            let (tw, th) = root.estimate_text_size(name, &style).map_err(msg)?;
            let (tw, th) = (tw as i32, th as i32);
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

/// Indices of about [`ARROWS`] evenly spaced points of an axis of `n`
/// grid points, centred on the axis, and their spacing in grid steps.
fn subgrid(n: usize) -> (Vec<usize>, usize) {
    let step = ((n as f64 / ARROWS as f64).round() as usize).max(1);
    let count = (n / step).max(1);
    let offset = (n - 1 - (count - 1) * step) / 2;
    ((0..count).map(|k| offset + k * step).collect(), step)
}

/// The field at the centre over a period, checked and reduced to what the
/// picture needs.
struct PeriodPicture {
    /// Times (s).
    times: Vec<f64>,
    /// Measured angle (deg), unwrapped; `None` where the field has no
    /// in-plane direction.
    measured: Vec<Option<f64>>,
    /// Commanded angle (deg).
    commanded: Vec<f64>,
    /// `|B|` (mT).
    magnitude: Vec<f64>,
}

impl PeriodPicture {
    fn new(times: &[f64], fields: &[Vector3<f64>], commanded: &[f64]) -> Result<PeriodPicture> {
        let bad = |message: String| Error::InvalidInput {
            name: "field period".to_string(),
            message,
        };
        let n = times.len();
        if n != fields.len() || n != commanded.len() {
            return Err(bad(format!(
                "{n} times, {} fields and {} commanded angles: the lengths must match",
                fields.len(),
                commanded.len()
            )));
        }
        if n == 0 {
            return Err(bad("nothing to plot: no times".to_string()));
        }
        for k in 0..n {
            let non_finite = |quantity: &str| Error::NonFinite {
                quantity: quantity.to_string(),
                context: format!("sample {k} of the field period (t = {} s)", times[k]),
            };
            if !times[k].is_finite() {
                return Err(non_finite("time"));
            }
            if !(fields[k].iter().all(|c| c.is_finite()) && fields[k].norm().is_finite()) {
                return Err(non_finite("magnetic field"));
            }
            if !commanded[k].is_finite() {
                return Err(non_finite("commanded angle"));
            }
            if k > 0 && times[k] <= times[k - 1] {
                return Err(bad(format!(
                    "times must be strictly increasing ({} s follows {} s)",
                    times[k],
                    times[k - 1]
                )));
            }
        }
        let commanded: Vec<f64> = commanded.iter().map(|a| a.to_degrees()).collect();
        // Unwrap: consecutive angles differ by at most half a turn.
        let mut measured = Vec::with_capacity(n);
        let mut last: Option<f64> = None;
        for (b, cmd) in fields.iter().zip(&commanded) {
            if b.x == 0.0 && b.y == 0.0 {
                measured.push(None);
                continue;
            }
            let mut a = b.x.atan2(b.y).to_degrees();
            if let Some(l) = last {
                a += 360.0 * ((l - a) / 360.0).round();
            } else {
                // The first direction: the turn nearest the command.
                a += 360.0 * ((cmd - a) / 360.0).round();
            }
            last = Some(a);
            measured.push(Some(a));
        }
        Ok(PeriodPicture {
            times: times.to_vec(),
            measured,
            commanded,
            magnitude: fields.iter().map(|b| b.norm() * 1e3).collect(),
        })
    }
}

/// A padded range for values from `lo` to `hi`: 8% of the span beyond each
/// end, or, for a (nearly) constant value, 5% of it (1 if it is zero) on
/// each side, so that a constant is a flat line in the middle.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let mid = (lo + hi) / 2.0;
    let half = ((hi - lo) / 2.0 * 1.16)
        .max(0.05 * mid.abs())
        .max(if mid == 0.0 { 1.0 } else { 0.0 });
    (mid - half, mid + half)
}

/// The time axis: the span of the samples, or a small interval about a
/// single one.
fn time_range(times: &[f64]) -> (f64, f64) {
    let (t0, t1) = (times[0], times[times.len() - 1]);
    if t1 > t0 {
        (t0, t1)
    } else {
        let w = if t0 != 0.0 { 0.01 * t0.abs() } else { 0.01 };
        (t0 - w, t0 + w)
    }
}

impl Picture for PeriodPicture {
    fn size(&self) -> (u32, u32) {
        PERIOD_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let body = root
            .titled("field at the centre over one period", (FONT, 22))
            .map_err(msg)?;
        let (_, bh) = body.dim_in_pixel();
        let (upper, lower) = body.split_vertically((bh as f64 * 0.55) as i32);
        let (t0, t1) = time_range(&self.times);
        let t_dec = decimals(&RangedCoordf64::from(t0..t1).key_points(AXIS_TICKS));
        let t_fmt = |t: &f64| format!("{t:.t_dec$}");
        let measured_colour = RGBColor(120, 170, 225);

        // The angle, with room at the top for the legend.
        let angles = self.measured.iter().flatten().chain(&self.commanded);
        let (a_lo, a_hi) = angles.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &a| {
            (l.min(a), h.max(a))
        });
        let (a0, a1) = padded(a_lo, a_hi);
        let a1 = a1 + 0.3 * (a1 - a0);
        let mut top = ChartBuilder::on(&upper)
            .margin_top(8)
            .margin_left(6)
            .margin_right(24)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, a0..a1)
            .map_err(msg)?;
        let a_dec = decimals(&RangedCoordf64::from(a0..a1).key_points(AXIS_TICKS));
        let a_fmt = |a: &f64| format!("{a:.a_dec$}");
        top.configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .x_labels(AXIS_TICKS)
            .y_labels(AXIS_TICKS)
            .x_label_formatter(&t_fmt)
            .y_label_formatter(&a_fmt)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .y_desc("field angle phi (deg)")
            .draw()
            .map_err(msg)?;
        // The measured line, broken where there is no direction.
        let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for (&t, a) in self.times.iter().zip(&self.measured) {
            match a {
                Some(a) => runs.last_mut().expect("one run").push((t, *a)),
                None => runs.push(Vec::new()),
            }
        }
        let mut labelled = false;
        for run in runs.iter().filter(|r| !r.is_empty()) {
            let series = top
                .draw_series(LineSeries::new(
                    run.iter().copied(),
                    measured_colour.stroke_width(4),
                ))
                .map_err(msg)?;
            if !labelled {
                series
                    .label("measured, atan2(Bx, By)")
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 24, y)], measured_colour.stroke_width(4))
                    });
                labelled = true;
            }
        }
        top.draw_series(DashedLineSeries::new(
            self.times
                .iter()
                .copied()
                .zip(self.commanded.iter().copied()),
            6,
            6,
            BLACK.stroke_width(2),
        ))
        .map_err(msg)?
        .label("commanded phi(t)")
        .legend(|(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (6, 0)], BLACK.stroke_width(2))
                + PathElement::new(vec![(12, 0), (18, 0)], BLACK.stroke_width(2))
        });
        top.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .draw()
            .map_err(msg)?;

        // The magnitude.
        let (b_lo, b_hi) = self
            .magnitude
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &b| {
                (l.min(b), h.max(b))
            });
        let (b0, b1) = padded(b_lo, b_hi);
        let mut bottom = ChartBuilder::on(&lower)
            .margin_top(8)
            .margin_left(6)
            .margin_right(24)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, b0..b1)
            .map_err(msg)?;
        let b_dec = decimals(&RangedCoordf64::from(b0..b1).key_points(AXIS_TICKS / 2));
        let b_fmt = |b: &f64| format!("{b:.b_dec$}");
        bottom
            .configure_mesh()
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(225, 225, 225))
            .x_labels(AXIS_TICKS)
            .y_labels(AXIS_TICKS / 2)
            .x_label_formatter(&t_fmt)
            .y_label_formatter(&b_fmt)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 18))
            .x_desc("time (s)")
            .y_desc("|B| (mT)")
            .draw()
            .map_err(msg)?;
        bottom
            .draw_series(LineSeries::new(
                self.times
                    .iter()
                    .copied()
                    .zip(self.magnitude.iter().copied()),
                measured_colour.stroke_width(4),
            ))
            .map_err(msg)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_round_and_inside() {
        assert_eq!(
            log_ticks(-1.43, 1.57),
            [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0]
        );
        assert_eq!(log_ticks(-3.2, 1.9), [0.001, 0.01, 0.1, 1.0, 10.0]);
        assert_eq!(log_ticks(1.0, 1.4), [10.0, 20.0]);
        assert_eq!(log_ticks(0.05, 0.4), [2.0]);
    }

    #[test]
    fn arrow_subgrid_is_centred() {
        assert_eq!(subgrid(121), ((0..15).map(|k| 4 + 8 * k).collect(), 8));
        assert_eq!(subgrid(21).0.len(), 21);
        assert_eq!(subgrid(1), (vec![0], 1));
        let (idx, step) = subgrid(200);
        assert_eq!(step, 13);
        assert_eq!(idx[0] + idx[idx.len() - 1], 199 - 1);
    }

    #[test]
    fn constant_magnitude_is_centred() {
        let (lo, hi) = padded(18.0, 18.0);
        assert!((lo - 17.1).abs() < 1e-12 && (hi - 18.9).abs() < 1e-12);
        assert_eq!(padded(0.0, 0.0), (-1.0, 1.0));
    }
}
