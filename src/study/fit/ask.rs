//! A calibration as a face states it ([`FitAsk`]): the data files (or the
//! paper's), the lists as typed, the bounds; turned into a [`FitRequest`]
//! and the record of what was typed ([`ProducedBy`]) here once.

use super::{FitRequest, SdMeaning, load_data};
use crate::data::geometry::Geometry;
use crate::data::measured::Measured;
use crate::data::parameter::{self, Parameter};
use crate::error::Result;
use crate::model::Model;
use crate::robot::Robot;
use crate::study::predict::Predictor;
use crate::study::produced_by::ProducedBy;

/// A calibration as a face states it.
#[derive(Debug, Clone)]
pub struct FitAsk {
    /// The reference robot.
    pub reference: Robot,
    /// How the user named it, for the outputs (`None`: the default robot).
    pub config: Option<String>,
    /// The speeds' own robot of a joint fit.
    pub speed_robot: Option<Robot>,
    /// How the user named that robot, for the outputs.
    pub speeds_config: Option<String>,
    /// Measured reversal frequencies (a CSV file or columns). With
    /// neither table: the paper's Figure 6.
    pub reversals: Option<Measured>,
    /// Measured speeds (a CSV file or columns).
    pub speeds: Option<Measured>,
    /// What the data's sds stand for.
    pub sd: SdMeaning,
    /// The model.
    pub model: Model,
    /// The fitted parameters, comma-separated. Default `radius_um`.
    pub fit: String,
    /// Bounds of fitted parameters ([`super::bound`]).
    pub bounds: Vec<(Parameter, f64, f64)>,
    /// The geometry hypotheses, comma-separated. Default `fixed-short`.
    pub geometry: String,
    /// Refit without each observation in turn. Default true.
    pub leave_one_out: bool,
}

impl Default for FitAsk {
    fn default() -> Self {
        FitAsk {
            reference: Robot::default(),
            config: None,
            speed_robot: None,
            speeds_config: None,
            reversals: None,
            speeds: None,
            sd: SdMeaning::Spread,
            model: Model::steady(),
            fit: "radius_um".into(),
            bounds: Vec::new(),
            geometry: "fixed-short".into(),
            leave_one_out: true,
        }
    }
}

impl FitAsk {
    /// The request, its data read and every row checked against every
    /// hypothesis, its unknowns bounded; and what was typed, for the
    /// outputs.
    ///
    /// # Errors
    /// A bad list (named `fit`, `geometry`), bound (`bound`), data file or
    /// row.
    pub fn request(&self) -> Result<(FitRequest, ProducedBy)> {
        let parameters = parameter::parse_list("fit", &self.fit)?;
        let geometries = Geometry::parse_list("geometry", &self.geometry)?;
        let (data, sources) = load_data(self.reversals.as_ref(), self.speeds.as_ref())?;
        let request = FitRequest {
            reference: self.reference.clone(),
            speed_robot: self.speed_robot.clone(),
            data,
            sd: self.sd,
            predictor: Predictor::new(self.model),
            parameters,
            bounds: self.bounds.clone(),
            geometries,
            leave_one_out: self.leave_one_out,
        };
        request.unknowns()?;
        request.check()?;
        let labels = ProducedBy::new(self.config.clone())
            .with("data", sources)
            .with("fit", &self.fit)
            .with("geometry", &self.geometry);
        let labels = match &self.speeds_config {
            Some(name) => labels.with("speeds_config", name),
            None => labels,
        };
        Ok((request, labels))
    }
}
