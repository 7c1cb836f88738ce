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
use crate::lm::{LeastSquares, LmParams, minimise};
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
            let sd = positive_sd(r.sd_hz, "sd_hz", r.line)?;
            out.push(Observation {
                kind: "reversal",
                ratio: r.ratio,
                frequency_hz: None,
                observed: f,
                sd,
                short_length_um: r.short_length_um,
                line: r.line,
            });
        }
    }
    for s in &data.speeds {
        let sd = positive_sd(s.sd_um_s, "sd_um_s", s.line)?;
        out.push(Observation {
            kind: "speed",
            ratio: s.ratio,
            frequency_hz: Some(s.frequency_hz),
            observed: s.velocity_um_s,
            sd,
            short_length_um: s.short_length_um,
            line: s.line,
        });
    }
    Ok(out)
}

fn positive_sd(sd: Option<f64>, column: &str, line: usize) -> Result<f64> {
    match sd {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        other => Err(Error::InvalidInput {
            name: format!("line {line}: {column}"),
            message: format!(
                "{} cannot weight a fit: expected a standard deviation > 0",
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
        let what = format!("line {}", o.line);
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
        match self.setup.predictor.kind {
            crate::predict::ModelKind::Steady => acc.cbrt().max(1e-6),
            crate::predict::ModelKind::Nonlinear => acc.sqrt().max(1e-3),
        }
    }

    fn central(&self) -> bool {
        self.setup.predictor.kind == crate::predict::ModelKind::Steady
    }
}

impl LeastSquares for Problem<'_> {
    fn residuals(&self, x: &[f64]) -> Result<Option<Vec<f64>>> {
        let robot = self.robot(x);
        if robot.validate().is_err() {
            return Ok(None);
        }
        let p = match self.predictions(x) {
            Ok(p) => p,
            // A trial point where the model fails numerically is refused,
            // like one without a reversal; input errors stay errors.
            Err(e) if !e.is_input_error() => return Ok(None),
            Err(e) => return Err(e),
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
            let up = if x[j] + h <= hi[j] { h } else { -h };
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
            if central {
                let a = values[k].as_ref().ok_or_else(fail)?;
                let b = values[k + 1].as_ref().ok_or_else(fail)?;
                for i in 0..r.len() {
                    jac[(i, j)] = (a[i] - b[i]) / (2.0 * d);
                }
                k += 2;
            } else {
                let a = values[k].as_ref().ok_or_else(fail)?;
                for i in 0..r.len() {
                    jac[(i, j)] = (a[i] - r[i]) / d;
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

fn fit_observations(data: &FitData, obs: &[Observation], setup: &FitSetup) -> Result<FitResult> {
    check_setup(setup, obs)?;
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
    // The start must be evaluable: say which observation is not.
    let start = problem.predictions(&x0)?;
    if let Some(k) = start.iter().position(Option::is_none) {
        return Err(Error::Numerical {
            what: format!(
                "the fit's start: the model ({}, geometry {}) has no reversal for the group of ratio {} (line {}); start from other parameters",
                setup.predictor.kind.name(),
                setup.geometry,
                obs[k].ratio,
                obs[k].line
            ),
            residual: f64::NAN,
            tolerance: 0.0,
        });
    }
    let (lo, hi) = bounds_internal(&problem);
    let mut run = minimise(&problem, &x0, &lo, &hi, &setup.lm)?;
    let predicted = problem.predictions(&run.x)?;
    let (cov, identifiable) = covariance(&run.jacobian, &problem, &predicted, obs);
    // A parameter the data do not determine has only drifted on the noise
    // of the finite differences: it goes back to its start.
    if identifiable.iter().any(|&i| !i) {
        for (j, &ok) in identifiable.iter().enumerate() {
            if !ok {
                run.x[j] = x0[j];
            }
        }
        let r = problem.residuals(&run.x)?.ok_or_else(|| Error::Numerical {
            what: "the fit: the model cannot be evaluated with the unidentifiable parameters at their start".into(),
            residual: f64::NAN,
            tolerance: 0.0,
        })?;
        run.chi_square = r.iter().map(|v| v * v).sum();
    }
    let predicted = problem.predictions(&run.x)?;
    let mut robot = problem.robot(&run.x);
    for (u, _) in setup
        .unknowns
        .iter()
        .zip(&identifiable)
        .filter(|(_, ok)| !**ok)
    {
        u.parameter
            .set(&mut robot, u.parameter.get(&setup.reference));
    }
    let residuals: Vec<Residual> = obs
        .iter()
        .zip(&predicted)
        .map(|(o, p)| residual(o, *p))
        .collect();
    let n = setup.unknowns.len();
    let dof = obs.len().saturating_sub(n);
    let scale = (dof > 0).then(|| (run.chi_square / dof as f64).sqrt());
    let estimates: Vec<Estimate> = setup
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| {
            let value = u.parameter.get(&robot);
            let sd_internal = identifiable[j].then(|| cov[(j, j)].max(0.0).sqrt());
            let stderr = sd_internal.map(|s| {
                if u.parameter.is_positive() {
                    value * s
                } else {
                    s
                }
            });
            let tol = 1e-9 * (1.0 + run.x[j].abs());
            Estimate {
                parameter: u.parameter,
                value,
                stderr,
                stderr_scaled: stderr.zip(scale).map(|(s, k)| s * k),
                identifiable: identifiable[j],
                at_bound: (run.x[j] - lo[j]).abs() < tol || (run.x[j] - hi[j]).abs() < tol,
                start: u.parameter.get(&setup.reference),
                bounds: (u.lower, u.upper),
            }
        })
        .collect();
    let correlation = (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    (identifiable[a] && identifiable[b])
                        .then(|| cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt())
                        .filter(|v| v.is_finite())
                })
                .collect()
        })
        .collect();
    let no_reversal = no_reversal_checks(data, &robot, setup)?;
    Ok(FitResult {
        geometry: setup.geometry,
        model: setup.predictor.kind.name(),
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

/// `(J^T J)^+` over the singular values of `J` above the finite-difference
/// noise floor, and which parameters lie in the resolved subspace.
fn covariance(
    jac: &DMatrix<f64>,
    problem: &Problem,
    predicted: &[Option<f64>],
    obs: &[Observation],
) -> (DMatrix<f64>, Vec<bool>) {
    let n = jac.ncols();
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
    let svd = jac.clone().svd(false, true);
    let v_t = svd.v_t.expect("asked for V^T");
    let s_max = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let floor = (10.0 * noise).max(1e-9 * s_max);
    let mut cov = DMatrix::zeros(n, n);
    let mut unresolved = vec![0.0f64; n];
    for (k, &s) in svd.singular_values.iter().enumerate() {
        let row = v_t.row(k);
        if s > floor {
            for a in 0..n {
                for b in 0..n {
                    cov[(a, b)] += row[a] * row[b] / (s * s);
                }
            }
        } else {
            for (a, w) in unresolved.iter_mut().enumerate() {
                *w += row[a] * row[a];
            }
        }
    }
    // Fewer singular values than unknowns (more unknowns than residuals).
    let resolved_weight: Vec<f64> = (0..n)
        .map(|a| {
            (0..svd.singular_values.len())
                .filter(|&k| svd.singular_values[k] > floor)
                .map(|k| v_t[(k, a)] * v_t[(k, a)])
                .sum()
        })
        .collect();
    let identifiable = (0..n)
        .map(|a| resolved_weight[a] > 0.5 && unresolved[a] < 0.5)
        .collect();
    (cov, identifiable)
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
            let rr = setup
                .geometry
                .robot(robot, r.ratio, r.short_length_um, &what)?;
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
            message: "needs at least 2 observations".into(),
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
