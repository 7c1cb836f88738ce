//! Calibration, uncertainty and inverse design: `twotail fit`,
//! `uncertainty` and `design reversal`, returning what their JSON holds.

use crate::call::compute;
use crate::convert::{columns, from_json, model, robot, to_py};
use pyo3::exceptions::{PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::{Path, PathBuf};
use twotail::data::geometry::Geometry;
use twotail::data::parameter::Parameter;
use twotail::fs::Outputs;
use twotail::run::JobSpec;
use twotail::run::monte_carlo::MonteCarloSpec;
use twotail::run::monte_carlo_request::McRequest;
use twotail::run::steer::SteerSpec;
use twotail::study::design::ReversalTarget;
use twotail::study::fit::{FitAsk, FitFiles, SdMeaning};
use twotail::study::predict::Predictor;

/// A list argument: a comma-separated string or a sequence of strings,
/// as the command line's comma-separated text; `None` for `default`.
fn list_text(name: &str, value: Option<&Bound<'_, PyAny>>, default: &str) -> PyResult<String> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(default.into());
    };
    if value.is_instance_of::<PyString>() {
        return value.extract();
    }
    let items: Vec<String> = value.extract().map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected a string or a list of strings"))
    })?;
    Ok(items.join(","))
}

/// A member of a study's outputs, as text (the library writes UTF-8).
fn member<'a>(files: &'a twotail::fs::Outputs, name: &str) -> PyResult<&'a str> {
    files
        .text(name)
        .ok_or_else(|| PyRuntimeError::new_err(format!("the study gave no {name}")))
}

/// The bounds of `fit(bounds=...)`, `{name: (lower, upper)}`, in the dict's
/// order.
fn fit_bounds(bounds: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(Parameter, f64, f64)>> {
    let mut bound_list = Vec::new();
    for (k, v) in bounds.into_iter().flat_map(|b| b.iter()) {
        let name: String = k.extract()?;
        let pair = crate::convert::numbers(&format!("bounds[{name:?}]"), &v)?;
        let [lo, hi] = pair[..] else {
            return Err(PyTypeError::new_err(format!(
                "bounds[{name:?}]: expected (lower, upper)"
            )));
        };
        bound_list.push(twotail::study::fit::bound("bounds", &name, lo, hi).map_err(to_py)?);
    }
    Ok(bound_list)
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
#[allow(clippy::too_many_arguments)]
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
        robot: Some("robot.json".into()),
        ..FitFiles::default()
    };
    let outputs = compute(py, threads, move || {
        request.run(&|_| {})?.outputs(&request, &labels, &files)
    })?;
    let out = from_json(py, member(&outputs, "fit.json")?)?;
    out.set_item(
        "fitted_robot",
        from_json(py, member(&outputs, "robot.json")?)?,
    )?;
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
#[allow(clippy::too_many_arguments)]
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
    let vary_text: Vec<String> = match vary.filter(|v| !v.is_none()) {
        None => Vec::new(),
        Some(v) if v.is_instance_of::<PyString>() => vec![v.extract()?],
        Some(v) => v.extract().map_err(|_| {
            PyTypeError::new_err("vary: expected a string NAME=MEAN:SD or a list of them")
        })?,
    };
    let frequencies = match speed_at.filter(|v| !v.is_none()) {
        Some(v) => crate::convert::grid("speed_at", Some(v), "", &twotail::domain::FREQUENCY_HZ)?
            .values()
            .to_vec(),
        None => Vec::new(),
    };
    let request = McRequest {
        reference: crate::convert::robot(robot)?,
        config: crate::convert::robot_label(robot),
        model: self::model(model, beam, segments)?,
        geometry: Geometry::parse("geometry", geometry).map_err(to_py)?,
        vary: vary_text,
        groups,
        samples,
        seed,
        frequencies,
        bins,
        ..McRequest::default()
    };
    let (spec, _) = request.spec().map_err(to_py)?;
    monte_carlo(py, spec, threads)
}

/// Runs `job` whole, in memory: its files ([`twotail::run::finished`]; no
/// pictures, the module draws none).
fn job_files(py: Python<'_>, job: JobSpec, threads: Option<usize>) -> PyResult<Outputs> {
    job.validate().map_err(to_py)?;
    // Computed and assembled off the GIL, interruptibly.
    compute(py, threads, move || {
        let options = twotail::run::ComputeOptions::default();
        let (output, manifest) = twotail::run::compute(&job, &options)?;
        let timing = twotail::run::Timing {
            elapsed_s: 0.0,
            threads: 1,
        };
        let done = twotail::run::finished(&job, &output, &manifest, Path::new(""), timing)?;
        Ok(done.outputs)
    })
}

/// Runs a Monte Carlo whole: `summary.json` with `samples` (the columns
/// of `samples.csv`).
pub fn monte_carlo<'py>(
    py: Python<'py>,
    spec: MonteCarloSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let files = job_files(py, JobSpec::MonteCarlo(spec), threads)?;
    let doc = from_json(py, member(&files, "summary.json")?)?;
    let samples = member(&files, "samples.csv")?.as_bytes();
    doc.set_item("samples", columns(py, samples)?)?;
    Ok(doc)
}

/// Runs a steering search whole: the content of `design_steering.json`.
pub fn steer<'py>(
    py: Python<'py>,
    spec: SteerSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let files = job_files(py, JobSpec::Steer(spec), threads)?;
    from_json(py, member(&files, "design_steering.json")?)
}

/// The length ratio that puts the reversal at `target_hz`, with its
/// sensitivities, as `twotail design reversal`: the content of
/// `design_reversal.json`. `geometry`: what stays fixed as the ratio
/// changes; `max_ratio`: the largest ratio searched, in (1.02, 100].
#[pyfunction]
#[pyo3(signature = (target_hz, robot=None, geometry="fixed-short", max_ratio=3.0, model="steady", beam=None, segments=None, threads=None))]
#[allow(clippy::too_many_arguments)]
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
    let target = ReversalTarget {
        reference: self::robot(robot)?,
        geometry: Geometry::parse("geometry", geometry).map_err(to_py)?,
        predictor: Predictor::new(self::model(model, beam, segments)?),
        target_hz,
        max_ratio,
        picture_format: Default::default(),
        picture_size: Default::default(),
        labels: twotail::study::produced_by::ProducedBy::new(crate::convert::robot_label(robot)),
    };
    target.validate().map_err(to_py)?;
    let files = compute(py, threads, move || {
        let designs = target.designs()?;
        target.outputs(&designs, Path::new("design"))
    })?;
    from_json(py, member(&files, "design_reversal.json")?)
}
