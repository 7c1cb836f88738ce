//! Grids, parallel sweeps over (ratio, frequency), and reversal frequencies
//! (the paper's Figure 2a).
//!
//! A sweep solves a [`Model`] at every point of a ratio x frequency grid,
//! in parallel with rayon. Each point is computed independently and
//! results are collected in input order (ratio outer, frequency inner), so
//! the output is the same, bit for bit, whatever the number of threads.
//!
//! A reversal frequency is a root in `f` of the mean velocity `U(ratio, f)`.
//! Every sign change of `U` between neighbouring grid frequencies is refined
//! by Brent's method to the model's tolerance (`1e-10` relative for the
//! steady model, `1e-4` for the time-domain one), skipping values within the
//! model's zero tolerance of the velocity scale: the one search of
//! [`crate::model::reversal`] ([docs/model.md section 10](crate::model_doc#10-studies-reversal-search-calibration-uncertainty-design)). Two roots closer
//! together than the grid spacing can be missed; refine the grid to find
//! them.

use crate::error::{Error, Result};
use crate::model::{Model, ReadyModel, reversal};
use crate::robot::Robot;
use rayon::prelude::*;

pub mod csv;

/// Largest number of values on one grid axis.
pub const MAX_GRID_VALUES: usize = 1_000_000;
/// Largest number of points in one sweep.
pub const MAX_SWEEP_POINTS: usize = 50_000_000;

/// The ratios of a sweep by default, as [`Grid::parse`] reads them: the
/// paper's Figure 2a axis, 1 to 2 in steps of 0.01.
pub const DEFAULT_RATIOS: &str = "1:2:101";
/// The frequencies (Hz) of a sweep by default: 1 to 20 Hz in steps of 0.1.
pub const DEFAULT_FREQUENCIES: &str = "1:20:191";

/// The values of one sweep axis: strictly increasing and finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    values: Vec<f64>,
}

impl Grid {
    /// Parses a grid as given on the command line: a list `1.25,1.5,2` or an
    /// inclusive range `START:STOP:COUNT`. `flag` names the flag in errors;
    /// every value must lie in `[min, max]`, or in `(0, max]` if `min` is 0
    /// (a frequency grid).
    pub fn parse(flag: &str, text: &str, min: f64, max: f64) -> Result<Grid> {
        // A lower bound of 0 is open: frequencies must be positive.
        let range = if min == 0.0 {
            format!("(0, {max:e}]")
        } else {
            format!("[{min}, {max}]")
        };
        let inside = |v: f64| (if min == 0.0 { v > 0.0 } else { v >= min }) && v <= max;
        Grid::parse_checked(flag, text, &inside, &range)
    }

    /// [`Grid::parse`] with every value in `domain`.
    pub fn parse_in(flag: &str, text: &str, domain: &crate::domain::Domain) -> Result<Grid> {
        Grid::parse_checked(flag, text, &|v| domain.contains(v), domain.text)
    }

    /// The grid of `values` (a face's numbers, as a list's text would give
    /// them), every one in `domain`; `flag` names the setting in errors.
    pub fn values_in(flag: &str, values: Vec<f64>, domain: &crate::domain::Domain) -> Result<Grid> {
        if let Some(&v) = values.iter().find(|&&v| !domain.contains(v)) {
            return Err(Error::invalid(
                flag,
                v,
                format!("every value in {}", domain.text),
            ));
        }
        Grid::list(flag, values)
    }

