//! Sweeps and reversal searches in chunks: sharded (`--shard K/N|slurm`),
//! resumable (finished chunks are files in a parts folder, skipped when the
//! same command runs again) and merged (`twotail merge`) into exactly the
//! bytes of one uninterrupted run. See the library's `shard` module.

use super::{Setup, check_output, progress_bar};
use clap::Args;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;
use twotail::shard::{Parts, Shard, digest, merge};
use twotail::sweep::{self, Grid, NonlinearParams, ReversalRow, SweepParams};
use twotail::swim::SteadyParams;
use twotail::{BeamModel, Robot};

/// Sharding and resuming, shared by `sweep` and `reversal`.
#[derive(Args, Clone)]
pub struct ShardArgs {
    /// Compute a share of the run: K/N (0 <= K < N) takes every N-th chunk from K on and only
    /// writes its chunks into the parts folder; `slurm` takes K and N from the job array
    /// (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT). Join the shards with `twotail merge`.
    #[arg(long, value_name = "K/N|slurm")]
    pub shard: Option<String>,
    /// Folder of the finished chunks and the run's manifest [default: the output path with
    /// .parts]. Running the same command again skips the chunks already there (resume).
    #[arg(long, value_name = "DIR")]
    pub parts: Option<PathBuf>,
    /// Keep the parts folder after the output is assembled.
    #[arg(long)]
    pub keep_parts: bool,
    /// Points (sweep) or ratios (reversal) per chunk, in [1, 1000000]: what a killed run can
    /// lose [default: 16384 points or 64 ratios with the steady model, 4 points or 1 ratio
    /// with the time-domain one].
    #[arg(long, value_name = "N")]
    pub chunk_size: Option<usize>,
}

/// What produced a run: everything its output depends on, so that shards
/// and resumed runs of different settings are never mixed.
#[derive(Serialize, Deserialize, PartialEq, Debug)]
#[serde(deny_unknown_fields)]
pub struct RunManifest {
    /// `twotail-parts/1`.
    pub format: String,
    /// The program version.
    pub version: String,
    /// `sweep` or `reversal`.
    pub command: String,
    /// `steady` or `nonlinear`.
    pub model: String,
    /// Beam theory of the steady model.
    pub beam: String,
    /// Segments per tail of the time-domain model.
    pub segments: Option<usize>,
    /// FNV-1a digest of the robot's canonical JSON.
    pub robot_digest: String,
    /// The robot.
    pub robot: Robot,
    /// The ratios of the grid.
    pub ratios: Vec<f64>,
    /// The frequencies (Hz) of the grid.
    pub frequencies: Vec<f64>,
    /// Points (sweep) or ratios (reversal) per chunk.
    pub chunk_size: usize,
    /// Number of chunks.
    pub chunks: usize,
}

impl RunManifest {
    fn new(command: &str, s: &Setup, chunk_size: usize, units: usize) -> RunManifest {
        RunManifest {
            format: "twotail-parts/1".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            command: command.into(),
            model: if s.nonlinear.is_some() {
                "nonlinear"
            } else {
                "steady"
            }
            .into(),
            beam: match &s.nonlinear {
                None => s.params.steady.beam.name().into(),
                Some(_) => BeamModel::EulerBernoulli.name().into(),
            },
            segments: s.nonlinear.as_ref().map(|n| n.transient.segments),
            robot_digest: digest(s.robot.to_json().as_bytes()),
            robot: s.robot.clone(),
            ratios: s.ratios.values().to_vec(),
            frequencies: s.freqs.values().to_vec(),
            chunk_size,
            chunks: units.div_ceil(chunk_size),
        }
    }

    fn text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serialises") + "\n"
    }

    /// The settings of the run, rebuilt (for `merge`).
    fn setup(&self) -> anyhow::Result<Setup> {
        let beam = match self.beam.as_str() {
            "timoshenko-rayleigh" => BeamModel::TimoshenkoRayleigh,
            "euler-bernoulli" => BeamModel::EulerBernoulli,
            other => anyhow::bail!("manifest: unknown beam '{other}'"),
        };
        self.robot.validate()?;
        Ok(Setup {
            nonlinear: match (self.model.as_str(), self.segments) {
                ("steady", _) => None,
                ("nonlinear", Some(segments)) => Some(NonlinearParams {
                    transient: twotail::swim::transient::TransientParams { segments },
                    ..NonlinearParams::default()
                }),
                (m, _) => anyhow::bail!("manifest: unknown model '{m}'"),
            },
            robot: self.robot.clone(),
            ratios: Grid::list("manifest ratios", self.ratios.clone())?,
            freqs: Grid::list("manifest frequencies", self.frequencies.clone())?,
            params: SweepParams {
                steady: SteadyParams {
                    beam,
                    ..SteadyParams::default()
                },
                ..SweepParams::default()
            },
            pool: rayon::ThreadPoolBuilder::new().build()?,
        })
    }
}

