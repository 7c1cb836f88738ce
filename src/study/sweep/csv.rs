//! The sweep and reversal CSV files: one row per point (the columns
//! [`SWEEP_COLUMNS`]) and one row per reversal frequency, numbers in their
//! shortest round-trip form ([`crate::fs::table`]).

use super::{ReversalRow, Sweep, SweepPoint};
use crate::error::{Error, Result};
use crate::fs::atomic_write;
use crate::fs::table::{push, relabel, write_err};
use std::io::Write;
use std::path::Path;

/// Columns of the sweep CSV, in order.
pub const SWEEP_COLUMNS: [&str; 13] = [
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
    "periodic_error_um_s",
];

/// Writes a sweep as CSV with the columns [`SWEEP_COLUMNS`].
pub fn write_sweep_csv(path: &Path, sweep: &Sweep) -> Result<()> {
    atomic_write(path, |w| {
        write_sweep(w, sweep).map_err(|e| relabel(e, path))
    })
}

/// Rows formatted per parallel work unit.
const ROWS_PER_CHUNK: usize = 2048;

/// The header line of a sweep CSV, with its newline.
pub fn sweep_header() -> String {
    format!("{}\n", SWEEP_COLUMNS.join(","))
}

/// The CSV rows of `points` (no header); `first` is the index of the first
/// point in the whole sweep, for error messages. Rows are formatted in
/// parallel, chunk by chunk, and joined in order: the bytes do not depend
/// on the thread count.
pub fn sweep_rows(points: &[SweepPoint], first: usize) -> Result<Vec<u8>> {
    use rayon::prelude::*;
    let chunks: Vec<Vec<u8>> = points
        .par_chunks(ROWS_PER_CHUNK)
        .enumerate()
        .map(|(ci, chunk)| {
            let mut buf = Vec::with_capacity(chunk.len() * 256);
            for (j, p) in chunk.iter().enumerate() {
                let i = first + ci * ROWS_PER_CHUNK + j;
                for (c, v) in row_values(p).into_iter().enumerate() {
                    if c > 0 {
                        buf.push(b',');
                    }
                    push(&mut buf, SWEEP_COLUMNS[c], i, v)?;
                }
                buf.push(b'\n');
            }
            Ok(buf)
        })
        .collect::<Result<_>>()?;
    Ok(chunks.concat())
}

/// The cells of `p`'s row, in the units of [`SWEEP_COLUMNS`].
fn row_values(p: &SweepPoint) -> [f64; 13] {
    [
        p.ratio,
        p.frequency,
        p.velocity * 1e6,
        p.head_angle_amplitude,
        p.thrust_short,
        p.thrust_long,
        p.thrust_head,
        p.head_lateral_amplitude * 1e6,
        p.sperm_short,
        p.sperm_long,
        p.velocity_scale * 1e6,
        p.balance_residual,
        p.periodic_error * 1e6,
    ]
}

/// The columns of the sweep CSV of `points` ([`SWEEP_COLUMNS`]), the
/// values its rows hold, bit for bit.
pub fn sweep_columns(points: &[SweepPoint]) -> crate::fs::table::Columns {
    let mut columns: Vec<(String, Vec<f64>)> = SWEEP_COLUMNS
        .iter()
        .map(|name| (name.to_string(), Vec::with_capacity(points.len())))
        .collect();
    for p in points {
        for ((_, column), v) in columns.iter_mut().zip(row_values(p)) {
            column.push(v);
        }
    }
    columns
}

/// The columns of the reversal CSV of `rows`: `ratio` and `reversal_hz`,
/// one entry per root, NaN for a ratio without one (the empty cell).
pub fn reversal_columns(rows: &[ReversalRow]) -> crate::fs::table::Columns {
    let mut ratio = Vec::new();
    let mut reversal = Vec::new();
    for r in rows {
        let roots = if r.roots.is_empty() {
            &[f64::NAN][..]
        } else {
            &r.roots
        };
        for &f in roots {
            ratio.push(r.ratio);
            reversal.push(f);
        }
    }
    vec![("ratio".into(), ratio), ("reversal_hz".into(), reversal)]
}