    /// [`Grid::parse`] with every value (and a range's START and STOP,
    /// before the range is built) passing `inside`, the valid `range` in
    /// words.
    fn parse_checked(
        flag: &str,
        text: &str,
        inside: &dyn Fn(f64) -> bool,
        range: &str,
    ) -> Result<Grid> {
        let bad = |message: String| Error::InvalidInput {
            name: flag.to_string(),
            message,
        };
        let forms = "expected a list like 1.25,1.5,2 or a range START:STOP:COUNT";
        let number = |s: &str| -> Result<f64> {
            s.trim()
                .parse::<f64>()
                .map_err(|_| bad(format!("'{s}' is not a number; {forms}")))
        };
        let out_of_range =
            |name: String, v: f64| Error::invalid(name, v, format!("every value in {range}"));
        let grid = if text.contains(':') {
            let parts: Vec<&str> = text.split(':').collect();
            if parts.len() != 3 {
                return Err(bad(format!("'{text}' has {} fields; {forms}", parts.len())));
            }
            let (start, stop) = (number(parts[0])?, number(parts[1])?);
            for (end, v) in [("START", start), ("STOP", stop)] {
                if v.is_finite() && !inside(v) {
                    return Err(out_of_range(format!("{flag} {end}"), v));
                }
            }
            let count: usize = parts[2].trim().parse().map_err(|_| {
                bad(format!(
                    "COUNT '{}' is not a whole number >= 1; {forms}",
                    parts[2]
                ))
            })?;
            Grid::range(flag, start, stop, count)?
        } else {
            let values = text.split(',').map(number).collect::<Result<Vec<f64>>>()?;
            if let Some(&v) = values.iter().find(|&&v| !inside(v)) {
                return Err(out_of_range(flag.to_string(), v));
            }
            Grid::list(flag, values)?
        };
        match grid.values.iter().find(|&&v| !inside(v)) {
            Some(&v) => Err(out_of_range(flag.to_string(), v)),
            None => Ok(grid),
        }
    }

    /// `count` values from `start` to `stop` inclusive, evenly spaced:
    /// `x_i = (start (n - 1 - i) + stop i) / (n - 1)`, which is exact at
    /// both ends and correctly rounded for decimal steps such as 1:20:191.
    pub fn range(flag: &str, start: f64, stop: f64, count: usize) -> Result<Grid> {
        if !(1..=MAX_GRID_VALUES).contains(&count) {
            return Err(Error::invalid(
                format!("{flag} COUNT"),
                count as f64,
                format!("a whole number in [1, {MAX_GRID_VALUES}]"),
            ));
        }
        if !(start.is_finite() && stop.is_finite()) {
            return Err(Error::invalid(
                format!("{flag} START/STOP"),
                if start.is_finite() { stop } else { start },
                "finite",
            ));
        }
        if count == 1 {
            if start != stop {
                return Err(Error::invalid(
                    format!("{flag} COUNT"),
                    1.0,
                    format!(">= 2 for a range from {start} to {stop} (COUNT 1 needs START = STOP)"),
                ));
            }
            return Ok(Grid {
                values: vec![start],
            });
        }
        if stop <= start {
            return Err(Error::invalid(
                format!("{flag} STOP"),
                stop,
                format!("> START = {start}"),
            ));
        }
        let n = (count - 1) as f64;
        let values: Vec<f64> = (0..count)
            .map(|i| {
                let i = i as f64;
                (start * (n - i) + stop * i) / n
            })
            .collect();
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidInput {
                name: flag.to_string(),
                message: format!(
                    "the range {start}:{stop}:{count} overflows (its steps exceed the largest number, about 1.8e308)"
                ),
            });
        }
        Grid::list(flag, values)
    }

    /// A grid from explicit values, which must be finite and strictly
    /// increasing.
    pub fn list(flag: &str, values: Vec<f64>) -> Result<Grid> {
        if values.is_empty() || values.len() > MAX_GRID_VALUES {
            return Err(Error::invalid(
                format!("{flag} length"),
                values.len() as f64,
                format!("between 1 and {MAX_GRID_VALUES} values"),
            ));
        }
        for (i, &v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::invalid(flag, v, "finite values"));
            }
            if i > 0 && v <= values[i - 1] {
                return Err(Error::invalid(
                    flag,
                    v,
                    format!("strictly increasing values (it follows {})", values[i - 1]),
                ));
            }
        }
        Ok(Grid { values })
    }

    /// The grid's values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.values.len()
    }

    /// Never true: a grid has at least one value.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }
}

