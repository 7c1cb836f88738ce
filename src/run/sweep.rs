//! Sweeps and reversal searches as jobs: the grid in chunks of points
//! (sweep) or of ratios (reversal search), and the files they write.

use super::{Job, PartStream};
use crate::error::{Error, Result};
use crate::fs::set::OutputSet;
use crate::model::Model;
use crate::robot::Robot;
use crate::study::sweep::{Grid, ReversalRow, Sweep, SweepPoint};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Largest accepted ratio of a grid ([`crate::domain::RATIO`]).
pub const MAX_RATIO: f64 = crate::domain::RATIO.hi;
/// Largest accepted frequency of a grid (Hz,
/// [`crate::domain::FREQUENCY_HZ`]).
pub const MAX_FREQUENCY_HZ: f64 = crate::domain::FREQUENCY_HZ.hi;

/// Bytes of a sweep's CSV a point, about (a row of 13 numbers).
pub const CSV_BYTES_PER_POINT: f64 = 235.0;

/// A sweep or a reversal search: a robot, a model and a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The robot; its ratio is replaced by each of `ratios`.
    pub robot: Robot,
    /// The model and its settings.
    pub model: Model,
    /// Length ratios, strictly increasing, each in `[1, 100]`.
    pub ratios: Vec<f64>,
    /// Frequencies (Hz), strictly increasing, each in `[1e-6, 1e6]`.
    pub frequencies: Vec<f64>,
}

impl SweepSpec {
    /// The spec of `model` for `robot` over the grid `ratios` x
    /// `frequencies`, validated.
    pub fn new(robot: Robot, model: Model, ratios: &Grid, frequencies: &Grid) -> Result<SweepSpec> {
        let s = SweepSpec {
            robot,
            model,
            ratios: ratios.values().to_vec(),
            frequencies: frequencies.values().to_vec(),
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the model, the grid (ranges, order, size) and the robot at
    /// every ratio (the long tail must stay slender).
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        self.check_size()?;
        let (ratios, frequencies) = self.grids()?;
        crate::study::sweep::grid_points(&ratios, &frequencies)?;
        for &r in &self.ratios {
            self.robot
                .with_ratio(r)
                .validate()
                .map_err(|e| Error::InvalidInput {
                    name: "ratio".into(),
                    message: format!("at ratio {r}: {e}"),
                })?;
        }
        Ok(())
    }

    /// Refuses a grid above [`crate::study::sweep::MAX_SWEEP_POINTS`] points, with
    /// the point count, the limit, and the time and disk the grid would
    /// take (at the model's cost a point on one thread, and the CSV's
    /// [`CSV_BYTES_PER_POINT`]).
    pub fn check_size(&self) -> Result<()> {
        let points = self.ratios.len() as f64 * self.frequencies.len() as f64;
        let max = crate::study::sweep::MAX_SWEEP_POINTS;
        if points <= max as f64 {
            return Ok(());
        }
        let hours = points * self.model.seconds_per_point() / 3600.0;
        let gb = points * CSV_BYTES_PER_POINT / 1e9;
        Err(Error::InvalidInput {
            name: "grid points (ratios x frequencies)".into(),
            message: format!(
                "{} ratios x {} frequencies = {} points, above the limit of {max}: about {hours:.3} h of one thread and {gb:.3} GB of CSV; split the grid (several runs over parts of --ratio)",
                self.ratios.len(),
                self.frequencies.len(),
                self.ratios.len() as u128 * self.frequencies.len() as u128
            ),
        })
    }

    /// The two axes as grids, checked.
    pub fn grids(&self) -> Result<(Grid, Grid)> {
        let ratios = Grid::list("ratio", self.ratios.clone())?;
        let frequencies = Grid::list("frequency_hz", self.frequencies.clone())?;
        use crate::domain::RATIO;
        if let Some(&r) = self.ratios.iter().find(|&&r| !RATIO.contains(r)) {
            return Err(Error::invalid(
                "ratio",
                r,
                format!("every value in {}", RATIO.text),
            ));
        }
        let domain = self.model.frequency_domain();
        if let Some(&f) = self.frequencies.iter().find(|&&f| !domain.contains(f)) {
            return Err(Error::invalid(
                "frequency_hz",
                f,
                format!(
                    "every value in {} for the {} model",
                    domain.text,
                    self.model.name()
                ),
            ));
        }
        Ok((ratios, frequencies))
    }

    /// Number of grid points.
    pub fn points(&self) -> usize {
        self.ratios.len() * self.frequencies.len()
    }

    /// The sweep as a job (points in chunks), its output in memory.
    pub fn sweep_job(&self) -> Result<SweepJob<'_>> {
        let (ratios, frequencies) = self.grids()?;
        Ok(SweepJob {
            spec: self,
            ratios,
            frequencies,
            sink: None,
            keep_points: true,
        })
    }

