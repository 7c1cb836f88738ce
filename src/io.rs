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
    let mut builder = tempfile::Builder::new();
    builder.prefix(".twotail-").suffix(".tmp");
    // A temporary file is private (0600) by default; the output is an
    // ordinary file, so ask for 0666 and let the umask decide, as `File::create` does.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(io_err)?;
    {
        let mut buf = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut buf)?;
        buf.flush().map_err(io_err)?;
    }
    tmp.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

/// Largest input file read into memory (robot and coils files, points,
/// schedules, experiments, reversals, indentation curves): 256 MiB.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The bytes of `path`, refused if it holds more than `cap` bytes (read
/// at most `cap + 1` of them: a device such as `/dev/zero` is refused, not
/// read to the end).
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>> {
    use std::io::Read;
    let io_err = |source: std::io::Error| Error::Io {
        path: path.to_owned(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io_err)?;
    let size = file.metadata().map_err(io_err)?.len();
    let mut bytes = Vec::with_capacity(size.min(cap) as usize);
    // A regular file larger than the cap is refused unread.
    if size <= cap {
        file.take(cap + 1).read_to_end(&mut bytes).map_err(io_err)?;
    }
    if size > cap || bytes.len() as u64 > cap {
        return Err(Error::InvalidInput {
            name: path.display().to_string(),
            message: format!(
                "holds more than {cap} bytes ({} MiB), the most twotail reads into memory from one file",
                cap >> 20
            ),
        });
    }
    Ok(bytes)
}

/// The text of the input file `path`, at most [`MAX_INPUT_BYTES`], UTF-8.
pub fn read_input(path: &Path) -> Result<String> {
    let bytes = read_capped(path, MAX_INPUT_BYTES)?;
    String::from_utf8(bytes).map_err(|e| Error::InvalidInput {
        name: path.display().to_string(),
        message: format!("not UTF-8 text: {e}"),
    })
}

/// Appends `value` in its shortest round-trip form (Ryu: `1.5`, `20.0`,
/// `1.2364659126331194e-25`), or fails naming the column and row.
fn push(buf: &mut Vec<u8>, column: &str, row: usize, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::NonFinite {
            quantity: column.to_string(),
            context: format!("row {row}"),
        });
    }
    buf.extend_from_slice(ryu::Buffer::new().format_finite(value).as_bytes());
    Ok(())
}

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

