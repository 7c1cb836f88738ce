//! Monte Carlo propagation as a job: one run per measured group (or one for
//! all inputs), its samples in chunks, and the folder of files it writes.

use super::{Job, PartStream};
use crate::data::experiment::ReversalRecord;
use crate::data::geometry::Geometry;
use crate::data::parameter::Parameter;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::plot::{PictureFormat, PictureSize};
use crate::robot::Robot;
use crate::study::predict::Predictor;
use crate::study::produced_by::ProducedBy;
use crate::study::uncertainty::{
    Distribution, McResult, McSetup, Sample, Uncertain, summarize_run,
};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ops::Range;
use std::path::Path;

/// A Monte Carlo propagation of measurement spreads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloSpec {
    /// The robot whose other parameters stay fixed.
    pub reference: Robot,
    /// The model.
    pub model: Model,
    /// How the tail lengths follow a drawn ratio (not `explicit`).
    pub geometry: Geometry,
    /// The uncertain parameters common to every run.
    pub vary: Vec<Uncertain>,
    /// One run per group, each drawing its ratio from
    /// `N(ratio, ratio_sd)`; `None` for one run of `vary` alone.
    pub groups: Option<Vec<ReversalRecord>>,
    /// Samples per run.
    pub samples: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// Frequencies (Hz) at which the speeds are reported.
    pub frequencies: Vec<f64>,
    /// Histogram bins, in `[1, 1000]`.
    pub bins: usize,
    /// Format of the histograms.
    pub picture_format: PictureFormat,
    /// Size of the pictures (default: each picture's own).
    #[serde(default, skip_serializing_if = "PictureSize::is_default")]
    pub picture_size: PictureSize,
    /// What the user typed, for the outputs.
    pub labels: ProducedBy,
}

/// One run of a Monte Carlo: its label, the group it stands for, its setup.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupRun {
    /// `all`, `r1.48`, or `r1.48_line3` when a ratio repeats.
    pub label: String,
    /// The measured group, if any.
    pub group: Option<ReversalRecord>,
    /// The run.
    pub setup: McSetup,
}

/// The uncertain inputs and the measured groups of a Monte Carlo, as a
/// user gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct McInputs {
    /// The uncertain inputs.
    pub vary: Vec<Uncertain>,
    /// The measured groups, if any.
    pub groups: Option<Vec<ReversalRecord>>,
    /// True when neither was given and the paper's spreads on the Figure 6
    /// groups were taken ([`paper_spreads`]).
    pub paper_default: bool,
}

/// The uncertain inputs `vary` and the groups named by `groups` (`paper`
/// for the Figure 6 groups, or the path of a reversal CSV): with neither,
/// the paper's spreads on the Figure 6 groups.
///
/// # Errors
/// A groups file that cannot be read, named.
pub fn mc_inputs(vary: Vec<Uncertain>, groups: Option<&str>) -> Result<McInputs> {
    let paper = || crate::data::experiment::paper::figure6_reversals().rows;
    let (vary, groups, paper_default) = match (groups, vary.is_empty()) {
        (Some("paper"), _) => (vary, Some(paper()), false),
        (Some(g), _) => {
            let rows = crate::data::experiment::read_reversals(Path::new(g))?.rows;
            (vary, Some(rows), false)
        }
        (None, true) => {
            let (inputs, groups) = paper_spreads();
            (inputs, Some(groups), true)
        }
        (None, false) => (vary, None, false),
    };
    Ok(McInputs {
        vary,
        groups,
        paper_default,
    })
}

/// What the paper's default inputs are, as a note for the user.
pub const PAPER_DEFAULT_NOTE: &str = "no --vary: the Figure 6 groups with the paper's spreads (ratio sds of Figure 3, modulus 0.58 +- 0.054 GPa)";

/// The default inputs when none are given: the modulus 0.58 +- 0.054 GPa
/// (the paper's indentation, Figure 3f) over the Figure 6 groups.
pub fn paper_spreads() -> (Vec<Uncertain>, Vec<ReversalRecord>) {
    let modulus = Uncertain {
        parameter: Parameter::YoungsModulusPa,
        mean: 0.58e9,
        sd: 0.054e9,
        distribution: Distribution::Normal,
    };
    (
        vec![modulus],
        crate::data::experiment::paper::figure6_reversals().rows,
    )
}

