//! `twotail fit`: calibration of robot parameters to measurements
//! ([`twotail::study::fit`]), for one or more geometry hypotheses.

use crate::args::{PlotArgs, StudyBase, flag_name, flagged, robot_file, robot_label};
use clap::Args;
use std::path::PathBuf;
use twotail::data::measured::Measured;
use twotail::study::fit::render::fit_table;
use twotail::study::fit::{FitAsk, FitFiles, SdMeaning, parse_bound};

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The reference robot: its values of the --fit parameters start the fit (and set their \
     default bounds), its other values are kept, and --geometry keeps its lengths",
))))]
pub struct FitArgs {
    #[command(flatten)]
    pub base: StudyBase,
    /// Reversal frequencies: CSV with columns ratio,reversal_hz,sd_hz (optional ratio_sd, n,
    /// short_length_um, long_length_um; `none` = no reversal in the band). Default, when
    /// neither --reversals nor --speeds is given: the paper's Figure 6 (data/experiments).
    #[arg(long, value_name = "FILE")]
    pub reversals: Option<PathBuf>,
    /// Speeds: CSV with columns ratio,frequency_hz,velocity_um_s,sd_um_s (optional lengths).
    #[arg(long, value_name = "FILE")]
    pub speeds: Option<PathBuf>,
    /// The robot of the speeds, a robot file or a shipped robot's name, for a joint fit of two
    /// experiments (the paper's Figure 5 robot: figure5). It keeps its own tail lengths and takes the fitted
    /// tail material and radii, fluid, wall and drive as they are, and the fitted head moment
    /// and sizes as the same factor of its own. Default: the speeds are of the --config robot.
    #[arg(long, value_name = "FILE|NAME", requires = "speeds")]
    pub speeds_config: Option<PathBuf>,
    /// What the sds of the data stand for: spread (the between-robot spread of a group, as
    /// given) or mean (the error of the group mean, sd / sqrt(n), where the row gives n).
    #[arg(long, value_name = "MEANING", default_value = "spread")]
    pub sd: String,
    /// The parameters to fit, comma-separated, named as in the robot file: any of radius_um,
    /// long_radius_um, wall_distance_um, magnetic_moment_a_m2, youngs_modulus_pa,
    /// viscosity_pa_s, short_length_um, ... With both radii, radius_um is the short tail's.
    #[arg(long, value_name = "LIST", default_value_t = FitAsk::default().fit)]
    pub fit: String,
    /// Bounds of a fitted parameter, NAME=LOWER:UPPER (repeatable); default: a factor 10
    /// either way of the robot file's value.
    #[arg(long = "bound", value_name = "NAME=LO:HI")]
    pub bounds: Vec<String>,
    /// How the groups' tail lengths follow their ratio: one or more (comma-separated) of
    /// fixed-short, fixed-long, fixed-total (the robot file's short tail, long tail or total
    /// length is kept) or explicit (each row's short_length_um). Several are fitted and
    /// compared side by side.
    #[arg(long, value_name = "LIST", default_value_t = FitAsk::default().geometry)]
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

/// The calibration the flags ask for.
fn ask(args: &FitArgs) -> anyhow::Result<FitAsk> {
    let speed_robot = match &args.speeds_config {
        Some(p) => Some(twotail::data::robots::resolve("--speeds-config", p)?.robot()?),
        None => None,
    };
    let bounds = args.bounds.iter().map(|b| parse_bound("--bound", b));
    Ok(FitAsk {
        reference: args.base.robot.robot()?,
        config: args.base.robot.label(),
        speed_robot,
        speeds_config: args.speeds_config.as_deref().map(robot_label),
        reversals: args.reversals.clone().map(Measured::File),
        speeds: args.speeds.clone().map(Measured::File),
        sd: SdMeaning::parse("--sd", &args.sd)?,
        model: args.base.model.model()?,
        fit: args.fit.clone(),
        bounds: bounds.collect::<twotail::Result<_>>()?,
        geometry: args.geometry.clone(),
        leave_one_out: !args.no_loo,
    })
}

/// The files of the flags, checked against every input and each other.
fn files(args: &FitArgs) -> anyhow::Result<FitFiles> {
    let files = FitFiles {
        out: args.out.clone(),
        picture: args.plot.picture(&args.out)?,
        picture_size: args.plot.size,
        robot: args.robot_out.clone(),
    };
    let inputs = args
        .base
        .robot
        .inputs(flag_name)
        .input("reversals", args.reversals.as_deref())
        .input("speeds", args.speeds.as_deref())
        .input("speeds_config", robot_file(args.speeds_config.as_deref()));
    files.check(inputs).map_err(flagged)?;
    Ok(files)
}

pub fn fit(args: FitArgs) -> anyhow::Result<()> {
    let ask = ask(&args)?;
    let pool = args.base.threads.pool()?;
    let files = files(&args)?;
    let (request, labels) = ask.request().map_err(flagged)?;
    let started = std::time::Instant::now();
    let note = |m: &str| eprintln!("twotail: {m}");
    let run = pool.install(|| request.run(&note)).map_err(flagged)?;
    crate::out(fit_table(&run.results))?;
    run.outputs(&request, &labels, &files)?.commit()?;
    crate::out(files.wrote(started.elapsed().as_secs_f64()))
}
