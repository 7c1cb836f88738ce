//! Runs split into chunks: shards for cluster job arrays, resumable chunk
//! files, and merging them back into one output.
//!
//! A long run (a sweep, a reversal search) numbers its work in *chunks*
//! of consecutive output rows. Each finished chunk is written, atomically,
//! as its own file in a *parts folder* next to the output, together with a
//! *manifest* that records what produced it: the program version, the
//! job (see [`super::manifest`]).
//! A run that finds the parts folder of the same run skips the chunks that
//! are already there, so a killed run resumes and loses at most the chunks
//! in flight; a parts folder of a *different* run is refused.
//!
//! A [`Shard`] `K/N` takes every chunk `c` with `c mod N = K`: a
//! deterministic, balanced share (interleaved, so cheap and dear regions of
//! a map are spread over all shards). [`merge`] joins the parts folders of
//! all shards, refusing incomplete or mismatched sets, into exactly the
//! chunks an unsharded run computes, in order; the output assembled from
//! them is byte for byte the unsharded output.

use super::chunk::Identity;
use crate::error::{Error, Result};
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A share `index / count` of a run's chunks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which share, `0..count`.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

/// Largest number of shards.
pub const MAX_SHARDS: usize = 100_000;

/// Refuses a job array whose tasks are not the shards `0..count` of one
/// run: an array of one task (a task resubmitted by its index, `sbatch
/// --array=K`, is one, and would run as the whole run) or one with a step
/// or a list (`SLURM_ARRAY_TASK_MAX - MIN + 1` not the count).
fn check_whole_array(
    bad: &dyn Fn(String) -> Error,
    count: usize,
    min: usize,
    max: Option<String>,
) -> Result<()> {
    let remedy = "give the shard as --shard K/N (as examples/slurm/sweep.sbatch does)";
    if count == 1 {
        return Err(bad(format!(
            "SLURM_ARRAY_TASK_COUNT = 1: an array of one task (such as a task resubmitted by its index, sbatch --array=K) does not say how many shards the run has; {remedy}"
        )));
    }
    let max: Option<usize> = max.and_then(|m| m.trim().parse().ok());
    match max {
        Some(max) if max.checked_sub(min).map(|d| d + 1) != Some(count) => Err(bad(format!(
            "SLURM_ARRAY_TASK_MIN = {min}, MAX = {max} and COUNT = {count}: not an array of consecutive tasks (a step or a list in --array); {remedy}"
        ))),
        _ => Ok(()),
    }
}

impl Shard {
    /// The whole run.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` (`0 <= K < N`), or `slurm`: the job-array task of the
    /// environment (`SLURM_ARRAY_TASK_ID` minus `SLURM_ARRAY_TASK_MIN`, of
    /// `SLURM_ARRAY_TASK_COUNT`), read through `env`.
    pub fn parse(flag: &str, text: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard> {
        let bad = |message: String| Error::InvalidInput {
            name: flag.into(),
            message,
        };
        if text.trim() == "slurm" {
            let var = |name: &str| -> Result<usize> {
                let v = env(name).ok_or_else(|| {
                    bad(format!(
                        "'slurm' needs the environment variable {name} (set inside an sbatch --array job)"
                    ))
                })?;
                v.trim()
                    .parse()
                    .map_err(|_| bad(format!("{name} = '{v}' is not a whole number >= 0")))
            };
            let id = var("SLURM_ARRAY_TASK_ID")?;
            let count = var("SLURM_ARRAY_TASK_COUNT")?;
            let min = match env("SLURM_ARRAY_TASK_MIN") {
                Some(_) => var("SLURM_ARRAY_TASK_MIN")?,
                None => 0,
            };
            if id < min {
                return Err(bad(format!(
                    "SLURM_ARRAY_TASK_ID = {id} is below SLURM_ARRAY_TASK_MIN = {min}"
                )));
            }
            check_whole_array(&bad, count, min, env("SLURM_ARRAY_TASK_MAX"))?;
            return Shard::new(flag, id - min, count);
        }
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad(format!("'{text}': expected K/N (0 <= K < N) or slurm")))?;
        let num = |s: &str| -> Result<usize> {
            s.trim()
                .parse()
                .map_err(|_| bad(format!("'{text}': '{s}' is not a whole number >= 0")))
        };
        Shard::new(flag, num(k)?, num(n)?)
    }

