//! The files of one command, checked against each other before any work:
//! no output replaces an input or another output.
//!
//! Each file is named by the flag that gave it. Two paths are the same
//! file if their canonical forms are equal (the folder resolved, so
//! `./a.csv`, `a.csv` and `d/../a.csv` agree, and so do symbolic links to
//! the same folder) or, where both exist, if they are the same file on
//! the disk (device and inode: hard links). An output must be a regular
//! file or not exist yet, in an existing folder: `-` (standard output),
//! devices, FIFOs, sockets and folders are refused. A folder output
//! (uncertainty, design) is checked through the files it will hold.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// How the errors name a provenance record, after its output's setting.
const RECORD: &str = "'s provenance record";

/// The inputs and outputs of one command.
#[derive(Debug, Default, Clone)]
pub struct Files {
    inputs: Vec<(String, PathBuf)>,
    /// Folders read whole (parts folders): no output may lie inside.
    folders: Vec<(String, PathBuf)>,
    outputs: Vec<(String, PathBuf)>,
    /// Output folders.
    out_dirs: Vec<(String, PathBuf)>,
    /// How a face spells the names in its errors.
    names: Option<fn(&str) -> String>,
}

/// The path resolved: its deepest existing ancestor made canonical, the
/// rest appended (so the file and its folders need not exist yet).
fn canonical(p: &Path) -> PathBuf {
    let absolute = if p.is_absolute() {
        p.to_owned()
    } else {
        std::env::current_dir().map_or_else(|_| p.to_owned(), |d| d.join(p))
    };
    let mut rest = Vec::new();
    let mut head = absolute.as_path();
    loop {
        if let Ok(c) = head.canonicalize() {
            return rest.iter().rev().fold(c, |acc, name| acc.join(name));
        }
        match (head.parent(), head.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_owned());
                head = parent;
            }
            _ => return absolute,
        }
    }
}

/// True if `a` and `b` name the same file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    if canonical(a) == canonical(b) {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

impl Files {
    /// No files yet.
    pub fn new() -> Files {
        Files::default()
    }

    /// An input file, given by `flag` (ignored if `None`).
    pub fn input(mut self, flag: &str, path: Option<&Path>) -> Files {
        if let Some(p) = path {
            self.inputs.push((flag.into(), p.to_owned()));
        }
        self
    }

    /// A parts folder (of a run, or read whole by `merge`), given by
    /// `flag`: no output may be it or lie inside it.
    pub fn input_folder(mut self, flag: &str, dir: &Path) -> Files {
        self.folders.push((flag.into(), dir.to_owned()));
        self
    }

    /// An output file, given by `flag` (ignored if `None`).
    pub fn output(mut self, flag: &str, path: Option<&Path>) -> Files {
        if let Some(p) = path {
            self.outputs.push((flag.into(), p.to_owned()));
        }
        self
    }

    /// The output files `names` inside the output folder `dir` (given by
    /// `flag`).
    pub fn outputs_in(mut self, flag: &str, dir: &Path, names: &[String]) -> Files {
        self.out_dirs.push((flag.into(), dir.to_owned()));
        for n in names {
            self.outputs.push((flag.into(), dir.join(n)));
        }
        self
    }

    /// The names in the errors of [`Files::check`] spelt by `names` (a
    /// face's spelling of the library's setting names, `out` as `--out`).
    pub fn named_by(mut self, names: fn(&str) -> String) -> Files {
        self.names = Some(names);
        self
    }

    /// The provenance record of the output `name`, at `path`: an output
    /// the errors name after the setting that gave it (`--out's provenance
    /// record`).
    pub fn record(self, name: &str, path: &Path) -> Files {
        self.output(&format!("{name}{RECORD}"), Some(path))
    }

    /// `name` as the errors spell it (a record's after its setting's
    /// spelling).
    fn name(&self, name: &str) -> String {
        let spell = |n: &str| self.names.map_or_else(|| n.to_string(), |f| f(n));
        match name.strip_suffix(RECORD) {
            Some(setting) => format!("{}{RECORD}", spell(setting)),
            None => spell(name),
        }
    }

    /// Every input is there and is not a folder, the error naming its
    /// setting (`--reversals: 'nope.csv': no such file`).
    fn check_inputs(&self) -> Result<()> {
        for (flag, input) in &self.inputs {
            let why = match std::fs::metadata(input) {
                Ok(m) if m.is_dir() => "is a folder, not a file".to_string(),
                Ok(_) => continue,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => "no such file".into(),
                Err(e) => format!("cannot be read ({e})"),
            };
            let message = format!("'{}': {why}", input.display());
            return Err(Error::input(self.name(flag), message));
        }
        Ok(())
    }

    /// Every output's folder exists and the output is not a folder (an
    /// output folder's files excepted: their folder may be made).
    fn check_folders(&self) -> Result<()> {
        for (flag, out) in &self.outputs {
            let in_folder = self.out_dirs.iter().any(|(_, d)| out.parent() == Some(d));
            if !in_folder {
                super::check_output(&self.name(flag), out)?;
            }
        }
        Ok(())
    }

