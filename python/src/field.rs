//! The four-coil electromagnet: `twotail field`, `coils` and `field-map`.

use crate::call::compute;
use crate::convert::{Kw, from_json, to_py};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use twotail::magnet::instant::CoilSource;

/// `numbers` (row-major) as a numpy array of `shape`.
fn shaped<'py>(py: Python<'py>, numbers: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, numbers).reshape(shape)?.into_any())
}

/// The field (mT) and its gradient (T/m) at `points_mm=` (rows of x, y, z
/// in mm), as `twotail field`: `(b, grad)` of shapes (n, 3), (n, 3, 3).
pub fn field<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyAny>> {
    let rows: Vec<[f64; 3]> = kw.get("points_mm")?.unwrap_or_default();
    let request = twotail::study::field::FieldRequest {
        source: kw.coil_source()?.driven_by(&kw.signal()?),
        points: twotail::magnet::points::points_from_mm("points_mm", &rows).map_err(to_py)?,
        tolerance: kw.get("tolerance")?,
    };
    let n = request.points.len();
    let (b, g) = compute(py, kw, move |_| Ok(request.compute()?.flat()))?;
    Ok((shaped(py, b, &[n, 3])?, shaped(py, g, &[n, 3, 3])?)
        .into_pyobject(py)?
        .into_any())
}

/// A layout of the four coils at the signal's currents, as `twotail
/// coils` prints it: the coils file as a dict.
pub fn coils<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyAny>> {
    let source = CoilSource {
        layout: Some(kw.parsed("layout", Default::default())?),
        drive: Some(kw.signal()?.drive()),
        ..CoilSource::default()
    };
    from_json(py, &source.file().map_err(to_py)?.to_json())
}

/// The field over a plane, as `twotail field-map` draws it: the axes
/// (`x_mm`, `y_mm` for the xy plane) and `b_mt` of shape (v, u, 3), NaN
/// inside a winding.
pub fn field_map<'py>(py: Python<'py>, kw: &Kw<'_, 'py>) -> PyResult<Bound<'py, PyAny>> {
    let d = twotail::study::field::FieldMapRequest::default();
    let request = twotail::study::field::FieldMapRequest {
        source: kw.coil_source()?.driven_by(&kw.signal()?),
        plane: kw.parsed("plane", d.plane)?,
        extent_mm: kw.get("extent_mm")?.unwrap_or(d.extent_mm),
        resolution: kw.get("resolution")?.unwrap_or(d.resolution),
    };
    let map = compute(py, kw, move |_| Ok(request.map()?.0))?;
    let ((u, v), (nu, nv)) = (map.axes_mm(), (map.u.len(), map.v.len()));
    let (un, vn) = map.plane.names();
    let out = PyDict::new(py);
    out.set_item(format!("{un}_mm"), PyArray1::from_vec(py, u))?;
    out.set_item(format!("{vn}_mm"), PyArray1::from_vec(py, v))?;
    out.set_item("b_mt", shaped(py, map.field_mt(), &[nv, nu, 3])?)?;
    Ok(out.into_any())
}
