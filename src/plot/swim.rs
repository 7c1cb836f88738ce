//! A picture of a swimming robot: a strobe of its shapes over one period
//! beside the path of its head over the whole run ([`swim_strobe`]).

use super::axes::{AXIS_TICKS, TickLabels, decimals, draw_axes, draw_legend};
use super::colour::{draw_colour_bar, ramp};
use super::render::{DrawResult, FONT, Picture, PictureFile, msg, titled, write_picture};
use crate::error::{Error, Result};
use nalgebra::Vector2;
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;

/// Size of the picture in pixels (width, height).
const SIZE: (u32, u32) = (1200, 600);
/// Share of the width for the strobe panel (its colour bar included); the
/// trajectory panel takes the rest.
const STROBE_SHARE: f64 = 650.0 / 1200.0;
/// Width of the colour bar's area, labels included.
const BAR_WIDTH: i32 = 110;
/// Points on the outline of each head ellipse.
const ELLIPSE_POINTS: usize = 72;
/// Smallest extent of a panel's range (um): a path shorter than this is
/// padded so that the plot is not degenerate.
const MIN_EXTENT_UM: f64 = 1.0;
/// Margin around the drawing, as a fraction of its larger extent.
const MARGIN: f64 = 0.06;
/// The sequential time scale (ColorBrewer YlGnBu without its palest
/// stops, which vanish on white): early instants light, late ones dark.
const TIME_STOPS: [(f64, (u8, u8, u8)); 6] = [
    (0.0, (161, 218, 180)),
    (0.2, (65, 182, 196)),
    (0.4, (29, 145, 192)),
    (0.6, (34, 94, 168)),
    (0.8, (37, 52, 148)),
    (1.0, (8, 29, 88)),
];
/// Colour of the trajectory.
const PATH_COLOUR: RGBColor = RGBColor(34, 94, 168);

/// Draws a strobe of the robot's shapes over one period and its trajectory
/// to `path`, in two panels side by side under `title`.
///
/// * Left, "shapes over one period": at every instant of `shapes`, the
///   tails' centrelines (lab positions in m of each tail's nodes, joint
///   first) as lines and the head as an ellipse of semi-axes
///   `head_semi_axes_m = (a_h, b_h)`, `a_h` along the head axis at the head
///   angle (rad, from the lab x axis), centred at the head centre of `head`
///   at the same instant; lightly filled and outlined. Instants are
///   coloured by time on a sequential scale, early light and late dark,
///   with a colour bar labelled in seconds, and drawn in time order (the
///   latest on top). Positions are relative to the mean head centre over
///   the instants, so that the strobe is centred.
/// * Right, "trajectory": the head centre of `trajectory` over the whole
///   run as a line in lab coordinates, its first point marked with a circle
///   and its last with a triangle, with their times in the legend. A path
///   less than 1 um across is drawn on a range of 1 um.
///
/// The tails of the latest instant are named at their free ends, "long
/// tail" and "short tail" (by their lengths along the centreline).
///
/// Both panels have axes "x (µm)" and "y (µm)" at equal scales on x and y
/// (a length is as long across as up), with ranges that fit the drawing
/// with a margin and fill the plot area.
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document, both 1200 x 600 px unless `file` asks
/// another size. The file is written atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a time, position, angle or semi-axis is NaN or
/// infinite (or too large to convert to um), nothing written;
/// [`Error::InvalidInput`] if `shapes`, `head` or `trajectory` is empty,
/// `shapes` and `head` differ in length or in their times, a centreline has
/// no nodes, a semi-axis is negative or the trajectory's times decrease;
/// [`Error::Io`] if rendering or writing fails.
pub fn swim_strobe<'a>(
    file: impl Into<PictureFile<'a>>,
    shapes: &[(f64, Vec<Vec<Vector2<f64>>>)],
    head: &[(f64, Vector2<f64>, f64)],
    head_semi_axes_m: (f64, f64),
    trajectory: &[(f64, Vector2<f64>)],
    title: &str,
) -> Result<()> {
    let strobe = Strobe::new(shapes, head, head_semi_axes_m, trajectory, title)?;
    write_picture(file.into(), &strobe)
}

