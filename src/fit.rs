//! Calibration: the unknown parameters of a robot from measured reversal
//! frequencies and speeds, with standard errors and a leave-one-out check.
//!
//! Each observation `i` (a reversal frequency `f_i +- s_i` of a group of
//! ratio `r_i`, or a speed `U_i +- s_i` at a frequency) gives a weighted
//! residual `(model_i(p) - observed_i) / s_i`, where the model robot of the
//! observation is the reference robot with the parameters `p` and the
//! tail lengths of the [`Geometry`] hypothesis at `r_i`. The predicted
//! reversal frequency is the robot's lowest one ([`Predictor::first_reversal`]).
//! [`fit`] minimises `chi2 = sum_i residual_i^2` by Levenberg-Marquardt
//! ([`crate::lm`]) inside the user's bounds, on `ln p` for every positive
//! parameter, with the Jacobian by finite differences (central for the
//! steady model, forward for the time-domain model, in parallel).
//!
//! **Standard errors** come from the Jacobian at the minimum, the usual
//! linearised covariance for known measurement sds:
//! `cov(ln p) = (J^T J)^-1`, `stderr(p) = p sqrt(cov_jj)`
//! ([`Estimate::stderr`]); [`Estimate::stderr_scaled`] multiplies it by
//! `sqrt(chi2 / dof)` for when the sds are thought to be underestimated.
//! The inverse is taken on the singular values of `J` above the noise floor
//! of the finite differences; a parameter whose direction lies mostly in
//! the unresolved part is reported as **not identifiable** from these data
//! (no stderr) instead of with a meaningless number. In the steady model,
//! for instance, the reversal frequencies do not depend on the magnetic
//! moment at all, so a moment fitted to reversals alone is not identifiable.
//!
//! **Leave-one-out** ([`leave_one_out`]) refits without each observation in
//! turn and predicts the one left out: a model that only fits shows large
//! held-out errors.
//!
//! Observations of *no* reversal in the band (a `none` row) are not
//! residuals; each fit reports whether its robot of that ratio has a
//! reversal in the band ([`NoReversalCheck`]).

use crate::error::{Error, Result};
use crate::experiment::{ReversalRecord, SpeedRecord};
use crate::geometry::Geometry;
use crate::lm::{LeastSquares, LmParams, LmResult, minimise};
use crate::parameter::Parameter;
use crate::predict::Predictor;
use crate::robot::Robot;
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

/// The measurements a fit uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitData {
    /// Reversal frequencies (rows without a reversal are checks, not residuals).
    pub reversals: Vec<ReversalRecord>,
    /// Mean speeds at given frequencies.
    pub speeds: Vec<SpeedRecord>,
}

/// One parameter to fit, with its start (the reference robot's value) and bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unknown {
    /// Which parameter.
    pub parameter: Parameter,
    /// Lower bound, in the parameter's units.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

/// Everything a fit needs besides the data.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSetup {
    /// The reference robot: starting values, and the lengths the geometry
    /// hypothesis keeps.
    pub reference: Robot,
    /// How the tail lengths follow the ratio.
    pub geometry: Geometry,
    /// The parameters to fit, with bounds.
    pub unknowns: Vec<Unknown>,
    /// The model.
    pub predictor: Predictor,
    /// Stopping rules.
    pub lm: LmParams,
}

/// One observation, as the fit sees it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Observation {
    /// `reversal` or `speed`.
    pub kind: &'static str,
    /// Length ratio of the group.
    pub ratio: f64,
    /// Drive frequency of a speed (Hz); `None` for a reversal.
    pub frequency_hz: Option<f64>,
    /// The measured value: Hz for a reversal, um/s for a speed.
    pub observed: f64,
    /// Its standard deviation, same units.
    pub sd: f64,
    /// Short-tail length stated by the row (um), if any.
    pub short_length_um: Option<f64>,
    /// Where it comes from (file line).
    pub line: usize,
}

impl Observation {
    /// Where it comes from: `reversals line 3`, `speeds line 5`.
    pub fn what(&self) -> String {
        let file = if self.frequency_hz.is_none() {
            "reversals"
        } else {
            "speeds"
        };
        format!("{file} line {}", self.line)
    }

