//! The setup of a fit, its observations and the least-squares problem they
//! make: weighted residuals in internal coordinates (`ln p` for positive
//! parameters) and their Jacobian by finite differences.

use crate::data::experiment::{ReversalRecord, SpeedRecord};
use crate::data::geometry::Geometry;
use crate::data::parameter::{Parameter, Sharing};
use crate::error::{Error, Result};
use crate::numerics::lm::{LeastSquares, LmParams};
use crate::robot::Robot;
use crate::study::predict::Predictor;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

/// The measurements a fit uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FitData {
    /// Reversal frequencies (rows without a reversal are checks, not residuals).
    pub reversals: Vec<ReversalRecord>,
    /// Mean speeds at given frequencies.
    pub speeds: Vec<SpeedRecord>,
    /// True if the speeds' sds are assumed, not measured (the paper's
    /// Figure 5 speeds, whose file says so): every statistic of a fit that
    /// uses them says so beside it.
    pub speed_sd_assumed: bool,
}

/// What the measured sds of a group stand for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SdMeaning {
    /// The spread between the robots of a group: each residual is weighted
    /// by the sd as given, the scatter of one robot.
    #[default]
    Spread,
    /// The error of the group mean, `sd / sqrt(n)`; a row without `n`
    /// keeps its spread, and says so.
    Mean,
}

impl SdMeaning {
    /// `spread` or `mean`.
    pub fn name(self) -> &'static str {
        match self {
            SdMeaning::Spread => "spread",
            SdMeaning::Mean => "mean",
        }
    }

    /// The meaning called `text` (`spread`, `mean`); `flag` names the flag
    /// in the error.
    pub fn parse(flag: &str, text: &str) -> Result<SdMeaning> {
        match text.trim() {
            "spread" => Ok(SdMeaning::Spread),
            "mean" => Ok(SdMeaning::Mean),
            other => Err(Error::InvalidInput {
                name: flag.into(),
                message: format!(
                    "'{other}': expected spread (the between-robot spread, as given) or mean (the error of the group mean, sd / sqrt(n))"
                ),
            }),
        }
    }

    /// One line for every output: what the sds mean.
    pub fn describe(self) -> &'static str {
        match self {
            SdMeaning::Spread => {
                "sds are the between-robot spread of each group, as given (--sd spread)"
            }
            SdMeaning::Mean => {
                "sds are the errors of the group means, sd / sqrt(n); rows without n keep their spread (--sd mean)"
            }
        }
    }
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
    /// What the measured sds stand for.
    pub sd: SdMeaning,
    /// The robot of the speeds, if it is not the reference (the Figure 5
    /// robot of a joint fit): it keeps its own geometry and takes the
    /// fitted parameters as [`Parameter::sharing`] says.
    pub speed_robot: Option<Robot>,
    /// Parameters held at the reference's values whatever the unknowns do
    /// (those a fit set aside as not identifiable: a set-aside
    /// `long_radius_um` must not follow a fitted `radius_um`).
    pub held: Vec<Parameter>,
}

impl FitSetup {
    /// A fit of `unknowns` of `reference` with the default stopping rules,
    /// the sds as the spread, and the speeds on the reference robot.
    pub fn new(
        reference: Robot,
        geometry: Geometry,
        unknowns: Vec<Unknown>,
        predictor: Predictor,
    ) -> FitSetup {
        FitSetup {
            reference,
            geometry,
            unknowns,
            predictor,
            lm: LmParams::default(),
            sd: SdMeaning::Spread,
            speed_robot: None,
            held: Vec::new(),
        }
    }

    /// The speed robot with the parameters of `fitted` (the reference robot
    /// with the fitted values): the same value of a shared parameter, the
    /// same factor of a head's, its own tail lengths. `None` without a
    /// speed robot.
    pub fn speed_robot_for(&self, fitted: &Robot) -> Option<Robot> {
        let base = self.speed_robot.as_ref()?;
        let params: Vec<Parameter> = self.unknowns.iter().map(|u| u.parameter).collect();
        let values: Vec<f64> = params
            .iter()
            .map(|p| match p.sharing() {
                Sharing::Same => p.get(fitted),
                Sharing::Scaled => p.get(base) * p.get(fitted) / p.get(&self.reference),
                Sharing::Own => p.get(base),
            })
            .collect();
        let mut r = base.clone();
        Parameter::set_all(&params, &values, &mut r);
        for p in self.held.iter().filter(|p| p.sharing() == Sharing::Same) {
            p.set(&mut r, p.get(base));
        }
        Some(r)
    }
}

