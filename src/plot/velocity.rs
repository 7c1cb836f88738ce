//! The velocity map of a sweep over (ratio, frequency), with the reversal
//! curve on top.

use super::axes::{AXIS_TICKS, TickLabels, draw_axes, draw_legend, tick_label};
use super::colour::{draw_colour_bar, ramp};
use super::grid::{draw_cells, edges, pixel_edges};
use super::render::{DrawResult, FONT, Picture, PictureFile, msg, titled, write_picture};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use std::ops::Range;

/// Size of the picture in pixels (width, height).
const SIZE: (u32, u32) = (900, 650);
/// Colour levels per sign: colours are quantised to `2 * HALF_LEVELS + 1`
/// levels (255), with zero exactly white.
const HALF_LEVELS: f64 = 127.0;
/// Exponent of the colour compression `c = sign(U) (|U| / Umax)^GAMMA`.
const GAMMA: f64 = 0.5;
/// The diverging colour scale (ColorBrewer RdBu, with pure white at zero),
/// as stops in the compressed coordinate `c`.
const STOPS: [(f64, (u8, u8, u8)); 7] = [
    (-1.0, (33, 102, 172)),
    (-2.0 / 3.0, (103, 169, 207)),
    (-1.0 / 3.0, (209, 229, 240)),
    (0.0, (255, 255, 255)),
    (1.0 / 3.0, (253, 219, 199)),
    (2.0 / 3.0, (239, 138, 98)),
    (1.0, (178, 24, 43)),
];

/// What the velocity map draws, as plain numbers: a grid of mean
/// velocities and the reversal frequencies found on it (a sweep's result
/// gives it: `study::pictures::velocity_map`).
#[derive(Debug, Clone, Copy)]
pub struct VelocityGrid<'a> {
    /// Length ratios, strictly increasing (the x axis).
    pub ratios: &'a [f64],
    /// Frequencies (Hz), strictly increasing (the y axis).
    pub frequencies_hz: &'a [f64],
    /// Mean velocity `U` (m/s) of each point, ratio outer, frequency inner.
    pub velocity_m_s: &'a [f64],
    /// Reversal frequencies: per ratio, `(ratio, roots in Hz)`.
    pub reversals: &'a [(f64, Vec<f64>)],
}

/// Draws the velocity map of a sweep to `path`: a heatmap of the mean
/// velocity `U` (um/s) over length ratio (x) and frequency (y), with the
/// reversal frequencies of `reversals` drawn over it as black points, joined
/// by a line between consecutive ratios that both have exactly one root,
/// with a legend entry "reversal frequency" (only if there is a root to
/// show; roots outside the sweep's cells are left out).
///
/// The colour scale is diverging and symmetric, `±max|U|`: blue for
/// negative `U` (short tail pushing), white at zero, red for positive `U`
/// (long tail pushing). Because `|U|` spans orders of magnitude, colours
/// follow the signed compression `c = sign(U) (|U| / max|U|)^0.5`; the colour
/// bar at the right is labelled in actual µm/s, at round values and at
/// both ends (`±max|U|`, three significant digits). Each grid point is a cell
/// whose edges are the midpoints between neighbouring grid values (half a
/// spacing beyond the ends; 1% of the value, or 0.01, for a single value).
///
/// The format follows the extension: `.png` (any case) gives a PNG bitmap,
/// anything else an SVG document, both 900 x 650 px unless `file` asks
/// another size. The file is written atomically.
///
/// # Errors
/// [`Error::NonFinite`] if a grid value, velocity or reversal frequency is
/// NaN or infinite (nothing is written); [`Error::InvalidInput`] if the
/// sweep is empty, its grids are not strictly increasing, or its number of
/// points does not match them; [`Error::Io`] if rendering or writing fails.
pub fn velocity_map<'a>(file: impl Into<PictureFile<'a>>, grid: &VelocityGrid<'_>) -> Result<()> {
    velocity_map_titled(
        file,
        grid,
        "mean velocity, steady model (+: long tail pushes)",
    )
}

/// [`velocity_map`] with a title of the caller's choosing (the model's name,
/// say).
pub fn velocity_map_titled<'a>(
    file: impl Into<PictureFile<'a>>,
    grid: &VelocityGrid<'_>,
    title: &str,
) -> Result<()> {
    let mut map = Map::new(grid)?;
    map.title = title.to_string();
    write_picture(file.into(), &map)
}

