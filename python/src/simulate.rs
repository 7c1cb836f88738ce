//! One robot in the time domain: `twotail simulate`.

use crate::call::compute;
use crate::convert::{Kw, to_py, to_python};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use twotail::magnet::schedule::DriveSchedule;
use twotail::study::simulate::{SimulateFiles, SimulateRequest};

/// A schedule: a CSV file or rows `(duration_s, frequency_hz, omega_z_rad)`.
#[derive(FromPyObject)]
pub enum Schedule {
    File(PathBuf),
    Rows(Vec<[f64; 3]>),
}

/// One robot in the time domain, as `twotail simulate`: the summary's
/// numbers and the trajectory's columns as numpy arrays.
pub fn simulate<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyAny>> {
    let schedule = match kw.get::<Schedule>("schedule")? {
        Some(Schedule::File(path)) => Some(DriveSchedule::from_csv(&path)),
        Some(Schedule::Rows(rows)) => Some(DriveSchedule::from_rows(&rows)),
        None => None,
    };
    let ratio = kw.get("ratio")?;
    let taken = [("tails.ratio", "ratio")];
    let request = SimulateRequest {
        robot: kw.robot(if ratio.is_some() { &taken } else { &[] })?.0,
        ratio,
        frequency_hz: kw.get("freq")?,
        schedule: schedule.transpose().map_err(to_py)?,
        periods: kw.get("periods")?,
        segments: kw.get("segments")?,
        rel_tol: kw.get("rel_tol")?,
        drive: kw.parsed("drive", Default::default())?,
        coils: kw.coil_source()?,
    };
    let sim = request.simulation().map_err(to_py)?;
    let done = compute(py, kw, move |_| {
        request.run(&sim, &SimulateFiles::default())
    })?;
    let out = to_python(py, &done.summary)?.cast_into::<PyDict>()?;
    let trajectory = twotail::study::simulate::trajectory_columns(done.trajectory());
    out.update(crate::convert::arrays(py, &trajectory)?.as_mapping())?;
    Ok(out.into_any())
}
