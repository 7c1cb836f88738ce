//! `twotail fit`: calibration of robot parameters to measurements
//! ([`twotail::fit`]), for one or more geometry hypotheses.

use crate::args::{Files, ModelArgs, PlotArgs, RobotArgs, ThreadArgs, check_files, check_output};
use clap::Args;
use std::path::PathBuf;
use twotail::Robot;
use twotail::experiment;
use twotail::fit::{FitData, FitSetup, SdMeaning, Unknown, fit as fit_data, leave_one_out};
use twotail::geometry::Geometry;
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
    /// The robot of the speeds, for a joint fit of two experiments (the paper's Figure 5
    /// robot: data/robots/figure5.json). It keeps its own tail lengths and takes the fitted
    /// tail material and radii, fluid, wall and drive as they are, and the fitted head moment
    /// and sizes as the same factor of its own. Default: the speeds are of the --config robot.
    #[arg(long, value_name = "FILE", requires = "speeds")]
    pub speeds_config: Option<PathBuf>,
    /// What the sds of the data stand for: spread (the between-robot spread of a group, as
    /// given) or mean (the error of the group mean, sd / sqrt(n), where the row gives n).
    #[arg(long, value_name = "MEANING", default_value = "spread")]
    pub sd: String,
    /// The parameters to fit, comma-separated, named as in the robot file: any of radius_um,
    /// long_radius_um, wall_distance_um, magnetic_moment_a_m2, youngs_modulus_pa,
    /// viscosity_pa_s, short_length_um, ... With both radii, radius_um is the short tail's.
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
    /// Also write the fitted robot (the best hypothesis's, lowest chi2) as a robot file that
    /// every command takes (--config).
    #[arg(long, value_name = "FILE")]
    pub robot_out: Option<PathBuf>,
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
        let table = experiment::read_speeds(p)?;
        // The paper's Figure 5 file says its sd is ASSUMED.
        data.speed_sd_assumed = table.provenance.contains("ASSUMED");
        data.speeds = table.rows;
        sources.push(p.display().to_string());
    }
    Ok((data, sources))
}