impl MonteCarloSpec {
    /// The runs, validated: one per group (its ratio drawn first) or one
    /// of `vary` alone.
    pub fn plan(&self) -> Result<Vec<GroupRun>> {
        self.model.validate()?;
        if self.groups.as_ref().is_some_and(|g| g.is_empty()) {
            return Err(Error::InvalidInput {
                name: "groups".into(),
                message: "no groups: give at least one, or none at all to vary the reference alone"
                    .into(),
            });
        }
        if self.geometry == Geometry::Explicit {
            return Err(Error::InvalidInput {
                name: "geometry".into(),
                message: "uncertainty needs fixed-short, fixed-long or fixed-total".into(),
            });
        }
        crate::error::require_count("bins", self.bins, 1, 1000)?;
        let base = McSetup {
            reference: self.reference.clone(),
            geometry: self.geometry,
            inputs: self.vary.clone(),
            predictor: Predictor::new(self.model),
            samples: self.samples,
            seed: self.seed,
            frequencies: self.frequencies.clone(),
        };
        let runs = match &self.groups {
            None => vec![GroupRun {
                label: "all".into(),
                group: None,
                setup: base,
            }],
            Some(rows) => rows
                .iter()
                .map(|r| self.group_run(&base, rows, r))
                .collect::<Result<_>>()?,
        };
        for g in &runs {
            g.setup.validate()?;
        }
        Ok(runs)
    }

    fn group_run(
        &self,
        base: &McSetup,
        rows: &[ReversalRecord],
        r: &ReversalRecord,
    ) -> Result<GroupRun> {
        let Some(sd) = r.ratio_sd else {
            return Err(Error::InvalidInput {
                name: "groups".into(),
                message: format!("line {}: a group needs ratio_sd", r.line),
            });
        };
        if self.vary.iter().any(|u| u.parameter == Parameter::Ratio) {
            return Err(Error::InvalidInput {
                name: "vary".into(),
                message: "ratio is drawn from each group; do not --vary it with --groups".into(),
            });
        }
        let mut setup = base.clone();
        setup.inputs.insert(
            0,
            Uncertain {
                parameter: Parameter::Ratio,
                mean: r.ratio,
                sd,
                distribution: Distribution::Normal,
            },
        );
        let mut label = format!("r{}", r.ratio);
        if rows.iter().filter(|x| x.ratio == r.ratio).count() > 1 {
            label = format!("r{}_line{}", r.ratio, r.line);
        }
        Ok(GroupRun {
            label,
            group: Some(r.clone()),
            setup,
        })
    }

    /// The job (validated).
    pub fn job(&self) -> Result<McJob<'_>> {
        Ok(McJob {
            spec: self,
            runs: self.plan()?,
        })
    }

    /// The files the output folder receives.
    pub fn output_files(&self) -> Result<Vec<String>> {
        let ext = self.picture_format.ext();
        let mut files: Vec<String> = ["samples.csv", "summary.csv", "summary.json"]
            .map(String::from)
            .to_vec();
        for g in self.plan()? {
            files.push(format!("reversal_{}.{ext}", g.label));
            for f in &self.frequencies {
                files.push(format!("velocity_{}_at_{f}_hz.{ext}", g.label));
            }
        }
        Ok(files)
    }
}

/// A Monte Carlo in chunks: chunk `c` holds samples of run `c / per_run`.
pub struct McJob<'a> {
    spec: &'a MonteCarloSpec,
    runs: Vec<GroupRun>,
}

/// A finished Monte Carlo: each run with its result.
#[derive(Debug, Clone)]
pub struct McOutput {
    /// The runs and their results, in order.
    pub runs: Vec<(GroupRun, McResult)>,
}

/// Columns of a chunk line: the sample's unit of work (its key), redraws,
/// the drawn values, the reversal, the speeds.
fn chunk_columns(inputs: usize, frequencies: usize) -> Vec<String> {
    let mut c = vec!["unit".to_string(), "redraws".to_string()];
    c.extend((0..inputs).map(|i| format!("input_{i}")));
    c.push("reversal_hz".into());
    c.extend((0..frequencies).map(|j| format!("velocity_{j}_um_s")));
    c
}

impl McJob<'_> {
    fn columns(&self) -> Vec<String> {
        chunk_columns(self.runs[0].setup.inputs.len(), self.spec.frequencies.len())
    }

    /// The run and sample indices of units `range` (all in one run).
    fn locate(&self, range: &Range<usize>) -> (usize, Range<usize>) {
        let n = self.spec.samples;
        let run = range.start / n;
        (run, range.start - run * n..range.end - run * n)
    }

    /// The chunk content of `samples`, the units from `first`.
    fn rows(&self, first: usize, samples: &[Sample]) -> Result<Vec<u8>> {
        let rows: Vec<_> = samples
            .iter()
            .enumerate()
            .map(|(i, s)| McJob::row(first + i, s))
            .collect();
        crate::fs::table::table_rows("uncertainty chunk", &self.columns(), &rows)
    }

    fn row(unit: usize, s: &Sample) -> Vec<Option<f64>> {
        let mut row = vec![Some(unit as f64), Some(s.redraws as f64)];
        row.extend(s.values.iter().map(|&v| Some(v)));
        row.push(s.reversal_hz);
        row.extend(s.velocities_um_s.iter().map(|&v| Some(v)));
        row
    }
}

