//! The command line and the Python call that reproduce a view's CSV
//! byte for byte: from the downloaded robot file, and, where the robot is
//! a shipped one with a few settings changed, from that robot with `--set`.

use super::{MAP_FILE, ROBOT_FILE, Reproduction, View};
use crate::beam::BeamModel;
use crate::data::setting::SETTINGS;
use crate::error::Result;
use crate::robot::Robot;
use serde_json::Value;

/// Most `--set` settings a reproducing command line carries.
const MAX_SETTINGS: usize = 6;

impl View {
    /// The command line and the Python call that compute this view's CSV
    /// ([`super::Export::Csv`]) again, reading the robot file of
    /// [`super::Export::Robot`] saved as [`ROBOT_FILE`].
    ///
    /// # Errors
    /// A view the sweep refuses ([`View::spec`]).
    pub fn reproduce(&self) -> Result<Reproduction> {
        // Only a view the sweep accepts is reproduced, its grid as one word.
        let robot = self.spec()?.robot;
        let word = |text: &str| text.split_whitespace().collect::<String>();
        let (ratio, freq) = (word(&self.ratio), word(&self.freq));
        let beam = match self.beam {
            BeamModel::TimoshenkoRayleigh => String::new(),
            b => format!(" --beam {}", b.name()),
        };
        let grid = format!("--ratio {ratio} --freq {freq}");
        let command = format!("twotail sweep --config {ROBOT_FILE} {grid}{beam} --out {MAP_FILE}");
        let command_with_set = closest_shipped(&robot).map(|(name, sets)| {
            let sets: String = sets.iter().map(|s| format!(" --set {s}")).collect();
            format!("twotail sweep --config {name}{sets} {grid}{beam} --out {MAP_FILE}")
        });
        let py_beam = match self.beam {
            BeamModel::TimoshenkoRayleigh => String::new(),
            b => format!(", beam=\"{}\"", b.name()),
        };
        let python = format!(
            "twotail.sweep(ratio=\"{ratio}\", freq=\"{freq}\", robot=\"{ROBOT_FILE}\"{py_beam})"
        );
        Ok(Reproduction {
            command,
            command_with_set,
            python,
        })
    }
}

/// The shipped robot that `robot` differs least from (the ratio, which a
/// sweep replaces, and the free-text provenance aside) and the `--set`
/// settings that make it `robot`, checked by applying them; `None` if
/// every shipped robot needs more than [`MAX_SETTINGS`].
fn closest_shipped(robot: &Robot) -> Option<(&'static str, Vec<String>)> {
    let mine = serde_json::to_value(robot).ok()?;
    let mut best: Option<(&'static str, Vec<String>)> = None;
    for name in crate::data::robots::names() {
        let Ok(shipped) = crate::data::robots::named(name) else {
            continue;
        };
        let Ok(theirs) = serde_json::to_value(&shipped) else {
            continue;
        };
        let sets = differences(&theirs, &mine);
        let fewer = best.as_ref().is_none_or(|(_, b)| sets.len() < b.len());
        if sets.len() <= MAX_SETTINGS && fewer && reproduces(&shipped, &sets, robot) {
            best = Some((name, sets));
        }
    }
    best
}

/// `NAME=VALUE` for every setting (the ratio aside) whose value in `to`
/// differs from that in `from`.
fn differences(from: &Value, to: &Value) -> Vec<String> {
    let at = |doc: &Value, path: &str| -> Option<Value> {
        let (section, key) = path.split_once('.')?;
        doc.get(section)?.get(key).cloned().filter(|v| !v.is_null())
    };
    SETTINGS
        .iter()
        .filter(|p| **p != "tails.ratio")
        .filter_map(|p| {
            let (a, b) = (at(from, p), at(to, p));
            (a != b).then(|| format!("{p}={}", value_text(b.as_ref())))
        })
        .collect()
}

/// A setting's value as `--set` takes it: a number in its shortest exact
/// form, `LOW,HIGH` for the band, `none` for a setting left out.
fn value_text(v: Option<&Value>) -> String {
    match v {
        None => "none".into(),
        Some(Value::Array(items)) => items
            .iter()
            .map(Value::to_string)
            .collect::<Vec<_>>()
            .join(","),
        Some(v) => v.to_string(),
    }
}

/// True if `sets` applied to `shipped` give `robot` (the ratio and the
/// provenance aside).
fn reproduces(shipped: &Robot, sets: &[String], robot: &Robot) -> bool {
    let taken = [("tails.ratio", "--ratio")];
    let Ok(mut made) = crate::data::setting::apply(shipped, "--set", sets, &taken) else {
        return false;
    };
    made.tails.ratio = robot.tails.ratio;
    made.provenance.clone_from(&robot.provenance);
    made == *robot
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shipped_robot_with_two_changes_is_reproduced_with_two_sets() {
        let mut view = View::shipped("figure5").unwrap();
        view.robot["tails"]["radius_um"] = 2.5.into();
        view.robot["fluid"]["wall_distance_um"] = 300.0.into();
        view.robot["tails"]["ratio"] = 1.7.into();
        let r = view.reproduce().unwrap();
        assert_eq!(
            r.command_with_set.as_deref(),
            Some(
                "twotail sweep --config figure5 --set tails.radius_um=2.5 --set fluid.wall_distance_um=300.0 --ratio 1:2:101 --freq 1:20:191 --out map.csv"
            ),
            "{r:?}"
        );
        assert_eq!(
            r.command,
            "twotail sweep --config robot.json --ratio 1:2:101 --freq 1:20:191 --out map.csv"
        );
    }

    #[test]
    fn only_a_valid_grid_is_reproduced_and_as_one_word() {
        let mut view = View::shipped("figure2a").unwrap();
        view.ratio = "1.2, 1.5".into();
        let r = view.reproduce().unwrap();
        assert!(
            r.command.contains("--ratio 1.2,1.5 --freq"),
            "{}",
            r.command
        );
        assert!(r.python.contains("ratio=\"1.2,1.5\""), "{}", r.python);
        view.ratio = "$(touch /tmp/x)".into();
        assert_eq!(view.reproduce().unwrap_err().setting(), Some("ratio"));
    }

    #[test]
    fn a_shipped_robot_is_named_without_sets_and_the_beam_is_carried() {
        let mut view = View::shipped("figure2a").unwrap();
        view.beam = BeamModel::EulerBernoulli;
        let r = view.reproduce().unwrap();
        let set = r.command_with_set.unwrap();
        assert!(
            set.starts_with("twotail sweep --config figure2a --ratio"),
            "{set}"
        );
        assert!(set.contains("--beam euler-bernoulli"), "{set}");
        assert!(
            r.python
                .ends_with("robot=\"robot.json\", beam=\"euler-bernoulli\")"),
            "{}",
            r.python
        );
    }
}