    /// A short label: `reversal r=1.48` or `speed r=1.49 f=3 Hz`.
    pub fn label(&self) -> String {
        match self.frequency_hz {
            None => format!("reversal r={}", self.ratio),
            Some(f) => format!("speed r={} f={f} Hz", self.ratio),
        }
    }
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Which parameter (its name in outputs).
    #[serde(serialize_with = "serialize_parameter")]
    pub parameter: Parameter,
    /// The fitted value, in the parameter's units.
    pub value: f64,
    /// Standard error from `(J^T J)^-1` with the measured sds; `None` if
    /// the parameter is not identifiable from the data.
    pub stderr: Option<f64>,
    /// `stderr * sqrt(chi2 / dof)`; `None` without degrees of freedom.
    pub stderr_scaled: Option<f64>,
    /// False if the data do not determine the parameter (see the module
    /// docs); its value is then the start, where the fit leaves it.
    pub identifiable: bool,
    /// True if the value ended on a bound (its stderr then describes the
    /// curvature, not a confidence interval).
    pub at_bound: bool,
    /// The starting value.
    pub start: f64,
    /// The bounds.
    pub bounds: (f64, f64),
}

fn serialize_parameter<S: serde::Serializer>(
    p: &Parameter,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(p.name())
}

/// An observation next to the fitted model's prediction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    /// The observation.
    #[serde(flatten)]
    pub observation: Observation,
    /// The model's value (Hz or um/s); `None` if the model has no reversal.
    pub predicted: Option<f64>,
    /// `predicted - observed`.
    pub residual: Option<f64>,
    /// `(predicted - observed) / sd`.
    pub normalized: Option<f64>,
}

/// A group observed *without* a reversal in the band, against the model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NoReversalCheck {
    /// Its ratio.
    pub ratio: f64,
    /// The band searched (Hz): the robot's drive band.
    pub band_hz: (f64, f64),
    /// The model's reversal frequencies in the band.
    pub predicted_hz: Vec<f64>,
    /// True if the model has none either.
    pub consistent: bool,
}

/// The outcome of a fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitResult {
    /// The geometry hypothesis.
    #[serde(serialize_with = "serialize_geometry")]
    pub geometry: Geometry,
    /// The model (`steady` or `nonlinear`).
    pub model: &'static str,
    /// The fitted parameters, in the order asked for.
    pub estimates: Vec<Estimate>,
    /// Observed, predicted and residuals at the fitted parameters.
    pub residuals: Vec<Residual>,
    /// The no-reversal groups at the fitted parameters.
    pub no_reversal: Vec<NoReversalCheck>,
    /// `sum of normalized residuals^2`, the objective.
    pub chi_square: f64,
    /// Observations minus fitted parameters.
    pub dof: usize,
    /// Correlation matrix of the identifiable estimates (`None` entries
    /// for the others), in the order of `estimates`.
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Whether the fitted reversal frequencies rise (or fall) with the
    /// ratio as the measured ones do, between the smallest and largest
    /// ratio; `None` with fewer than two reversal observations.
    pub trend_matches: Option<bool>,
    /// Levenberg-Marquardt iterations.
    pub iterations: usize,
    /// True if a convergence test was met.
    pub converged: bool,
    /// The reference robot with the fitted parameters.
    pub robot: Robot,
}

fn serialize_geometry<S: serde::Serializer>(
    g: &Geometry,
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_str(g.name())
}

/// One leave-one-out round: the fit without `held_out`, and its prediction of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldOut {
    /// The observation left out, predicted by the fit of the others.
    pub held_out: Residual,
    /// The parameters fitted without it, in the order of the unknowns.
    pub values: Vec<f64>,
    /// `chi2` of that fit over the observations it used.
    pub chi_square: f64,
    /// True if that fit converged.
    pub converged: bool,
}