/// Points per chunk of a sweep: a fraction of a second of either model.
fn sweep_chunk(s: &Setup, a: &ShardArgs) -> anyhow::Result<usize> {
    chunk_size(a, if s.nonlinear.is_some() { 4 } else { 16_384 })
}

/// Ratios per chunk of a reversal search.
fn reversal_chunk(s: &Setup, a: &ShardArgs) -> anyhow::Result<usize> {
    chunk_size(a, if s.nonlinear.is_some() { 1 } else { 64 })
}

pub(super) fn chunk_size(a: &ShardArgs, default: usize) -> anyhow::Result<usize> {
    match a.chunk_size {
        None => Ok(default),
        Some(n) if (1..=1_000_000).contains(&n) => Ok(n),
        Some(n) => {
            Err(
                twotail::Error::invalid("--chunk-size", n as f64, "a whole number in [1, 1000000]")
                    .into(),
            )
        }
    }
}

pub(super) fn shard_of(a: &ShardArgs) -> anyhow::Result<Shard> {
    match &a.shard {
        None => Ok(Shard::WHOLE),
        Some(t) => Ok(Shard::parse("--shard", t, &|k| std::env::var(k).ok())?),
    }
}

pub(super) fn parts_dir(a: &ShardArgs, out: &Path) -> anyhow::Result<PathBuf> {
    let dir = a
        .parts
        .clone()
        .unwrap_or_else(|| out.with_extension("parts"));
    if dir.exists() && !dir.is_dir() {
        return Err(twotail::Error::InvalidInput {
            name: "--parts".into(),
            message: format!("'{}' exists and is not a folder", dir.display()),
        }
        .into());
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(twotail::Error::InvalidInput {
            name: "--parts".into(),
            message: format!(
                "the folder '{}' of '{}' does not exist",
                parent.display(),
                dir.display()
            ),
        }
        .into());
    }
    Ok(dir)
}

/// Computes this shard's missing chunks of `parts`, `work(c)` giving the
/// bytes of chunk `c` and `size(c)` its number of points (for progress).
pub(super) fn compute(
    pool: &rayon::ThreadPool,
    parts: &Parts,
    shard: Shard,
    size: &(dyn Fn(usize) -> usize + Sync),
    work: &(dyn Fn(usize) -> twotail::Result<Vec<u8>> + Sync),
) -> anyhow::Result<(usize, usize)> {
    let owned: Vec<usize> = (0..parts.chunks()).filter(|&c| shard.owns(c)).collect();
    let todo: Vec<usize> = owned.iter().copied().filter(|&c| !parts.done(c)).collect();
    if todo.len() < owned.len() {
        eprintln!(
            "twotail: resuming from {}: {} of {} chunks already done",
            parts.dir().display(),
            owned.len() - todo.len(),
            owned.len()
        );
    }
    let bar = progress_bar(todo.iter().map(|&c| size(c) as u64).sum());
    pool.install(|| {
        todo.par_iter().try_for_each(|&c| -> twotail::Result<()> {
            let bytes = work(c)?;
            parts.write(c, &bytes)?;
            bar.inc(size(c) as u64);
            Ok(())
        })
    })?;
    bar.finish_and_clear();
    Ok((todo.len(), owned.len()))
}

pub(super) fn shard_done(shard: Shard, parts: &Parts, computed: usize, owned: usize, out: &Path) {
    println!(
        "shard {shard}: {computed} chunks computed, {} already there, {} of {} in {}",
        owned - computed,
        owned,
        parts.chunks(),
        parts.dir().display()
    );
    println!(
        "when all {} shards are done: twotail merge --parts {} --out {}",
        shard.count,
        parts.dir().display(),
        out.display()
    );
}