/// A point `(x, y)` (um).
type Point = (f64, f64);
/// A bounding box `(x0, x1, y0, y1)` (um).
type Bounds = (f64, f64, f64, f64);
/// A point of the head's path: time (s) and position `(x, y)` (um).
type PathPoint = (f64, f64, f64);

/// One instant of the strobe, in um relative to the mean head centre.
struct Instant {
    /// Time (s).
    time: f64,
    /// The tails' centrelines.
    tails: Vec<Vec<(f64, f64)>>,
    /// The head outline, closed.
    head: Vec<(f64, f64)>,
}

/// The strobe and trajectory, checked and reduced to what the picture
/// needs (lengths in um).
struct Strobe {
    title: String,
    /// The instants, in time order.
    instants: Vec<Instant>,
    /// Bounding box of the strobe `(x0, x1, y0, y1)`.
    strobe_box: Bounds,
    /// Times of the first and last instant (s).
    time_range: (f64, f64),
    /// The head centre over the run, with times (s).
    path: Vec<PathPoint>,
    /// Bounding box of the path `(x0, x1, y0, y1)`.
    path_box: Bounds,
}

/// `Error::NonFinite` for the strobe.
fn non_finite(quantity: &str, context: String) -> Error {
    Error::NonFinite {
        quantity: quantity.to_string(),
        context,
    }
}

/// A position in m as finite um, or `NonFinite` naming `quantity` at
/// `context`.
fn um(p: &Vector2<f64>, quantity: &str, context: impl Fn() -> String) -> Result<(f64, f64)> {
    let (x, y) = (p.x * 1e6, p.y * 1e6);
    if x.is_finite() && y.is_finite() {
        Ok((x, y))
    } else {
        Err(non_finite(quantity, context()))
    }
}

/// A bounding box `(x0, x1, y0, y1)` grown to hold `(x, y)`.
fn grow(b: &mut Bounds, (x, y): (f64, f64)) {
    b.0 = b.0.min(x);
    b.1 = b.1.max(x);
    b.2 = b.2.min(y);
    b.3 = b.3.max(y);
}

/// The empty bounding box, which [`grow`] grows to hold its first point.
const EMPTY_BOX: Bounds = (
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::INFINITY,
    f64::NEG_INFINITY,
);

impl Strobe {
    /// Checks the input (see [`swim_strobe`]) and reduces it to instants
    /// relative to the mean head centre and the head's path, in um, with
    /// their bounding boxes.
    fn new(
        shapes: &[(f64, Vec<Vec<Vector2<f64>>>)],
        head: &[(f64, Vector2<f64>, f64)],
        (a_h, b_h): (f64, f64),
        trajectory: &[(f64, Vector2<f64>)],
        title: &str,
    ) -> Result<Strobe> {
        check_counts(shapes, head, trajectory)?;
        let semi_axes = semi_axes_um(a_h, b_h)?;
        let (centres, mean) = head_centres(shapes, head)?;
        let (mut instants, strobe_box) = relative_instants(shapes, head, &centres, mean, semi_axes);
        instants.sort_by(|p, q| p.time.total_cmp(&q.time));
        let time_range = (instants[0].time, instants[instants.len() - 1].time);
        let (path, path_box) = head_path(trajectory)?;
        for (b, what) in [(strobe_box, "strobe"), (path_box, "trajectory")] {
            if !((b.1 - b.0).is_finite() && (b.3 - b.2).is_finite()) {
                return Err(non_finite(
                    "extent (um)",
                    format!("the {what} of the swim strobe"),
                ));
            }
        }
        Ok(Strobe {
            title: title.to_string(),
            instants,
            strobe_box,
            time_range,
            path,
            path_box,
        })
    }

