//! The commands that meet measurements: `fit` (and, in their own modules,
//! `compare`, `uncertainty`, `design`), with the flags they share.

use super::{ModelArg, check_output, check_picture};
use anyhow::Context;
use clap::Args;
use serde_json::{Value, json};
use std::path::PathBuf;
use twotail::Robot;
use twotail::experiment;
use twotail::fit::{FitData, FitResult, FitSetup, HeldOut, Unknown, fit, leave_one_out};
use twotail::geometry::Geometry;
use twotail::lm::LmParams;
use twotail::parameter::{self, Parameter};
use twotail::predict::Predictor;

/// Format of the pictures a command writes into its output folder.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PictureFormat {
    /// Scalable vector graphics.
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

/// The model, its resolution and the threads, shared by the calibration commands.
#[derive(Args, Clone)]
pub struct ModelFlags {
    /// Robot file (JSON, see `twotail params`): the reference robot, whose
    /// values start a fit and whose lengths the geometry keeps; default: the
    /// paper's Figure 2a robot.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// The model: steady-periodic (linear, about a millisecond a robot) or
    /// time-domain (geometrically nonlinear, seconds a robot).
    #[arg(long, value_enum, default_value_t = ModelArg::Steady)]
    pub model: ModelArg,
    /// Segments per tail of the time-domain model, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = 32)]
    pub segments: usize,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

impl ModelFlags {
    /// The reference robot.
    pub fn robot(&self) -> anyhow::Result<Robot> {
        Ok(match &self.config {
            Some(path) => Robot::from_file(path)?,
            None => Robot::default(),
        })
    }

    /// The predictor of `--model`, validated.
    pub fn predictor(&self) -> anyhow::Result<Predictor> {
        if !(2..=400).contains(&self.segments) {
            return Err(twotail::Error::invalid(
                "--segments",
                self.segments as f64,
                "a whole number in [2, 400]",
            )
            .into());
        }
        Ok(match self.model {
            ModelArg::Steady => Predictor::steady(),
            ModelArg::Nonlinear => Predictor::nonlinear(twotail::sweep::NonlinearParams {
                transient: twotail::swim::transient::TransientParams {
                    segments: self.segments,
                },
                ..twotail::sweep::NonlinearParams::default()
            }),
        })
    }

