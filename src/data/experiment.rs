//! The paper's measurements, as data files and a typed reader.
//!
//! The files live in `data/experiments/`, and [`paper`] embeds them. Each one
//! starts with `# ` lines that give its provenance (figure or section of the
//! paper, and any assumption). Then comes a header row; every column name
//! carries its unit. An empty cell means "not reported", and `none` in a
//! `reversal_hz` cell means no reversal in the 1-20 Hz band. The ratio is
//! always r = l_t1 / l_t2 >= 1, long tail over short tail.
//!
//! | file | holds | typed reader |
//! |---|---|---|
//! | `figure3_groups.csv` | the five fabricated groups of Figure 3a-e | [`parse_groups`] |
//! | `figure6_reversals.csv` | measured reversal frequencies (Figure 6, Section 2.3), plus the ratio ~2 group of Figure 7 with `none` | [`read_reversals`] |
//! | `figure2a_model.csv` | the paper's own model predictions of the reversal frequency (Figure 2a) | [`read_reversals`] |
//! | `figure5_speeds.csv` | speeds of the Figure 5 robot at 1-6 Hz; the sd is *assumed* (2 um/s) | [`read_speeds`] |
//! | `figure4_robot.csv` | the ratio 1.06 robot of Figure 4: tail radii, speed at 1 Hz | none (plain CSV) |
//! | `discussion_body_lengths.csv` | speeds in body lengths per second from the Discussion | none (plain CSV) |
//! | `indentation_modulus.csv` | Young's modulus by nanoindentation (Figure 3f, Eqs. 4-5) | none (plain CSV) |
//!
//! Columns are found by header name, and other columns are ignored. Every
//! error is an [`Error::InvalidInput`] that names the file, the line, the
//! column and the bad text, e.g. `line 4: sd_hz = 'abc' is not a number`.
//!
//! ```
//! let measured = twotail::data::experiment::paper::figure6_reversals();
//! let first = &measured.rows[0];
//! assert_eq!((first.ratio, first.reversal_hz), (1.24, Some(2.8)));
//! assert_eq!(measured.rows.last().unwrap().reversal_hz, None); // ratio ~2: no reversal
//! ```

use crate::error::{Error, Result};
use std::path::Path;

/// The largest number of data rows a table may have.
pub const MAX_ROWS: usize = 100_000;

/// Relative tolerance to which `long_length_um / short_length_um` must
/// match the `ratio` of the same row.
const LENGTH_RATIO_TOLERANCE: f64 = 1e-6;

/// One row of a reversal-frequency table (`ratio,reversal_hz,sd_hz`
/// required columns; `ratio_sd`, `n`, `short_length_um`, `long_length_um`
/// optional).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ReversalRecord {
    /// Tail length ratio r = long / short (dimensionless, >= 1); the group
    /// mean for measured rows.
    pub ratio: f64,
    /// Standard deviation of the ratio over the group (dimensionless,
    /// >= 0); `None` when not reported.
    pub ratio_sd: Option<f64>,
    /// Reversal frequency, Hz (> 0). None = no reversal in the band (`none`
    /// in the file).
    pub reversal_hz: Option<f64>,
    /// Standard deviation of the reversal frequency, Hz (>= 0). None =
    /// empty cell.
    pub sd_hz: Option<f64>,
    /// Number of robots the row averages over (a whole number >= 1); `None`
    /// when not reported.
    pub n: Option<f64>,
    /// Length of the short tail, um (> 0); `None` when not reported.
    pub short_length_um: Option<f64>,
    /// Length of the long tail, um (> 0); `None` when not reported. When
    /// both lengths are given, their ratio equals `ratio` to 1e-6 relative.
    pub long_length_um: Option<f64>,
    /// 1-based line number in the file, for messages.
    pub line: usize,
}