/// A chunk of a Monte Carlo: its samples as its file gives them back, and
/// the file's content.
pub struct McPart {
    samples: Vec<Sample>,
    bytes: Vec<u8>,
}

impl Job for McJob<'_> {
    type Part = McPart;
    type Output = McOutput;

    fn units(&self) -> usize {
        self.runs.len() * self.spec.samples
    }

    fn default_chunk_size(&self) -> usize {
        super::default_chunk("monte-carlo", self.spec.model.is_steady())
    }

    fn chunk_count(&self, chunk: usize) -> usize {
        self.runs.len() * self.spec.samples.div_ceil(chunk)
    }

    fn chunk_units(&self, c: usize, chunk: usize) -> Range<usize> {
        let per_run = self.spec.samples.div_ceil(chunk);
        let (run, k) = (c / per_run, c % per_run);
        let n = self.spec.samples;
        run * n + k * chunk..run * n + ((k + 1) * chunk).min(n)
    }

    fn compute(&self, range: Range<usize>) -> Result<McPart> {
        let (run, samples) = self.locate(&range);
        let setup = &self.runs[run].setup;
        let samples = samples
            .map(|k| setup.sample(k))
            .collect::<Result<Vec<_>>>()?;
        // What the chunk file gives back, so that every path agrees.
        let bytes = self.rows(range.start, &samples)?;
        self.decode("uncertainty chunk", range, bytes)
    }

    fn encode<'p>(&self, part: &'p McPart) -> Result<Cow<'p, [u8]>> {
        Ok(Cow::Borrowed(&part.bytes))
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<McPart> {
        let text = super::sweep::utf8(name, &bytes)?;
        let n_inputs = self.runs[0].setup.inputs.len();
        let rows = crate::fs::table::parse_table_rows(name, text, self.columns().len())?;
        if rows.len() != range.len() {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!("{} samples where {} were expected", rows.len(), range.len()),
            });
        }
        let mut samples = Vec::with_capacity(rows.len());
        for (row, unit) in rows.into_iter().zip(range) {
            if row[0] != Some(unit as f64) {
                return Err(Error::InvalidInput {
                    name: name.into(),
                    message: format!(
                        "holds sample {} where unit {unit} of this Monte Carlo belongs",
                        row[0].map_or("(none)".into(), |u| u.to_string())
                    ),
                });
            }
            samples.push(Sample {
                redraws: row[1].unwrap_or(0.0) as usize,
                values: row[2..=n_inputs + 1]
                    .iter()
                    .map(|v| v.unwrap_or(f64::NAN))
                    .collect(),
                reversal_hz: row[n_inputs + 2],
                velocities_um_s: row[n_inputs + 3..]
                    .iter()
                    .map(|v| v.unwrap_or(f64::NAN))
                    .collect(),
            });
        }
        Ok(McPart { samples, bytes })
    }

    fn assemble(&self, parts: &mut PartStream<'_, McPart>) -> Result<McOutput> {
        let mut all = Vec::with_capacity(self.units());
        for p in parts {
            all.extend(p?.samples);
        }
        let mut samples = all.into_iter();
        let mut runs = Vec::with_capacity(self.runs.len());
        for g in &self.runs {
            let own: Vec<Sample> = samples.by_ref().take(self.spec.samples).collect();
            let result = summarize_run(&g.setup, own)?;
            runs.push((g.clone(), result));
        }
        Ok(McOutput { runs })
    }
}

/// Writes a finished Monte Carlo into the folder `out` (created if
/// missing), as one set ([`monte_carlo_outputs`], committed): `samples.csv`, `summary.csv`, `summary.json` and, with the
/// `plot` feature, the histograms.
pub fn write_monte_carlo(spec: &MonteCarloSpec, output: &McOutput, out: &Path) -> Result<()> {
    monte_carlo_outputs(spec, output, out)?.commit()
}

