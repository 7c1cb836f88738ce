//! `twotail._native`: the crate's robots, models and studies for the
//! Python package `twotail` (`python/twotail`), which gives them their
//! typed signatures and documents. Each study turns the call's keyword
//! arguments into the library's request, runs it off the GIL and
//! interruptibly ([`call::compute`]) and returns the command line's numbers
//! as numpy arrays and dicts. Errors: `ValueError` for bad input (the
//! library's message), `OSError` for a file, `RuntimeError` for a
//! numerical failure, `KeyboardInterrupt` when interrupted.

#![warn(clippy::too_many_lines)]

mod call;
mod convert;
mod field;
mod grids;
mod simulate;
mod studies;

use convert::to_py;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Runs the study `name` (a command of the CLI, `_` for `-`) with the
/// keyword arguments `kw`, each of the kind the package's signature says.
#[pyfunction]
fn study<'py>(py: Python<'py>, name: &str, kw: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    use twotail::data::robots::named;
    let (kw, from_file) = (&convert::Kw(kw), |p: &str| {
        twotail::Robot::from_file(p.as_ref())
    });
    match name {
        "sweep" | "reversal" => Ok(grids::sweep(py, kw, name == "reversal")?.into_any()),
        "run" => Ok(grids::run(py, kw)?.into_any()),
        "design_steer" => Ok(grids::design_steer(py, kw)?.into_any()),
        "merge" => grids::merge(py, kw),
        "simulate" => simulate::simulate(py, kw),
        "field" => field::field(py, kw),
        "coils" => field::coils(py, kw),
        "field_map" => field::field_map(py, kw),
        "fit" => Ok(studies::fit(py, kw)?.into_any()),
        "uncertainty" => Ok(studies::uncertainty(py, kw)?.into_any()),
        "design_reversal" => Ok(studies::design_reversal(py, kw)?.into_any()),
        "compare" => Ok(studies::compare(py, kw)?.into_any()),
        "discriminate" => Ok(studies::discriminate(py, kw)?.into_any()),
        "indent" => Ok(studies::indent(py, kw)?.into_any()),
        "robot" => convert::robot_doc(py, &kw.robot(&[])?.0),
        "named_robot" => convert::robot_doc(py, &named(&kw.text("name", "")?).map_err(to_py)?),
        "load_robot" => convert::robot_doc(py, &from_file(&kw.text("path", "")?).map_err(to_py)?),
        "robot_names" => Ok(twotail::data::robots::names().into_pyobject(py)?.into_any()),
        "pools_built" => Ok(call::POOLS.built().into_pyobject(py)?.into_any()),
        _ => Err(PyValueError::new_err(format!(
            "twotail has no study {name:?}"
        ))),
    }
}

/// The native part of `twotail`; use the package `twotail` itself.
#[pymodule]
#[pyo3(name = "_native")]
fn native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // NumPy's C API, loaded now: loaded lazily, by the first array a call
    // returns, a Ctrl-C pending at that moment would fail the import.
    numpy::PyArray1::<f64>::zeros(m.py(), 0, false);
    m.add("MAX_THREADS", twotail::run::threads::MAX_THREADS)?;
    m.add(
        "REVERSAL_ROW",
        twotail::data::experiment::REVERSAL_ROW.to_vec(),
    )?;
    m.add("SPEED_ROW", twotail::data::experiment::SPEED_ROW.to_vec())?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    Ok(())
}
