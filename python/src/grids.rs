//! Sweeps and reversal searches over ratio x frequency, and any library
//! job, through the library's run layer.

use crate::call::compute;
use crate::convert::{arrays, from_json, grid, model, robot, to_json, to_py, to_python};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;
use twotail::domain::{FREQUENCY_HZ, RATIO};
use twotail::fs::Outputs;
use twotail::fs::table::Columns;
use twotail::run::JobSpec;
use twotail::run::sweep::SweepSpec;
use twotail::study::sweep::{DEFAULT_FREQUENCIES, DEFAULT_RATIOS};

/// The specification of a sweep or reversal search from the arguments.
fn spec(
    ratio: Option<&Bound<'_, PyAny>>,
    freq: Option<&Bound<'_, PyAny>>,
    robot_arg: Option<&Bound<'_, PyAny>>,
    (name, beam, segments): (&str, Option<&str>, Option<usize>),
) -> PyResult<SweepSpec> {
    let ratios = grid("ratio", ratio, DEFAULT_RATIOS, &RATIO)?;
    let freqs = grid("frequency_hz", freq, DEFAULT_FREQUENCIES, &FREQUENCY_HZ)?;
    let model = model(name, beam, segments)?;
    SweepSpec::new(robot(robot_arg)?, model, &ratios, &freqs).map_err(to_py)
}

/// What a whole study computed in memory gives Python.
enum Computed {
    /// A sweep's or reversal search's columns and manifest text.
    Table(Columns, String),
    /// A Monte Carlo's or steering search's files (no pictures).
    Files(Outputs),
}

/// Computes `job` whole, in memory, off the GIL and interruptibly
/// ([`compute`]): for a sweep or reversal search a dict of its `columns`
/// and `manifest`; for a Monte Carlo the document of `summary.json` with
/// `samples` (the columns of `samples.csv`); for a steering search the
/// document of `design_steering.json`.
pub fn job_result<'py>(
    py: Python<'py>,
    job: JobSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let result = compute(py, threads, move || {
        let (output, manifest) = twotail::run::compute(&job, &Default::default())?;
        if let Some(columns) = output.columns() {
            return Ok(Computed::Table(columns, manifest));
        }
        let untimed = twotail::run::Timing::default();
        let done = twotail::run::finished(&job, &output, &manifest, Path::new(""), untimed)?;
        Ok(Computed::Files(done.outputs))
    })?;
    match result {
        Computed::Table(columns, manifest) => {
            let out = PyDict::new(py);
            out.set_item("manifest", from_json(py, &manifest)?)?;
            out.set_item("columns", arrays(py, &columns)?)?;
            Ok(out.into_any())
        }
        Computed::Files(files) => match files.columns("samples.csv") {
            Some(samples) => {
                let doc = document(py, &files, "summary.json")?;
                doc.set_item("samples", arrays(py, samples)?)?;
                Ok(doc)
            }
            None => document(py, &files, "design_steering.json"),
        },
    }
}

/// The document of a study's JSON file `name`, as Python values.
pub fn document<'py>(py: Python<'py>, files: &Outputs, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let doc = files.document(name);
    let missing = || PyRuntimeError::new_err(format!("the study gave no {name}"));
    to_python(py, doc.ok_or_else(missing)?)
}

/// The columns of a sweep or reversal search computed whole.
fn columns<'py>(
    py: Python<'py>,
    job: JobSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    job_result(py, job, threads)?.get_item("columns")
}

/// The mean velocity and the other columns of `twotail sweep`'s CSV over
/// ratio x frequency: a dict of numpy arrays, one per column
/// (`ratio`, `frequency_hz`, `velocity_um_s`, ...), in the CSV's order and
/// units, one entry per point, the ratio varying slowest.
///
/// `ratio` and `freq` take numbers (a list or an array) or the command
/// line's text (`"1:2:101"`, the default, and `"1:20:191"`); `robot` a
/// dict, a path or a shipped name; `model` `"steady"` or `"nonlinear"`,
/// with `beam` and `segments` defaulting to the model's own; `threads`
/// the workers (default one per core; the numbers do not depend on it).
#[pyfunction]
#[pyo3(signature = (ratio=None, freq=None, robot=None, model="steady", beam=None, segments=None, threads=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    ratio: Option<&Bound<'py, PyAny>>,
    freq: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = spec(ratio, freq, robot, (model, beam, segments))?;
    columns(py, JobSpec::Sweep(s), threads)
}

/// The reversal frequencies at each ratio, as `twotail reversal --out`
/// writes them: a dict of numpy arrays `ratio` and `reversal_hz`. A ratio
/// with several reversals appears once per reversal; one without any in
/// the frequency range has `reversal_hz` NaN (the CSV's empty cell).
/// Arguments as `sweep`'s; `freq` is the scan that brackets the reversals.
#[pyfunction]
#[pyo3(signature = (ratio=None, freq=None, robot=None, model="steady", beam=None, segments=None, threads=None))]
pub fn reversal<'py>(
    py: Python<'py>,
    ratio: Option<&Bound<'py, PyAny>>,
    freq: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let s = spec(ratio, freq, robot, (model, beam, segments))?;
    columns(py, JobSpec::Reversal(s), threads)
}

/// Runs any library study specification (`twotail.run({"job": "sweep",
/// ...})`, the JSON of the library's `JobSpec`, as a parts folder's
/// `manifest.json` records it under `job`): a dict with `job` and the
/// output. A sweep or reversal search gives `columns` (its CSV's, as
/// `sweep` and `reversal` do) and `manifest` (the specification as run); a
/// Monte Carlo what `uncertainty` gives; a steering search the content of
/// `design_steering.json` (`pairs`).
#[pyfunction]
#[pyo3(signature = (job, threads=None))]
pub fn run<'py>(
    py: Python<'py>,
    job: &Bound<'py, PyAny>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec: JobSpec = serde_json::from_str(&to_json(job)?)
        .map_err(|e| to_py(twotail::Error::input("job", e.to_string())))?;
    let name = spec.name();
    let out = job_result(py, spec, threads)?;
    out.set_item("job", name)?;
    Ok(out)
}
