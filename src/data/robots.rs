//! The robots shipped with the crate, by name: the files of `data/robots`,
//! embedded in the library so that they are found from any directory.
//!
//! Wherever a robot file is taken, a shipped robot's name is taken too
//! ([`resolve`]): an existing file of that name wins, so that a file
//! called `figure5` in the working directory is read as a file.

use crate::error::{Error, Result};
use crate::robot::Robot;
use std::path::{Path, PathBuf};

/// The shipped robots: name, file text.
const SHIPPED: [(&str, &str); 3] = [
    ("figure2a", include_str!("../../data/robots/figure2a.json")),
    ("figure4", include_str!("../../data/robots/figure4.json")),
    ("figure5", include_str!("../../data/robots/figure5.json")),
];

/// The names of the shipped robots (`figure2a`, the default robot, then
/// the others in order).
pub fn names() -> Vec<&'static str> {
    SHIPPED.iter().map(|(name, _)| *name).collect()
}

/// The robot file of the shipped robot `name`, as text, or `None`.
pub fn text(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// The shipped robot `name`, parsed and validated; an unknown name is an
/// input error listing the known ones.
pub fn named(name: &str) -> Result<Robot> {
    let text = text(name).ok_or_else(|| Error::InvalidInput {
        name: "robot".into(),
        message: format!(
            "no shipped robot is named {name:?}: the shipped robots are {}",
            names().join(", ")
        ),
    })?;
    Robot::from_json(text)
}

/// The robot that `path` names ([`resolve`]): a robot file, or a shipped
/// robot of that name. Neither is a file error (`NotFound`) quoting why.
pub fn load(path: &Path) -> Result<Robot> {
    match resolve("robot", path) {
        Ok(source) => source.robot(),
        Err(e) => Err(Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, e.to_string()),
        }),
    }
}

/// The provenance line of the shipped robot `name` (its file's
/// `provenance`), or `None`.
pub fn provenance(name: &str) -> Option<String> {
    let value: serde_json::Value = serde_json::from_str(text(name)?).ok()?;
    value.get("provenance")?.as_str().map(str::to_string)
}

/// Longest provenance summary [`listing`] prints, in characters.
const SUMMARY_CHARS: usize = 100;

/// The first sentence of `provenance`, cut at a word before
/// [`SUMMARY_CHARS`] characters.
fn summary(provenance: &str) -> String {
    let first = provenance
        .split_once(". ")
        .map_or(provenance, |(s, _)| s)
        .trim_end_matches('.');
    if first.chars().count() <= SUMMARY_CHARS {
        return format!("{first}.");
    }
    let cut: String = first.chars().take(SUMMARY_CHARS).collect();
    let word = cut.rsplit_once(' ').map_or(cut.as_str(), |(w, _)| w);
    format!("{}...", word.trim_end_matches([',', ':', ';']))
}

/// The shipped robots, one a line: name, whether it is the default
/// (`figure2a`), and the first sentence of its provenance.
pub fn listing() -> String {
    let width = names().iter().map(|n| n.len()).max().unwrap_or(0);
    let mut text = String::new();
    for name in names() {
        let tag = if name == "figure2a" { "(default) " } else { "" };
        let about = provenance(name).map_or(String::new(), |p| summary(&p));
        text.push_str(&format!("{name:width$}  {tag}{about}\n"));
    }
    text
}

/// Where a robot comes from: a robot file, or a robot shipped with the
/// crate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A robot file on the disk.
    File(PathBuf),
    /// The shipped robot of this name ([`names`]).
    Shipped(&'static str),
}

/// A robot setting's value as the outputs record it (`produced_by`): the
/// path as given, or `NAME (shipped)` when it names a shipped robot.
pub fn label_of(given: &Path) -> String {
    resolve("", given).map_or_else(|_| given.display().to_string(), |s| s.label())
}

/// A robot setting's value if it names a robot file that is there (not a
/// shipped robot, nor a path [`resolve`] refuses, with its own message):
/// an input file no output may replace.
pub fn file_of(given: Option<&Path>) -> Option<&Path> {
    given.filter(|p| matches!(resolve("", p), Ok(Source::File(_))))
}