    /// The worker pool of `--threads`.
    pub fn pool(&self) -> anyhow::Result<rayon::ThreadPool> {
        let n = match self.threads {
            Some(n) if (1..=super::MAX_THREADS).contains(&n) => n,
            Some(n) => {
                return Err(twotail::Error::invalid(
                    "--threads",
                    n as f64,
                    format!("a whole number in [1, {}]", super::MAX_THREADS),
                )
                .into());
            }
            None => 0,
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("could not start the worker threads")
    }
}

#[derive(Args)]
pub struct FitArgs {
    #[command(flatten)]
    pub model: ModelFlags,
    /// Reversal frequencies: CSV with columns ratio,reversal_hz,sd_hz (optional ratio_sd, n,
    /// short_length_um, long_length_um; `none` = no reversal in the band). Default, when
    /// neither --reversals nor --speeds is given: the paper's Figure 6 (data/experiments).
    #[arg(long, value_name = "FILE")]
    pub reversals: Option<PathBuf>,
    /// Speeds: CSV with columns ratio,frequency_hz,velocity_um_s,sd_um_s (optional lengths).
    #[arg(long, value_name = "FILE")]
    pub speeds: Option<PathBuf>,
    /// The parameters to fit, comma-separated, named as in the robot file: any of radius_um,
    /// magnetic_moment_a_m2, youngs_modulus_pa, viscosity_pa_s, short_length_um, ...
    #[arg(long, value_name = "LIST", default_value = "radius_um")]
    pub fit: String,
    /// Bounds of a fitted parameter, NAME=LOWER:UPPER (repeatable); default: a factor 10
    /// either way of the robot file's value.
    #[arg(long = "bound", value_name = "NAME=LO:HI")]
    pub bounds: Vec<String>,
    /// How the groups' tail lengths follow their ratio: one or more (comma-separated) of
    /// fixed-short, fixed-long, fixed-total (the robot file's short tail, long tail or total
    /// length is kept) or explicit (each row's short_length_um). Several are fitted and
    /// compared side by side.
    #[arg(long, value_name = "LIST", default_value = "fixed-short")]
    pub geometry: String,
    /// Skip the leave-one-out check (one refit per observation).
    #[arg(long)]
    pub no_loo: bool,
    /// Output JSON.
    #[arg(long, value_name = "FILE", default_value = "fit.json")]
    pub out: PathBuf,
    /// Picture of the data and the fitted models (SVG or PNG) [default: the output path with .svg].
    #[arg(long, value_name = "FILE", conflicts_with = "no_plot")]
    pub plot: Option<PathBuf>,
    /// Do not draw the picture.
    #[arg(long)]
    pub no_plot: bool,
}

/// The data of `--reversals`/`--speeds`, or the paper's Figure 6 if neither is given.
pub fn load_data(
    reversals: &Option<PathBuf>,
    speeds: &Option<PathBuf>,
) -> anyhow::Result<(FitData, Vec<String>)> {
    let mut sources = Vec::new();
    let mut data = FitData::default();
    if reversals.is_none() && speeds.is_none() {
        data.reversals = experiment::paper::figure6_reversals().rows;
        sources.push("the paper's Figure 6 (data/experiments/figure6_reversals.csv)".to_string());
    }
    if let Some(p) = reversals {
        data.reversals = experiment::read_reversals(p)?.rows;
        sources.push(p.display().to_string());
    }
    if let Some(p) = speeds {
        data.speeds = experiment::read_speeds(p)?.rows;
        sources.push(p.display().to_string());
    }
    Ok((data, sources))
}

/// The unknowns of `--fit` with the bounds of `--bound`.
fn unknowns(args: &FitArgs, reference: &Robot) -> anyhow::Result<Vec<Unknown>> {
    let params = parameter::parse_list("--fit", &args.fit)?;
    let mut out: Vec<Unknown> = params
        .iter()
        .map(|&p| {
            let (lower, upper) = p.default_bounds(p.get(reference));
            Unknown {
                parameter: p,
                lower,
                upper,
            }
        })
        .collect();
    for text in &args.bounds {
        let bad = |message: String| twotail::Error::InvalidInput {
            name: "--bound".into(),
            message,
        };
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| bad(format!("'{text}': expected NAME=LOWER:UPPER")))?;
        let p = Parameter::parse("--bound", name)?;
        let (lo, hi) = range
            .split_once(':')
            .ok_or_else(|| bad(format!("'{text}': expected NAME=LOWER:UPPER")))?;
        let num = |s: &str| -> anyhow::Result<f64> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("'{text}': '{s}' is not a finite number")).into())
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        let u = out.iter_mut().find(|u| u.parameter == p).ok_or_else(|| {
            bad(format!(
                "'{p}' is not among the fitted parameters (--fit {})",
                args.fit
            ))
        })?;
        u.lower = lo;
        u.upper = hi;
    }
    Ok(out)
}

