//! What a fit reports: the estimates with their standard errors and
//! identifiability, the residuals, the no-reversal checks and the
//! correlations; and the leave-one-out check.

use super::Fitted;
use super::problem::{FitData, FitSetup, Observation, Predicted, Problem, observations};
use crate::data::geometry::Geometry;
use crate::data::parameter::Parameter;
use crate::error::{Error, Result};
use crate::numerics::stats::GoodnessOfFit;
use crate::robot::Robot;
use rayon::prelude::*;
use serde::Serialize;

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
    /// The sd that weights it: `sd`, widened by the ratio sd through the
    /// model's slope (effective variance, [`crate::study::fit`]).
    pub sd_effective: Option<f64>,
    /// The model's `df/dr` there (Hz per unit ratio), if the ratio sd entered.
    pub slope_hz_per_ratio: Option<f64>,
    /// `(predicted - observed) / sd_effective`.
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
    /// chi2/dof, its p-value, AIC and AICc, with the fitted (identifiable)
    /// parameters as `k`.
    pub goodness: GoodnessOfFit,
    /// What the sds stand for.
    pub sd: super::SdMeaning,
    /// The speeds' sd (um/s) if the fit uses speeds whose sd is assumed
    /// (the same for every speed; the largest otherwise).
    pub assumed_speed_sd: Option<f64>,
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

/// A model against data without fitting anything: the reference robot's
/// residuals and goodness of fit ([`assess`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Assessment {
    /// Observed, predicted and residuals.
    pub residuals: Vec<Residual>,
    /// chi2 over the observations with a prediction, with `k = 0`.
    pub goodness: GoodnessOfFit,
    /// What the sds stand for.
    pub sd: super::SdMeaning,
    /// The speeds' sd if they enter with an assumed one.
    pub assumed_speed_sd: Option<f64>,
}