/// The robot that `given` names, as given by `flag`: the file `given` if
/// anything but a folder is there (a regular file, or a pipe such as a
/// shell's `<(...)`), else the shipped robot of that name.
///
/// Anything else is an input error of `flag` that quotes the file's own
/// error and lists the shipped names; a name is the file name without
/// `.json` (`figure5`, not `figure5.json`), so a missing `figure5.json`
/// is refused with a hint rather than read as the shipped one: a path
/// stays a path.
pub fn resolve(flag: &str, given: &Path) -> Result<Source> {
    if given.exists() && !given.is_dir() {
        return Ok(Source::File(given.to_owned()));
    }
    if let Some(name) = given
        .to_str()
        .and_then(|s| names().into_iter().find(|n| *n == s))
    {
        return Ok(Source::Shipped(name));
    }
    let why = match std::fs::metadata(given) {
        Ok(_) => "a folder".to_string(),
        Err(e) => e.to_string(),
    };
    let hint = given
        .to_str()
        .and_then(|s| s.strip_suffix(".json"))
        .filter(|stem| text(stem).is_some())
        .map_or(String::new(), |stem| {
            format!(" (the shipped one is named without .json: {stem})")
        });
    Err(Error::InvalidInput {
        name: flag.into(),
        message: format!(
            "'{}' is neither a robot file ({why}) nor the name of a shipped robot: {}{hint}",
            given.display(),
            names().join(", ")
        ),
    })
}

/// The robot a command starts from, as its flags give it: a robot file or
/// a shipped robot's name ([`resolve`]; default: the paper's Figure 2a
/// robot), and settings of its file changed on top
/// ([`crate::data::setting`]).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct RobotChoice {
    /// A robot file or a shipped robot's name (each command's help says
    /// what the robot is to it).
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE|NAME"))]
    pub config: Option<PathBuf>,
    /// Settings of the robot file changed, each `NAME=VALUE`.
    #[cfg_attr(
        feature = "cli",
        arg(
            long = "set",
            value_name = "NAME=VALUE",
            help = "Change one setting of the robot file, NAME=VALUE (repeatable): its path in \
                    the file (tails.radius_um, fluid.density_kg_m3) or, where only one setting \
                    has it, its last part (radius_um); drive.band_hz=LOW,HIGH; \
                    long_radius_um or wall_distance_um =none leaves it out. Checked as the \
                    edited file would be (`twotail params --set ...` prints that file)"
        )
    )]
    pub set: Vec<String>,
}

impl RobotChoice {
    /// The robot: `config`'s (or the default one) with `set` written into
    /// its file, validated ([`crate::data::setting::apply`]). `taken`
    /// lists the settings the command sets with flags of its own, which
    /// `--set` may not give.
    ///
    /// # Errors
    /// The input errors of [`resolve`] (named `--config`) and of
    /// [`crate::data::setting::apply`] (named `--set`); the robot file's
    /// own errors.
    pub fn robot_except(&self, taken: &[(&str, &str)]) -> Result<Robot> {
        let robot = match &self.config {
            Some(given) => resolve("--config", given)?.robot()?,
            None => Robot::default(),
        };
        crate::data::setting::apply(&robot, "--set", &self.set, taken)
    }

    /// [`Self::robot_except`] with nothing taken.
    ///
    /// # Errors
    /// As [`Self::robot_except`].
    pub fn robot(&self) -> Result<Robot> {
        self.robot_except(&[])
    }

    /// What the outputs record as the robot (`produced_by`): the path as
    /// given or `NAME (shipped)`, and the settings changed
    /// ([`crate::data::setting::label`]); `None` for the default robot as
    /// it is.
    pub fn label(&self) -> Option<String> {
        let robot = self.config.as_deref().map(label_of);
        crate::data::setting::label(robot, &self.set)
    }

    /// The robot file, if `config` names one: an input no output may
    /// replace.
    pub fn file(&self) -> Option<&Path> {
        file_of(self.config.as_deref())
    }

    /// The command's files with the robot file as an input, given by
    /// `config`, their settings named by `names` (a face's flags).
    pub fn inputs(&self, names: fn(&str) -> String) -> crate::fs::files::Files {
        crate::fs::files::Files::new()
            .named_by(names)
            .input("config", self.file())
    }

