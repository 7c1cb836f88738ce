//! One robot in the time domain: `twotail simulate`.

use crate::call::compute;
use crate::convert::{from_json, to_py};
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use twotail::magnet::instant::CoilSource;
use twotail::magnet::schedule::DriveSchedule;
use twotail::study::simulate::{SimulateFiles, SimulateRequest};

/// A schedule: a CSV file (`duration_s,frequency_hz,omega_z_rad`) or rows
/// of those three numbers.
fn schedule(value: &Bound<'_, PyAny>) -> PyResult<DriveSchedule> {
    if let Ok(path) = value.extract::<PathBuf>() {
        return DriveSchedule::from_csv(&path).map_err(to_py);
    }
    let rows = crate::convert::rows3(value)?.ok_or_else(|| {
        PyValueError::new_err(
            "schedule: expected a CSV path or rows (duration_s, frequency_hz, omega_z_rad)",
        )
    })?;
    DriveSchedule::from_rows(&rows).map_err(to_py)
}

/// The trajectory `[t, x, y, theta]` (SI) as the CSV's columns.
fn trajectory<'py>(py: Python<'py>, out: &Bound<'py, PyDict>, t: &[[f64; 4]]) -> PyResult<()> {
    let column = |k: usize, scale: f64| -> Vec<f64> { t.iter().map(|p| p[k] * scale).collect() };
    out.set_item("time_s", PyArray1::from_vec(py, column(0, 1.0)))?;
    out.set_item("x_um", PyArray1::from_vec(py, column(1, 1e6)))?;
    out.set_item("y_um", PyArray1::from_vec(py, column(2, 1e6)))?;
    out.set_item("head_angle_rad", PyArray1::from_vec(py, column(3, 1.0)))?;
    Ok(())
}

/// One robot in the time domain, as `twotail simulate`: the summary's
/// numbers (`mean_velocity_um_s`, `periodic_error_um_s`, ..., or per
/// segment of a schedule) and the trajectory `time_s`, `x_um`, `y_um`,
/// `head_angle_rad` as numpy arrays, at every accepted step.
///
/// The trajectory is in the coils' lab frame (docs/model.md section 1):
/// the origin at the workspace centre, x along coils A and C, y along B
/// and D, angles counter-clockwise from +x. `x_um`, `y_um` are the head
/// centre; `head_angle_rad` is the angle from +x of the body's +x axis
/// (the magnetic moment, pointing to the short tail). The mean field is
/// along +y, so a run at `freq` starts along +y (the angle near pi/2, the
/// head shifted off the origin by its beat) and a positive mean velocity
/// carries it toward +y; a schedule row turns the heading to
/// pi/2 - omega_z_rad.
///
/// Either `freq` (Hz, in (0, 1e4]; run to the periodic state, or
/// `periods` periods) or `schedule` (a CSV path or rows `(duration_s,
/// frequency_hz, omega_z_rad)`). `ratio` overrides the robot's;
/// `segments` per tail and `rel_tol` of the integration (default the
/// time-domain model's own);
/// `drive` `ideal`, `coils` or `coils-taylor` with `coils` (a file) or
/// `layout`, and `winding`.
#[pyfunction]
#[pyo3(signature = (freq=None, robot=None, ratio=None, schedule=None, periods=None, segments=None, rel_tol=None, drive="ideal", coils=None, layout=None, winding=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    freq: Option<f64>,
    robot: Option<&Bound<'py, PyAny>>,
    ratio: Option<f64>,
    schedule: Option<&Bound<'py, PyAny>>,
    periods: Option<usize>,
    segments: Option<usize>,
    rel_tol: Option<f64>,
    drive: &str,
    coils: Option<PathBuf>,
    layout: Option<&str>,
    winding: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let request = SimulateRequest {
        robot: crate::convert::robot(robot)?,
        ratio,
        frequency_hz: freq,
        schedule: schedule.map(self::schedule).transpose()?,
        periods,
        segments,
        rel_tol,
        drive: drive.parse().map_err(to_py)?,
        coils: CoilSource {
            coils,
            layout: layout.map(str::parse).transpose().map_err(to_py)?,
            winding: winding.map(str::parse).transpose().map_err(to_py)?,
            drive: None,
        },
    };
    let sim = request.simulation().map_err(to_py)?;
    let done = compute(py, None, move || {
        request.run(&sim, &SimulateFiles::default())
    })?;
    let out = from_json(py, &done.summary.to_string())?.cast_into::<PyDict>()?;
    trajectory(py, &out, done.trajectory())?;
    Ok(out)
}