/// The reference robot of `setup` (its unknowns ignored) against `data`:
/// the residuals weighted as a fit weights them (the sds as `setup.sd`
/// reads them, the ratio sds by effective variance) and the statistics
/// with no fitted parameter. Observations without a model value (no
/// reversal) are left out of chi2 and counted in `undefined`.
pub fn assess(data: &FitData, setup: &FitSetup) -> Result<Assessment> {
    let bare = FitSetup {
        unknowns: Vec::new(),
        ..setup.clone()
    };
    let obs = observations(data, setup.sd)?;
    let problem = Problem {
        setup: &bare,
        observations: &obs,
        weights: None,
    };
    let predicted = problem.predictions(&[])?;
    let residuals: Vec<Residual> = obs
        .iter()
        .zip(&predicted)
        .map(|(o, p)| residual(o, *p))
        .collect();
    let z: Vec<f64> = residuals.iter().filter_map(|r| r.normalized).collect();
    let mut goodness = GoodnessOfFit::new(z.iter().map(|v| v * v).sum(), z.len(), 0)
        .with_variance_term(variance_term(&residuals));
    if z.len() < obs.len() {
        goodness.undefined.insert(
            "residuals",
            format!(
                "{} of {} observations have no model value (no reversal) and are left out",
                obs.len() - z.len(),
                obs.len()
            ),
        );
    }
    Ok(Assessment {
        assumed_speed_sd: assumed_speed_sd(data, &obs),
        residuals,
        goodness,
        sd: setup.sd,
    })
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

/// `o` next to the model's value `predicted`.
pub(super) fn residual(o: &Observation, predicted: Option<Predicted>) -> Residual {
    Residual {
        observation: o.clone(),
        predicted: predicted.map(|p| p.value),
        residual: predicted.map(|p| p.value - o.observed),
        sd_effective: predicted.map(|p| p.sd_effective),
        slope_hz_per_ratio: predicted.and_then(|p| p.slope_per_ratio),
        normalized: predicted.map(|p| (p.value - o.observed) / p.sd_effective),
    }
}

/// The [`FitResult`] of the fit `fitted` of `setup` to `obs`, with the
/// no-reversal rows of `data` checked against it: `stderr(p) = p
/// sqrt(cov_jj)` for positive parameters (`sqrt(cov_jj)` otherwise), scaled
/// by `sqrt(chi2 / dof)`, and the correlations `cov_ab / sqrt(cov_aa
/// cov_bb)` of the identifiable estimates.
pub(super) fn report(
    data: &FitData,
    obs: &[Observation],
    setup: &FitSetup,
    fitted: Fitted,
) -> Result<FitResult> {
    let residuals: Vec<Residual> = obs
        .iter()
        .zip(&fitted.run.predicted)
        .map(|(o, p)| residual(o, *p))
        .collect();
    let goodness = GoodnessOfFit::new(fitted.run.lm.chi_square, obs.len(), fitted.free.len())
        .with_variance_term(variance_term(&residuals));
    let dof = goodness.dof;
    let scale = goodness.reduced_chi_square.map(f64::sqrt);
    let estimates = estimates(setup, &fitted, scale);
    let correlation = correlation(setup.unknowns.len(), &fitted);
    let no_reversal = no_reversal_checks(data, &fitted.robot, setup)?;
    Ok(FitResult {
        geometry: setup.geometry,
        model: setup.predictor.model.name(),
        estimates,
        trend_matches: trend(&residuals),
        residuals,
        no_reversal,
        chi_square: fitted.run.lm.chi_square,
        dof,
        goodness,
        sd: setup.sd,
        assumed_speed_sd: assumed_speed_sd(data, obs),
        correlation,
        iterations: fitted.run.lm.iterations,
        converged: fitted.run.lm.converged,
        robot: fitted.robot,
    })
}

/// `sum ln(sd_eff^2 / sd^2)` over `residuals`: the part of `-2 ln L` that
/// the effective variance adds to chi2, and that differs between models.
fn variance_term(residuals: &[Residual]) -> f64 {
    residuals
        .iter()
        .filter_map(|r| Some((r.sd_effective? / r.observation.sd).powi(2).ln()))
        .sum()
}

/// The speeds' sd if `obs` holds speeds of `data` whose sd is assumed.
fn assumed_speed_sd(data: &FitData, obs: &[Observation]) -> Option<f64> {
    if !data.speed_sd_assumed {
        return None;
    }
    obs.iter()
        .filter(|o| o.kind == "speed")
        .map(|o| o.sd)
        .reduce(f64::max)
}

/// Every unknown's estimate, in the order of `setup.unknowns`; those fixed
/// as not identifiable without a stderr.
fn estimates(setup: &FitSetup, fitted: &Fitted, scale: Option<f64>) -> Vec<Estimate> {
    let (run, cov) = (&fitted.run, &fitted.cov);
    setup
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| {
            let value = u.parameter.get(&fitted.robot);
            let start = u.parameter.get(&setup.reference);
            let Some(k) = fitted.slot(j) else {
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
            let x = &run.lm.x;
            let tol = 1e-9 * (1.0 + x[k].abs());
            Estimate {
                parameter: u.parameter,
                value,
                stderr: Some(stderr),
                stderr_scaled: scale.map(|c| stderr * c),
                identifiable: true,
                at_bound: (x[k] - run.lo[k]).abs() < tol || (x[k] - run.hi[k]).abs() < tol,
                start,
                bounds: (u.lower, u.upper),
            }
        })
        .collect()
}

/// The `n x n` correlation matrix of the unknowns, `None` where one is not
/// identifiable or the value is not finite.
fn correlation(n: usize, fitted: &Fitted) -> Vec<Vec<Option<f64>>> {
    let cov = &fitted.cov;
    (0..n)
        .map(|a| {
            (0..n)
                .map(|b| {
                    let (ka, kb) = (fitted.slot(a)?, fitted.slot(b)?);
                    Some(cov[(ka, kb)] / (cov[(ka, ka)] * cov[(kb, kb)]).sqrt())
                        .filter(|v| v.is_finite())
                })
                .collect()
        })
        .collect()
}

/// Whether the predicted reversal frequencies move with the ratio as the
/// measured ones do, between the smallest and largest ratio.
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

/// The groups observed without a reversal in the band, against the fitted
/// `robot`.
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
    let obs = observations(data, setup.sd)?;
    if obs.len() < 2 {
        return Err(Error::InvalidInput {
            name: "leave-one-out".into(),
            message: "needs at least 2 observations (with one, skip it: --no-loo)".into(),
        });
    }
    // Rounds run in parallel, and each fit is parallel inside.
    (0..obs.len())
        .into_par_iter()
        .map(|k| {
            let rest: Vec<Observation> = obs
                .iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, o)| o.clone())
                .collect();
            let reduced = FitData {
                speed_sd_assumed: data.speed_sd_assumed,
                ..FitData::default()
            };
            let f = super::fit_observations(&reduced, &rest, setup)?;
            let problem = Problem {
                setup,
                observations: &obs[k..=k],
                weights: None,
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
