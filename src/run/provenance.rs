//! What produced an output: the run's manifest, written beside it.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// The file beside an output that records what produced it
/// (`figure2a.csv` -> `figure2a.csv.provenance.json`).
pub fn provenance_path(out: &Path) -> PathBuf {
    let mut name = out.file_name().unwrap_or_default().to_os_string();
    name.push(".provenance.json");
    out.with_file_name(name)
}

/// Writes `manifest` (the run's manifest text) to [`provenance_path`] of
/// `out`, atomically.
pub fn write_provenance(out: &Path, manifest: &str) -> Result<()> {
    let path = provenance_path(out);
    crate::io::atomic_write(&path, |w| {
        w.write_all(manifest.as_bytes())
            .map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })
    })
}
