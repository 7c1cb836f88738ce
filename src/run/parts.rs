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

use crate::error::{Error, Result};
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

/// FNV-1a, 64 bits, of `bytes`, as 16 hex digits: the digest of a
/// configuration in a manifest (to tell runs apart, not for security).
pub fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The name of a manifest inside a parts folder.
pub const MANIFEST: &str = "manifest.json";

/// A parts folder: its manifest and its chunk files.
#[derive(Debug, Clone)]
pub struct Parts {
    dir: PathBuf,
    chunks: usize,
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

impl Parts {
    /// Opens (creating if needed) the parts folder `dir` of a run with the
    /// manifest `manifest` (JSON text with at least a `chunks` field).
    /// A folder holding the manifest of another run is refused, naming
    /// both.
    pub fn open(dir: &Path, manifest: &str) -> Result<Parts> {
        let head: ManifestHead =
            serde_json::from_str(manifest).map_err(|e| Error::InvalidInput {
                name: "manifest".into(),
                message: e.to_string(),
            })?;
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join(MANIFEST);
        match std::fs::read_to_string(&path) {
            Ok(old) if old == manifest => {}
            Ok(old) => {
                super::manifest::check_format(&dir.display().to_string(), &old)?;
                return Err(Error::InvalidInput {
                    name: dir.display().to_string(),
                    message: format!(
                        "this parts folder belongs to another run (remove it, or use another --parts folder): {}",
                        difference(&old, manifest)
                    ),
                });
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                crate::io::atomic_write(&path, |w| {
                    w.write_all(manifest.as_bytes()).map_err(io(&path))
                })?;
            }
            Err(e) => return Err(io(&path)(e)),
        }
        Ok(Parts {
            dir: dir.to_owned(),
            chunks: head.chunks,
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The number of chunks of the run.
    pub fn chunks(&self) -> usize {
        self.chunks
    }

    fn path(&self, c: usize) -> PathBuf {
        self.dir.join(format!("chunk-{c:07}.part"))
    }

    /// True if chunk `c` is finished (its file exists: files appear only
    /// complete, by rename).
    pub fn done(&self, c: usize) -> bool {
        self.path(c).is_file()
    }

    /// Writes chunk `c`, atomically.
    pub fn write(&self, c: usize, bytes: &[u8]) -> Result<()> {
        let path = self.path(c);
        crate::io::atomic_write(&path, |w| w.write_all(bytes).map_err(io(&path)))
    }

    /// Reads chunk `c`.
    pub fn read(&self, c: usize) -> Result<Vec<u8>> {
        let path = self.path(c);
        std::fs::read(&path).map_err(io(&path))
    }

    /// The chunks not yet finished.
    pub fn missing(&self) -> Vec<usize> {
        (0..self.chunks).filter(|&c| !self.done(c)).collect()
    }

    /// Removes the folder (after the output is assembled).
    pub fn remove(self) -> Result<()> {
        std::fs::remove_dir_all(&self.dir).map_err(io(&self.dir))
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

/// The manifest text of the parts folder `dir`.
pub fn read_manifest(dir: &Path) -> Result<String> {
    let p = dir.join(MANIFEST);
    std::fs::read_to_string(&p).map_err(|e| Error::InvalidInput {
        name: dir.display().to_string(),
        message: format!("not a parts folder of twotail ({}: {e})", p.display()),
    })
}

/// The parts folders of the shards of one run, joined: the manifest and
/// every chunk in order. Refuses folders of different runs (naming the
/// field in which they differ), missing chunks (naming them), and a chunk
/// present in two folders with different bytes.
pub fn merge(dirs: &[PathBuf]) -> Result<(String, Vec<Vec<u8>>)> {
    let first = dirs.first().ok_or_else(|| Error::InvalidInput {
        name: "merge".into(),
        message: "no parts folders given".into(),
    })?;
    let manifest = read_manifest(first)?;
    super::manifest::check_format(&first.join(MANIFEST).display().to_string(), &manifest)?;
    let head: ManifestHead = serde_json::from_str(&manifest).map_err(|e| Error::InvalidInput {
        name: first.join(MANIFEST).display().to_string(),
        message: e.to_string(),
    })?;
    let mut parts = Vec::new();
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
        parts.push(Parts {
            dir: d.clone(),
            chunks: head.chunks,
        });
    }
    let mut out = Vec::with_capacity(head.chunks);
    let mut missing = Vec::new();
    for c in 0..head.chunks {
        let mut found: Option<Vec<u8>> = None;
        for p in &parts {
            if p.done(c) {
                let bytes = p.read(c)?;
                match &found {
                    Some(b) if *b != bytes => {
                        return Err(Error::InvalidInput {
                            name: p.dir.display().to_string(),
                            message: format!(
                                "chunk {c} differs from the same chunk in another folder"
                            ),
                        });
                    }
                    Some(_) => {}
                    None => found = Some(bytes),
                }
            }
        }
        match found {
            Some(b) => out.push(b),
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
    Ok((manifest, out))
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
    fn parts_resume_refuse_other_runs_and_merge() {
        let d = tempfile::tempdir().unwrap();
        let m = &format!(
            r#"{{"format":"{}","chunks":3,"command":"sweep"}}"#,
            super::super::FORMAT
        );
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        let pa = Parts::open(&a, m).unwrap();
        pa.write(0, b"x\n").unwrap();
        pa.write(2, b"z\n").unwrap();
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
        pb.write(1, b"y\n").unwrap();
        let (manifest, chunks) = merge(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(&manifest, m);
        assert_eq!(chunks.concat(), b"x\ny\nz\n");
        // A chunk twice with different bytes is refused.
        pb.write(0, b"other\n").unwrap();
        assert!(merge(&[a, b]).is_err());
        assert_eq!(digest(b"abc"), "e71fa2190541574b");
    }
}
