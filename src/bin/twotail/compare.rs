//! `twotail compare`: the paper's measurements, the paper's model and this
//! project's two models side by side, with residuals and pictures.

use super::calibrate::PictureFormat;
use super::design::{output_dir, write_json};
use super::pictures::{MEASURED, PALETTE, ratio_grid, steady_reversal_curve};
use anyhow::Context;
use clap::Args;
use rayon::prelude::*;
use serde_json::json;
use std::path::PathBuf;
use twotail::Robot;
use twotail::experiment::{self, ReversalRecord, SpeedRecord};
use twotail::geometry::Geometry;
use twotail::plot::{Chart, Series, SeriesStyle, xy_chart};
use twotail::predict::{ModelKind, Predictor};

/// The Figure 5 robot, shipped in data/robots.
const FIGURE5_ROBOT: &str = include_str!("../../../data/robots/figure5.json");

#[derive(Args)]
pub struct CompareArgs {
    /// Robot for the reversal frequencies (its short tail, head, radius...); default: the
    /// paper's Figure 2a robot, the one behind the paper's own predictions.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Robot for the speeds; default: the Figure 5 robot (data/robots/figure5.json).
    #[arg(long, value_name = "FILE")]
    pub speeds_config: Option<PathBuf>,
    /// Measured reversal frequencies (ratio,reversal_hz,sd_hz[,ratio_sd]); default: Figure 6.
    #[arg(long, value_name = "FILE")]
    pub reversals: Option<PathBuf>,
    /// Measured speeds (ratio,frequency_hz,velocity_um_s,sd_um_s); default: Figure 5.
    #[arg(long, value_name = "FILE")]
    pub speeds: Option<PathBuf>,
    /// Models to run, comma-separated: steady, nonlinear (the time-domain one takes about a
    /// minute here).
    #[arg(long, value_name = "LIST", default_value = "steady,nonlinear")]
    pub models: String,
    /// How the groups' tail lengths follow their ratio, one or more of fixed-short,
    /// fixed-long, fixed-total, explicit.
    #[arg(long, value_name = "LIST", default_value = "fixed-short")]
    pub geometry: String,
    /// Segments per tail of the time-domain model, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = 32)]
    pub segments: usize,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Output folder (created if missing): tables (CSV, JSON) and pictures.
    #[arg(long, value_name = "DIR", default_value = "compare")]
    pub out: PathBuf,
    /// Format of the pictures.
    #[arg(long, value_enum, default_value_t = PictureFormat::Svg)]
    pub format: PictureFormat,
}

/// One model under one geometry hypothesis.
struct Column {
    name: String,
    predictor: Predictor,
    geometry: Geometry,
}

/// A ratio of the reversal table and everything known there.
struct Row {
    ratio: f64,
    /// The row's own short tail (um), if it states its lengths.
    short: Option<f64>,
    measured: Option<ReversalRecord>,
    paper: Option<ReversalRecord>,
    /// Lowest reversal in the band of each column (None: none in the band).
    models: Vec<Option<f64>>,
    /// How many reversals each column has in the band.
    counts: Vec<usize>,
}

fn parse_models(text: &str, segments: usize) -> anyhow::Result<Vec<Predictor>> {
    let mut out = Vec::new();
    for m in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let p = match m {
            "steady" => Predictor::steady(),
            "nonlinear" => Predictor::nonlinear(twotail::sweep::NonlinearParams {
                transient: twotail::swim::transient::TransientParams { segments },
                ..twotail::sweep::NonlinearParams::default()
            }),
            other => {
                return Err(twotail::Error::InvalidInput {
                    name: "--models".into(),
                    message: format!("unknown model '{other}': expected steady, nonlinear"),
                }
                .into());
            }
        };
        if out.iter().any(|q: &Predictor| q.kind == p.kind) {
            return Err(twotail::Error::InvalidInput {
                name: "--models".into(),
                message: format!("'{m}' is listed twice"),
            }
            .into());
        }
        out.push(p);
    }
    if out.is_empty() {
        return Err(twotail::Error::InvalidInput {
            name: "--models".into(),
            message: "no model given: expected steady, nonlinear or both".into(),
        }
        .into());
    }
    Ok(out)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("none".into(), |v| format!("{v:.digits$}"))
}