/// The result at one grid point, in SI (see [`crate::model::Point`]).
pub use crate::model::Point as SweepPoint;

/// A whole sweep: `points[r * frequencies.len() + f]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Ratios swept.
    pub ratios: Vec<f64>,
    /// Frequencies swept (Hz).
    pub frequencies: Vec<f64>,
    /// Results, ratio outer, frequency inner.
    pub points: Vec<SweepPoint>,
}

impl Sweep {
    /// The mean velocities (m/s) of the points, ratio outer, frequency
    /// inner: what the velocity map colours.
    pub fn velocities(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.velocity).collect()
    }

    /// The results at ratio index `r`, over all frequencies.
    pub fn row(&self, r: usize) -> &[SweepPoint] {
        let n = self.frequencies.len();
        &self.points[r * n..(r + 1) * n]
    }
}

/// The reversal frequencies found at one ratio.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReversalRow {
    /// Length ratio.
    pub ratio: f64,
    /// Reversal frequencies (Hz), increasing. Empty if `U` keeps its sign
    /// over the grid.
    pub roots: Vec<f64>,
    /// True if `U` is zero (to the model's zero tolerance) at every grid
    /// frequency, as for identical tails: no direction, so no reversal.
    pub balanced: bool,
}

/// `model` prepared for `robot` at each ratio, in parallel (a nonlocal
/// model assembles its hydrodynamics for each).
fn prepared(robot: &Robot, ratios: &[f64], model: &Model) -> Result<Vec<ReadyModel>> {
    ratios
        .par_iter()
        .map(|&r| model.prepare(&robot.with_ratio(r)))
        .collect()
}

/// The number of points of the grid, refused above [`MAX_SWEEP_POINTS`].
pub fn grid_points(ratios: &Grid, frequencies: &Grid) -> Result<usize> {
    let (nr, nf) = (ratios.len(), frequencies.len());
    nr.checked_mul(nf)
        .filter(|&n| n <= MAX_SWEEP_POINTS)
        .ok_or_else(|| {
            Error::invalid(
                "grid points (ratios x frequencies)",
                nr as f64 * nf as f64,
                format!("at most {MAX_SWEEP_POINTS}"),
            )
        })
}

/// Points per parallel work unit (and per progress report): 256 steady
/// points, 8 nonlocal ones, or one time-domain point.
fn block(model: &Model) -> usize {
    match model {
        _ if model.is_nonlocal() => 8,
        _ if model.is_steady() => 256,
        _ => 1,
    }
}

/// Solves `model` for `robot` at every (ratio, frequency) of the grid, in
/// parallel. `progress` advances by the points just finished, from any
/// thread. Validates every ratio's robot first.
pub fn sweep(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    model: &Model,
    progress: &dyn crate::progress::Progress,
) -> Result<Sweep> {
    let total = grid_points(ratios, frequencies)?;
    let points = points_in(robot, ratios, frequencies, model, 0..total, progress)?;
    Ok(Sweep {
        ratios: ratios.values().to_vec(),
        frequencies: frequencies.values().to_vec(),
        points,
    })
}

/// The points with indices `range` of the row-major grid `ratios` x
/// `frequencies` (point `i` is ratio `i / nf`, frequency `i % nf`),
/// computed in parallel: one chunk of a sharded or resumable sweep, equal
/// bit for bit to the same points of [`sweep`].
pub fn sweep_points(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    model: &Model,
    range: std::ops::Range<usize>,
) -> Result<Vec<SweepPoint>> {
    let total = grid_points(ratios, frequencies)?;
    if range.start > range.end || range.end > total {
        return Err(Error::InvalidInput {
            name: "sweep points".into(),
            message: format!("range {range:?} outside the {total} points of the grid"),
        });
    }
    points_in(
        robot,
        ratios,
        frequencies,
        model,
        range,
        &crate::progress::Silent,
    )
}

