//! The library's jobs (sweeps, reversal searches, Monte Carlos, steering
//! searches) run whole in memory, and the merge of sharded runs.

use crate::call::compute;
use crate::convert::{Kw, arrays, from_json, to_py};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use twotail::domain::{FREQUENCY_HZ, RATIO};
use twotail::fs::Outputs;
use twotail::fs::table::Columns;
use twotail::run::JobSpec;
use twotail::run::sweep::SweepSpec;
use twotail::study::produced_by::ProducedBy;
use twotail::study::sweep::{DEFAULT_FREQUENCIES, DEFAULT_RATIOS, Grid};

/// What a job computed in memory gives Python.
enum Computed {
    /// A sweep's or reversal search's columns and manifest text.
    Table(Columns, String),
    /// A Monte Carlo's or steering search's files (no pictures).
    Files(Outputs),
}

/// Computes `job` whole, in memory, off the GIL ([`compute`]): a dict with
/// `job`, and `columns` and `manifest` for a table, or the job's files by
/// name ([`crate::convert::files`]).
pub fn job_result<'py>(
    py: Python<'py>,
    kw: &Kw<'_, 'py>,
    job: JobSpec,
) -> PyResult<Bound<'py, PyDict>> {
    let name = job.name();
    let result = compute(py, kw, move |counter| {
        let options = twotail::run::ComputeOptions {
            progress: counter,
            ..Default::default()
        };
        let (output, manifest) = twotail::run::compute(&job, &options)?;
        if let Some(columns) = output.columns() {
            return Ok(Computed::Table(columns, manifest));
        }
        let untimed = twotail::run::Timing::default();
        let done = twotail::run::finished(&job, &output, &manifest, Path::new(""), untimed)?;
        Ok(Computed::Files(done.outputs))
    })?;
    let out = match result {
        Computed::Table(columns, manifest) => {
            let out = PyDict::new(py);
            out.set_item("manifest", from_json(py, &manifest)?)?;
            out.set_item("columns", arrays(py, &columns)?)?;
            out
        }
        Computed::Files(files) => crate::convert::files(py, &files)?,
    };
    out.set_item("job", name)?;
    Ok(out)
}

/// A sweep (`reversal` false) or a reversal search over ratio x frequency.
pub fn sweep<'py>(
    py: Python<'py>,
    kw: &Kw<'_, 'py>,
    reversal: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let ratios = kw.grid("ratio", DEFAULT_RATIOS, &RATIO)?;
    let freqs = kw.grid("freq", DEFAULT_FREQUENCIES, &FREQUENCY_HZ)?;
    let s = SweepSpec::new(kw.robot(&[])?.0, kw.model()?, &ratios, &freqs).map_err(to_py)?;
    let job = if reversal {
        JobSpec::Reversal(s)
    } else {
        JobSpec::Sweep(s)
    };
    job_result(py, kw, job)
}

/// Runs any library job given as the JSON of its `JobSpec` (`job=`).
pub fn run<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyDict>> {
    let job = kw.text("job", "null")?;
    let spec =
        serde_json::from_str(&job).map_err(|e| to_py(twotail::Error::input("job", e.to_string())));
    job_result(py, kw, spec?)
}

/// Two robots to steer by frequency, as `twotail design steer`.
pub fn design_steer<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyDict>> {
    use twotail::{domain::TAIL_LENGTH_UM, run::steer as d};
    let ratio = kw.text("ratio", d::DEFAULT_RATIOS)?;
    let short_um = kw.text("short_um", d::DEFAULT_SHORT_UM)?;
    let ratios = Grid::parse_in("ratio", &ratio, &RATIO).map_err(to_py)?;
    let shorts = Grid::parse_in("short_um", &short_um, &TAIL_LENGTH_UM).map_err(to_py)?;
    let taken = [
        ("tails.ratio", "ratio"),
        ("tails.short_length_um", "short_um"),
    ];
    let (reference, label) = kw.robot(&taken)?;
    let spec = twotail::run::steer::SteerSpec {
        reference,
        model: kw.model()?,
        ratios: ratios.values().to_vec(),
        short_lengths_um: shorts.values().to_vec(),
        keep: kw.get("keep")?.unwrap_or(d::DEFAULT_KEEP),
        picture_format: Default::default(),
        picture_size: Default::default(),
        labels: ProducedBy::new(label)
            .with("ratio", &ratio)
            .with("short_um", &short_um),
    };
    spec.validate().map_err(to_py)?;
    job_result(py, kw, JobSpec::Steer(spec))
}

/// Joins the parts folders `parts=` of a sharded run into `out=` (with
/// the picture `plot=` of a sweep), as `twotail merge`: the lines it prints.
pub fn merge<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyAny>> {
    use twotail::run::{MergeFiles, MergeOptions, merge_into};
    let parts: Vec<PathBuf> = kw.get("parts")?.unwrap_or_default();
    let (out, plot): (PathBuf, Option<PathBuf>) =
        (kw.get("out")?.unwrap_or_default(), kw.get("plot")?);
    let plot = (plot.as_deref(), plot.is_none());
    let inputs = twotail::fs::files::Files::new();
    let target =
        MergeFiles::checked(&parts, out, plot, Default::default(), inputs).map_err(to_py)?;
    let lines = compute(py, kw, move |counter| {
        let refine_reversals = target.picture.is_some();
        let options = MergeOptions {
            refine_reversals,
            progress: counter,
            command: None,
        };
        merge_into(&parts, &options, &target)
    })?;
    Ok(pyo3::types::PyString::new(py, &lines).into_any())
}