/// One row of a speed table (`ratio,frequency_hz,velocity_um_s,sd_um_s`
/// required; sd may be empty; lengths optional).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedRecord {
    /// Tail length ratio r = long / short (dimensionless, >= 1).
    pub ratio: f64,
    /// Actuation frequency, Hz (> 0).
    pub frequency_hz: f64,
    /// Mean swimming speed, um/s, signed: positive with the long tail
    /// trailing and pushing (below the reversal frequency), negative when
    /// reversed.
    pub velocity_um_s: f64,
    /// Standard deviation of the speed, um/s (>= 0); `None` = empty cell.
    pub sd_um_s: Option<f64>,
    /// Length of the short tail, um (> 0); `None` when not reported.
    pub short_length_um: Option<f64>,
    /// Length of the long tail, um (> 0); `None` when not reported. When
    /// both lengths are given, their ratio equals `ratio` to 1e-6 relative.
    pub long_length_um: Option<f64>,
    /// 1-based line number in the file, for messages.
    pub line: usize,
}

/// A fabricated group of Figure 3 (columns `group,ratio,ratio_sd,n`, all
/// required and non-empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The panel label of Figure 3 (`a` to `e`).
    pub label: String,
    /// Mean tail length ratio r = long / short (dimensionless, >= 1).
    pub ratio: f64,
    /// Standard deviation of the ratio (dimensionless, >= 0).
    pub ratio_sd: f64,
    /// Number of robots in the group (a whole number >= 1).
    pub n: f64,
}

/// A parsed table with its provenance (the text of the leading `#` lines,
/// joined by spaces, without the `# `).
#[derive(Debug, Clone, PartialEq)]
pub struct Table<T> {
    /// Where the numbers come from, as the file's leading comment says.
    pub provenance: String,
    /// The data rows, in file order.
    pub rows: Vec<T>,
}

impl<T> Table<T> {
    /// True if the table's provenance says its sds are assumed (`ASSUMED`,
    /// as the paper's Figure 5 speeds say: the paper gives none).
    pub fn sd_assumed(&self) -> bool {
        self.provenance.contains("ASSUMED")
    }
}

/// The columns of a reversal table in the order of the shipped file
/// (`figure6_reversals.csv`): a face that takes rows without names (Python
/// tuples) names a row's cells by this order, up to the row's length.
pub const REVERSAL_ROW: &[&str] = &[
    "ratio",
    "ratio_sd",
    "reversal_hz",
    "sd_hz",
    "n",
    "short_length_um",
    "long_length_um",
];
/// The columns of a speed table in the order of the shipped file
/// (`figure5_speeds.csv`), as [`REVERSAL_ROW`].
pub const SPEED_ROW: &[&str] = &[
    "ratio",
    "frequency_hz",
    "velocity_um_s",
    "sd_um_s",
    "short_length_um",
    "long_length_um",
];

const REVERSAL_REQUIRED: &[&str] = &["ratio", "reversal_hz", "sd_hz"];
const REVERSAL_OPTIONAL: &[&str] = &["ratio_sd", "n", "short_length_um", "long_length_um"];
const SPEED_REQUIRED: &[&str] = &["ratio", "frequency_hz", "velocity_um_s", "sd_um_s"];
const SPEED_OPTIONAL: &[&str] = &["short_length_um", "long_length_um"];
const GROUP_REQUIRED: &[&str] = &["group", "ratio", "ratio_sd", "n"];

/// Reads a reversal-frequency table (see [`parse_reversals`]) from the file
/// `path`; errors name the path.
pub fn read_reversals(path: &Path) -> Result<Table<ReversalRecord>> {
    let text = read_text(path)?;
    parse_reversals(&path.display().to_string(), &text)
}

/// Parses a reversal-frequency table: required columns `ratio`,
/// `reversal_hz` (Hz, or `none` for no reversal in the band) and `sd_hz`
/// (Hz, > 0, may be empty); optional `ratio_sd`, `n`, `short_length_um`,
/// `long_length_um` (um). `name` is used in errors in place of a path.
///
/// A row with `reversal_hz = none` must leave `sd_hz` empty.
pub fn parse_reversals(name: &str, text: &str) -> Result<Table<ReversalRecord>> {
    parse_table(name, text, REVERSAL_REQUIRED, REVERSAL_OPTIONAL, |row| {
        let ratio = row.ratio("ratio")?;
        let ratio_sd = row.optional("ratio_sd")?;
        row.at_least("ratio_sd", ratio_sd, 0.0)?;
        let reversal_hz = row.reversal("reversal_hz")?;
        row.within("reversal_hz", reversal_hz, &crate::domain::FREQUENCY_HZ)?;
        let sd_hz = row.optional("sd_hz")?;
        row.positive("sd_hz", sd_hz)?;
        if let (None, Some(sd)) = (reversal_hz, sd_hz) {
            return Err(row.error(format!(
                "sd_hz = {sd} is given but reversal_hz is 'none': leave sd_hz empty"
            )));
        }
        let n = row.optional("n")?;
        row.count("n", n)?;
        let (short_length_um, long_length_um) = row.lengths(ratio)?;
        Ok(ReversalRecord {
            ratio,
            ratio_sd,
            reversal_hz,
            sd_hz,
            n,
            short_length_um,
            long_length_um,
            line: row.line,
        })
    })
}

