//! Between Python's values and the library's: errors, JSON documents,
//! robots, grids, models and CSV tables.

use numpy::PyArray1;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use twotail::{BeamModel, Error, Model, Robot};

/// The library's error as a Python exception: `ValueError` for bad input,
/// `OSError` for a file, `KeyboardInterrupt` for a stop on request,
/// `RuntimeError` for the rest (numerical failures).
pub fn to_py(e: Error) -> PyErr {
    let text = e.to_string();
    match e {
        Error::InvalidParameter { .. } | Error::InvalidInput { .. } => PyValueError::new_err(text),
        Error::Io { .. } => PyOSError::new_err(text),
        Error::Cancelled => PyKeyboardInterrupt::new_err(text),
        _ => PyRuntimeError::new_err(text),
    }
}

/// A JSON text as Python values (`json.loads`).
pub fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Python values as JSON text (`json.dumps`; numpy scalars and arrays as
/// their values; NaN and infinities refused: no robot or job takes them).
pub fn to_json(value: &Bound<'_, PyAny>) -> PyResult<String> {
    let py = value.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    let tolist = py
        .import("operator")?
        .call_method1("methodcaller", ("tolist",))?;
    kwargs.set_item("default", tolist)?;
    py.import("json")?
        .call_method("dumps", (value,), Some(&kwargs))
        .map_err(|e| {
            if e.is_instance_of::<PyValueError>(py) {
                PyValueError::new_err(format!(
                    "{e}: a robot or job takes finite numbers only (a NaN or an infinity is there)"
                ))
            } else {
                e
            }
        })?
        .extract()
}

/// The label of a `robot=` argument as outputs record it (`config`): a
/// path as given, `NAME (shipped)`, `a dict` or, for the default, `None`.
pub fn robot_label(value: Option<&Bound<'_, PyAny>>) -> Option<String> {
    let v = value.filter(|v| !v.is_none())?;
    if v.is_instance_of::<PyDict>() {
        return Some("a robot dict".into());
    }
    let path: PathBuf = v.extract().ok()?;
    Some(
        twotail::data::robots::resolve("robot", &path)
            .map_or_else(|_| path.display().to_string(), |s| s.label()),
    )
}

/// The robot of a `robot=` argument: `None` for the default robot, a
/// dict as a robot file holds, or a path or a shipped robot's name (an
/// existing file of that name wins).
pub fn robot(value: Option<&Bound<'_, PyAny>>) -> PyResult<Robot> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(Robot::default());
    };
    if v.is_instance_of::<PyDict>() {
        return Robot::from_json(&to_json(v)?).map_err(to_py);
    }
    let path: PathBuf = v.extract().map_err(|_| {
        PyTypeError::new_err(
            "robot: expected None, a dict (a robot file's content), a path or a shipped robot's name",
        )
    })?;
    twotail::data::robots::load(&path).map_err(to_py)
}

/// A grid argument: `None` for `default` (the command line's), a string
/// in the command line's syntax (`1.25,1.5` or `START:STOP:COUNT`), or
/// numbers (a list, a tuple, a numpy array), checked as `name` in `domain`.
pub fn grid(
    name: &str,
    value: Option<&Bound<'_, PyAny>>,
    default: &str,
    domain: &twotail::domain::Domain,
) -> PyResult<twotail::study::sweep::Grid> {
    let text = match value.filter(|v| !v.is_none()) {
        None => default.to_string(),
        Some(v) if v.is_instance_of::<PyString>() => v.extract()?,
        Some(v) => numbers(name, v)?
            .iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(","),
    };
    twotail::study::sweep::Grid::parse_in(name, &text, domain).map_err(to_py)
}

/// A sequence of numbers (a list, a tuple, a one-dimensional array).
pub fn numbers(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let list = value
        .py()
        .import("numpy")?
        .call_method1("asarray", (value, "float64"))?;
    if list.getattr("ndim")?.extract::<usize>()? > 1 {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a one-dimensional sequence of numbers"
        )));
    }
    list.call_method0("ravel")?
        .call_method0("tolist")?
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{name}: expected numbers")))
}

/// An `(n, 3)` array (any sequence of rows numpy takes) as its rows;
/// `None` if it is not one.
pub fn rows3(value: &Bound<'_, PyAny>) -> PyResult<Option<Vec<[f64; 3]>>> {
    let numpy = value.py().import("numpy")?;
    let Ok(array) = numpy.call_method1("asarray", (value, "float64")) else {
        return Ok(None);
    };
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape[1] != 3 {
        return Ok(None);
    }
    Ok(Some(array.call_method0("tolist")?.extract()?))
}

/// The model of `model=`, `beam=` and `segments=`, as on the command line.
pub fn model(name: &str, beam: Option<&str>, segments: Option<usize>) -> PyResult<Model> {
    let beam = beam
        .map(|b| b.parse::<BeamModel>())
        .transpose()
        .map_err(to_py)?;
    Model::named(name, beam, segments).map_err(to_py)
}

/// A table the library wrote (CSV bytes) as a dict of numpy arrays, one
/// per column, in order ([`twotail::fs::table::columns_of`]; an empty
/// cell, the documented "none", is NaN).
pub fn columns<'py>(py: Python<'py>, csv: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in twotail::fs::table::columns_of("table", csv).map_err(to_py)? {
        dict.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}