/// The observations of `data` that enter the residuals, in order:
/// reversals with a value, then speeds. Missing sds are an error naming
/// the row.
pub fn observations(data: &FitData) -> Result<Vec<Observation>> {
    let mut out = Vec::new();
    for r in &data.reversals {
        if let Some(f) = r.reversal_hz {
            let sd = positive_sd(r.sd_hz, f, "reversals", "sd_hz", r.line)?;
            out.push(Observation {
                kind: "reversal",
                ratio: r.ratio,
                frequency_hz: None,
                observed: f,
                sd,
                short_length_um: r.short_um(),
                line: r.line,
            });
        }
    }
    for s in &data.speeds {
        let sd = positive_sd(s.sd_um_s, s.velocity_um_s, "speeds", "sd_um_s", s.line)?;
        out.push(Observation {
            kind: "speed",
            ratio: s.ratio,
            frequency_hz: Some(s.frequency_hz),
            observed: s.velocity_um_s,
            sd,
            short_length_um: s.short_um(),
            line: s.line,
        });
    }
    Ok(out)
}

/// The sd of a row of `file` (`reversals`, `speeds`), which must be
/// positive and at least `1e-9` of the value (a smaller one would overflow
/// the objective); the error names the file, line and column.
pub fn positive_sd(
    sd: Option<f64>,
    value: f64,
    file: &str,
    column: &str,
    line: usize,
) -> Result<f64> {
    match sd {
        Some(v) if v.is_finite() && v > 0.0 && v >= 1e-9 * value.abs() => Ok(v),
        other => Err(Error::InvalidInput {
            name: format!("{file} line {line}: {column}"),
            message: format!(
                "{} cannot weight a residual: expected a standard deviation > 0 and at least 1e-9 of the value {value}",
                other.map_or("an empty cell".to_string(), |v| v.to_string())
            ),
        }),
    }
}

/// The least-squares problem of one fit, in the internal coordinates
/// (`ln p` for positive parameters).
struct Problem<'a> {
    setup: &'a FitSetup,
    observations: &'a [Observation],
}

impl Problem<'_> {
    fn to_internal(&self, j: usize, v: f64) -> f64 {
        if self.setup.unknowns[j].parameter.is_positive() {
            v.ln()
        } else {
            v
        }
    }
    fn to_value(&self, j: usize, x: f64) -> f64 {
        if self.setup.unknowns[j].parameter.is_positive() {
            x.exp()
        } else {
            x
        }
    }

    /// The reference robot with the internal coordinates `x`.
    fn robot(&self, x: &[f64]) -> Robot {
        let mut r = self.setup.reference.clone();
        for (j, u) in self.setup.unknowns.iter().enumerate() {
            u.parameter.set(&mut r, self.to_value(j, x[j]));
        }
        r
    }

    /// The model's value for `o` (Hz or um/s), `None` without a reversal.
    fn predict(&self, robot: &Robot, o: &Observation) -> Result<Option<f64>> {
        let what = o.what();
        let r = self
            .setup
            .geometry
            .robot(robot, o.ratio, o.short_length_um, &what)?;
        match o.frequency_hz {
            None => self.setup.predictor.first_reversal(&r),
            Some(f) => Ok(Some(self.setup.predictor.velocity(&r, f)? * 1e6)),
        }
    }

    fn predictions(&self, x: &[f64]) -> Result<Vec<Option<f64>>> {
        let robot = self.robot(x);
        self.observations
            .par_iter()
            .map(|o| self.predict(&robot, o))
            .collect()
    }

    /// Finite-difference step in internal coordinates.
    fn step(&self) -> f64 {
        let acc = self.setup.predictor.relative_accuracy();
        if self.setup.predictor.model.is_steady() {
            acc.cbrt().max(1e-6)
        } else {
            acc.sqrt().max(1e-3)
        }
    }

    fn central(&self) -> bool {
        self.setup.predictor.model.is_steady()
    }
}

