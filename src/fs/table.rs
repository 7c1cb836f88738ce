//! Numeric CSV tables: numbers in their shortest round-trip form, so the
//! same results always give the same bytes; a NaN or infinity is an error,
//! never a cell. Reading tables by column name is the input side of the
//! files this crate reads (points, schedules).

use super::write::atomic_write;
use crate::error::{Error, Result};
use std::path::Path;

/// Appends `value` in its shortest round-trip form (Ryu: `1.5`, `20.0`,
/// `1.2364659126331194e-25`), or fails naming the column and row.
pub(crate) fn push(buf: &mut Vec<u8>, column: &str, row: usize, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::NonFinite {
            quantity: column.to_string(),
            context: format!("row {row}"),
        });
    }
    buf.extend_from_slice(ryu::Buffer::new().format_finite(value).as_bytes());
    Ok(())
}

pub(crate) fn relabel(e: Error, path: &Path) -> Error {
    match e {
        Error::NonFinite { quantity, context } => Error::NonFinite {
            quantity,
            context: format!("{context} of {}", path.display()),
        },
        Error::Io { source, .. } => Error::Io {
            path: path.to_owned(),
            source,
        },
        other => other,
    }
}

pub(crate) fn write_err(source: std::io::Error) -> Error {
    Error::Io {
        path: "<output>".into(),
        source,
    }
}

/// Writes a numeric table atomically: the header `columns`, then one line
/// per row, each value in its shortest round-trip form and `None` as an
/// empty cell (a quantity that does not exist, such as the reversal of a
/// robot without one). A row of the wrong length or a NaN or infinite value
/// is an error and nothing is written.
pub fn write_table(path: &Path, columns: &[String], rows: &[Vec<Option<f64>>]) -> Result<()> {
    let buf = table_bytes(&path.display().to_string(), columns, rows)?;
    atomic_write(path, |w| w.write_all(&buf).map_err(write_err))
}

/// The bytes [`write_table`] writes: the header and the lines of
/// [`table_rows`]; `name` labels errors.
pub fn table_bytes(name: &str, columns: &[String], rows: &[Vec<Option<f64>>]) -> Result<Vec<u8>> {
    let mut buf = columns.join(",").into_bytes();
    buf.push(b'\n');
    buf.extend(table_rows(name, columns, rows)?);
    Ok(buf)
}

/// The lines of [`write_table`] without the header; `name` labels errors.
pub fn table_rows(name: &str, columns: &[String], rows: &[Vec<Option<f64>>]) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        if row.len() != columns.len() {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: format!(
                    "row {i} has {} values for {} columns",
                    row.len(),
                    columns.len()
                ),
            });
        }
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                buf.push(b',');
            }
            if let Some(v) = v {
                push(&mut buf, &columns[k], i, *v)?;
            }
        }
        buf.push(b'\n');
    }
    Ok(buf)
}

/// Parses lines written by [`table_rows`] back: each line `columns`
/// numbers or empty cells. `name` labels errors.
pub fn parse_table_rows(name: &str, text: &str, columns: usize) -> Result<Vec<Vec<Option<f64>>>> {
    text.lines()
        .enumerate()
        .map(|(i, line)| {
            let cells: Vec<Option<f64>> = line
                .split(',')
                .map(|c| {
                    if c.is_empty() {
                        Ok(None)
                    } else {
                        c.parse::<f64>().map(Some)
                    }
                })
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| Error::InvalidInput {
                    name: name.into(),
                    message: format!("line {}: not a number", i + 1),
                })?;
            if cells.len() != columns || cells.iter().flatten().any(|v| !v.is_finite()) {
                return Err(Error::InvalidInput {
                    name: name.into(),
                    message: format!(
                        "line {}: expected {columns} finite numbers or empty cells",
                        i + 1
                    ),
                });
            }
            Ok(cells)
        })
        .collect()
}

/// A table before it is written: its header names and its rows, a
/// quantity that does not exist as an empty cell (`None`).
pub type Rows = (Vec<String>, Vec<Vec<Option<f64>>>);

/// A table's columns: each header name with its values, in order, a
/// quantity that does not exist as NaN; what a face hands its users as
/// arrays, without reading the file's text back.
pub type Columns = Vec<(String, Vec<f64>)>;

/// The columns of the table [`table_bytes`] writes from `columns` and
/// `rows`, an empty cell as NaN.
pub fn columns_of(columns: &[String], rows: &[Vec<Option<f64>>]) -> Columns {
    let values = |c: usize| rows.iter().map(|r| r[c].unwrap_or(f64::NAN)).collect();
    columns
        .iter()
        .enumerate()
        .map(|(c, name)| (name.clone(), values(c)))
        .collect()
}

/// The first header name that appears more than once: a file with two
/// columns of one name is ambiguous, whichever of them is read.
pub fn repeated_column(headers: &csv::StringRecord) -> Option<&str> {
    headers
        .iter()
        .enumerate()
        .find(|&(i, h)| headers.iter().take(i).any(|earlier| earlier == h))
        .map(|(_, h)| h)
}

/// Reads the columns `columns` (by header name; other columns are ignored,
/// a repeated name is an error)
/// of the CSV file `path` as finite numbers, at most `max_rows` rows. Errors
/// name the file, the line, the column and the value.
pub fn read_columns<const N: usize>(
    path: &Path,
    columns: [&str; N],
    max_rows: usize,
) -> Result<Vec<[f64; N]>> {
    let bad = |message: String| Error::InvalidInput {
        name: path.display().to_string(),
        message,
    };
    let expected = columns.join(",");
    let bytes = super::read::read_capped(path, super::read::MAX_INPUT_BYTES)?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(&bytes[..]);
    let headers = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
    if let Some(column) = repeated_column(&headers) {
        return Err(bad(format!("the column '{column}' appears twice")));
    }
    let mut idx = [0usize; N];
    for (slot, name) in idx.iter_mut().zip(columns) {
        *slot = headers.iter().position(|h| h == name).ok_or_else(|| {
            bad(format!(
                "no column '{name}': expected the columns {expected}"
            ))
        })?;
    }
    let mut rows = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let line = i + 2;
        let record = record.map_err(|e| bad(format!("line {line}: {e}")))?;
        let mut row = [0.0f64; N];
        for (v, &c) in row.iter_mut().zip(&idx) {
            let text = record.get(c).unwrap_or("");
            *v = text.parse().map_err(|_| {
                bad(format!(
                    "line {line}: {} = '{text}' is not a number",
                    &headers[c]
                ))
            })?;
            if !(*v).is_finite() {
                return Err(bad(format!(
                    "line {line}: {} = {v} is not finite",
                    &headers[c]
                )));
            }
        }
        rows.push(row);
        if rows.len() > max_rows {
            return Err(bad(format!("more than {max_rows} rows")));
        }
    }
    if rows.is_empty() {
        return Err(bad(format!(
            "no rows: expected rows under the header {expected}"
        )));
    }
    Ok(rows)
}