    /// The sweep as a job whose CSV goes, as it is assembled, to the
    /// temporary of `path` added to `set` (flushed as it grows), keeping
    /// the points only if `keep_points`.
    fn streamed_job(
        &self,
        set: &mut OutputSet,
        path: &Path,
        keep_points: bool,
    ) -> Result<SweepJob<'_>> {
        let file = crate::fs::set::FlushingFile::new(set.create(path)?);
        let out = Box::new(std::io::BufWriter::with_capacity(1 << 20, file));
        Ok(SweepJob {
            sink: Some(Sink {
                out: std::sync::Mutex::new(out),
                path: path.to_owned(),
            }),
            keep_points,
            ..self.sweep_job()?
        })
    }

    /// The reversal search as a job (ratios in chunks).
    pub fn reversal_job(&self) -> Result<ReversalJob<'_>> {
        self.grids()?;
        Ok(ReversalJob { spec: self })
    }
}

impl SweepSpec {
    /// The reversal frequencies of `rows` as a readable table.
    pub fn reversal_table(&self, rows: &[ReversalRow]) -> String {
        let s = self;
        use std::fmt::Write;
        let f = &s.frequencies;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "reversal frequencies, {}, short tail {} um, searched {}..{} Hz on {} frequencies",
            s.model.describe(),
            s.robot.tails.short_length_um,
            f[0],
            f[f.len() - 1],
            f.len()
        );
        let _ = writeln!(t, "{:>10}  reversal_hz", "ratio");
        for r in rows {
            let cell = if r.balanced {
                "none (identical tails: no net thrust at any frequency)".to_string()
            } else if r.roots.is_empty() {
                "none in range".to_string()
            } else {
                r.roots
                    .iter()
                    .map(|x| format!("{x:.6}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let _ = writeln!(t, "{:>10}  {}", r.ratio, cell);
        }
        t
    }
}

/// A sweep in chunks of points.
pub struct SweepJob<'a> {
    spec: &'a SweepSpec,
    ratios: Grid,
    frequencies: Grid,
    /// Where the CSV goes: `None` keeps it in [`SweepOutput::csv`].
    sink: Option<Sink<'a>>,
    /// Keep every point in [`SweepOutput::sweep`] (always without a sink).
    keep_points: bool,
}

/// A CSV written as the sweep is assembled, and the file it goes to (for
/// errors).
struct Sink<'a> {
    out: std::sync::Mutex<Box<dyn Write + Send + 'a>>,
    path: PathBuf,
}

/// A chunk of a sweep: its points as its file gives them back, and its CSV
/// rows.
pub struct SweepPart {
    points: Vec<SweepPoint>,
    bytes: Vec<u8>,
}

/// A whole sweep: the points (as the CSV gives them back), the CSV and,
/// if the run refined them, the reversal frequencies.
#[derive(Debug, Clone)]
pub struct SweepOutput {
    /// The grid and its points (no points where a run streamed its CSV to
    /// a file without a picture: [`run_to_files`]).
    pub sweep: Sweep,
    /// The CSV file's bytes (empty where a run streamed them to a file).
    pub csv: Vec<u8>,
    /// The refined reversals, one row per ratio, if the run or merge was
    /// asked for them ([`super::RunOptions::refine_reversals`]).
    pub reversals: Option<Vec<ReversalRow>>,
    /// Ratios with a sign change of `U` on the grid.
    pub sign_change_ratios: usize,
}

