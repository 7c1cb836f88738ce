//! Where a table of measurements comes from: a CSV file, or columns a face
//! holds in memory (a Python dict, a data frame), read by the very parser
//! of the file ([`crate::data::experiment`]) so that both are checked
//! alike.

use crate::data::experiment::{self, ReversalRecord, SpeedRecord, Table};
use crate::error::{Error, Result};
use std::path::PathBuf;

/// A table of measurements as a face gives it.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured {
    /// A CSV file (`ratio,reversal_hz,sd_hz,...`), read when needed.
    File(PathBuf),
    /// Columns in memory: each a name (a CSV column's, units included) and
    /// its values, `None` for an empty cell (in `reversal_hz`: no reversal,
    /// the file's `none`). `name` stands for the table in messages (the
    /// argument it came from); a row's message says `row N`, from 1.
    Columns {
        /// The argument the table came from (`reversals`).
        name: String,
        /// The columns, in order, all of one length.
        columns: Vec<(String, Vec<Option<f64>>)>,
    },
}

impl Measured {
    /// The table as reversal frequencies ([`experiment::parse_reversals`]).
    ///
    /// # Errors
    /// A missing file, or a table the file's parser refuses.
    pub fn reversals(&self) -> Result<Table<ReversalRecord>> {
        match self {
            Measured::File(p) => experiment::read_reversals(p),
            Measured::Columns { name, columns } => {
                let text = csv_text(name, columns, "reversal_hz")?;
                experiment::parse_reversals(name, &text).map_err(by_row)
            }
        }
    }

    /// The table as speeds ([`experiment::parse_speeds`]).
    ///
    /// # Errors
    /// As [`Measured::reversals`].
    pub fn speeds(&self) -> Result<Table<SpeedRecord>> {
        match self {
            Measured::File(p) => experiment::read_speeds(p),
            Measured::Columns { name, columns } => {
                experiment::parse_speeds(name, &csv_text(name, columns, "")?).map_err(by_row)
            }
        }
    }

    /// What the outputs record as the table's source: the path as given,
    /// or `NAME (N rows given in memory)`.
    pub fn label(&self) -> String {
        match self {
            Measured::File(p) => p.display().to_string(),
            Measured::Columns { name, columns } => {
                let rows = columns.first().map_or(0, |c| c.1.len());
                format!("{name} ({rows} rows given in memory)")
            }
        }
    }
}

/// A parser's error of the CSV text of columns, its `line N` (the header
/// being line 1) said as the row it is, `row N - 1`.
fn by_row(e: Error) -> Error {
    let Error::InvalidInput { name, message } = e else {
        return e;
    };
    let line = message
        .strip_prefix("line ")
        .and_then(|m| m.split_once(": "));
    let row = line.and_then(|(n, rest)| Some((n.parse::<usize>().ok()?.checked_sub(1)?, rest)));
    let message = row.map_or(message.clone(), |(n, rest)| format!("row {n}: {rest}"));
    Error::InvalidInput { name, message }
}

/// The CSV text of `columns`: every number written to round-trip exactly,
/// an empty cell for `None` (`none` in the column `none_column`). Refuses
/// columns of unequal lengths, a repeated or empty name and NaN or
/// infinite values, naming `name`.
fn csv_text(
    name: &str,
    columns: &[(String, Vec<Option<f64>>)],
    none_column: &str,
) -> Result<String> {
    let rows = columns.first().map_or(0, |c| c.1.len());
    let mut text = String::new();
    for (i, (column, values)) in columns.iter().enumerate() {
        if column.is_empty() || column.contains([',', '"', '\n', '\r']) {
            return Err(Error::input(
                name,
                format!("'{column}' is not a column name"),
            ));
        }
        if values.len() != rows {
            let why = format!(
                "the column '{column}' has {} rows, the first {rows}",
                values.len()
            );
            return Err(Error::input(name, why));
        }
        text.push_str(if i == 0 { "" } else { "," });
        text.push_str(column);
    }
    text.push('\n');
    for r in 0..rows {
        for (i, (column, values)) in columns.iter().enumerate() {
            text.push_str(if i == 0 { "" } else { "," });
            match values[r] {
                Some(v) if !v.is_finite() => {
                    let why = format!("{column} = {v} in row {}: expected a finite number", r + 1);
                    return Err(Error::input(name, why));
                }
                Some(v) => text.push_str(ryu::Buffer::new().format_finite(v)),
                None if column == none_column => text.push_str("none"),
                None => {}
            }
        }
        text.push('\n');
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(name: &str, values: &[Option<f64>]) -> (String, Vec<Option<f64>>) {
        (name.to_string(), values.to_vec())
    }

    #[test]
    fn columns_read_as_the_file_with_the_same_rows() {
        let paper = experiment::paper::figure6_reversals().rows;
        let of = |f: fn(&ReversalRecord) -> Option<f64>| paper.iter().map(f).collect::<Vec<_>>();
        let given = Measured::Columns {
            name: "reversals".into(),
            columns: vec![
                column("ratio", &of(|r| Some(r.ratio))),
                column("ratio_sd", &of(|r| r.ratio_sd)),
                column("reversal_hz", &of(|r| r.reversal_hz)),
                column("sd_hz", &of(|r| r.sd_hz)),
                column("n", &of(|r| r.n)),
            ],
        };
        let rows = given.reversals().unwrap().rows;
        assert_eq!(rows.len(), paper.len());
        for (a, b) in rows.iter().zip(&paper) {
            let strip = |r: &ReversalRecord| ReversalRecord {
                line: 0,
                ..r.clone()
            };
            assert_eq!(strip(a), strip(b));
        }
        assert_eq!(
            given.label(),
            format!("reversals ({} rows given in memory)", paper.len())
        );
    }

    #[test]
    fn the_row_orders_are_the_shipped_files_headers() {
        let header = |text: &str| {
            let line = text.lines().find(|l| !l.starts_with('#')).unwrap();
            line.split(',').map(str::to_string).collect::<Vec<_>>()
        };
        let reversals = header(experiment::paper::FIGURE6_REVERSALS);
        assert_eq!(reversals, experiment::REVERSAL_ROW[..reversals.len()]);
        assert_eq!(
            header(experiment::paper::FIGURE5_SPEEDS),
            experiment::SPEED_ROW
        );
    }

    #[test]
    fn bad_columns_are_refused_by_name() {
        let bad = |columns| {
            Measured::Columns {
                name: "speeds".into(),
                columns,
            }
            .speeds()
        };
        let e = bad(vec![
            column("ratio", &[Some(1.5)]),
            column("frequency_hz", &[]),
        ]);
        assert!(e.unwrap_err().to_string().contains("speeds"));
        let e = bad(vec![column("ratio", &[Some(f64::NAN)])]).unwrap_err();
        assert!(e.to_string().contains("finite"), "{e}");
        let e = bad(vec![column("ratio", &[Some(1.5)])]).unwrap_err();
        assert!(e.to_string().contains("frequency_hz"), "{e}");
        assert!(e.is_input_error());
        let e = bad(vec![
            column("ratio", &[Some(1.5), Some(1.5)]),
            column("frequency_hz", &[Some(2.0), Some(-2.0)]),
            column("velocity_um_s", &[Some(1.0), Some(1.0)]),
            column("sd_um_s", &[None, None]),
        ]);
        let e = e.unwrap_err().to_string();
        assert!(e.starts_with("speeds: row 2: frequency_hz = -2"), "{e}");
    }
}
