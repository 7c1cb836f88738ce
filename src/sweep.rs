//! Grids, parallel sweeps over (ratio, frequency), and reversal frequencies
//! (the paper's Figure 2a).
//!
//! A sweep solves the steady model at every point of a ratio x frequency
//! grid, in parallel with rayon. Each point is computed independently and
//! results are collected in input order (ratio outer, frequency inner), so
//! the output is the same, bit for bit, whatever the number of threads.
//!
//! A reversal frequency is a root in `f` of the mean velocity `U(ratio, f)`.
//! Every sign change of `U` between neighbouring grid frequencies is refined
//! by Brent's method ([`crate::roots`]) to a relative tolerance of `1e-10`
//! (MODEL.md asks for `1e-9`). Values with `|U|` below `zero_tolerance` times
//! the velocity scale `(|F_A| + |F_B| + |F_h|) / xi` are treated as zero and
//! skipped when looking for sign changes: a robot with identical tails has
//! `U = 0` up to round-off at every frequency, and its round-off signs are no
//! reversals. Two roots closer together than the grid spacing can be missed;
//! refine the grid to find them.

use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::roots::{BrentParams, brent};
use crate::swim::{SteadyModel, SteadyParams};
use rayon::prelude::*;

/// Largest number of values on one grid axis.
pub const MAX_GRID_VALUES: usize = 1_000_000;
/// Largest number of points in one sweep.
pub const MAX_SWEEP_POINTS: usize = 50_000_000;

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
        let grid = if text.contains(':') {
            let parts: Vec<&str> = text.split(':').collect();
            if parts.len() != 3 {
                return Err(bad(format!("'{text}' has {} fields; {forms}", parts.len())));
            }
            let (start, stop) = (number(parts[0])?, number(parts[1])?);
            let count: usize = parts[2].trim().parse().map_err(|_| {
                bad(format!(
                    "COUNT '{}' is not a whole number >= 1; {forms}",
                    parts[2]
                ))
            })?;
            Grid::range(flag, start, stop, count)?
        } else {
            let values = text.split(',').map(number).collect::<Result<Vec<f64>>>()?;
            Grid::list(flag, values)?
        };
        // A lower bound of 0 is open: frequencies must be positive.
        let range = if min == 0.0 {
            format!("(0, {max:e}]")
        } else {
            format!("[{min}, {max}]")
        };
        for &v in &grid.values {
            let above = if min == 0.0 { v > 0.0 } else { v >= min };
            if !(above && v <= max) {
                return Err(Error::invalid(flag, v, format!("every value in {range}")));
            }
        }
        Ok(grid)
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
        let values = (0..count)
            .map(|i| {
                let i = i as f64;
                (start * (n - i) + stop * i) / n
            })
            .collect();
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

/// Parameters of sweeps and reversal searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepParams {
    /// The steady solver's parameters (beam model, residual tolerance).
    pub steady: SteadyParams,
    /// Root refinement: relative tolerance `1e-10` by default.
    pub brent: BrentParams,
    /// `|U|` below this times the velocity scale counts as zero when
    /// looking for sign changes. Default `1e-9`.
    pub zero_tolerance: f64,
}

impl Default for SweepParams {
    fn default() -> Self {
        SweepParams {
            steady: SteadyParams::default(),
            brent: BrentParams::default(),
            zero_tolerance: 1e-9,
        }
    }
}

/// The steady result at one grid point, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepPoint {
    /// Length ratio `l_B / l_A`.
    pub ratio: f64,
    /// Drive frequency (Hz).
    pub frequency: f64,
    /// Mean velocity (m/s), positive toward +x (long tail pushing).
    pub velocity: f64,
    /// Head angle amplitude `|theta|` (rad).
    pub head_angle_amplitude: f64,
    /// Head lateral amplitude `|Y_h|` (m).
    pub head_lateral_amplitude: f64,
    /// Mean x force on the short tail A (N).
    pub thrust_short: f64,
    /// Mean x force on the long tail B (N).
    pub thrust_long: f64,
    /// Mean x force on the head (N).
    pub thrust_head: f64,
    /// Sperm number of the short tail.
    pub sperm_short: f64,
    /// Sperm number of the long tail.
    pub sperm_long: f64,
    /// Relative residual of the lateral balances.
    pub balance_residual: f64,
    /// `(|F_A| + |F_B| + |F_h|) / xi` (m/s): the velocity one tail alone
    /// would give, the scale against which `velocity` is judged zero.
    pub velocity_scale: f64,
}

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
    /// The results at ratio index `r`, over all frequencies.
    pub fn row(&self, r: usize) -> &[SweepPoint] {
        let n = self.frequencies.len();
        &self.points[r * n..(r + 1) * n]
    }
}

