//! The paper's measurements, the paper's model and this crate's models side
//! by side: reversal frequencies per measured group (under each geometry
//! hypothesis), speeds of the speed robot, residuals in measured sds.

use crate::error::Result;
use crate::experiment::{ReversalRecord, SpeedRecord};
use crate::geometry::Geometry;
use crate::io::PictureFormat;
use crate::model::Model;
use crate::predict::Predictor;
use crate::robot::Robot;
use rayon::prelude::*;
use serde_json::json;
use std::path::Path;

/// How the user named a comparison's inputs, echoed in `compare.json`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CompareLabels {
    /// The reversal robot's file, as given.
    pub config: Option<String>,
    /// The speed robot's file, as given.
    pub speeds_config: Option<String>,
    /// The models, as given.
    pub models: String,
    /// The geometry hypotheses, as given.
    pub geometry: String,
    /// Segments per tail of the time-domain model.
    pub segments: usize,
}

/// A comparison to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareSpec {
    /// The robot of the reversal frequencies (its short tail, head, ...).
    pub reference: Robot,
    /// The robot of the speeds.
    pub speed_robot: Robot,
    /// The measured reversal frequencies.
    pub measured: Vec<ReversalRecord>,
    /// The paper's own predictions (Figure 2a).
    pub paper: Vec<ReversalRecord>,
    /// The measured speeds.
    pub speeds: Vec<SpeedRecord>,
    /// The models, each at most once.
    pub models: Vec<Model>,
    /// The geometry hypotheses of the reversal rows.
    pub geometries: Vec<Geometry>,
    /// Format of the pictures.
    pub picture_format: PictureFormat,
    /// What the user typed.
    pub labels: CompareLabels,
}

/// One model under one geometry hypothesis.
#[derive(Debug, Clone)]
pub struct Column {
    /// `steady_fixed_short`, ...
    pub name: String,
    /// The model.
    pub predictor: Predictor,
    /// The hypothesis.
    pub geometry: Geometry,
}

/// A ratio of the reversal table and everything known there.
#[derive(Debug, Clone)]
pub struct Row {
    /// The ratio.
    pub ratio: f64,
    /// The row's own short tail (um), if it states its lengths.
    pub short: Option<f64>,
    /// The measured group.
    pub measured: Option<ReversalRecord>,
    /// The paper's prediction.
    pub paper: Option<ReversalRecord>,
    /// Lowest reversal in the band of each column (None: none in the band).
    pub models: Vec<Option<f64>>,
    /// How many reversals each column has in the band.
    pub counts: Vec<usize>,
}

/// A computed comparison.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The columns of the reversal table.
    pub columns: Vec<Column>,
    /// Its rows.
    pub rows: Vec<Row>,
    /// The model of each speed column.
    pub predictors: Vec<Predictor>,
    /// Speeds (um/s): `cells[i * predictors.len() + k]` for speed row `i`.
    pub speed_cells: Vec<f64>,
}

/// The speed robot at a speed row's ratio (its lengths if the row gives them).
fn speed_robot_at(robot: &Robot, s: &SpeedRecord) -> Result<Robot> {
    Geometry::FixedShort.robot(
        robot,
        s.ratio,
        s.short_um(),
        &format!("speeds line {}", s.line),
    )
}

impl CompareSpec {
    /// The columns: every model under every hypothesis.
    pub fn columns(&self) -> Vec<Column> {
        let mut columns = Vec::new();
        for m in &self.models {
            for &g in &self.geometries {
                columns.push(Column {
                    name: format!("{}_{}", m.name(), g.name().replace('-', "_")),
                    predictor: Predictor::new(*m),
                    geometry: g,
                });
            }
        }
        columns
    }

