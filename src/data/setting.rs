//! One robot-file setting changed without editing the file: `NAME=VALUE`,
//! as the command line's `--set` gives it (`--set
//! head.magnetic_moment_a_m2=8.34e-8`, `--set radius_um=2.5`).
//!
//! `NAME` is the setting's path in the robot file (`tails.radius_um`,
//! `fluid.density_kg_m3`) or its last part alone where that names one
//! setting only (`radius_um`, the flat names of `--fit` and `--vary`;
//! `density_kg_m3` is both the tails' and the fluid's, so it needs its
//! section). `VALUE` is a number; `drive.band_hz` takes two, `LOW,HIGH`;
//! the optional `tails.long_radius_um` and `fluid.wall_distance_um` take
//! `none` to leave them out (the long tail as thick as the short one, no
//! wall).
//!
//! A setting writes that field of the file and nothing else: the robot is
//! then read and validated as the edited file would be
//! ([`Robot::from_json`]), so `--set tails.radius_um=3` on a robot with two
//! radii leaves the long one as it is (a fit of `radius_um` scales both,
//! [`crate::data::parameter::Parameter::set`]).

use crate::error::{Error, Result};
use crate::robot::Robot;
use serde_json::Value;

/// Every setting a robot file has, by its path in the file (the free-text
/// `provenance` aside).
pub const SETTINGS: [&str; 16] = [
    "head.major_diameter_um",
    "head.minor_diameter_um",
    "head.magnetic_moment_a_m2",
    "tails.short_length_um",
    "tails.ratio",
    "tails.radius_um",
    "tails.long_radius_um",
    "tails.youngs_modulus_pa",
    "tails.poisson_ratio",
    "tails.density_kg_m3",
    "fluid.viscosity_pa_s",
    "fluid.density_kg_m3",
    "fluid.wall_distance_um",
    "drive.field_mt",
    "drive.swing_rad",
    "drive.band_hz",
];

/// The settings a robot file may leave out, which `none` removes.
const OPTIONAL: [&str; 2] = crate::robot::OPTIONAL_SETTINGS;

/// True for a setting a robot file may leave out (`none` removes it).
pub fn is_optional(path: &str) -> bool {
    OPTIONAL.contains(&path)
}

/// One `NAME=VALUE`, parsed: the setting's path and its new value.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The setting's path in the robot file ([`SETTINGS`]).
    pub path: &'static str,
    /// The value as the file would hold it (`None` leaves it out).
    pub value: Option<Value>,
    /// `NAME=VALUE` as given, for errors and records.
    pub given: String,
}

/// The path of the setting `name`: a path of [`SETTINGS`], or the last
/// part of exactly one of them.
///
/// # Errors
/// [`Error::InvalidInput`] of `flag` for an unknown name (listing the
/// settings) or a flat name two sections share (naming both).
pub fn path_of(flag: &str, name: &str) -> Result<&'static str> {
    if let Some(path) = SETTINGS.iter().find(|p| **p == name) {
        return Ok(path);
    }
    let leaf = |p: &&'static str| p.rsplit_once('.').is_some_and(|(_, l)| l == name);
    let found: Vec<&'static str> = SETTINGS.into_iter().filter(leaf).collect();
    match found.as_slice() {
        [one] => Ok(one),
        [] => Err(Error::input(
            flag,
            format!(
                "no robot-file setting is named '{name}': the settings are {}",
                SETTINGS.join(", ")
            ),
        )),
        many => Err(Error::input(
            flag,
            format!("'{name}' is ambiguous: say which, {}", many.join(" or ")),
        )),
    }
}

impl Assignment {
    /// Parses `NAME=VALUE` ([`path_of`] for the name; the module's doc for
    /// the values).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] of `flag` naming what is wrong: no `=`, an
    /// unknown or ambiguous name, a value that is not a finite number (or
    /// two for `drive.band_hz`).
    pub fn parse(flag: &str, given: &str) -> Result<Assignment> {
        let Some((name, text)) = given.split_once('=') else {
            return Err(Error::input(
                flag,
                format!("'{given}' is not NAME=VALUE (for example tails.radius_um=2.5)"),
            ));
        };
        let path = path_of(flag, name.trim())?;
        let text = text.trim();
        let value = if OPTIONAL.contains(&path) && text == "none" {
            None
        } else if path == "drive.band_hz" {
            let parts: Vec<&str> = text.split(',').collect();
            let numbers: Result<Vec<Value>> = parts.iter().map(|t| number(flag, path, t)).collect();
            match numbers? {
                pair if pair.len() == 2 => Some(Value::Array(pair)),
                other => return Err(band_error(flag, other.len())),
            }
        } else {
            Some(number(flag, path, text)?)
        };
        Ok(Assignment {
            path,
            value,
            given: format!("{path}={text}"),
        })
    }
}