/// Writes a sweep as CSV to any writer: [`sweep_header`], then
/// [`sweep_rows`]. No number is ever quoted, so no CSV quoting is needed.
pub fn write_sweep(w: &mut dyn Write, sweep: &Sweep) -> Result<()> {
    w.write_all(sweep_header().as_bytes()).map_err(write_err)?;
    w.write_all(&sweep_rows(&sweep.points, 0)?)
        .map_err(write_err)
}

/// True if every cell of the rows `text` is a number in the form
/// [`sweep_rows`] writes it (shortest round trip, `,` between cells, `\n`
/// after each row): rows that give back, cell for cell, their own bytes.
pub fn is_canonical(text: &str) -> bool {
    let mut buf = ryu::Buffer::new();
    text.is_empty()
        || text.ends_with('\n')
            && text[..text.len() - 1].split('\n').all(|row| {
                row.split(',').all(|cell| {
                    cell.parse::<f64>()
                        .is_ok_and(|v| v.is_finite() && buf.format_finite(v) == cell)
                })
            })
}

/// Reads back `count` rows written by [`sweep_rows`] (no header).
pub fn read_sweep_rows(name: &str, text: &str, count: usize) -> Result<Vec<SweepPoint>> {
    let bad = |message: String| Error::InvalidInput {
        name: name.into(),
        message,
    };
    let mut points = Vec::with_capacity(count);
    for (i, line) in text.lines().enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|t| t.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect::<Option<_>>()
            .filter(|v: &Vec<f64>| v.len() == SWEEP_COLUMNS.len())
            .ok_or_else(|| {
                bad(format!(
                    "row {}: expected {} finite numbers",
                    i + 1,
                    SWEEP_COLUMNS.len()
                ))
            })?;
        points.push(SweepPoint {
            ratio: v[0],
            frequency: v[1],
            velocity: v[2] / 1e6,
            head_angle_amplitude: v[3],
            thrust_short: v[4],
            thrust_long: v[5],
            thrust_head: v[6],
            head_lateral_amplitude: v[7] / 1e6,
            sperm_short: v[8],
            sperm_long: v[9],
            velocity_scale: v[10] / 1e6,
            balance_residual: v[11],
            periodic_error: v[12] / 1e6,
        });
    }
    if points.len() != count {
        return Err(bad(format!(
            "{} rows where {count} were expected",
            points.len()
        )));
    }
    Ok(points)
}

/// Reads back the CSV written by [`write_sweep`] for the grid `ratios` x
/// `frequencies` (row-major): the inverse of the unit conversions, exact
/// up to the last bit of the um/s columns. `name` labels errors.
pub fn read_sweep(name: &str, text: &str, ratios: &[f64], frequencies: &[f64]) -> Result<Sweep> {
    let bad = |message: String| Error::InvalidInput {
        name: name.into(),
        message,
    };
    let Some(body) = text.strip_prefix(sweep_header().as_str()) else {
        return Err(bad(format!(
            "expected the header {}",
            SWEEP_COLUMNS.join(",")
        )));
    };
    let points = read_sweep_rows(name, body, ratios.len() * frequencies.len())?;
    Ok(Sweep {
        ratios: ratios.to_vec(),
        frequencies: frequencies.to_vec(),
        points,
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
    w.write_all(REVERSAL_HEADER.as_bytes()).map_err(write_err)?;
    w.write_all(&reversal_rows(rows)?).map_err(write_err)
}

/// The header line of a reversal CSV, with its newline.
pub const REVERSAL_HEADER: &str = "ratio,reversal_hz\n";

/// The CSV rows of `rows` (no header): one per root; a ratio without a
/// root has one row with an empty `reversal_hz`.
pub fn reversal_rows(rows: &[ReversalRow]) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        if r.roots.is_empty() {
            push(&mut buf, "ratio", i, r.ratio)?;
            buf.extend_from_slice(b",\n");
        }
        for &f in &r.roots {
            push(&mut buf, "ratio", i, r.ratio)?;
            buf.push(b',');
            push(&mut buf, "reversal_hz", i, f)?;
            buf.push(b'\n');
        }
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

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
            "ratio,reversal_hz\n1.0,\n1.5,4.5\n1.5,9.25\n"
        );
    }
}
