//! The temporaries every output is written to before it is renamed into
//! place ([`super::atomic_write`], [`super::OutputSet`]), named after the
//! process that writes them, `.twotail-p{pid}-{host}-XXXXXX.tmp[.EXT]`,
//! so that one left by a killed process (`kill -9` mid-write: a streamed
//! sweep's CSV can be hundreds of megabytes) is known for what it is and
//! removed by the next run that writes into its folder.
//!
//! Only temporaries of this host whose process no longer runs (no
//! `/proc/PID`) are removed: a temporary of another host on a shared file
//! system, or of a process still writing, is never touched. Where `/proc`
//! does not exist, nothing is removed.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// This host's name (`unknown` where it cannot be read).
pub fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .or_else(|_| std::fs::read_to_string("/etc/hostname"))
        .map(|h| h.trim().to_string())
        .ok()
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// The prefix of this process's temporaries, `.twotail-p{pid}-{host}-`.
pub fn prefix() -> String {
    format!(".twotail-p{}-{}-", std::process::id(), host())
}

/// True if `name` is a temporary of this host whose process no longer
/// runs.
fn is_stale(name: &str, host: &str) -> bool {
    let Some((pid, rest)) = name
        .strip_prefix(".twotail-p")
        .and_then(|r| r.split_once('-'))
    else {
        return false;
    };
    let ours = rest
        .strip_prefix(host)
        .is_some_and(|r| r.starts_with('-') && r.contains(".tmp"));
    let proc_fs = Path::new("/proc/self").exists();
    ours && proc_fs && pid.parse::<u32>().is_ok() && !Path::new("/proc").join(pid).exists()
}

/// Removes the stale temporaries (of this host, their process gone) of the folder `dir`, once
/// per folder and process; returns the files removed. Errors (a folder
/// that cannot be read, a file already gone) are passed over: the
/// temporaries are litter, not data.
pub fn clear_stale(dir: &Path) -> Vec<PathBuf> {
    static CLEARED: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());
    let key = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_owned());
    let first = CLEARED.lock().is_ok_and(|mut done| done.insert(key));
    if !first {
        return Vec::new();
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let host = host();
    let stale: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter(|e| is_stale(&e.file_name().to_string_lossy(), &host))
        .map(|e| e.path())
        .collect();
    stale
        .into_iter()
        .filter(|p| std::fs::remove_file(p).is_ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_dead_process_temporaries_of_this_host_are_stale() {
        let host = "node-7.cluster";
        // A pid no process has: above the kernel's largest (4194304).
        let dead = ".twotail-p4999999-node-7.cluster-a1B2c3.tmp.csv";
        assert!(is_stale(dead, host));
        let alive = format!(".twotail-p{}-node-7.cluster-a1B2c3.tmp", std::process::id());
        assert!(!is_stale(&alive, host));
        assert!(!is_stale(".twotail-p4999999-node-8-a1B2c3.tmp.csv", host));
        assert!(!is_stale(".twotail-p4999999-node-7.cluster2-x.tmp", host));
        assert!(!is_stale(".twotail-a1B2c3.tmp.csv", host));
        assert!(!is_stale("figure2a.csv", host));
    }

    #[test]
    fn a_stale_temporary_is_removed_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let dead = dir
            .path()
            .join(format!(".twotail-p4999999-{}-zz.tmp.csv", host()));
        let live = dir.path().join(format!("{}zz.tmp.csv", prefix()));
        let other = dir.path().join("figure2a.csv");
        for p in [&dead, &live, &other] {
            std::fs::write(p, "x").unwrap();
        }
        assert_eq!(clear_stale(dir.path()), vec![dead.clone()]);
        assert!(!dead.exists() && live.exists() && other.exists());
        std::fs::write(&dead, "x").unwrap();
        assert!(clear_stale(dir.path()).is_empty(), "once per folder");
    }
}