fn relabel(e: Error, path: &Path) -> Error {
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

fn write_err(source: std::io::Error) -> Error {
    Error::Io {
        path: "<output>".into(),
        source,
    }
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
pub fn sweep_rows(points: &[crate::sweep::SweepPoint], first: usize) -> Result<Vec<u8>> {
    use rayon::prelude::*;
    let chunks: Vec<Vec<u8>> = points
        .par_chunks(ROWS_PER_CHUNK)
        .enumerate()
        .map(|(ci, chunk)| {
            let mut buf = Vec::with_capacity(chunk.len() * 256);
            for (j, p) in chunk.iter().enumerate() {
                let i = first + ci * ROWS_PER_CHUNK + j;
                let values = [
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
                ];
                for (c, v) in values.into_iter().enumerate() {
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
pub fn read_sweep_rows(
    name: &str,
    text: &str,
    count: usize,
) -> Result<Vec<crate::sweep::SweepPoint>> {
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
        points.push(crate::sweep::SweepPoint {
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

/// Largest number of points read from a points file.
pub const MAX_POINTS: usize = 10_000_000;

/// Reads a points file: CSV with the columns `x_mm,y_mm,z_mm` (a header row,
/// any other columns ignored), returning the points in metres. Errors name
/// the file, the line and the problem.
pub fn read_points(path: &Path) -> Result<Vec<nalgebra::Vector3<f64>>> {
    let rows = crate::table::read_columns(path, ["x_mm", "y_mm", "z_mm"], MAX_POINTS)?;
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

/// Writes field samples at points (m) as CSV with [`FIELD_COLUMNS`].
pub fn write_field_csv(
    path: &Path,
    points: &[nalgebra::Vector3<f64>],
    samples: &[crate::magnet::FieldSample],
) -> Result<()> {
    if points.len() != samples.len() {
        return Err(Error::InvalidInput {
            name: path.display().to_string(),
            message: format!("{} points but {} samples", points.len(), samples.len()),
        });
    }
    atomic_write(path, |w| {
        let mut buf = FIELD_COLUMNS.join(",").into_bytes();
        buf.push(b'\n');
        for (i, (p, s)) in points.iter().zip(samples).enumerate() {
            let mut values = vec![
                p.x * 1e3,
                p.y * 1e3,
                p.z * 1e3,
                s.field.x * 1e3,
                s.field.y * 1e3,
                s.field.z * 1e3,
            ];
            for r in 0..3 {
                for c in 0..3 {
                    values.push(s.gradient[(r, c)]);
                }
            }
            for (c, v) in values.into_iter().enumerate() {
                if c > 0 {
                    buf.push(b',');
                }
                push(&mut buf, FIELD_COLUMNS[c], i, v)?;
            }
            buf.push(b'\n');
        }
        w.write_all(&buf).map_err(write_err)
    })
    .map_err(|e| relabel(e, path))
}

/// Writes a numeric table atomically: the header `columns`, then one line
/// per row, each value in its shortest round-trip form and `None` as an
/// empty cell (a quantity that does not exist, such as the reversal of a
/// robot without one). A row of the wrong length or a NaN or infinite value
/// is an error and nothing is written.
pub fn write_table(path: &Path, columns: &[String], rows: &[Vec<Option<f64>>]) -> Result<()> {
    let mut buf = columns.join(",").into_bytes();
    buf.push(b'\n');
    buf.extend(table_rows(&path.display().to_string(), columns, rows)?);
    atomic_write(path, |w| w.write_all(&buf).map_err(write_err))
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
            "ratio,reversal_hz\n1.0,\n1.5,4.5\n1.5,9.25\n"
        );
    }
}

/// The format of a picture file: SVG or PNG.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PictureFormat {
    /// Scalable vector graphics.
    #[default]
    Svg,
    /// PNG bitmap.
    Png,
}

impl PictureFormat {
    /// The file extension.
    pub fn ext(self) -> &'static str {
        match self {
            PictureFormat::Svg => "svg",
            PictureFormat::Png => "png",
        }
    }
}

/// Smallest and largest accepted side of a picture, in pixels (below 400 px
/// the labels of the pictures no longer fit).
pub const PICTURE_PX: std::ops::RangeInclusive<u32> = 400..=10000;

/// The size asked of a picture, in pixels: the PNG's pixels, and the SVG's
/// `width` and `height` (its user units are these pixels). Text keeps its
/// size in pixels (15 px tick labels): a larger picture has more room, not
/// larger letters.
///
/// A side left `None` is the picture's own (each picture has a default
/// size) or, when only the other side is given, follows it in the
/// picture's default proportions (within [`PICTURE_PX`]).
/// [`PictureSize::default`] is every picture's own size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PictureSize {
    /// Width in pixels, in [`PICTURE_PX`]; default: the picture's own.
    pub width_px: Option<u32>,
    /// Height in pixels, in [`PICTURE_PX`]; default: the picture's own.
    pub height_px: Option<u32>,
}

impl PictureSize {
    /// A size with both sides given.
    pub fn new(width_px: u32, height_px: u32) -> PictureSize {
        PictureSize {
            width_px: Some(width_px),
            height_px: Some(height_px),
        }
    }

    /// True if both sides are the pictures' own.
    pub fn is_default(&self) -> bool {
        *self == PictureSize::default()
    }

    /// Checks that each given side is in [`PICTURE_PX`].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `width_px` or `height_px`.
    pub fn validate(&self) -> Result<()> {
        for (name, side) in [("width_px", self.width_px), ("height_px", self.height_px)] {
            if let Some(v) = side.filter(|v| !PICTURE_PX.contains(v)) {
                return Err(Error::invalid(
                    name,
                    f64::from(v),
                    format!(
                        "a whole number of pixels in [{}, {}]",
                        PICTURE_PX.start(),
                        PICTURE_PX.end()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The (width, height) in pixels of a picture whose own size is
    /// `own`: the sides given, a missing side in `own`'s proportions.
    pub fn resolve(&self, own: (u32, u32)) -> (u32, u32) {
        let follow = |given: u32, along: u32, across: u32| {
            let v = (f64::from(given) * f64::from(across) / f64::from(along.max(1))).round();
            (v as u32).clamp(*PICTURE_PX.start(), *PICTURE_PX.end())
        };
        match (self.width_px, self.height_px) {
            (Some(w), Some(h)) => (w, h),
            (Some(w), None) => (w, follow(w, own.0, own.1)),
            (None, Some(h)) => (follow(h, own.1, own.0), h),
            (None, None) => own,
        }
    }
}

/// Writes `doc` as pretty JSON and a newline to `path`, atomically.
pub fn write_json(path: &Path, doc: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(doc).expect("JSON values serialise");
    atomic_write(path, |w| {
        writeln!(w, "{text}").map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })
    })
}

/// Creates the folder `dir` and its parents if missing.
pub fn create_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_owned(),
        source,
    })
}

/// Writes `text` to `path`, atomically.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    atomic_write(path, |w| {
        w.write_all(text.as_bytes()).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })
    })
}

/// The folder a path lies in (`.` for a bare name).
pub fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Fails unless `path`'s directory exists and `path` is not a folder, so
/// that no work is wasted (`name` labels the error).
pub fn check_output(name: &str, path: &Path) -> Result<()> {
    let dir = parent_of(path);
    if !dir.is_dir() {
        return Err(bad(
            name,
            format!(
                "directory '{}' of '{}' does not exist",
                dir.display(),
                path.display()
            ),
        ));
    }
    if path.is_dir() {
        return Err(bad(
            name,
            format!("'{}' is a directory, expected a file path", path.display()),
        ));
    }
    Ok(())
}

/// Fails unless `path` is a picture path (.svg or .png) in an existing directory.
pub fn check_picture(name: &str, path: &Path) -> Result<()> {
    check_output(name, path)?;
    // The renderer draws PNG for `.png` in any case, SVG otherwise.
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !(ext.eq_ignore_ascii_case("svg") || ext.eq_ignore_ascii_case("png")) {
        return Err(bad(
            name,
            format!("'{}' must end in .svg or .png (any case)", path.display()),
        ));
    }
    Ok(())
}

/// Checks, before any work, that the output folder `out` can be made (it
/// is not a file; its parent exists) and that none of `files` in it is a
/// directory, so that writing cannot fail half-way for those reasons.
pub fn check_output_dir(name: &str, out: &Path, files: &[String]) -> Result<()> {
    if out.exists() && !out.is_dir() {
        return Err(bad(
            name,
            format!("'{}' exists and is not a folder", out.display()),
        ));
    }
    let parent = parent_of(out);
    if !out.exists() && !parent.is_dir() {
        return Err(bad(
            name,
            format!(
                "the folder '{}' of '{}' does not exist",
                parent.display(),
                out.display()
            ),
        ));
    }
    for f in files {
        let p = out.join(f);
        if p.is_dir() {
            return Err(bad(
                name,
                format!(
                    "'{}' is a directory, where the output file {f} goes",
                    p.display()
                ),
            ));
        }
    }
    Ok(())
}

fn bad(name: &str, message: String) -> Error {
    Error::InvalidInput {
        name: name.into(),
        message,
    }
}