/// A sweep checked and reduced to what the picture needs.
struct Map {
    /// Cell edges along the ratio axis (`ratios + 1` values).
    x_edges: Vec<f64>,
    /// Cell edges along the frequency axis, Hz (`frequencies + 1` values).
    y_edges: Vec<f64>,
    /// Quantised colour level of each cell, ratio outer, frequency inner.
    levels: Vec<u8>,
    /// `max |U|` (um/s), or 1 if every velocity is zero; the colour limits
    /// are `+-u_max`.
    u_max: f64,
    /// Reversal frequencies: per row, (ratio, roots in Hz).
    roots: Vec<(f64, Vec<f64>)>,
    /// The title.
    title: String,
}

impl Map {
    /// Checks the sweep and the reversals (see [`velocity_map`]) and reduces
    /// them to cell edges, colour levels and the roots inside the map.
    fn new(grid: &VelocityGrid<'_>) -> Result<Map> {
        check_shape(grid)?;
        let x_edges = edges("sweep", "ratio", grid.ratios)?;
        let y_edges = edges("sweep", "frequency", grid.frequencies_hz)?;
        let (levels, u_max) = colour_levels(grid)?;
        let roots = roots_inside(grid.reversals, &x_edges, &y_edges)?;
        Ok(Map {
            x_edges,
            y_edges,
            levels,
            u_max,
            roots,
            title: String::new(),
        })
    }
}

/// Checks that the sweep is not empty and that its velocities fill the
/// grid of its ratios and frequencies.
fn check_shape(grid: &VelocityGrid<'_>) -> Result<()> {
    let bad = |message: String| Error::InvalidInput {
        name: "sweep".to_string(),
        message,
    };
    let (nr, nf) = (grid.ratios.len(), grid.frequencies_hz.len());
    if nr == 0 || nf == 0 {
        return Err(bad(format!(
            "nothing to plot: {nr} ratios x {nf} frequencies"
        )));
    }
    if nr.checked_mul(nf) != Some(grid.velocity_m_s.len()) {
        return Err(bad(format!(
            "{} points do not fill a grid of {nr} ratios x {nf} frequencies",
            grid.velocity_m_s.len()
        )));
    }
    Ok(())
}

/// The quantised colour level of every velocity of the sweep and the
/// colour limit `max |U|` (um/s; 1 if every velocity is zero), refusing a
/// velocity that is not finite.
fn colour_levels(grid: &VelocityGrid<'_>) -> Result<(Vec<u8>, f64)> {
    let nf = grid.frequencies_hz.len();
    let mut u_max = 0.0f64;
    for (i, &u) in grid.velocity_m_s.iter().enumerate() {
        if !u.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".to_string(),
                context: format!(
                    "ratio {}, {} Hz",
                    grid.ratios[i / nf],
                    grid.frequencies_hz[i % nf]
                ),
            });
        }
        u_max = u_max.max(u.abs() * 1e6);
    }
    if !u_max.is_finite() {
        return Err(Error::NonFinite {
            quantity: "velocity (um/s)".to_string(),
            context: "max |U| of the sweep".to_string(),
        });
    }
    if u_max == 0.0 {
        // All zero (identical tails): white cells, a bar of +-1 um/s.
        u_max = 1.0;
    }
    let levels = grid
        .velocity_m_s
        .iter()
        .map(|u| level(compress(u * 1e6, u_max)))
        .collect();
    Ok((levels, u_max))
}

/// The reversal frequencies inside the map's cell edges `x_edges` x
/// `y_edges`, per ratio, refusing a ratio or root that is not finite.
fn roots_inside(
    reversals: &[(f64, Vec<f64>)],
    x_edges: &[f64],
    y_edges: &[f64],
) -> Result<Vec<(f64, Vec<f64>)>> {
    let mut roots = Vec::with_capacity(reversals.len());
    for (ratio, found) in reversals {
        if !ratio.is_finite() || found.iter().any(|f| !f.is_finite()) {
            return Err(Error::NonFinite {
                quantity: "reversal frequency".to_string(),
                context: format!("ratio {ratio}"),
            });
        }
        // Roots outside the plotted region (from another sweep) are
        // left out rather than drawn over the axes.
        let (rx, fy) = (x_edges, y_edges);
        if *ratio >= rx[0] && *ratio <= rx[rx.len() - 1] {
            let inside = |f: &&f64| **f >= fy[0] && **f <= fy[fy.len() - 1];
            roots.push((*ratio, found.iter().filter(inside).copied().collect()));
        }
    }
    Ok(roots)
}