impl Unknown {
    /// `parameter` with its default bounds around the reference's value
    /// ([`Parameter::default_bounds`]); a wall distance no closer than
    /// the reference robot allows. Errors if the reference has no value to
    /// start from (a wall distance in unbounded fluid).
    pub fn around(parameter: Parameter, reference: &Robot) -> Result<Unknown> {
        let start = parameter.get(reference);
        if !start.is_finite() {
            return Err(Error::InvalidInput {
                name: format!("--fit {parameter}"),
                message: format!(
                    "the robot file has no {parameter} to start from: set fluid.{parameter} (for instance 60)"
                ),
            });
        }
        let (mut lower, upper) = parameter.default_bounds(start);
        if parameter == Parameter::WallDistanceUm {
            lower = lower
                .max(reference.closest_wall_um() * (1.0 + 1e-9))
                .min(start);
        }
        Ok(Unknown {
            parameter,
            lower,
            upper,
        })
    }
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
    /// Its standard deviation, same units, as [`SdMeaning`] reads it.
    pub sd: f64,
    /// The sd of the group's ratio, read the same way; `None` for a speed
    /// or a row without one. It enters the residual's weight by effective
    /// variance ([`crate::study::fit`]).
    pub ratio_sd: Option<f64>,
    /// What `sd` is: `spread`, `mean` (sd / sqrt(n)) or `spread (n
    /// unknown)`.
    pub sd_basis: &'static str,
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

/// The observations of `data` that enter the residuals, in order:
/// reversals with a value, then speeds, with their sds read as `sd` says.
/// Missing sds are an error naming the row.
pub fn observations(data: &FitData, sd: SdMeaning) -> Result<Vec<Observation>> {
    let mut out = Vec::new();
    for r in &data.reversals {
        if let Some(f) = r.reversal_hz {
            let given = positive_sd(r.sd_hz, f, "reversals", "sd_hz", r.line)?;
            let (divisor, sd_basis) = divisor(sd, r.n);
            out.push(Observation {
                kind: "reversal",
                ratio: r.ratio,
                frequency_hz: None,
                observed: f,
                sd: given / divisor,
                ratio_sd: r.ratio_sd.filter(|&v| v > 0.0).map(|v| v / divisor),
                sd_basis,
                short_length_um: r.short_um(),
                line: r.line,
            });
        }
    }
    for s in &data.speeds {
        let given = positive_sd(s.sd_um_s, s.velocity_um_s, "speeds", "sd_um_s", s.line)?;
        let (divisor, sd_basis) = divisor(sd, None);
        out.push(Observation {
            kind: "speed",
            ratio: s.ratio,
            frequency_hz: Some(s.frequency_hz),
            observed: s.velocity_um_s,
            sd: given / divisor,
            ratio_sd: None,
            sd_basis,
            short_length_um: s.short_um(),
            line: s.line,
        });
    }
    Ok(out)
}

/// What divides a row's sds under `sd`, and what the result is:
/// `sqrt(n)` for the mean of `n` robots, 1 for the spread (or an unknown n).
fn divisor(sd: SdMeaning, n: Option<f64>) -> (f64, &'static str) {
    match (sd, n) {
        (SdMeaning::Spread, _) => (1.0, "spread"),
        (SdMeaning::Mean, Some(n)) if n >= 1.0 => (n.sqrt(), "mean"),
        (SdMeaning::Mean, _) => (1.0, "spread (n unknown)"),
    }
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
                "{} cannot weight a residual: expected a standard deviation > 0 and at least 1e-9 of the value {}",
                other.map_or("an empty cell".to_string(), crate::error::readable),
                crate::error::readable(value)
            ),
        }),
    }
}

/// Step in the ratio of the slope `df/dr` behind the effective variance:
/// small against the groups' ratio sds (0.08-0.16), large against the
/// accuracy of a reversal frequency.
pub const RATIO_STEP: f64 = 0.01;