    /// One row per measured group (duplicates kept apart), the paper's
    /// prediction beside the first group of the same ratio, or on its own
    /// row; sorted by ratio.
    pub fn rows(&self) -> Vec<Row> {
        let row = |ratio, short, measured, paper| Row {
            ratio,
            short,
            measured,
            paper,
            models: Vec::new(),
            counts: Vec::new(),
        };
        let mut rows: Vec<Row> = self
            .measured
            .iter()
            .map(|m| row(m.ratio, m.short_um(), Some(m.clone()), None))
            .collect();
        for p in &self.paper {
            match rows
                .iter_mut()
                .find(|r| r.ratio == p.ratio && r.paper.is_none())
            {
                Some(r) => r.paper = Some(p.clone()),
                None => rows.push(row(p.ratio, None, None, Some(p.clone()))),
            }
        }
        rows.sort_by(|a, b| a.ratio.total_cmp(&b.ratio));
        rows
    }

    /// Checks the models, the measured sds and every robot, before any work.
    pub fn validate(&self) -> Result<()> {
        for m in &self.models {
            m.validate()?;
        }
        for m in &self.measured {
            if let (Some(f), Some(_)) = (m.reversal_hz, m.sd_hz) {
                crate::fit::positive_sd(m.sd_hz, f, "reversals", "sd_hz", m.line)?;
            }
        }
        for sp in self.speeds.iter().filter(|sp| sp.sd_um_s.is_some()) {
            crate::fit::positive_sd(sp.sd_um_s, sp.velocity_um_s, "speeds", "sd_um_s", sp.line)?;
        }
        let rows = self.rows();
        for c in &self.columns() {
            for r in rows.iter().filter(|r| evaluated(c, r)) {
                c.geometry.robot(
                    &self.reference,
                    r.ratio,
                    r.short,
                    &format!("ratio {}", r.ratio),
                )?;
            }
        }
        for sp in &self.speeds {
            speed_robot_at(&self.speed_robot, sp)?;
        }
        Ok(())
    }

    /// Computes every cell, in parallel (on the current rayon pool).
    pub fn compute(&self) -> Result<Comparison> {
        self.validate()?;
        let columns = self.columns();
        let mut rows = self.rows();
        let band = self.reference.drive.band_hz;
        let cells: Vec<Option<Vec<f64>>> = (0..rows.len() * columns.len())
            .into_par_iter()
            .map(|k| {
                let (r, c) = (&rows[k / columns.len()], &columns[k % columns.len()]);
                if !evaluated(c, r) {
                    return Ok(None);
                }
                let robot = c
                    .geometry
                    .robot(&self.reference, r.ratio, r.short, "compare")?;
                Ok(Some(c.predictor.reversals(&robot, band[0], band[1])?))
            })
            .collect::<Result<_>>()?;
        for (i, r) in rows.iter_mut().enumerate() {
            let found = &cells[i * columns.len()..(i + 1) * columns.len()];
            r.models = found
                .iter()
                .map(|v| v.as_ref().and_then(|v| v.first().copied()))
                .collect();
            r.counts = found
                .iter()
                .map(|v| v.as_ref().map_or(0, Vec::len))
                .collect();
        }
        let predictors: Vec<Predictor> = self.models.iter().map(|&m| Predictor::new(m)).collect();
        let speed_cells = self.speed_cells(&predictors)?;
        Ok(Comparison {
            columns,
            rows,
            predictors,
            speed_cells,
        })
    }

    /// Speeds of the speed robot at the measured frequencies, per model.
    fn speed_cells(&self, predictors: &[Predictor]) -> Result<Vec<f64>> {
        (0..self.speeds.len() * predictors.len())
            .into_par_iter()
            .map(|k| {
                let (s, p) = (
                    &self.speeds[k / predictors.len()],
                    &predictors[k % predictors.len()],
                );
                let robot = speed_robot_at(&self.speed_robot, s)?;
                Ok(p.velocity(&robot, s.frequency_hz)? * 1e6)
            })
            .collect()
    }

    /// The files of the output folder.
    pub fn output_files(&self) -> Vec<String> {
        let ext = self.picture_format.ext();
        vec![
            "compare_reversals.csv".into(),
            "compare_speeds.csv".into(),
            "compare.json".into(),
            format!("compare_reversals.{ext}"),
            format!("compare_speeds.{ext}"),
        ]
    }
}