/// `sweep` in chunks. The CSV is the header and the chunks in order.
pub fn sweep_in_chunks(
    s: &Setup,
    a: &ShardArgs,
    out: &Path,
    plot: Option<&Path>,
) -> anyhow::Result<()> {
    let shard = shard_of(a)?;
    let dir = parts_dir(a, out)?;
    let total = s.ratios.len() * s.freqs.len();
    let chunk = sweep_chunk(s, a)?;
    let manifest = RunManifest::new("sweep", s, chunk, total);
    let parts = Parts::open(&dir, &manifest.text())?;
    let start = Instant::now();
    let range = |c: usize| c * chunk..((c + 1) * chunk).min(total);
    // Chunks computed here are kept (points and bytes), so that a whole run
    // need not read and parse back what it has just written.
    let fresh: std::sync::Mutex<Fresh> = Default::default();
    let (computed, owned) = compute(&s.pool, &parts, shard, &|c| range(c).len(), &|c| {
        let points = match &s.nonlinear {
            None => sweep::sweep_points(&s.robot, &s.ratios, &s.freqs, &s.params, range(c))?,
            Some(np) => sweep::nonlinear_points(&s.robot, &s.ratios, &s.freqs, np, range(c))?,
        };
        let bytes = twotail::io::sweep_rows(&points, range(c).start)?;
        if shard.is_whole() {
            fresh
                .lock()
                .expect("no panics while holding it")
                .insert(c, (points, bytes.clone()));
        }
        Ok(bytes)
    })?;
    if !shard.is_whole() {
        shard_done(shard, &parts, computed, owned, out);
        return Ok(());
    }
    let mut fresh = fresh.into_inner().expect("no panics while holding it");
    let mut chunks = Vec::with_capacity(parts.chunks());
    let mut points = Vec::with_capacity(total);
    for c in 0..parts.chunks() {
        match fresh.remove(&c) {
            Some((p, b)) => {
                points.extend(p.iter().map(as_read_back));
                chunks.push(b);
            }
            None => {
                let b = parts.read(c)?;
                let text = std::str::from_utf8(&b)?;
                let back = twotail::io::read_sweep_rows(
                    &format!("{} chunk {c}", parts.dir().display()),
                    text,
                    range(c).len(),
                )?;
                points.extend(back);
                chunks.push(b);
            }
        }
    }
    finish_sweep(
        parts_manifest(&parts)?.as_str(),
        s,
        &chunks,
        Some(points),
        out,
        plot,
        Some(start),
    )?;
    if !a.keep_parts {
        parts.remove()?;
    }
    Ok(())
}

/// Writes the sweep CSV from its chunks, draws the picture, prints the summary.
/// Chunks computed in this process: their points and their bytes.
type Fresh = std::collections::HashMap<usize, (Vec<sweep::SweepPoint>, Vec<u8>)>;

/// A point as reading its CSV row back gives it: the um/s and um columns
/// are printed exactly (shortest round trip) and divided back, so the
/// values are those of [`twotail::io::read_sweep`] bit for bit.
fn as_read_back(p: &sweep::SweepPoint) -> sweep::SweepPoint {
    sweep::SweepPoint {
        velocity: (p.velocity * 1e6) / 1e6,
        head_lateral_amplitude: (p.head_lateral_amplitude * 1e6) / 1e6,
        velocity_scale: (p.velocity_scale * 1e6) / 1e6,
        ..*p
    }
}

/// The file next to an output that records what produced it: the run's
/// manifest (`figure2a.csv` -> `figure2a.csv.provenance.json`).
pub(super) fn provenance_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".provenance.json");
    out.with_file_name(name)
}

/// Writes [`provenance_path`] of `out`.
fn write_provenance(out: &Path, manifest: &str) -> anyhow::Result<()> {
    let path = provenance_path(out);
    twotail::io::atomic_write(&path, |w| {
        w.write_all(manifest.as_bytes())
            .map_err(|source| twotail::Error::Io {
                path: path.clone(),
                source,
            })
    })?;
    Ok(())
}