/// The model's value for an observation, with the weight of its residual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Predicted {
    /// Hz for a reversal, um/s for a speed.
    pub value: f64,
    /// The sd that weights the residual: the observation's, widened by its
    /// ratio sd through the slope (effective variance).
    pub sd_effective: f64,
    /// `df/dr` of the model's reversal frequency (Hz per unit ratio), where
    /// the ratio sd enters.
    pub slope_per_ratio: Option<f64>,
}

/// The least-squares problem of one fit, in the internal coordinates
/// (`ln p` for positive parameters).
pub(super) struct Problem<'a> {
    /// What is fitted.
    pub(super) setup: &'a FitSetup,
    /// The observations that give the residuals.
    pub(super) observations: &'a [Observation],
    /// The sds that weight the residuals, held fixed during one
    /// minimisation (Orear's iteration, see [`super::fit`]); `None`: each
    /// evaluation computes its own (effective variance at that point).
    pub(super) weights: Option<&'a [f64]>,
}

impl Problem<'_> {
    /// The internal coordinate of value `v` of unknown `j`.
    pub(super) fn to_internal(&self, j: usize, v: f64) -> f64 {
        if self.setup.unknowns[j].parameter.is_positive() {
            v.ln()
        } else {
            v
        }
    }
    /// The value of unknown `j` at internal coordinate `x`.
    fn to_value(&self, j: usize, x: f64) -> f64 {
        if self.setup.unknowns[j].parameter.is_positive() {
            x.exp()
        } else {
            x
        }
    }

    /// The reference robot with the internal coordinates `x`.
    pub(super) fn robot(&self, x: &[f64]) -> Robot {
        let mut r = self.setup.reference.clone();
        let params: Vec<Parameter> = self.setup.unknowns.iter().map(|u| u.parameter).collect();
        let values: Vec<f64> = (0..x.len()).map(|j| self.to_value(j, x[j])).collect();
        Parameter::set_all(&params, &values, &mut r);
        for p in &self.setup.held {
            p.set(&mut r, p.get(&self.setup.reference));
        }
        r
    }

    /// The model's value for `o` (Hz or um/s) and the weight of its
    /// residual, `None` without a reversal.
    pub(super) fn predict(&self, robot: &Robot, o: &Observation) -> Result<Option<Predicted>> {
        self.predict_weighted(robot, o, None)
    }

    /// [`Self::predict`], the residual weighted by `weight` if given (no
    /// slope computed) or by the effective sd at `robot`.
    pub(super) fn predict_weighted(
        &self,
        robot: &Robot,
        o: &Observation,
        weight: Option<f64>,
    ) -> Result<Option<Predicted>> {
        let what = o.what();
        let setup = self.setup;
        let Some(f) = o.frequency_hz else {
            let r = setup
                .geometry
                .robot(robot, o.ratio, o.short_length_um, &what)?;
            let Some(value) = setup.predictor.first_reversal(&r)? else {
                return Ok(None);
            };
            return Ok(Some(match weight {
                Some(w) => Predicted {
                    value,
                    sd_effective: w,
                    slope_per_ratio: None,
                },
                None => self.weighted(robot, o, value)?,
            }));
        };
        let r = match setup.speed_robot_for(robot) {
            Some(s) => Geometry::FixedShort.robot(&s, o.ratio, o.short_length_um, &what)?,
            None => setup
                .geometry
                .robot(robot, o.ratio, o.short_length_um, &what)?,
        };
        let value = setup.predictor.velocity(&r, f)? * 1e6;
        Ok(Some(Predicted {
            value,
            sd_effective: o.sd,
            slope_per_ratio: None,
        }))
    }

    /// The reversal frequency `value` of `o` with its effective sd:
    /// `sd_eff^2 = sd_f^2 + (df/dr)^2 sd_r^2` (effective variance; Orear
    /// 1982), the slope `df/dr` of the model's reversal frequency in the
    /// ratio by the implicit-function theorem, `-(dU/dr) / (dU/df)` at the
    /// root, `dU/dr` by central differences over the fit's step times the
    /// ratio, at most `RATIO_STEP` (one-sided at the ratio's domain edge or
    /// where one side cannot be built; the sd alone where neither can).
    fn weighted(&self, robot: &Robot, o: &Observation, value: f64) -> Result<Predicted> {
        let Some(sd_r) = o.ratio_sd else {
            return Ok(Predicted {
                value,
                sd_effective: o.sd,
                slope_per_ratio: None,
            });
        };
        // The velocity is smooth (no root tolerance in it): a step as small
        // as the model's accuracy allows, at most `RATIO_STEP`.
        let h = RATIO_STEP.min(self.step() * o.ratio);
        let slope = self.implicit_ratio_slope(robot, o, value, h)?;
        let spread = slope.map_or(0.0, |s| s * sd_r);
        Ok(Predicted {
            value,
            sd_effective: o.sd.hypot(spread),
            slope_per_ratio: slope,
        })
    }

    /// The model's values for every observation at `x`, in parallel,
    /// weighted by [`Self::weights`] if set.
    pub(super) fn predictions(&self, x: &[f64]) -> Result<Vec<Option<Predicted>>> {
        let robot = self.robot(x);
        self.observations
            .par_iter()
            .enumerate()
            .map(|(i, o)| self.predict_weighted(&robot, o, self.weights.map(|w| w[i])))
            .collect()
    }

    /// Finite-difference step in internal coordinates.
    pub(super) fn step(&self) -> f64 {
        let acc = self.setup.predictor.relative_accuracy();
        if self.setup.predictor.model.is_steady() {
            acc.cbrt().max(1e-6)
        } else {
            acc.sqrt().max(1e-3)
        }
    }

    /// True if the Jacobian takes central differences (the steady model).
    fn central(&self) -> bool {
        self.setup.predictor.model.is_steady()
    }
}