pub fn run_compare(args: CompareArgs) -> anyhow::Result<()> {
    if !(2..=400).contains(&args.segments) {
        return Err(twotail::Error::invalid(
            "--segments",
            args.segments as f64,
            "a whole number in [2, 400]",
        )
        .into());
    }
    let flags = super::calibrate::ModelFlags {
        config: None,
        model: super::ModelArg::Steady,
        segments: args.segments,
        threads: args.threads,
    };
    let pool = flags.pool()?;
    let reference = match &args.config {
        Some(p) => Robot::from_file(p)?,
        None => Robot::default(),
    };
    let speed_robot = match &args.speeds_config {
        Some(p) => Robot::from_file(p)?,
        None => Robot::from_json(FIGURE5_ROBOT).context("the shipped Figure 5 robot")?,
    };
    let predictors = parse_models(&args.models, args.segments)?;
    let geometries = Geometry::parse_list("--geometry", &args.geometry)?;
    let measured = match &args.reversals {
        Some(p) => experiment::read_reversals(p)?.rows,
        None => experiment::paper::figure6_reversals().rows,
    };
    let paper = experiment::paper::figure2a_model().rows;
    let speeds = match &args.speeds {
        Some(p) => experiment::read_speeds(p)?.rows,
        None => experiment::paper::figure5_speeds().rows,
    };
    let mut columns = Vec::new();
    for p in &predictors {
        for &g in &geometries {
            columns.push(Column {
                name: format!("{}_{}", p.kind.name(), g.name().replace('-', "_")),
                predictor: p.clone(),
                geometry: g,
            });
        }
    }
    // Every ratio of the table, and the robots, checked before any work.
    // One row per measured group (duplicates kept apart), the paper's
    // prediction beside the first group of the same ratio, or on its own row.
    let mut rows: Vec<Row> = measured
        .iter()
        .map(|m| Row {
            ratio: m.ratio,
            short: m.short_um(),
            measured: Some(m.clone()),
            paper: None,
            models: Vec::new(),
            counts: Vec::new(),
        })
        .collect();
    for p in &paper {
        match rows
            .iter_mut()
            .find(|r| r.ratio == p.ratio && r.paper.is_none())
        {
            Some(r) => r.paper = Some(p.clone()),
            None => rows.push(Row {
                ratio: p.ratio,
                short: None,
                measured: None,
                paper: Some(p.clone()),
                models: Vec::new(),
                counts: Vec::new(),
            }),
        }
    }
    rows.sort_by(|a, b| a.ratio.total_cmp(&b.ratio));
    // Measured sds must be able to weight a residual (empty ones give none).
    for m in &measured {
        if let (Some(f), Some(_)) = (m.reversal_hz, m.sd_hz) {
            twotail::fit::positive_sd(m.sd_hz, f, "reversals", "sd_hz", m.line)?;
        }
    }
    for sp in speeds.iter().filter(|sp| sp.sd_um_s.is_some()) {
        twotail::fit::positive_sd(sp.sd_um_s, sp.velocity_um_s, "speeds", "sd_um_s", sp.line)?;
    }
    // A row without lengths has no robot under `explicit`.
    let evaluated = |c: &Column, r: &Row| c.geometry != Geometry::Explicit || r.short.is_some();
    for c in &columns {
        for r in &rows {
            if evaluated(c, r) {
                c.geometry
                    .robot(&reference, r.ratio, r.short, &format!("ratio {}", r.ratio))?;
            }
        }
    }
    for sp in &speeds {
        speed_robot_at(&speed_robot, sp)?;
    }
    let pic = |name: &str| format!("{name}.{}", args.format.ext());
    super::design::check_output_dir(
        &args.out,
        &[
            "compare_reversals.csv".into(),
            "compare_speeds.csv".into(),
            "compare.json".into(),
            pic("compare_reversals"),
            pic("compare_speeds"),
        ],
    )?;
    let band = reference.drive.band_hz;
    if columns
        .iter()
        .any(|c| c.predictor.kind == ModelKind::Nonlinear)
    {
        eprintln!("twotail: the time-domain model takes about a minute for these tables");
    }
    let started = std::time::Instant::now();
    // Reversals: every (row, column) in parallel.
    let cells: Vec<Option<Vec<f64>>> = pool.install(|| {
        (0..rows.len() * columns.len())
            .into_par_iter()
            .map(|k| {
                let (r, c) = (&rows[k / columns.len()], &columns[k % columns.len()]);
                if !evaluated(c, r) {
                    return Ok(None);
                }
                let robot = c.geometry.robot(&reference, r.ratio, r.short, "compare")?;
                Ok(Some(c.predictor.reversals(&robot, band[0], band[1])?))
            })
            .collect::<twotail::Result<_>>()
    })?;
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
    // Speeds of the speed robot at the measured frequencies, per model.
    let speed_cells: Vec<f64> = pool.install(|| {
        (0..speeds.len() * predictors.len())
            .into_par_iter()
            .map(|k| {
                let (s, p) = (
                    &speeds[k / predictors.len()],
                    &predictors[k % predictors.len()],
                );
                let robot = speed_robot_at(&speed_robot, s)?;
                Ok(p.velocity(&robot, s.frequency_hz)? * 1e6)
            })
            .collect::<twotail::Result<_>>()
    })?;
    let elapsed = started.elapsed().as_secs_f64();
    print!("{}", reversal_table(&rows, &columns, band));
    print!("{}", speed_table(&speeds, &predictors, &speed_cells));
    output_dir(&args.out)?;
    write_tables(&args, &rows, &columns, &speeds, &predictors, &speed_cells)?;
    pictures(
        &args,
        &rows,
        &columns,
        &reference,
        &speeds,
        &predictors,
        &speed_cells,
        &speed_robot,
        &pool,
    )?;
    println!(
        "computed in {elapsed:.1} s; wrote {}/compare_reversals.csv, compare_speeds.csv, compare.json and pictures",
        args.out.display()
    );
    Ok(())
}

