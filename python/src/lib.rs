//! The Python module `twotail`: the crate's robots, models and studies as
//! functions that take lists or numpy arrays and return numpy arrays and
//! dicts, with the names and units of the command line's CSV and JSON.
//!
//! Every function that computes releases the GIL and runs its work on a
//! thread of its own, polling for Ctrl-C ([`call::compute`]). Errors:
//! `ValueError` for bad input (the library's message), `OSError` for a
//! file, `RuntimeError` for a numerical failure, `KeyboardInterrupt` when
//! interrupted.

#![warn(clippy::too_many_lines)]
// A Python function's keywords are its signature, however many they are.
#![allow(clippy::too_many_arguments)]

mod call;
mod convert;
mod field;
mod grids;
mod robots;
mod simulate;
mod studies;

use pyo3::prelude::*;

/// The module: its functions and its version.
#[pymodule]
#[pyo3(name = "twotail")]
fn twotail_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // NumPy's C API, loaded now: loaded lazily, by the first array a call
    // returns, a Ctrl-C pending at that moment would fail the import.
    numpy::PyArray1::<f64>::zeros(m.py(), 0, false);
    m.add_function(wrap_pyfunction!(robots::default_robot, m)?)?;
    m.add_function(wrap_pyfunction!(robots::load_robot, m)?)?;
    m.add_function(wrap_pyfunction!(robots::robot_names, m)?)?;
    m.add_function(wrap_pyfunction!(robots::named_robot, m)?)?;
    m.add_function(wrap_pyfunction!(grids::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(grids::reversal, m)?)?;
    m.add_function(wrap_pyfunction!(grids::run, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(field::field, m)?)?;
    m.add_function(wrap_pyfunction!(studies::fit, m)?)?;
    m.add_function(wrap_pyfunction!(studies::uncertainty, m)?)?;
    m.add_function(wrap_pyfunction!(studies::design_reversal, m)?)?;
    Ok(())
}
