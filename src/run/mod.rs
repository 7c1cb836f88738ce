//! Whole studies as library calls: run, shard, resume and merge.
//!
//! A study (a sweep, a reversal search, a Monte Carlo propagation, a
//! steering search) is described by its [`JobSpec`]: typed, serialisable,
//! holding everything its output depends on (the robot, the [`Model`], the
//! grid, the seeds, the output settings). Its work is numbered in *units*
//! (points, ratios, samples, candidate robots) grouped into *chunks* of
//! consecutive units; each finished chunk is written atomically into a
//! *parts folder* beside the output, with a [`Manifest`]: the serialised
//! specification, versioned.
//!
//! [`run`] computes the chunks of a [`Shard`] (all of them for
//! [`Shard::WHOLE`]) that are not in the parts folder yet, so that a killed
//! run resumes where it stopped; a whole run then assembles the output.
//! [`compute`] gives the same output in memory, without a parts folder
//! (for callers that hold their results: Python, a server).
//! [`merge`] joins the parts folders of all shards into the same output,
//! byte for byte that of one run. A parts folder of another run, or of an
//! older format, is refused with a message that says why.
//!
//! A sweep whose reversal frequencies are wanted (its picture draws them)
//! refines them in a second stage, a job of its own in a subfolder of the
//! same parts folder ([`refine`]): after the points in a whole run, at
//! [`merge`] for a sharded one.
//!
//! [`Model`]: crate::model::Model

pub mod chunk;
#[cfg(feature = "plot")]
pub mod explore;
pub mod finish;
pub mod lock;
pub mod manifest;
pub mod memory;
pub mod monte_carlo;
mod monte_carlo_files;
pub mod monte_carlo_request;
pub mod parts;
pub mod provenance;
pub mod refine;
pub mod steer;
pub mod sweep;
pub mod threads;

pub use chunk::digest;
pub use finish::{Ended, Finished, MergeFiles, Timing, finished, merge_into, run_to_end};
pub use manifest::{FORMAT, Manifest};
pub use memory::{ComputeOptions, compute};
pub use parts::{MAX_SHARDS, Parts, Shard};

use crate::error::{Error, Result, require_count};
use crate::progress::Progress;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// One study as the run layer sees it: units of work, chunk by chunk.
pub trait Job: Sync {
    /// What one chunk computes, in memory.
    type Part: Send;
    /// What the whole study gives.
    type Output;
    /// Number of units of work.
    fn units(&self) -> usize;
    /// Units per chunk when the caller does not choose: a fraction of a
    /// second of work.
    fn default_chunk_size(&self) -> usize;
    /// Progress units (points) per unit of work.
    fn unit_cost(&self) -> u64 {
        1
    }
    /// Progress units of the units `units`: by default [`Job::unit_cost`]
    /// each.
    fn cost(&self, units: Range<usize>) -> u64 {
        units.len() as u64 * self.unit_cost()
    }
    /// Number of chunks of `chunk` units: by default the units in order.
    fn chunk_count(&self, chunk: usize) -> usize {
        self.units().div_ceil(chunk)
    }
    /// The units of chunk `c`: by default `c chunk .. (c + 1) chunk`.
    fn chunk_units(&self, c: usize, chunk: usize) -> Range<usize> {
        c * chunk..((c + 1) * chunk).min(self.units())
    }
    /// Computes the units `range`.
    fn compute(&self, range: Range<usize>) -> Result<Self::Part>;
    /// The content of a chunk file.
    fn encode<'p>(&self, part: &'p Self::Part) -> Result<Cow<'p, [u8]>>;
    /// A chunk of the units `range` read back from its file (its identity
    /// and digest already checked; `name` labels errors): refused unless
    /// it holds one row per unit whose keys (ratio, frequency, sample
    /// index) are the ones of its unit.
    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<Self::Part>;
    /// The study's output from all its parts, in order, as they come: an
    /// assembly keeps only what its output needs, so that memory is bounded
    /// by the chunk where the output allows (a streamed sweep).
    fn assemble(&self, parts: &mut PartStream<'_, Self::Part>) -> Result<Self::Output>;
}

