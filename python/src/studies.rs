//! Calibration, uncertainty and inverse design: `twotail fit`,
//! `uncertainty` and `design reversal`, returning what their JSON holds.

use crate::call::compute;
use crate::convert::{from_json, model, robot, to_py};
use crate::grids::document;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use twotail::data::geometry::Geometry;
use twotail::data::parameter::Parameter;
use twotail::run::JobSpec;
use twotail::run::monte_carlo_request::McRequest;
use twotail::study::design::ReversalTarget;
use twotail::study::fit::{FitAsk, FitFiles, SdMeaning};

/// A list argument: a string or a sequence of strings; `None` for none.
fn strings(name: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    match value.filter(|v| !v.is_none()) {
        None => Ok(Vec::new()),
        Some(v) if v.is_instance_of::<PyString>() => Ok(vec![v.extract()?]),
        Some(v) => v.extract().map_err(|_| {
            PyTypeError::new_err(format!("{name}: expected a string or a list of strings"))
        }),
    }
}

/// A comma-separated list argument as the library takes it (the command
/// line's text): a string, or strings joined by commas; `None` for `default`.
fn list_text(name: &str, value: Option<&Bound<'_, PyAny>>, default: &str) -> PyResult<String> {
    let items = Some(strings(name, value)?).filter(|i| !i.is_empty());
    Ok(items.map_or_else(|| default.into(), |i| i.join(",")))
}

/// The bounds of `fit(bounds=...)`, `{name: (lower, upper)}`, in the dict's
/// order.
fn fit_bounds(bounds: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(Parameter, f64, f64)>> {
    let pairs = bounds.into_iter().flat_map(|b| b.iter());
    let bound = |(k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>)| {
        let name: String = k.extract()?;
        let at = format!("bounds[{name:?}]");
        match crate::convert::numbers(&at, &v)?[..] {
            [lo, hi] => twotail::study::fit::bound("bounds", &name, lo, hi).map_err(to_py),
            _ => Err(PyTypeError::new_err(format!(
                "{at}: expected (lower, upper)"
            ))),
        }
    };
    pairs.map(bound).collect()
}

/// Calibrates robot parameters to measurements, as `twotail fit`: the
/// content of `fit.json` (the best hypothesis, every hypothesis under
/// `hypotheses`, statistics, leave-one-out), plus `fitted_robot`, the best
/// hypothesis's robot as a robot-file dict (`fit --robot-out`).
///
/// `reversals`, `speeds`: CSV paths (default, neither given: the paper's
/// Figure 6); `speeds_robot` the speeds' own robot for a joint fit; `fit`
/// the parameters (default `"radius_um"`, or a list); `bounds` a dict
/// `{name: (lower, upper)}`; `geometry` one or more of fixed-short (the
/// default), fixed-long, fixed-total, explicit; `sd` `spread` or `mean`;
/// `leave_one_out` one refit per observation.
#[pyfunction]
#[pyo3(signature = (robot=None, reversals=None, speeds=None, speeds_robot=None, fit=None, bounds=None, geometry=None, sd="spread", model="steady", beam=None, segments=None, leave_one_out=true, threads=None))]
pub fn fit<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
    reversals: Option<PathBuf>,
    speeds: Option<PathBuf>,
    speeds_robot: Option<&Bound<'py, PyAny>>,
    fit: Option<&Bound<'py, PyAny>>,
    bounds: Option<&Bound<'py, PyDict>>,
    geometry: Option<&Bound<'py, PyAny>>,
    sd: &str,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    leave_one_out: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let d = FitAsk::default();
    let ask = FitAsk {
        reference: crate::convert::robot(robot)?,
        config: crate::convert::robot_label(robot),
        speed_robot: speeds_robot
            .filter(|r| !r.is_none())
            .map(|r| crate::convert::robot(Some(r)))
            .transpose()?,
        speeds_config: crate::convert::robot_label(speeds_robot),
        reversals,
        speeds,
        sd: SdMeaning::parse("sd", sd).map_err(to_py)?,
        model: self::model(model, beam, segments)?,
        fit: list_text("fit", fit, &d.fit)?,
        bounds: fit_bounds(bounds)?,
        geometry: list_text("geometry", geometry, &d.geometry)?,
        leave_one_out,
    };
    let (request, labels) = ask.request().map_err(to_py)?;
    let files = FitFiles {
        out: "fit.json".into(),
        ..FitFiles::default()
    };
    let (outputs, robot) = compute(py, threads, move || {
        let run = request.run(&|_| {})?;
        Ok((
            run.outputs(&request, &labels, &files)?,
            run.robot_file(&labels),
        ))
    })?;
    let out = document(py, &outputs, "fit.json")?;
    out.set_item("fitted_robot", from_json(py, &robot.to_json())?)?;
    Ok(out)
}