impl Problem<'_> {
    /// The reference robot at `x`, `None` unless it and the speed robot
    /// made from it are valid (a trial point a fit refuses).
    pub(super) fn valid_robot(&self, x: &[f64]) -> Option<Robot> {
        let robot = self.robot(x);
        let speed_robot = self.setup.speed_robot_for(&robot);
        let valid = robot.validate().is_ok() && speed_robot.is_none_or(|s| s.validate().is_ok());
        valid.then_some(robot)
    }
}

impl LeastSquares for Problem<'_> {
    fn residuals(&self, x: &[f64]) -> Result<Option<Vec<f64>>> {
        if self.valid_robot(x).is_none() {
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
            .map(|(v, o)| v.map(|v| (v.value - o.observed) / v.sd_effective))
            .collect())
    }

    /// The Jacobian in internal coordinates: by the implicit-function
    /// theorem for the reversal rows where the weights are fixed
    /// ([`Problem::implicit_jacobian`]), else by finite differences of the
    /// residuals.
    fn jacobian(&self, x: &[f64], r: &[f64]) -> Result<DMatrix<f64>> {
        if let Some(w) = self.weights
            && let Some(jac) = self.implicit_jacobian(x, r, w)?
        {
            return Ok(jac);
        }
        self.differences(x, r, &|xp| self.residuals(xp))
    }
}

/// Values of every row at a point, `None` where they cannot be computed.
pub(super) type RowValues<'a> = dyn Fn(&[f64]) -> Result<Option<Vec<f64>>> + Sync + 'a;

impl Problem<'_> {
    /// The Jacobian of the values `eval` gives (`base` at `x`) by finite
    /// differences in internal coordinates, every perturbed point
    /// evaluated in parallel: central for the steady model where the box
    /// allows, else one-sided inside the box, and a side that cannot be
    /// evaluated (`None`) replaced by the other one.
    pub(super) fn differences(
        &self,
        x: &[f64],
        base: &[f64],
        eval: &RowValues,
    ) -> Result<DMatrix<f64>> {
        let (lo, hi) = bounds_internal(self);
        let points = self.perturbations(x, &lo, &hi);
        let shifted = |j: usize, d: f64| {
            let mut xp = x.to_vec();
            xp[j] += d;
            xp
        };
        let values: Vec<Option<Vec<f64>>> = points
            .par_iter()
            .map(|&(j, d, _)| eval(&shifted(j, d)))
            .collect::<Result<_>>()?;
        let mut jac = DMatrix::zeros(base.len(), x.len());
        let mut k = 0;
        while k < points.len() {
            let (j, d, central) = points[k];
            let plus = values[k].as_deref();
            let opposite;
            let minus = if central {
                values[k + 1].as_deref()
            } else if plus.is_none() && (lo[j]..=hi[j]).contains(&(x[j] - d)) {
                opposite = eval(&shifted(j, -d))?;
                opposite.as_deref()
            } else {
                None
            };
            let column = difference(base, d, plus, minus).ok_or_else(|| Error::Numerical {
                what: format!(
                    "the Jacobian of the fit: the model cannot be evaluated next to {}",
                    self.setup.unknowns[j].parameter
                ),
                residual: f64::NAN,
                tolerance: 0.0,
            })?;
            jac.set_column(j, &DVector::from_vec(column));
            k += if central { 2 } else { 1 };
        }
        Ok(jac)
    }
}