fn finish_sweep(
    manifest: &str,
    s: &Setup,
    chunks: &[Vec<u8>],
    known: Option<Vec<sweep::SweepPoint>>,
    out: &Path,
    plot: Option<&Path>,
    start: Option<Instant>,
) -> anyhow::Result<()> {
    let mut bytes = twotail::io::sweep_header().into_bytes();
    for c in chunks {
        bytes.extend_from_slice(c);
    }
    let elapsed = start.map(|t| t.elapsed().as_secs_f64());
    let result = match known {
        Some(points) => sweep::Sweep {
            ratios: s.ratios.values().to_vec(),
            frequencies: s.freqs.values().to_vec(),
            points,
        },
        None => twotail::io::read_sweep(
            "sweep chunks",
            std::str::from_utf8(&bytes)?,
            s.ratios.values(),
            s.freqs.values(),
        )?,
    };
    // Refined reversals are drawn on the picture; without one, the ratios
    // with a sign change on the grid are counted (the time-domain
    // refinement costs many more runs than a small grid).
    let rows: Option<Vec<ReversalRow>> = match plot {
        Some(_) => Some(s.pool.install(|| match &s.nonlinear {
            None => sweep::reversals_from_sweep(&s.robot, &result, &s.params),
            Some(np) => sweep::reversals_from_sweep_nonlinear(&s.robot, &result, np),
        })?),
        None => None,
    };
    let with_root = match &rows {
        Some(rows) => rows.iter().filter(|r| !r.roots.is_empty()).count(),
        None => {
            // Sign changes above the sweep's zero tolerance (identical
            // tails give noise of either sign).
            let zero = s.params.zero_tolerance;
            (0..result.ratios.len())
                .filter(|&r| {
                    let signed: Vec<f64> = result
                        .row(r)
                        .iter()
                        .filter(|p| p.velocity.abs() > zero * p.velocity_scale)
                        .map(|p| p.velocity)
                        .collect();
                    signed.windows(2).any(|w| w[0] * w[1] < 0.0)
                })
                .count()
        }
    };
    twotail::io::atomic_write(out, |w| {
        w.write_all(&bytes).map_err(|source| twotail::Error::Io {
            path: out.to_owned(),
            source,
        })
    })?;
    write_provenance(out, manifest)?;
    if let (Some(p), Some(rows)) = (plot, &rows) {
        let title = if s.nonlinear.is_some() {
            "mean velocity, time-domain model (+: long tail pushes)"
        } else {
            "mean velocity, steady model (+: long tail pushes)"
        };
        twotail::plot::velocity_map_titled(p, &result, rows, title)?;
    }
    let total = s.ratios.len() * s.freqs.len();
    match elapsed {
        Some(e) => println!(
            "{} points ({} ratios x {} frequencies) in {:.3} s, {:.0} points/s on {} threads",
            total,
            s.ratios.len(),
            s.freqs.len(),
            e,
            total as f64 / e,
            s.pool.current_num_threads()
        ),
        None => println!(
            "{} points ({} ratios x {} frequencies) merged",
            total,
            s.ratios.len(),
            s.freqs.len()
        ),
    }
    println!(
        "{} of {} ratios reverse in {}..{} Hz",
        with_root,
        result.ratios.len(),
        s.freqs.values()[0],
        s.freqs.values()[s.freqs.len() - 1]
    );
    match plot {
        Some(p) => println!(
            "wrote {} and {} (what produced them: {})",
            out.display(),
            p.display(),
            provenance_path(out).display()
        ),
        None => println!(
            "wrote {} (what produced it: {})",
            out.display(),
            provenance_path(out).display()
        ),
    }
    Ok(())
}

/// `reversal --out FILE` in chunks of ratios.
pub fn reversal_in_chunks(s: &Setup, a: &ShardArgs, out: &Path) -> anyhow::Result<()> {
    let shard = shard_of(a)?;
    let dir = parts_dir(a, out)?;
    let nr = s.ratios.len();
    let chunk = reversal_chunk(s, a)?;
    let manifest = RunManifest::new("reversal", s, chunk, nr);
    let parts = Parts::open(&dir, &manifest.text())?;
    let range = |c: usize| c * chunk..((c + 1) * chunk).min(nr);
    let nf = s.freqs.len();
    let (computed, owned) = compute(&s.pool, &parts, shard, &|c| range(c).len() * nf, &|c| {
        let ratios = Grid::list("--ratio", s.ratios.values()[range(c)].to_vec())?;
        let rows: Vec<ReversalRow> = match &s.nonlinear {
            None => sweep::reversals(&s.robot, &ratios, &s.freqs, &s.params, &|_| {})?,
            Some(np) => {
                let result = sweep::sweep_nonlinear(&s.robot, &ratios, &s.freqs, np, &|_| {})?;
                sweep::reversals_from_sweep_nonlinear(&s.robot, &result, np)?
            }
        };
        twotail::io::reversal_rows(&rows)
    })?;
    if !shard.is_whole() {
        shard_done(shard, &parts, computed, owned, out);
        return Ok(());
    }
    let chunks = (0..parts.chunks())
        .map(|c| parts.read(c))
        .collect::<twotail::Result<Vec<_>>>()?;
    finish_reversal(parts_manifest(&parts)?.as_str(), &chunks, out)?;
    if !a.keep_parts {
        parts.remove()?;
    }
    Ok(())
}

/// The manifest text of an open parts folder.
fn parts_manifest(parts: &Parts) -> anyhow::Result<String> {
    let p = parts.dir().join(twotail::shard::MANIFEST);
    std::fs::read_to_string(&p).map_err(|source| twotail::Error::Io { path: p, source }.into())
}

