//! The robots shipped with the crate, by name: the files of `data/robots`,
//! embedded in the library so that they are found from any directory.

use crate::error::{Error, Result};
use crate::robot::Robot;
use std::path::Path;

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

/// The robot of a robot file at `path`, or, where no file is there, of the
/// shipped robot of that name: an existing file always wins. Neither is a
/// file error that names the shipped robots.
pub fn load(path: &Path) -> Result<Robot> {
    if path.exists() {
        return Robot::from_file(path);
    }
    match path.to_str().and_then(text) {
        Some(_) => named(path.to_str().unwrap_or_default()),
        None => Err(Error::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!(
                    "no such file, nor a shipped robot (the shipped robots are {})",
                    names().join(", ")
                ),
            ),
        }),
    }
}

/// The provenance line of the shipped robot `name` (its file's
/// `provenance`), or `None`.
pub fn provenance(name: &str) -> Option<String> {
    let value: serde_json::Value = serde_json::from_str(text(name)?).ok()?;
    value.get("provenance")?.as_str().map(str::to_string)
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
