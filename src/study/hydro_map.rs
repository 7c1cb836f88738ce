//! The velocity map under both hydrodynamics: the same grid swept by the
//! steady model with resistive-force theory and with the nonlocal
//! hydrodynamics ([docs/model.md section 4](crate::model_doc#the-steady-model-with-nonlocal-hydrodynamics)),
//! the reversal frequency of each ratio under both with their relative
//! change (`reversals.csv`), and the difference of the two velocity maps as
//! a picture (`velocity_difference.svg` or `.png`) with the nonlocal
//! reversal curve over it.

use crate::beam::BeamModel;
use crate::data::robots::RobotChoice;
use crate::domain::{FREQUENCY_HZ, RATIO};
use crate::error::{Error, Result};
use crate::fs::Outputs;
use crate::hydro::Hydrodynamics;
use crate::model::Model;
use crate::plot::{PictureFormat, PictureSize};
use crate::progress::Progress;
use crate::study::sweep::{
    DEFAULT_FREQUENCIES, DEFAULT_RATIOS, Grid, ReversalRow, Sweep, reversals_from_sweep, sweep,
};
use std::path::Path;

/// What to compare: a robot, a grid and the beam theory.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct HydroMapRequest {
    /// The robot [default: the paper's Figure 2a robot].
    #[cfg_attr(feature = "cli", command(flatten))]
    pub robot: RobotChoice,
    /// Length ratios l_long / l_short, each in [1, 100]: a list or a range `START:STOP:COUNT`.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "R", default_value = DEFAULT_RATIOS, allow_hyphen_values = true)
    )]
    pub ratio: String,
    /// Drive frequencies in Hz: a list or a range `START:STOP:COUNT`.
    #[cfg_attr(
        feature = "cli",
        arg(long, value_name = "F", default_value = DEFAULT_FREQUENCIES, allow_hyphen_values = true)
    )]
    pub freq: String,
    /// Beam theory of the tails [default: timoshenko-rayleigh].
    #[cfg_attr(feature = "cli", arg(long, value_enum))]
    pub beam: Option<BeamModel>,
    /// Format of the picture.
    #[cfg_attr(feature = "cli", arg(long = "format", value_enum, default_value_t = PictureFormat::Svg))]
    pub picture_format: PictureFormat,
    /// Size of the picture.
    #[cfg_attr(feature = "cli", command(flatten))]
    pub picture_size: PictureSize,
}

impl Default for HydroMapRequest {
    fn default() -> Self {
        HydroMapRequest {
            robot: RobotChoice::default(),
            ratio: DEFAULT_RATIOS.into(),
            freq: DEFAULT_FREQUENCIES.into(),
            beam: None,
            picture_format: PictureFormat::default(),
            picture_size: PictureSize::default(),
        }
    }
}

/// The two maps and their reversals.
#[derive(Debug, Clone)]
pub struct HydroMap {
    /// The map under resistive-force theory.
    pub rft: Sweep,
    /// The map under the nonlocal hydrodynamics.
    pub nonlocal: Sweep,
    /// The reversal frequencies of each ratio under each.
    pub reversals: [Vec<ReversalRow>; 2],
    picture: (PictureFormat, PictureSize),
}

impl HydroMapRequest {
    /// The names of the files written in the output folder.
    pub fn output_files(&self) -> Vec<String> {
        let picture = format!("velocity_difference.{}", self.picture_format.ext());
        vec!["reversals.csv".into(), picture]
    }

    /// The steady model under `hydro`, with the request's beam theory.
    fn model(&self, hydro: Hydrodynamics) -> Result<Model> {
        Model::named("steady", self.beam, Some(hydro), None)
    }

    /// Sweeps the grid under both hydrodynamics; `progress` counts the
    /// points of both.
    ///
    /// # Errors
    /// A bad grid (named `ratio` or `freq`), robot or model.
    pub fn compute(&self, progress: &dyn Progress) -> Result<HydroMap> {
        let robot = self.robot.robot()?;
        let ratios = Grid::parse_in("ratio", &self.ratio, &RATIO)?;
        let freqs = Grid::parse_in("freq", &self.freq, &FREQUENCY_HZ)?;
        let models = [Hydrodynamics::Rft, Hydrodynamics::Nonlocal].map(|h| self.model(h));
        let [rft_model, nonlocal_model] = models;
        let (rft_model, nonlocal_model) = (rft_model?, nonlocal_model?);
        progress.start(2 * (ratios.len() * freqs.len()) as u64);
        let rft = sweep(&robot, &ratios, &freqs, &rft_model, progress)?;
        let nonlocal = sweep(&robot, &ratios, &freqs, &nonlocal_model, progress)?;
        progress.finish();
        let reversals = [
            reversals_from_sweep(&robot, &rft, &rft_model)?,
            reversals_from_sweep(&robot, &nonlocal, &nonlocal_model)?,
        ];
        Ok(HydroMap {
            rft,
            nonlocal,
            reversals,
            picture: (self.picture_format, self.picture_size),
        })
    }
}