    fn new(flag: &str, index: usize, count: usize) -> Result<Shard> {
        if !(1..=MAX_SHARDS).contains(&count) || index >= count {
            return Err(Error::InvalidInput {
                name: flag.into(),
                message: format!(
                    "shard {index}/{count}: expected K/N with 0 <= K < N <= {MAX_SHARDS}"
                ),
            });
        }
        Ok(Shard { index, count })
    }

    /// True if chunk `c` is this shard's.
    pub fn owns(&self, c: usize) -> bool {
        c % self.count == self.index
    }

    /// True for the whole run.
    pub fn is_whole(&self) -> bool {
        self.count == 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The name of a manifest inside a parts folder.
pub const MANIFEST: &str = "manifest.json";

/// A parts folder: its manifest and its chunk files.
#[derive(Debug, Clone)]
pub struct Parts {
    dir: PathBuf,
    chunks: usize,
    /// The BLAKE3 digest of the manifest text: the run every chunk names.
    run: String,
    /// Why the manifest was written anew over a folder that held chunks
    /// (it was missing, or torn), if it was.
    repaired: Option<&'static str>,
}

/// What a manifest must hold for [`Parts`] and [`merge`]: the number of
/// chunks; the rest is the caller's (compared as text).
#[derive(serde::Deserialize)]
struct ManifestHead {
    chunks: usize,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_owned(),
        source,
    }
}

fn head_of(name: &str, manifest: &str) -> Result<ManifestHead> {
    serde_json::from_str(manifest).map_err(|e| Error::InvalidInput {
        name: name.into(),
        message: e.to_string(),
    })
}

impl Parts {
    /// Opens (creating if needed) the parts folder `dir` of a run with the
    /// manifest `manifest` (JSON text with at least a `chunks` field).
    /// The manifest is created race-free (a temporary linked into place
    /// only if none is there); a folder holding the manifest of another run
    /// is refused, naming the field in which they differ.
    ///
    /// A folder that holds chunks but no manifest (deleted), or a torn one
    /// (not JSON: a crash before it reached the disk, as it is not
    /// flushed), gets the manifest written anew, since it is made from the
    /// job alone and every chunk carries its own identity;
    /// [`Parts::repaired`] says why.
    pub fn open(dir: &Path, manifest: &str) -> Result<Parts> {
        let head = head_of("manifest", manifest)?;
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join(MANIFEST);
        let mut repaired = None;
        if !path.exists() {
            if holds_chunks(dir)? {
                repaired = Some("it held chunks but no manifest.json");
            }
            create_new(&path, manifest.as_bytes())?;
        }
        let mut old = crate::fs::read_input(&path)?;
        if serde_json::from_str::<serde_json::Value>(&old).is_err() {
            crate::fs::write_text(&path, manifest)?;
            old = manifest.to_string();
            repaired = Some("its manifest.json was torn (not JSON)");
        }
        if old != manifest {
            super::manifest::check_format(&dir.display().to_string(), &old)?;
            return Err(Error::InvalidInput {
                name: dir.display().to_string(),
                message: format!(
                    "this parts folder belongs to another run (remove it, or use another --parts folder): {}",
                    difference(&old, manifest)
                ),
            });
        }
        Ok(Parts {
            repaired,
            ..Parts::of(dir, head.chunks, manifest)
        })
    }

    fn of(dir: &Path, chunks: usize, manifest: &str) -> Parts {
        Parts {
            dir: dir.to_owned(),
            chunks,
            run: super::chunk::digest(manifest.as_bytes()),
            repaired: None,
        }
    }

    /// Why [`Parts::open`] wrote the manifest anew over chunks already
    /// there, if it did: for a note, as the chunks are then taken on their
    /// own identity alone.
    pub fn repaired(&self) -> Option<&'static str> {
        self.repaired
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The number of chunks of the run.
    pub fn chunks(&self) -> usize {
        self.chunks
    }

    /// The file of chunk `c`.
    pub fn path(&self, c: usize) -> PathBuf {
        self.dir.join(format!("chunk-{c:07}.part"))
    }

