//! The paper's measurements, the paper's model and this crate's models side
//! by side: reversal frequencies per measured group (under each geometry
//! hypothesis), speeds of the speed robot, residuals in measured sds.
//! A face states a comparison as a [`CompareRequest`].

mod request;

pub use request::{CompareRequest, parse_models};

use crate::data::experiment::{ReversalRecord, SpeedRecord};
use crate::data::geometry::Geometry;
use crate::error::Result;
use crate::fs::Outputs;
use crate::model::Model;
use crate::plot::PictureFormat;
use crate::robot::Robot;
use crate::study::fit::{Assessment, FitData, FitSetup, SdMeaning, assess};
use crate::study::predict::Predictor;
use rayon::prelude::*;
use serde_json::json;
use std::path::Path;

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
    /// Size of the pictures (default: each picture's own).
    pub picture_size: crate::plot::PictureSize,
    /// What the measured sds stand for.
    pub sd: SdMeaning,
    /// True if the speeds' sds are assumed, not measured.
    pub speed_sd_assumed: bool,
    /// What the user typed.
    pub labels: crate::study::produced_by::ProducedBy,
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
    /// Each column's goodness of fit to the measured reversal frequencies
    /// (nothing fitted; weighted as a fit weights them).
    pub reversal_stats: Vec<Assessment>,
    /// Each model's goodness of fit to the measured speeds.
    pub speed_stats: Vec<Assessment>,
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
                    name: format!("{}_{}", m.label(), g.name().replace('-', "_")),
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
                crate::study::fit::positive_sd(m.sd_hz, f, "reversals", "sd_hz", m.line)?;
            }
        }
        for sp in self.speeds.iter().filter(|sp| sp.sd_um_s.is_some()) {
            crate::study::fit::positive_sd(
                sp.sd_um_s,
                sp.velocity_um_s,
                "speeds",
                "sd_um_s",
                sp.line,
            )?;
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

    /// A note before a comparison with the time-domain model on `threads`
    /// threads: roughly how long it takes; `None` with the steady model
    /// alone. The estimate counts the model's points at the cost of
    /// [`Model::seconds_per_point`]: about 15 a reversal row (its bracket
    /// and Brent's steps) for each geometry, and 8 a speed (a slower
    /// periodic state at the higher frequencies), as measured on the
    /// two-core test machine (the paper's data, one geometry: 3.5 s of
    /// one thread; three geometries: 8.6 s). Since Brent starts from the
    /// bracket's two evaluations it is an upper bound: the paper's data
    /// take 1.4 s on two threads against "roughly 2 s", three geometries
    /// 3.8 s against "roughly 4 s".
    pub fn note(&self, threads: usize) -> Option<String> {
        let slow = self.models.iter().find(|m| !m.is_steady())?;
        let rows = (self.measured.len() + self.paper.len()) * self.geometries.len();
        let (time, on) = slow.rough_time(15 * rows + 8 * self.speeds.len(), threads);
        Some(format!(
            "the time-domain model takes roughly {time} for these tables on {on}"
        ))
    }

    /// What a face prints of the comparison `c`, computed in `elapsed_s`
    /// and written to the folder `out`: both tables and the files.
    pub fn report(&self, c: &Comparison, out: &std::path::Path, elapsed_s: f64) -> String {
        format!(
            "{}{}computed in {elapsed_s:.1} s; wrote {}/compare_reversals.csv, compare_speeds.csv, compare.json and pictures\n",
            c.reversal_table(self.reference.drive.band_hz),
            c.speed_table(&self.speeds),
            out.display()
        )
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
        let (reversal_stats, speed_stats) = self.statistics(&columns, &predictors)?;
        Ok(Comparison {
            columns,
            rows,
            predictors,
            speed_cells,
            reversal_stats,
            speed_stats,
        })
    }

    /// The goodness of fit of every column to the measured reversals and
    /// of every model to the measured speeds ([`assess`]).
    fn statistics(
        &self,
        columns: &[Column],
        predictors: &[Predictor],
    ) -> Result<(Vec<Assessment>, Vec<Assessment>)> {
        // Rows without an sd cannot weight a residual: left out.
        let reversals = FitData {
            reversals: self
                .measured
                .iter()
                .filter(|r| r.reversal_hz.is_none() || r.sd_hz.is_some())
                .cloned()
                .collect(),
            ..FitData::default()
        };
        let speeds = FitData {
            speeds: self
                .speeds
                .iter()
                .filter(|s| s.sd_um_s.is_some())
                .cloned()
                .collect(),
            speed_sd_assumed: self.speed_sd_assumed,
            ..FitData::default()
        };
        let setup = |geometry, predictor: &Predictor| FitSetup {
            sd: self.sd,
            speed_robot: Some(self.speed_robot.clone()),
            ..FitSetup::new(
                self.reference.clone(),
                geometry,
                Vec::new(),
                predictor.clone(),
            )
        };
        let has_sd = |d: &FitData| {
            d.reversals
                .iter()
                .any(|r| r.reversal_hz.is_some() && r.sd_hz.is_some())
                || d.speeds.iter().any(|s| s.sd_um_s.is_some())
        };
        let rev = columns
            .iter()
            .filter(|_| has_sd(&reversals))
            .map(|c| assess(&reversals, &setup(c.geometry, &c.predictor)))
            .collect::<Result<_>>()?;
        let spd = predictors
            .iter()
            .filter(|_| has_sd(&speeds))
            .map(|p| assess(&speeds, &setup(Geometry::FixedShort, p)))
            .collect::<Result<_>>()?;
        Ok((rev, spd))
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
    /// `(model - measured) / sd_eff` of row `r` under column `k`, as its
    /// statistics weigh it: `None` without a measured value and sd, or
    /// where the statistics' model value (the lowest reversal, wherever it
    /// lies) is not the row's (the lowest in the band).
    pub fn reversal_z(&self, r: &Row, k: usize) -> Option<f64> {
        let line = r.measured.as_ref()?.line;
        let res = self
            .reversal_stats
            .get(k)?
            .residuals
            .iter()
            .find(|res| res.observation.line == line)?;
        let same = match (res.predicted, r.models[k]) {
            (Some(a), Some(b)) => (a - b).abs() <= 1e-6 * b.abs(),
            _ => false,
        };
        same.then_some(res.normalized)?
    }

    /// The speed of speed row `i` under model `k` (um/s).
    pub fn speed(&self, i: usize, k: usize) -> f64 {
        self.speed_cells[i * self.predictors.len() + k]
    }

    /// The reversal table as printed.
    pub fn reversal_table(&self, band: [f64; 2]) -> String {
        let mut out = format!(
            "reversal frequency (Hz): lowest reversal in the {}-{} Hz band; in brackets (model - measured)/sd_eff, sd_eff the sd widened by the ratio sd (effective variance)\n",
            band[0], band[1]
        );
        out += &format!("{:>6} {:>14} {:>8}", "ratio", "measured", "paper");
        for c in &self.columns {
            out += &format!(" {:>26}", c.name);
        }
        out += "\n";
        for r in &self.rows {
            let z: Vec<Option<f64>> = (0..self.columns.len())
                .map(|k| self.reversal_z(r, k))
                .collect();
            out += &reversal_line(r, &z);
        }
        out += "(+n): n more reversals in the band; no bracket: the lowest reversal lies below the band (the statistics below use it)\n";
        let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        out + &statistics_block(&names, &self.reversal_stats)
    }

    /// The speed table as printed.
    pub fn speed_table(&self, speeds: &[SpeedRecord]) -> String {
        let mut out = String::from(
            "mean speed (um/s) of the speed robot; (model - measured)/sd in brackets\n",
        );
        out += &format!("{:>8} {:>16}", "freq_hz", "measured");
        for p in &self.predictors {
            out += &format!(" {:>20}", p.model.label());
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
        let names: Vec<&str> = self.predictors.iter().map(|p| p.model.label()).collect();
        out + &statistics_block(&names, &self.speed_stats)
    }
}

/// The goodness of fit of each named column, with what the sds mean and,
/// for speeds, their assumed sd; empty without statistics.
fn statistics_block(names: &[&str], stats: &[Assessment]) -> String {
    let Some(first) = stats.first() else {
        return String::new();
    };
    let mut out = format!(
        "goodness of fit, nothing fitted ({}; ratio sds enter by effective variance):\n",
        first.sd.describe()
    );
    if let Some(sd) = first.assumed_speed_sd {
        out += &format!(
            "  the speeds are weighted by an ASSUMED sd of {sd} um/s (the paper gives none)\n"
        );
    }
    for (name, a) in names.iter().zip(stats) {
        let g = &a.goodness;
        let opt = |v: Option<f64>, p: usize| v.map_or("undefined".into(), |v| format!("{v:.p$e}"));
        out += &format!(
            "  {name:<26} chi2 = {:.4e} with {} dof: chi2/dof = {}, p = {}, AIC = {:.4e}\n",
            g.chi_square,
            g.dof,
            opt(g.reduced_chi_square, 3),
            opt(g.p_value, 2),
            g.aic
        );
    }
    out
}

fn reversal_line(r: &Row, z: &[Option<f64>]) -> String {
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
        let z = match (v, z[k]) {
            (Some(_), Some(z)) => format!(" [{z:+.1}]"),
            _ => String::new(),
        };
        out += &format!(" {:>26}", format!("{}{extra}{z}", opt(*v, 3)));
    }
    out + "\n"
}

/// The comparison's files in the folder `out`: `compare.json` (the main
/// output), `compare_reversals.csv`, `compare_speeds.csv` and, with the
/// `plot` feature, the two pictures.
pub fn comparison_outputs(spec: &CompareSpec, c: &Comparison, out: &Path) -> Result<Outputs> {
    let mut files = Outputs::new();
    files.add_json(out.join("compare.json"), comparison_json(spec, c));
    let path = out.join("compare_reversals.csv");
    files.add_rows(&path, reversals_table(c))?;
    let path = out.join("compare_speeds.csv");
    files.add_rows(&path, speeds_table(spec, c))?;
    #[cfg(feature = "plot")]
    {
        let ext = spec.picture_format.ext();
        let path = out.join(format!("compare_reversals.{ext}"));
        let bytes = crate::plot::render(&path, spec.picture_size, |f| {
            crate::study::pictures::compare_reversals(spec, c, f)
        })?;
        files.add(&path, bytes);
        let path = out.join(format!("compare_speeds.{ext}"));
        let bytes = crate::plot::render(&path, spec.picture_size, |f| {
            crate::study::pictures::compare_speeds(spec, c, f)
        })?;
        files.add(&path, bytes);
    }
    Ok(files)
}

fn reversals_table(c: &Comparison) -> crate::fs::table::Rows {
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
        head.push(format!("{}_residual_sd_eff", col.name));
    }
    let columns = c.columns.len();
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
            for (k, f) in r.models.iter().enumerate().take(columns) {
                v.push(*f);
                v.push(f.and(c.reversal_z(r, k)));
            }
            v
        })
        .collect();
    (head, table)
}