fn finish_reversal(manifest: &str, chunks: &[Vec<u8>], out: &Path) -> anyhow::Result<()> {
    let mut bytes = twotail::io::REVERSAL_HEADER.as_bytes().to_vec();
    for c in chunks {
        bytes.extend_from_slice(c);
    }
    twotail::io::atomic_write(out, |w| {
        w.write_all(&bytes).map_err(|source| twotail::Error::Io {
            path: out.to_owned(),
            source,
        })
    })?;
    write_provenance(out, manifest)?;
    println!(
        "wrote {} (what produced it: {})",
        out.display(),
        provenance_path(out).display()
    );
    Ok(())
}

#[derive(Args)]
pub struct MergeArgs {
    /// The parts folders of the shards (one shared folder, or one per shard).
    #[arg(long, value_name = "DIR", required = true, num_args = 1..)]
    pub parts: Vec<PathBuf>,
    /// The output: the sweep or reversal CSV, or the uncertainty folder, byte for byte that of
    /// one unsharded run.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Picture of a merged sweep, SVG or PNG by extension [default: the output path with .svg].
    #[arg(long, value_name = "FILE", conflicts_with = "no_plot")]
    pub plot: Option<PathBuf>,
    /// Do not draw the picture.
    #[arg(long)]
    pub no_plot: bool,
}

pub fn run_merge(args: MergeArgs) -> anyhow::Result<()> {
    let (text, chunks) = merge(&args.parts)?;
    let command = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("command").and_then(|c| c.as_str()).map(String::from));
    match command.as_deref() {
        Some("uncertainty") => {
            return super::uncertainty::merge_uncertainty(&text, chunks, &args.out);
        }
        Some("design-steer") => return super::design::merge_steer(&text, chunks, &args.out),
        _ => {}
    }
    check_output("--out", &args.out)?;
    let manifest: RunManifest =
        serde_json::from_str(&text).map_err(|e| twotail::Error::InvalidInput {
            name: args.parts[0].join("manifest.json").display().to_string(),
            message: format!("not a manifest of this version of twotail: {e}"),
        })?;
    if manifest.version != env!("CARGO_PKG_VERSION") {
        return Err(twotail::Error::InvalidInput {
            name: "--parts".into(),
            message: format!(
                "the parts were made by twotail {}, this is {}: merge with the same version",
                manifest.version,
                env!("CARGO_PKG_VERSION")
            ),
        }
        .into());
    }
    let s = manifest.setup()?;
    match manifest.command.as_str() {
        "sweep" => {
            let plot = match (&args.plot, args.no_plot) {
                (_, true) => None,
                (Some(p), false) => Some(p.clone()),
                (None, false) => Some(args.out.with_extension("svg")),
            };
            if let Some(p) = &plot {
                super::check_picture("--plot", p)?;
            }
            finish_sweep(&text, &s, &chunks, None, &args.out, plot.as_deref(), None)
        }
        "reversal" => finish_reversal(&text, &chunks, &args.out),
        other => anyhow::bail!("manifest: unknown command '{other}'"),
    }
}

/// A manifest of `what` (`uncertainty`, `steering`) read back for a merge,
/// refused unless this version of the program made it.
pub(super) fn read_manifest<T: serde::de::DeserializeOwned>(
    text: &str,
    what: &str,
    version: impl Fn(&T) -> String,
) -> anyhow::Result<T> {
    let m: T = serde_json::from_str(text).map_err(|e| twotail::Error::InvalidInput {
        name: "--parts".into(),
        message: format!("not a {what} manifest of this version of twotail: {e}"),
    })?;
    if version(&m) != env!("CARGO_PKG_VERSION") {
        anyhow::bail!(
            "the parts were made by twotail {}, this is {}: merge with the same version",
            version(&m),
            env!("CARGO_PKG_VERSION")
        );
    }
    Ok(m)
}

/// The flags a merged command is rebuilt with, from its manifest.
pub(super) fn rebuilt_flags(
    config: Option<String>,
    model: &str,
    segments: usize,
    picture_format: &str,
    chunk_size: usize,
) -> (
    super::calibrate::ModelFlags,
    super::calibrate::PictureFormat,
    ShardArgs,
) {
    (
        super::calibrate::ModelFlags {
            config: config.map(PathBuf::from),
            model: if model == "nonlinear" {
                super::ModelArg::Nonlinear
            } else {
                super::ModelArg::Steady
            },
            segments,
            threads: None,
        },
        if picture_format == "png" {
            super::calibrate::PictureFormat::Png
        } else {
            super::calibrate::PictureFormat::Svg
        },
        ShardArgs {
            shard: None,
            parts: None,
            keep_parts: false,
            chunk_size: Some(chunk_size),
        },
    )
}