/// The parts of a whole run, in order, as [`Job::assemble`] takes them:
/// computed a few chunks at a time, in parallel, or read back and checked.
pub type PartStream<'s, P> = dyn Iterator<Item = Result<P>> + 's;

/// Which study, with everything its output depends on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "job", rename_all = "kebab-case")]
pub enum JobSpec {
    /// The mean velocity over ratio x frequency ([`sweep::SweepSpec`]).
    Sweep(sweep::SweepSpec),
    /// The reversal frequencies at each ratio of a grid.
    Reversal(sweep::SweepSpec),
    /// Monte Carlo propagation of spreads ([`monte_carlo::MonteCarloSpec`]).
    MonteCarlo(monte_carlo::MonteCarloSpec),
    /// A steering search over candidate robots ([`steer::SteerSpec`]).
    Steer(steer::SteerSpec),
}

impl JobSpec {
    /// The name of the study: `sweep`, `reversal`, `monte-carlo`, `steer`.
    pub fn name(&self) -> &'static str {
        match self {
            JobSpec::Sweep(_) => "sweep",
            JobSpec::Reversal(_) => "reversal",
            JobSpec::MonteCarlo(_) => "monte-carlo",
            JobSpec::Steer(_) => "steer",
        }
    }

    /// A note before a long time-domain sweep or reversal search: the
    /// points of the `share` of it to compute (1 for a whole run, a shard's
    /// fraction of the units) and roughly how long they take on the current
    /// pool ([`crate::model::Model::warning`]).
    pub fn long_run_note(&self, share: f64) -> Option<String> {
        match self {
            JobSpec::Sweep(s) | JobSpec::Reversal(s) => {
                let points = (s.points() as f64 * share).round() as usize;
                s.model.warning(points, rayon::current_num_threads())
            }
            _ => None,
        }
    }

    /// What its progress counts: `points` (sweeps and reversal searches),
    /// `samples` (Monte Carlo) or `robots` (steering searches).
    pub fn progress_unit(&self) -> &'static str {
        match self {
            JobSpec::Sweep(_) | JobSpec::Reversal(_) => "points",
            JobSpec::MonteCarlo(_) => "samples",
            JobSpec::Steer(_) => "robots",
        }
    }

    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<()> {
        match self {
            JobSpec::Sweep(s) => s.validate(),
            JobSpec::Reversal(s) if s.frequencies.len() < 2 => Err(Error::input(
                "frequency_hz",
                "a reversal search scans at least two frequencies, to bracket the reversals between them",
            )),
            JobSpec::Reversal(s) => s.validate(),
            JobSpec::MonteCarlo(m) => m.plan().map(|_| ()),
            JobSpec::Steer(s) => s.validate(),
        }
    }
}

/// What a whole study gives.
#[derive(Debug, Clone)]
pub enum Output {
    /// A sweep: its points and its CSV.
    Sweep(sweep::SweepOutput),
    /// A reversal search: its rows and its CSV.
    Reversal(sweep::ReversalOutput),
    /// Monte Carlo runs, one per group.
    MonteCarlo(monte_carlo::McOutput),
    /// The candidates and the best pairs of a steering search.
    Steer(steer::SteerOutput),
}

impl Output {
    /// The CSV of a sweep or a reversal search, as its file holds it.
    pub fn csv(&self) -> Option<&[u8]> {
        match self {
            Output::Sweep(o) => Some(&o.csv),
            Output::Reversal(o) => Some(&o.csv),
            _ => None,
        }
    }

    /// The columns of that CSV, from the typed rows (the values its cells
    /// hold, bit for bit; a sweep whose CSV streamed to a file has none).
    pub fn columns(&self) -> Option<crate::fs::table::Columns> {
        use crate::study::sweep::csv::{reversal_columns, sweep_columns};
        match self {
            Output::Sweep(o) => Some(sweep_columns(&o.sweep.points)),
            Output::Reversal(o) => Some(reversal_columns(&o.rows)),
            _ => None,
        }
    }
}

