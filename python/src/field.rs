//! The four-coil electromagnet's field at points: `twotail field`.

use crate::call::compute;
use crate::convert::to_py;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use std::path::PathBuf;
use twotail::magnet::instant::DriveSettings;
use twotail::study::field::FieldRequest;

/// The four-coil electromagnet's field and its gradient at `points_mm`
/// (an (n, 3) array of x, y, z in mm, the lab frame of the coils):
/// `(b_mt, grad_t_m)`, numpy arrays of shape (n, 3) (mT) and (n, 3, 3)
/// (T/m, `grad[k, i, j] = dB_i/dx_j`), as `twotail field` writes them.
///
/// The coils: a coils file (`coils`, its own currents) or a `layout`
/// (`iron-core`, the default, or `air-core-compact`) driven by paper
/// Eqs. 11-12 at `time_s` with `freq`, `omega_z_rad`, `imax_a` and
/// `swing_rad`; `winding` `turns` or `pack` (with its quadrature
/// `tolerance`).
#[pyfunction]
#[pyo3(signature = (points_mm, coils=None, time_s=None, freq=None, layout=None, winding=None, omega_z_rad=None, imax_a=None, swing_rad=None, tolerance=None))]
pub fn field<'py>(
    py: Python<'py>,
    points_mm: &Bound<'py, PyAny>,
    coils: Option<PathBuf>,
    time_s: Option<f64>,
    freq: Option<f64>,
    layout: Option<&str>,
    winding: Option<&str>,
    omega_z_rad: Option<f64>,
    imax_a: Option<f64>,
    swing_rad: Option<f64>,
    tolerance: Option<f64>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let expected = "points_mm: expected an (n, 3) array of x, y, z in mm";
    let rows = crate::convert::rows3(points_mm, expected)?;
    let settings = DriveSettings {
        omega_z_rad,
        frequency_hz: freq,
        time_s,
        imax_a,
        swing_rad,
    };
    let request = FieldRequest {
        source: crate::convert::coil_source(coils, layout, winding)?.driven_by(&settings),
        points: twotail::magnet::points::points_from_mm("points_mm", &rows).map_err(to_py)?,
        tolerance,
    };
    let n = request.points.len();
    let (b, g) = compute(py, None, move || Ok(request.compute()?.flat()))?;
    let b = PyArray1::from_vec(py, b).reshape([n, 3])?.into_any();
    let g = PyArray1::from_vec(py, g).reshape([n, 3, 3])?.into_any();
    Ok((b, g))
}
