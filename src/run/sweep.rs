//! Sweeps and reversal searches as jobs: the grid in chunks of points
//! (sweep) or of ratios (reversal search), and the files they write.

use super::Job;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::robot::Robot;
use crate::sweep::{Grid, ReversalRow, Sweep, SweepPoint};
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::path::Path;

/// Largest accepted ratio of a grid ([`crate::robot::domain::RATIO`]).
pub const MAX_RATIO: f64 = crate::robot::domain::RATIO.hi;
/// Largest accepted frequency of a grid (Hz,
/// [`crate::robot::domain::FREQUENCY_HZ`]).
pub const MAX_FREQUENCY_HZ: f64 = crate::robot::domain::FREQUENCY_HZ.hi;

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
        let (ratios, frequencies) = self.grids()?;
        crate::sweep::grid_points(&ratios, &frequencies)?;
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

    /// The two axes as grids, checked.
    pub fn grids(&self) -> Result<(Grid, Grid)> {
        let ratios = Grid::list("ratio", self.ratios.clone())?;
        let frequencies = Grid::list("frequency_hz", self.frequencies.clone())?;
        use crate::robot::domain::RATIO;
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

    /// The sweep as a job (points in chunks).
    pub fn sweep_job(&self) -> Result<SweepJob<'_>> {
        let (ratios, frequencies) = self.grids()?;
        Ok(SweepJob {
            spec: self,
            ratios,
            frequencies,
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
    /// The grid and its points.
    pub sweep: Sweep,
    /// The CSV file's bytes.
    pub csv: Vec<u8>,
    /// The refined reversals, one row per ratio, if the run or merge was
    /// asked for them ([`super::RunOptions::refine_reversals`]).
    pub reversals: Option<Vec<ReversalRow>>,
}

/// A point as reading its CSV row back gives it: the um/s and um columns
/// are printed exactly (shortest round trip) and divided back, so the
/// values are those of [`crate::io::read_sweep`] bit for bit.
fn as_read_back(p: &SweepPoint) -> SweepPoint {
    SweepPoint {
        velocity: (p.velocity * 1e6) / 1e6,
        head_lateral_amplitude: (p.head_lateral_amplitude * 1e6) / 1e6,
        velocity_scale: (p.velocity_scale * 1e6) / 1e6,
        periodic_error: (p.periodic_error * 1e6) / 1e6,
        ..*p
    }
}

impl Job for SweepJob<'_> {
    type Part = SweepPart;
    type Output = SweepOutput;

    fn units(&self) -> usize {
        self.spec.points()
    }

    fn default_chunk_size(&self) -> usize {
        if self.spec.model.is_steady() {
            16_384
        } else {
            4
        }
    }

    fn compute(&self, range: Range<usize>) -> Result<SweepPart> {
        let s = self.spec;
        let first = range.start;
        let points =
            crate::sweep::sweep_points(&s.robot, &self.ratios, &self.frequencies, &s.model, range)?;
        let bytes = crate::io::sweep_rows(&points, first)?;
        Ok(SweepPart {
            points: points.iter().map(as_read_back).collect(),
            bytes,
        })
    }

    fn encode(&self, part: &SweepPart) -> Result<Vec<u8>> {
        Ok(part.bytes.clone())
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: &[u8]) -> Result<SweepPart> {
        let text = utf8(name, bytes)?;
        let points = crate::io::read_sweep_rows(name, text, range.len())?;
        Ok(SweepPart {
            points,
            bytes: bytes.to_vec(),
        })
    }

    fn assemble(&self, parts: Vec<SweepPart>) -> Result<SweepOutput> {
        let mut csv = crate::io::sweep_header().into_bytes();
        let mut points = Vec::with_capacity(self.units());
        for p in parts {
            csv.extend_from_slice(&p.bytes);
            points.extend(p.points);
        }
        Ok(SweepOutput {
            sweep: Sweep {
                ratios: self.spec.ratios.clone(),
                frequencies: self.spec.frequencies.clone(),
                points,
            },
            csv,
            reversals: None,
        })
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
        if self.spec.model.is_steady() { 64 } else { 1 }
    }

    fn unit_cost(&self) -> u64 {
        self.spec.frequencies.len() as u64
    }

    fn compute(&self, range: Range<usize>) -> Result<Vec<ReversalRow>> {
        let s = self.spec;
        let ratios = Grid::list("ratio", s.ratios[range].to_vec())?;
        let frequencies = Grid::list("frequency_hz", s.frequencies.clone())?;
        crate::sweep::reversals(&s.robot, &ratios, &frequencies, &s.model, &|_| {})
    }

    fn encode(&self, rows: &Vec<ReversalRow>) -> Result<Vec<u8>> {
        Ok(super::json_lines(rows))
    }

    fn decode(&self, name: &str, range: Range<usize>, bytes: &[u8]) -> Result<Vec<ReversalRow>> {
        super::from_json_lines(name, "reversal row", bytes, range.len())
    }

    fn assemble(&self, parts: Vec<Vec<ReversalRow>>) -> Result<ReversalOutput> {
        let rows: Vec<ReversalRow> = parts.into_iter().flatten().collect();
        let mut csv = crate::io::REVERSAL_HEADER.as_bytes().to_vec();
        csv.extend(crate::io::reversal_rows(&rows)?);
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

/// Writes a finished sweep: the CSV at `out`, its provenance (the
/// `manifest` text) beside it, and with `picture` the velocity map with the
/// refined reversal curve (SVG or PNG by extension; `plot` feature). The
/// reversals are the output's if the run refined them, else refined here
/// (neither resumable nor with progress: ask the run for them).
pub fn write_sweep(
    spec: &SweepSpec,
    output: &SweepOutput,
    manifest: &str,
    out: &Path,
    picture: Option<&Path>,
) -> Result<SweepWritten> {
    // Refined reversals are drawn on the picture; without one, the ratios
    // with a sign change on the grid are counted (the time-domain
    // refinement costs many more runs than a small grid).
    let reversals = match (picture, &output.reversals) {
        (_, Some(rows)) => Some(rows.clone()),
        (Some(_), None) => Some(crate::sweep::reversals_from_sweep(
            &spec.robot,
            &output.sweep,
            &spec.model,
        )?),
        (None, None) => None,
    };
    let reversing_ratios = match &reversals {
        Some(rows) => rows.iter().filter(|r| !r.roots.is_empty()).count(),
        None => crate::sweep::ratios_with_sign_change(&output.sweep, &spec.model)?,
    };
    write_bytes(out, &output.csv)?;
    super::provenance::write_provenance(out, manifest)?;
    if let (Some(p), Some(rows)) = (picture, &reversals) {
        draw_sweep(spec, output, rows, p)?;
    }
    Ok(SweepWritten {
        out: out.to_owned(),
        picture: picture.map(Path::to_owned),
        reversing_ratios,
        reversals,
    })
}

#[cfg(feature = "plot")]
fn draw_sweep(
    spec: &SweepSpec,
    output: &SweepOutput,
    rows: &[ReversalRow],
    p: &Path,
) -> Result<()> {
    let title = if spec.model.is_steady() {
        "mean velocity, steady model (+: long tail pushes)"
    } else {
        "mean velocity, time-domain model (+: long tail pushes)"
    };
    crate::plot::velocity_map_titled(p, &output.sweep, rows, title)
}

#[cfg(not(feature = "plot"))]
fn draw_sweep(_: &SweepSpec, _: &SweepOutput, _: &[ReversalRow], p: &Path) -> Result<()> {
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

/// Writes a finished reversal search: the CSV at `out` and its provenance.
pub fn write_reversal(output: &ReversalOutput, manifest: &str, out: &Path) -> Result<()> {
    write_bytes(out, &output.csv)?;
    super::provenance::write_provenance(out, manifest)
}

/// Writes `bytes` to `path`, atomically.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::io::atomic_write(path, |w| {
        w.write_all(bytes).map_err(|source| Error::Io {
            path: path.to_owned(),
            source,
        })
    })
}
