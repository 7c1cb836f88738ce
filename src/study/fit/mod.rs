//! Calibration: the unknown parameters of a robot from measured reversal
//! frequencies and speeds, with standard errors and a leave-one-out check.
//!
//! Each observation `i` (a reversal frequency `f_i +- s_i` of a group of
//! ratio `r_i`, or a speed `U_i +- s_i` at a frequency) gives a weighted
//! residual `(model_i(p) - observed_i) / s_i`, where the model robot of the
//! observation is the reference robot with the parameters `p` and the
//! tail lengths of the [`Geometry`](crate::data::geometry::Geometry) hypothesis at `r_i`. The predicted
//! reversal frequency is the robot's lowest one
//! ([`Predictor::first_reversal`](crate::study::predict::Predictor::first_reversal)).
//! [`fit`] minimises `chi2 = sum_i residual_i^2` by Levenberg-Marquardt
//! ([`crate::numerics::lm`]) inside the user's bounds, on `ln p` for every positive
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
//!
//! The setup, the observations and the least-squares problem are in
//! `problem`, the result types and the leave-one-out check in `report`;
//! here the Levenberg-Marquardt runs and the identifiability analysis.

mod ask;
mod implicit;
mod outputs;
mod problem;
pub mod render;
mod request;
mod result;

pub use ask::FitAsk;
pub use outputs::FitFiles;
pub use problem::{
    FitData, FitSetup, Observation, Predicted, RATIO_STEP, SdMeaning, Unknown, observations,
    positive_sd,
};
pub use request::{FitRequest, FitRun, bound, load_data, parse_bound};
pub use result::{
    Assessment, Estimate, FitResult, HeldOut, NoReversalCheck, Residual, assess, leave_one_out,
};

use crate::error::{Error, Result};
use crate::numerics::lm::{LmResult, minimise};
use crate::robot::Robot;
use nalgebra::DMatrix;
use problem::{Problem, bounds_internal, check_setup};

/// Fits `setup.unknowns` to `data`.
///
/// # Errors
/// [`Error::InvalidInput`] for bad bounds, a start outside them, no
/// observations or a row the geometry cannot build; [`Error::Numerical`]
/// if the model cannot be evaluated at the start (for instance a group
/// without any reversal to compare).
pub fn fit(data: &FitData, setup: &FitSetup) -> Result<FitResult> {
    let obs = observations(data, setup.sd)?;
    fit_observations(data, &obs, setup)
}

/// One Levenberg-Marquardt run: its outcome, the internal bounds and the
/// predictions at the minimiser.
struct Run {
    lm: LmResult,
    /// Internal lower bounds.
    lo: Vec<f64>,
    /// Internal upper bounds.
    hi: Vec<f64>,
    /// The model's value for every observation at the minimiser.
    predicted: Vec<Option<Predicted>>,
}

/// The last run of a fit, on the unknowns the data determine.
struct Fitted {
    run: Run,
    /// `(J^T J)^-1` of that run, in internal coordinates.
    cov: DMatrix<f64>,
    /// The unknowns it fitted (indices into the setup's), in order; the
    /// others are fixed at their start.
    free: Vec<usize>,
    /// The reference robot with the fitted values.
    robot: Robot,
}

impl Fitted {
    /// Position of unknown `j` among the free ones.
    fn slot(&self, j: usize) -> Option<usize> {
        self.free.iter().position(|&f| f == j)
    }
}

/// Passes of Orear's iteration at most, and the relative change of every
/// weight below which it stops.
const WEIGHT_PASSES: usize = 8;
const WEIGHT_TOLERANCE: f64 = 1e-4;

/// One fit of `setup` (its unknowns all free) from the reference's values:
/// Levenberg-Marquardt with the residual weights `sd_eff` held fixed, the
/// weights then recomputed at the minimum (effective variance there), and
/// again, until no weight changes by more than `WEIGHT_TOLERANCE` (Orear
/// 1982). Holding them fixed inside a minimisation keeps it from lowering
/// chi2 by steepening the model's slope `df/dr` instead of approaching the
/// data. Without ratio sds the weights are the sds, and one pass suffices.
fn run_once(setup: &FitSetup, obs: &[Observation]) -> Result<Run> {
    let free = Problem {
        setup,
        observations: obs,
        weights: None,
    };
    let (lo, hi) = bounds_internal(&free);
    let mut x = start(&free);
    let mut weights = weights_at(&free, &x)?;
    for pass in 1..=WEIGHT_PASSES {
        let problem = Problem {
            weights: Some(&weights),
            ..free
        };
        let mut lm = minimise(&problem, &x, &lo, &hi, &setup.lm)?;
        let predicted = free.predictions(&lm.x)?;
        let next: Vec<f64> = predicted
            .iter()
            .zip(&weights)
            .map(|(p, w)| p.map_or(*w, |p| p.sd_effective))
            .collect();
        let settled = next
            .iter()
            .zip(&weights)
            .all(|(a, b)| (a / b - 1.0).abs() <= WEIGHT_TOLERANCE);
        if settled || pass == WEIGHT_PASSES {
            lm.chi_square = chi_square(&predicted, obs, lm.chi_square);
            check_finite(lm.chi_square)?;
            return Ok(Run {
                lm,
                lo,
                hi,
                predicted,
            });
        }
        x = lm.x;
        weights = next;
    }
    unreachable!("the last pass returns")
}