    /// True if chunk `c`'s file exists (files appear only complete, by
    /// rename; [`Parts::read`] checks them).
    pub fn done(&self, c: usize) -> bool {
        self.path(c).is_file()
    }

    fn identity(&self, c: usize, units: Range<usize>) -> Identity<'_> {
        Identity {
            run: &self.run,
            index: c,
            units,
        }
    }

    /// Writes chunk `c`, of the units `units`, with the content `content`:
    /// its header line and the content, atomically.
    pub fn write(&self, c: usize, units: Range<usize>, content: &[u8]) -> Result<()> {
        let path = self.path(c);
        let header = self.identity(c, units).header(content);
        crate::fs::atomic_write(&path, |w| {
            w.write_all(&header)
                .and_then(|_| w.write_all(content))
                .map_err(io(&path))
        })
    }

    /// The content of chunk `c` (of the units `units`), checked against its
    /// identity and its digest ([`super::chunk`]); a failing chunk is
    /// refused, naming its file and what is wrong.
    pub fn read(&self, c: usize, units: Range<usize>) -> Result<Vec<u8>> {
        let path = self.path(c);
        let mut bytes = crate::fs::read_capped(&path, MAX_CHUNK_BYTES)?;
        let at = self
            .identity(c, units)
            .check(&path.display().to_string(), &bytes)?;
        bytes.drain(..at);
        Ok(bytes)
    }

    /// Removes the temporaries of chunks (`.twotail-*`) left by killed
    /// runs: for a process alone on the folder (a whole run holds every
    /// chunk's lock), as shards of a shared folder write theirs at once.
    pub fn clear_temporaries(&self) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return;
        };
        for e in entries.filter_map(|e| e.ok()) {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with(".twotail-") && e.file_type().is_ok_and(|t| t.is_file()) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }

    /// The chunks not yet finished.
    pub fn missing(&self) -> Vec<usize> {
        (0..self.chunks).filter(|&c| !self.done(c)).collect()
    }

    /// Removes the run's files from the folder (after the output is
    /// assembled), and the folder if nothing else is left in it: files
    /// that are not twotail's are never touched.
    pub fn remove(self) -> Result<()> {
        remove_ours(&self.dir)
    }
}

/// True for the names twotail writes in a parts folder: the manifest,
/// chunks, locks, the command log, temporaries and the stages' subfolders.
fn is_ours(name: &str) -> bool {
    name == MANIFEST
        || name == super::COMMANDS_LOG
        || name == super::refine::STAGE
        || (name.starts_with("chunk-") && name.ends_with(".part"))
        || (name.starts_with("lock-") && name.contains("-of-"))
        || name.starts_with(".twotail-")
        || name.starts_with(".lock-")
}

/// Removes twotail's files from the parts folder `dir` (its stages'
/// subfolders likewise), then `dir` itself if it is empty.
pub(crate) fn remove_ours(dir: &Path) -> Result<()> {
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !is_ours(&name) {
            continue;
        }
        let path = entry.path();
        let is_dir = entry.file_type().map_err(io(&path))?.is_dir();
        if is_dir && name == super::refine::STAGE {
            remove_ours(&path)?;
        } else if !is_dir {
            std::fs::remove_file(&path).map_err(io(&path))?;
        }
    }
    match std::fs::remove_dir(dir) {
        Ok(()) => Ok(()),
        // Other files are left, and the folder with them.
        Err(_) if dir.is_dir() => Ok(()),
        Err(e) => Err(io(dir)(e)),
    }
}

/// Refuses a parts folder `dir` that exists, has no manifest and holds
/// files other than twotail's (chunks, locks, logs, temporaries): it is
/// not a parts folder, and its files are not twotail's to mix with. (A
/// parts folder whose manifest was deleted is taken: its chunks carry
/// their own identity.)
pub fn check_folder(dir: &Path) -> Result<()> {
    if !dir.exists() || dir.join(MANIFEST).is_file() {
        return Ok(());
    }
    let entries = std::fs::read_dir(dir).map_err(io(dir))?;
    let foreign = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|n| !is_ours(n));
    match foreign {
        None => Ok(()),
        Some(name) => Err(Error::InvalidInput {
            name: dir.display().to_string(),
            message: format!(
                "is not a parts folder of twotail (no manifest.json) and holds other files ('{name}'): give a new or empty folder as --parts"
            ),
        }),
    }
}