fn speeds_table(spec: &CompareSpec, c: &Comparison) -> crate::fs::table::Rows {
    let mut head: Vec<String> = [
        "ratio",
        "frequency_hz",
        "measured_velocity_um_s",
        "measured_sd_um_s",
    ]
    .map(String::from)
    .to_vec();
    for p in &c.predictors {
        head.push(format!("{}_velocity_um_s", p.model.label()));
        head.push(format!("{}_residual_sd", p.model.label()));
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
    (head, table)
}

fn comparison_json(spec: &CompareSpec, c: &Comparison) -> serde_json::Value {
    json!({
        "produced_by": spec.labels.json("twotail compare", json!({})),
        "reversals": c.rows.iter().map(|r| json!({
            "ratio": r.ratio,
            "measured_reversal_hz": r.measured.as_ref().and_then(|m| m.reversal_hz),
            "measured_sd_hz": r.measured.as_ref().and_then(|m| m.sd_hz),
            "paper_model_reversal_hz": r.paper.as_ref().and_then(|p| p.reversal_hz),
            "models": c.columns.iter().zip(&r.models).zip(&r.counts).map(|((col, f), n)| json!({
                "model": col.name, "lowest_reversal_in_band_hz": f, "reversals_in_band": n})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "statistics": {
            "sd_meaning": spec.sd.name(),
            "sd_note": spec.sd.describe(),
            "reversals": c.columns.iter().zip(&c.reversal_stats).map(|(col, a)| statistics_json(&col.name, a)).collect::<Vec<_>>(),
            "speeds": c.predictors.iter().zip(&c.speed_stats).map(|(p, a)| statistics_json(p.model.label(), a)).collect::<Vec<_>>(),
            "assumed_speed_sd_um_s": c.speed_stats.first().and_then(|a| a.assumed_speed_sd),
        },
        "speeds": spec.speeds.iter().enumerate().map(|(i, s)| json!({
            "frequency_hz": s.frequency_hz, "measured_velocity_um_s": s.velocity_um_s, "measured_sd_um_s": s.sd_um_s,
            "models": c.predictors.iter().enumerate().map(|(k, p)| json!({
                "model": p.model.label(), "velocity_um_s": c.speed(i, k)})).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// One column's statistics in `compare.json`.
fn statistics_json(name: &str, a: &Assessment) -> serde_json::Value {
    let g = &a.goodness;
    json!({
        "model": name,
        "chi_square": g.chi_square,
        "dof": g.dof,
        "reduced_chi_square": g.reduced_chi_square,
        "p_value": g.p_value,
        "aic": g.aic,
        "aicc": g.aicc,
        "undefined": g.undefined,
        "residuals": a.residuals,
    })
}

#[cfg(test)]
mod tests {
    use crate::study::compare::request::CompareRequest;

    /// The note's estimate follows the work: none with the steady model
    /// alone, longer with more geometries, shorter on more threads (its
    /// figures are measured: the paper's data, one geometry, 1.4 s on two
    /// threads; three geometries 3.8 s on two).
    #[test]
    fn the_time_domain_note_scales_with_the_work() {
        let spec = |models: &str, geometry: &str| {
            let r = CompareRequest {
                models: models.into(),
                geometry: geometry.into(),
                ..CompareRequest::default()
            };
            r.spec().unwrap()
        };
        assert!(spec("steady", "fixed-short").note(2).is_none());
        let one = spec("steady,nonlinear", "fixed-short");
        assert_eq!(
            one.note(2).as_deref(),
            Some("the time-domain model takes roughly 2 s for these tables on 2 threads")
        );
        assert!(
            one.note(1)
                .unwrap()
                .contains("roughly 3 s for these tables on 1 thread")
        );
        let three = spec("nonlinear", "fixed-short,fixed-long,fixed-total");
        assert!(three.note(2).unwrap().contains("roughly 4 s"));
    }
}
