//! A Monte Carlo as a face states it ([`McRequest`]): the uncertain
//! inputs and the groups as typed, every other setting with its default;
//! turned into a [`MonteCarloSpec`] here once, for every face.

use super::monte_carlo::{MonteCarloSpec, mc_inputs};
use crate::data::geometry::Geometry;
use crate::data::measured::Measured;
use crate::error::Result;
use crate::model::Model;
use crate::plot::{PictureFormat, PictureSize};
use crate::robot::Robot;
use crate::study::produced_by::ProducedBy;
use crate::study::uncertainty::Uncertain;

/// A Monte Carlo propagation as a face states it.
#[derive(Debug, Clone, PartialEq)]
pub struct McRequest {
    /// The reference robot.
    pub reference: Robot,
    /// How the user named it, for the outputs (`None`: the default robot).
    pub config: Option<String>,
    /// The model.
    pub model: Model,
    /// How the tail lengths follow a drawn ratio. Default fixed-short.
    pub geometry: Geometry,
    /// The uncertain parameters, `NAME=MEAN:SD` or `NAME=MEAN:SD:uniform`.
    pub vary: Vec<String>,
    /// The groups: `paper` (Figure 6) or a reversal CSV's path. With
    /// neither groups nor `vary`: the paper's spreads on the Figure 6
    /// groups ([`super::monte_carlo::paper_spreads`]).
    pub groups: Option<String>,
    /// The groups as a table a face holds (a CSV file or columns), in
    /// place of `groups`; `groups` then only labels them in the outputs.
    pub group_table: Option<Measured>,
    /// Samples per run. Default 2000.
    pub samples: usize,
    /// Seed of the random streams. Default 1.
    pub seed: u64,
    /// Frequencies (Hz) at which to report the speed.
    pub frequencies: Vec<f64>,
    /// Histogram bins. Default 40.
    pub bins: usize,
    /// Format of the histograms.
    pub picture_format: PictureFormat,
    /// Size of the pictures.
    pub picture_size: PictureSize,
}

impl Default for McRequest {
    fn default() -> Self {
        McRequest {
            reference: Robot::default(),
            config: None,
            model: Model::steady(),
            geometry: Geometry::FixedShort,
            vary: Vec::new(),
            groups: None,
            group_table: None,
            samples: 2000,
            seed: 1,
            frequencies: Vec::new(),
            bins: 40,
            picture_format: PictureFormat::default(),
            picture_size: PictureSize::default(),
        }
    }
}

impl McRequest {
    /// The specification, checked ([`MonteCarloSpec::plan`]), and whether
    /// the paper's default inputs were taken (a face says so:
    /// [`super::monte_carlo::PAPER_DEFAULT_NOTE`]).
    ///
    /// # Errors
    /// A bad `vary` entry or groups file (named `vary`, `groups`), or a
    /// setting out of range.
    pub fn spec(&self) -> Result<(MonteCarloSpec, bool)> {
        let vary = self
            .vary
            .iter()
            .map(|s| Uncertain::parse("vary", s))
            .collect::<Result<Vec<_>>>()?;
        // A table given takes the place of a groups file.
        let groups = match &self.group_table {
            Some(_) => Some("paper"),
            None => self.groups.as_deref(),
        };
        let mut inputs = mc_inputs(vary, groups)?;
        if let Some(table) = &self.group_table {
            inputs.groups = Some(table.reversals()?.rows);
        }
        let spec = MonteCarloSpec {
            reference: self.reference.clone(),
            model: self.model,
            geometry: self.geometry,
            vary: inputs.vary,
            groups: inputs.groups,
            samples: self.samples,
            seed: self.seed,
            frequencies: self.frequencies.clone(),
            bins: self.bins,
            picture_format: self.picture_format,
            picture_size: self.picture_size,
            labels: ProducedBy::new(self.config.clone())
                .with("vary", &self.vary)
                .with("groups", &self.groups),
        };
        spec.plan()?;
        Ok((spec, inputs.paper_default))
    }
}