/// The points `range` of the grid, in parallel: by frequency columns
/// where the ratios' robots share a tail ([`by_columns`]), else in blocks
/// of consecutive points.
fn points_in(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    model: &Model,
    range: std::ops::Range<usize>,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<SweepPoint>> {
    if range.is_empty() {
        return Ok(Vec::new());
    }
    let nf = frequencies.len();
    let (r0, r1) = (range.start / nf, (range.end - 1) / nf);
    let models = prepared(robot, &ratios.values()[r0..=r1], model)?;
    let shared = ReadyModel::shared_tails(&models);
    let grid = Chunk {
        models: &models,
        first_row: r0,
        freqs: frequencies.values(),
        range,
    };
    if shared.contains(&true) {
        return by_columns(&grid, shared, progress);
    }
    let b = block(model);
    let (start, n) = (grid.range.start, grid.range.len());
    let blocks: Vec<Vec<Result<SweepPoint>>> = (0..n.div_ceil(b))
        .into_par_iter()
        .map(|k| {
            let (lo, hi) = (start + k * b, (start + (k + 1) * b).min(grid.range.end));
            let out = (lo..hi).map(|i| grid.point(i, &[None, None])).collect();
            progress.advance((hi - lo) as u64);
            out
        })
        .collect();
    blocks.into_iter().flatten().collect()
}

/// The prepared models of the rows of the points `range` of a grid with
/// the frequencies `freqs` (point `i` is row `i / nf`, frequency `i % nf`).
struct Chunk<'a> {
    models: &'a [ReadyModel],
    first_row: usize,
    freqs: &'a [f64],
    range: std::ops::Range<usize>,
}

impl Chunk<'_> {
    /// The point `i` of the grid, with the tail responses `known`.
    fn point(
        &self,
        i: usize,
        known: &[Option<crate::swim::TailResponse>; 2],
    ) -> Result<SweepPoint> {
        let nf = self.freqs.len();
        self.models[i / nf - self.first_row].point_with(self.freqs[i % nf], known)
    }
}

