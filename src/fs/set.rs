//! The files of one command written as a set: temporaries first, then
//! renames, so that a failure leaves nothing behind.
//!
//! Every file of the set is written to a temporary in its target's folder
//! (`.twotail-p{pid}-{host}-XXXXXX.tmp.EXT`, [`super::temporary`], keeping the extension, which decides a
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
//! temporary is removed, and every file this run renamed into place; an
//! older file it replaced, moved aside before the rename, is put back.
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
        let dir = super::write::parent_of(target);
        let ext = target.extension().and_then(|e| e.to_str()).unwrap_or("");
        super::temporary::clear_stale(dir);
        let prefix = super::temporary::prefix();
        let mut builder = tempfile::Builder::new();
        let suffix = format!(".tmp.{ext}");
        builder.prefix(&prefix).suffix(&suffix);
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
        // A companion that replaces an older file moves it aside first, to
        // be put back if the set fails.
        let mut placed: Vec<Placed> = Vec::new();
        for p in files.chain(std::iter::once(main)) {
            let target = p.target.clone();
            let aside = if p.existed {
                let aside = aside_path(&target);
                if let Err(e) = std::fs::rename(&target, &aside) {
                    return Err(undo(placed, io(&target)(e)));
                }
                Some(aside)
            } else {
                None
            };
            let result = p.tmp.persist(&target).map_err(|e| io(&target)(e.error));
            placed.push(Placed { target, aside });
            if let Err(e) = result {
                return Err(undo(placed, e));
            }
        }
        for p in &placed {
            if let Some(a) = &p.aside {
                let _ = std::fs::remove_file(a);
            }
        }
        sync_folders(placed.iter().map(|p| p.target.as_path()))
    }
}

/// A file of a set renamed into place, and where the older file it
/// replaced was moved.
struct Placed {
    target: PathBuf,
    aside: Option<PathBuf>,
}

/// A free name beside `target` for the older file it replaces.
fn aside_path(target: &Path) -> PathBuf {
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    let pid = std::process::id();
    (0..)
        .map(|k| target.with_file_name(format!(".twotail-{pid}-{k}.old.{name}")))
        .find(|p| !p.exists())
        .expect("a free name")
}

/// Undoes the renames of `placed`, latest first, after `error`: removes
/// each new file and puts the older one it replaced back.
fn undo(placed: Vec<Placed>, error: Error) -> Error {
    for p in placed.iter().rev() {
        let _ = std::fs::remove_file(&p.target);
        if let Some(a) = &p.aside {
            let _ = std::fs::rename(a, &p.target);
        }
    }
    error
}

/// A file written front to back that is flushed to the disk as it grows:
/// every few megabytes a background thread flushes what is written so far
/// (`fdatasync`), while the writer goes on, so that the flush of the set
/// at [`OutputSet::commit`] waits for the last few megabytes only. (On a
/// virtual disk a flush costs about the time to write all the data sent
/// since the previous one, and the disk is idle while the sweep computes.)
#[derive(Debug)]
pub struct FlushingFile {
    file: File,
    written: u64,
    flushed: u64,
    flusher: Option<std::thread::JoinHandle<()>>,
}

/// Bytes between two background flushes.
const TRICKLE_BYTES: u64 = 4 << 20;

impl FlushingFile {
    /// `file`, written from its start.
    pub fn new(file: File) -> FlushingFile {
        FlushingFile {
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

impl Write for FlushingFile {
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

impl Drop for FlushingFile {
    fn drop(&mut self) {
        if let Some(h) = self.flusher.take() {
            let _ = h.join();
        }
    }
}

/// Flushes each distinct folder of `targets`, so that renames into it are
/// on the disk.
fn sync_folders<'p>(targets: impl Iterator<Item = &'p Path>) -> Result<()> {
    let mut done: Vec<&Path> = Vec::new();
    for t in targets {
        let dir = super::write::parent_of(t);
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
        // A set failing after two renames puts the older file back and
        // removes the new one.
        let (older, new) = (d.path().join("c.svg"), d.path().join("c.json"));
        std::fs::write(&older, "new picture").unwrap();
        std::fs::write(&new, "new record").unwrap();
        let aside = aside_path(&older);
        std::fs::write(&aside, "old picture").unwrap();
        let placed = vec![
            Placed {
                target: older.clone(),
                aside: Some(aside.clone()),
            },
            Placed {
                target: new.clone(),
                aside: None,
            },
        ];
        let e = undo(placed, Error::invalid("x", 0.0, "a test failure"));
        assert!(e.is_input_error());
        assert_eq!(std::fs::read_to_string(&older).unwrap(), "old picture");
        assert!(!new.exists() && !aside.exists());
        // A set whose temporary went missing fails before any rename.
        let mut set = OutputSet::new();
        set.write(&d.path().join("d.csv"), b"main").unwrap();
        set.write(&older, b"replacement").unwrap();
        let tmp = set.temporary(&older).unwrap().to_owned();
        std::fs::remove_file(&tmp).unwrap();
        assert!(set.commit().is_err());
        assert!(!d.path().join("d.csv").exists());
        assert_eq!(std::fs::read_to_string(&older).unwrap(), "old picture");
    }
}