    /// The colour of an instant at time `t` (s).
    fn colour(&self, t: f64) -> RGBColor {
        ramp(&TIME_STOPS, time_fraction(self.time_range, t))
    }
}

/// Checks that there is something to draw and one head state per shape.
fn check_counts(
    shapes: &[(f64, Vec<Vec<Vector2<f64>>>)],
    head: &[(f64, Vector2<f64>, f64)],
    trajectory: &[(f64, Vector2<f64>)],
) -> Result<()> {
    if shapes.is_empty() || head.is_empty() || trajectory.is_empty() {
        return Err(Error::input(
            "swim strobe",
            format!(
                "nothing to plot: {} shapes, {} head states, {} trajectory points",
                shapes.len(),
                head.len(),
                trajectory.len()
            ),
        ));
    }
    if shapes.len() != head.len() {
        return Err(Error::input(
            "swim strobe",
            format!(
                "{} shapes and {} head states: one head state per shape is needed",
                shapes.len(),
                head.len()
            ),
        ));
    }
    Ok(())
}

/// The head's semi-axes `(a_h, b_h)` (m) in um, checked finite and not
/// negative.
fn semi_axes_um(a_h: f64, b_h: f64) -> Result<(f64, f64)> {
    let (a, b) = (a_h * 1e6, b_h * 1e6);
    if !(a.is_finite() && b.is_finite()) {
        return Err(non_finite(
            "head semi-axis",
            format!("(a_h, b_h) = ({a_h} m, {b_h} m)"),
        ));
    }
    if a < 0.0 || b < 0.0 {
        return Err(Error::input(
            "swim strobe",
            format!("head semi-axes (a_h, b_h) = ({a_h} m, {b_h} m) must not be negative"),
        ));
    }
    Ok((a, b))
}

/// Checks every instant (times, angles, positions, centrelines with
/// nodes) and returns the head centres (um) and their mean.
fn head_centres(
    shapes: &[(f64, Vec<Vec<Vector2<f64>>>)],
    head: &[(f64, Vector2<f64>, f64)],
) -> Result<(Vec<Point>, Point)> {
    let mut mean = (0.0, 0.0);
    let mut centres = Vec::with_capacity(head.len());
    for (k, ((ts, tails), (th, c, angle))) in shapes.iter().zip(head).enumerate() {
        let at = || format!("instant {k} of the strobe (t = {ts} s)");
        if !ts.is_finite() || !th.is_finite() {
            return Err(non_finite("time", at()));
        }
        let tol = 1e-9 * ts.abs().max(th.abs()).max(1e-3);
        if (ts - th).abs() > tol {
            return Err(Error::input(
                "swim strobe",
                format!("instant {k}: the shape is at t = {ts} s but the head at t = {th} s"),
            ));
        }
        if !angle.is_finite() {
            return Err(non_finite("head angle", at()));
        }
        let c = um(c, "head centre", at)?;
        for (i, tail) in tails.iter().enumerate() {
            if tail.is_empty() {
                return Err(Error::input(
                    "swim strobe",
                    format!("instant {k}: centreline {i} has no nodes"),
                ));
            }
            for p in tail {
                um(p, "centreline node", at)?;
            }
        }
        mean.0 += c.0 / head.len() as f64;
        mean.1 += c.1 / head.len() as f64;
        centres.push(c);
    }
    if !(mean.0.is_finite() && mean.1.is_finite()) {
        return Err(non_finite(
            "mean head centre",
            "the instants of the strobe".to_string(),
        ));
    }
    Ok((centres, mean))
}

