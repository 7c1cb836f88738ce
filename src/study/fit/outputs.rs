//! The files of a calibration, in memory: `fit.json`, the picture of the
//! data and the fitted models, and the fitted robot as a robot file.

use super::{FitRequest, FitRun};
use crate::error::Result;
use crate::fs::Outputs;
use crate::fs::files::Files;
use crate::plot::PictureSize;
use crate::study::fit::render::fit_json;
use crate::study::produced_by::ProducedBy;
use std::path::PathBuf;

/// The files of a calibration a face asks for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FitFiles {
    /// `fit.json`: the best hypothesis, every hypothesis, what produced it.
    pub out: PathBuf,
    /// The picture of the data and the fitted models.
    pub picture: Option<PathBuf>,
    /// Its size.
    pub picture_size: PictureSize,
    /// The best hypothesis's robot as a robot file.
    pub robot: Option<PathBuf>,
}

impl FitFiles {
    /// The line a face prints once the files are written, `elapsed_s`
    /// after the fit began: `wrote fit.json, fit.svg and robot.json in 1.2 s`.
    pub fn wrote(&self, elapsed_s: f64) -> String {
        let mut paths = vec![self.out.display().to_string()];
        paths.extend(
            self.picture
                .iter()
                .chain(&self.robot)
                .map(|p| p.display().to_string()),
        );
        let last = paths.pop().unwrap_or_default();
        let first = paths.join(", ");
        let all = if first.is_empty() {
            last
        } else {
            format!("{first} and {last}")
        };
        format!("wrote {all} in {elapsed_s:.1} s\n")
    }

    /// Fails unless every file can be written and none replaces one of
    /// `inputs` or another (names `out`, `robot_out`, `plot`).
    pub fn check(&self, inputs: Files) -> Result<()> {
        if let Some(p) = &self.picture {
            crate::fs::check_picture("plot", p)?;
        }
        self.picture_size.validate()?;
        inputs
            .output("out", Some(&self.out))
            .output("robot_out", self.robot.as_deref())
            .output("plot", self.picture.as_deref())
            .check()
    }
}

impl FitRun {
    /// The best hypothesis's robot file, made from what the user typed
    /// (`labels`: the fitted parameters, the robot it started from).
    pub fn robot_file(&self, labels: &ProducedBy) -> crate::robot::Robot {
        let from = labels.config.as_deref().unwrap_or("the default robot");
        self.fitted_robot(labels.get("fit").as_str().unwrap_or_default(), from)
    }

    /// The files of `files` for this run of `request`, `fit.json` (the
    /// main output) first.
    ///
    /// # Errors
    /// A failure to draw the picture.
    pub fn outputs(
        &self,
        request: &FitRequest,
        labels: &ProducedBy,
        files: &FitFiles,
    ) -> Result<Outputs> {
        let mut outputs = Outputs::new();
        outputs.add_json(&files.out, fit_json(&self.results, self.best, labels));
        #[cfg(feature = "plot")]
        if let Some(p) = &files.picture {
            let bytes = crate::plot::render(p, files.picture_size, |f| {
                crate::study::pictures::fit(f, &self.results, &request.data, &request.predictor)
            })?;
            outputs.add(p, bytes);
        }
        #[cfg(not(feature = "plot"))]
        let _ = request;
        if let Some(p) = &files.robot {
            let text = self.robot_file(labels).to_json() + "\n";
            outputs.add(p, text.into_bytes());
        }
        Ok(outputs)
    }
}