/// A point as reading its CSV row back gives it: the um/s and um columns
/// are printed exactly (shortest round trip) and divided back, so the
/// values are those of [`crate::study::sweep::csv::read_sweep`] bit for bit.
fn as_read_back(p: &SweepPoint) -> SweepPoint {
    SweepPoint {
        velocity: (p.velocity * 1e6) / 1e6,
        head_lateral_amplitude: (p.head_lateral_amplitude * 1e6) / 1e6,
        velocity_scale: (p.velocity_scale * 1e6) / 1e6,
        periodic_error: (p.periodic_error * 1e6) / 1e6,
        ..*p
    }
}

impl<'a> SweepJob<'a> {
    /// Fails unless every point of `points`, the units from `first`, is at
    /// the ratio and frequency of its unit.
    fn check_keys(&self, name: &str, first: usize, points: &[SweepPoint]) -> Result<()> {
        let (r, f) = (&self.spec.ratios, &self.spec.frequencies);
        for (i, p) in points.iter().enumerate() {
            let u = first + i;
            let (ratio, freq) = (r[u / f.len()], f[u % f.len()]);
            if p.ratio.to_bits() != ratio.to_bits() || p.frequency.to_bits() != freq.to_bits() {
                return Err(Error::InvalidInput {
                    name: name.into(),
                    message: format!(
                        "row {} is at ratio {}, {} Hz where point {u} of this sweep is at ratio {ratio}, {freq} Hz",
                        i + 1,
                        p.ratio,
                        p.frequency
                    ),
                });
            }
        }
        Ok(())
    }

    /// Appends `bytes` to the CSV: the sink's file, or `csv`.
    fn put(&self, csv: &mut Vec<u8>, bytes: &[u8]) -> Result<()> {
        match &self.sink {
            None => {
                csv.extend_from_slice(bytes);
                Ok(())
            }
            Some(sink) => {
                let mut out = sink.out.lock().expect("no panic holds it");
                out.write_all(bytes).map_err(|source| Error::Io {
                    path: sink.path.clone(),
                    source,
                })
            }
        }
    }

    /// Flushes the sink's file.
    fn flush(&self) -> Result<()> {
        match &self.sink {
            None => Ok(()),
            Some(sink) => {
                let mut out = sink.out.lock().expect("no panic holds it");
                out.flush().map_err(|source| Error::Io {
                    path: sink.path.clone(),
                    source,
                })
            }
        }
    }
}

impl Job for SweepJob<'_> {
    type Part = SweepPart;
    type Output = SweepOutput;

    fn units(&self) -> usize {
        self.spec.points()
    }

    fn default_chunk_size(&self) -> usize {
        super::default_chunk("sweep", self.spec.model.is_steady())
    }

    fn compute(&self, range: Range<usize>) -> Result<SweepPart> {
        let s = self.spec;
        let first = range.start;
        let points = crate::study::sweep::sweep_points(
            &s.robot,
            &self.ratios,
            &self.frequencies,
            &s.model,
            range,
        )?;
        let bytes = crate::study::sweep::csv::sweep_rows(&points, first)?;
        Ok(SweepPart {
            points: points.iter().map(as_read_back).collect(),
            bytes,
        })
    }

    fn encode<'p>(&self, part: &'p SweepPart) -> Result<Cow<'p, [u8]>> {
        Ok(Cow::Borrowed(&part.bytes))
    }

    /// Also refuses rows not written as this version writes them (`1.20`
    /// for `1.2`, CRLF line ends): the chunk's bytes go into the CSV as
    /// they are.
    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<SweepPart> {
        let text = utf8(name, &bytes)?;
        let points = crate::study::sweep::csv::read_sweep_rows(name, text, range.len())?;
        self.check_keys(name, range.start, &points)?;
        if !crate::study::sweep::csv::is_canonical(text) {
            return Err(Error::InvalidInput {
                name: name.into(),
                message: "its rows are not in the form twotail writes them (edited, then given a new digest?)".into(),
            });
        }
        Ok(SweepPart { points, bytes })
    }

    fn assemble(&self, parts: &mut PartStream<'_, SweepPart>) -> Result<SweepOutput> {
        let mut csv = Vec::new();
        self.put(
            &mut csv,
            crate::study::sweep::csv::sweep_header().as_bytes(),
        )?;
        let mut scan = RowScan::new(self.spec);
        let mut points = Vec::new();
        for p in parts {
            let p = p?;
            self.put(&mut csv, &p.bytes)?;
            scan.add(&p.points)?;
            if self.keep_points {
                points.extend(p.points);
            }
        }
        self.flush()?;
        Ok(SweepOutput {
            sweep: Sweep {
                ratios: self.spec.ratios.clone(),
                frequencies: self.spec.frequencies.clone(),
                points,
            },
            csv,
            reversals: None,
            sign_change_ratios: scan.count,
        })
    }
}

