//! The files of one result, held in memory until they are committed.
//!
//! A study turns its result into [`Outputs`]: every file it would write,
//! each with its bytes, readable without writing anything (for Python, for
//! a server's downloads, for a test). [`Outputs::commit`] then writes them
//! all as one set through the one writer, [`OutputSet`]: temporaries,
//! then renames, the main output (the first file added) last, and on any
//! failure nothing left behind, not even a folder this commit created.

use super::set::OutputSet;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// One file of a set: where it goes, what it holds, and, for a JSON
/// document or a table, the data it was written from.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Where the file goes.
    pub path: PathBuf,
    /// Its content.
    pub bytes: Vec<u8>,
    /// The document a JSON file holds ([`Outputs::add_json`]).
    pub document: Option<serde_json::Value>,
    /// The columns a table holds ([`Outputs::add_table`]).
    pub columns: Option<super::table::Columns>,
}

/// The files of one result, in memory; the first one added is the main
/// output, renamed into place last.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    members: Vec<Member>,
    /// Files of an earlier run that this one does not write.
    retired: Vec<PathBuf>,
}

impl Outputs {
    /// An empty set.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Adds the file `path` holding `bytes`.
    pub fn add(&mut self, path: impl Into<PathBuf>, bytes: Vec<u8>) {
        self.members.push(Member {
            path: path.into(),
            bytes,
            document: None,
            columns: None,
        });
    }

    /// Adds the file `path` holding `doc` as pretty JSON and a newline, as
    /// every JSON file of the crate is written; the document stays readable
    /// ([`Outputs::document`]).
    pub fn add_json(&mut self, path: impl Into<PathBuf>, doc: serde_json::Value) {
        self.add(path, super::write::json_text(&doc).into_bytes());
        if let Some(m) = self.members.last_mut() {
            m.document = Some(doc);
        }
    }

    /// Adds the table `path` holding `bytes`, the CSV of `columns`, which
    /// stay readable ([`Outputs::columns`]).
    pub fn add_table(
        &mut self,
        path: impl Into<PathBuf>,
        bytes: Vec<u8>,
        columns: super::table::Columns,
    ) {
        self.add(path, bytes);
        if let Some(m) = self.members.last_mut() {
            m.columns = Some(columns);
        }
    }

    /// Adds the CSV table `path` with the header `columns` and `rows`, as
    /// [`super::table::table_bytes`] writes it, its columns kept readable.
    pub fn add_rows(
        &mut self,
        path: impl Into<PathBuf>,
        (columns, rows): super::table::Rows,
    ) -> Result<()> {
        let path = path.into();
        let bytes = super::table::table_bytes(&path.display().to_string(), &columns, &rows)?;
        self.add_table(path, bytes, super::table::columns_of(&columns, &rows));
        Ok(())
    }

    /// Marks `path`, a file an earlier run of the same study wrote where
    /// this one writes none (a picture of a result that has none now), to
    /// be removed when the set is committed, so that no stale file stays
    /// beside the new ones. A path that is not there is left alone.
    pub fn retire(&mut self, path: impl Into<PathBuf>) {
        self.retired.push(path.into());
    }

    /// A `wrote PATH` line for every member, in order: what a face prints
    /// once they are committed.
    pub fn wrote(&self) -> String {
        let line = |m: &Member| format!("wrote {}\n", m.path.display());
        self.members.iter().map(line).collect()
    }

    /// The members, the main output first.
    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// The bytes of the member whose path is `path`, or, failing that,
    /// whose file name is `path` (`"summary.json"`).
    pub fn get(&self, path: impl AsRef<Path>) -> Option<&[u8]> {
        self.member(path.as_ref()).map(|m| m.bytes.as_slice())
    }

    /// The document of the JSON member `path` (as [`Outputs::get`] finds
    /// it), as it was added.
    pub fn document(&self, path: impl AsRef<Path>) -> Option<&serde_json::Value> {
        self.member(path.as_ref())?.document.as_ref()
    }

    /// The columns of the table member `path` (as [`Outputs::get`] finds
    /// it), as they were added.
    pub fn columns(&self, path: impl AsRef<Path>) -> Option<&super::table::Columns> {
        self.member(path.as_ref())?.columns.as_ref()
    }

    fn member(&self, path: &Path) -> Option<&Member> {
        let named = |m: &&Member| m.path.file_name() == Some(path.as_os_str());
        let exact = self.members.iter().find(|m| m.path == path);
        exact.or_else(|| self.members.iter().find(named))
    }

    /// The text of [`Outputs::get`], if it is UTF-8.
    pub fn text(&self, path: impl AsRef<Path>) -> Option<&str> {
        self.get(path).and_then(|b| std::str::from_utf8(b).ok())
    }

    /// Writes every member as one set ([`OutputSet`]). A folder that does
    /// not exist yet is created, and removed again (if still empty) when
    /// the commit fails.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file or folder that failed; then no member
    /// has replaced an older file.
    pub fn commit(&self) -> Result<()> {
        let mut created: Vec<PathBuf> = Vec::new();
        let result = self.write_all(&mut created);
        if result.is_err() {
            for dir in created.iter().rev() {
                let _ = std::fs::remove_dir(dir);
            }
        }
        result
    }

    fn write_all(&self, created: &mut Vec<PathBuf>) -> Result<()> {
        let mut set = OutputSet::new();
        for m in &self.members {
            make_folders(super::write::parent_of(&m.path), created)?;
            set.write(&m.path, &m.bytes)?;
        }
        set.commit()?;
        for path in self.retired.iter().filter(|p| p.is_file()) {
            std::fs::remove_file(path).map_err(|source| Error::Io {
                path: path.clone(),
                source,
            })?;
        }
        Ok(())
    }
}

/// Creates `dir` and its missing parents, recording each one it made.
fn make_folders(dir: &Path, created: &mut Vec<PathBuf>) -> Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    if let Some(parent) = dir.parent().filter(|p| !p.as_os_str().is_empty()) {
        make_folders(parent, created)?;
    }
    std::fs::create_dir(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })?;
    created.push(dir.to_owned());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_are_readable_before_and_identical_after_the_commit() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().join("new").join("out");
        let mut o = Outputs::new();
        o.add(dir.join("a.csv"), b"x\n1\n".to_vec());
        o.add_json(dir.join("b.json"), serde_json::json!({"k": 1}));
        assert_eq!(o.get("a.csv"), Some(&b"x\n1\n"[..]));
        assert_eq!(o.text(dir.join("b.json")), Some("{\n  \"k\": 1\n}\n"));
        assert_eq!(o.get("c.csv"), None);
        assert!(!dir.exists(), "nothing is written before the commit");
        o.commit().unwrap();
        assert_eq!(std::fs::read(dir.join("a.csv")).unwrap(), b"x\n1\n");
        assert_eq!(
            std::fs::read_to_string(dir.join("b.json")).unwrap(),
            "{\n  \"k\": 1\n}\n"
        );
    }

    #[test]
    fn a_failed_commit_leaves_no_folder_it_made() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().join("made");
        // A member whose folder would be an existing file cannot be made.
        std::fs::write(d.path().join("taken"), b"older").unwrap();
        let mut o = Outputs::new();
        o.add(dir.join("a.csv"), b"1".to_vec());
        o.add(d.path().join("taken").join("b.csv"), b"2".to_vec());
        assert!(o.commit().is_err());
        assert!(!dir.exists(), "the folder made for the set is gone");
        assert_eq!(std::fs::read(d.path().join("taken")).unwrap(), b"older");
    }
}