/// Largest chunk file read back: a chunk of [`super::MAX_CHUNK_SIZE`]
/// units of a few hundred bytes each, with room to spare.
pub const MAX_CHUNK_BYTES: u64 = 4 << 30;

/// Creates `path` with `bytes` unless it exists: a temporary beside it,
/// linked into place without replacing a file another process put there
/// first (which the caller then reads and compares). Not flushed to the
/// disk (a torn manifest is written again, see [`Parts::open`]).
fn create_new(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = crate::fs::parent_of(path);
    let mut tmp = tempfile::Builder::new()
        .prefix(".twotail-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io(path))?;
    tmp.write_all(bytes).map_err(io(path))?;
    match tmp.persist_noclobber(path) {
        Ok(_) => Ok(()),
        Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(io(path)(e.error)),
    }
}

/// The first JSON field in which two manifests differ, searched down
/// through nested objects (the job's robot, its model), as
/// `'field' (path): A vs B` (values shortened), for error messages.
fn difference(a: &str, b: &str) -> String {
    use serde_json::Value;
    let (Ok(x), Ok(y)) = (
        serde_json::from_str::<Value>(a),
        serde_json::from_str::<Value>(b),
    ) else {
        return "the manifests differ".into();
    };
    match first_difference(&x, &y, "") {
        Some((path, va, vb)) => {
            let leaf = path.rsplit('.').next().unwrap_or(&path).to_string();
            format!(
                "they differ in '{leaf}' ({path}): {} vs {}",
                short(va),
                short(vb)
            )
        }
        None => "the manifests differ in formatting".into(),
    }
}

/// The dotted path and the two values of the first difference of `x` and
/// `y`, descending into objects present in both.
fn first_difference<'v>(
    x: &'v serde_json::Value,
    y: &'v serde_json::Value,
    path: &str,
) -> Option<(
    String,
    Option<&'v serde_json::Value>,
    Option<&'v serde_json::Value>,
)> {
    let (serde_json::Value::Object(mx), serde_json::Value::Object(my)) = (x, y) else {
        return (x != y).then(|| (path.to_string(), Some(x), Some(y)));
    };
    for k in mx.keys().chain(my.keys()) {
        let here = if path.is_empty() {
            k.clone()
        } else {
            format!("{path}.{k}")
        };
        match (mx.get(k), my.get(k)) {
            (Some(a), Some(b)) if a != b => return first_difference(a, b, &here),
            (a, b) if a != b => return Some((here, a, b)),
            _ => {}
        }
    }
    None
}

/// A JSON value as text, shortened to about 120 characters.
fn short(v: Option<&serde_json::Value>) -> String {
    let t = v.map_or("(absent)".to_string(), |v| v.to_string());
    if t.len() > 120 {
        format!(
            "{}...",
            &t[..t.char_indices().nth(117).map_or(t.len(), |(i, _)| i)]
        )
    } else {
        t
    }
}

/// True if the folder `dir` holds a chunk file.
fn holds_chunks(dir: &Path) -> Result<bool> {
    let entries = std::fs::read_dir(dir).map_err(io(dir))?;
    Ok(entries
        .filter_map(|e| e.ok())
        .any(|e| e.file_name().to_string_lossy().starts_with("chunk-")))
}

/// The manifest text of the parts folder `dir`, checked to be JSON.
///
/// # Errors
/// [`Error::InvalidInput`] naming the folder if it does not exist or has
/// no manifest, and the manifest if it is not JSON (torn or truncated),
/// with what to do.
pub fn read_manifest(dir: &Path) -> Result<String> {
    let p = dir.join(MANIFEST);
    if !dir.is_dir() {
        return Err(Error::input(
            dir.display().to_string(),
            "no such folder (a parts folder is removed once its output is complete, unless --keep-parts)",
        ));
    }
    if !p.is_file() {
        return Err(Error::InvalidInput {
            name: dir.display().to_string(),
            message: format!("not a parts folder of twotail (no file {})", p.display()),
        });
    }
    let text = crate::fs::read_input(&p)?;
    match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(_) => Ok(text),
        Err(e) => Err(Error::input(
            p.display().to_string(),
            format!(
                "is torn or truncated, not JSON ({e}): running the same command on this folder again writes it anew (its chunks carry their own identity and are checked)"
            ),
        )),
    }
}

