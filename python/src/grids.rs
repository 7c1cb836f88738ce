//! Sweeps and reversal searches over ratio x frequency, and any library
//! job, through the library's run layer.

use crate::call::compute;
use crate::convert::{columns, from_json, grid, model, robot, to_json, to_py};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use twotail::domain::{FREQUENCY_HZ, RATIO};
use twotail::run::sweep::SweepSpec;
use twotail::run::{JobSpec, Output};
use twotail::study::sweep::{DEFAULT_FREQUENCIES, DEFAULT_RATIOS};

/// Most points of a sweep or reversal search from Python: its table is held
/// in memory (about 350 bytes a point, CSV and arrays), not streamed to a
/// file as the CLI's; larger grids belong to `twotail sweep`.
const MAX_POINTS_IN_MEMORY: usize = 5_000_000;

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
    let points = ratios.len().saturating_mul(freqs.len());
    if points > MAX_POINTS_IN_MEMORY {
        return Err(to_py(twotail::Error::invalid(
            "ratio x frequency points",
            points as f64,
            format!(
                "at most {MAX_POINTS_IN_MEMORY} from Python, whose table is held in memory (about 350 bytes a point): run larger grids with `twotail sweep`, which streams them to a file"
            ),
        )));
    }
    SweepSpec::new(robot(robot_arg)?, model, &ratios, &freqs).map_err(to_py)
}

/// Computes `job` whole, in memory: its output and manifest text.
pub fn run_job(py: Python<'_>, job: JobSpec, threads: Option<usize>) -> PyResult<(Output, String)> {
    job.validate().map_err(to_py)?;
    compute(py, threads, move || {
        twotail::run::compute(&job, &twotail::run::ComputeOptions::default())
    })
}

/// Computes a sweep or reversal search whole: its CSV's columns and its
/// manifest text.
fn grid_job<'py>(
    py: Python<'py>,
    job: JobSpec,
    threads: Option<usize>,
) -> PyResult<(Bound<'py, PyDict>, String)> {
    let (output, manifest) = run_job(py, job, threads)?;
    let csv = output
        .csv()
        .ok_or_else(|| PyRuntimeError::new_err("the job gave no table"))?;
    Ok((columns(py, csv)?, manifest))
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
#[allow(clippy::too_many_arguments)]
pub fn sweep<'py>(
    py: Python<'py>,
    ratio: Option<&Bound<'py, PyAny>>,
    freq: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = spec(ratio, freq, robot, (model, beam, segments))?;
    Ok(grid_job(py, JobSpec::Sweep(s), threads)?.0)
}

/// The reversal frequencies at each ratio, as `twotail reversal --out`
/// writes them: a dict of numpy arrays `ratio` and `reversal_hz`. A ratio
/// with several reversals appears once per reversal; one without any in
/// the frequency range has `reversal_hz` NaN (the CSV's empty cell).
/// Arguments as `sweep`'s; `freq` is the scan that brackets the reversals.
#[pyfunction]
#[pyo3(signature = (ratio=None, freq=None, robot=None, model="steady", beam=None, segments=None, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn reversal<'py>(
    py: Python<'py>,
    ratio: Option<&Bound<'py, PyAny>>,
    freq: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    model: &str,
    beam: Option<&str>,
    segments: Option<usize>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = spec(ratio, freq, robot, (model, beam, segments))?;
    Ok(grid_job(py, JobSpec::Reversal(s), threads)?.0)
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
    let out = match spec {
        JobSpec::MonteCarlo(m) => {
            m.plan().map_err(to_py)?;
            crate::studies::monte_carlo(py, m, threads)?
        }
        JobSpec::Steer(s) => crate::studies::steer(py, s, threads)?,
        grid => {
            let (columns, manifest) = grid_job(py, grid, threads)?;
            let out = PyDict::new(py);
            out.set_item("manifest", from_json(py, &manifest)?)?;
            out.set_item("columns", columns)?;
            out.into_any()
        }
    };
    out.set_item("job", name)?;
    Ok(out)
}
