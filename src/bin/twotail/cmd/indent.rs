//! `twotail indent`: the tail modulus from nanoindentation curves
//! (Oliver-Pharr, [`twotail::data::indent`]).

use crate::args::{RobotArgs, flag_name, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::Robot;
use twotail::data::indent::{DEFAULT_TIP_RADIUS_UM, IndentParams, Tip, TipShape};
use twotail::study::indentation::{IndentFiles, analyse_curves};

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The robot that --robot-out writes with the measured modulus",
))))]
pub struct IndentArgs {
    /// A curve: CSV with columns depth_nm,load_un (others, such as time_s, ignored). Repeat for several.
    #[arg(long, value_name = "FILE", required = true, num_args = 1..)]
    curve: Vec<PathBuf>,
    /// Tip shape for the contact area.
    #[arg(long, value_enum, default_value_t = TipShape::Sphere)]
    tip: TipShape,
    /// Tip radius (um) of a sphere or paraboloid, in (0, 1e4].
    #[arg(long, value_name = "R", default_value_t = DEFAULT_TIP_RADIUS_UM)]
    tip_radius_um: f64,
    /// Tip Young's modulus (Pa), > 0.
    #[arg(long, value_name = "PA", default_value_t = IndentParams::default().tip_modulus)]
    tip_modulus_pa: f64,
    /// Tip Poisson ratio, in (-1, 0.5].
    #[arg(long, value_name = "NU", default_value_t = IndentParams::default().tip_poisson)]
    tip_poisson: f64,
    /// Sample Poisson ratio, in (-1, 0.5].
    #[arg(long, value_name = "NU", default_value_t = IndentParams::default().sample_poisson)]
    sample_poisson: f64,
    /// Contact-depth geometry factor epsilon, in (0, 1].
    #[arg(long, value_name = "EPS", default_value_t = IndentParams::default().epsilon)]
    epsilon: f64,
    /// Fraction of the unloading fitted, from the top, in (0, 1].
    #[arg(long, value_name = "F", default_value_t = IndentParams::default().fit_fraction)]
    fit_fraction: f64,
    /// Output CSV, one row per curve.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write a robot file (the default robot, or --config) with the mean modulus as tails.youngs_modulus_pa.
    #[arg(long, value_name = "FILE")]
    robot_out: Option<PathBuf>,
    #[command(flatten)]
    robot: RobotArgs,
    /// Draw each curve with its fitted unloading law into this folder (created if missing), as
    /// <curve file name without extension>.svg (or .png with --format png).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// Format of the pictures of --plot.
    #[arg(long, value_enum, default_value_t = twotail::plot::PictureFormat::Svg, requires = "plot")]
    format: twotail::plot::PictureFormat,
    #[command(flatten)]
    size: twotail::plot::PictureSize,
}

impl IndentArgs {
    /// The analysis parameters of the flags.
    fn params(&self) -> IndentParams {
        IndentParams {
            tip: Tip::new(self.tip, self.tip_radius_um / 1e6),
            tip_modulus: self.tip_modulus_pa,
            tip_poisson: self.tip_poisson,
            sample_poisson: self.sample_poisson,
            epsilon: self.epsilon,
            fit_fraction: self.fit_fraction,
        }
    }
}

pub fn indent(args: IndentArgs) -> anyhow::Result<()> {
    let params = args.params();
    params.validate().map_err(flagged)?;
    let size = args.size;
    let files = IndentFiles {
        table: args.out.clone(),
        robot: args.robot_out.clone().map(|p| (p, Robot::default())),
        pictures: args.plot.clone().map(|d| (d, args.format, size)),
    };
    files
        .check(&args.curve, args.robot.inputs(flag_name))
        .map_err(flagged)?;
    let robot = (args.robot).robot_except(&[("tails.youngs_modulus_pa", "the indentation")])?;
    let set = analyse_curves(&args.curve, &params)?;
    for note in set.notes() {
        eprintln!("twotail: note: {note}");
    }
    crate::out(set.summary())?;
    let files = IndentFiles {
        robot: files.robot.map(|(p, _)| (p, robot)),
        ..files
    };
    let outputs = set.outputs(&files)?;
    outputs.commit()?;
    crate::out(outputs.wrote())
}