/// The files of [`write_monte_carlo`] in the folder `out`, in memory:
/// `summary.json` (the main output), `samples.csv`, `summary.csv` and the
/// histograms (with the `plot` feature).
pub fn monte_carlo_outputs(
    spec: &MonteCarloSpec,
    output: &McOutput,
    out: &Path,
) -> Result<crate::fs::Outputs> {
    use super::monte_carlo_files;
    let mut files = crate::fs::Outputs::new();
    files.add_json(
        out.join("summary.json"),
        monte_carlo_files::summary_json(spec, output),
    );
    let samples = out.join("samples.csv");
    let (bytes, columns) = monte_carlo_files::samples_csv(spec, output, &samples)?;
    files.add_table(&samples, bytes, columns);
    let summary = out.join("summary.csv");
    files.add(
        &summary,
        monte_carlo_files::summary_csv(spec, output, &summary)?,
    );
    #[cfg(feature = "plot")]
    monte_carlo_files::histograms(spec, output, out, &mut files)?;
    Ok(files)
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3}"))
}

impl McOutput {
    /// What a finished Monte Carlo says: its table and its samples' rate,
    /// with the folder `out` it was written to and the number of
    /// histograms drawn there (none without a reversal in the band or a
    /// speed asked for).
    pub fn summary(
        &self,
        spec: &MonteCarloSpec,
        out: &Path,
        (timing, pictures): (super::Timing, usize),
    ) -> String {
        let total = (self.runs.len() * spec.samples) as u64;
        let drawn = match pictures {
            0 => " and summary.json (no histogram: no reversal in the band, no speed asked for)"
                .into(),
            1 => ", summary.json and 1 histogram".into(),
            n => format!(", summary.json and {n} histograms"),
        };
        format!(
            "{}{} samples in {:.1} s ({:.0} samples/s on {} threads); wrote {}/samples.csv, summary.csv{drawn}\n",
            self.table(&spec.frequencies),
            total,
            timing.elapsed_s,
            total as f64 / timing.elapsed_s,
            timing.threads,
            out.display()
        )
    }

    /// The runs as a readable table: the reversal and each speed. The
    /// reversal row summarizes the lowest reversals inside the drive band
    /// only, and counts the samples with one (`in band`) and without one
    /// (`none in band`), the latter split into those reversing above and
    /// below the band (the rest have no reversal at all); a last line says
    /// so, with the band.
    pub fn table(&self, frequencies: &[f64]) -> String {
        let mut out = format!(
            "{:<10} {:<18} {:>13} {:>13} {:>7} {:>7} {:>7} {:>7} {:>14} {:>14} {:>14} {:>14}\n",
            "run",
            "quantity",
            "measured",
            "model: mean",
            "sd",
            "q05",
            "q50",
            "q95",
            "in band",
            "none in band",
            "above band",
            "below band"
        );
        for (g, r) in &self.runs {
            out += &reversal_line(g, r);
            for (j, f) in frequencies.iter().enumerate() {
                let s = r.speeds[j];
                out += &format!(
                    "{:<10} {:<18} {:>13} {:>13.3} {:>7.3} {:>7.3} {:>7.3} {:>7.3}\n",
                    g.label,
                    format!("velocity_um_s@{f}Hz"),
                    "-",
                    s.mean,
                    s.sd,
                    s.q05,
                    s.q50,
                    s.q95
                );
            }
        }
        if let Some((g, r)) = self.runs.first() {
            let (lo, hi) = g.setup.predictor.search_hz;
            out += &format!(
                "reversal_hz: only the samples whose lowest reversal lies in the drive band [{}, {}] Hz; \
                 none in band = above + below + no reversal in {lo}-{hi} Hz\n",
                r.band_hz[0], r.band_hz[1]
            );
        }
        out
    }
}

/// The table's reversal row of run `g`: measured, the summary of the
/// reversals in the band and the counts, each as `count (percent)`.
fn reversal_line(g: &GroupRun, r: &McResult) -> String {
    let measured = match &g.group {
        Some(x) => x
            .reversal_hz
            .map_or("none".into(), |f| format!("{f} +- {}", fmt(x.sd_hz))),
        None => "-".into(),
    };
    let s = r.reversal_in_band;
    let n = r.samples.len();
    let share = |k: usize| format!("{k} ({})", super::monte_carlo_files::percent(k, n));
    format!(
        "{:<10} {:<18} {:>13} {:>13} {:>7} {:>7} {:>7} {:>7} {:>14} {:>14} {:>14} {:>14}\n",
        g.label,
        "reversal_hz",
        measured,
        fmt(s.map(|s| s.mean)),
        fmt(s.map(|s| s.sd)),
        fmt(s.map(|s| s.q05)),
        fmt(s.map(|s| s.q50)),
        fmt(s.map(|s| s.q95)),
        share(r.in_band),
        share(r.outside_band),
        share(r.above_band),
        share(r.below_band)
    )
}