/// How to run a study.
pub struct RunOptions<'a> {
    /// The share of the chunks to compute. Default the whole run.
    pub shard: Shard,
    /// The parts folder.
    pub parts: PathBuf,
    /// Units per chunk, in `[1, 1000000]`; `None` for the job's default.
    pub chunk_size: Option<usize>,
    /// Keep the parts folder after a whole run has assembled its output.
    pub keep_parts: bool,
    /// Sweeps: after the points of a whole run, also refine the reversal
    /// frequencies ([`sweep::SweepOutput::reversals`], the curve of the
    /// sweep's picture), resumably, in the same parts folder. Shares never
    /// refine; other jobs ignore it. Default false.
    pub refine_reversals: bool,
    /// Where progress goes.
    pub progress: &'a dyn Progress,
    /// The command line that started the run, appended (with the shard,
    /// the time, the host and the process) to the parts folder's
    /// [`COMMANDS_LOG`], apart from the compared manifest. Default none.
    pub command: Option<String>,
}

impl<'a> RunOptions<'a> {
    /// A whole run with its parts in `parts`, default chunks, no progress.
    pub fn whole(parts: impl Into<PathBuf>) -> RunOptions<'a> {
        RunOptions {
            shard: Shard::WHOLE,
            parts: parts.into(),
            chunk_size: None,
            keep_parts: false,
            refine_reversals: false,
            progress: &crate::progress::Silent,
            command: None,
        }
    }
}

/// How to merge.
pub struct MergeOptions<'a> {
    /// Sweeps: also refine the reversal frequencies
    /// ([`sweep::SweepOutput::reversals`]), resumably, in the first parts
    /// folder given. Other jobs ignore it. Default false.
    pub refine_reversals: bool,
    /// Where the refinement's progress goes.
    pub progress: &'a dyn Progress,
    /// The command line, appended to the first folder's [`COMMANDS_LOG`].
    pub command: Option<String>,
}

impl Default for MergeOptions<'_> {
    fn default() -> Self {
        MergeOptions {
            refine_reversals: false,
            progress: &crate::progress::Silent,
            command: None,
        }
    }
}

/// The parts folder beside an output: `out` with `.parts` appended to its
/// name (`res.csv` -> `res.csv.parts`, the folder `unc` -> `unc.parts`),
/// as its provenance record is `res.csv.provenance.json`.
pub fn parts_beside(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".parts");
    out.with_file_name(name)
}

/// The parts folder that earlier versions put beside `out`, its extension
/// replaced (`res.csv` -> `res.parts`), if that differs from
/// [`parts_beside`].
pub fn old_parts_beside(out: &Path) -> Option<PathBuf> {
    let old = out.with_extension("parts");
    (old != parts_beside(out)).then_some(old)
}

/// Refuses to start afresh beside an earlier version's parts folder: if
/// `out` has no parts folder ([`parts_beside`]) but the folder under the
/// old name ([`old_parts_beside`]) holds a run's manifest, an input error
/// of `flag` says to rename it (to resume) or to delete it, rather than
/// silently computing everything again.
pub fn check_old_parts(flag: &str, out: &Path) -> Result<()> {
    let new = parts_beside(out);
    let Some(old) = old_parts_beside(out) else {
        return Ok(());
    };
    if new.exists() || !old.join(parts::MANIFEST).is_file() {
        return Ok(());
    }
    Err(Error::InvalidInput {
        name: flag.into(),
        message: format!(
            "the parts folder of '{}' is now '{}', and a parts folder of an earlier version is at '{}': rename it to '{}' to resume that run, or delete it to start afresh",
            out.display(),
            new.display(),
            old.display(),
            new.display()
        ),
    })
}

/// The parts folder of the output `out`: `given` (named `parts`), or the
/// one beside `out` ([`parts_beside`], refusing an earlier version's
/// beside it: [`check_old_parts`]). Fails unless it is a folder or can be
/// made one.
pub fn parts_dir(given: Option<&Path>, out: &Path) -> Result<PathBuf> {
    let (dir, name) = match given {
        Some(dir) => (dir.to_path_buf(), "parts"),
        None => {
            check_old_parts("parts", out)?;
            (parts_beside(out), "out")
        }
    };
    if dir.exists() && !dir.is_dir() {
        let why = format!("'{}' exists and is not a folder", dir.display());
        return Err(Error::input("parts", why));
    }
    let parent = crate::fs::parent_of(&dir);
    if !parent.is_dir() {
        let why = format!(
            "the folder '{}' of '{}' does not exist",
            parent.display(),
            dir.display()
        );
        return Err(Error::input(name, why));
    }
    Ok(dir)
}

