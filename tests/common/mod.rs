//! Helpers shared by the integration tests (each test crate uses some).
#![allow(dead_code)]

use assert_cmd::Command;
use assert_cmd::cargo::cargo_bin_cmd;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// `twotail`, run in `dir`.
pub fn twotail(dir: &Path) -> Command {
    let mut cmd = cargo_bin_cmd!("twotail");
    cmd.current_dir(dir);
    cmd
}

/// A fresh temporary directory.
pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

/// Names of the entries of `dir`, hidden ones included.
pub fn listing(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .expect("a readable directory")
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect()
}

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    listing(dir).into_iter().collect()
}

/// A set of names.
pub fn names(list: &[&str]) -> BTreeSet<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The standard output of a command that must succeed.
pub fn stdout_of(cmd: &mut Command) -> String {
    let out = cmd.assert().success().get_output().stdout.clone();
    String::from_utf8(out).expect("UTF-8 output")
}

/// The shipped robot files.
pub fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data/robots")
}

/// Rewrites the chunk file `path` with its content changed by `edit`,
/// under a header that is valid for the new content (its run, index and
/// units kept): a forged chunk that only the job's key checks can refuse.
pub fn reframe_chunk(path: &Path, edit: impl FnOnce(&str) -> String) {
    reframe_chunk_as(path, None, edit)
}

/// As [`reframe_chunk`], with the header's index and units replaced by
/// `place` if given: a chunk forged for another place of the run.
pub fn reframe_chunk_as(
    path: &Path,
    place: Option<(usize, std::ops::Range<usize>)>,
    edit: impl FnOnce(&str) -> String,
) {
    let file = std::fs::read_to_string(path).unwrap();
    let (line, content) = file.split_once('\n').unwrap();
    let head: serde_json::Value =
        serde_json::from_str(line.strip_prefix("twotail-chunk ").unwrap()).unwrap();
    let units = head["units"].as_array().unwrap();
    let (index, units) = place.unwrap_or((
        head["index"].as_u64().unwrap() as usize,
        units[0].as_u64().unwrap() as usize..units[1].as_u64().unwrap() as usize,
    ));
    let id = twotail::run::chunk::Identity {
        run: head["run"].as_str().unwrap(),
        index,
        units,
    };
    let content = edit(content);
    let mut bytes = id.header(content.as_bytes());
    bytes.extend_from_slice(content.as_bytes());
    std::fs::write(path, bytes).unwrap();
}