/// The reversal frequencies found at one ratio.
#[derive(Debug, Clone, PartialEq)]
pub struct ReversalRow {
    /// Length ratio.
    pub ratio: f64,
    /// Reversal frequencies (Hz), increasing. Empty if `U` keeps its sign
    /// over the grid.
    pub roots: Vec<f64>,
    /// True if `U` is zero (to `zero_tolerance`) at every grid frequency,
    /// as for identical tails: no direction, so no reversal.
    pub balanced: bool,
}

/// The steady models of `robot` at each ratio.
fn models(robot: &Robot, ratios: &[f64], params: &SweepParams) -> Result<Vec<SteadyModel>> {
    ratios
        .iter()
        .map(|&r| SteadyModel::new(&robot.with_ratio(r).swimmer()?, params.steady))
        .collect()
}

fn point(model: &SteadyModel, ratio: f64, frequency: f64) -> Result<SweepPoint> {
    let s = model.solve(frequency)?;
    let p = SweepPoint {
        ratio,
        frequency,
        velocity: s.velocity,
        head_angle_amplitude: s.head_angle.norm(),
        head_lateral_amplitude: s.head_lateral.norm(),
        thrust_short: s.thrust_a,
        thrust_long: s.thrust_b,
        thrust_head: s.thrust_head,
        sperm_short: s.sperm_numbers[0],
        sperm_long: s.sperm_numbers[1],
        balance_residual: s.balance_residual,
        velocity_scale: (s.thrust_a.abs() + s.thrust_b.abs() + s.thrust_head.abs()) / s.axial_drag,
    };
    let fields = [
        ("velocity", p.velocity),
        ("head angle amplitude", p.head_angle_amplitude),
        ("head lateral amplitude", p.head_lateral_amplitude),
        ("thrust", p.thrust_short + p.thrust_long + p.thrust_head),
        ("balance residual", p.balance_residual),
    ];
    for (name, v) in fields {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: name.into(),
                context: format!("ratio {ratio}, {frequency} Hz"),
            });
        }
    }
    Ok(p)
}

/// Points per parallel work unit (and per progress report).
const BLOCK: usize = 256;

