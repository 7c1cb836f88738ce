//! A whole calibration as one request: the data, the reference robot (and
//! the speeds' own robot of a joint fit), the unknowns with their bounds
//! and the geometry hypotheses, each fitted and checked by leave-one-out.
//! What `twotail fit` and the Python module's `fit` run.

use super::{FitData, FitSetup, SdMeaning, Unknown, fit, leave_one_out, observations};
use crate::data::experiment;
use crate::data::geometry::Geometry;
use crate::data::measured::Measured;
use crate::data::parameter::Parameter;
use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::study::fit::render::{Fitted, statistics_text};
use crate::study::predict::Predictor;
use rayon::prelude::*;

/// Everything a calibration depends on.
#[derive(Debug, Clone)]
pub struct FitRequest {
    /// The robot whose values start the fit and whose lengths the
    /// geometries keep.
    pub reference: Robot,
    /// The robot of the speeds in a joint fit of two experiments (it keeps
    /// its own tail lengths); `None`: the speeds are of the reference.
    pub speed_robot: Option<Robot>,
    /// The measurements.
    pub data: FitData,
    /// What the data's sds stand for.
    pub sd: SdMeaning,
    /// The model predicting them.
    pub predictor: Predictor,
    /// The parameters fitted.
    pub parameters: Vec<Parameter>,
    /// Bounds `(parameter, lower, upper)` replacing the default (a factor
    /// 10 either way of the reference's value); each of a fitted parameter.
    pub bounds: Vec<(Parameter, f64, f64)>,
    /// The geometry hypotheses, fitted one after the other.
    pub geometries: Vec<Geometry>,
    /// Also refit without each observation in turn.
    pub leave_one_out: bool,
}

/// The fits of a request, one per geometry, and which is best.
#[derive(Debug, Clone)]
pub struct FitRun {
    /// Each geometry's fit and leave-one-out check, in the request's order.
    pub results: Vec<Fitted>,
    /// The index of the lowest chi-square.
    pub best: usize,
}

/// A bound `NAME=LOWER:UPPER` as `flag` gives it.
pub fn parse_bound(flag: &str, text: &str) -> Result<(Parameter, f64, f64)> {
    let bad = |message: String| Error::input(flag, message);
    let form = || bad(format!("'{text}': expected NAME=LOWER:UPPER"));
    let (name, range) = text.split_once('=').ok_or_else(form)?;
    Parameter::parse(flag, name)?;
    let (lo, hi) = range.split_once(':').ok_or_else(form)?;
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("'{text}': '{s}' is not a finite number")))
    };
    bound(flag, name, num(lo)?, num(hi)?)
}

/// The bound `[lower, upper]` of the parameter `name` as `flag` gives it:
/// the name known, both ends finite.
pub fn bound(flag: &str, name: &str, lower: f64, upper: f64) -> Result<(Parameter, f64, f64)> {
    let p = Parameter::parse(flag, name)?;
    for v in [lower, upper] {
        if !v.is_finite() {
            let why = format!("{name}: {v} is not a finite number");
            return Err(Error::input(flag, why));
        }
    }
    Ok((p, lower, upper))
}

/// The data of the reversal and speed files, or the paper's Figure 6 if
/// neither is given, and where they came from.
pub fn load_data(
    reversals: Option<&Measured>,
    speeds: Option<&Measured>,
) -> Result<(FitData, Vec<String>)> {
    let mut sources = Vec::new();
    let mut data = FitData::default();
    if reversals.is_none() && speeds.is_none() {
        data.reversals = experiment::paper::figure6_reversals().rows;
        sources.push("the paper's Figure 6 (data/experiments/figure6_reversals.csv)".to_string());
    }
    if let Some(m) = reversals {
        data.reversals = m.reversals()?.rows;
        sources.push(m.label());
    }
    if let Some(m) = speeds {
        let table = m.speeds()?;
        data.speed_sd_assumed = table.sd_assumed();
        data.speeds = table.rows;
        sources.push(m.label());
    }
    Ok((data, sources))
}

impl FitRequest {
    /// The unknowns: each parameter around the reference, with its bound;
    /// a shared wall no closer than the speed robot allows either.
    pub fn unknowns(&self) -> Result<Vec<Unknown>> {
        if self.parameters.contains(&Parameter::Ratio) {
            let why = "the ratio cannot be fitted: every row of the data sets its own";
            return Err(Error::input("fit", why));
        }
        let mut out: Vec<Unknown> = self
            .parameters
            .iter()
            .map(|&p| Unknown::around(p, &self.reference))
            .collect::<Result<_>>()?;
        for (i, &(p, lo, hi)) in self.bounds.iter().enumerate() {
            if self.bounds[..i].iter().any(|b| b.0 == p) {
                return Err(Error::input("bound", format!("'{p}' is bounded twice")));
            }
            let names: Vec<&str> = self.parameters.iter().map(|p| p.name()).collect();
            let u =
                out.iter_mut()
                    .find(|u| u.parameter == p)
                    .ok_or_else(|| Error::InvalidInput {
                        name: "bound".into(),
                        message: format!(
                            "'{p}' is not among the fitted parameters ({})",
                            names.join(",")
                        ),
                    })?;
            u.lower = lo;
            u.upper = hi;
        }
        if let Some(s) = &self.speed_robot {
            self.shared_wall_bound(&mut out, s)?;
        }
        Ok(out)
    }

