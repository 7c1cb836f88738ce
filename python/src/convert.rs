//! Between Python's values and the library's: errors, documents, robots,
//! grids, measurements, models and a study's files. The Python package
//! (`python/twotail`) has already checked the kinds of the values.

use numpy::PyArray1;
use pyo3::exceptions::{PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;
use twotail::data::measured::Measured;
use twotail::domain::Domain;
use twotail::magnet::instant::{CoilSource, DriveSettings};
use twotail::study::sweep::Grid;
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

/// A call's keyword arguments, as the Python package passes them (each
/// of the kind its signature states; a missing or `None` one is `None`).
pub struct Kw<'a, 'py>(pub &'a Bound<'py, PyDict>);

impl<'py> Kw<'_, 'py> {
    /// The argument `name`, unless missing or `None`.
    pub fn any(&self, name: &str) -> Option<Bound<'py, PyAny>> {
        self.0
            .get_item(name)
            .ok()
            .flatten()
            .filter(|v| !v.is_none())
    }

    /// The argument `name` as a `T`; a `TypeError` naming it otherwise.
    pub fn get<T: for<'a> FromPyObject<'a, 'py>>(&self, name: &str) -> PyResult<Option<T>> {
        let bad = |e: String| PyTypeError::new_err(format!("{name}: {e}"));
        let v = self.any(name);
        v.map(|v| {
            v.extract::<T>()
                .map_err(|e| bad(Into::<PyErr>::into(e).to_string()))
        })
        .transpose()
    }

    /// The argument `name` as a string, or `default`.
    pub fn text(&self, name: &str, default: &str) -> PyResult<String> {
        Ok(self.get::<String>(name)?.unwrap_or_else(|| default.into()))
    }

    /// The argument `name` parsed by the library, if given.
    pub fn maybe<T: std::str::FromStr<Err = Error>>(&self, name: &str) -> PyResult<Option<T>> {
        let text = self.get::<String>(name)?;
        text.map(|t| t.parse().map_err(to_py)).transpose()
    }

    /// The argument `name` parsed by the library, or `default`.
    pub fn parsed<T: std::str::FromStr<Err = Error>>(&self, name: &str, default: T) -> PyResult<T> {
        Ok(self.maybe(name)?.unwrap_or(default))
    }

    /// The argument `name` parsed by `parse` (the library's, which names
    /// it), or `default`.
    pub fn parsed_with<T>(
        &self,
        name: &str,
        default: T,
        parse: fn(&str, &str) -> twotail::Result<T>,
    ) -> PyResult<T> {
        let text = self.get::<String>(name)?;
        text.map_or(Ok(default), |t| parse(name, &t).map_err(to_py))
    }

    /// The robot of `robot=` (`None` the default robot, a path or a
    /// shipped robot's name) or `robot_json=` (a robot file's text) with the settings
    /// `set=` (`NAME=VALUE`) changed, and its label for the outputs;
    /// `taken` the settings the function sets itself.
    pub fn robot(&self, taken: &[(&str, &str)]) -> PyResult<(Robot, Option<String>)> {
        let (base, label) = robot_of(self.any("robot").as_ref(), self.get("robot_json")?)?;
        let set: Vec<String> = self.get("set")?.unwrap_or_default();
        let robot = twotail::data::setting::apply(&base, "set", &set, taken).map_err(to_py)?;
        Ok((robot, twotail::data::setting::label(label, &set)))
    }

    /// The model of `model=`, `beam=`, `hydro=` and `segments=`.
    pub fn model(&self) -> PyResult<Model> {
        let beam = self
            .get::<String>("beam")?
            .map(|b| b.parse::<BeamModel>())
            .transpose();
        let hydro = self
            .get::<String>("hydro")?
            .map(|h| h.parse::<twotail::hydro::Hydrodynamics>())
            .transpose();
        let segments = self.get("segments")?;
        Model::named(
            &self.text("model", twotail::model::ModelKind::default().name())?,
            beam.map_err(to_py)?,
            hydro.map_err(to_py)?,
            segments,
        )
        .map_err(to_py)
    }

    /// The grid `name`: `default` (the command line's) for none, a string
    /// in the command line's syntax, or numbers, checked in `domain`.
    pub fn grid(&self, name: &str, default: &str, domain: &Domain) -> PyResult<Grid> {
        match self.any(name) {
            None => Grid::parse_in(name, default, domain),
            Some(v) if v.is_instance_of::<PyString>() => {
                Grid::parse_in(name, &v.extract::<String>()?, domain)
            }
            Some(_) => Grid::values_in(name, self.get(name)?.unwrap_or_default(), domain),
        }
        .map_err(to_py)
    }

    /// The measurement table `name`: a path, or columns `{name: [number
    /// or None]}`.
    pub fn measured(&self, name: &str) -> PyResult<Option<Measured>> {
        let Some(v) = self.any(name) else {
            return Ok(None);
        };
        let Ok(dict) = v.cast::<PyDict>() else {
            return Ok(Some(Measured::File(v.extract()?)));
        };
        let columns = dict.iter().map(|(k, c)| Ok((k.extract()?, c.extract()?)));
        Ok(Some(Measured::Columns {
            name: name.into(),
            columns: columns.collect::<PyResult<_>>()?,
        }))
    }

    /// The drive's settings (`omega_z_rad`, `freq`, `time_s`, `imax_a`,
    /// `swing_rad`), each `None` for the library's default.
    pub fn signal(&self) -> PyResult<DriveSettings> {
        Ok(DriveSettings {
            omega_z_rad: self.get("omega_z_rad")?,
            frequency_hz: self.get("freq")?,
            time_s: self.get("time_s")?,
            imax_a: self.get("imax_a")?,
            swing_rad: self.get("swing_rad")?,
        })
    }

    /// The coils of `coils=` (a coils file), `layout=` and `winding=`.
    pub fn coil_source(&self) -> PyResult<CoilSource> {
        Ok(CoilSource {
            coils: self.get("coils")?,
            layout: self.maybe("layout")?,
            winding: self.maybe("winding")?,
            drive: None,
        })
    }
}

