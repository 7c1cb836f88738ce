//! `twotail fit`: calibration of robot parameters to measurements
//! ([`twotail::fit`]), for one or more geometry hypotheses.

use crate::args::{Files, ModelArgs, PlotArgs, RobotArgs, ThreadArgs, check_files, check_output};
use clap::Args;
use std::path::PathBuf;
use twotail::Robot;
use twotail::experiment;
use twotail::fit::{FitData, FitSetup, Unknown, fit as fit_data, leave_one_out};
use twotail::geometry::Geometry;
use twotail::lm::LmParams;
use twotail::parameter::{self, Parameter};
use twotail::predict::Predictor;
use twotail::study::fit_report::{FitLabels, fit_json, fit_table};

#[derive(Args)]
pub struct FitArgs {
    /// The reference robot, whose values start a fit and whose lengths the geometry keeps.
    #[command(flatten)]
    pub robot: RobotArgs,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub threads: ThreadArgs,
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
    /// Picture of the data and the fitted models.
    #[command(flatten)]
    pub plot: PlotArgs,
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

pub fn fit(args: FitArgs) -> anyhow::Result<()> {
    let reference = args.robot.robot()?;
    let predictor = Predictor::new(args.model.model()?);
    let pool = args.threads.pool()?;
    let geometries = Geometry::parse_list("--geometry", &args.geometry)?;
    let unknowns = unknowns(&args, &reference)?;
    check_output("--out", &args.out)?;
    let plot = args.plot.picture(&args.out)?;
    let files = Files::new()
        .input("--config", args.robot.config.as_deref())
        .input("--reversals", args.reversals.as_deref())
        .input("--speeds", args.speeds.as_deref())
        .output("--out", Some(&args.out))
        .output("--plot", plot.as_deref());
    check_files(files)?;
    let (data, sources) = load_data(&args.reversals, &args.speeds)?;
    check_rows(&data, &geometries, &reference)?;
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
            predictor.model.name()
        );
        let r = pool.install(|| fit_data(&data, &setup))?;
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
    print!("{}", fit_table(&results));
    let labels = FitLabels {
        config: args.robot.label(),
        data: sources,
        fit: args.fit.clone(),
        geometry: args.geometry.clone(),
    };
    let mut set = twotail::outputs::OutputSet::new();
    let doc = fit_json(&results, best, &labels);
    set.write(
        &args.out,
        (serde_json::to_string_pretty(&doc)? + "\n").as_bytes(),
    )?;
    if let Some(p) = &plot {
        set.write_with(p, |t| {
            twotail::study::pictures::fit(t, &results, &data, &predictor)
        })?;
    }
    set.commit()?;
    let elapsed = started.elapsed().as_secs_f64();
    match &plot {
        Some(p) => {
            println!(
                "wrote {} and {} in {elapsed:.1} s",
                args.out.display(),
                p.display()
            );
        }
        None => println!("wrote {} in {elapsed:.1} s", args.out.display()),
    }
    Ok(())
}

/// Checks every row against every geometry before any work.
fn check_rows(data: &FitData, geometries: &[Geometry], reference: &Robot) -> anyhow::Result<()> {
    twotail::fit::observations(data)?;
    for g in geometries {
        for r in &data.reversals {
            let line = format!("reversals line {}", r.line);
            g.robot(reference, r.ratio, r.short_um(), &line)?;
        }
        for s in &data.speeds {
            let line = format!("speeds line {}", s.line);
            g.robot(reference, s.ratio, s.short_um(), &line)?;
        }
    }
    Ok(())
}