impl LeastSquares for Problem<'_> {
    fn residuals(&self, x: &[f64]) -> Result<Option<Vec<f64>>> {
        let robot = self.robot(x);
        if robot.validate().is_err() {
            return Ok(None);
        }
        // A trial point where a row's robot is not valid (a tail too short
        // for its radius) or the model fails is refused, like one without a
        // reversal; the start was checked to be evaluable.
        let Ok(p) = self.predictions(x) else {
            return Ok(None);
        };
        Ok(p.into_iter()
            .zip(self.observations)
            .map(|(v, o)| v.map(|v| (v - o.observed) / o.sd))
            .collect())
    }

    fn jacobian(&self, x: &[f64], r: &[f64]) -> Result<DMatrix<f64>> {
        let n = x.len();
        let h = self.step();
        let (lo, hi) = bounds_internal(self);
        // Every perturbed point, evaluated in parallel.
        let mut points = Vec::new();
        for j in 0..n {
            // One-sided: inside the box, on the roomier side if the box is
            // narrower than the step.
            let up = if x[j] + h <= hi[j] {
                h
            } else if x[j] - h >= lo[j] {
                -h
            } else if hi[j] - x[j] >= x[j] - lo[j] {
                hi[j] - x[j]
            } else {
                lo[j] - x[j]
            };
            if self.central() && x[j] - h >= lo[j] && x[j] + h <= hi[j] {
                points.push((j, h, true));
                points.push((j, -h, true));
            } else {
                points.push((j, up, false));
            }
        }
        let values: Vec<Option<Vec<f64>>> = points
            .par_iter()
            .map(|&(j, d, _)| {
                let mut xp = x.to_vec();
                xp[j] += d;
                self.residuals(&xp)
            })
            .collect::<Result<_>>()?;
        let mut jac = DMatrix::zeros(r.len(), n);
        let mut k = 0;
        while k < points.len() {
            let (j, d, central) = points[k];
            let fail = || Error::Numerical {
                what: format!(
                    "the Jacobian of the fit: the model cannot be evaluated next to {}",
                    self.setup.unknowns[j].parameter
                ),
                residual: f64::NAN,
                tolerance: 0.0,
            };
            // A side that cannot be evaluated is replaced by the other one.
            let other = |d: f64| -> Result<Option<Vec<f64>>> {
                let mut xp = x.to_vec();
                xp[j] -= d;
                if xp[j] < lo[j] || xp[j] > hi[j] {
                    return Ok(None);
                }
                self.residuals(&xp)
            };
            if central {
                match (&values[k], &values[k + 1]) {
                    (Some(a), Some(b)) => {
                        for i in 0..r.len() {
                            jac[(i, j)] = (a[i] - b[i]) / (2.0 * d);
                        }
                    }
                    (Some(a), None) => {
                        for i in 0..r.len() {
                            jac[(i, j)] = (a[i] - r[i]) / d;
                        }
                    }
                    (None, Some(b)) => {
                        for i in 0..r.len() {
                            jac[(i, j)] = (r[i] - b[i]) / d;
                        }
                    }
                    (None, None) => return Err(fail()),
                }
                k += 2;
            } else {
                match &values[k] {
                    Some(a) => {
                        for i in 0..r.len() {
                            jac[(i, j)] = (a[i] - r[i]) / d;
                        }
                    }
                    None => {
                        let b = other(d)?.ok_or_else(fail)?;
                        for i in 0..r.len() {
                            jac[(i, j)] = (r[i] - b[i]) / d;
                        }
                    }
                }
                k += 1;
            }
        }
        Ok(jac)
    }
}

fn bounds_internal(p: &Problem) -> (Vec<f64>, Vec<f64>) {
    let lo = (0..p.setup.unknowns.len())
        .map(|j| p.to_internal(j, p.setup.unknowns[j].lower))
        .collect();
    let hi = (0..p.setup.unknowns.len())
        .map(|j| p.to_internal(j, p.setup.unknowns[j].upper))
        .collect();
    (lo, hi)
}

fn check_setup(setup: &FitSetup, observations: &[Observation]) -> Result<()> {
    if setup.unknowns.is_empty() {
        return Err(Error::InvalidInput {
            name: "--fit".into(),
            message: "no parameters to fit".into(),
        });
    }
    for u in &setup.unknowns {
        let name = format!("bounds of {}", u.parameter);
        let start = u.parameter.get(&setup.reference);
        let positive = !u.parameter.is_positive() || u.lower > 0.0;
        let (dlo, dhi) = u.parameter.domain();
        if !(u.lower >= dlo && u.upper <= dhi) {
            return Err(Error::InvalidInput {
                name,
                message: format!(
                    "[{}, {}] leaves the valid range [{dlo}, {dhi}] of {}",
                    u.lower, u.upper, u.parameter
                ),
            });
        }
        if !(u.lower.is_finite() && u.upper.is_finite() && u.lower < u.upper && positive) {
            return Err(Error::InvalidInput {
                name,
                message: format!(
                    "[{}, {}]: expected finite lower < upper{}",
                    u.lower,
                    u.upper,
                    if u.parameter.is_positive() {
                        ", lower > 0"
                    } else {
                        ""
                    }
                ),
            });
        }
        if !(u.lower..=u.upper).contains(&start) {
            return Err(Error::InvalidInput {
                name,
                message: format!(
                    "the starting value {start} (from the robot file) lies outside [{}, {}]",
                    u.lower, u.upper
                ),
            });
        }
    }
    if observations.is_empty() {
        return Err(Error::InvalidInput {
            name: "fit data".into(),
            message: "no observations with a value and an sd to fit".into(),
        });
    }
    Ok(())
}