/// The (checked) instants in um relative to `mean`, the head an ellipse of
/// semi-axes `(a, b)` (um) about its centre in `centres`, in the order
/// given, and their bounding box.
fn relative_instants(
    shapes: &[(f64, Vec<Vec<Vector2<f64>>>)],
    head: &[(f64, Vector2<f64>, f64)],
    centres: &[(f64, f64)],
    mean: (f64, f64),
    (a, b): (f64, f64),
) -> (Vec<Instant>, Bounds) {
    let mut instants = Vec::with_capacity(shapes.len());
    let mut strobe_box = EMPTY_BOX;
    for (((t, tails), (_, _, angle)), c) in shapes.iter().zip(head).zip(centres) {
        let rel = |(x, y): (f64, f64)| (x - mean.0, y - mean.1);
        let tails: Vec<Vec<(f64, f64)>> = tails
            .iter()
            .map(|tail| tail.iter().map(|p| rel((p.x * 1e6, p.y * 1e6))).collect())
            .collect();
        let (cx, cy) = rel(*c);
        let (ux, uy) = (angle.cos(), angle.sin());
        let head: Vec<(f64, f64)> = (0..=ELLIPSE_POINTS)
            .map(|i| {
                let s = std::f64::consts::TAU * i as f64 / ELLIPSE_POINTS as f64;
                let (p, q) = (a * s.cos(), b * s.sin());
                (cx + p * ux - q * uy, cy + p * uy + q * ux)
            })
            .collect();
        for &p in tails.iter().flatten().chain(&head) {
            grow(&mut strobe_box, p);
        }
        instants.push(Instant {
            time: *t,
            tails,
            head,
        });
    }
    (instants, strobe_box)
}

/// The head centre over the run (um) with its times, checked finite and
/// not decreasing in time, and its bounding box.
fn head_path(trajectory: &[(f64, Vector2<f64>)]) -> Result<(Vec<PathPoint>, Bounds)> {
    let mut path = Vec::with_capacity(trajectory.len());
    let mut path_box = EMPTY_BOX;
    for (k, (t, c)) in trajectory.iter().enumerate() {
        let at = || format!("point {k} of the trajectory (t = {t} s)");
        if !t.is_finite() {
            return Err(non_finite("time", at()));
        }
        if k > 0 && *t < trajectory[k - 1].0 {
            return Err(Error::input(
                "swim strobe",
                format!(
                    "trajectory times must not decrease ({t} s follows {} s)",
                    trajectory[k - 1].0
                ),
            ));
        }
        let (x, y) = um(c, "head centre", at)?;
        grow(&mut path_box, (x, y));
        path.push((*t, x, y));
    }
    Ok((path, path_box))
}

/// The length of a polyline (µm).
fn arc_length(points: &[(f64, f64)]) -> f64 {
    points
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .sum()
}