impl Problem<'_> {
    /// The perturbed points of the Jacobian at `x` inside `[lo, hi]`:
    /// `(unknown, step, central)`, a central difference as two points
    /// (`+h` then `-h`). One-sided steps stay inside the box, on the
    /// roomier side if the box is narrower than the step.
    fn perturbations(&self, x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<(usize, f64, bool)> {
        let h = self.step();
        let mut points = Vec::new();
        for j in 0..x.len() {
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
        points
    }
}

/// A column of the Jacobian from the residuals `r` at `x` and those at
/// `x + d e_j` (`plus`) and `x - d e_j` (`minus`): central with both,
/// one-sided with one, `None` with neither.
fn difference(r: &[f64], d: f64, plus: Option<&[f64]>, minus: Option<&[f64]>) -> Option<Vec<f64>> {
    let rows = 0..r.len();
    Some(match (plus, minus) {
        (Some(a), Some(b)) => rows.map(|i| (a[i] - b[i]) / (2.0 * d)).collect(),
        (Some(a), None) => rows.map(|i| (a[i] - r[i]) / d).collect(),
        (None, Some(b)) => rows.map(|i| (r[i] - b[i]) / d).collect(),
        (None, None) => return None,
    })
}

/// The bounds of the unknowns in internal coordinates: (lower, upper).
pub(super) fn bounds_internal(p: &Problem) -> (Vec<f64>, Vec<f64>) {
    let lo = (0..p.setup.unknowns.len())
        .map(|j| p.to_internal(j, p.setup.unknowns[j].lower))
        .collect();
    let hi = (0..p.setup.unknowns.len())
        .map(|j| p.to_internal(j, p.setup.unknowns[j].upper))
        .collect();
    (lo, hi)
}

/// Checks the unknowns (some, each with finite bounds inside its domain,
/// positive ones bounded away from 0, the start inside) and that there are
/// observations.
pub(super) fn check_setup(setup: &FitSetup, observations: &[Observation]) -> Result<()> {
    if setup.unknowns.is_empty() {
        return Err(Error::InvalidInput {
            name: "--fit".into(),
            message: "no parameters to fit".into(),
        });
    }
    for u in &setup.unknowns {
        let (name, p) = ("bounds", u.parameter);
        let start = u.parameter.get(&setup.reference);
        let positive = !u.parameter.is_positive() || u.lower > 0.0;
        let domain = u.parameter.domain();
        if !(domain.contains(u.lower) && domain.contains(u.upper)) {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!(
                    "{p} [{}, {}] leaves the valid range {} of {p}",
                    u.lower, u.upper, domain.text
                ),
            });
        }
        if !(u.lower.is_finite() && u.upper.is_finite() && u.lower < u.upper && positive) {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!(
                    "{p} [{}, {}]: expected finite lower < upper{}",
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
                name: name.into(),
                message: format!(
                    "{p} [{}, {}]: the starting value {start} (from the robot file) lies outside it",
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
    check_reach(setup, observations)
}

/// Every measured reversal within the frequencies the model searches
/// ([`crate::study::predict::Predictor::search_hz`]): one beyond them can
/// be neither predicted nor fitted (the fit would push the model's
/// reversal to the search's edge and report that edge).
fn check_reach(setup: &FitSetup, observations: &[Observation]) -> Result<()> {
    let (lo, hi) = setup.predictor.search_hz;
    let beyond = |o: &&Observation| o.frequency_hz.is_none() && !(lo..=hi).contains(&o.observed);
    match observations.iter().find(beyond) {
        None => Ok(()),
        Some(o) => Err(Error::invalid(
            format!("reversal_hz ({})", o.what()),
            o.observed,
            format!(
                "within [{lo}, {hi}] Hz, the frequencies the model searches for reversals: one beyond them can be neither predicted nor fitted"
            ),
        )),
    }
}