/// The signed compression `c = sign(u) (|u| / u_max)^GAMMA`, in `[-1, 1]`;
/// zero everywhere when `u_max` is zero.
fn compress(u: f64, u_max: f64) -> f64 {
    if u_max > 0.0 {
        (u.abs() / u_max).min(1.0).powf(GAMMA).copysign(u)
    } else {
        0.0
    }
}

/// Quantises `c` in `[-1, 1]` to a level in `0..=254`; 127 is zero.
fn level(c: f64) -> u8 {
    ((c.clamp(-1.0, 1.0) + 1.0) * HALF_LEVELS).round() as u8
}

/// The colour of a level: the diverging scale at `c = level / 127 - 1`.
fn level_colour(level: u8) -> RGBColor {
    ramp(&STOPS, f64::from(level) / HALF_LEVELS - 1.0)
}

/// The colour bar's axis: velocity in µm/s, placed by the same compression
/// as the colours, with ticks at round values and at both ends.
struct SqrtAxis {
    u_max: f64,
    ticks: Vec<f64>,
}

impl SqrtAxis {
    /// The axis over `[-u_max, u_max]` (µm/s) drawn `height` px tall.
    fn new(u_max: f64, height: i32) -> SqrtAxis {
        SqrtAxis {
            u_max,
            ticks: ticks(u_max, tick_gap(height)),
        }
    }

    /// The label of tick `v`: an end of the scale with three significant
    /// digits, a round value as it is.
    fn label(&self, v: f64) -> String {
        if (v.abs() - self.u_max).abs() <= 1e-9 * self.u_max {
            super::axes::significant(v, 3)
        } else {
            tick_label(v)
        }
    }
}

/// The least spacing of the colour bar's ticks in the compressed
/// coordinate `c` (which spans 2 over the bar's `height` px): 0.13, or
/// more where 22 px between labels would be closer.
fn tick_gap(height: i32) -> f64 {
    0.13f64.max(2.0 * 22.0 / f64::from(height.max(1)))
}

impl Ranged for SqrtAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = (compress(*value, self.u_max) + 1.0) / 2.0;
        limit.0 + (f64::from(limit.1 - limit.0) * t).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        -self.u_max..self.u_max
    }
}

/// Tick values for a sqrt-compressed axis over `[-u_max, u_max]`: both
/// ends, zero, and round values (1, 2, 5 times a power of ten) between,
/// spaced at least `gap` apart in `c` and that far from the ends and from
/// zero; symmetric and increasing.
fn ticks(u_max: f64, gap: f64) -> Vec<f64> {
    if u_max.is_nan() || u_max <= 0.0 {
        return vec![0.0];
    }
    let top = u_max.log10().floor() as i32;
    let mut positive = vec![u_max];
    let mut last_c = 1.0;
    'outer: for k in (top - 8..=top).rev() {
        for m in [5.0, 2.0, 1.0] {
            let v = if k >= 0 {
                m * 10f64.powi(k)
            } else {
                m / 10f64.powi(-k)
            };
            if v > u_max * (1.0 + 1e-12) {
                continue;
            }
            let c = compress(v, u_max);
            if c < gap.max(0.15) {
                break 'outer;
            }
            if last_c - c >= gap {
                positive.push(v);
                last_c = c;
            }
        }
    }
    let mut all: Vec<f64> = positive.iter().map(|v| -v).collect();
    all.push(0.0);
    all.extend(positive.iter().rev());
    all
}

impl Picture for Map {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        draw(root, self)
    }
}

/// Draws the whole picture on `root` (which must start at pixel (0, 0)):
/// the title, the heatmap with its reversals, and the colour bar.
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &Map) -> DrawResult {
    root.fill(&WHITE).map_err(msg)?;
    let body = titled(root, map.title.as_str(), 22)?;
    // The colour bar keeps its 115 px at the right, the map takes the rest.
    let (width, height) = body.dim_in_pixel();
    let (left, right) = body.split_horizontally(width as i32 - 115);
    let (top, bottom) = (8u32, 55u32);
    draw_heatmap(root, &left, map, (top, bottom))?;
    let bar_height = height as i32 - (top + bottom) as i32;
    draw_bar(root, &right, map, (top, bottom), bar_height)
}