/// Reads a speed table (see [`parse_speeds`]) from the file `path`; errors
/// name the path.
pub fn read_speeds(path: &Path) -> Result<Table<SpeedRecord>> {
    let text = read_text(path)?;
    parse_speeds(&path.display().to_string(), &text)
}

/// Parses a speed table: required columns `ratio`, `frequency_hz` (Hz),
/// `velocity_um_s` (um/s, signed) and `sd_um_s` (um/s, > 0, may be empty);
/// optional `short_length_um`, `long_length_um` (um). `name` is used in
/// errors in place of a path.
pub fn parse_speeds(name: &str, text: &str) -> Result<Table<SpeedRecord>> {
    parse_table(name, text, SPEED_REQUIRED, SPEED_OPTIONAL, |row| {
        let ratio = row.ratio("ratio")?;
        let frequency_hz = row.required("frequency_hz")?;
        row.within(
            "frequency_hz",
            Some(frequency_hz),
            &crate::domain::FREQUENCY_HZ,
        )?;
        let velocity_um_s = row.required("velocity_um_s")?;
        let sd_um_s = row.optional("sd_um_s")?;
        row.positive("sd_um_s", sd_um_s)?;
        let (short_length_um, long_length_um) = row.lengths(ratio)?;
        Ok(SpeedRecord {
            ratio,
            frequency_hz,
            velocity_um_s,
            sd_um_s,
            short_length_um,
            long_length_um,
            line: row.line,
        })
    })
}

/// Parses a table of fabricated groups: required, non-empty columns `group`
/// (a label), `ratio`, `ratio_sd` and `n`. `name` is used in errors in
/// place of a path.
pub fn parse_groups(name: &str, text: &str) -> Result<Table<Group>> {
    parse_table(name, text, GROUP_REQUIRED, &[], |row| {
        let label = row.label("group")?;
        let ratio = row.ratio("ratio")?;
        let ratio_sd = row.required("ratio_sd")?;
        row.at_least("ratio_sd", Some(ratio_sd), 0.0)?;
        let n = row.required("n")?;
        row.count("n", Some(n))?;
        Ok(Group {
            label,
            ratio,
            ratio_sd,
            n,
        })
    })
}

/// The shipped files, embedded with `include_str!` so that they work from
/// any directory.
pub mod paper {
    use super::{Group, ReversalRecord, SpeedRecord, Table};

    /// `figure3_groups.csv`: the five fabricated groups of Figure 3a-e.
    pub const FIGURE3_GROUPS: &str = include_str!("../../data/experiments/figure3_groups.csv");
    /// `figure6_reversals.csv`: measured reversal frequencies (Figure 6)
    /// and the ratio ~2 group without reversal (Figure 7).
    pub const FIGURE6_REVERSALS: &str =
        include_str!("../../data/experiments/figure6_reversals.csv");
    /// `figure2a_model.csv`: the paper's model predictions of the reversal
    /// frequency (Figure 2a).
    pub const FIGURE2A_MODEL: &str = include_str!("../../data/experiments/figure2a_model.csv");
    /// `figure5_speeds.csv`: speeds of the Figure 5 robot at 1-6 Hz, with
    /// an assumed sd.
    pub const FIGURE5_SPEEDS: &str = include_str!("../../data/experiments/figure5_speeds.csv");
    /// `figure4_robot.csv`: the ratio 1.06 robot of Figure 4 (columns
    /// `ratio,short_radius_um,long_radius_um,frequency_hz,velocity_um_s,body_lengths_per_s`).
    pub const FIGURE4_ROBOT: &str = include_str!("../../data/experiments/figure4_robot.csv");
    /// `discussion_body_lengths.csv`: speeds in body lengths per second from
    /// the Discussion (columns
    /// `robot,ratio,frequency_hz,body_lengths_per_s,note`).
    pub const DISCUSSION_BODY_LENGTHS: &str =
        include_str!("../../data/experiments/discussion_body_lengths.csv");
    /// `indentation_modulus.csv`: Young's modulus by nanoindentation,
    /// Figure 3f (columns `youngs_modulus_pa,sd_pa,n`).
    pub const INDENTATION_MODULUS: &str =
        include_str!("../../data/experiments/indentation_modulus.csv");