/// The units per chunk of each kind of job ([`JobSpec::name`]) by default,
/// with the steady model and with the time-domain one: a fraction of a
/// second of work each.
pub const DEFAULT_CHUNKS: [(&str, usize, usize); 4] = [
    ("sweep", 4096, 4),
    ("reversal", 64, 1),
    ("monte-carlo", 256, 2),
    ("steer", 32, 1),
];

/// The default units per chunk of the kind of job `kind` ([`DEFAULT_CHUNKS`]):
/// the steady model's if `steady`, else the time-domain one's.
pub fn default_chunk(kind: &str, steady: bool) -> usize {
    let (_, s, t) = DEFAULT_CHUNKS
        .iter()
        .find(|(k, ..)| *k == kind)
        .copied()
        .unwrap_or(("", 1, 1));
    if steady { s } else { t }
}

/// Largest number of units per chunk.
pub const MAX_CHUNK_SIZE: usize = 1_000_000;

/// What a sharded run did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShareReport {
    /// The share.
    pub shard: Shard,
    /// Chunks computed by this call.
    pub computed: usize,
    /// Chunks of this share, done before or now.
    pub owned: usize,
    /// Chunks of the whole run.
    pub chunks: usize,
    /// The parts folder.
    pub dir: PathBuf,
}

impl ShareReport {
    /// What the share did, and the command that merges the shares into
    /// `out`, as printed lines.
    pub fn summary(&self, out: &Path) -> String {
        format!(
            "shard {}: {} chunks computed, {} already there, {} of {} in {}\nwhen all {} shards are done: twotail merge --parts {} --out {}\n",
            self.shard,
            self.computed,
            self.owned - self.computed,
            self.owned,
            self.chunks,
            self.dir.display(),
            self.shard.count,
            self.dir.display(),
            out.display()
        )
    }
}

/// How a run ended.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// A share is done; merge the parts folders when all are.
    Share(ShareReport),
    /// The whole run is done: its output, and the manifest text (what the
    /// provenance files hold).
    Done(Output, String),
}

/// Runs `spec` as `options` say: validates it, computes the missing chunks
/// of the shard in parallel (on the current rayon pool), and for a whole
/// run assembles the output (a sweep's reversals refined if asked) and
/// removes the parts folder (unless kept). A run that fails removes the
/// parts folder if it created it (a killed run leaves it, to resume).
pub fn run(spec: &JobSpec, options: &RunOptions) -> Result<Outcome> {
    spec.validate()?;
    let keep = options.keep_parts;
    in_parts_folder(options, || match spec {
        JobSpec::Sweep(s) => run_sweep(s, spec, options),
        JobSpec::Reversal(s) => finish(
            run_job(&s.reversal_job()?, spec, options)?,
            Output::Reversal,
            keep,
        ),
        JobSpec::MonteCarlo(m) => {
            finish(run_job(&m.job()?, spec, options)?, Output::MonteCarlo, keep)
        }
        JobSpec::Steer(s) => finish(run_job(&s.job()?, spec, options)?, Output::Steer, keep),
    })
}

/// Runs `work` in the parts folder of `options`, created here if missing
/// (and its parent), and removed again if this call created it and `work`
/// fails. The command line of `options`, if any, is appended to the
/// folder's `commands.log`.
pub(crate) fn in_parts_folder<T>(o: &RunOptions, work: impl FnOnce() -> Result<T>) -> Result<T> {
    let dir = &o.parts;
    let io = |source| Error::Io {
        path: dir.clone(),
        source,
    };
    parts::check_folder(dir)?;
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    let created = match std::fs::create_dir(dir) {
        Ok(()) => true,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && dir.is_dir() => false,
        Err(e) => return Err(io(e)),
    };
    if let Some(command) = &o.command {
        log_command(dir, &format!("{} {}", o.shard, command))?;
    }
    let result = work();
    if result.is_err() && created {
        let _ = parts::remove_ours(dir);
    }
    result
}

/// The log of the commands that worked in a parts folder.
pub const COMMANDS_LOG: &str = "commands.log";