/// A row without lengths has no robot under `explicit`.
fn evaluated(c: &Column, r: &Row) -> bool {
    c.geometry != Geometry::Explicit || r.short.is_some()
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("none".into(), |v| format!("{v:.digits$}"))
}

/// `(model - measured) / sd`, where the sd is positive.
fn residual(model: f64, measured: Option<f64>, sd: Option<f64>) -> Option<f64> {
    match (measured, sd) {
        (Some(f), Some(sd)) if sd > 0.0 => Some((model - f) / sd),
        _ => None,
    }
}

impl Comparison {
    /// The speed of speed row `i` under model `k` (um/s).
    pub fn speed(&self, i: usize, k: usize) -> f64 {
        self.speed_cells[i * self.predictors.len() + k]
    }

    /// The reversal table as printed.
    pub fn reversal_table(&self, band: [f64; 2]) -> String {
        let mut out = format!(
            "reversal frequency (Hz): lowest reversal in the {}-{} Hz band; (model - measured)/sd in brackets\n",
            band[0], band[1]
        );
        out += &format!("{:>6} {:>14} {:>8}", "ratio", "measured", "paper");
        for c in &self.columns {
            out += &format!(" {:>26}", c.name);
        }
        out += "\n";
        for r in &self.rows {
            out += &reversal_line(r);
        }
        out += "(+n): n more reversals in the band\n";
        out
    }

    /// The speed table as printed.
    pub fn speed_table(&self, speeds: &[SpeedRecord]) -> String {
        let mut out = String::from(
            "mean speed (um/s) of the speed robot; (model - measured)/sd in brackets\n",
        );
        out += &format!("{:>8} {:>16}", "freq_hz", "measured");
        for p in &self.predictors {
            out += &format!(" {:>20}", p.model.name());
        }
        out += "\n";
        for (i, s) in speeds.iter().enumerate() {
            out += &format!(
                "{:>8} {:>16}",
                s.frequency_hz,
                format!("{} +- {}", s.velocity_um_s, opt(s.sd_um_s, 1))
            );
            for k in 0..self.predictors.len() {
                let v = self.speed(i, k);
                let z = residual(v, Some(s.velocity_um_s), s.sd_um_s)
                    .map_or(String::new(), |z| format!(" [{z:+.1}]"));
                out += &format!(" {:>20}", format!("{v:.3}{z}"));
            }
            out += "\n";
        }
        out
    }
}

fn reversal_line(r: &Row) -> String {
    let meas = match &r.measured {
        Some(m) => match m.reversal_hz {
            Some(f) => format!("{f} +- {}", opt(m.sd_hz, 1)),
            None => "none".into(),
        },
        None => "".into(),
    };
    let paper = r
        .paper
        .as_ref()
        .map_or(String::new(), |p| opt(p.reversal_hz, 1));
    let mut out = format!("{:>6} {:>14} {:>8}", r.ratio, meas, paper);
    for (k, v) in r.models.iter().enumerate() {
        let extra = if r.counts[k] > 1 {
            format!(" (+{})", r.counts[k] - 1)
        } else {
            String::new()
        };
        let m = r.measured.as_ref();
        let z = match v {
            Some(v) => residual(*v, m.and_then(|m| m.reversal_hz), m.and_then(|m| m.sd_hz))
                .map_or(String::new(), |z| format!(" [{z:+.1}]")),
            None => String::new(),
        };
        out += &format!(" {:>26}", format!("{}{extra}{z}", opt(*v, 3)));
    }
    out + "\n"
}

