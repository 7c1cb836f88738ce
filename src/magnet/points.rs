//! The points files the coil field is evaluated at, and the field CSV
//! written back: the point, the field and its gradient, in mm, mT and T/m.

use super::FieldSample;
use crate::error::{Error, Result};
use crate::fs::table::{push, relabel};
use std::path::Path;

/// Largest number of points read from a points file.
pub const MAX_POINTS: usize = 10_000_000;

/// Reads a points file: CSV with the columns `x_mm,y_mm,z_mm` (a header row,
/// any other columns ignored), returning the points in metres. Errors name
/// the file, the line and the problem.
pub fn read_points(path: &Path) -> Result<Vec<nalgebra::Vector3<f64>>> {
    let rows = crate::fs::table::read_columns(path, ["x_mm", "y_mm", "z_mm"], MAX_POINTS)?;
    Ok(rows
        .iter()
        .map(|r| nalgebra::Vector3::new(r[0], r[1], r[2]) / 1e3)
        .collect())
}

/// Columns of the field CSV, in order: the point, the field, and the
/// gradient `dB_i/dx_j` row by row.
pub const FIELD_COLUMNS: [&str; 15] = [
    "x_mm",
    "y_mm",
    "z_mm",
    "bx_mt",
    "by_mt",
    "bz_mt",
    "dbx_dx_t_m",
    "dbx_dy_t_m",
    "dbx_dz_t_m",
    "dby_dx_t_m",
    "dby_dy_t_m",
    "dby_dz_t_m",
    "dbz_dx_t_m",
    "dbz_dy_t_m",
    "dbz_dz_t_m",
];

/// Field samples at points (m) as CSV with [`FIELD_COLUMNS`], in mm, mT
/// and T/m; `path` names the file in errors.
pub fn field_csv(
    path: &Path,
    points: &[nalgebra::Vector3<f64>],
    samples: &[FieldSample],
) -> Result<Vec<u8>> {
    if points.len() != samples.len() {
        return Err(Error::InvalidInput {
            name: path.display().to_string(),
            message: format!("{} points but {} samples", points.len(), samples.len()),
        });
    }
    let mut buf = FIELD_COLUMNS.join(",").into_bytes();
    buf.push(b'\n');
    for (i, (p, s)) in points.iter().zip(samples).enumerate() {
        // The point in mm and the field in mT, then the gradient in T/m.
        let mut values: Vec<f64> = p.iter().chain(s.field.iter()).map(|v| v * 1e3).collect();
        for r in 0..3 {
            for c in 0..3 {
                values.push(s.gradient[(r, c)]);
            }
        }
        for (c, v) in values.into_iter().enumerate() {
            if c > 0 {
                buf.push(b',');
            }
            push(&mut buf, FIELD_COLUMNS[c], i, v).map_err(|e| relabel(e, path))?;
        }
        buf.push(b'\n');
    }
    Ok(buf)
}

/// Points given as rows `[x, y, z]` in mm, in metres, checked as `name`:
/// at most [`MAX_POINTS`], every value finite.
pub fn points_from_mm(name: &str, rows: &[[f64; 3]]) -> Result<Vec<nalgebra::Vector3<f64>>> {
    if rows.len() > MAX_POINTS {
        return Err(Error::invalid(
            name,
            rows.len() as f64,
            format!("at most {MAX_POINTS} points"),
        ));
    }
    if let Some((i, r)) = rows
        .iter()
        .enumerate()
        .find(|(_, r)| r.iter().any(|v| !v.is_finite()))
    {
        return Err(Error::input(
            format!("{name} row {i}"),
            format!("{r:?} is not finite"),
        ));
    }
    // As a points file is read: the vector over 1e3.
    Ok(rows
        .iter()
        .map(|r| nalgebra::Vector3::new(r[0], r[1], r[2]) / 1e3)
        .collect())
}