/// Appends `line` (and the time, host and process) to the parts folder's
/// [`COMMANDS_LOG`]: what ran there, apart from the compared manifest.
pub(crate) fn log_command(dir: &Path, line: &str) -> Result<()> {
    use std::io::Write;
    let path = dir.join(COMMANDS_LOG);
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let entry = format!(
        "{secs} {} pid {}: {line}\n",
        lock::host(),
        std::process::id()
    );
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .and_then(|mut f| f.write_all(entry.as_bytes()))
        .map_err(|source| Error::Io { path, source })
}

/// A sweep: its points, then for a whole run its reversals if asked, in
/// the same parts folder.
fn run_sweep(s: &sweep::SweepSpec, spec: &JobSpec, o: &RunOptions) -> Result<Outcome> {
    let job = s.sweep_job()?;
    let mut r = run_job(&job, spec, o)?;
    if let (RunResult::Done(out, _, parts), true) = (&mut r, o.refine_reversals) {
        let chunk = chunk_size(&job, o.chunk_size)?;
        out.reversals = Some(refine::refine(
            s,
            &out.sweep,
            parts.dir(),
            chunk,
            o.progress,
        )?);
    }
    finish(r, Output::Sweep, o.keep_parts)
}

/// The outcome of a run: a share's report, or the whole output, its parts
/// folder removed unless `keep`.
fn finish<T>(r: RunResult<T>, wrap: impl FnOnce(T) -> Output, keep: bool) -> Result<Outcome> {
    Ok(match r {
        RunResult::Share(s) => Outcome::Share(s),
        RunResult::Done(out, manifest, parts) => {
            if !keep {
                parts.remove()?;
            }
            Outcome::Done(wrap(out), manifest)
        }
    })
}

pub(crate) enum RunResult<T> {
    Share(ShareReport),
    /// The output, the manifest text and the parts folder.
    Done(T, String, Parts),
}

/// The chunk size of a run: the caller's, or the job's default.
pub(crate) fn chunk_size<J: Job>(job: &J, chosen: Option<usize>) -> Result<usize> {
    match chosen {
        None => Ok(job.default_chunk_size().max(1)),
        Some(n) => {
            require_count("chunk_size", n, 1, MAX_CHUNK_SIZE)?;
            Ok(n)
        }
    }
}

pub(crate) fn run_job<J: Job>(
    job: &J,
    spec: &JobSpec,
    o: &RunOptions,
) -> Result<RunResult<J::Output>> {
    let chunk = chunk_size(job, o.chunk_size)?;
    let owned = (0..job.chunk_count(chunk)).filter(|&c| o.shard.owns(c));
    let units: usize = owned.map(|c| job.chunk_units(c, chunk).len()).sum();
    if let Some(note) = spec.long_run_note(units as f64 / job.units().max(1) as f64) {
        o.progress.note(&note);
    }
    let manifest = Manifest::new(spec.clone(), chunk, job.chunk_count(chunk));
    let (parts, computed, output) = run_stage(job, &o.parts, &manifest, o.shard, o.progress)?;
    Ok(match output {
        Some(output) => RunResult::Done(output, manifest.text(), parts),
        None => RunResult::Share(ShareReport {
            shard: o.shard,
            computed,
            owned: (0..parts.chunks()).filter(|&c| o.shard.owns(c)).count(),
            chunks: parts.chunks(),
            dir: parts.dir().to_owned(),
        }),
    })
}

