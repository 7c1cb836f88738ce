//! The files of one command written as a set: temporaries first, then
//! renames, so that a failure leaves nothing behind.
//!
//! Every file of the set is written to a temporary in its target's folder
//! (`.twotail-XXXXXX.tmp.EXT`, keeping the extension, which decides a
//! picture's format). [`OutputSet::commit`] then
//! 1. flushes every temporary to the disk (`fsync`),
//! 2. renames the companions (provenance, pictures, summaries) into place,
//!    in the order they were added,
//! 3. renames the main output (the first file added) into place, last,
//! 4. flushes the folders, so that the renames survive a crash.
//!
//! A set of renames is not one atomic step: a crash between two renames
//! leaves some companions beside the older main output (or none). Since
//! the main output is renamed last, a main output that is there always has
//! its companions. On any failure before the main output's rename, every
//! temporary is removed, and every companion this run renamed into place
//! where no file was before; a companion that replaced an older file
//! cannot be brought back (the older file is gone), which the error says.
//! Dropping a set without committing it removes its temporaries.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One file of the set.
#[derive(Debug)]
struct Pending {
    target: PathBuf,
    tmp: tempfile::TempPath,
    existed: bool,
}

/// The files of one command, pending until [`OutputSet::commit`].
#[derive(Debug, Default)]
pub struct OutputSet {
    files: Vec<Pending>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_owned(),
        source,
    }
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> OutputSet {
        OutputSet::default()
    }

    /// Adds `target` to the set (the first added is the main output) and
    /// returns its temporary, created empty in the target's folder, open
    /// for writing.
    pub fn create(&mut self, target: &Path) -> Result<File> {
        let dir = crate::io::parent_of(target);
        let ext = target.extension().and_then(|e| e.to_str()).unwrap_or("");
        let mut builder = tempfile::Builder::new();
        let suffix = format!(".tmp.{ext}");
        builder.prefix(".twotail-").suffix(&suffix);
        // Private (0600) by default; an output is an ordinary file.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let (file, tmp) = builder.tempfile_in(dir).map_err(io(target))?.into_parts();
        self.files.push(Pending {
            target: target.to_owned(),
            tmp,
            existed: target.exists(),
        });
        Ok(file)
    }

    /// Adds `target` with the content `bytes`.
    pub fn write(&mut self, target: &Path, bytes: &[u8]) -> Result<()> {
        let mut f = self.create(target)?;
        f.write_all(bytes).map_err(io(target))
    }

    /// Adds `target`, written by `write` to the path it is given (its
    /// temporary): for writers that take a path (pictures, CSV writers).
    pub fn write_with(
        &mut self,
        target: &Path,
        write: impl FnOnce(&Path) -> Result<()>,
    ) -> Result<()> {
        self.create(target)?;
        let tmp = self.files.last().expect("just added").tmp.to_path_buf();
        write(&tmp)
    }

    /// The temporary of `target` (added before), for writers that take a
    /// path (pictures).
    pub fn temporary(&self, target: &Path) -> Option<&Path> {
        self.files
            .iter()
            .find(|p| p.target == target)
            .map(|p| p.tmp.as_ref())
    }

    /// Flushes, then renames every file into place, companions first and
    /// the main output last, then flushes the folders.
    pub fn commit(self) -> Result<()> {
        // Flushed at once, so that the file system joins them in one
        // journal commit.
        std::thread::scope(|s| {
            let flushes: Vec<_> = self
                .files
                .iter()
                .map(|p| s.spawn(move || File::open(&p.tmp).and_then(|f| f.sync_all())))
                .collect();
            for (p, f) in self.files.iter().zip(flushes) {
                f.join()
                    .expect("a flush does not panic")
                    .map_err(io(&p.target))?;
            }
            Ok::<(), Error>(())
        })?;
        let mut files = self.files.into_iter();
        let Some(main) = files.next() else {
            return Ok(());
        };
        let mut placed: Vec<(PathBuf, bool)> = Vec::new();
        for p in files {
            let (target, existed) = (p.target.clone(), p.existed);
            if let Err(e) = p.tmp.persist(&target) {
                return Err(undo(&placed, io(&target)(e.error)));
            }
            placed.push((target, existed));
        }
        let target = main.target.clone();
        if let Err(e) = main.tmp.persist(&target) {
            return Err(undo(&placed, io(&target)(e.error)));
        }
        placed.push((target, main.existed));
        sync_folders(placed.iter().map(|(t, _)| t.as_path()))
    }
}

/// Removes the companions in `placed` that this run created, after
/// `error`; says which older files were replaced.
fn undo(placed: &[(PathBuf, bool)], error: Error) -> Error {
    let mut replaced = Vec::new();
    for (target, existed) in placed {
        if *existed {
            replaced.push(target.display().to_string());
        } else {
            let _ = std::fs::remove_file(target);
        }
    }
    if replaced.is_empty() {
        return error;
    }
    Error::InvalidInput {
        name: "output".into(),
        message: format!(
            "{error}; the older {} had already been replaced by this run's",
            replaced.join(", ")
        ),
    }
}

/// A file written front to back that is flushed to the disk as it grows:
/// every few megabytes a background thread flushes what is written so far
/// (`fdatasync`), while the writer goes on, so that the flush of the set
/// at [`OutputSet::commit`] waits for the last few megabytes only. (On a
/// virtual disk a flush costs about the time to write all the data sent
/// since the previous one, and the disk is idle while the sweep computes.)
#[derive(Debug)]
pub struct Trickle {
    file: File,
    written: u64,
    flushed: u64,
    flusher: Option<std::thread::JoinHandle<()>>,
}

