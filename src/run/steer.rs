//! The steering search as a job: candidate robots in chunks, then the pairs
//! from all of them, and the files it writes.

use super::{Job, PartStream};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::plot::{PictureFormat, PictureSize};
use crate::robot::Robot;
use crate::study::design::{Candidate, SteeringPair, Window};
use crate::study::predict::Predictor;
use crate::study::produced_by::ProducedBy;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

/// Largest steering search: 1000 robots, about 500,000 pairs.
pub const MAX_CANDIDATES: usize = 1000;

/// The candidate ratios searched when none are given (20 from 1.1 to 3).
pub const DEFAULT_RATIOS: &str = "1.1:3:20";
/// The candidate short-tail lengths (um) searched when none are given.
pub const DEFAULT_SHORT_UM: &str = "100:400:16";
/// How many of the best pairs are reported when not said.
pub const DEFAULT_KEEP: usize = 5;

/// Two robots to steer independently by frequency: every pair of the
/// candidates `ratios` x `short_lengths_um` (the rest is `reference`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteerSpec {
    /// The robot the candidates share, and its drive band.
    pub reference: Robot,
    /// The model.
    pub model: Model,
    /// Candidate ratios, each > 1.
    pub ratios: Vec<f64>,
    /// Candidate short-tail lengths (um), each in `(0, 1e4]`.
    pub short_lengths_um: Vec<f64>,
    /// How many of the best pairs to report, in `[1, 1000]`.
    pub keep: usize,
    /// Format of the picture.
    pub picture_format: PictureFormat,
    /// Size of the picture (default: each picture's own).
    #[serde(default, skip_serializing_if = "PictureSize::is_default")]
    pub picture_size: PictureSize,
    /// What the user typed, for the outputs.
    pub labels: ProducedBy,
}

impl SteerSpec {
    /// Checks the model, the grid, every candidate robot and `keep`.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        crate::study::sweep::Grid::list("ratio", self.ratios.clone())?;
        crate::study::sweep::Grid::list("short_um", self.short_lengths_um.clone())?;
        if let Some(&r) = self.ratios.iter().find(|&&r| !(r > 1.0 && r <= 100.0)) {
            return Err(Error::invalid(
                "ratio",
                r,
                "values in (1, 100] (identical tails do not swim)",
            ));
        }
        let lengths = crate::domain::TAIL_LENGTH_UM;
        if let Some(&l) = self
            .short_lengths_um
            .iter()
            .find(|&&l| !lengths.contains(l))
        {
            return Err(Error::invalid(
                "short_um",
                l,
                format!("every value in {}", lengths.text),
            ));
        }
        crate::error::require_count("keep", self.keep, 1, 1000)?;
        let n = self.ratios.len() * self.short_lengths_um.len();
        if n > MAX_CANDIDATES {
            return Err(Error::invalid(
                "candidate robots (--ratio x --short-um)",
                n as f64,
                format!("at most {MAX_CANDIDATES} (the pairs grow as its square)"),
            ));
        }
        self.robots().map(|_| ())
    }

    /// The candidate robots, short tail by short tail, ratio by ratio.
    pub fn robots(&self) -> Result<Vec<Robot>> {
        crate::study::design::steering_robots(&self.reference, &self.ratios, &self.short_lengths_um)
            .map_err(|e| match e {
                Error::InvalidInput { message, .. } => Error::InvalidInput {
                    name: "short_um".into(),
                    message,
                },
                other => other,
            })
    }

    /// The files of the output folder.
    pub fn output_files(&self) -> Vec<String> {
        vec![
            "design_steering.csv".into(),
            "design_steering.json".into(),
            format!("design_steering.{}", self.picture_format.ext()),
        ]
    }

    /// The job (validated).
    pub fn job(&self) -> Result<SteerJob<'_>> {
        self.validate()?;
        Ok(SteerJob {
            spec: self,
            predictor: Predictor::new(self.model),
            robots: self.robots()?,
        })
    }
}