/// Where `t` lies in `(t0, t1)`, from 0 to 1; 1 (the darkest colour) for a
/// single instant.
fn time_fraction((t0, t1): (f64, f64), t: f64) -> f64 {
    if t1 > t0 {
        ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// The ranges on x and y, at equal scales on a plot area of `w` x `h`
/// pixels, that hold the box `(x0, x1, y0, y1)` with a margin, centred: the
/// box's extents are padded to at least [`MIN_EXTENT_UM`] and by
/// [`MARGIN`] of the larger one on each side, and the range of the axis
/// with room to spare is widened to fill the plot area.
fn equal_ranges((x0, x1, y0, y1): Bounds, (w, h): (u32, u32)) -> [Range<f64>; 2] {
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let pad = MARGIN * (x1 - x0).max(y1 - y0);
    let dx = (x1 - x0 + 2.0 * pad).max(MIN_EXTENT_UM);
    let dy = (y1 - y0 + 2.0 * pad).max(MIN_EXTENT_UM);
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    // um per pixel: the larger of what each axis needs.
    let scale = (dx / w).max(dy / h);
    let (hx, hy) = (scale * w / 2.0, scale * h / 2.0);
    [cx - hx..cx + hx, cy - hy..cy + hy]
}

/// The size of the trajectory's legend (px, about): the room kept free
/// above the path for it.
const LEGEND_PX: (f64, f64) = (200.0, 60.0);

/// A chart with linear axes in um.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart on `area` at equal scales on x and y holding the box `b` (see
/// [`equal_ranges`]) and `room_px` pixels free above it (for a legend),
/// with room for the axis labels of [`draw_axes`].
fn equal_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    b: Bounds,
    room_px: f64,
) -> std::result::Result<(Chart<'a, DB>, [Range<f64>; 2]), String> {
    let build = |x: Range<f64>, y: Range<f64>| {
        ChartBuilder::on(area)
            .margin_top(8)
            .margin_left(6)
            .margin_right(16)
            .x_label_area_size(55)
            .y_label_area_size(70)
            .build_cartesian_2d(x, y)
            .map_err(msg)
    };
    // The plot area's size does not depend on the ranges: build once to
    // measure it, then with the ranges that fill it at equal scales.
    let probe = build(0.0..1.0, 0.0..1.0)?;
    let dims = probe.plotting_area().dim_in_pixel();
    let [_, y] = equal_ranges(b, dims);
    let um_per_px = (y.end - y.start) / f64::from(dims.1.max(1));
    let (x0, x1, y0, y1) = b;
    let [x, y] = equal_ranges((x0, x1, y0, y1 + room_px * um_per_px), dims);
    let chart = build(x.clone(), y.clone())?;
    Ok((chart, [x, y]))
}

impl Picture for Strobe {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(msg)?;
        let body = titled(root, &self.title, 22)?;
        let width = f64::from(body.dim_in_pixel().0);
        let (left, right) = body.split_horizontally((width * STROBE_SHARE).round() as i32);
        self.draw_strobe(root, &left)?;
        self.draw_path(root, &right)
    }
}