impl HydroMap {
    /// `ratio,reversal_hz_rft,reversal_hz_nonlocal,relative_change`: each
    /// ratio's lowest reversal on the grid under each hydrodynamics (empty
    /// where there is none) and `nonlocal / rft - 1`.
    pub fn reversal_csv(&self) -> String {
        let mut out = String::from("ratio,reversal_hz_rft,reversal_hz_nonlocal,relative_change\n");
        for (r, n) in self.reversals[0].iter().zip(&self.reversals[1]) {
            let (a, b) = (r.roots.first(), n.roots.first());
            let cell = |v: Option<&f64>| v.map_or(String::new(), |v| v.to_string());
            let change = match (a, b) {
                (Some(a), Some(b)) => (b / a - 1.0).to_string(),
                _ => String::new(),
            };
            out.push_str(&format!("{},{},{},{change}\n", r.ratio, cell(a), cell(b)));
        }
        out
    }

    /// The nonlocal map's velocities less the resistive-force theory's
    /// (m/s), point by point, as a sweep of the same grid.
    pub fn difference(&self) -> Sweep {
        let mut out = self.nonlocal.clone();
        for (p, r) in out.points.iter_mut().zip(&self.rft.points) {
            p.velocity -= r.velocity;
        }
        out
    }

    /// The largest `|U_nonlocal - U_rft|` over the grid (m/s).
    pub fn largest_difference(&self) -> f64 {
        self.difference()
            .points
            .iter()
            .map(|p| p.velocity.abs())
            .fold(0.0, f64::max)
    }

    /// What a face prints: the ratios that reverse under each, the mean
    /// and extreme relative change of the reversal frequency, the largest
    /// velocity difference.
    pub fn summary(&self) -> String {
        let reversing = |rows: &[ReversalRow]| rows.iter().filter(|r| !r.roots.is_empty()).count();
        let changes: Vec<f64> = self.reversals[0]
            .iter()
            .zip(&self.reversals[1])
            .filter_map(|(r, n)| Some(n.roots.first()? / r.roots.first()? - 1.0))
            .collect();
        let mean = changes.iter().sum::<f64>() / changes.len().max(1) as f64;
        let (lo, hi) = changes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
                (a.min(c), b.max(c))
            });
        format!(
            "{} ratios: {} reverse under rft, {} under nonlocal; the reversal frequency changes by \
             {:+.1} % on average ({:+.1} % to {:+.1} %) over the {} that reverse under both; \
             the largest velocity difference is {:.3} um/s\n",
            self.rft.ratios.len(),
            reversing(&self.reversals[0]),
            reversing(&self.reversals[1]),
            100.0 * mean,
            100.0 * lo,
            100.0 * hi,
            changes.len(),
            1e6 * self.largest_difference(),
        )
    }

    /// The files in the folder `dir`: `reversals.csv` (the main output) and
    /// the difference picture.
    ///
    /// # Errors
    /// A picture that cannot be drawn (a non-finite velocity).
    pub fn outputs(&self, dir: &Path) -> Result<Outputs> {
        let (format, size) = self.picture;
        let picture = dir.join(format!("velocity_difference.{}", format.ext()));
        let difference = self.difference();
        let title = "U nonlocal - U rft (um/s); points: nonlocal reversal frequency";
        let bytes = crate::plot::render(&picture, size, |file| {
            crate::study::pictures::velocity_map(file, &difference, &self.reversals[1], title)
        })?;
        if bytes.is_empty() {
            return Err(Error::input("picture", "nothing drawn"));
        }
        let mut outputs = Outputs::new();
        outputs.add(dir.join("reversals.csv"), self.reversal_csv().into_bytes());
        outputs.add(picture, bytes);
        Ok(outputs)
    }
}
