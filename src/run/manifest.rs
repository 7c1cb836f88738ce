//! The manifest of a parts folder: the serialised job specification,
//! versioned, with the chunking.

use super::JobSpec;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// The format of parts folders this version reads and writes. Folders of
/// another format are refused: `twotail-parts/1` of the binary's early
/// runs, `twotail-parts/2` of sweeps without the `periodic_error_um_s`
/// column, `twotail-parts/3` of chunks without their identity and digest
/// ([`super::chunk`]).
pub const FORMAT: &str = "twotail-parts/4";

/// What produced a parts folder: the format, the program version, the job
/// and its chunking. Two runs share a parts folder only if their manifests
/// are identical.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The program version.
    pub version: String,
    /// BLAKE3 digest of the job's canonical JSON (to tell runs apart at a
    /// glance).
    pub job_digest: String,
    /// The later stage of the job that these chunks are of, in the
    /// subfolder of that name of the job's parts folder: `reversals`, a
    /// sweep's reversal refinement ([`super::refine`]). Absent for the
    /// job's own chunks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage: Option<String>,
    /// Units per chunk.
    pub chunk_size: usize,
    /// Number of chunks.
    pub chunks: usize,
    /// The job.
    pub job: JobSpec,
}

impl Manifest {
    /// The manifest of `job` in `chunks` chunks of `chunk_size` units.
    pub fn new(job: JobSpec, chunk_size: usize, chunks: usize) -> Manifest {
        let canonical = serde_json::to_string(&job).expect("a job serialises");
        Manifest {
            format: FORMAT.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            job_digest: super::digest(canonical.as_bytes()),
            stage: None,
            chunk_size,
            chunks,
            job,
        }
    }

    /// The manifest of the stage `stage` of `job`, in `chunks` chunks of
    /// `chunk_size` units.
    pub fn stage(job: JobSpec, stage: &str, chunk_size: usize, chunks: usize) -> Manifest {
        Manifest {
            stage: Some(stage.into()),
            ..Manifest::new(job, chunk_size, chunks)
        }
    }

    /// The manifest as written (pretty JSON and a newline).
    pub fn text(&self) -> String {
        serde_json::to_string_pretty(self).expect("a manifest serialises") + "\n"
    }

    /// Reads a manifest (`name` labels errors), refusing another format or
    /// another version with what to do about it.
    pub fn parse(name: &str, text: &str) -> Result<Manifest> {
        check_format(name, text)?;
        let m: Manifest = serde_json::from_str(text).map_err(|e| Error::InvalidInput {
            name: name.into(),
            message: format!("not a manifest of this version of twotail: {e}"),
        })?;
        if let Some(stage) = &m.stage {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!(
                    "this is the '{stage}' stage inside a parts folder, not a parts folder: give the folder that holds it"
                ),
            });
        }
        if m.version != env!("CARGO_PKG_VERSION") {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!(
                    "the parts were made by twotail {}, this is {}: merge with the same version",
                    m.version,
                    env!("CARGO_PKG_VERSION")
                ),
            });
        }
        Ok(m)
    }
}

/// Refuses a manifest whose `format` is not [`FORMAT`], saying which it is.
pub fn check_format(name: &str, text: &str) -> Result<()> {
    let format = serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(String::from));
    match format.as_deref() {
        Some(FORMAT) => Ok(()),
        Some(other) => Err(Error::InvalidInput {
            name: name.into(),
            message: format!(
                "this parts folder has the older format {other}; this twotail reads {FORMAT}: rerun the shards with this version (or remove the folder)"
            ),
        }),
        None => Err(Error::InvalidInput {
            name: name.into(),
            message: "not a manifest of twotail (no \"format\" field)".into(),
        }),
    }
}
