//! Which model explains the measurements? Every variant (a geometry
//! hypothesis, a fluid, a set of fitted parameters) fitted three ways: to
//! the reversal frequencies alone (the paper's Figure 6 on the Figure 2a
//! robot), to the speeds alone (Figure 5 on its own robot) and to both
//! jointly, the joint fit repeated at each assumed speed sd; each fit with
//! chi2, dof, p, AIC, leave-one-out and the verdict on the groups measured
//! without a reversal (the ratio-2.14 group). A face states a study as a
//! [`DiscriminateRequest`].

#[cfg(feature = "plot")]
mod pictures;
mod report;
mod request;
mod verdicts;

pub use report::{discrimination_json, discrimination_outputs, markdown, table_rows};
pub use request::{
    DEFAULT_SPEED_SDS_UM_S, DEFAULT_WALL_START_UM, DiscriminateRequest, FITTABLE, SetChoice,
};
pub use verdicts::{REJECTED_BELOW_P, summary, verdict};

use crate::data::experiment::{ReversalRecord, SpeedRecord};
use crate::data::geometry::Geometry;
use crate::data::parameter::Parameter;
use crate::error::{Error, Result};
use crate::hydro::Hydrodynamics;
use crate::robot::Robot;
use crate::study::fit::render::Fitted;
use crate::study::fit::{FitData, FitRequest, SdMeaning, fit, leave_one_out};
use crate::study::predict::Predictor;
use rayon::prelude::*;
use serde::Serialize;

/// The data a fit sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DataSet {
    /// The reversal frequencies alone.
    Reversals,
    /// The speeds alone.
    Speeds,
    /// Both.
    Joint,
}

impl DataSet {
    /// `reversals`, `speeds` or `joint`.
    pub fn name(self) -> &'static str {
        match self {
            DataSet::Reversals => "reversals",
            DataSet::Speeds => "speeds",
            DataSet::Joint => "joint",
        }
    }
}

/// One variant of the model: a geometry hypothesis, a fluid and the
/// parameters fitted.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Its number in the table, from 1.
    pub number: usize,
    /// How the reversal groups' tail lengths follow their ratio.
    pub geometry: Geometry,
    /// Near a wall (at [`DiscriminateSpec::wall_start_um`] unless the
    /// wall distance is fitted), or in unbounded fluid.
    pub near_wall: bool,
    /// The steady model's hydrodynamics.
    pub hydro: Hydrodynamics,
    /// The fitted parameters.
    pub parameters: Vec<Parameter>,
}

impl Variant {
    /// `unbounded` or `near wall`, and ` (nonlocal)` under the nonlocal
    /// hydrodynamics.
    pub fn fluid(&self) -> String {
        let fluid = if self.near_wall {
            "near wall"
        } else {
            "unbounded"
        };
        match self.hydro {
            Hydrodynamics::Rft => fluid.to_string(),
            Hydrodynamics::Nonlocal => format!("{fluid} (nonlocal)"),
        }
    }

    /// The fitted parameters' names joined by `+`: `radius_um+viscosity_pa_s`.
    pub fn set_name(&self) -> String {
        let names: Vec<&str> = self.parameters.iter().map(|p| p.name()).collect();
        names.join("+")
    }
}

/// One fit of a variant: its data set, the speeds' sd it assumed, and the
/// fit with its leave-one-out check, or why it failed.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The data fitted.
    pub data: DataSet,
    /// The speeds' sd (um/s) of this fit, where it has speeds.
    pub speed_sd_um_s: Option<f64>,
    /// The fit and its leave-one-out check (`None` if not asked for), or
    /// the error that stopped the fit.
    pub outcome: std::result::Result<Fitted, String>,
}

/// A computed study: each variant with its fits.
#[derive(Debug, Clone)]
pub struct Discrimination {
    /// The variants in the table's order.
    pub variants: Vec<Variant>,
    /// The fits of `variants[i]`: reversals, speeds, then the joint fit at
    /// each sd of [`DiscriminateSpec::speed_sds_um_s`].
    pub cells: Vec<Vec<Cell>>,
}