pub fn run_fit(args: FitArgs) -> anyhow::Result<()> {
    let reference = args.model.robot()?;
    let predictor = args.model.predictor()?;
    let pool = args.model.pool()?;
    let geometries = Geometry::parse_list("--geometry", &args.geometry)?;
    let unknowns = unknowns(&args, &reference)?;
    check_output("--out", &args.out)?;
    let plot = match (&args.plot, args.no_plot) {
        (_, true) => None,
        (Some(p), false) => Some(p.clone()),
        (None, false) => Some(args.out.with_extension("svg")),
    };
    if let Some(p) = &plot {
        check_picture("--plot", p)?;
        if super::same_file(p, &args.out) {
            return Err(twotail::Error::InvalidInput {
                name: "--plot".into(),
                message: "the picture and --out are the same file".into(),
            }
            .into());
        }
    }
    let (data, sources) = load_data(&args.reversals, &args.speeds)?;
    // Check every row against every geometry before any work.
    twotail::fit::observations(&data)?;
    for g in &geometries {
        for r in &data.reversals {
            g.robot(
                &reference,
                r.ratio,
                r.short_um(),
                &format!("reversals line {}", r.line),
            )?;
        }
        for s in &data.speeds {
            g.robot(
                &reference,
                s.ratio,
                s.short_um(),
                &format!("speeds line {}", s.line),
            )?;
        }
    }
    let started = std::time::Instant::now();
    let mut results = Vec::new();
    for &geometry in &geometries {
        let setup = FitSetup {
            reference: reference.clone(),
            geometry,
            unknowns: unknowns.clone(),
            predictor: predictor.clone(),
            lm: LmParams::default(),
        };
        eprintln!(
            "twotail: fitting {} ({} model, geometry {geometry})",
            args.fit,
            predictor.kind.name()
        );
        let r = pool.install(|| fit(&data, &setup))?;
        let loo = if args.no_loo {
            None
        } else {
            eprintln!("twotail: leave-one-out, geometry {geometry}");
            Some(pool.install(|| leave_one_out(&data, &setup))?)
        };
        results.push((r, loo));
    }
    let best = (0..results.len())
        .min_by(|&a, &b| results[a].0.chi_square.total_cmp(&results[b].0.chi_square))
        .expect("at least one geometry");
    print!("{}", fit_table(&results, &data));
    let doc = fit_json(&results, best, &args, &sources);
    twotail::io::atomic_write(&args.out, |w| {
        let text = serde_json::to_string_pretty(&doc).expect("JSON values serialise");
        writeln!(w, "{text}").map_err(|source| twotail::Error::Io {
            path: args.out.clone(),
            source,
        })
    })?;
    if let Some(p) = &plot {
        super::pictures::fit_picture(p, &results, &data, &reference, &predictor)?;
        println!(
            "wrote {} and {} in {:.1} s",
            args.out.display(),
            p.display(),
            started.elapsed().as_secs_f64()
        );
    } else {
        println!(
            "wrote {} in {:.1} s",
            args.out.display(),
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Root mean square of the held-out normalized errors.
pub fn loo_rms(loo: &[HeldOut]) -> Option<f64> {
    let v: Vec<f64> = loo.iter().filter_map(|h| h.held_out.normalized).collect();
    (!v.is_empty()).then(|| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt())
}

fn estimate_text(e: &twotail::fit::Estimate) -> String {
    let mut s = match e.stderr {
        Some(se) => format!("{} = {:.6e} +- {:.2e}", e.parameter, e.value, se),
        None => format!(
            "{} = {:.6e} (not identifiable from these data)",
            e.parameter, e.value
        ),
    };
    if e.at_bound {
        s.push_str(" [at a bound]");
    }
    s
}

fn fit_table(results: &[(FitResult, Option<Vec<HeldOut>>)], data: &FitData) -> String {
    let mut out = String::new();
    for (r, loo) in results {
        out += &format!(
            "geometry {} ({} model): chi2 = {:.4} with {} dof{}\n",
            r.geometry,
            r.model,
            r.chi_square,
            r.dof,
            if r.converged { "" } else { " (NOT converged)" }
        );
        for e in &r.estimates {
            out += &format!("  {}\n", estimate_text(e));
        }
        out += "  observation                  observed      sd   predicted  (pred-obs)/sd";
        out += if loo.is_some() {
            "   held-out (pred-obs)/sd\n"
        } else {
            "\n"
        };
        for (k, res) in r.residuals.iter().enumerate() {
            let o = &res.observation;
            out += &format!(
                "  {:<26} {:>10.4} {:>7.3} {:>11} {:>14}",
                o.label(),
                o.observed,
                o.sd,
                res.predicted.map_or("none".into(), |p| format!("{p:.4}")),
                res.normalized.map_or("-".into(), |v| format!("{v:+.3}")),
            );
            if let Some(loo) = loo {
                let h = &loo[k].held_out;
                out += &format!(
                    " {:>11} {:>13}",
                    h.predicted.map_or("none".into(), |p| format!("{p:.4}")),
                    h.normalized.map_or("-".into(), |v| format!("{v:+.3}"))
                );
            }
            out += "\n";
        }
        for c in &r.no_reversal {
            out += &format!(
                "  ratio {}: observed no reversal in {}-{} Hz; model {}\n",
                c.ratio,
                c.band_hz.0,
                c.band_hz.1,
                if c.consistent {
                    "agrees (none)".to_string()
                } else {
                    format!(
                        "reverses at {} Hz",
                        c.predicted_hz
                            .iter()
                            .map(|f| format!("{f:.3}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            );
        }
        if let Some(t) = r.trend_matches {
            out += &format!(
                "  trend of reversal frequency with ratio: {}\n",
                if t {
                    "as measured"
                } else {
                    "OPPOSITE to the measurement"
                }
            );
        }
        if let Some(rms) = loo.as_deref().and_then(loo_rms) {
            out += &format!("  leave-one-out: rms held-out error {rms:.3} sd\n");
        }
    }
    if results.len() > 1 {
        out += "hypotheses side by side (same data, same fitted parameters):\n";
        out += "  geometry        chi2/dof    trend      no-reversal rows    loo rms (sd)\n";
        for (r, loo) in results {
            let nr = &r.no_reversal;
            out += &format!(
                "  {:<14} {:>9} {:>9} {:>18} {:>14}\n",
                r.geometry.name(),
                if r.dof > 0 {
                    format!("{:.3}", r.chi_square / r.dof as f64)
                } else {
                    format!("{:.3}/0", r.chi_square)
                },
                r.trend_matches
                    .map_or("-", |t| if t { "matches" } else { "opposite" }),
                if nr.is_empty() {
                    "-".to_string()
                } else {
                    format!(
                        "{}/{} consistent",
                        nr.iter().filter(|c| c.consistent).count(),
                        nr.len()
                    )
                },
                loo.as_deref()
                    .and_then(loo_rms)
                    .map_or("-".into(), |v| format!("{v:.3}")),
            );
        }
    }
    let _ = data;
    out
}

fn hypothesis_json(r: &FitResult, loo: &Option<Vec<HeldOut>>) -> Value {
    let fitted: serde_json::Map<String, Value> = r
        .estimates
        .iter()
        .map(|e| {
            (
                e.parameter.name().to_string(),
                json!({
                    "value": e.value,
                    "stderr": e.stderr,
                    "stderr_scaled": e.stderr_scaled,
                    "identifiable": e.identifiable,
                    "at_bound": e.at_bound,
                    "start": e.start,
                    "bounds": [e.bounds.0, e.bounds.1],
                }),
            )
        })
        .collect();
    json!({
        "geometry": r.geometry.name(),
        "model": r.model,
        "fitted": fitted,
        "objective_chi_square": r.chi_square,
        "dof": r.dof,
        "reduced_chi_square": (r.dof > 0).then(|| r.chi_square / r.dof as f64),
        "converged": r.converged,
        "iterations": r.iterations,
        "correlation": r.correlation,
        "trend_matches": r.trend_matches,
        "residuals": r.residuals,
        "no_reversal": r.no_reversal,
        "leave_one_out": loo,
        "leave_one_out_rms_sd": loo.as_deref().and_then(loo_rms),
        "robot": r.robot,
    })
}

fn fit_json(
    results: &[(FitResult, Option<Vec<HeldOut>>)],
    best: usize,
    args: &FitArgs,
    sources: &[String],
) -> Value {
    let mut doc = hypothesis_json(&results[best].0, &results[best].1);
    let obj = doc.as_object_mut().expect("an object");
    obj.insert(
        "produced_by".into(),
        json!({
            "program": "twotail fit",
            "version": env!("CARGO_PKG_VERSION"),
            "config": args.model.config.as_ref().map(|p| p.display().to_string()),
            "data": sources,
            "fit": args.fit,
            "geometry": args.geometry,
        }),
    );
    obj.insert(
        "hypotheses".into(),
        Value::Array(results.iter().map(|(r, l)| hypothesis_json(r, l)).collect()),
    );
    doc
}