/// Fits `setup.unknowns` to `data`.
///
/// # Errors
/// [`Error::InvalidInput`] for bad bounds, a start outside them, no
/// observations or a row the geometry cannot build; [`Error::Numerical`]
/// if the model cannot be evaluated at the start (for instance a group
/// without any reversal to compare).
pub fn fit(data: &FitData, setup: &FitSetup) -> Result<FitResult> {
    let obs = observations(data)?;
    fit_observations(data, &obs, setup)
}

/// A run, its internal bounds (lower, upper) and its predictions.
type Run = (LmResult, Vec<f64>, Vec<f64>, Vec<Option<f64>>);

/// One Levenberg-Marquardt run of `setup` (its unknowns all free), from
/// the reference's values.
fn run_once(setup: &FitSetup, obs: &[Observation]) -> Result<Run> {
    let problem = Problem {
        setup,
        observations: obs,
    };
    let x0: Vec<f64> = setup
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| problem.to_internal(j, u.parameter.get(&setup.reference)))
        .collect();
    let (lo, hi) = bounds_internal(&problem);
    let run = minimise(&problem, &x0, &lo, &hi, &setup.lm)?;
    if !run.chi_square.is_finite() {
        return Err(Error::Numerical {
            what: "the fit: the objective chi2 is not finite (an sd far smaller than its value?)"
                .into(),
            residual: run.chi_square,
            tolerance: f64::MAX,
        });
    }
    let predicted = problem.predictions(&run.x)?;
    Ok((run, lo, hi, predicted))
}