/// Writes the comparison into the folder `dir` (created if missing):
/// `compare_reversals.csv`, `compare_speeds.csv`, `compare.json` and, with
/// the `plot` feature, the two pictures.
pub fn write_comparison(spec: &CompareSpec, c: &Comparison, out: &Path) -> Result<()> {
    crate::outputs::write_folder(out, "compare.json", |dir| {
        crate::io::create_dir(dir)?;
        reversals_csv(c, &dir.join("compare_reversals.csv"))?;
        speeds_csv(spec, c, &dir.join("compare_speeds.csv"))?;
        crate::io::write_json(&dir.join("compare.json"), &comparison_json(spec, c))?;
        #[cfg(feature = "plot")]
        {
            let ext = spec.picture_format.ext();
            let reversals = dir.join(format!("compare_reversals.{ext}"));
            crate::study::pictures::compare_reversals(spec, c, &reversals)?;
            let speeds = dir.join(format!("compare_speeds.{ext}"));
            crate::study::pictures::compare_speeds(spec, c, &speeds)?;
        }
        Ok(())
    })
}

fn reversals_csv(c: &Comparison, path: &Path) -> Result<()> {
    let mut head: Vec<String> = [
        "ratio",
        "measured_reversal_hz",
        "measured_sd_hz",
        "paper_model_reversal_hz",
    ]
    .map(String::from)
    .to_vec();
    for col in &c.columns {
        head.push(format!("{}_reversal_hz", col.name));
        head.push(format!("{}_residual_sd", col.name));
    }
    let table: Vec<Vec<Option<f64>>> = c
        .rows
        .iter()
        .map(|r| {
            let m = r.measured.as_ref();
            let mut v = vec![
                Some(r.ratio),
                m.and_then(|m| m.reversal_hz),
                m.and_then(|m| m.sd_hz),
                r.paper.as_ref().and_then(|p| p.reversal_hz),
            ];
            for f in &r.models {
                v.push(*f);
                v.push(f.and_then(|f| {
                    residual(f, m.and_then(|m| m.reversal_hz), m.and_then(|m| m.sd_hz))
                }));
            }
            v
        })
        .collect();
    crate::io::write_table(path, &head, &table)
}

fn speeds_csv(spec: &CompareSpec, c: &Comparison, path: &Path) -> Result<()> {
    let mut head: Vec<String> = [
        "ratio",
        "frequency_hz",
        "measured_velocity_um_s",
        "measured_sd_um_s",
    ]
    .map(String::from)
    .to_vec();
    for p in &c.predictors {
        head.push(format!("{}_velocity_um_s", p.model.name()));
        head.push(format!("{}_residual_sd", p.model.name()));
    }
    let table: Vec<Vec<Option<f64>>> = spec
        .speeds
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut v = vec![
                Some(s.ratio),
                Some(s.frequency_hz),
                Some(s.velocity_um_s),
                s.sd_um_s,
            ];
            for k in 0..c.predictors.len() {
                let u = c.speed(i, k);
                v.push(Some(u));
                v.push(residual(u, Some(s.velocity_um_s), s.sd_um_s));
            }
            v
        })
        .collect();
    crate::io::write_table(path, &head, &table)
}

fn comparison_json(spec: &CompareSpec, c: &Comparison) -> serde_json::Value {
    let l = &spec.labels;
    json!({
        "produced_by": {"program": "twotail compare", "version": env!("CARGO_PKG_VERSION"),
            "config": l.config, "speeds_config": l.speeds_config,
            "models": l.models, "geometry": l.geometry, "segments": l.segments},
        "reversals": c.rows.iter().map(|r| json!({
            "ratio": r.ratio,
            "measured_reversal_hz": r.measured.as_ref().and_then(|m| m.reversal_hz),
            "measured_sd_hz": r.measured.as_ref().and_then(|m| m.sd_hz),
            "paper_model_reversal_hz": r.paper.as_ref().and_then(|p| p.reversal_hz),
            "models": c.columns.iter().zip(&r.models).zip(&r.counts).map(|((col, f), n)| json!({
                "model": col.name, "lowest_reversal_in_band_hz": f, "reversals_in_band": n})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "speeds": spec.speeds.iter().enumerate().map(|(i, s)| json!({
            "frequency_hz": s.frequency_hz, "measured_velocity_um_s": s.velocity_um_s, "measured_sd_um_s": s.sd_um_s,
            "models": c.predictors.iter().enumerate().map(|(k, p)| json!({
                "model": p.model.name(), "velocity_um_s": c.speed(i, k)})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}
