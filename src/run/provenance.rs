//! What produced an output: the run's manifest and the build, written
//! beside it.

use super::Manifest;
use crate::error::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The git commit the program was built from (`git rev-parse HEAD` at
/// build time, with `-dirty` if tracked files differed from it), or
/// `unknown` where the build had no git checkout.
pub const COMMIT: &str = env!("TWOTAIL_GIT_COMMIT");

/// The file beside an output that records what produced it
/// (`figure2a.csv` -> `figure2a.csv.provenance.json`).
pub fn provenance_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".provenance.json");
    out.with_file_name(name)
}

/// `files` with the output `out` and its provenance record, named `name`.
pub fn with_record(
    files: crate::fs::files::Files,
    name: &str,
    out: &Path,
) -> crate::fs::files::Files {
    files
        .output(name, Some(out))
        .record(name, &provenance_path(out))
}

/// A provenance record: the build's commit beside the manifest's fields.
#[derive(Serialize)]
struct Provenance<'m> {
    commit: &'static str,
    #[serde(flatten)]
    manifest: &'m Manifest,
}

/// The provenance record of the run whose manifest text is `manifest`:
/// the build's [`COMMIT`] and the manifest (format, version, job digest,
/// chunking and the canonical job specification), as pretty JSON. The
/// command lines that worked on the run are not in it (they differ between
/// shards, threads and merges): they are in the parts folder's
/// [`super::COMMANDS_LOG`].
pub fn text(manifest: &str) -> Result<String> {
    let m: Manifest = serde_json::from_str(manifest).map_err(|e| Error::InvalidInput {
        name: "manifest".into(),
        message: e.to_string(),
    })?;
    let record = Provenance {
        commit: COMMIT,
        manifest: &m,
    };
    Ok(serde_json::to_string_pretty(&record).expect("a provenance record serialises") + "\n")
}