impl Strobe {
    /// The strobe panel on `area`, with its colour bar.
    fn draw_strobe<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult {
        let panel = titled(area, "shapes over one period", 18)?;
        let (pw, _) = panel.dim_in_pixel();
        let (plot, bar_area) = panel.split_horizontally(pw as i32 - BAR_WIDTH);
        let (mut chart, [x, y]) = equal_chart(&plot, self.strobe_box, 0.0)?;
        for instant in &self.instants {
            let c = self.colour(instant.time);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    instant.head.clone(),
                    c.mix(0.18).filled(),
                )))
                .map_err(msg)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    instant.head.clone(),
                    c.stroke_width(2),
                )))
                .map_err(msg)?;
            chart
                .draw_series(
                    instant
                        .tails
                        .iter()
                        .map(|tail| PathElement::new(tail.clone(), c.stroke_width(2))),
                )
                .map_err(msg)?;
        }
        draw_axes(
            root,
            &mut chart,
            (x, y.clone()),
            ("x (µm)", "y (µm)"),
            AXIS_TICKS,
            TickLabels::Decimals,
        )?;
        self.name_tails(root, &chart)?;
        // The colour bar, as tall as the plot area.
        let (_, py0) = chart.backend_coord(&(0.0, y.end));
        let (_, py1) = chart.backend_coord(&(0.0, y.start));
        self.draw_time_bar(root, &bar_area, (py0, py1))
    }

    /// Names the tails of the latest instant at their free ends: "long
    /// tail" and "short tail" by their lengths along the centreline
    /// ("tail" for tails of one length), set beyond the end along the
    /// tail when it points up or down, and along the tail towards the head
    /// when it points sideways, so that the name stays in the plot area.
    fn name_tails<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
    ) -> DrawResult {
        let Some(last) = self.instants.last() else {
            return Ok(());
        };
        let lengths: Vec<f64> = last.tails.iter().map(|t| arc_length(t)).collect();
        let longest = lengths.iter().copied().fold(0.0, f64::max);
        let shortest = lengths.iter().copied().fold(f64::INFINITY, f64::min);
        for (tail, &length) in last.tails.iter().zip(&lengths) {
            let name = if longest - shortest <= 1e-6 * longest {
                "tail"
            } else if length == longest {
                "long tail"
            } else {
                "short tail"
            };
            let (Some(&tip), Some(&from)) = (tail.last(), tail.first()) else {
                continue;
            };
            let (tx, ty) = chart.backend_coord(&tip);
            let (fx, fy) = chart.backend_coord(&from);
            let style = TextStyle::from((FONT, 15).into_font());
            let (w, h) = root.estimate_text_size(name, &style).map_err(msg)?;
            let (w, h) = (w as i32, h as i32);
            // The top left corner of the name.
            let (dx, dy) = (tx - fx, ty - fy);
            let corner = if dy.abs() >= dx.abs() {
                let y = if dy < 0 { ty - 6 - h } else { ty + 6 };
                (tx - w / 2, y)
            } else {
                let x = if dx > 0 { tx - w } else { tx };
                (x, ty - 8 - h)
            };
            // On a light box, over the strokes of the other instants.
            let (x0, y0) = (corner.0 - 3, corner.1 - 4);
            let (x1, y1) = (corner.0 + w + 3, corner.1 + h + 1);
            root.draw(&Rectangle::new(
                [(x0, y0), (x1, y1)],
                WHITE.mix(0.8).filled(),
            ))
            .map_err(msg)?;
            root.draw(&Text::new(name, corner, style)).map_err(msg)?;
        }
        Ok(())
    }

    /// The colour bar of the times on `area`, from the pixel row `py0` at
    /// the top to `py1`, labelled in seconds.
    fn draw_time_bar<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
        (py0, py1): (i32, i32),
    ) -> DrawResult {
        let (t0, t1) = if self.time_range.1 > self.time_range.0 {
            self.time_range
        } else {
            let w = 0.01 * self.time_range.0.abs().max(1.0);
            (self.time_range.0 - w, self.time_range.0 + w)
        };
        let (_, by0) = area.get_base_pixel();
        let top = py0 - by0;
        let bottom = area.dim_in_pixel().1 as i32 - (py1 - by0);
        let mut bar = ChartBuilder::on(area)
            .margin_top(top.max(0))
            .margin_bottom(bottom.max(0))
            .margin_left(10)
            .margin_right(18)
            .right_y_label_area_size(64)
            .build_cartesian_2d(0f64..1f64, t0..t1)
            .map_err(msg)?;
        let (cx0, cy0) = bar.backend_coord(&(0.0, t1));
        let (cx1, cy1) = bar.backend_coord(&(1.0, t0));
        draw_colour_bar(root, (cx0, cy0), (cx1, cy1), |f| {
            self.colour(t0 + f * (t1 - t0))
        })?;
        let dec = decimals(&RangedCoordf64::from(t0..t1).key_points(6));
        let fmt = |t: &f64| format!("{t:.dec$}");
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .x_labels(0)
            .y_labels(6)
            .set_all_tick_mark_size(5)
            .y_label_formatter(&fmt)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .y_desc("time (s)")
            .draw()
            .map_err(msg)?;
        Ok(())
    }

    /// The trajectory panel on `area`.
    fn draw_path<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        area: &DrawingArea<DB, Shift>,
    ) -> DrawResult {
        let panel = titled(area, "trajectory", 18)?;
        let (mut chart, [x, y]) = equal_chart(&panel, self.path_box, LEGEND_PX.1)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                self.path
                    .iter()
                    .map(|&(_, x, y)| (x, y))
                    .collect::<Vec<_>>(),
                PATH_COLOUR.stroke_width(2),
            )))
            .map_err(msg)?;
        let (t_start, xs, ys) = self.path[0];
        let (t_end, xe, ye) = self.path[self.path.len() - 1];
        let t_dec = legend_decimals(t_start, t_end);
        chart
            .draw_series(std::iter::once(Circle::new(
                (xs, ys),
                6,
                BLACK.stroke_width(2),
            )))
            .map_err(msg)?
            .label(format!("start, t = {t_start:.t_dec$} s"))
            .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(2)));
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (xe, ye),
                8,
                BLACK.filled(),
            )))
            .map_err(msg)?
            .label(format!("end, t = {t_end:.t_dec$} s"))
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 8, BLACK.filled()));
        let (w_px, h_px) = chart.plotting_area().dim_in_pixel();
        let share = (
            (LEGEND_PX.0 / f64::from(w_px.max(1))).min(0.9),
            (LEGEND_PX.1 / f64::from(h_px.max(1))).min(0.5),
        );
        let corner = self.legend_corner(&x, &y, share);
        draw_axes(
            root,
            &mut chart,
            (x, y),
            ("x (µm)", "y (µm)"),
            AXIS_TICKS,
            TickLabels::Decimals,
        )?;
        draw_legend(&mut chart, corner)?;
        Ok(())
    }
}

