//! The robots shipped with the crate, by name: the files of `data/robots`,
//! embedded in the library so that they are found from any directory.

use crate::error::{Error, Result};
use crate::robot::Robot;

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
    fn an_unknown_name_lists_the_known_ones() {
        let e = named("figure9").unwrap_err();
        assert!(e.is_input_error());
        assert!(e.to_string().contains("figure2a, figure4, figure5"), "{e}");
    }
}