/// A study to compute.
#[derive(Debug, Clone)]
pub struct DiscriminateSpec {
    /// The robot of the reversal frequencies (the start of every fit).
    pub reference: Robot,
    /// The robot of the speeds (its own tail lengths).
    pub speed_robot: Robot,
    /// The measured reversal frequencies (rows without one are checks).
    pub reversals: Vec<ReversalRecord>,
    /// The measured speeds.
    pub speeds: Vec<SpeedRecord>,
    /// True if the speeds' sds are assumed, not measured.
    pub speed_sd_assumed: bool,
    /// The model.
    pub predictor: Predictor,
    /// The geometry hypotheses.
    pub geometries: Vec<Geometry>,
    /// The parameter sets fitted.
    pub sets: Vec<Vec<Parameter>>,
    /// The fluids: `false` unbounded, `true` near the wall (a set that fits
    /// the wall distance is fitted near the wall only).
    pub fluids: Vec<bool>,
    /// The steady model's hydrodynamics, each a variant.
    pub hydros: Vec<Hydrodynamics>,
    /// Where the near-wall fits start (um above the wall).
    pub wall_start_um: f64,
    /// The speeds' sds (um/s) of the joint fits, one fit each; empty: the
    /// sds as the data give them, one joint fit.
    pub speed_sds_um_s: Vec<f64>,
    /// Also refit without each observation in turn.
    pub leave_one_out: bool,
    /// What the measured sds stand for.
    pub sd: SdMeaning,
    /// Format of the pictures.
    pub picture_format: crate::plot::PictureFormat,
    /// Size of the pictures.
    pub picture_size: crate::plot::PictureSize,
    /// What the user typed.
    pub labels: crate::study::produced_by::ProducedBy,
}

impl DiscriminateSpec {
    /// Every variant: each geometry, each fluid, each hydrodynamics, each
    /// set, in that order (a set fitting the wall distance near the wall
    /// only).
    pub fn variants(&self) -> Vec<Variant> {
        let mut out = Vec::new();
        for &geometry in &self.geometries {
            for &near_wall in &self.fluids {
                for &hydro in &self.hydros {
                    for set in &self.sets {
                        let fits_wall = set.contains(&Parameter::WallDistanceUm);
                        if fits_wall && !near_wall {
                            continue;
                        }
                        out.push(Variant {
                            number: out.len() + 1,
                            geometry,
                            near_wall,
                            hydro,
                            parameters: set.clone(),
                        });
                    }
                }
            }
        }
        out
    }

    /// The fits of each variant: reversals alone, speeds alone (their sds
    /// as given), jointly at each speed sd of `speed_sds_um_s` (`None`:
    /// the sds as given).
    pub fn fits(&self) -> Vec<(DataSet, Option<f64>)> {
        let mut out = vec![(DataSet::Reversals, None), (DataSet::Speeds, None)];
        if self.speed_sds_um_s.is_empty() {
            out.push((DataSet::Joint, None));
        }
        for &sd in &self.speed_sds_um_s {
            out.push((DataSet::Joint, Some(sd)));
        }
        out
    }

    /// The speeds' sd (um/s) a fit of `data` uses: `speed_sd`, else the
    /// data's own (that of the first speed); `None` without speeds.
    pub fn effective_sd(&self, data: DataSet, speed_sd: Option<f64>) -> Option<f64> {
        let given = self.speeds.first().and_then(|s| s.sd_um_s);
        (data != DataSet::Reversals)
            .then_some(speed_sd.or(given))
            .flatten()
    }

    /// The speed sd override of the first joint fit (`None`: the data's
    /// own), the fit the pictures draw.
    pub fn first_joint_sd(&self) -> Option<f64> {
        let joint = self.fits().into_iter().find(|f| f.0 == DataSet::Joint);
        joint.and_then(|f| f.1)
    }

    /// What a face prints once the study `d`, computed in `elapsed_s`, has
    /// written `outputs`: the verdicts, the files, the time.
    pub fn report(
        &self,
        d: &Discrimination,
        outputs: &crate::fs::Outputs,
        elapsed_s: f64,
    ) -> String {
        let wrote = outputs.wrote();
        format!(
            "{}\n{wrote}computed in {elapsed_s:.1} s\n",
            summary(self, d)
        )
    }

    /// How many fits the study runs (each leave-one-out round counted).
    pub fn fit_count(&self) -> usize {
        let checks = usize::from(self.leave_one_out);
        let reversals = self.reversals.iter().filter(|r| r.reversal_hz.is_some());
        let n = |data: DataSet| match data {
            DataSet::Reversals => reversals.clone().count(),
            DataSet::Speeds => self.speeds.len(),
            DataSet::Joint => reversals.clone().count() + self.speeds.len(),
        };
        let per_variant: usize = self.fits().iter().map(|&(d, _)| 1 + checks * n(d)).sum();
        per_variant * self.variants().len()
    }

    /// The data of one fit: the reversal rows (those without a reversal
    /// always, as checks), the speeds at the sd `speed_sd` where it is
    /// given.
    pub fn data(&self, data: DataSet, speed_sd: Option<f64>) -> FitData {
        let reversals = self
            .reversals
            .iter()
            .filter(|r| data != DataSet::Speeds || r.reversal_hz.is_none())
            .cloned()
            .collect();
        let speeds = match data {
            DataSet::Reversals => Vec::new(),
            _ => self
                .speeds
                .iter()
                .map(|s| SpeedRecord {
                    sd_um_s: speed_sd.or(s.sd_um_s),
                    ..s.clone()
                })
                .collect(),
        };
        FitData {
            reversals,
            speeds,
            speed_sd_assumed: data != DataSet::Reversals
                && (self.speed_sd_assumed || speed_sd.is_some()),
        }
    }