/// One stage of a run in the parts folder `dir` of `manifest` (whose
/// chunking it follows), holding the lock of `shard` there: checks the
/// chunks of `shard` already there, computes the missing and failing ones
/// and, for the whole run, assembles the output from all chunks as they
/// come. Returns the folder, the chunks computed and the output (`None`
/// for a share).
fn run_stage<J: Job>(
    job: &J,
    dir: &Path,
    manifest: &Manifest,
    shard: Shard,
    progress: &dyn Progress,
) -> Result<(Parts, usize, Option<J::Output>)> {
    let chunk = manifest.chunk_size;
    let parts = Parts::open(dir, &manifest.text())?;
    if let Some(why) = parts.repaired() {
        progress.note(&format!(
            "{}: {why}; wrote it anew for this run, whose identity every chunk is checked against",
            dir.display()
        ));
    }
    let _lock = lock::acquire(dir, shard, progress)?;
    if shard.is_whole() {
        // Alone on the folder: temporaries are of killed runs.
        parts.clear_temporaries();
    }
    let todo = chunks_to_compute(job, &parts, shard, progress, chunk)?;
    let cost = |c: usize| job.cost(job.chunk_units(c, chunk));
    progress.start(todo.iter().map(|&c| cost(c)).sum());
    if !shard.is_whole() {
        let result = todo
            .par_iter()
            .try_for_each(|&c| compute_chunk(job, &parts, c, chunk, progress).map(drop));
        progress.finish();
        result?;
        return Ok((parts, todo.len(), None));
    }
    let mut stream = Stream::new(job, &parts, chunk, &todo, progress);
    let output = job.assemble(&mut stream);
    progress.finish();
    Ok((parts, todo.len(), Some(output?)))
}

/// Computes chunk `c` and writes its file.
fn compute_chunk<J: Job>(
    job: &J,
    parts: &Parts,
    c: usize,
    chunk: usize,
    progress: &dyn Progress,
) -> Result<J::Part> {
    crate::cancel::check()?;
    let units = job.chunk_units(c, chunk);
    let part = job.compute(units.clone())?;
    parts.write(c, units.clone(), &job.encode(&part)?)?;
    progress.advance(job.cost(units));
    Ok(part)
}

/// Chunk `c` of `parts`, read back, checked and decoded.
fn read_part<J: Job>(job: &J, parts: &Parts, c: usize, chunk: usize) -> Result<J::Part> {
    let units = job.chunk_units(c, chunk);
    let name = parts.path(c).display().to_string();
    job.decode(&name, units.clone(), parts.read(c, units)?)
}

/// The chunks of `shard` to compute: those missing, and those whose file
/// fails its check (each reported by name, removed and computed again).
/// Says how many were kept from an earlier run.
fn chunks_to_compute<J: Job>(
    job: &J,
    parts: &Parts,
    shard: Shard,
    progress: &dyn Progress,
    chunk: usize,
) -> Result<Vec<usize>> {
    let owned: Vec<usize> = (0..parts.chunks()).filter(|&c| shard.owns(c)).collect();
    if let Some(c) = owned
        .iter()
        .find(|&&c| parts.path(c).exists() && !parts.done(c))
    {
        return Err(Error::InvalidInput {
            name: parts.path(*c).display().to_string(),
            message: "is not a file, where a chunk goes: remove it".into(),
        });
    }
    let checks: Vec<Option<String>> = owned
        .par_iter()
        .map(|&c| match parts.done(c) {
            false => None,
            true => read_part(job, parts, c, chunk).err().map(|e| e.to_string()),
        })
        .collect();
    let mut todo = Vec::new();
    let mut kept = 0;
    for (&c, check) in owned.iter().zip(&checks) {
        if let Some(why) = check {
            progress.note(&format!("{why}; computing chunk {c} again"));
            let path = parts.path(c);
            std::fs::remove_file(&path).map_err(|source| Error::Io { path, source })?;
            todo.push(c);
        } else if parts.done(c) {
            kept += 1;
        } else {
            todo.push(c);
        }
    }
    if kept > 0 {
        progress.note(&format!(
            "resuming from {}: {kept} of {} chunks already done",
            parts.dir().display(),
            owned.len()
        ));
    }
    Ok(todo)
}

/// Chunks computed together in a whole run's window: twice the threads, at
/// least 4 (what bounds the parts in memory beyond the assembly's).
pub(crate) fn window_width() -> usize {
    (2 * rayon::current_num_threads()).max(4)
}

/// The parts of a whole run in order: the chunks to compute a window at a
/// time, in parallel (each written to its file), the others read back and
/// checked; so that at most a window of parts is in memory.
struct Stream<'s, J: Job> {
    job: &'s J,
    parts: &'s Parts,
    chunk: usize,
    progress: &'s dyn Progress,
    /// True for the chunks to compute.
    todo: Vec<bool>,
    /// The next chunk to give.
    next: usize,
    /// Computed chunks of the current window, by index.
    window: std::collections::BTreeMap<usize, Result<J::Part>>,
}

