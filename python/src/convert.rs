//! Between Python's values and the library's: errors, JSON documents,
//! robots, grids, models and tables.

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

/// A JSON text as Python values (`json.loads`): a robot file's text (a
/// robot dict is that file's content, in its order) or a run's manifest,
/// the texts that are records themselves.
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
        .call_method1("methodcaller", ("tolist",));
    kwargs.set_item("default", tolist?)?;
    let dumps = py
        .import("json")?
        .call_method("dumps", (value,), Some(&kwargs));
    let finite = "a robot or job takes finite numbers only (a NaN or an infinity is there)";
    let refused = |e: PyErr| match e.is_instance_of::<PyValueError>(py) {
        true => PyValueError::new_err(format!("{e}: {finite}")),
        false => e,
    };
    dumps.map_err(refused)?.extract()
}

/// The label of a `robot=` argument as outputs record it (`config`): a
/// path as given, `NAME (shipped)`, `a dict` or, for the default, `None`.
pub fn robot_label(value: Option<&Bound<'_, PyAny>>) -> Option<String> {
    let v = value.filter(|v| !v.is_none())?;
    if v.is_instance_of::<PyDict>() {
        return Some("a robot dict".into());
    }
    let path: PathBuf = v.extract().ok()?;
    Some(twotail::data::robots::label_of(&path))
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
    use twotail::study::sweep::Grid;
    match value.filter(|v| !v.is_none()) {
        None => Grid::parse_in(name, default, domain),
        Some(v) if v.is_instance_of::<PyString>() => {
            Grid::parse_in(name, &v.extract::<String>()?, domain)
        }
        Some(v) => Grid::values_in(name, numbers(name, v)?, domain),
    }
    .map_err(to_py)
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

/// An `(n, 3)` array (any sequence of rows numpy takes) as its rows; a
/// `ValueError` saying `expected` if it is not one.
pub fn rows3(value: &Bound<'_, PyAny>, expected: &str) -> PyResult<Vec<[f64; 3]>> {
    let numpy = value.py().import("numpy")?;
    let array = numpy.call_method1("asarray", (value, "float64"));
    let shape: Option<Vec<usize>> = array
        .as_ref()
        .ok()
        .and_then(|a| a.getattr("shape").ok()?.extract().ok());
    match (array, shape.as_deref()) {
        (Ok(a), Some([_, 3])) => a.call_method0("tolist")?.extract(),
        _ => Err(PyValueError::new_err(expected.to_string())),
    }
}

/// The coils of `coils=` (a coils file), `layout=` and `winding=`, without
/// a drive.
pub fn coil_source(
    coils: Option<PathBuf>,
    layout: Option<&str>,
    winding: Option<&str>,
) -> PyResult<twotail::magnet::instant::CoilSource> {
    Ok(twotail::magnet::instant::CoilSource {
        coils,
        layout: layout.map(str::parse).transpose().map_err(to_py)?,
        winding: winding.map(str::parse).transpose().map_err(to_py)?,
        drive: None,
    })
}

/// The model of `model=`, `beam=` and `segments=`, as on the command line.
pub fn model(name: &str, beam: Option<&str>, segments: Option<usize>) -> PyResult<Model> {
    let beam = beam
        .map(|b| b.parse::<BeamModel>())
        .transpose()
        .map_err(to_py)?;
    Model::named(name, beam, segments).map_err(to_py)
}

/// A table's columns ([`twotail::fs::table::Columns`]) as a dict of numpy
/// arrays, one per column, in order (NaN where a quantity does not exist).
pub fn arrays<'py>(
    py: Python<'py>,
    columns: &twotail::fs::table::Columns,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (name, column) in columns {
        dict.set_item(name, PyArray1::from_slice(py, column))?;
    }
    Ok(dict)
}

/// A library document (a JSON file's data) as Python values: maps as dicts,
/// arrays as lists, numbers as `int` or `float`, as `json.loads` of the
/// file gives them, without the text.
pub fn to_python<'py>(py: Python<'py>, doc: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, doc).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}
