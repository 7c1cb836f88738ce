//! Whole studies in memory: no parts folder, no lock, nothing written.
//!
//! [`compute`] gives what a whole [`super::run`] gives (the output and
//! the manifest text its provenance records hold), bit for bit: the same
//! chunks of the same units are computed (a window of them at a time, in
//! parallel) and assembled in order, only never written and read back. It
//! is the path of a caller that does not ask for a parts folder (Python, a
//! server); a killed call loses its work, as it would lose any in-memory
//! result.

use super::refine::{RefineJob, STAGE};
use super::{Job, JobSpec, Manifest, Output, chunk_size};
use crate::error::Result;
use crate::progress::Progress;
use rayon::prelude::*;

/// How to compute a study in memory.
pub struct ComputeOptions<'a> {
    /// Units per chunk, in `[1, 1000000]`; `None` for the job's default.
    /// The output does not depend on it, its manifest text records it.
    pub chunk_size: Option<usize>,
    /// Sweeps: also refine the reversal frequencies after the points
    /// ([`super::sweep::SweepOutput::reversals`]). Default false.
    pub refine_reversals: bool,
    /// Where progress goes.
    pub progress: &'a dyn Progress,
}

impl Default for ComputeOptions<'_> {
    fn default() -> Self {
        ComputeOptions {
            chunk_size: None,
            refine_reversals: false,
            progress: &crate::progress::Silent,
        }
    }
}

/// Most points of a sweep computed in memory: its points and CSV are held
/// (about 350 bytes a point), not streamed to a file as
/// [`super::sweep::run_to_files`] does.
pub const MAX_POINTS_IN_MEMORY: usize = 5_000_000;

/// Refuses a sweep of more than [`MAX_POINTS_IN_MEMORY`] points.
fn check_in_memory(spec: &JobSpec) -> Result<()> {
    let JobSpec::Sweep(s) = spec else {
        return Ok(());
    };
    if s.points() <= MAX_POINTS_IN_MEMORY {
        return Ok(());
    }
    Err(crate::Error::invalid(
        "ratio x frequency points",
        s.points() as f64,
        format!(
            "at most {MAX_POINTS_IN_MEMORY} in memory (about 350 bytes a point): run larger grids with `twotail sweep`, which streams them to a file"
        ),
    ))
}

/// Computes the study `spec` whole, in memory: its output and the text of
/// the manifest a parts folder of the same run would hold (the provenance
/// of its files). Checks for a cancellation before each chunk.
///
/// # Errors
/// The specification's refusal ([`JobSpec::validate`]), a bad chunk size,
/// a numerical failure, or [`crate::Error::Cancelled`]; a sweep of more
/// than [`MAX_POINTS_IN_MEMORY`] points.
pub fn compute(spec: &JobSpec, o: &ComputeOptions) -> Result<(Output, String)> {
    spec.validate()?;
    check_in_memory(spec)?;
    match spec {
        JobSpec::Sweep(s) => {
            let job = s.sweep_job()?;
            let (mut out, chunk, text) = whole(&job, spec, o)?;
            if o.refine_reversals {
                let refine = RefineJob::new(s, &out.sweep)?;
                o.progress.stage(STAGE);
                let rows = assemble(&refine, refine.rows_per_chunk(chunk), o.progress)?;
                out.reversals = Some(rows);
            }
            Ok((Output::Sweep(out), text))
        }
        JobSpec::Reversal(s) => wrap(whole(&s.reversal_job()?, spec, o)?, Output::Reversal),
        JobSpec::MonteCarlo(m) => wrap(whole(&m.job()?, spec, o)?, Output::MonteCarlo),
        JobSpec::Steer(s) => wrap(whole(&s.job()?, spec, o)?, Output::Steer),
    }
}

fn wrap<T>(
    (out, _, text): (T, usize, String),
    f: impl FnOnce(T) -> Output,
) -> Result<(Output, String)> {
    Ok((f(out), text))
}

/// The output of `job`, its chunk size and its manifest text.
fn whole<J: Job>(
    job: &J,
    spec: &JobSpec,
    o: &ComputeOptions,
) -> Result<(J::Output, usize, String)> {
    let chunk = chunk_size(job, o.chunk_size)?;
    let text = Manifest::new(spec.clone(), chunk, job.chunk_count(chunk)).text();
    if let Some(note) = spec.long_run_note(1.0) {
        o.progress.note(&note);
    }
    let out = assemble(job, chunk, o.progress)?;
    Ok((out, chunk, text))
}

/// Every chunk of `job` computed, a window at a time in parallel, and
/// assembled in order, with progress.
fn assemble<J: Job>(job: &J, chunk: usize, progress: &dyn Progress) -> Result<J::Output> {
    let chunks = job.chunk_count(chunk);
    progress.start(
        (0..chunks)
            .map(|c| job.cost(job.chunk_units(c, chunk)))
            .sum(),
    );
    let mut stream = Window {
        job,
        chunk,
        chunks,
        progress,
        next: 0,
        ready: std::collections::VecDeque::new(),
    };
    let out = job.assemble(&mut stream);
    progress.finish();
    out
}

/// The parts of a job in order, computed a window (twice the threads, at
/// least 4 chunks) at a time: at most a window of parts is in memory
/// beyond what the assembly keeps.
struct Window<'s, J: Job> {
    job: &'s J,
    chunk: usize,
    chunks: usize,
    progress: &'s dyn Progress,
    next: usize,
    ready: std::collections::VecDeque<Result<J::Part>>,
}

impl<J: Job> Iterator for Window<'_, J> {
    type Item = Result<J::Part>;

    fn next(&mut self) -> Option<Result<J::Part>> {
        if self.ready.is_empty() && self.next < self.chunks {
            let width = super::window_width();
            let end = (self.next + width).min(self.chunks);
            let (job, chunk, progress) = (self.job, self.chunk, self.progress);
            let parts: Vec<Result<J::Part>> = (self.next..end)
                .into_par_iter()
                .map(|c| {
                    crate::cancel::check()?;
                    let units = job.chunk_units(c, chunk);
                    let part = job.compute(units.clone())?;
                    progress.advance(job.cost(units));
                    Ok(part)
                })
                .collect();
            self.ready.extend(parts);
            self.next = end;
        }
        self.ready.pop_front()
    }
}