/// The speed robot at a speed row's ratio (its lengths if the row gives them).
fn speed_robot_at(robot: &Robot, s: &SpeedRecord) -> twotail::Result<Robot> {
    Geometry::FixedShort.robot(
        robot,
        s.ratio,
        s.short_um(),
        &format!("speeds line {}", s.line),
    )
}

fn reversal_table(rows: &[Row], columns: &[Column], band: [f64; 2]) -> String {
    let mut out = format!(
        "reversal frequency (Hz): lowest reversal in the {}-{} Hz band; (model - measured)/sd in brackets\n",
        band[0], band[1]
    );
    out += &format!("{:>6} {:>14} {:>8}", "ratio", "measured", "paper");
    for c in columns {
        out += &format!(" {:>26}", c.name);
    }
    out += "\n";
    for r in rows {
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
        out += &format!("{:>6} {:>14} {:>8}", r.ratio, meas, paper);
        for (k, v) in r.models.iter().enumerate() {
            let extra = if r.counts[k] > 1 {
                format!(" (+{})", r.counts[k] - 1)
            } else {
                String::new()
            };
            let z = match (&r.measured, v) {
                (Some(m), Some(v)) => match (m.reversal_hz, m.sd_hz) {
                    (Some(f), Some(sd)) if sd > 0.0 => format!(" [{:+.1}]", (v - f) / sd),
                    _ => String::new(),
                },
                _ => String::new(),
            };
            out += &format!(" {:>26}", format!("{}{extra}{z}", opt(*v, 3)));
        }
        out += "\n";
    }
    out += "(+n): n more reversals in the band\n";
    out
}

fn speed_table(speeds: &[SpeedRecord], predictors: &[Predictor], cells: &[f64]) -> String {
    let mut out =
        String::from("mean speed (um/s) of the speed robot; (model - measured)/sd in brackets\n");
    out += &format!("{:>8} {:>16}", "freq_hz", "measured");
    for p in predictors {
        out += &format!(" {:>20}", p.kind.name());
    }
    out += "\n";
    for (i, s) in speeds.iter().enumerate() {
        out += &format!(
            "{:>8} {:>16}",
            s.frequency_hz,
            format!("{} +- {}", s.velocity_um_s, opt(s.sd_um_s, 1))
        );
        for k in 0..predictors.len() {
            let v = cells[i * predictors.len() + k];
            let z = s
                .sd_um_s
                .filter(|&sd| sd > 0.0)
                .map_or(String::new(), |sd| {
                    format!(" [{:+.1}]", (v - s.velocity_um_s) / sd)
                });
            out += &format!(" {:>20}", format!("{v:.3}{z}"));
        }
        out += "\n";
    }
    out
}