/// The ratios with a sign change of `U` on the grid, counted row by row
/// as the points stream past (one row in memory).
struct RowScan {
    row: Vec<SweepPoint>,
    per_row: usize,
    tolerance: f64,
    count: usize,
}

impl RowScan {
    fn new(spec: &SweepSpec) -> RowScan {
        RowScan {
            row: Vec::with_capacity(spec.frequencies.len()),
            per_row: spec.frequencies.len(),
            tolerance: spec.model.zero_tolerance(),
            count: 0,
        }
    }

    fn add(&mut self, points: &[SweepPoint]) -> Result<()> {
        for p in points {
            self.row.push(*p);
            if self.row.len() == self.per_row {
                let scan =
                    crate::model::reversal::sign_changes(self.row.drain(..), self.tolerance)?;
                self.count += usize::from(!scan.brackets.is_empty());
            }
        }
        Ok(())
    }
}

pub(crate) fn utf8<'b>(name: &str, bytes: &'b [u8]) -> Result<&'b str> {
    std::str::from_utf8(bytes).map_err(|e| Error::InvalidInput {
        name: name.into(),
        message: format!("not UTF-8 text: {e}"),
    })
}

/// A reversal search in chunks of ratios.
pub struct ReversalJob<'a> {
    spec: &'a SweepSpec,
}

/// A whole reversal search: its rows and the CSV.
#[derive(Debug, Clone)]
pub struct ReversalOutput {
    /// One row per ratio.
    pub rows: Vec<ReversalRow>,
    /// The CSV file's bytes.
    pub csv: Vec<u8>,
}

impl Job for ReversalJob<'_> {
    type Part = Vec<ReversalRow>;
    type Output = ReversalOutput;

    fn units(&self) -> usize {
        self.spec.ratios.len()
    }

    fn default_chunk_size(&self) -> usize {
        super::default_chunk("reversal", self.spec.model.is_steady())
    }

    fn unit_cost(&self) -> u64 {
        self.spec.frequencies.len() as u64
    }

    fn compute(&self, range: Range<usize>) -> Result<Vec<ReversalRow>> {
        let s = self.spec;
        let ratios = Grid::list("ratio", s.ratios[range].to_vec())?;
        let frequencies = Grid::list("frequency_hz", s.frequencies.clone())?;
        crate::study::sweep::reversals(
            &s.robot,
            &ratios,
            &frequencies,
            &s.model,
            &crate::progress::Silent,
        )
    }

    fn encode<'p>(&self, rows: &'p Vec<ReversalRow>) -> Result<Cow<'p, [u8]>> {
        Ok(Cow::Owned(super::json_lines(rows)))
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: Vec<u8>) -> Result<Vec<ReversalRow>> {
        let rows: Vec<ReversalRow> =
            super::from_json_lines(name, "reversal row", &bytes, range.len())?;
        for (row, &ratio) in rows.iter().zip(&self.spec.ratios[range]) {
            if row.ratio.to_bits() != ratio.to_bits() {
                return Err(Error::InvalidInput {
                    name: name.into(),
                    message: format!(
                        "holds the row of ratio {} where this search has ratio {ratio}",
                        row.ratio
                    ),
                });
            }
        }
        Ok(rows)
    }

    fn assemble(&self, parts: &mut PartStream<'_, Vec<ReversalRow>>) -> Result<ReversalOutput> {
        let mut rows: Vec<ReversalRow> = Vec::new();
        for p in parts {
            rows.extend(p?);
        }
        let mut csv = crate::study::sweep::csv::REVERSAL_HEADER
            .as_bytes()
            .to_vec();
        csv.extend(crate::study::sweep::csv::reversal_rows(&rows)?);
        Ok(ReversalOutput { rows, csv })
    }
}