/// `drive.band_hz` given `n` numbers instead of two.
fn band_error(flag: &str, n: usize) -> Error {
    Error::input(
        format!("{flag} drive.band_hz"),
        format!("expected two numbers LOW,HIGH in Hz (for example 1,30), got {n}"),
    )
}

/// `text` as a finite number for the setting `path`.
fn number(flag: &str, path: &str, text: &str) -> Result<Value> {
    let what = if OPTIONAL.contains(&path) {
        "a finite number, or none to leave it out"
    } else {
        "a finite number"
    };
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .and_then(serde_json::Number::from_f64)
        .map(Value::Number)
        .ok_or_else(|| Error::input(format!("{flag} {path}"), format!("'{text}' is not {what}")))
}

/// `robot` with the settings `given` (each `NAME=VALUE`, in order) written
/// into its file and read back as that file would be: every field
/// validated ([`Robot::from_json`]).
///
/// `taken` lists the settings the command sets itself, each with what
/// sets it (`("tails.ratio", "--ratio")`): a setting there is refused,
/// so that no value is given twice. A setting given twice is refused too.
///
/// # Errors
/// [`Error::InvalidInput`] of `flag` for a malformed, repeated or taken
/// setting ([`Assignment::parse`]); the robot's own validation error when
/// the edited robot is out of range, named `flag NAME` when it is the
/// setting given, and with the settings given when it is another field
/// (a thicker tail can make the short one too short to be slender).
pub fn apply(robot: &Robot, flag: &str, given: &[String], taken: &[(&str, &str)]) -> Result<Robot> {
    if given.is_empty() {
        return Ok(robot.clone());
    }
    let assignments = parse_all(flag, given, taken)?;
    let mut file: Value =
        serde_json::to_value(robot).map_err(|e| Error::input(flag, e.to_string()))?;
    for a in &assignments {
        let (section, key) = a.path.split_once('.').unwrap_or(("", a.path));
        if let Some(fields) = file.get_mut(section).and_then(Value::as_object_mut) {
            match &a.value {
                Some(v) => fields.insert(key.to_string(), v.clone()),
                None => fields.remove(key),
            };
        }
    }
    Robot::from_json(&file.to_string()).map_err(|e| blame(e, flag, &assignments))
}

/// Parses every setting of `given`, refusing repeats and `taken` ones.
fn parse_all(flag: &str, given: &[String], taken: &[(&str, &str)]) -> Result<Vec<Assignment>> {
    let mut assignments: Vec<Assignment> = Vec::with_capacity(given.len());
    for text in given {
        let a = Assignment::parse(flag, text)?;
        if let Some((_, by)) = taken.iter().find(|(path, _)| *path == a.path) {
            return Err(Error::input(
                format!("{flag} {}", a.path),
                format!("this command sets it from {by}; {flag} cannot change it"),
            ));
        }
        if assignments.iter().any(|b| b.path == a.path) {
            return Err(Error::input(
                format!("{flag} {}", a.path),
                "is given twice: give each setting once".to_string(),
            ));
        }
        assignments.push(a);
    }
    Ok(assignments)
}

/// The edited robot's validation error, named after the setting given
/// (`--set tails.radius_um`) or, when another field fails, with the
/// settings that led there.
fn blame(e: Error, flag: &str, assignments: &[Assignment]) -> Error {
    let given = || {
        let all: Vec<&str> = assignments.iter().map(|a| a.given.as_str()).collect();
        format!("{flag} {}", all.join(" "))
    };
    let own = |name: &str| {
        let field = name.split('[').next().unwrap_or(name);
        assignments.iter().any(|a| a.path == field)
    };
    match e {
        Error::InvalidParameter {
            name,
            value,
            expected,
        } => {
            let name = if own(&name) {
                format!("{flag} {name}")
            } else {
                format!("{name} (with {})", given())
            };
            Error::InvalidParameter {
                name,
                value,
                expected,
            }
        }
        Error::InvalidInput { message, .. } => Error::input(given(), message),
        other => other,
    }
}

