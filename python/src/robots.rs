//! The robots: the default one, the shipped ones by name, and files.

use crate::convert::{from_json, to_py};
use pyo3::prelude::*;
use std::path::PathBuf;
use twotail::Robot;

/// The default robot (the paper's Figure 2a robot) as a dict, as a robot
/// file holds it: `head`, `tails`, `fluid`, `drive` (`named_robot("figure2a")`
/// is the same robot with its `provenance`).
#[pyfunction]
pub fn default_robot(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    from_json(py, &Robot::default().to_json())
}

/// The robot file at `path`, validated, as a dict.
#[pyfunction]
pub fn load_robot(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let robot = Robot::from_file(&path).map_err(to_py)?;
    from_json(py, &robot.to_json())
}

/// The names of the robots shipped with twotail (`figure2a`, the default,
/// `figure4`, `figure5`).
#[pyfunction]
pub fn robot_names() -> Vec<&'static str> {
    twotail::data::robots::names()
}

/// The shipped robot `name` as a dict (see `robot_names()`).
#[pyfunction]
pub fn named_robot<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let robot = twotail::data::robots::named(name).map_err(to_py)?;
    from_json(py, &robot.to_json())
}