/// What [`write_sweep`] found and wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepWritten {
    /// The CSV.
    pub out: std::path::PathBuf,
    /// The picture, if any.
    pub picture: Option<std::path::PathBuf>,
    /// Ratios with a reversal: refined ones if refined, sign changes on the
    /// grid otherwise (the same count).
    pub reversing_ratios: usize,
    /// The refined reversals (with a picture, or refined by the run).
    pub reversals: Option<Vec<ReversalRow>>,
}

/// Writes a finished sweep as one set of files ([`crate::fs::OutputSet`]): the
/// CSV at `out`, its provenance (the `manifest` text and the build) beside
/// it, and with `picture` the velocity map with the refined reversal curve
/// (SVG or PNG by extension; `plot` feature). The reversals are the
/// output's if the run refined them, else refined here (neither resumable
/// nor with progress: ask the run for them).
pub fn write_sweep(
    spec: &SweepSpec,
    output: &SweepOutput,
    manifest: &str,
    out: &Path,
    picture: Option<&Path>,
) -> Result<SweepWritten> {
    let mut set = OutputSet::new();
    set.write(out, &output.csv)?;
    let picture = picture.map(|p| (p, crate::plot::PictureSize::default()));
    finish_set(spec, output, manifest, out, picture, set)
}

/// Completes `set`, which holds the sweep's CSV at `out` (its main output):
/// adds the provenance and the picture, then commits the set.
fn finish_set(
    spec: &SweepSpec,
    output: &SweepOutput,
    manifest: &str,
    out: &Path,
    picture: Option<(&Path, crate::plot::PictureSize)>,
    mut set: OutputSet,
) -> Result<SweepWritten> {
    // Refined reversals are drawn on the picture; without one, the ratios
    // with a sign change on the grid are counted (the time-domain
    // refinement costs many more runs than a small grid).
    let reversals = match (picture, &output.reversals) {
        (_, Some(rows)) => Some(rows.clone()),
        (Some(_), None) => Some(crate::study::sweep::reversals_from_sweep(
            &spec.robot,
            &output.sweep,
            &spec.model,
        )?),
        (None, None) => None,
    };
    let reversing_ratios = match &reversals {
        Some(rows) => rows.iter().filter(|r| !r.roots.is_empty()).count(),
        None => output.sign_change_ratios,
    };
    let prov = super::provenance::text(manifest)?;
    set.write(&super::provenance::provenance_path(out), prov.as_bytes())?;
    if let (Some((p, size)), Some(rows)) = (picture, &reversals) {
        set.write_with(p, |tmp| draw_sweep(spec, output, rows, (tmp, size).into()))?;
    }
    set.commit()?;
    Ok(SweepWritten {
        out: out.to_owned(),
        picture: picture.map(|(p, _)| p.to_owned()),
        reversing_ratios,
        reversals,
    })
}

/// Where a finished sweep goes: its CSV and, if any, its picture.
#[derive(Debug, Clone, Copy)]
pub struct SweepFiles<'p> {
    /// The CSV.
    pub out: &'p Path,
    /// The picture (SVG or PNG by extension), which needs the points in
    /// memory and refines the reversals.
    pub picture: Option<&'p Path>,
    /// The picture's size (default: its own, 900 x 650 px).
    pub picture_size: crate::plot::PictureSize,
}