/// The unknowns of `--fit` with the bounds of `--bound`.
fn unknowns(args: &FitArgs, reference: &Robot) -> anyhow::Result<Vec<Unknown>> {
    let params = parameter::parse_list("--fit", &args.fit)?;
    let mut out: Vec<Unknown> = params
        .iter()
        .map(|&p| Unknown::around(p, reference))
        .collect::<twotail::Result<_>>()?;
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
    let speed_robot = match &args.speeds_config {
        Some(p) => Some(Robot::from_file(p)?),
        None => None,
    };
    let sd = SdMeaning::parse("--sd", &args.sd)?;
    let predictor = Predictor::new(args.model.model()?);
    let pool = args.threads.pool()?;
    let geometries = Geometry::parse_list("--geometry", &args.geometry)?;
    let mut unknowns = unknowns(&args, &reference)?;
    if let Some(s) = &speed_robot {
        shared_wall_bound(&mut unknowns, s, &reference, &args)?;
    }
    check_output("--out", &args.out)?;
    if let Some(p) = &args.robot_out {
        check_output("--robot-out", p)?;
    }
    let plot = args.plot.picture(&args.out)?;
    let plot_size = args.plot.size.size()?;
    let files = Files::new()
        .input("--config", args.robot.config.as_deref())
        .input("--reversals", args.reversals.as_deref())
        .input("--speeds", args.speeds.as_deref())
        .input("--speeds-config", args.speeds_config.as_deref())
        .output("--out", Some(&args.out))
        .output("--robot-out", args.robot_out.as_deref())
        .output("--plot", plot.as_deref());
    check_files(files)?;
    let (data, sources) = load_data(&args.reversals, &args.speeds)?;
    check_rows(&data, &geometries, &reference, speed_robot.as_ref(), sd)?;
    let started = std::time::Instant::now();
    let setups: Vec<FitSetup> = geometries
        .iter()
        .map(|&geometry| FitSetup {
            sd,
            speed_robot: speed_robot.clone(),
            ..FitSetup::new(
                reference.clone(),
                geometry,
                unknowns.clone(),
                predictor.clone(),
            )
        })
        .collect();
    let results = pool.install(|| run_fits(&args, &data, &setups))?;
    let best = (0..results.len())
        .min_by(|&a, &b| results[a].0.chi_square.total_cmp(&results[b].0.chi_square))
        .expect("at least one geometry");
    print!("{}", fit_table(&results));
    let outputs = Outputs {
        plot: plot.as_deref().map(|p| (p, plot_size)),
        sources,
        data: &data,
        predictor: &predictor,
    };
    write_outputs(&args, &results, best, outputs)?;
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

/// What the outputs of a fit need besides the arguments and the results.
struct Outputs<'a> {
    plot: Option<(&'a std::path::Path, twotail::io::PictureSize)>,
    sources: Vec<String>,
    data: &'a FitData,
    predictor: &'a Predictor,
}

/// `fit.json`, the picture and the fitted robot, written as one set.
fn write_outputs(
    args: &FitArgs,
    results: &[twotail::study::fit_report::Fitted],
    best: usize,
    o: Outputs,
) -> anyhow::Result<()> {
    let labels = FitLabels {
        config: args.robot.label(),
        data: o.sources,
        fit: args.fit.clone(),
        geometry: args.geometry.clone(),
    };
    let mut set = twotail::outputs::OutputSet::new();
    let doc = fit_json(results, best, &labels);
    set.write(
        &args.out,
        (serde_json::to_string_pretty(&doc)? + "\n").as_bytes(),
    )?;
    if let Some((p, size)) = o.plot {
        set.write_with(p, |t| {
            twotail::study::pictures::fit((t, size), results, o.data, o.predictor)
        })?;
    }
    if let Some(p) = &args.robot_out {
        let robot = fitted_robot(&results[best].0, args);
        set.write(p, (robot.to_json() + "\n").as_bytes())?;
    }
    set.commit()?;
    Ok(())
}

/// A shared wall no closer than the speed robot `s` allows either: the
/// lower bound of a fitted `wall_distance_um` without `--bound` raised to
/// its limit, and a start closer than that refused.
fn shared_wall_bound(
    unknowns: &mut [Unknown],
    s: &Robot,
    reference: &Robot,
    args: &FitArgs,
) -> anyhow::Result<()> {
    // A shared wall no closer than the speed robot allows either.
    for u in unknowns.iter_mut() {
        let bounded = args
            .bounds
            .iter()
            .any(|b| b.trim().starts_with("wall_distance_um"));
        if u.parameter == Parameter::WallDistanceUm && !bounded {
            let closest = s.closest_wall_um();
            let start = Parameter::WallDistanceUm.get(reference);
            if start < closest {
                return Err(twotail::Error::invalid(
                    "fluid.wall_distance_um",
                    start,
                    format!(
                        ">= {:.2} um, the closest wall the --speeds-config robot allows (the wall is shared)",
                        (closest * 100.0).ceil() / 100.0
                    ),
                )
                .into());
            }
            u.lower = u.lower.max(closest * (1.0 + 1e-9));
        }
    }
    Ok(())
}

/// Each setup's fit and, unless `--no-loo`, its leave-one-out check.
fn run_fits(
    args: &FitArgs,
    data: &FitData,
    setups: &[FitSetup],
) -> anyhow::Result<Vec<twotail::study::fit_report::Fitted>> {
    let mut results = Vec::new();
    for setup in setups {
        let (geometry, model) = (setup.geometry, setup.predictor.model.name());
        eprintln!(
            "twotail: fitting {} ({model} model, geometry {geometry})",
            args.fit
        );
        let r = fit_data(data, setup)?;
        let loo = if args.no_loo {
            None
        } else {
            eprintln!("twotail: leave-one-out, geometry {geometry}");
            Some(leave_one_out(data, setup)?)
        };
        results.push((r, loo));
    }
    Ok(results)
}

/// The fitted robot of `r` as a robot file, its provenance saying how it
/// was made.
fn fitted_robot(r: &twotail::fit::FitResult, args: &FitArgs) -> Robot {
    let mut robot = r.robot.clone();
    let values: Vec<String> = r
        .estimates
        .iter()
        .map(|e| format!("{} = {}", e.parameter, e.value))
        .collect();
    robot.provenance = format!(
        "Fitted by twotail fit --fit {} (geometry {}, {} model, --sd {}): {}; {}. Started from {}.",
        args.fit,
        r.geometry,
        r.model,
        r.sd.name(),
        values.join(", "),
        twotail::study::fit_report::statistics_text(r),
        args.robot
            .label()
            .unwrap_or_else(|| "the default robot".into()),
    );
    robot
}

/// Checks every row against every geometry before any work.
fn check_rows(
    data: &FitData,
    geometries: &[Geometry],
    reference: &Robot,
    speed_robot: Option<&Robot>,
    sd: SdMeaning,
) -> anyhow::Result<()> {
    twotail::fit::observations(data, sd)?;
    for g in geometries {
        for r in &data.reversals {
            let line = format!("reversals line {}", r.line);
            g.robot(reference, r.ratio, r.short_um(), &line)?;
        }
        for s in &data.speeds {
            let line = format!("speeds line {}", s.line);
            match speed_robot {
                Some(robot) => Geometry::FixedShort.robot(robot, s.ratio, s.short_um(), &line)?,
                None => g.robot(reference, s.ratio, s.short_um(), &line)?,
            };
        }
    }
    Ok(())
}