/// A steering search in chunks of candidates.
pub struct SteerJob<'a> {
    spec: &'a SteerSpec,
    predictor: Predictor,
    robots: Vec<Robot>,
}

/// A finished steering search.
#[derive(Debug, Clone)]
pub struct SteerOutput {
    /// Every candidate, in order.
    pub candidates: Vec<Candidate>,
    /// The best pairs.
    pub pairs: Vec<SteeringPair>,
}

impl Job for SteerJob<'_> {
    type Part = Vec<Candidate>;
    type Output = SteerOutput;

    fn units(&self) -> usize {
        self.robots.len()
    }

    fn default_chunk_size(&self) -> usize {
        super::default_chunk("steer", self.spec.model.is_steady())
    }

    fn compute(&self, range: Range<usize>) -> Result<Vec<Candidate>> {
        let cands = self.robots[range.clone()]
            .iter()
            .map(|rob| crate::study::design::candidate(&self.spec.reference, &self.predictor, rob))
            .collect::<Result<Vec<_>>>()?;
        // What the chunk file gives back, so that every path agrees.
        self.decode("steering chunk", range, super::json_lines(&cands))
    }

    fn encode<'p>(&self, cands: &'p Vec<Candidate>) -> Result<Cow<'p, [u8]>> {
        Ok(Cow::Owned(super::json_lines(cands)))
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<Vec<Candidate>> {
        let cands: Vec<Candidate> = super::from_json_lines(name, "candidate", &bytes, range.len())?;
        for (c, rob) in cands.iter().zip(&self.robots[range]) {
            let same = c.ratio.to_bits() == rob.tails.ratio.to_bits()
                && c.short_length_um.to_bits() == rob.tails.short_length_um.to_bits()
                && c.long_length_um.to_bits() == rob.long_length_um().to_bits();
            if !same {
                return Err(Error::InvalidInput {
                    name: name.into(),
                    message: format!(
                        "holds the candidate of ratio {}, short tail {} um where this search has ratio {}, short tail {} um",
                        c.ratio, c.short_length_um, rob.tails.ratio, rob.tails.short_length_um
                    ),
                });
            }
        }
        Ok(cands)
    }

    fn assemble(&self, parts: &mut PartStream<'_, Vec<Candidate>>) -> Result<SteerOutput> {
        let mut candidates: Vec<Candidate> = Vec::new();
        for p in parts {
            candidates.extend(p?);
        }
        let pairs = crate::study::design::pairs_of(
            &self.spec.reference,
            &self.predictor,
            &candidates,
            self.spec.keep,
        )?;
        Ok(SteerOutput { candidates, pairs })
    }
}

/// Writes a finished steering search into the folder `out` (created if
/// missing), as one set ([`steering_outputs`], committed).
pub fn write_steering(spec: &SteerSpec, output: &SteerOutput, out: &Path) -> Result<()> {
    steering_outputs(spec, output, out)?.commit()
}

/// The files of [`write_steering`] in the folder `out`, in memory:
/// `design_steering.json` (the main output), `design_steering.csv` and,
/// with the `plot` feature and at least one pair, a picture of the best
/// pair; without a pair, an earlier run's picture is removed
/// ([`crate::fs::Outputs::retire`]).
pub fn steering_outputs(
    spec: &SteerSpec,
    output: &SteerOutput,
    out: &Path,
) -> Result<crate::fs::Outputs> {
    let mut files = crate::fs::Outputs::new();
    files.add_json(
        out.join("design_steering.json"),
        json!({
            "produced_by": spec.labels.json("twotail design steer", json!({"model": spec.model.name()})),
            "pairs": output.pairs,
        }),
    );
    let csv = out.join("design_steering.csv");
    files.add_rows(&csv, steering_table(&output.pairs))?;
    let path = out.join(format!("design_steering.{}", spec.picture_format.ext()));
    match output.pairs.first() {
        #[cfg(feature = "plot")]
        Some(best) => {
            let bytes = crate::plot::render(&path, spec.picture_size, |file| {
                crate::study::pictures::steering(&spec.reference, best, file)
            })?;
            files.add(path, bytes);
        }
        #[cfg(not(feature = "plot"))]
        Some(_) => {}
        // An earlier run's picture would show a pair this run did not find.
        None => files.retire(path),
    }
    Ok(files)
}