    /// The fit request of `variant` on `data`: the robots near the wall if
    /// the variant is, one geometry, no bounds of its own.
    pub fn request(&self, variant: &Variant, data: FitData) -> FitRequest {
        let mut reference = self.reference.clone();
        let mut speed_robot = self.speed_robot.clone();
        if variant.near_wall {
            for r in [&mut reference, &mut speed_robot] {
                r.fluid.wall_distance_um = r.fluid.wall_distance_um.or(Some(self.wall_start_um));
            }
        }
        FitRequest {
            reference,
            speed_robot: Some(speed_robot),
            data,
            sd: self.sd,
            predictor: self.predictor_of(variant),
            parameters: variant.parameters.clone(),
            bounds: Vec::new(),
            geometries: vec![variant.geometry],
            leave_one_out: self.leave_one_out,
        }
    }

    /// The study's predictor with the variant's hydrodynamics.
    fn predictor_of(&self, variant: &Variant) -> Predictor {
        let mut predictor = self.predictor.clone();
        if let crate::model::Model::Steady(s) = &mut predictor.model {
            s.hydro = variant.hydro;
        }
        predictor
    }

    /// The names of the files the study writes in its folder.
    pub fn output_files(&self) -> Vec<String> {
        let mut out = ["discriminate.csv", "discriminate.json", "discriminate.md"]
            .map(String::from)
            .to_vec();
        let ext = self.picture_format.ext();
        for name in ["reversals", "speeds", "aic", "loo"] {
            out.push(format!("discriminate_{name}.{ext}"));
        }
        out
    }

    /// What a face prints before the work: how many fits it runs.
    pub fn note(&self) -> String {
        format!(
            "{} variants, {} fits with the leave-one-out rounds ({} model)",
            self.variants().len(),
            self.fit_count(),
            self.predictor.model.name()
        )
    }

    /// Checks every variant's request (robots, data, bounds) before any
    /// work.
    ///
    /// # Errors
    /// The first request that cannot be fitted, named by its variant.
    pub fn validate(&self) -> Result<()> {
        self.predictor.model.validate()?;
        if self.variants().is_empty() {
            return Err(Error::input("sets", "no variant to fit"));
        }
        for v in &self.variants() {
            for &(d, sd) in &self.fits() {
                let request = self.request(v, self.data(d, sd));
                request.check()?;
                request.unknowns()?;
            }
        }
        Ok(())
    }

    /// Every variant's fits, the variants in parallel, each fit parallel
    /// inside; `progress` counts the variants done.
    ///
    /// # Errors
    /// A cancelled call. A fit that fails is recorded in its cell.
    pub fn compute(&self, progress: &dyn crate::progress::Progress) -> Result<Discrimination> {
        let variants = self.variants();
        progress.start(variants.len() as u64);
        let cells = variants
            .par_iter()
            .map(|v| {
                let cells = self.variant_cells(v);
                progress.advance(1);
                cells
            })
            .collect::<Result<Vec<_>>>();
        progress.finish();
        Ok(Discrimination {
            variants,
            cells: cells?,
        })
    }

    /// The fits of one variant, one after the other.
    fn variant_cells(&self, v: &Variant) -> Result<Vec<Cell>> {
        self.fits()
            .into_iter()
            .map(|(data, speed_sd)| {
                let outcome = match self.fit_one(v, data, speed_sd) {
                    Err(Error::Cancelled) => return Err(Error::Cancelled),
                    Err(e) => Err(e.to_string()),
                    Ok(f) => Ok(f),
                };
                Ok(Cell {
                    data,
                    speed_sd_um_s: self.effective_sd(data, speed_sd),
                    outcome,
                })
            })
            .collect()
    }

    /// One fit of `v` to `data` (its leave-one-out check if asked for).
    fn fit_one(&self, v: &Variant, data: DataSet, speed_sd: Option<f64>) -> Result<Fitted> {
        let fit_data = self.data(data, speed_sd);
        let request = self.request(v, fit_data.clone());
        let setup = request.setups()?.remove(0);
        let result = fit(&fit_data, &setup)?;
        let loo = if self.leave_one_out {
            Some(leave_one_out(&fit_data, &setup)?)
        } else {
            None
        };
        Ok((result, loo))
    }
}

impl Discrimination {
    /// The variant of lowest AIC among the fits of `data` at the speed sd
    /// `speed_sd` (`None` for the reversals alone), and its fit.
    pub fn best(&self, data: DataSet, speed_sd: Option<f64>) -> Option<(&Variant, &Fitted)> {
        report::fitted(self, data, speed_sd)
            .into_iter()
            .min_by(|a, b| a.1.0.goodness.aic.total_cmp(&b.1.0.goodness.aic))
    }
}