/// Solves the steady model of `robot` at every (ratio, frequency) of the
/// grid, in parallel. `progress` is called with the number of points just
/// finished, from any thread. Validates every ratio's robot first.
pub fn sweep(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    params: &SweepParams,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Sweep> {
    let (nr, nf) = (ratios.len(), frequencies.len());
    let total = nr
        .checked_mul(nf)
        .filter(|&n| n <= MAX_SWEEP_POINTS)
        .ok_or_else(|| {
            Error::invalid(
                "grid points (ratios x frequencies)",
                nr as f64 * nf as f64,
                format!("at most {MAX_SWEEP_POINTS}"),
            )
        })?;
    let models = models(robot, ratios.values(), params)?;
    let freqs = frequencies.values();
    let blocks: Vec<Vec<SweepPoint>> = (0..total.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| {
            let range = b * BLOCK..((b + 1) * BLOCK).min(total);
            let n = range.len() as u64;
            let out = range
                .map(|i| point(&models[i / nf], ratios.values()[i / nf], freqs[i % nf]))
                .collect::<Result<Vec<_>>>();
            progress(n);
            out
        })
        .collect::<Result<_>>()?;
    Ok(Sweep {
        ratios: ratios.values().to_vec(),
        frequencies: freqs.to_vec(),
        points: blocks.into_iter().flatten().collect(),
    })
}

/// The steady points with indices `range` of the row-major grid `ratios` x
/// `frequencies` (point `i` is ratio `i / nf`, frequency `i % nf`),
/// computed in parallel: one chunk of a sharded or resumable sweep, equal
/// bit for bit to the same points of [`sweep`].
pub fn sweep_points(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    params: &SweepParams,
    range: std::ops::Range<usize>,
) -> Result<Vec<SweepPoint>> {
    let nf = frequencies.len();
    check_range(ratios.len() * nf, &range)?;
    if range.is_empty() {
        return Ok(Vec::new());
    }
    let (r0, r1) = (range.start / nf, (range.end - 1) / nf);
    let models = models(robot, &ratios.values()[r0..=r1], params)?;
    let freqs = frequencies.values();
    range
        .into_par_iter()
        .map(|i| point(&models[i / nf - r0], ratios.values()[i / nf], freqs[i % nf]))
        .collect()
}

/// Fails unless `range` lies within a grid of `total` points.
fn check_range(total: usize, range: &std::ops::Range<usize>) -> Result<()> {
    if range.start > range.end || range.end > total {
        return Err(Error::InvalidInput {
            name: "sweep points".into(),
            message: format!("range {range:?} outside the {total} points of the grid"),
        });
    }
    Ok(())
}

/// [`sweep_points`] with the time-domain model (one point per task).
pub fn nonlinear_points(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    params: &NonlinearParams,
    range: std::ops::Range<usize>,
) -> Result<Vec<SweepPoint>> {
    let nf = frequencies.len();
    check_range(ratios.len() * nf, &range)?;
    range
        .into_par_iter()
        .map(|i| {
            nonlinear_point(
                robot,
                ratios.values()[i / nf],
                frequencies.values()[i % nf],
                params,
            )
        })
        .collect()
}

/// Finds the reversal frequencies at every ratio of a finished sweep: each
/// sign change of `U` along the frequency grid, refined by Brent's method.
pub fn reversals_from_sweep(
    robot: &Robot,
    sweep: &Sweep,
    params: &SweepParams,
) -> Result<Vec<ReversalRow>> {
    let models = models(robot, &sweep.ratios, params)?;
    (0..sweep.ratios.len())
        .into_par_iter()
        .map(|r| reversal_row(&models[r], sweep.ratios[r], sweep.row(r), params))
        .collect()
}

/// Sweeps the grid and finds the reversal frequencies at every ratio.
pub fn reversals(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    params: &SweepParams,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<ReversalRow>> {
    let s = sweep(robot, ratios, frequencies, params, progress)?;
    reversals_from_sweep(robot, &s, params)
}

/// Roots of `U` along one row of the grid.
fn reversal_row(
    model: &SteadyModel,
    ratio: f64,
    row: &[SweepPoint],
    params: &SweepParams,
) -> Result<ReversalRow> {
    find_roots(
        &|f| Ok(model.solve(f)?.velocity),
        ratio,
        row,
        params.zero_tolerance,
        &params.brent,
    )
}

/// Sign changes of `U` along `row`, refined by Brent's method on `velocity`.
fn find_roots(
    velocity: &(dyn Fn(f64) -> Result<f64> + Sync),
    ratio: f64,
    row: &[SweepPoint],
    zero_tolerance: f64,
    brent_params: &BrentParams,
) -> Result<ReversalRow> {
    let params = SweepParams {
        zero_tolerance,
        ..SweepParams::default()
    };
    if !(params.zero_tolerance.is_finite() && params.zero_tolerance >= 0.0) {
        return Err(Error::invalid(
            "zero_tolerance",
            params.zero_tolerance,
            "a finite value >= 0",
        ));
    }
    let signed: Vec<&SweepPoint> = row
        .iter()
        .filter(|p| p.velocity.abs() > params.zero_tolerance * p.velocity_scale)
        .collect();
    let mut roots = Vec::new();
    for pair in signed.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        if lo.velocity.signum() != hi.velocity.signum() {
            let info = brent(velocity, lo.frequency, hi.frequency, brent_params)?;
            roots.push(info.root);
        }
    }
    Ok(ReversalRow {
        ratio,
        roots,
        balanced: signed.is_empty(),
    })
}

/// Parameters of the time-domain (nonlinear) sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearParams {
    /// Segments per tail.
    pub transient: crate::swim::transient::TransientParams,
    /// Periodic-state run (its frequency is set per point).
    pub periodic: crate::swim::transient::PeriodicParams,
    /// Root refinement; default relative tolerance `1e-4`, the periodic
    /// tolerance of `U`.
    pub brent: BrentParams,
    /// As [`SweepParams::zero_tolerance`]. Default `1e-6`.
    pub zero_tolerance: f64,
}

