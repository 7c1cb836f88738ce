//! A comparison as a face states it ([`CompareRequest`]): the files given
//! or the paper's defaults, the lists as typed; turned into a
//! [`CompareSpec`] here once.

use super::CompareSpec;
use crate::data::experiment::paper;
use crate::data::geometry::Geometry;
use crate::data::measured::Measured;
use crate::data::robots;
use crate::error::{Error, Result};
use crate::model::{Model, TimeDomain};
use crate::plot::{PictureFormat, PictureSize};
use crate::robot::Robot;
use crate::study::fit::SdMeaning;
use crate::study::produced_by::ProducedBy;
use std::path::PathBuf;

/// A comparison as a face states it: each `None` is the paper's default.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareRequest {
    /// The robot of the reversal frequencies, a robot file or a shipped
    /// robot's name with settings changed. Default the paper's Figure 2a
    /// robot.
    pub config: robots::RobotChoice,
    /// The robot of the speeds. Default `figure5`.
    pub speeds_config: Option<PathBuf>,
    /// Measured reversal frequencies (a CSV file or columns). Default
    /// the paper's Figure 6.
    pub reversals: Option<Measured>,
    /// Measured speeds (a CSV file or columns). Default the paper's
    /// Figure 5.
    pub speeds: Option<Measured>,
    /// The models, comma-separated. Default `steady,nonlinear`.
    pub models: String,
    /// The geometry hypotheses, comma-separated. Default `fixed-short`.
    pub geometry: String,
    /// Segments per tail of the time-domain model. Default the model's.
    pub segments: Option<usize>,
    /// What the measured sds stand for. Default spread.
    pub sd: SdMeaning,
    /// Format of the pictures.
    pub picture_format: PictureFormat,
    /// Size of the pictures.
    pub picture_size: PictureSize,
}

impl Default for CompareRequest {
    fn default() -> Self {
        CompareRequest {
            config: robots::RobotChoice::default(),
            speeds_config: None,
            reversals: None,
            speeds: None,
            models: "steady,nonlinear".into(),
            geometry: "fixed-short".into(),
            segments: None,
            sd: SdMeaning::Spread,
            picture_format: PictureFormat::default(),
            picture_size: PictureSize::default(),
        }
    }
}

/// The models of the list `text` (named `name`), each at most once, the
/// time-domain one with `segments` per tail.
///
/// # Errors
/// An unknown or repeated model, an empty list, bad segments.
pub fn parse_models(name: &str, text: &str, segments: usize) -> Result<Vec<Model>> {
    let mut out: Vec<Model> = Vec::new();
    for m in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let model = match m
            .parse::<Model>()
            .map_err(|e| Error::input(name, e.to_string()))?
        {
            Model::TimeDomain(t) => Model::TimeDomain(TimeDomain { segments, ..t }),
            steady => steady,
        };
        model.validate()?;
        if out.iter().any(|q| q.label() == model.label()) {
            return Err(Error::input(name, format!("'{m}' is listed twice")));
        }
        out.push(model);
    }
    if out.is_empty() {
        let why = "no model given: expected steady, nonlinear, nonlocal or a list of them";
        return Err(Error::input(name, why));
    }
    Ok(out)
}

/// The robot of the setting `name`: the file or shipped robot given, or
/// `default`.
fn robot(
    name: &str,
    given: Option<&std::path::Path>,
    default: fn() -> Result<Robot>,
) -> Result<Robot> {
    match given {
        Some(p) => robots::resolve(name, p)?.robot(),
        None => default(),
    }
}

impl CompareRequest {
    /// The comparison's specification: robots and data read (or the
    /// paper's), lists parsed, everything checked.
    ///
    /// # Errors
    /// A bad robot, data file, list or setting, named as the request's
    /// fields.
    pub fn spec(&self) -> Result<CompareSpec> {
        self.spec_with(self.config.robot()?, self.config.label())
    }

    /// [`Self::spec`] with the reference robot given (a face that holds
    /// it, not its file), `config` ignored; `label` is what the outputs
    /// record as the robot (`None`: the default robot).
    ///
    /// # Errors
    /// As [`Self::spec`].
    pub fn spec_with(&self, reference: Robot, robot_label: Option<String>) -> Result<CompareSpec> {
        let segments = self.segments.unwrap_or(TimeDomain::default().segments);
        Model::TimeDomain(TimeDomain {
            segments,
            ..TimeDomain::default()
        })
        .validate()?;
        let speeds = match &self.speeds {
            Some(m) => m.speeds()?,
            None => paper::figure5_speeds(),
        };
        let measured = match &self.reversals {
            Some(m) => m.reversals()?.rows,
            None => paper::figure6_reversals().rows,
        };
        let label = |p: &Option<PathBuf>| p.as_deref().map(robots::label_of);
        let spec = CompareSpec {
            reference,
            speed_robot: robot("speeds_config", self.speeds_config.as_deref(), || {
                robots::named("figure5")
            })?,
            measured,
            paper: paper::figure2a_model().rows,
            speed_sd_assumed: speeds.sd_assumed(),
            speeds: speeds.rows,
            sd: self.sd,
            models: parse_models("models", &self.models, segments)?,
            geometries: Geometry::parse_list("geometry", &self.geometry)?,
            picture_format: self.picture_format,
            picture_size: self.picture_size,
            labels: ProducedBy::new(robot_label)
                .with("speeds_config", label(&self.speeds_config))
                .with("models", &self.models)
                .with("geometry", &self.geometry)
                .with("segments", segments),
        };
        spec.validate()?;
        Ok(spec)
    }
}