    /// The output folder `dir` of the files `names`, named `name`, checked
    /// ([`super::check_output_dir`]) with everything else ([`Files::check`]).
    pub fn check_in_folder(self, name: &str, dir: &Path, names: &[String]) -> Result<()> {
        super::check_output_dir(name, dir, names)?;
        self.outputs_in(name, dir, names).check()
    }

    /// Refuses an input that is missing or a folder, an output whose
    /// folder does not exist or that is a folder
    /// ([`super::check_output`]; an output folder's files excepted, whose
    /// folder may be made), an output that is an input or another output
    /// (naming both flags), and an output that is not a regular file.
    pub fn check(&self) -> Result<()> {
        self.check_inputs()?;
        self.check_folders()?;
        for (flag, dir) in &self.out_dirs {
            let flag = &self.name(flag);
            if dir.as_os_str() == "-" {
                return Err(Error::input(
                    flag,
                    "'-' (standard output) is not supported: give a folder path",
                ));
            }
        }
        for (i, (flag, out)) in self.outputs.iter().enumerate() {
            let flag = &self.name(flag);
            check_writable(flag, out)?;
            for (other, input) in &self.inputs {
                let other = self.name(other);
                if same_file(out, input) {
                    return Err(Error::input(
                        flag,
                        format!(
                            "'{}' is also the input {other} ('{}'): the output would replace it; choose another path",
                            out.display(),
                            input.display()
                        ),
                    ));
                }
            }
            for (other, dir) in &self.folders {
                let other = self.name(other);
                if canonical(out).starts_with(canonical(dir)) {
                    return Err(Error::input(
                        flag,
                        format!(
                            "'{}' lies inside the folder {other} ('{}'), which this command uses for its parts: choose a path outside it",
                            out.display(),
                            dir.display()
                        ),
                    ));
                }
            }
            for (other, o) in &self.outputs[..i] {
                let other = self.name(other);
                if same_file(out, o) {
                    return Err(Error::input(
                        flag,
                        format!(
                            "'{}' is also the output {other} ('{}'): one would replace the other; choose two paths",
                            out.display(),
                            o.display()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Refuses `-`, and an existing path that is not a regular file.
fn check_writable(flag: &str, out: &Path) -> Result<()> {
    if out.as_os_str() == "-" {
        return Err(Error::input(
            flag,
            "'-' (standard output) is not supported: give a file path",
        ));
    }
    let Ok(meta) = std::fs::metadata(out) else {
        return Ok(());
    };
    let kind = meta.file_type();
    if kind.is_file() {
        return Ok(());
    }
    let what = if kind.is_dir() {
        "a folder"
    } else {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if kind.is_fifo() {
                "a FIFO"
            } else if kind.is_block_device() || kind.is_char_device() {
                "a device"
            } else if kind.is_socket() {
                "a socket"
            } else {
                "not a regular file"
            }
        }
        #[cfg(not(unix))]
        "not a regular file"
    };
    Err(Error::input(
        flag,
        format!(
            "'{}' is {what}: an output must be a regular file (it is written to a temporary and renamed into place)",
            out.display()
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_never_replace_inputs_or_each_other() {
        let d = tempfile::tempdir().unwrap();
        let input = d.path().join("robot.json");
        std::fs::write(&input, "{}").unwrap();
        let alias = d.path().join("sub/../robot.json");
        std::fs::create_dir(d.path().join("sub")).unwrap();
        let linked = d.path().join("hard.json");
        std::fs::hard_link(&input, &linked).unwrap();
        let ok = Files::new()
            .input("--config", Some(&input))
            .output("--out", Some(&d.path().join("a.csv")));
        ok.check().unwrap();
        for (out, flag) in [
            (&input, "--config"),
            (&alias, "--config"),
            (&linked, "--config"),
        ] {
            let e = Files::new()
                .input("--config", Some(&input))
                .output("--out", Some(out))
                .check()
                .unwrap_err()
                .to_string();
            assert!(e.contains("--out") && e.contains(flag), "{e}");
        }
        let a = d.path().join("a");
        let e = Files::new()
            .output("--out", Some(&a))
            .output("--summary", Some(&d.path().join("./a")))
            .check()
            .unwrap_err()
            .to_string();
        assert!(e.contains("--summary") && e.contains("--out"), "{e}");
        let e = Files::new()
            .input_folder("--parts", d.path())
            .output("--out", Some(&d.path().join("manifest.json")))
            .check()
            .unwrap_err()
            .to_string();
        assert!(e.contains("inside the folder --parts"), "{e}");
        for bad in [Path::new("-"), d.path(), Path::new("/dev/null")] {
            let e = Files::new().output("--out", Some(bad)).check().unwrap_err();
            assert!(e.is_input_error(), "{bad:?}");
        }
    }
}