    /// A fitted wall without a bound of its own: its lower bound raised to
    /// the closest wall the speed robot `s` allows, a start closer than
    /// that refused.
    fn shared_wall_bound(&self, unknowns: &mut [Unknown], s: &Robot) -> Result<()> {
        let bounded = self.bounds.iter().any(|b| b.0 == Parameter::WallDistanceUm);
        for u in unknowns.iter_mut() {
            if u.parameter == Parameter::WallDistanceUm && !bounded {
                let closest = s.closest_wall_um();
                let start = Parameter::WallDistanceUm.get(&self.reference);
                if start < closest {
                    return Err(Error::invalid(
                        "fluid.wall_distance_um",
                        start,
                        format!(
                            ">= {:.2} um, the closest wall the speeds' robot allows (the wall is shared)",
                            (closest * 100.0).ceil() / 100.0
                        ),
                    ));
                }
                u.lower = u.lower.max(closest * (1.0 + 1e-9));
            }
        }
        Ok(())
    }

    /// Checks every row against every geometry, before any work.
    pub fn check(&self) -> Result<()> {
        observations(&self.data, self.sd)?;
        for g in &self.geometries {
            for r in &self.data.reversals {
                let line = format!("reversals line {}", r.line);
                g.robot(&self.reference, r.ratio, r.short_um(), &line)?;
            }
            for s in &self.data.speeds {
                let line = format!("speeds line {}", s.line);
                match &self.speed_robot {
                    Some(robot) => {
                        Geometry::FixedShort.robot(robot, s.ratio, s.short_um(), &line)?
                    }
                    None => g.robot(&self.reference, s.ratio, s.short_um(), &line)?,
                };
            }
        }
        Ok(())
    }

    /// One setup per geometry.
    pub fn setups(&self) -> Result<Vec<FitSetup>> {
        let unknowns = self.unknowns()?;
        Ok(self
            .geometries
            .iter()
            .map(|&geometry| FitSetup {
                sd: self.sd,
                speed_robot: self.speed_robot.clone(),
                ..FitSetup::new(
                    self.reference.clone(),
                    geometry,
                    unknowns.clone(),
                    self.predictor.clone(),
                )
            })
            .collect())
    }

    /// Checks the request, then fits each geometry (and its leave-one-out
    /// check), saying what it starts on `note`.
    pub fn run(&self, note: &dyn Fn(&str)) -> Result<FitRun> {
        if self.geometries.is_empty() || self.parameters.is_empty() {
            return Err(Error::InvalidInput {
                name: if self.geometries.is_empty() {
                    "geometry"
                } else {
                    "fit"
                }
                .into(),
                message: "expected at least one".into(),
            });
        }
        self.check()?;
        let names: Vec<&str> = self.parameters.iter().map(|p| p.name()).collect();
        let setups = self.setups()?;
        for setup in &setups {
            let (geometry, model) = (setup.geometry, setup.predictor.model.name());
            note(&format!(
                "fitting {} ({model} model, geometry {geometry}){}",
                names.join(","),
                if self.leave_one_out {
                    ", with leave-one-out"
                } else {
                    ""
                }
            ));
        }
        // The hypotheses in parallel, each fit parallel inside.
        let results: Vec<Fitted> = setups
            .par_iter()
            .map(|setup| {
                let r = fit(&self.data, setup)?;
                let loo = self
                    .leave_one_out
                    .then(|| leave_one_out(&self.data, setup))
                    .transpose()?;
                Ok((r, loo))
            })
            .collect::<Result<_>>()?;
        let best = (0..results.len())
            .min_by(|&a, &b| results[a].0.chi_square.total_cmp(&results[b].0.chi_square))
            .unwrap_or(0);
        Ok(FitRun { results, best })
    }
}

impl FitRun {
    /// The best hypothesis's robot as a robot file, its provenance saying
    /// how it was made: fitted `fit` from `started_from`.
    pub fn fitted_robot(&self, fit: &str, started_from: &str) -> Robot {
        let r = &self.results[self.best].0;
        let mut robot = r.robot.clone();
        let values: Vec<String> = r
            .estimates
            .iter()
            .map(|e| format!("{} = {}", e.parameter, e.value))
            .collect();
        robot.provenance = format!(
            "Fitted by twotail fit --fit {fit} (geometry {}, {} model, --sd {}): {}; {}. Started from {started_from}.",
            r.geometry,
            r.model,
            r.sd.name(),
            values.join(", "),
            statistics_text(r),
        );
        robot
    }
}