impl<'s, J: Job> Stream<'s, J> {
    fn new(
        job: &'s J,
        parts: &'s Parts,
        chunk: usize,
        todo: &[usize],
        progress: &'s dyn Progress,
    ) -> Stream<'s, J> {
        let mut flags = vec![false; parts.chunks()];
        for &c in todo {
            flags[c] = true;
        }
        Stream {
            job,
            parts,
            chunk,
            progress,
            todo: flags,
            next: 0,
            window: Default::default(),
        }
    }

    /// Computes, in parallel, the chunks to compute among the next
    /// `window` ones (twice the threads, at least 4).
    fn compute_window(&mut self) {
        let width = window_width();
        let end = (self.next + width).min(self.todo.len());
        let todo: Vec<usize> = (self.next..end).filter(|&c| self.todo[c]).collect();
        let (job, parts, chunk, progress) = (self.job, self.parts, self.chunk, self.progress);
        self.window = todo
            .into_par_iter()
            .map(|c| (c, compute_chunk(job, parts, c, chunk, progress)))
            .collect();
    }
}

impl<J: Job> Iterator for Stream<'_, J> {
    type Item = Result<J::Part>;

    fn next(&mut self) -> Option<Result<J::Part>> {
        let c = self.next;
        if c >= self.todo.len() {
            return None;
        }
        if self.todo[c] && !self.window.contains_key(&c) {
            self.compute_window();
        }
        self.next += 1;
        Some(match self.window.remove(&c) {
            Some(part) => part,
            None => read_part(self.job, self.parts, c, self.chunk),
        })
    }
}

/// Joins the parts folders of the shards of one run (one shared folder, or
/// one per shard) into the run's output: refuses folders of different runs
/// or formats, missing chunks (naming them), a chunk present twice as two
/// different chunks, and every chunk that fails its check (naming its
/// file). A sweep's reversals are refined if `options` asks, as in a whole
/// run but in the first folder of `dirs` (a killed merge resumes there).
/// Returns the job, the output and the manifest text.
pub fn merge(dirs: &[PathBuf], options: &MergeOptions) -> Result<(JobSpec, Output, String)> {
    let (manifest, merged) = joined_parts(dirs, options)?;
    let spec = manifest.job.clone();
    let output = match &spec {
        JobSpec::Sweep(s) => {
            let mut out = assemble_merged(&s.sweep_job()?, &manifest, &merged)?;
            if options.refine_reversals {
                let rows = refine::refine(
                    s,
                    &out.sweep,
                    &dirs[0],
                    manifest.chunk_size,
                    options.progress,
                )?;
                out.reversals = Some(rows);
            }
            Output::Sweep(out)
        }
        JobSpec::Reversal(s) => {
            Output::Reversal(assemble_merged(&s.reversal_job()?, &manifest, &merged)?)
        }
        JobSpec::MonteCarlo(m) => {
            Output::MonteCarlo(assemble_merged(&m.job()?, &manifest, &merged)?)
        }
        JobSpec::Steer(s) => Output::Steer(assemble_merged(&s.job()?, &manifest, &merged)?),
    };
    Ok((spec, output, merged.manifest))
}

/// The parts folders `dirs` joined, and their manifest, parsed and its job
/// validated.
pub(crate) fn joined_parts(
    dirs: &[PathBuf],
    o: &MergeOptions,
) -> Result<(Manifest, parts::Merged)> {
    let merged = parts::merge(dirs)?;
    let name = dirs[0].join(parts::MANIFEST).display().to_string();
    let manifest = Manifest::parse(&name, &merged.manifest)?;
    manifest.job.validate()?;
    if let Some(command) = &o.command {
        log_command(&dirs[0], command)?;
    }
    Ok((manifest, merged))
}

/// The job whose chunks the parts folder `dir` holds, from its manifest
/// (refused as [`merge`] refuses it: another format or version).
pub fn job_in_parts(dir: &Path) -> Result<JobSpec> {
    let text = parts::read_manifest(dir)?;
    let name = dir.join(parts::MANIFEST).display().to_string();
    Ok(Manifest::parse(&name, &text)?.job)
}