/// The CSV of the pairs, one row per pair.
fn steering_table(pairs: &[SteeringPair]) -> crate::fs::table::Rows {
    let columns: Vec<String> = [
        "rank",
        "ratio_1",
        "short_length_um_1",
        "long_length_um_1",
        "ratio_2",
        "short_length_um_2",
        "long_length_um_2",
        "window_a_low_hz",
        "window_a_high_hz",
        "window_a_velocity_1_um_s",
        "window_a_velocity_2_um_s",
        "window_b_low_hz",
        "window_b_high_hz",
        "window_b_velocity_1_um_s",
        "window_b_velocity_2_um_s",
        "narrower_window_hz",
        "slowest_um_s",
    ]
    .map(String::from)
    .to_vec();
    let window = |w: &Option<Window>| match w {
        Some(w) => [w.low_hz, w.high_hz, w.velocity_1_um_s, w.velocity_2_um_s].map(Some),
        None => [None; 4],
    };
    let rows: Vec<Vec<Option<f64>>> = pairs
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let (a, b) = (&p.robot_1, &p.robot_2);
            let mut row = vec![Some((k + 1) as f64)];
            row.extend([a.ratio, a.short_length_um, a.long_length_um].map(Some));
            row.extend([b.ratio, b.short_length_um, b.long_length_um].map(Some));
            row.extend(window(&p.window_a));
            row.extend(window(&p.window_b));
            row.extend([p.score_hz, p.slowest_um_s].map(Some));
            row
        })
        .collect();
    (columns, rows)
}

impl SteerOutput {
    /// What a finished steering search says: the candidates and pairs,
    /// searched in `elapsed_s`, the table, and the files of the folder
    /// `out`.
    pub fn summary(&self, spec: &SteerSpec, out: &Path, elapsed_s: f64) -> String {
        let band = spec.reference.drive.band_hz;
        let n = self.candidates.len();
        let wrote = if self.pairs.is_empty() {
            format!(
                "no pair found; wrote {}/design_steering.csv and .json",
                out.display()
            )
        } else {
            let ext = spec.picture_format.ext();
            format!(
                "wrote {}/design_steering.csv, .json and .{ext}",
                out.display()
            )
        };
        format!(
            "{n} candidate robots, {} pairs, searched in {elapsed_s:.2} s ({} model, band {}-{} Hz)\n{}{wrote}\n",
            n * (n - 1) / 2,
            spec.model.name(),
            band[0],
            band[1],
            self.table()
        )
    }

    /// The best pairs as a readable table.
    pub fn table(&self) -> String {
        let o = self;
        let mut out = String::from(
            "rank  robot 1 (ratio, short/long um)   robot 2                      window A: 1 fwd, 2 back   window B: 1 back, 2 fwd   narrower (Hz)  slowest (um/s)\n",
        );
        let w = |w: &Option<Window>| {
            w.as_ref().map_or("none".to_string(), |w| {
                format!("{:.2}-{:.2} Hz", w.low_hz, w.high_hz)
            })
        };
        for (k, p) in o.pairs.iter().enumerate() {
            out += &format!(
                "{:<5} {:<5.3} {:>6.1}/{:<6.1}             {:<5.3} {:>6.1}/{:<6.1}          {:<25} {:<25} {:>8.3} {:>14.4}\n",
                k + 1,
                p.robot_1.ratio,
                p.robot_1.short_length_um,
                p.robot_1.long_length_um,
                p.robot_2.ratio,
                p.robot_2.short_length_um,
                p.robot_2.long_length_um,
                w(&p.window_a),
                w(&p.window_b),
                p.score_hz,
                p.slowest_um_s
            );
        }
        out
    }
}
