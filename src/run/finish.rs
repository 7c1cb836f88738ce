//! A finished whole study as a face receives it, whatever its kind and
//! whether it was computed now or merged from the parts of its shards: the
//! files to commit ([`Outputs`]) and the lines to print. A sweep, whose CSV
//! may stream to its file, has its own path ([`super::sweep::run_to_files`],
//! [`super::sweep::merge_to_files`]); [`merge_into`] joins every kind.

use super::{JobSpec, MergeOptions, Output};
use crate::error::{Error, Result};
use crate::fs::Outputs;
use crate::plot::PictureSize;
use std::path::{Path, PathBuf};

/// What a finished study gives a face: its files, not written yet, and
/// what it says.
#[derive(Debug, Clone)]
pub struct Finished {
    /// The files of the output.
    pub outputs: Outputs,
    /// The lines to print once the files are written.
    pub summary: String,
}

/// How long a study took, and on how many threads (default: untimed).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Wall time (s).
    pub elapsed_s: f64,
    /// Worker threads.
    pub threads: usize,
}

/// The files and lines of the whole output `output` of `spec` at `out`
/// (the CSV of a reversal search, the folder of a Monte Carlo or steering
/// search); `manifest` is the run's manifest text, for provenance.
///
/// # Errors
/// A sweep (see the module's doc), an output of another kind than `spec`,
/// or a failure to draw or format a file.
pub fn finished(
    spec: &JobSpec,
    output: &Output,
    manifest: &str,
    out: &Path,
    timing: Timing,
) -> Result<Finished> {
    match (spec, output) {
        (JobSpec::Reversal(_), Output::Reversal(o)) => Ok(Finished {
            outputs: super::sweep::reversal_outputs(o, manifest, out)?,
            summary: format!("wrote {}\n", super::sweep::written_with_provenance(out)),
        }),
        (JobSpec::MonteCarlo(m), Output::MonteCarlo(o)) => {
            let outputs = super::monte_carlo::monte_carlo_outputs(m, o, out)?;
            let ext = std::ffi::OsStr::new(m.picture_format.ext());
            let pictures = outputs
                .members()
                .iter()
                .filter(|f| f.path.extension() == Some(ext));
            let summary = o.summary(m, out, (timing, pictures.count()));
            Ok(Finished { outputs, summary })
        }
        (JobSpec::Steer(s), Output::Steer(o)) => Ok(Finished {
            outputs: super::steer::steering_outputs(s, o, out)?,
            summary: o.summary(s, out, timing.elapsed_s),
        }),
        _ => Err(Error::InvalidInput {
            name: "output".into(),
            message: format!(
                "a {} job's output is not finished here (a sweep streams its CSV: run_to_files, merge_to_files)",
                spec.name()
            ),
        }),
    }
}

/// How [`run_to_end`] ended.
#[derive(Debug, Clone)]
pub enum Ended {
    /// A share is done; merge the parts folders when all are.
    Share(super::ShareReport),
    /// The whole study is done: its files and lines ([`finished`]).
    Whole(Finished),
}

/// Runs `spec` as `options` say ([`super::run`]) and, when the whole study
/// is done, gives its files at `out` and its lines ([`finished`]), timed
/// from the call, on the threads of the calling pool.
///
/// # Errors
/// [`super::run`]'s and [`finished`]'s.
pub fn run_to_end(spec: &JobSpec, options: &super::RunOptions, out: &Path) -> Result<Ended> {
    let started = std::time::Instant::now();
    match super::run(spec, options)? {
        super::Outcome::Share(r) => Ok(Ended::Share(r)),
        super::Outcome::Done(output, manifest) => {
            let timing = Timing {
                elapsed_s: started.elapsed().as_secs_f64(),
                threads: rayon::current_num_threads(),
            };
            Ok(Ended::Whole(finished(
                spec, &output, &manifest, out, timing,
            )?))
        }
    }
}

/// Where [`merge_into`] writes.
#[derive(Debug, Clone)]
pub struct MergeFiles {
    /// The output: a sweep's or reversal search's CSV, a Monte Carlo's or
    /// steering search's folder.
    pub out: PathBuf,
    /// A sweep's picture, if any (it refines the reversals).
    pub picture: Option<PathBuf>,
    /// The pictures' size; the default keeps the run's own.
    pub picture_size: PictureSize,
}

impl MergeFiles {
    /// The files of merging the parts folders `dirs` into `out`, checked
    /// before any work against the folders, `inputs` and each other: a
    /// sweep's or reversal search's CSV and its provenance record (a
    /// sweep's picture `plot` beside it, [`crate::fs::picture_beside`]), or
    /// a Monte Carlo's or steering search's folder. Settings are named
    /// `out`, `plot` and `parts`.
    ///
    /// # Errors
    /// An input error naming the setting at fault; a parts folder that
    /// cannot be read.
    pub fn checked(
        dirs: &[PathBuf],
        out: PathBuf,
        plot: (Option<&Path>, bool),
        picture_size: PictureSize,
        inputs: crate::fs::files::Files,
    ) -> Result<MergeFiles> {
        picture_size.validate()?;
        let first = dirs
            .first()
            .ok_or_else(|| Error::input("parts", "no parts folder given"))?;
        let job = super::job_in_parts(first)?;
        let files = dirs.iter().fold(inputs, |f, d| f.input_folder("parts", d));
        let with_record = super::provenance::with_record;
        let mut picture = None;
        match &job {
            JobSpec::Sweep(_) => {
                picture = crate::fs::picture_beside(plot.0, plot.1, &out)?;
                with_record(files, "out", &out)
                    .output("plot", picture.as_deref())
                    .check()?;
            }
            JobSpec::Reversal(_) => with_record(files, "out", &out).check()?,
            JobSpec::MonteCarlo(m) => files.check_in_folder("out", &out, &m.output_files()?)?,
            JobSpec::Steer(s) => files.check_in_folder("out", &out, &s.output_files())?,
        }
        Ok(MergeFiles {
            out,
            picture,
            picture_size,
        })
    }
}

/// Joins the parts folders `dirs` of any kind of sharded run into its
/// output, written as one set, byte for byte that of one unsharded run
/// ([`super::merge`]): returns the lines to print.
///
/// # Errors
/// As [`super::merge`] and [`finished`]; then nothing is written.
pub fn merge_into(dirs: &[PathBuf], options: &MergeOptions, files: &MergeFiles) -> Result<String> {
    let started = std::time::Instant::now();
    let first = dirs.first().ok_or_else(|| Error::InvalidInput {
        name: "parts".into(),
        message: "no parts folder given".into(),
    })?;
    if let JobSpec::Sweep(s) = super::job_in_parts(first)? {
        let sweep_files = super::sweep::SweepFiles {
            out: &files.out,
            picture: files.picture.as_deref(),
            picture_size: files.picture_size,
        };
        let written = super::sweep::merge_to_files(dirs, options, &sweep_files)?;
        return Ok(written.report(&s, None));
    }
    let (mut spec, output, manifest) = super::merge(dirs, options)?;
    if !files.picture_size.is_default() {
        match &mut spec {
            JobSpec::MonteCarlo(m) => m.picture_size = files.picture_size,
            JobSpec::Steer(s) => s.picture_size = files.picture_size,
            _ => {}
        }
    }
    let timing = Timing {
        elapsed_s: started.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
    };
    let done = finished(&spec, &output, &manifest, &files.out, timing)?;
    done.outputs.commit()?;
    Ok(done.summary)
}