/// The output of `job` from the chunks of `merged`, read back and checked
/// one at a time as the assembly takes them.
pub(crate) fn assemble_merged<J: Job>(
    job: &J,
    m: &Manifest,
    merged: &parts::Merged,
) -> Result<J::Output> {
    let expected = job.chunk_count(m.chunk_size.max(1));
    if m.chunks != expected || merged.chunks() != m.chunks {
        return Err(Error::InvalidInput {
            name: "manifest".into(),
            message: format!(
                "{} chunks of {} units where the job has {expected}",
                m.chunks, m.chunk_size
            ),
        });
    }
    let mut parts = (0..m.chunks).map(|c| {
        let units = job.chunk_units(c, m.chunk_size);
        let name = merged.path(c).display().to_string();
        job.decode(&name, units.clone(), merged.read(c, units)?)
    });
    job.assemble(&mut parts)
}

/// Items as JSON lines: the bytes of a chunk file.
pub(crate) fn json_lines<T: Serialize>(items: &[T]) -> Vec<u8> {
    let mut out = Vec::new();
    for item in items {
        out.extend(serde_json::to_vec(item).expect("an item serialises"));
        out.push(b'\n');
    }
    out
}

/// The `expected` items of a chunk of JSON lines (`name` and `what` label
/// errors).
pub(crate) fn from_json_lines<T: serde::de::DeserializeOwned>(
    name: &str,
    what: &str,
    bytes: &[u8],
    expected: usize,
) -> Result<Vec<T>> {
    let items = sweep::utf8(name, bytes)?
        .lines()
        .map(|l| {
            serde_json::from_str(l).map_err(|e| Error::InvalidInput {
                name: name.into(),
                message: format!("not a {what}: {e}"),
            })
        })
        .collect::<Result<Vec<T>>>()?;
    if items.len() != expected {
        return Err(Error::InvalidInput {
            name: name.into(),
            message: format!("{} {what}s where {expected} were expected", items.len()),
        });
    }
    Ok(items)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parts_folder_appends_parts_to_the_outputs_name() {
        assert_eq!(
            parts_beside(Path::new("d/res.csv")),
            Path::new("d/res.csv.parts")
        );
        assert_eq!(parts_beside(Path::new("unc")), Path::new("unc.parts"));
        assert_eq!(
            old_parts_beside(Path::new("d/res.csv")),
            Some(PathBuf::from("d/res.parts"))
        );
        assert_eq!(old_parts_beside(Path::new("unc")), None);
    }

    #[test]
    fn an_old_parts_folder_with_a_manifest_is_refused_until_renamed() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("res.csv");
        let old = d.path().join("res.parts");
        check_old_parts("--parts", &out).unwrap();
        std::fs::create_dir(&old).unwrap();
        check_old_parts("--parts", &out).unwrap();
        std::fs::write(old.join(parts::MANIFEST), "{}").unwrap();
        let e = check_old_parts("--parts", &out).unwrap_err();
        assert!(e.is_input_error());
        assert!(e.to_string().contains("rename it to"), "{e}");
        std::fs::create_dir(parts_beside(&out)).unwrap();
        check_old_parts("--parts", &out).unwrap();
    }

    #[test]
    fn a_failing_run_removes_the_parts_folder_it_made_and_only_that() {
        let d = tempfile::tempdir().unwrap();
        let o = RunOptions::whole(d.path().join("new.parts"));
        let fail = || -> Result<()> { Err(Error::invalid("x", 1.0, "a test failure")) };
        assert!(in_parts_folder(&o, fail).is_err());
        assert!(!o.parts.exists(), "made by the failing run: removed");
        std::fs::create_dir(&o.parts).unwrap();
        std::fs::write(o.parts.join("chunk-0000000.part"), "x").unwrap();
        assert!(in_parts_folder(&o, fail).is_err());
        assert!(
            o.parts.join("chunk-0000000.part").exists(),
            "an earlier run's: kept"
        );
        let mut logged = RunOptions::whole(d.path().join("log.parts"));
        logged.command = Some("twotail sweep --out x.csv".into());
        in_parts_folder(&logged, || Ok(())).unwrap();
        let log = std::fs::read_to_string(logged.parts.join(COMMANDS_LOG)).unwrap();
        assert!(log.contains("0/1 twotail sweep --out x.csv"), "{log}");
    }
}