fn fit_observations(data: &FitData, obs: &[Observation], setup: &FitSetup) -> Result<FitResult> {
    check_setup(setup, obs)?;
    // The start must be evaluable: say which observation is not.
    {
        let problem = Problem {
            setup,
            observations: obs,
        };
        let x0: Vec<f64> = (0..setup.unknowns.len())
            .map(|j| problem.to_internal(j, setup.unknowns[j].parameter.get(&setup.reference)))
            .collect();
        let start = problem.predictions(&x0)?;
        if let Some(k) = start.iter().position(Option::is_none) {
            return Err(Error::Numerical {
                what: format!(
                    "the fit's start: the model ({}, geometry {}) has no reversal for the group of ratio {} ({}); start from other parameters",
                    setup.predictor.model.name(),
                    setup.geometry,
                    obs[k].ratio,
                    obs[k].what()
                ),
                residual: f64::NAN,
                tolerance: 0.0,
            });
        }
    }
    // Fit; if the data leave some parameters undetermined, fix those at
    // their start and fit the others again, until every free one is
    // determined.
    let n = setup.unknowns.len();
    let mut free: Vec<usize> = (0..n).collect();
    let mut current = setup.reference.clone();
    let (run, lo, hi, predicted, cov) = loop {
        let sub = FitSetup {
            reference: current.clone(),
            unknowns: free.iter().map(|&j| setup.unknowns[j]).collect(),
            ..setup.clone()
        };
        let (run, lo, hi, predicted) = run_once(&sub, obs)?;
        let problem = Problem {
            setup: &sub,
            observations: obs,
        };
        let drop = undetermined(&run.jacobian, &problem, &predicted, obs);
        // The fitted values become the next start.
        current = problem.robot(&run.x);
        if drop.is_empty() {
            let cov = covariance(&run.jacobian);
            break (run, lo, hi, predicted, cov);
        }
        for &k in drop.iter().rev() {
            let j = free.remove(k);
            let p = setup.unknowns[j].parameter;
            p.set(&mut current, p.get(&setup.reference));
        }
        if free.is_empty() {
            return Err(Error::Numerical {
                what: format!(
                    "the fit: the data determine none of {}",
                    setup
                        .unknowns
                        .iter()
                        .map(|u| u.parameter.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                residual: f64::NAN,
                tolerance: 0.0,
            });
        }
    };
    let robot = current;
    let residuals: Vec<Residual> = obs
        .iter()
        .zip(&predicted)
        .map(|(o, p)| residual(o, *p))
        .collect();
    let dof = obs.len().saturating_sub(free.len());
    let scale = (dof > 0).then(|| (run.chi_square / dof as f64).sqrt());
    // Position of unknown j among the free ones.
    let slot = |j: usize| free.iter().position(|&f| f == j);
    let estimates: Vec<Estimate> = setup
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| {
            let value = u.parameter.get(&robot);
            let start = u.parameter.get(&setup.reference);
            let Some(k) = slot(j) else {
                return Estimate {
                    parameter: u.parameter,
                    value,
                    stderr: None,
                    stderr_scaled: None,
                    identifiable: false,
                    at_bound: false,
                    start,
                    bounds: (u.lower, u.upper),
                };
            };
            let s = cov[(k, k)].max(0.0).sqrt();
            let stderr = if u.parameter.is_positive() {
                value * s
            } else {
                s
            };
            let tol = 1e-9 * (1.0 + run.x[k].abs());
            Estimate {
                parameter: u.parameter,
                value,
                stderr: Some(stderr),
                stderr_scaled: scale.map(|c| stderr * c),
                identifiable: true,
                at_bound: (run.x[k] - lo[k]).abs() < tol || (run.x[k] - hi[k]).abs() < tol,
                start,
                bounds: (u.lower, u.upper),
            }
        })
        .collect();
    let correlation = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let (ka, kb) = (slot(a)?, slot(b)?);
                    Some(cov[(ka, kb)] / (cov[(ka, ka)] * cov[(kb, kb)]).sqrt())
                        .filter(|v| v.is_finite())
                })
                .collect()
        })
        .collect();
    let no_reversal = no_reversal_checks(data, &robot, setup)?;
    Ok(FitResult {
        geometry: setup.geometry,
        model: setup.predictor.model.name(),
        estimates,
        trend_matches: trend(&residuals),
        residuals,
        no_reversal,
        chi_square: run.chi_square,
        dof,
        correlation,
        iterations: run.iterations,
        converged: run.converged,
        robot,
    })
}

fn residual(o: &Observation, predicted: Option<f64>) -> Residual {
    Residual {
        observation: o.clone(),
        predicted,
        residual: predicted.map(|p| p - o.observed),
        normalized: predicted.map(|p| (p - o.observed) / o.sd),
    }
}

/// The parameters the data do not determine, in increasing order: while
/// `J` has singular values below the noise floor of its finite
/// differences, the parameter with the largest weight in their singular
/// vectors is set aside and `J` is analysed without its column. (Of two
/// parameters that only enter as a ratio, as `E` and `mu` in the reversal
/// frequencies, the later one is set aside.)
fn undetermined(
    jac: &DMatrix<f64>,
    problem: &Problem,
    predicted: &[Option<f64>],
    obs: &[Observation],
) -> Vec<usize> {
    // Noise of one residual's value, in units of its sd, over the step.
    let acc = problem.setup.predictor.relative_accuracy();
    let noise: f64 = predicted
        .iter()
        .zip(obs)
        .map(|(p, o)| {
            let v = acc * p.unwrap_or(o.observed).abs().max(o.sd) / o.sd;
            v * v
        })
        .sum::<f64>()
        .sqrt()
        / problem.step();
    let mut kept: Vec<usize> = (0..jac.ncols()).collect();
    let mut dropped = Vec::new();
    while !kept.is_empty() {
        let sub = DMatrix::from_fn(jac.nrows(), kept.len(), |i, k| jac[(i, kept[k])]);
        let svd = sub.svd(false, true);
        let v_t = svd.v_t.expect("asked for V^T");
        let s_max = svd.singular_values.iter().copied().fold(0.0, f64::max);
        let floor = (10.0 * noise).max(1e-9 * s_max);
        // Weight of each column in the unresolved directions (with fewer
        // residuals than columns, the missing directions are unresolved too).
        let mut weight = vec![0.0f64; kept.len()];
        let mut resolved = vec![0.0f64; kept.len()];
        for (k, &s) in svd.singular_values.iter().enumerate() {
            for (a, w) in weight.iter_mut().enumerate() {
                if s > floor {
                    resolved[a] += v_t[(k, a)] * v_t[(k, a)];
                } else {
                    *w += v_t[(k, a)] * v_t[(k, a)];
                }
            }
        }
        let unresolved: Vec<f64> = (0..kept.len())
            .map(|a| weight[a].max(1.0 - resolved[a]))
            .collect();
        let worst = (0..kept.len()).max_by(|&a, &b| unresolved[a].total_cmp(&unresolved[b]));
        match worst {
            Some(a) if unresolved[a] > 1e-6 => dropped.push(kept.remove(a)),
            _ => break,
        }
    }
    dropped.sort_unstable();
    dropped
}