    /// The measured reversal frequencies of [`FIGURE6_REVERSALS`].
    ///
    /// # Panics
    /// Never in a released crate: the embedded file is fixed, and a test
    /// checks that it parses.
    pub fn figure6_reversals() -> Table<ReversalRecord> {
        super::parse_reversals("figure6_reversals.csv", FIGURE6_REVERSALS)
            .expect("the embedded figure6_reversals.csv parses")
    }

    /// The paper's model predictions of [`FIGURE2A_MODEL`]; `sd_hz` is
    /// `None` for all rows.
    ///
    /// # Panics
    /// Never in a released crate: the embedded file is fixed, and a test
    /// checks that it parses.
    pub fn figure2a_model() -> Table<ReversalRecord> {
        super::parse_reversals("figure2a_model.csv", FIGURE2A_MODEL)
            .expect("the embedded figure2a_model.csv parses")
    }

    /// The speeds of [`FIGURE5_SPEEDS`].
    ///
    /// # Panics
    /// Never in a released crate: the embedded file is fixed, and a test
    /// checks that it parses.
    pub fn figure5_speeds() -> Table<SpeedRecord> {
        super::parse_speeds("figure5_speeds.csv", FIGURE5_SPEEDS)
            .expect("the embedded figure5_speeds.csv parses")
    }

    /// The fabricated groups of [`FIGURE3_GROUPS`].
    ///
    /// # Panics
    /// Never in a released crate: the embedded file is fixed, and a test
    /// checks that it parses.
    pub fn figure3_groups() -> Table<Group> {
        super::parse_groups("figure3_groups.csv", FIGURE3_GROUPS)
            .expect("the embedded figure3_groups.csv parses")
    }
}

/// Reads `path` as UTF-8 text.
fn read_text(path: &Path) -> Result<String> {
    let bytes = crate::fs::read_capped(path, crate::fs::MAX_INPUT_BYTES)?;
    String::from_utf8(bytes).map_err(|e| Error::InvalidInput {
        name: path.display().to_string(),
        message: format!("not UTF-8 text ({e})"),
    })
}

/// The text of the leading `#` lines, each without the `#` and surrounding
/// blanks, joined by single spaces. Blank lines among them are skipped.
fn provenance(text: &str) -> String {
    let mut parts = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let Some(comment) = line.strip_prefix('#') else {
            break;
        };
        let comment = comment.trim();
        if !comment.is_empty() {
            parts.push(comment);
        }
    }
    parts.join(" ")
}