/// Bytes between two background flushes.
const TRICKLE_BYTES: u64 = 4 << 20;

impl Trickle {
    /// `file`, written from its start.
    pub fn new(file: File) -> Trickle {
        Trickle {
            file,
            written: 0,
            flushed: 0,
            flusher: None,
        }
    }

    /// Starts a background flush if enough is written and none runs.
    fn maybe_flush(&mut self) {
        let busy = self.flusher.as_ref().is_some_and(|h| !h.is_finished());
        if busy || self.written - self.flushed < TRICKLE_BYTES {
            return;
        }
        let Ok(f) = self.file.try_clone() else {
            return;
        };
        if let Some(h) = self.flusher.take() {
            let _ = h.join();
        }
        // Advisory: a failure here is the commit's flush's to report.
        self.flusher = Some(std::thread::spawn(move || {
            let _ = f.sync_data();
        }));
        self.flushed = self.written;
    }
}

impl Write for Trickle {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        self.maybe_flush();
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Drop for Trickle {
    fn drop(&mut self) {
        if let Some(h) = self.flusher.take() {
            let _ = h.join();
        }
    }
}

/// Writes the files of the output folder `dir` as one set: `write` fills a
/// staging folder (a temporary inside `dir`, which is created if missing);
/// its files are then committed into `dir` as an [`OutputSet`] whose main
/// output is `main` (renamed last). On any failure the staging folder is
/// removed, and `dir` too if this call created it and it is empty.
pub fn write_folder(dir: &Path, main: &str, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let created = !dir.exists();
    crate::io::create_dir(dir)?;
    let result = stage_and_commit(dir, main, write);
    if result.is_err() && created {
        let _ = std::fs::remove_dir(dir);
    }
    result
}

fn stage_and_commit(dir: &Path, main: &str, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let staging = tempfile::Builder::new()
        .prefix(".twotail-")
        .suffix(".tmp")
        .tempdir_in(dir)
        .map_err(io(dir))?;
    write(staging.path())?;
    let mut names: Vec<String> = std::fs::read_dir(staging.path())
        .map_err(io(dir))?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The main output first: the set renames it last.
    names.sort_by_key(|n| n != main);
    let mut set = OutputSet::new();
    for n in &names {
        let target = dir.join(n);
        set.files.push(Pending {
            existed: target.exists(),
            target,
            tmp: tempfile::TempPath::try_from_path(staging.path().join(n)).map_err(io(dir))?,
        });
    }
    set.commit()
}

/// Flushes each distinct folder of `targets`, so that renames into it are
/// on the disk.
fn sync_folders<'p>(targets: impl Iterator<Item = &'p Path>) -> Result<()> {
    let mut done: Vec<&Path> = Vec::new();
    for t in targets {
        let dir = crate::io::parent_of(t);
        if done.contains(&dir) {
            continue;
        }
        done.push(dir);
        #[cfg(unix)]
        File::open(dir)
            .and_then(|d| d.sync_all())
            .map_err(io(dir))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_lands_whole_or_not_at_all() {
        let d = tempfile::tempdir().unwrap();
        let (main, side) = (d.path().join("a.csv"), d.path().join("a.csv.json"));
        let mut set = OutputSet::new();
        set.write(&main, b"rows\n").unwrap();
        set.write(&side, b"{}\n").unwrap();
        let tmp = set.temporary(&main).unwrap().to_owned();
        assert!(tmp.to_string_lossy().ends_with(".tmp.csv"), "{tmp:?}");
        assert!(!main.exists() && tmp.exists());
        set.commit().unwrap();
        assert_eq!(std::fs::read(&main).unwrap(), b"rows\n");
        assert_eq!(std::fs::read(&side).unwrap(), b"{}\n");
        // A set dropped before its commit leaves nothing.
        let mut set = OutputSet::new();
        set.write(&d.path().join("b.csv"), b"x").unwrap();
        drop(set);
        let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(names.len(), 2);
        // A companion that cannot be renamed (its target is a folder) takes
        // the companions placed before it along, and the main output stays
        // unwritten.
        let c = d.path().join("c.csv");
        let first = d.path().join("c.svg");
        let blocked = d.path().join("c.csv.json");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("x"), b"").unwrap();
        let mut set = OutputSet::new();
        set.write(&c, b"main").unwrap();
        set.write(&first, b"<svg/>").unwrap();
        set.write(&blocked, b"{}").unwrap();
        assert!(set.commit().is_err());
        assert!(!c.exists() && !first.exists());
        let left = std::fs::read_dir(d.path()).unwrap().count();
        assert_eq!(left, 3, "a.csv, a.csv.json and the folder c.csv.json");
    }

    #[test]
    fn a_folder_lands_whole_or_not_at_all() {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("mc");
        write_folder(&out, "summary.json", |s| {
            std::fs::write(s.join("samples.csv"), "x")
                .and_then(|_| std::fs::write(s.join("summary.json"), "{}"))
                .map_err(io(s))
        })
        .unwrap();
        let mut names: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(names, ["samples.csv", "summary.json"]);
        // A writer failing half-way leaves no folder and no file.
        let failed = d.path().join("failed");
        let e = write_folder(&failed, "summary.json", |s| {
            std::fs::write(s.join("samples.csv"), "x").map_err(io(s))?;
            Err(Error::invalid("picture", 0.0, "a test failure"))
        });
        assert!(e.is_err() && !failed.exists());
    }
}