/// The parts folders of the shards of one run, joined: where each chunk
/// is, read back (checked) only when the output is assembled.
#[derive(Debug)]
pub struct Merged {
    /// The manifest text.
    pub manifest: String,
    /// The folder of each chunk, in order.
    sources: Vec<Parts>,
}

impl Merged {
    /// The number of chunks.
    pub fn chunks(&self) -> usize {
        self.sources.len()
    }

    /// The file of chunk `c`.
    pub fn path(&self, c: usize) -> PathBuf {
        self.sources[c].path(c)
    }

    /// The content of chunk `c` (of the units `units`), checked
    /// ([`Parts::read`]).
    pub fn read(&self, c: usize, units: Range<usize>) -> Result<Vec<u8>> {
        self.sources[c].read(c, units)
    }
}

/// The header line of chunk `c` in `p`: what a copy claims to be.
fn header_line(p: &Parts, c: usize) -> Result<Vec<u8>> {
    use std::io::{BufRead, Read};
    let path = p.path(c);
    let f = std::fs::File::open(&path).map_err(io(&path))?;
    let mut line = Vec::new();
    std::io::BufReader::new(f.take(2048))
        .read_until(b'\n', &mut line)
        .map_err(io(&path))?;
    Ok(line)
}

/// The first of `folders` holding chunk `c` done (`None` if none does),
/// after checking, in the folders' order, that every other copy of it has
/// the same header line (and so the same content's digest).
fn chunk_source(folders: &[Parts], c: usize) -> Result<Option<&Parts>> {
    let mut found: Option<(&Parts, Vec<u8>)> = None;
    for p in folders.iter().filter(|p| p.done(c)) {
        let line = header_line(p, c)?;
        match &found {
            Some((q, l)) if *l != line => {
                return Err(Error::InvalidInput {
                    name: p.path(c).display().to_string(),
                    message: format!("differs from the same chunk in {}", q.path(c).display()),
                });
            }
            Some(_) => {}
            None => found = Some((p, line)),
        }
    }
    Ok(found.map(|(p, _)| p))
}