impl Strobe {
    /// The corner of the trajectory panel over `x` x `y` for the legend:
    /// the one whose corner region (the legend's `share` of the width and
    /// of the height) holds the fewest points of the path, the upper right
    /// on a tie.
    fn legend_corner(
        &self,
        x: &Range<f64>,
        y: &Range<f64>,
        (fw, fh): (f64, f64),
    ) -> SeriesLabelPosition {
        let (w, h) = (x.end - x.start, y.end - y.start);
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        let count = |right: bool, upper: bool| {
            self.path
                .iter()
                .filter(|&&(_, px, py)| {
                    let in_x = if right {
                        px >= x.end - fw * w
                    } else {
                        px <= x.start + fw * w
                    };
                    let in_y = if upper {
                        py >= y.end - fh * h
                    } else {
                        py <= y.start + fh * h
                    };
                    in_x && in_y
                })
                .count()
        };
        corners
            .into_iter()
            .min_by_key(|&(_, right, upper)| count(right, upper))
            .map_or(SeriesLabelPosition::UpperRight, |c| c.0)
    }
}

/// Decimals for the start and end times of the legend: about three
/// significant digits of the larger of the two times and the span between
/// them.
fn legend_decimals(t_start: f64, t_end: f64) -> usize {
    let scale = t_start.abs().max(t_end.abs()).max((t_end - t_start).abs());
    if scale > 0.0 {
        (2.0 - scale.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_at_equal_scales_and_hold_the_box() {
        // A tall, thin box on a square plot area: y sets the scale.
        let b = (-10.0, 10.0, -300.0, 300.0);
        let [x, y] = equal_ranges(b, (400, 400));
        let (sx, sy) = ((x.end - x.start) / 400.0, (y.end - y.start) / 400.0);
        assert!((sx - sy).abs() < 1e-12 * sx);
        assert!(y.start < -300.0 && y.end > 300.0 && x.start < -10.0 && x.end > 10.0);
        assert!((x.start + x.end).abs() < 1e-9 && (y.start + y.end).abs() < 1e-9);
        // A point: at least 1 um across.
        let [x, y] = equal_ranges((5.0, 5.0, 7.0, 7.0), (300, 200));
        assert!((y.end - y.start - 1.0).abs() < 1e-12);
        assert!((x.end - x.start - 1.5).abs() < 1e-12);
        assert!((x.start + x.end - 10.0).abs() < 1e-12);
    }

    #[test]
    fn legend_times_have_three_digits() {
        assert_eq!(legend_decimals(1.3e-7, 2.0), 2);
        assert_eq!(legend_decimals(0.0, 0.05), 4);
        assert_eq!(legend_decimals(100.0, 250.0), 0);
        assert_eq!(legend_decimals(0.0, 0.0), 0);
    }

    #[test]
    fn time_fraction_is_clamped() {
        assert_eq!(time_fraction((1.0, 3.0), 2.0), 0.5);
        assert_eq!(time_fraction((1.0, 3.0), 5.0), 1.0);
        assert_eq!(time_fraction((2.0, 2.0), 2.0), 1.0);
    }
}
