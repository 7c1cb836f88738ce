//! Checks of output paths, made before any work so that none is wasted.

use super::write::parent_of;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Fails unless `path`'s directory exists and `path` is not a folder, so
/// that no work is wasted (`name` labels the error).
pub fn check_output(name: &str, path: &Path) -> Result<()> {
    let dir = parent_of(path);
    if !dir.is_dir() {
        return Err(Error::input(
            name,
            format!(
                "directory '{}' of '{}' does not exist",
                dir.display(),
                path.display()
            ),
        ));
    }
    if path.is_dir() {
        return Err(Error::input(
            name,
            format!("'{}' is a directory, expected a file path", path.display()),
        ));
    }
    Ok(())
}

/// Fails unless `path` is a picture path (.svg or .png) in an existing directory.
pub fn check_picture(name: &str, path: &Path) -> Result<()> {
    check_output(name, path)?;
    // The renderer draws PNG for `.png` in any case, SVG otherwise.
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !(ext.eq_ignore_ascii_case("svg") || ext.eq_ignore_ascii_case("png")) {
        return Err(Error::input(
            name,
            format!("'{}' must end in .svg or .png (any case)", path.display()),
        ));
    }
    Ok(())
}

/// Checks, before any work, that the output folder `out` can be made (it
/// is not a file; its parent exists) and that none of `files` in it is a
/// directory, so that writing cannot fail half-way for those reasons.
pub fn check_output_dir(name: &str, out: &Path, files: &[String]) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(Error::input(
            name,
            format!("'{}' exists and is not a folder", out.display()),
        ));
    }
    let parent = parent_of(out);
    if !out.exists() && !parent.is_dir() {
        return Err(Error::input(
            name,
            format!(
                "the folder '{}' of '{}' does not exist",
                parent.display(),
                out.display()
            ),
        ));
    }
    for f in files {
        let p = out.join(f);
        if p.is_dir() {
            return Err(Error::input(
                name,
                format!(
                    "'{}' is a directory, where the output file {f} goes",
                    p.display()
                ),
            ));
        }
    }
    Ok(())
}
/// The picture drawn beside the data output `out`: `given`, or `out` with
/// the extension `.svg`; `None` with `none`. Checked as `plot`
/// ([`check_picture`]), and never `out` itself.
pub fn picture_beside(given: Option<&Path>, none: bool, out: &Path) -> Result<Option<PathBuf>> {
    check_output("out", out)?;
    if none {
        return Ok(None);
    }
    let p = given.map_or_else(|| out.with_extension("svg"), Path::to_path_buf);
    if super::same_file(&p, out) {
        let why = format!(
            "'{}' would be both the output and its picture, the same file (the picture is by default the output path with .svg): give the picture another path, or none",
            p.display()
        );
        return Err(Error::input(
            if given.is_some() { "plot" } else { "out" },
            why,
        ));
    }
    check_picture("plot", &p)?;
    Ok(Some(p))
}