impl SweepFiles<'_> {
    /// Checks the CSV (`out`), its provenance record and the picture
    /// (`plot`, with its size) against `inputs` and each other, before any
    /// work.
    ///
    /// # Errors
    /// An input error naming the file's setting.
    pub fn check(&self, inputs: crate::fs::files::Files) -> Result<()> {
        self.picture_size.validate()?;
        super::provenance::with_record(inputs, "out", self.out)
            .output("plot", self.picture)
            .check()
    }
}

/// How [`run_to_files`] ended.
#[derive(Debug, Clone)]
pub enum SweepRun {
    /// A share is done; merge the parts folders when all are.
    Share(super::ShareReport),
    /// The whole sweep is written.
    Written(SweepWritten),
}

/// Runs a sweep into its files, as [`super::run`] runs it (shards, resume,
/// the parts folder), but with the CSV written to its temporary as the
/// chunks are assembled: with no picture and no refinement, memory is
/// bounded by a few chunks whatever the grid. The CSV, its provenance and
/// the picture are then written as one set ([`crate::fs::OutputSet`]).
pub fn run_to_files(
    spec: &SweepSpec,
    options: &super::RunOptions,
    files: &SweepFiles,
) -> Result<SweepRun> {
    let job_spec = super::JobSpec::Sweep(spec.clone());
    job_spec.validate()?;
    super::in_parts_folder(options, || {
        if !options.shard.is_whole() {
            return match super::run_job(&spec.sweep_job()?, &job_spec, options)? {
                super::RunResult::Share(r) => Ok(SweepRun::Share(r)),
                super::RunResult::Done(..) => unreachable!("a share assembles nothing"),
            };
        }
        let mut set = OutputSet::new();
        let refine = files.picture.is_some() || options.refine_reversals;
        let job = spec.streamed_job(&mut set, files.out, refine)?;
        let super::RunResult::Done(mut output, manifest, parts) =
            super::run_job(&job, &job_spec, options)?
        else {
            unreachable!("a whole run assembles")
        };
        if refine {
            let chunk = super::chunk_size(&job, options.chunk_size)?;
            let rows =
                super::refine::refine(spec, &output.sweep, parts.dir(), chunk, options.progress)?;
            output.reversals = Some(rows);
        }
        let written = finish_set(spec, &output, &manifest, files.out, files.drawn(), set)?;
        if !options.keep_parts {
            parts.remove()?;
        }
        Ok(SweepRun::Written(written))
    })
}

/// Merges the parts folders `dirs` of a sharded sweep into its files, as
/// [`run_to_files`] writes them (the CSV streamed; the reversals refined in
/// the first folder if there is a picture or `options` asks).
pub fn merge_to_files(
    dirs: &[PathBuf],
    options: &super::MergeOptions,
    files: &SweepFiles,
) -> Result<SweepWritten> {
    let (manifest, merged) = super::joined_parts(dirs, options)?;
    let super::JobSpec::Sweep(spec) = &manifest.job else {
        return Err(Error::InvalidInput {
            name: dirs[0].display().to_string(),
            message: format!("holds a {} job, not a sweep", manifest.job.name()),
        });
    };
    let mut set = OutputSet::new();
    let refine = files.picture.is_some() || options.refine_reversals;
    let job = spec.streamed_job(&mut set, files.out, refine)?;
    let mut output = super::assemble_merged(&job, &manifest, &merged)?;
    if refine {
        let chunk = manifest.chunk_size;
        let rows = super::refine::refine(spec, &output.sweep, &dirs[0], chunk, options.progress)?;
        output.reversals = Some(rows);
    }
    finish_set(
        spec,
        &output,
        &merged.manifest,
        files.out,
        files.drawn(),
        set,
    )
}

impl SweepFiles<'_> {
    /// The picture with its size, if any.
    fn drawn(&self) -> Option<(&Path, crate::plot::PictureSize)> {
        self.picture.map(|p| (p, self.picture_size))
    }
}

#[cfg(feature = "plot")]
fn draw_sweep(
    spec: &SweepSpec,
    output: &SweepOutput,
    rows: &[ReversalRow],
    p: crate::plot::PictureFile<'_>,
) -> Result<()> {
    let title = if spec.model.is_steady() {
        "mean velocity, steady model (+: long tail pushes)"
    } else {
        "mean velocity, time-domain model (+: long tail pushes)"
    };
    crate::study::pictures::velocity_map(p, &output.sweep, rows, title)
}