/// `(J^T J)^-1` of a Jacobian of full column rank, through its SVD.
fn covariance(jac: &DMatrix<f64>) -> DMatrix<f64> {
    let n = jac.ncols();
    let svd = jac.clone().svd(false, true);
    let v_t = svd.v_t.expect("asked for V^T");
    let mut cov = DMatrix::zeros(n, n);
    for (k, &s) in svd.singular_values.iter().enumerate() {
        for a in 0..n {
            for b in 0..n {
                cov[(a, b)] += v_t[(k, a)] * v_t[(k, b)] / (s * s);
            }
        }
    }
    cov
}

fn trend(residuals: &[Residual]) -> Option<bool> {
    let rev: Vec<&Residual> = residuals
        .iter()
        .filter(|r| r.observation.kind == "reversal")
        .collect();
    let lo = rev
        .iter()
        .min_by(|a, b| a.observation.ratio.total_cmp(&b.observation.ratio))?;
    let hi = rev
        .iter()
        .max_by(|a, b| a.observation.ratio.total_cmp(&b.observation.ratio))?;
    if lo.observation.ratio == hi.observation.ratio {
        return None;
    }
    let measured = hi.observation.observed - lo.observation.observed;
    let model = hi.predicted? - lo.predicted?;
    Some(measured.signum() == model.signum())
}

fn no_reversal_checks(
    data: &FitData,
    robot: &Robot,
    setup: &FitSetup,
) -> Result<Vec<NoReversalCheck>> {
    data.reversals
        .iter()
        .filter(|r| r.reversal_hz.is_none())
        .map(|r| {
            let what = format!("line {}", r.line);
            let rr = setup.geometry.robot(robot, r.ratio, r.short_um(), &what)?;
            let band = (rr.drive.band_hz[0], rr.drive.band_hz[1]);
            let roots = setup.predictor.reversals(&rr, band.0, band.1)?;
            Ok(NoReversalCheck {
                ratio: r.ratio,
                band_hz: band,
                consistent: roots.is_empty(),
                predicted_hz: roots,
            })
        })
        .collect()
}

/// Leave-one-out: for each observation, the fit of all the others and its
/// prediction of the one left out, in the order of [`observations`].
/// Rounds that fail (for instance a fit on too few data whose model loses
/// its reversal) are errors.
pub fn leave_one_out(data: &FitData, setup: &FitSetup) -> Result<Vec<HeldOut>> {
    let obs = observations(data)?;
    if obs.len() < 2 {
        return Err(Error::InvalidInput {
            name: "leave-one-out".into(),
            message: "needs at least 2 observations (with one, skip it: --no-loo)".into(),
        });
    }
    // Rounds run one after the other; each fit is parallel inside.
    (0..obs.len())
        .map(|k| {
            let rest: Vec<Observation> = obs
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, o)| o.clone())
                .collect();
            let reduced = FitData {
                reversals: Vec::new(),
                speeds: Vec::new(),
            };
            let f = fit_observations(&reduced, &rest, setup)?;
            let problem = Problem {
                setup,
                observations: &obs[k..=k],
            };
            let p = problem.predict(&f.robot, &obs[k])?;
            Ok(HeldOut {
                held_out: residual(&obs[k], p),
                values: f.estimates.iter().map(|e| e.value).collect(),
                chi_square: f.chi_square,
                converged: f.converged,
            })
        })
        .collect()
}