/// The settings `given` as the outputs record them, after the robot's
/// label: `figure5 (shipped) with head.magnetic_moment_a_m2=8.34e-8`.
/// `None` for the default robot with nothing set.
pub fn label(robot: Option<String>, given: &[String]) -> Option<String> {
    if given.is_empty() {
        return robot;
    }
    let base = robot.unwrap_or_else(|| "figure2a (shipped, default)".to_string());
    let sets: Vec<String> = given
        .iter()
        .map(|g| Assignment::parse("", g).map_or_else(|_| g.clone(), |a| a.given))
        .collect();
    Some(format!("{base} with {}", sets.join(" ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_settings_are_the_keys_of_a_full_robot_file() {
        let mut robot = Robot::default();
        robot.tails.long_radius_um = Some(2.0);
        robot.fluid.wall_distance_um = Some(100.0);
        let file = serde_json::to_value(&robot).unwrap();
        let mut keys = Vec::new();
        for (section, fields) in file.as_object().unwrap() {
            for key in fields.as_object().map(|o| o.keys()).into_iter().flatten() {
                keys.push(format!("{section}.{key}"));
            }
        }
        keys.sort();
        let mut settings: Vec<String> = SETTINGS.iter().map(|s| s.to_string()).collect();
        settings.sort();
        assert_eq!(keys, settings);
    }

    #[test]
    fn flat_names_find_their_section_and_a_shared_one_is_refused() {
        assert_eq!(path_of("--set", "radius_um").unwrap(), "tails.radius_um");
        assert_eq!(
            path_of("--set", "fluid.density_kg_m3").unwrap(),
            "fluid.density_kg_m3"
        );
        let e = path_of("--set", "density_kg_m3").unwrap_err().to_string();
        assert!(
            e.contains("tails.density_kg_m3 or fluid.density_kg_m3"),
            "{e}"
        );
        let e = path_of("--set", "radius").unwrap_err().to_string();
        assert!(e.contains("no robot-file setting is named 'radius'"), "{e}");
    }

    #[test]
    fn a_setting_writes_its_field_and_nothing_else() {
        let robot = Robot::default();
        let set = |s: &[&str]| {
            let given: Vec<String> = s.iter().map(|g| g.to_string()).collect();
            apply(&robot, "--set", &given, &[])
        };
        let r = set(&["head.magnetic_moment_a_m2=8.34e-8", "band_hz=1,30"]).unwrap();
        assert_eq!(r.head.magnetic_moment_a_m2, 8.34e-8);
        assert_eq!(r.drive.band_hz, [1.0, 30.0]);
        let mut expected = robot.clone();
        expected.head.magnetic_moment_a_m2 = 8.34e-8;
        expected.drive.band_hz = [1.0, 30.0];
        assert_eq!(r, expected);
        let walled = set(&["wall_distance_um=60"]).unwrap();
        assert_eq!(walled.fluid.wall_distance_um, Some(60.0));
        let mut two = robot.clone();
        two.tails.long_radius_um = Some(1.6);
        let given = [
            "radius_um=2.6".to_string(),
            "long_radius_um=none".to_string(),
        ];
        let back = apply(&two, "--set", &given, &[]).unwrap();
        assert_eq!(
            (back.tails.radius_um, back.tails.long_radius_um),
            (2.6, None)
        );
    }

    #[test]
    fn bad_settings_are_refused_by_name_value_and_range() {
        let robot = Robot::default();
        let err = |s: &str, taken: &[(&str, &str)]| {
            apply(&robot, "--set", &[s.to_string()], taken)
                .unwrap_err()
                .to_string()
        };
        let e = err("tails.radius_um=-1", &[]);
        assert!(
            e.contains("--set tails.radius_um") && e.contains("-1"),
            "{e}"
        );
        let e = err("tails.radius_um=30", &[]);
        assert!(
            e.contains("tails.short_length_um (with --set tails.radius_um=30)"),
            "{e}"
        );
        let e = err("ratio=2", &[("tails.ratio", "--ratio")]);
        assert!(e.contains("sets it from --ratio; --set cannot"), "{e}");
        assert!(err("radius_um", &[]).contains("not NAME=VALUE"));
        assert!(err("radius_um=abc", &[]).contains("'abc' is not a finite number"));
        assert!(err("radius_um=1e400", &[]).contains("not a finite number"));
        assert!(err("radius_um=none", &[]).contains("not a finite number"));
        assert!(err("band_hz=1,2,3", &[]).contains("got 3"));
        let e = err("drive.band_hz=30,1", &[]);
        assert!(e.contains("--set drive.band_hz[1]"), "{e}");
        let twice = ["radius_um=2".to_string(), "tails.radius_um=3".to_string()];
        let e = apply(&robot, "--set", &twice, &[]).unwrap_err().to_string();
        assert!(e.contains("given twice"), "{e}");
    }

    #[test]
    fn the_label_records_what_was_set() {
        assert_eq!(label(None, &[]), None);
        let given = ["radius_um = 2.5".to_string()];
        assert_eq!(
            label(Some("figure5 (shipped)".into()), &given).unwrap(),
            "figure5 (shipped) with tails.radius_um=2.5"
        );
        assert_eq!(
            label(None, &given).unwrap(),
            "figure2a (shipped, default) with tails.radius_um=2.5"
        );
    }
}