/// The effective sds at `x` (each observation's sd where the model has no value).
fn weights_at(problem: &Problem, x: &[f64]) -> Result<Vec<f64>> {
    Ok(problem
        .predictions(x)?
        .iter()
        .zip(problem.observations)
        .map(|(p, o)| p.map_or(o.sd, |p| p.sd_effective))
        .collect())
}

/// `sum ((value - observed) / sd_eff)^2` of `predicted`; `fallback` if an
/// observation has no value.
fn chi_square(predicted: &[Option<Predicted>], obs: &[Observation], fallback: f64) -> f64 {
    predicted
        .iter()
        .zip(obs)
        .map(|(p, o)| p.map(|p| ((p.value - o.observed) / p.sd_effective).powi(2)))
        .sum::<Option<f64>>()
        .unwrap_or(fallback)
}

/// An error unless the objective is finite.
fn check_finite(chi_square: f64) -> Result<()> {
    if chi_square.is_finite() {
        return Ok(());
    }
    Err(Error::Numerical {
        what: "the fit: the objective chi2 is not finite (an sd far smaller than its value?)"
            .into(),
        residual: chi_square,
        tolerance: f64::MAX,
    })
}

/// The reference's values of the unknowns, in internal coordinates.
fn start(problem: &Problem) -> Vec<f64> {
    let setup = problem.setup;
    (0..setup.unknowns.len())
        .map(|j| problem.to_internal(j, setup.unknowns[j].parameter.get(&setup.reference)))
        .collect()
}

/// [`fit`] of the observations `obs` (those of `data`, or fewer for
/// leave-one-out), the no-reversal rows of `data` checked against it.
fn fit_observations(data: &FitData, obs: &[Observation], setup: &FitSetup) -> Result<FitResult> {
    check_setup(setup, obs)?;
    check_start(setup, obs)?;
    let fitted = fit_determined(setup, obs)?;
    result::report(data, obs, setup, fitted)
}

/// The start must be evaluable: an error naming the first observation
/// whose model has no reversal there.
fn check_start(setup: &FitSetup, obs: &[Observation]) -> Result<()> {
    let problem = Problem {
        setup,
        observations: obs,
        weights: None,
    };
    let start = problem.predictions(&start(&problem))?;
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
    Ok(())
}

/// Fits; if the data leave some parameters undetermined, fixes those at
/// their start and fits the others again, until every free one is
/// determined.
fn fit_determined(setup: &FitSetup, obs: &[Observation]) -> Result<Fitted> {
    let mut free: Vec<usize> = (0..setup.unknowns.len()).collect();
    let mut current = setup.reference.clone();
    loop {
        let held = (0..setup.unknowns.len())
            .filter(|j| !free.contains(j))
            .map(|j| setup.unknowns[j].parameter)
            .chain(setup.held.iter().copied())
            .collect();
        // The speed robot as it is at `current`, so that a head factor of
        // this pass is relative to the fit's own reference.
        let sub = FitSetup {
            reference: current.clone(),
            unknowns: free.iter().map(|&j| setup.unknowns[j]).collect(),
            speed_robot: setup.speed_robot_for(&current),
            held,
            ..setup.clone()
        };
        let run = run_once(&sub, obs)?;
        let problem = Problem {
            setup: &sub,
            observations: obs,
            weights: None,
        };
        let drop = undetermined(&run.lm.jacobian, &problem, &run.predicted, obs);
        // The fitted values become the next start.
        current = problem.robot(&run.lm.x);
        if drop.is_empty() {
            let cov = covariance(&run.lm.jacobian);
            return Ok(Fitted {
                run,
                cov,
                free,
                robot: current,
            });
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
    predicted: &[Option<Predicted>],
    obs: &[Observation],
) -> Vec<usize> {
    // Noise of one residual's value, in units of its sd, over the step.
    let acc = problem.setup.predictor.relative_accuracy();
    let noise: f64 = predicted
        .iter()
        .zip(obs)
        .map(|(p, o)| {
            let (value, sd) = p.map_or((o.observed, o.sd), |p| (p.value, p.sd_effective));
            let v = acc * value.abs().max(sd) / sd;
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