impl Default for NonlinearParams {
    fn default() -> Self {
        NonlinearParams {
            transient: crate::swim::transient::TransientParams::default(),
            periodic: crate::swim::transient::PeriodicParams::default(),
            brent: BrentParams {
                rel_tol: 1e-4,
                ..BrentParams::default()
            },
            zero_tolerance: 1e-6,
        }
    }
}

/// The time-domain model at one point, with the ideal drive: heading along
/// the mean field, started from the steady model's shape.
pub fn nonlinear_point(
    robot: &Robot,
    ratio: f64,
    frequency: f64,
    params: &NonlinearParams,
) -> Result<SweepPoint> {
    use crate::swim::transient::{TransientModel, periodic_state, start_from_steady};
    let sw = robot.with_ratio(ratio).swimmer()?;
    let steady = SteadyModel::new(
        &sw,
        SteadyParams {
            beam: crate::BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )?;
    let lin = steady.solve(frequency)?;
    let source = crate::magnet::IdealField {
        magnitude: sw.field,
        signal: crate::magnet::DriveSignal {
            frequency,
            swing: sw.swing,
            heading: 0.0,
        },
    };
    let model = TransientModel::new(&sw, params.transient, &source)?;
    let heading = std::f64::consts::FRAC_PI_2;
    let periodic = crate::swim::transient::PeriodicParams {
        frequency,
        ..params.periodic.clone()
    };
    let r = periodic_state(
        &model,
        start_from_steady(&model, &lin, heading),
        heading,
        &periodic,
    )?;
    let e = nalgebra::Vector2::new(heading.cos(), heading.sin());
    let ([fa, fb, fh], residual) = model.mean_loads(&r.last_period, r.mean_velocity, e)?;
    let p = SweepPoint {
        ratio,
        frequency,
        velocity: r.mean_velocity,
        head_angle_amplitude: r.head_angle_amplitude,
        head_lateral_amplitude: r.head_lateral_amplitude,
        thrust_short: fa,
        thrust_long: fb,
        thrust_head: fh,
        sperm_short: lin.sperm_numbers[0],
        sperm_long: lin.sperm_numbers[1],
        balance_residual: residual,
        velocity_scale: (fa.abs() + fb.abs() + fh.abs()) / steady.axial_drag(),
    };
    for (name, v) in [
        ("velocity", p.velocity),
        ("thrust", fa + fb + fh),
        ("balance residual", residual),
    ] {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: name.into(),
                context: format!("ratio {ratio}, {frequency} Hz (time domain)"),
            });
        }
    }
    Ok(p)
}

/// [`sweep`] with the time-domain model: every point run to its periodic
/// state, in parallel (one point per task), in input order.
pub fn sweep_nonlinear(
    robot: &Robot,
    ratios: &Grid,
    frequencies: &Grid,
    params: &NonlinearParams,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Sweep> {
    let (nr, nf) = (ratios.len(), frequencies.len());
    for &r in ratios.values() {
        robot.with_ratio(r).validate()?;
    }
    let points = (0..nr * nf)
        .into_par_iter()
        .map(|i| {
            let p = nonlinear_point(
                robot,
                ratios.values()[i / nf],
                frequencies.values()[i % nf],
                params,
            );
            progress(1);
            p
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Sweep {
        ratios: ratios.values().to_vec(),
        frequencies: frequencies.values().to_vec(),
        points,
    })
}

/// [`reversals_from_sweep`] with the time-domain model.
pub fn reversals_from_sweep_nonlinear(
    robot: &Robot,
    sweep: &Sweep,
    params: &NonlinearParams,
) -> Result<Vec<ReversalRow>> {
    (0..sweep.ratios.len())
        .into_par_iter()
        .map(|r| {
            let ratio = sweep.ratios[r];
            find_roots(
                &|f| Ok(nonlinear_point(robot, ratio, f, params)?.velocity),
                ratio,
                sweep.row(r),
                params.zero_tolerance,
                &params.brent,
            )
        })
        .collect()
}