/// Propagates measurement spreads by Monte Carlo, as `twotail
/// uncertainty`: the content of `summary.json` (`produced_by`, `runs`),
/// plus `samples`, the columns of `samples.csv` as numpy arrays.
///
/// `vary`: uncertain parameters `"NAME=MEAN:SD"` or `"NAME=MEAN:SD:uniform"`
/// (a list); `groups`: `"paper"` (the Figure 6 groups) or a reversal CSV
/// path; with neither, the paper's own spreads on the Figure 6 groups.
/// `speed_at`: frequencies (Hz) at which to report the speed.
#[pyfunction]
#[pyo3(signature = (vary=None, groups=None, robot=None, geometry="fixed-short", samples=2000, seed=1, speed_at=None, bins=40, model="steady", beam=None, segments=None, threads=None))]
pub fn uncertainty<'py>(
    py: Python<'py>,
    vary: Option<&Bound<'py, PyAny>>,
    groups: Option<String>,
    robot: Option<&Bound<'py, PyAny>>,
    geometry: &str,
    samples: usize,
    seed: u64,
    speed_at: Option<&Bound<'py, PyAny>>,
    bins: usize,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let speed_at = speed_at.filter(|v| !v.is_none());
    let grid = |v| crate::convert::grid("speed_at", Some(v), "", &twotail::domain::FREQUENCY_HZ);
    let frequencies = speed_at.map(grid).transpose()?;
    let request = McRequest {
        reference: crate::convert::robot(robot)?,
        config: crate::convert::robot_label(robot),
        model: self::model(model, beam, segments)?,
        geometry: Geometry::parse("geometry", geometry).map_err(to_py)?,
        vary: strings("vary", vary)?,
        groups,
        samples,
        seed,
        frequencies: frequencies.map_or_else(Vec::new, |g| g.values().to_vec()),
        bins,
        ..McRequest::default()
    };
    let (spec, _) = request.spec().map_err(to_py)?;
    crate::grids::job_result(py, JobSpec::MonteCarlo(spec), threads)
}

/// The length ratio that puts the reversal at `target_hz`, with its
/// sensitivities, as `twotail design reversal`: the content of
/// `design_reversal.json`. `geometry`: what stays fixed as the ratio
/// changes; `max_ratio`: the largest ratio searched, in (1.02, 100].
#[pyfunction]
#[pyo3(signature = (target_hz, robot=None, geometry="fixed-short", max_ratio=3.0, model="steady", beam=None, segments=None, threads=None))]
pub fn design_reversal<'py>(
    py: Python<'py>,
    target_hz: f64,
    robot: Option<&Bound<'py, PyAny>>,
    geometry: &str,
    max_ratio: f64,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let target = ReversalTarget::new(
        self::robot(robot)?,
        Geometry::parse("geometry", geometry).map_err(to_py)?,
        self::model(model, beam, segments)?,
        (target_hz, max_ratio),
        crate::convert::robot_label(robot),
    );
    target.validate().map_err(to_py)?;
    let files = compute(py, threads, move || {
        let designs = target.designs()?;
        target.outputs(&designs, Path::new("design"))
    })?;
    document(py, &files, "design_reversal.json")
}