/// The bytes of the sweep's picture as `twotail sweep` draws it (the
/// velocity map with the reversal curve `rows`, SVG or PNG by the
/// extension of `name`, its own size), rendered in memory.
///
/// # Errors
/// A failed picture.
#[cfg(feature = "plot")]
pub fn sweep_picture(
    spec: &SweepSpec,
    output: &SweepOutput,
    rows: &[ReversalRow],
    name: &Path,
) -> Result<Vec<u8>> {
    let size = crate::plot::PictureSize::default();
    crate::plot::render(name, size, |file| draw_sweep(spec, output, rows, file))
}

#[cfg(not(feature = "plot"))]
fn draw_sweep(
    _: &SweepSpec,
    _: &SweepOutput,
    _: &[ReversalRow],
    (p, _): (&Path, crate::plot::PictureSize),
) -> Result<()> {
    Err(Error::InvalidInput {
        name: p.display().to_string(),
        message: "pictures need the crate's `plot` feature".into(),
    })
}

impl SweepWritten {
    /// What a finished sweep prints: its size and speed (`timing`: seconds
    /// and threads of a run; `None` for a merge), how many ratios reverse,
    /// and the files written.
    pub fn report(&self, spec: &SweepSpec, timing: Option<(f64, usize)>) -> String {
        let (nr, nf) = (spec.ratios.len(), spec.frequencies.len());
        let total = nr * nf;
        let mut out = match timing {
            Some((e, threads)) => format!(
                "{total} points ({nr} ratios x {nf} frequencies) in {e:.3} s, {:.0} points/s on {threads} threads\n",
                total as f64 / e,
            ),
            None => format!("{total} points ({nr} ratios x {nf} frequencies) merged\n"),
        };
        let f = &spec.frequencies;
        out += &format!(
            "{} of {nr} ratios reverse in {}..{} Hz\n",
            self.reversing_ratios,
            f[0],
            f[f.len() - 1]
        );
        let prov = super::provenance::provenance_path(&self.out);
        out + &match &self.picture {
            Some(p) => format!(
                "wrote {} and {} (what produced them: {})\n",
                self.out.display(),
                p.display(),
                prov.display()
            ),
            None => format!("wrote {}\n", written_with_provenance(&self.out)),
        }
    }
}

/// `out (what produced it: out.provenance.json)`.
pub fn written_with_provenance(out: &Path) -> String {
    let prov = super::provenance::provenance_path(out);
    format!("{} (what produced it: {})", out.display(), prov.display())
}

/// A reversal search computed whole in memory ([`super::compute`]): the
/// same job, and the same rows, as with a parts folder.
pub fn reversals_in_memory(
    spec: &SweepSpec,
    progress: &dyn crate::progress::Progress,
) -> Result<ReversalOutput> {
    let options = super::ComputeOptions {
        progress,
        ..super::ComputeOptions::default()
    };
    match super::compute(&super::JobSpec::Reversal(spec.clone()), &options)?.0 {
        super::Output::Reversal(o) => Ok(o),
        _ => unreachable!("a reversal job gives reversals"),
    }
}

/// Writes a finished reversal search as one set: the CSV at `out` and its
/// provenance ([`crate::fs::OutputSet`]).
pub fn write_reversal(output: &ReversalOutput, manifest: &str, out: &Path) -> Result<()> {
    reversal_outputs(output, manifest, out)?.commit()
}

/// The files of [`write_reversal`], in memory: the CSV (the main output)
/// and its provenance.
pub fn reversal_outputs(
    output: &ReversalOutput,
    manifest: &str,
    out: &Path,
) -> Result<crate::fs::Outputs> {
    let mut files = crate::fs::Outputs::new();
    files.add(out, output.csv.clone());
    let prov = super::provenance::text(manifest)?;
    files.add(super::provenance::provenance_path(out), prov.into_bytes());
    Ok(files)
}