/// A robot given as a robot file's text (a dict's JSON) or as a path or a
/// shipped robot's name, and its label for the outputs.
pub fn robot_of(
    value: Option<&Bound<'_, PyAny>>,
    text: Option<String>,
) -> PyResult<(Robot, Option<String>)> {
    if let Some(text) = text {
        let doc =
            serde_json::from_str(&text).map_err(|e| PyValueError::new_err(format!("robot: {e}")));
        let robot = Robot::from_document("robot", &doc?).map_err(to_py)?;
        return Ok((robot, Some("a robot dict".into())));
    }
    let Some(path) = value.map(|v| v.extract::<PathBuf>()).transpose()? else {
        return Ok((Robot::default(), None));
    };
    let robot = twotail::data::robots::resolve("robot", &path).and_then(|s| s.robot());
    Ok((
        robot.map_err(to_py)?,
        Some(twotail::data::robots::label_of(&path)),
    ))
}

/// A robot as its file's document in Python values.
pub fn robot_doc<'py>(py: Python<'py>, robot: &Robot) -> PyResult<Bound<'py, PyAny>> {
    from_json(py, &robot.to_json())
}

/// A table's columns as a dict of numpy arrays, in order.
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

/// A library document as Python values, as `json.loads` of its file.
pub fn to_python<'py>(py: Python<'py>, doc: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, doc).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A study's files as a dict by file name: a table's columns as arrays, a
/// JSON document as Python values; pictures and other text left out.
pub fn files<'py>(py: Python<'py>, files: &twotail::fs::Outputs) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    for m in files.members() {
        let name = m
            .path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let text = std::str::from_utf8(&m.bytes)
            .ok()
            .filter(|_| name.ends_with(".json"));
        let value = match (&m.columns, &m.document, text) {
            (Some(c), _, _) => arrays(py, c)?.into_any(),
            (_, Some(d), _) => to_python(py, d)?,
            (_, _, Some(t)) => from_json(py, t)?,
            _ => continue,
        };
        out.set_item(name, value)?;
    }
    Ok(out)
}