/// Parses `text` as a CSV table with the columns `required` (must be in the
/// header) and `optional` (may be absent), turning each record into a `T`
/// with `row`. At least one and at most [`MAX_ROWS`] rows.
fn parse_table<T>(
    name: &str,
    text: &str,
    required: &[&'static str],
    optional: &[&'static str],
    row: impl FnMut(&Row) -> Result<T>,
) -> Result<Table<T>> {
    let bad = |message: String| Error::InvalidInput {
        name: name.to_owned(),
        message,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let expected = expected_columns(required, optional);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader.headers().map_err(|e| bad(csv_message(&e)))?.clone();
    let columns = find_columns(&headers, required, optional, &expected).map_err(bad)?;
    let rows = read_rows(&mut reader, name, &columns, row, &bad)?;
    if rows.is_empty() {
        return Err(bad(format!("no rows: {expected}, then at least one row")));
    }
    Ok(Table {
        provenance: provenance(text),
        rows,
    })
}

/// The columns a table expects, for error messages: `expected the columns
/// a,b` with ` (optional: c,d)` when there are optional ones.
fn expected_columns(required: &[&'static str], optional: &[&'static str]) -> String {
    if optional.is_empty() {
        format!("expected the columns {}", required.join(","))
    } else {
        format!(
            "expected the columns {} (optional: {})",
            required.join(","),
            optional.join(",")
        )
    }
}

/// Every column of `required` and then of `optional` with its index in
/// `headers` (`None` = absent); the message of the error if a column of
/// the header appears twice or a required one is missing (`expected` says
/// what was).
fn find_columns(
    headers: &csv::StringRecord,
    required: &[&'static str],
    optional: &[&'static str],
    expected: &str,
) -> std::result::Result<Vec<(&'static str, Option<usize>)>, String> {
    if let Some(column) = crate::fs::table::repeated_column(headers) {
        return Err(format!("the column '{column}' appears twice"));
    }
    let mut columns = Vec::with_capacity(required.len() + optional.len());
    for (&column, is_required) in required
        .iter()
        .map(|c| (c, true))
        .chain(optional.iter().map(|c| (c, false)))
    {
        let index = headers.iter().position(|h| h == column);
        if is_required && index.is_none() {
            return Err(format!("no column '{column}': {expected}"));
        }
        columns.push((column, index));
    }
    Ok(columns)
}

/// Reads the records of `reader` (table `name`, its `columns`) into `T`s
/// with `row`, up to [`MAX_ROWS`]; a csv error or a row too many becomes
/// the error `bad` makes of its message.
fn read_rows<T>(
    reader: &mut csv::Reader<&[u8]>,
    name: &str,
    columns: &[(&'static str, Option<usize>)],
    mut row: impl FnMut(&Row) -> Result<T>,
    bad: &impl Fn(String) -> Error,
) -> Result<Vec<T>> {
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(bad(csv_message(&e))),
        }
        if rows.len() == MAX_ROWS {
            return Err(bad(format!("more than {MAX_ROWS} rows")));
        }
        let line = record
            .position()
            .map_or(0, |p| usize::try_from(p.line()).unwrap_or(usize::MAX));
        rows.push(row(&Row {
            name,
            line,
            record: &record,
            columns,
        })?);
    }
    Ok(rows)
}

/// A csv error, led by its line when it has one.
fn csv_message(e: &csv::Error) -> String {
    match (e.kind(), e.position()) {
        (
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            },
            Some(p),
        ) => format!(
            "line {}: found {len} fields, but the header has {expected_len}",
            p.line()
        ),
        (_, Some(p)) => format!("line {}: {e}", p.line()),
        (_, None) => e.to_string(),
    }
}

/// One record of a table, with what is needed to explain a bad cell.
struct Row<'a> {
    /// File or name, for errors.
    name: &'a str,
    /// 1-based line in the file.
    line: usize,
    record: &'a csv::StringRecord,
    /// Every known column with its index in the record (`None` = absent).
    columns: &'a [(&'static str, Option<usize>)],
}

impl Row<'_> {
    /// An [`Error::InvalidInput`] for this row: `line N: message`.
    fn error(&self, message: String) -> Error {
        Error::InvalidInput {
            name: self.name.to_owned(),
            message: format!("line {}: {message}", self.line),
        }
    }

    /// The trimmed cell of `column`; `None` when the column is absent.
    fn cell(&self, column: &str) -> Option<&str> {
        self.columns
            .iter()
            .find(|(c, _)| *c == column)
            .and_then(|&(_, i)| i)
            .map(|i| self.record.get(i).unwrap_or("").trim())
    }

    /// `text` as a finite number.
    fn number(&self, column: &str, text: &str) -> Result<f64> {
        let value: f64 = text.parse().map_err(|_| {
            let hint = if text.eq_ignore_ascii_case("none") {
                " ('none' is accepted only in reversal_hz)"
            } else {
                ""
            };
            self.error(format!("{column} = '{text}' is not a number{hint}"))
        })?;
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.error(format!("{column} = '{text}' is not finite")))
        }
    }

    /// A number that must be present and non-empty.
    fn required(&self, column: &str) -> Result<f64> {
        match self.cell(column) {
            Some(text) if !text.is_empty() => self.number(column, text),
            _ => Err(self.error(format!("{column} is empty: a number is required"))),
        }
    }

    /// A number that may be absent or empty (`None`).
    fn optional(&self, column: &str) -> Result<Option<f64>> {
        match self.cell(column) {
            Some(text) if !text.is_empty() => self.number(column, text).map(Some),
            _ => Ok(None),
        }
    }

    /// A non-empty reversal frequency, or `none` (any case) for `None`.
    fn reversal(&self, column: &str) -> Result<Option<f64>> {
        match self.cell(column) {
            Some(text) if text.eq_ignore_ascii_case("none") => Ok(None),
            _ => self.required(column).map(Some),
        }
    }

    /// A non-empty text cell.
    fn label(&self, column: &str) -> Result<String> {
        match self.cell(column) {
            Some(text) if !text.is_empty() => Ok(text.to_owned()),
            _ => Err(self.error(format!("{column} is empty: a label is required"))),
        }
    }

    /// An out-of-range error for `column = value`.
    fn out_of_range(&self, column: &str, value: f64, expected: &str) -> Error {
        let value = crate::error::readable(value);
        self.error(format!(
            "{column} = {value} is out of range: expected {expected}"
        ))
    }

    /// A required length ratio, >= 1.
    fn ratio(&self, column: &str) -> Result<f64> {
        let value = self.required(column)?;
        if value >= 1.0 {
            Ok(value)
        } else {
            Err(self.out_of_range(column, value, "a ratio >= 1 (long tail over short tail)"))
        }
    }

    /// Checks `value >= min` when present.
    fn at_least(&self, column: &str, value: Option<f64>, min: f64) -> Result<()> {
        match value {
            Some(v) if v < min => Err(self.out_of_range(column, v, &format!("a value >= {min}"))),
            _ => Ok(()),
        }
    }

    /// Checks `value > 0` when present.
    fn positive(&self, column: &str, value: Option<f64>) -> Result<()> {
        match value {
            Some(v) if v <= 0.0 => Err(self.out_of_range(column, v, "a value > 0")),
            _ => Ok(()),
        }
    }

    /// Checks `value`, when present, is in `domain` (Hz for a frequency).
    fn within(
        &self,
        column: &str,
        value: Option<f64>,
        domain: &crate::domain::Domain,
    ) -> Result<()> {
        match value {
            Some(v) if !domain.contains(v) => {
                Err(self.out_of_range(column, v, &format!("a frequency in {} Hz", domain.text)))
            }
            _ => Ok(()),
        }
    }

    /// Checks that `value`, when present, is a whole number >= 1.
    fn count(&self, column: &str, value: Option<f64>) -> Result<()> {
        match value {
            Some(v) if v < 1.0 || v.fract() != 0.0 => {
                Err(self.out_of_range(column, v, "a whole number >= 1"))
            }
            _ => Ok(()),
        }
    }

    /// The optional tail lengths, um, each > 0; when both are present,
    /// `long / short` must equal `ratio` to [`LENGTH_RATIO_TOLERANCE`].
    fn lengths(&self, ratio: f64) -> Result<(Option<f64>, Option<f64>)> {
        let short = self.optional("short_length_um")?;
        self.positive("short_length_um", short)?;
        let long = self.optional("long_length_um")?;
        self.positive("long_length_um", long)?;
        if let (Some(s), Some(l)) = (short, long) {
            let implied = l / s;
            if (implied - ratio).abs() > LENGTH_RATIO_TOLERANCE * ratio {
                return Err(self.error(format!(
                    "long_length_um / short_length_um = {l} / {s} = {implied} \
                     disagrees with ratio = {ratio} (tolerance {LENGTH_RATIO_TOLERANCE:e} relative)"
                )));
            }
        }
        Ok((short, long))
    }
}

impl ReversalRecord {
    /// The row's short tail (um): `short_length_um`, or `long_length_um / ratio`.
    pub fn short_um(&self) -> Option<f64> {
        self.short_length_um
            .or(self.long_length_um.map(|l| l / self.ratio))
    }
}

impl SpeedRecord {
    /// The row's short tail (um): `short_length_um`, or `long_length_um / ratio`.
    pub fn short_um(&self) -> Option<f64> {
        self.short_length_um
            .or(self.long_length_um.map(|l| l / self.ratio))
    }
}
