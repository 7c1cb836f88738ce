//! One process per share of a run: a lock file per shard in the parts
//! folder.
//!
//! Shards of one job array share a parts folder by design, so the lock is
//! per shard, not per folder: `lock-K-of-N` (`lock-0-of-1` for a whole
//! run), created with `O_EXCL` (`create_new`), which is atomic on local
//! file systems and on NFS v3 and later and Lustre, where `flock` is not
//! dependable. It records the host and the process id of its holder and is
//! removed when the run ends (also on an error; a killed run leaves it).
//! A whole run owns every chunk, so it is refused while any shard holds a
//! lock, and a shard while a whole run does.
//!
//! A lock left by a killed run is *stale*. One of a process of this host
//! that no longer runs is reported and cleared, so that a killed run
//! resumes by running it again. One of another host cannot be checked
//! (the process may still run there): it is refused, naming the holder and
//! the file to remove once that process is known to have ended (a job
//! killed on one node and requeued on another).

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

use super::Shard;
use crate::progress::Progress;

/// A held lock: removed when dropped.
#[derive(Debug)]
pub struct Lock {
    path: PathBuf,
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The name of the lock file of `shard`.
pub fn name(shard: Shard) -> String {
    format!("lock-{}-of-{}", shard.index, shard.count)
}

pub use crate::fs::temporary::host;

/// Takes the lock of `shard` in the parts folder `dir`, refusing, with a
/// message naming the holder, a shard already held (or, for a whole run,
/// any shard held; for a shard, a held whole run).
pub fn acquire(dir: &Path, shard: Shard, progress: &dyn Progress) -> Result<Lock> {
    for held in held_locks(dir)? {
        let conflicts = held == name(shard) || shard.is_whole() || held == name(Shard::WHOLE);
        if conflicts && !clear_stale(dir, &held, progress) {
            return Err(refusal(dir, &held, shard));
        }
    }
    let path = dir.join(name(shard));
    let mut file = match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            return Err(refusal(dir, &name(shard), shard));
        }
        Err(source) => return Err(Error::Io { path, source }),
    };
    use std::io::Write;
    let text = format!("host {}\npid {}\n", host(), std::process::id());
    // Not flushed to the disk: after a crash its process is gone anyway.
    file.write_all(text.as_bytes())
        .map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
    Ok(Lock { path })
}

/// The holder of a lock file's text: `(host, pid)`.
fn holder(text: &str) -> (String, String) {
    let field = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key).map(|v| v.trim().to_string()))
            .unwrap_or_else(|| "?".into())
    };
    (field("host "), field("pid "))
}

/// True if the lock `held` in `dir` is stale (its process, of this host,
/// no longer runs) and was cleared, saying so on `progress`. The file is
/// moved aside first, atomically, so that of two processes clearing it at
/// once only one does, and a lock taken meanwhile is put back.
fn clear_stale(dir: &Path, held: &str, progress: &dyn Progress) -> bool {
    let path = dir.join(held);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return false;
    };
    let (h, pid) = holder(&text);
    let alive = pid.parse::<u32>().is_err() || Path::new("/proc").join(&pid).exists();
    if h != host() || alive {
        return false;
    }
    let aside = dir.join(format!(".{held}.stale-{}", std::process::id()));
    if std::fs::rename(&path, &aside).is_err() {
        return false;
    }
    if std::fs::read_to_string(&aside).ok().as_deref() != Some(text.as_str()) {
        let _ = std::fs::rename(&aside, &path);
        return false;
    }
    let _ = std::fs::remove_file(&aside);
    progress.note(&format!(
        "cleared the stale lock {} of process {pid} on {h}, which no longer runs (a killed run); resuming",
        path.display()
    ));
    true
}

/// The lock files in `dir`.
fn held_locks(dir: &Path) -> Result<Vec<String>> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })?;
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("lock-") && n.contains("-of-"))
        .collect();
    names.sort();
    Ok(names)
}

/// The error for the lock `held` in `dir`, which `shard` cannot take: its
/// holder, or that it is stale.
fn refusal(dir: &Path, held: &str, shard: Shard) -> Error {
    let path = dir.join(held);
    let (holder_host, pid) = holder(&std::fs::read_to_string(&path).unwrap_or_default());
    let what = held
        .strip_prefix("lock-")
        .unwrap_or(held)
        .replace("-of-", "/");
    let what = if what == "0/1" {
        "a whole run".to_string()
    } else {
        format!("shard {what}")
    };
    let whole = if shard.is_whole() {
        "a whole run".to_string()
    } else {
        format!("shard {shard}")
    };
    let clear = if pid == "?" {
        format!(
            "; the lock file does not say which process holds it (written by a process killed while taking it?): if no twotail works on this folder, remove {} and rerun",
            path.display()
        )
    } else if holder_host == host() {
        String::new()
    } else {
        format!(
            "; if that process no longer runs (a job killed on {holder_host}), remove {} and rerun",
            path.display()
        )
    };
    Error::InvalidInput {
        name: dir.display().to_string(),
        message: format!(
            "{what} is being computed here by process {pid} on host {holder_host} (lock {}); {whole} cannot run beside it: wait for it or stop it{clear}",
            path.display()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Notes(std::sync::Mutex<Vec<String>>);

    impl Progress for Notes {
        fn note(&self, message: &str) {
            self.0.lock().unwrap().push(message.to_string());
        }
    }

    #[test]
    fn one_process_per_shard_and_stale_locks_are_cleared() {
        let d = tempfile::tempdir().unwrap();
        let s = |index, count| Shard { index, count };
        let quiet = &crate::progress::Silent;
        let a = acquire(d.path(), s(1, 4), quiet).unwrap();
        // The same shard again is refused; another shard of the array runs.
        let e = acquire(d.path(), s(1, 4), quiet).unwrap_err().to_string();
        assert!(
            e.contains("shard 1/4 is being computed here by process"),
            "{e}"
        );
        assert!(e.contains(&std::process::id().to_string()), "{e}");
        let b = acquire(d.path(), s(2, 4), quiet).unwrap();
        // A whole run needs every chunk.
        let e = acquire(d.path(), Shard::WHOLE, quiet)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("shard 1/4") && e.contains("a whole run cannot"),
            "{e}"
        );
        drop((a, b));
        let w = acquire(d.path(), Shard::WHOLE, quiet).unwrap();
        let e = acquire(d.path(), s(0, 2), quiet).unwrap_err().to_string();
        assert!(e.contains("a whole run is being computed"), "{e}");
        drop(w);
        // A lock of a process of this host that no longer runs is stale:
        // cleared, and said.
        let stale = format!("host {}\npid 4000000000\n", host());
        std::fs::write(d.path().join("lock-0-of-2"), stale).unwrap();
        let notes = Notes::default();
        let l = acquire(d.path(), s(0, 2), &notes).unwrap();
        let text = notes.0.lock().unwrap().join("\n");
        assert!(text.contains("cleared the stale lock"), "{text}");
        drop(l);
        // One of another host cannot be checked: refused, saying what to remove.
        std::fs::write(d.path().join("lock-0-of-2"), "host elsewhere\npid 7\n").unwrap();
        let e = acquire(d.path(), s(0, 2), quiet).unwrap_err().to_string();
        assert!(
            e.contains("on host elsewhere") && e.contains("remove"),
            "{e}"
        );
    }
}