/// Draws the heatmap on `left` (cells on `root`) with `top` and `bottom`
/// margins in px: its cells, its axes and the reversal frequencies.
fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    left: &DrawingArea<DB, Shift>,
    map: &Map,
    (top, bottom): (u32, u32),
) -> DrawResult {
    let (x0, x1) = (map.x_edges[0], map.x_edges[map.x_edges.len() - 1]);
    let (y0, y1) = (map.y_edges[0], map.y_edges[map.y_edges.len() - 1]);
    let mut chart = ChartBuilder::on(left)
        .margin_top(top)
        .margin_right(12)
        .margin_left(6)
        .x_label_area_size(bottom)
        .y_label_area_size(62)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(msg)?;
    let (px, py) = pixel_edges(&chart, &map.x_edges, &map.y_edges);
    let nf = map.y_edges.len() - 1;
    draw_cells(root, &px, &py, |r, f| {
        Some(level_colour(map.levels[r * nf + f]))
    })?;
    draw_axes(
        root,
        &mut chart,
        (x0..x1, y0..y1),
        ("length ratio l_long / l_short", "frequency (Hz)"),
        AXIS_TICKS,
        TickLabels::Decimals,
    )?;
    draw_reversals(&mut chart, map)
}

/// Draws the colour bar on `right` (its colours on `root`) with `top` and
/// `bottom` margins in px, `bar_height` px tall, labelled in µm/s.
fn draw_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    right: &DrawingArea<DB, Shift>,
    map: &Map,
    (top, bottom): (u32, u32),
    bar_height: i32,
) -> DrawResult {
    let mut bar = ChartBuilder::on(right)
        .margin_top(top)
        .margin_left(14)
        .x_label_area_size(bottom)
        .margin_right(6)
        .right_y_label_area_size(72)
        .build_cartesian_2d(0f64..1f64, SqrtAxis::new(map.u_max, bar_height))
        .map_err(msg)?;
    let (bx0, by0) = bar.backend_coord(&(0.0, map.u_max));
    let (bx1, by1) = bar.backend_coord(&(1.0, -map.u_max));
    draw_colour_bar(root, (bx0, by0), (bx1, by1), |t| {
        level_colour(level(2.0 * t - 1.0))
    })?;
    let axis = SqrtAxis::new(map.u_max, bar_height);
    let fmt = |v: &f64| axis.label(*v);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .x_labels(0)
        .y_labels(20)
        .set_all_tick_mark_size(5)
        .y_label_formatter(&fmt)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .y_desc("velocity (µm/s), sqrt colour scale")
        .draw()
        .map_err(msg)?;
    Ok(())
}

/// Draws the reversal frequencies: every root as a point, consecutive
/// single-root rows joined by a black line, and a legend entry.
fn draw_reversals<'a, DB: DrawingBackend + 'a, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    map: &Map,
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (ratio, roots) in &map.roots {
        if roots.len() == 1 {
            current.push((*ratio, roots[0]));
        } else {
            if current.len() > 1 {
                lines.push(std::mem::take(&mut current));
            }
            current.clear();
        }
    }
    if current.len() > 1 {
        lines.push(current);
    }
    for line in &lines {
        chart
            .draw_series(LineSeries::new(line.iter().copied(), BLACK.stroke_width(2)))
            .map_err(msg)?;
    }
    let points: Vec<(f64, f64)> = map
        .roots
        .iter()
        .flat_map(|(ratio, roots)| roots.iter().map(move |&f| (*ratio, f)))
        .collect();
    if points.is_empty() {
        return Ok(());
    }
    let with_line = !lines.is_empty();
    chart
        .draw_series(points.iter().map(|&p| Circle::new(p, 2, BLACK.filled())))
        .map_err(msg)?
        .label("reversal frequency")
        .legend(move |(x, y)| {
            let line = if with_line {
                vec![(x, y), (x + 20, y)]
            } else {
                vec![]
            };
            EmptyElement::at((x, y))
                + PathElement::new(
                    line.into_iter()
                        .map(|(a, b)| (a - x, b - y))
                        .collect::<Vec<_>>(),
                    BLACK.stroke_width(2),
                )
                + Circle::new((10, 0), 3, BLACK.filled())
        });
    draw_legend(chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}
