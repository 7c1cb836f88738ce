//! Output files: CSV with units in every column name, written atomically.
//!
//! Every file is written to a temporary file beside its destination and
//! renamed over it only when complete, so a failed run never leaves a
//! partial output. Numbers are written in Rust's shortest round-trip form, so
//! the same results always give the same bytes; a NaN or infinity is an
//! error, never a cell.

use crate::error::{Error, Result};
use crate::sweep::{ReversalRow, Sweep};
use std::io::Write;
use std::path::Path;

/// Writes `path` atomically: `write` fills a temporary file in the same
/// directory, which is renamed to `path` only if `write` succeeds.
pub fn atomic_write<F>(path: &Path, write: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> Result<()>,
{
    let io_err = |source: std::io::Error| Error::Io {
        path: path.to_owned(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".twotail-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io_err)?;
    {
        let mut buf = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buf)?;
        buf.flush().map_err(io_err)?;
    }
    tmp.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

/// Formats a finite number in its shortest round-trip form, or fails
/// naming the column and row.
fn cell(column: &str, row: usize, value: f64) -> Result<String> {
    if value.is_finite() {
        Ok(format!("{value}"))
    } else {
        Err(Error::NonFinite {
            quantity: column.to_string(),
            context: format!("row {row}"),
        })
    }
}

/// Formats a physical result in scientific notation (shortest round-trip
/// mantissa), or fails naming the column and row.
fn sci(column: &str, row: usize, value: f64) -> Result<String> {
    if value.is_finite() {
        Ok(format!("{value:e}"))
    } else {
        Err(Error::NonFinite {
            quantity: column.to_string(),
            context: format!("row {row}"),
        })
    }
}

/// Columns of the sweep CSV, in order.
pub const SWEEP_COLUMNS: [&str; 12] = [
    "ratio",
    "frequency_hz",
    "velocity_um_s",
    "head_angle_amplitude_rad",
    "thrust_short_n",
    "thrust_long_n",
    "thrust_head_n",
    "head_lateral_amplitude_um",
    "sperm_number_short",
    "sperm_number_long",
    "velocity_scale_um_s",
    "balance_residual",
];

fn csv_err(path: &Path) -> impl Fn(csv::Error) -> Error + '_ {
    move |e| Error::Io {
        path: path.to_owned(),
        source: std::io::Error::other(e),
    }
}

/// Writes a sweep as CSV with the columns [`SWEEP_COLUMNS`].
pub fn write_sweep_csv(path: &Path, sweep: &Sweep) -> Result<()> {
    atomic_write(path, |w| {
        write_sweep(w, sweep).map_err(|e| relabel(e, path))
    })
}

fn relabel(e: Error, path: &Path) -> Error {
    match e {
        Error::NonFinite { quantity, context } => Error::NonFinite {
            quantity,
            context: format!("{context} of {}", path.display()),
        },
        other => other,
    }
}

/// Writes a sweep as CSV to any writer.
pub fn write_sweep(w: &mut dyn Write, sweep: &Sweep) -> Result<()> {
    let path = Path::new("<sweep>");
    let mut out = csv::Writer::from_writer(w);
    out.write_record(SWEEP_COLUMNS).map_err(csv_err(path))?;
    for (i, p) in sweep.points.iter().enumerate() {
        let c = &SWEEP_COLUMNS;
        let rec = [
            cell(c[0], i, p.ratio)?,
            cell(c[1], i, p.frequency)?,
            sci(c[2], i, p.velocity * 1e6)?,
            sci(c[3], i, p.head_angle_amplitude)?,
            sci(c[4], i, p.thrust_short)?,
            sci(c[5], i, p.thrust_long)?,
            sci(c[6], i, p.thrust_head)?,
            sci(c[7], i, p.head_lateral_amplitude * 1e6)?,
            sci(c[8], i, p.sperm_short)?,
            sci(c[9], i, p.sperm_long)?,
            sci(c[10], i, p.velocity_scale * 1e6)?,
            sci(c[11], i, p.balance_residual)?,
        ];
        out.write_record(&rec).map_err(csv_err(path))?;
    }
    out.flush().map_err(|e| Error::Io {
        path: path.to_owned(),
        source: e,
    })
}

/// Writes reversal frequencies as CSV `ratio,reversal_hz`: one row per root;
/// a ratio without a root has one row with an empty `reversal_hz`.
pub fn write_reversal_csv(path: &Path, rows: &[ReversalRow]) -> Result<()> {
    atomic_write(path, |w| {
        write_reversals(w, rows).map_err(|e| relabel(e, path))
    })
}

/// Writes reversal frequencies as CSV to any writer.
pub fn write_reversals(w: &mut dyn Write, rows: &[ReversalRow]) -> Result<()> {
    let path = Path::new("<reversals>");
    let mut out = csv::Writer::from_writer(w);
    out.write_record(["ratio", "reversal_hz"])
        .map_err(csv_err(path))?;
    for (i, r) in rows.iter().enumerate() {
        let ratio = cell("ratio", i, r.ratio)?;
        if r.roots.is_empty() {
            out.write_record([ratio.as_str(), ""])
                .map_err(csv_err(path))?;
        }
        for &f in &r.roots {
            out.write_record([ratio.clone(), cell("reversal_hz", i, f)?])
                .map_err(csv_err(path))?;
        }
    }
    out.flush().map_err(|e| Error::Io {
        path: path.to_owned(),
        source: e,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        let r = atomic_write(&path, |w| {
            w.write_all(b"partial").unwrap();
            Err(Error::invalid("x", 1.0, "test"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "temporary file left behind"
        );
        atomic_write(&path, |w| {
            w.write_all(b"ok").map_err(|e| Error::Io {
                path: path.clone(),
                source: e,
            })
        })
        .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"ok");
    }

    #[test]
    fn nan_never_reaches_a_cell() {
        let rows = vec![ReversalRow {
            ratio: 1.5,
            roots: vec![f64::NAN],
            balanced: false,
        }];
        let mut buf = Vec::new();
        let e = write_reversals(&mut buf, &rows).unwrap_err();
        assert!(e.to_string().contains("reversal_hz"), "{e}");
    }

    #[test]
    fn reversal_rows_have_an_empty_cell_without_root() {
        let rows = vec![
            ReversalRow {
                ratio: 1.0,
                roots: vec![],
                balanced: true,
            },
            ReversalRow {
                ratio: 1.5,
                roots: vec![4.5, 9.25],
                balanced: false,
            },
        ];
        let mut buf = Vec::new();
        write_reversals(&mut buf, &rows).unwrap();
        assert_eq!(
            String::from_utf8(buf).unwrap(),
            "ratio,reversal_hz\n1,\n1.5,4.5\n1.5,9.25\n"
        );
    }
}
