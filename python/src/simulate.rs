//! One robot in the time domain: `twotail simulate`.

use crate::call::compute;
use crate::convert::{to_py, to_python};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use twotail::magnet::schedule::DriveSchedule;
use twotail::study::simulate::{SimulateFiles, SimulateRequest};

/// A schedule: a CSV file (`duration_s,frequency_hz,omega_z_rad`) or rows
/// of those three numbers.
fn schedule(value: &Bound<'_, PyAny>) -> PyResult<DriveSchedule> {
    if let Ok(path) = value.extract::<PathBuf>() {
        return DriveSchedule::from_csv(&path).map_err(to_py);
    }
    let expected = "schedule: expected a CSV path or rows (duration_s, frequency_hz, omega_z_rad)";
    let rows = crate::convert::rows3(value, expected)?;
    DriveSchedule::from_rows(&rows).map_err(to_py)
}

/// One robot in the time domain, as `twotail simulate`: the summary's
/// numbers (`mean_velocity_um_s`, `periodic_error_um_s`, ..., or per
/// segment of a schedule) and the trajectory `time_s`, `x_um`, `y_um`,
/// `head_angle_rad` as numpy arrays, at every accepted step.
///
/// The trajectory is the head centre and the body axis's angle from +x
/// in the coils' lab frame, as `twotail simulate --out` writes it (the
/// guide's "Simulate" section).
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
        coils: crate::convert::coil_source(coils, layout, winding)?,
    };
    let sim = request.simulation().map_err(to_py)?;
    let done = compute(py, None, move || {
        request.run(&sim, &SimulateFiles::default())
    })?;
    let out = to_python(py, &done.summary)?.cast_into::<PyDict>()?;
    let trajectory = twotail::study::simulate::trajectory_columns(done.trajectory());
    out.update(crate::convert::arrays(py, &trajectory)?.as_mapping())?;
    Ok(out)
}
