//! Reading numeric CSV tables by column name: the input side of the files
//! this crate reads (points, schedules).

use crate::error::{Error, Result};
use std::path::Path;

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
    let bytes = crate::io::read_capped(path, crate::io::MAX_INPUT_BYTES)?;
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