    /// The robot's file text as `twotail params` prints it: a shipped
    /// robot's file as shipped, a file's robot as read (every field filled
    /// in), and with settings changed, the robot as changed.
    ///
    /// # Errors
    /// As [`Self::robot`].
    pub fn text(&self, flag: &str) -> Result<String> {
        let source = self
            .config
            .as_deref()
            .map(|g| resolve(flag, g))
            .transpose()?;
        if self.set.is_empty() {
            return source.map_or_else(|| Ok(Robot::default().to_json()), |s| s.text());
        }
        let robot = source.map_or_else(|| Ok(Robot::default()), |s| s.robot())?;
        Ok(crate::data::setting::apply(&robot, "--set", &self.set, &[])?.to_json())
    }
}

impl Source {
    /// The robot, read and validated.
    pub fn robot(&self) -> Result<Robot> {
        match self {
            Source::File(path) => Robot::from_file(path),
            Source::Shipped(name) => named(name),
        }
    }

    /// What the outputs record as its origin: the path as given, or
    /// `NAME (shipped)`.
    pub fn label(&self) -> String {
        match self {
            Source::File(path) => path.display().to_string(),
            Source::Shipped(name) => format!("{name} (shipped)"),
        }
    }

    /// The robot file to print for it: a shipped robot's file as shipped,
    /// or a file's robot as read (validated, every field filled in).
    pub fn text(&self) -> Result<String> {
        match self {
            Source::Shipped(name) => Ok(text(name).unwrap_or_default().trim_end().to_string()),
            Source::File(_) => Ok(self.robot()?.to_json()),
        }
    }

    /// The file, if it is one (an input that no output may replace).
    pub fn file(&self) -> Option<&Path> {
        match self {
            Source::File(path) => Some(path),
            Source::Shipped(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_summary_is_the_first_sentence_cut_at_a_word() {
        assert_eq!(summary("Short one. Then more."), "Short one.");
        let long = "word ".repeat(40);
        let s = summary(&long);
        assert!(
            s.ends_with("word...") && s.chars().count() <= SUMMARY_CHARS + 3,
            "{s}"
        );
    }

    #[test]
    fn every_shipped_robot_parses_and_has_a_provenance() {
        for name in names() {
            named(name).unwrap();
            assert!(provenance(name).is_some_and(|p| !p.is_empty()), "{name}");
        }
    }

    #[test]
    fn figure2a_is_the_default_robot() {
        let mut shipped = named("figure2a").unwrap();
        shipped.provenance = Robot::default().provenance;
        assert_eq!(shipped, Robot::default());
    }

    #[test]
    fn load_takes_a_file_first_then_a_name() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("figure5");
        let mut robot = named("figure4").unwrap();
        robot.provenance = "a file named figure5".into();
        std::fs::write(&file, robot.to_json()).unwrap();
        assert_eq!(load(&file).unwrap(), robot);
        let by_name = load(Path::new("figure5")).unwrap();
        assert_eq!(by_name, named("figure5").unwrap());
        let e = load(&dir.path().join("figure9")).unwrap_err();
        assert!(matches!(e, Error::Io { .. }), "{e}");
        assert!(e.to_string().contains("figure2a, figure4, figure5"), "{e}");
    }

    #[test]
    fn an_unknown_name_lists_the_known_ones() {
        let e = named("figure9").unwrap_err();
        assert!(e.is_input_error());
        assert!(e.to_string().contains("figure2a, figure4, figure5"), "{e}");
    }

    #[test]
    fn a_name_resolves_to_the_shipped_robot_and_an_existing_file_wins() {
        let shipped = resolve("--config", Path::new("figure5")).unwrap();
        assert_eq!(shipped, Source::Shipped("figure5"));
        assert_eq!(shipped.label(), "figure5 (shipped)");
        assert_eq!(shipped.file(), None);
        let d = tempfile::tempdir().unwrap();
        let file = d.path().join("figure5");
        std::fs::write(&file, Robot::default().to_json()).unwrap();
        let found = resolve("--config", &file).unwrap();
        assert_eq!(found, Source::File(file.clone()));
        assert_eq!(found.robot().unwrap(), Robot::default());
    }

    #[test]
    fn neither_a_file_nor_a_name_quotes_both() {
        let e = resolve("--config", Path::new("no/such/robot.json")).unwrap_err();
        assert!(e.is_input_error());
        let text = e.to_string();
        assert!(
            text.contains("--config") && text.contains("no/such/robot.json"),
            "{text}"
        );
        assert!(text.contains("figure2a, figure4, figure5"), "{text}");
        let e = resolve("--config", Path::new("figure5.json")).unwrap_err();
        assert!(e.to_string().contains("without .json: figure5"), "{e}");
    }
}