/// Joins the parts folders of the shards of one run: refuses folders of
/// different runs (naming the field in which they differ), missing chunks
/// (naming them), and a chunk present in two folders as two different
/// chunks (their headers, which hold the content's digest, differ).
pub fn merge(dirs: &[PathBuf]) -> Result<Merged> {
    let first = dirs.first().ok_or_else(|| Error::InvalidInput {
        name: "merge".into(),
        message: "no parts folders given".into(),
    })?;
    let manifest = read_manifest(first)?;
    let name = first.join(MANIFEST).display().to_string();
    super::manifest::check_format(&name, &manifest)?;
    let head = head_of(&name, &manifest)?;
    let mut folders = Vec::new();
    for d in dirs {
        let m = read_manifest(d)?;
        if m != manifest {
            return Err(Error::InvalidInput {
                name: d.display().to_string(),
                message: format!(
                    "holds parts of another run than {}: {}",
                    first.display(),
                    difference(&manifest, &m)
                ),
            });
        }
        folders.push(Parts::of(d, head.chunks, &manifest));
    }
    let mut sources = Vec::with_capacity(head.chunks);
    let mut missing = Vec::new();
    for c in 0..head.chunks {
        match chunk_source(&folders, c)? {
            Some(p) => sources.push(p.clone()),
            None => missing.push(c),
        }
    }
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().take(10).map(|c| c.to_string()).collect();
        return Err(Error::InvalidInput {
            name: "merge".into(),
            message: format!(
                "incomplete: {} of {} chunks missing ({}{}); run the missing shards first",
                missing.len(),
                head.chunks,
                list.join(", "),
                if missing.len() > 10 { ", ..." } else { "" }
            ),
        });
    }
    Ok(Merged { manifest, sources })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_env(_: &str) -> Option<String> {
        None
    }

    #[test]
    fn shards_parse_and_partition_the_chunks() {
        let s = Shard::parse("--shard", "1/3", &no_env).unwrap();
        assert_eq!(s, Shard { index: 1, count: 3 });
        let owned: Vec<usize> = (0..10).filter(|&c| s.owns(c)).collect();
        assert_eq!(owned, vec![1, 4, 7]);
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
            assert!(
                Shard::parse("--shard", bad, &no_env)
                    .unwrap_err()
                    .is_input_error(),
                "{bad}"
            );
        }
        // Every chunk belongs to exactly one shard.
        for c in 0..50 {
            assert_eq!(
                (0..4)
                    .filter(|&k| Shard { index: k, count: 4 }.owns(c))
                    .count(),
                1
            );
        }
    }

    #[test]
    fn slurm_job_arrays_set_the_shard() {
        let env = |k: &str| match k {
            "SLURM_ARRAY_TASK_ID" => Some("7".to_string()),
            "SLURM_ARRAY_TASK_COUNT" => Some("4".to_string()),
            "SLURM_ARRAY_TASK_MIN" => Some("5".to_string()),
            _ => None,
        };
        assert_eq!(
            Shard::parse("--shard", "slurm", &env).unwrap(),
            Shard { index: 2, count: 4 }
        );
        let e = Shard::parse("--shard", "slurm", &no_env).unwrap_err();
        assert!(e.to_string().contains("SLURM_ARRAY_TASK_ID"), "{e}");
    }

    #[test]
    fn slurm_arrays_of_one_task_or_with_gaps_are_refused() {
        let array =
            |id: &'static str, count: &'static str, min: &'static str, max: &'static str| {
                move |k: &str| match k {
                    "SLURM_ARRAY_TASK_ID" => Some(id.to_string()),
                    "SLURM_ARRAY_TASK_COUNT" => Some(count.to_string()),
                    "SLURM_ARRAY_TASK_MIN" => Some(min.to_string()),
                    "SLURM_ARRAY_TASK_MAX" => Some(max.to_string()),
                    _ => None,
                }
            };
        // A task resubmitted by its index is an array of its own.
        let e = Shard::parse("--shard", "slurm", &array("1", "1", "1", "1")).unwrap_err();
        assert!(e.to_string().contains("--shard K/N"), "{e}");
        // --array=0-14:2 (8 tasks over 0..14) is not 8 consecutive shards.
        let e = Shard::parse("--shard", "slurm", &array("4", "8", "0", "14")).unwrap_err();
        assert!(e.to_string().contains("consecutive"), "{e}");
        let whole = Shard::parse("--shard", "slurm", &array("3", "4", "0", "3")).unwrap();
        assert_eq!(whole, Shard { index: 3, count: 4 });
    }

    #[test]
    fn parts_resume_refuse_other_runs_and_merge() {
        let d = tempfile::tempdir().unwrap();
        let m = &format!(
            r#"{{"format":"{}","chunks":3,"command":"sweep"}}"#,
            super::super::FORMAT
        );
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        let pa = Parts::open(&a, m).unwrap();
        pa.write(0, 0..1, b"x\n").unwrap();
        pa.write(2, 2..3, b"z\n").unwrap();
        assert_eq!(pa.missing(), vec![1]);
        // Reopening finds the finished chunks.
        assert_eq!(Parts::open(&a, m).unwrap().missing(), vec![1]);
        let other = &format!(
            r#"{{"format":"{}","chunks":3,"command":"reversal"}}"#,
            super::super::FORMAT
        );
        let e = Parts::open(&a, other).unwrap_err();
        assert!(e.to_string().contains("'command'"), "{e}");
        let e = merge(std::slice::from_ref(&a)).unwrap_err();
        assert!(e.to_string().contains("1 of 3 chunks missing (1)"), "{e}");
        let pb = Parts::open(&b, m).unwrap();
        pb.write(1, 1..2, b"y\n").unwrap();
        let merged = merge(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(&merged.manifest, m);
        let all: Vec<u8> = (0..3)
            .flat_map(|c| merged.read(c, c..c + 1).unwrap())
            .collect();
        assert_eq!(all, b"x\ny\nz\n");
        // A chunk twice with different bytes is refused.
        pb.write(0, 0..1, b"other\n").unwrap();
        assert!(merge(&[a, b]).is_err());
    }
}