/// The points of `grid` column by column, in parallel: at each frequency
/// the responses of the tails every row shares (`shared`: the short tail
/// of a fixed-short map, whose length the ratio leaves alone) are formed
/// once and reused by every row, so the points are those of a point by
/// point solve, bit for bit, with about half the beam solutions. The first
/// error in the order of the points is the one returned.
fn by_columns(
    grid: &Chunk<'_>,
    shared: [bool; 2],
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<SweepPoint>> {
    let nf = grid.freqs.len();
    let columns: Vec<Vec<Result<SweepPoint>>> = (0..nf)
        .into_par_iter()
        .map(|j| {
            let known = grid.models[0].tail_responses(shared, grid.freqs[j]);
            let rows = (0..grid.models.len()).map(|r| (grid.first_row + r) * nf + j);
            let column: Vec<_> = rows
                .filter(|i| grid.range.contains(i))
                .map(|i| grid.point(i, &known))
                .collect();
            progress.advance(column.len() as u64);
            column
        })
        .collect();
    let mut columns: Vec<_> = columns.into_iter().map(Vec::into_iter).collect();
    grid.range
        .clone()
        .map(|i| {
            columns[i % nf].next().unwrap_or_else(|| {
                Err(Error::input(
                    "sweep points",
                    format!("point {i} missing from its column"),
                ))
            })
        })
        .collect()
}

/// Finds the reversal frequencies at every ratio of a finished sweep: each
/// sign change of `U` along the frequency grid, refined by Brent's method
/// ([`crate::model::reversal`]).
pub fn reversals_from_sweep(
    robot: &Robot,
    sweep: &Sweep,
    model: &Model,
) -> Result<Vec<ReversalRow>> {
    let all: Vec<usize> = (0..sweep.ratios.len()).collect();
    refine_rows(robot, sweep, model, &all)
}

/// The reversal rows of the ratio indices `rows` of a finished sweep, in
/// parallel: each row refined on its own from its points, so that a row is
/// the same bit for bit whichever rows are refined with it (a resumable
/// run refines its rows chunk by chunk) and on however many threads.
pub fn refine_rows(
    robot: &Robot,
    sweep: &Sweep,
    model: &Model,
    rows: &[usize],
) -> Result<Vec<ReversalRow>> {
    rows.par_iter()
        .map(|&r| {
            let ratio = *sweep.ratios.get(r).ok_or_else(|| Error::InvalidInput {
                name: "sweep rows".into(),
                message: format!("row {r} outside the {} ratios", sweep.ratios.len()),
            })?;
            let prepared = model.prepare(&robot.with_ratio(ratio))?;
            let (roots, balanced) = reversal::roots(
                &prepared,
                sweep.row(r).iter().copied(),
                model.zero_tolerance(),
                reversal::Ends::Evaluated,
                &model.refinement(),
            )?;
            Ok(ReversalRow {
                ratio,
                roots,
                balanced,
            })
        })
        .collect()
}

/// Sweeps the grid and finds the reversal frequencies at every ratio.
pub fn reversals(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    model: &Model,
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<ReversalRow>> {
    let s = sweep(robot, ratios, frequencies, model, progress)?;
    reversals_from_sweep(robot, &s, model)
}

/// The sign changes of `U` along the frequency grid at every ratio of
/// `sweep` (without refining them).
pub fn sign_changes_by_row(sweep: &Sweep, model: &Model) -> Result<Vec<reversal::SignChanges>> {
    (0..sweep.ratios.len())
        .map(|r| reversal::sign_changes(sweep.row(r).iter().copied(), model.zero_tolerance()))
        .collect()
}

/// How many ratios of `sweep` have a sign change of `U` on the grid
/// (without refining it).
pub fn ratios_with_sign_change(sweep: &Sweep, model: &Model) -> Result<usize> {
    let scans = sign_changes_by_row(sweep, model)?;
    Ok(scans.iter().filter(|s| !s.brackets.is_empty()).count())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each point of a map whose rows share the short tail (formed once per
    /// frequency) is bit for bit the point solved on its own, and a chunk
    /// that starts and ends inside rows is the same points of the map.
    #[test]
    fn reused_tail_responses_give_the_points_of_single_solves() {
        for name in ["figure2a", "figure5"] {
            let robot = crate::data::robots::named(name).unwrap();
            let ratios = Grid::parse("ratio", "1:2.5:7", 1.0, 100.0).unwrap();
            let freqs = Grid::parse("freq", "0.5:30:13", 1e-6, 1e6).unwrap();
            let model = Model::steady();
            let models = prepared(&robot, ratios.values(), &model).unwrap();
            assert_eq!(ReadyModel::shared_tails(&models), [true, false], "{name}");
            let all = sweep_points(&robot, &ratios, &freqs, &model, 0..91).unwrap();
            for (i, p) in all.iter().enumerate() {
                let alone = models[i / 13].point(freqs.values()[i % 13]).unwrap();
                assert_eq!(*p, alone, "{name}: point {i}");
            }
            let part = sweep_points(&robot, &ratios, &freqs, &model, 20..61).unwrap();
            assert_eq!(part, all[20..61], "{name}");
        }
    }

    /// Robots whose rows share no tail (each row its own short tail) are
    /// solved point by point, and a single row shares nothing.
    #[test]
    fn rows_without_a_common_tail_share_nothing() {
        let robot = crate::data::robots::named("figure2a").unwrap();
        let m = Model::steady();
        let short = |l: f64| {
            let mut r = robot.clone();
            r.tails.short_length_um = l;
            m.prepare(&r).unwrap()
        };
        assert_eq!(
            ReadyModel::shared_tails(&[short(200.0), short(210.0)]),
            [false, false]
        );
        assert_eq!(ReadyModel::shared_tails(&[short(200.0)]), [false, false]);
    }
}