fn write_tables(
    args: &CompareArgs,
    rows: &[Row],
    columns: &[Column],
    speeds: &[SpeedRecord],
    predictors: &[Predictor],
    cells: &[f64],
) -> anyhow::Result<()> {
    let mut head: Vec<String> = [
        "ratio",
        "measured_reversal_hz",
        "measured_sd_hz",
        "paper_model_reversal_hz",
    ]
    .map(String::from)
    .to_vec();
    for c in columns {
        head.push(format!("{}_reversal_hz", c.name));
        head.push(format!("{}_residual_sd", c.name));
    }
    let table: Vec<Vec<Option<f64>>> = rows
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
                let z = match (m.and_then(|m| m.reversal_hz), m.and_then(|m| m.sd_hz), f) {
                    (Some(obs), Some(sd), Some(f)) if sd > 0.0 => Some((f - obs) / sd),
                    _ => None,
                };
                v.push(z);
            }
            v
        })
        .collect();
    twotail::io::write_table(&args.out.join("compare_reversals.csv"), &head, &table)?;
    let mut head: Vec<String> = [
        "ratio",
        "frequency_hz",
        "measured_velocity_um_s",
        "measured_sd_um_s",
    ]
    .map(String::from)
    .to_vec();
    for p in predictors {
        head.push(format!("{}_velocity_um_s", p.kind.name()));
        head.push(format!("{}_residual_sd", p.kind.name()));
    }
    let table: Vec<Vec<Option<f64>>> = speeds
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut v = vec![
                Some(s.ratio),
                Some(s.frequency_hz),
                Some(s.velocity_um_s),
                s.sd_um_s,
            ];
            for k in 0..predictors.len() {
                let u = cells[i * predictors.len() + k];
                v.push(Some(u));
                v.push(
                    s.sd_um_s
                        .filter(|&sd| sd > 0.0)
                        .map(|sd| (u - s.velocity_um_s) / sd),
                );
            }
            v
        })
        .collect();
    twotail::io::write_table(&args.out.join("compare_speeds.csv"), &head, &table)?;
    write_json(
        &args.out.join("compare.json"),
        &json!({
            "produced_by": {"program": "twotail compare", "version": env!("CARGO_PKG_VERSION"),
                "config": args.config.as_ref().map(|p| p.display().to_string()),
                "speeds_config": args.speeds_config.as_ref().map(|p| p.display().to_string()),
                "models": args.models, "geometry": args.geometry, "segments": args.segments},
            "reversals": rows.iter().map(|r| json!({
                "ratio": r.ratio,
                "measured_reversal_hz": r.measured.as_ref().and_then(|m| m.reversal_hz),
                "measured_sd_hz": r.measured.as_ref().and_then(|m| m.sd_hz),
                "paper_model_reversal_hz": r.paper.as_ref().and_then(|p| p.reversal_hz),
                "models": columns.iter().zip(&r.models).zip(&r.counts).map(|((c, f), n)| json!({
                    "model": c.name, "lowest_reversal_in_band_hz": f, "reversals_in_band": n})).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "speeds": speeds.iter().enumerate().map(|(i, s)| json!({
                "frequency_hz": s.frequency_hz, "measured_velocity_um_s": s.velocity_um_s, "measured_sd_um_s": s.sd_um_s,
                "models": predictors.iter().enumerate().map(|(k, p)| json!({
                    "model": p.kind.name(), "velocity_um_s": cells[i * predictors.len() + k]})).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        }),
    )
}

#[allow(clippy::too_many_arguments)]
fn pictures(
    args: &CompareArgs,
    rows: &[Row],
    columns: &[Column],
    reference: &Robot,
    speeds: &[SpeedRecord],
    predictors: &[Predictor],
    cells: &[f64],
    speed_robot: &Robot,
    pool: &rayon::ThreadPool,
) -> anyhow::Result<()> {
    let band = reference.drive.band_hz;
    let mut chart = Chart {
        title: "reversal frequency: experiment, paper's model, this project's models".into(),
        x_label: "length ratio l_long / l_short".into(),
        y_label: "reversal frequency (Hz)".into(),
        ..Chart::default()
    };
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.ratio), b.max(r.ratio))
        });
    let grid = ratio_grid((lo - 0.1).max(1.01), hi + 0.1, 80);
    for (k, c) in columns.iter().enumerate() {
        let colour = PALETTE[(k + 1) % PALETTE.len()];
        if c.predictor.kind == ModelKind::Steady && c.geometry != Geometry::Explicit {
            let curve: Vec<(f64, f64)> = pool
                .install(|| steady_reversal_curve(reference, c.geometry, &grid))
                .into_iter()
                .filter(|p| p.1 <= band[1] * 1.5)
                .collect();
            chart.series.push(Series {
                label: c.name.replace('_', " "),
                points: curve,
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Line,
                colour,
            });
        } else {
            chart.series.push(Series {
                label: c.name.replace('_', " "),
                points: rows
                    .iter()
                    .filter_map(|r| Some((r.ratio, r.models[k]?)))
                    .collect(),
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Markers,
                colour,
            });
        }
    }
    let paper: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((r.ratio, r.paper.as_ref()?.reversal_hz?)))
        .collect();
    chart.series.push(Series {
        label: "paper's model (Fig. 2a)".into(),
        points: paper,
        x_err: vec![],
        y_err: vec![],
        style: SeriesStyle::Dashed,
        colour: PALETTE[5],
    });
    let meas: Vec<&ReversalRecord> = rows
        .iter()
        .filter_map(|r| r.measured.as_ref())
        .filter(|m| m.reversal_hz.is_some())
        .collect();
    chart.series.push(Series {
        label: "measured (Fig. 6)".into(),
        points: meas
            .iter()
            .map(|m| (m.ratio, m.reversal_hz.unwrap_or(0.0)))
            .collect(),
        x_err: meas.iter().map(|m| m.ratio_sd.unwrap_or(0.0)).collect(),
        y_err: meas.iter().map(|m| m.sd_hz.unwrap_or(0.0)).collect(),
        style: SeriesStyle::Markers,
        colour: MEASURED,
    });
    let none: Vec<&ReversalRecord> = rows
        .iter()
        .filter_map(|r| r.measured.as_ref())
        .filter(|m| m.reversal_hz.is_none())
        .collect();
    if !none.is_empty() {
        chart.series.push(Series {
            label: "measured: no reversal in the band".into(),
            points: none.iter().map(|m| (m.ratio, band[1])).collect(),
            x_err: none.iter().map(|m| m.ratio_sd.unwrap_or(0.0)).collect(),
            y_err: vec![],
            style: SeriesStyle::Markers,
            colour: (150, 150, 150),
        });
    }
    chart
        .hlines
        .push((band[1], format!("top of the drive band, {} Hz", band[1])));
    xy_chart(
        &args
            .out
            .join(format!("compare_reversals.{}", args.format.ext())),
        &chart,
    )?;

    let mut chart = Chart {
        title: "mean speed of the Figure 5 robot: experiment and models".into(),
        x_label: "frequency (Hz)".into(),
        y_label: "mean velocity (um/s)".into(),
        ..Chart::default()
    };
    if let Some(first) = speeds.first() {
        let robot = speed_robot_at(speed_robot, first)?;
        let (f0, f1) = speeds.iter().fold((f64::INFINITY, 0.0f64), |(a, b), s| {
            (a.min(s.frequency_hz), b.max(s.frequency_hz))
        });
        let steady = Predictor::steady();
        let curve = (0..=100)
            .map(|i| {
                let f = (0.5 * f0) + (1.2 * f1 - 0.5 * f0) * i as f64 / 100.0;
                Ok((f, steady.velocity(&robot, f)? * 1e6))
            })
            .collect::<twotail::Result<Vec<_>>>()?;
        chart.series.push(Series {
            label: "steady model".into(),
            points: curve,
            x_err: vec![],
            y_err: vec![],
            style: SeriesStyle::Line,
            colour: PALETTE[1],
        });
    }
    for (k, p) in predictors.iter().enumerate() {
        if p.kind == ModelKind::Nonlinear {
            chart.series.push(Series {
                label: "time-domain model".into(),
                points: speeds
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (s.frequency_hz, cells[i * predictors.len() + k]))
                    .collect(),
                x_err: vec![],
                y_err: vec![],
                style: SeriesStyle::Markers,
                colour: PALETTE[0],
            });
        }
    }
    chart.series.push(Series {
        label: "measured (Fig. 5; sd assumed)".into(),
        points: speeds
            .iter()
            .map(|s| (s.frequency_hz, s.velocity_um_s))
            .collect(),
        x_err: vec![],
        y_err: speeds.iter().map(|s| s.sd_um_s.unwrap_or(0.0)).collect(),
        style: SeriesStyle::Markers,
        colour: MEASURED,
    });
    chart.hlines.push((0.0, String::new()));
    xy_chart(
        &args
            .out
            .join(format!("compare_speeds.{}", args.format.ext())),
        &chart,
    )?;
    Ok(())
}
