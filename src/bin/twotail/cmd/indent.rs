//! `twotail indent`: the tail modulus from nanoindentation curves
//! (Oliver-Pharr, [`twotail::data::indent`]).

use crate::args::{Files, RobotArgs, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::data::indent::{IndentParams, Tip, TipShape};
use twotail::study::indentation::{IndentFiles, analyse_curves, picture_names};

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
    #[arg(
        long,
        value_name = "R",
        default_value_t = 25.0,
        allow_hyphen_values = true
    )]
    tip_radius_um: f64,
    /// Tip Young's modulus (Pa), > 0.
    #[arg(
        long,
        value_name = "PA",
        default_value_t = 1141e9,
        allow_hyphen_values = true
    )]
    tip_modulus_pa: f64,
    /// Tip Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.07,
        allow_hyphen_values = true
    )]
    tip_poisson: f64,
    /// Sample Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.2,
        allow_hyphen_values = true
    )]
    sample_poisson: f64,
    /// Contact-depth geometry factor epsilon, in (0, 1].
    #[arg(
        long,
        value_name = "EPS",
        default_value_t = 0.75,
        allow_hyphen_values = true
    )]
    epsilon: f64,
    /// Fraction of the unloading fitted, from the top, in (0, 1].
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.8,
        allow_hyphen_values = true
    )]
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
    size: crate::args::SizeArgs,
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

    /// Every output checked against every input and each other, the
    /// pictures of `--plot` too (its folder is one or can be made).
    fn check_files(&self) -> anyhow::Result<()> {
        for (flag, p) in [("--out", &self.out), ("--robot-out", &self.robot_out)] {
            if let Some(p) = p {
                twotail::fs::check_output(flag, p)?;
            }
        }
        let mut files = Files::new().input("--config", self.robot.file());
        for c in &self.curve {
            files = files.input("--curve", Some(c));
        }
        if let Some(dir) = &self.plot {
            let names = picture_names(&self.curve, self.format);
            twotail::fs::check_output_dir("--plot", dir, &names)?;
            files = files.outputs_in("--plot", dir, &names);
        }
        let files = files.output("--out", self.out.as_deref());
        Ok(files
            .output("--robot-out", self.robot_out.as_deref())
            .check()?)
    }
}

pub fn indent(args: IndentArgs) -> anyhow::Result<()> {
    let params = args.params();
    params.validate().map_err(flagged)?;
    args.check_files()?;
    let robot = args.robot.robot()?;
    let size = args.size.size()?;
    let set = analyse_curves(&args.curve, &params)?;
    for note in set.notes() {
        eprintln!("twotail: note: {note}");
    }
    print!("{}", set.summary());
    let files = IndentFiles {
        table: args.out.clone(),
        robot: args.robot_out.clone().map(|p| (p, robot)),
        pictures: args.plot.clone().map(|d| (d, args.format, size)),
    };
    set.outputs(&files)?.commit()?;
    for path in args.out.iter().chain(&args.robot_out) {
        println!("wrote {}", path.display());
    }
    Ok(())
}
