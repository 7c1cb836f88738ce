//! `twotail design`: inverse design within the drive's band
//! ([`twotail::study::design`]); the steering search runs as a library job.

use crate::args::{
    Files, ModelArgs, RobotArgs, ShardArgs, SizeArgs, ThreadArgs, flagged, run_study,
};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use twotail::data::geometry::Geometry;
use twotail::run::JobSpec;
use twotail::run::steer::{SteerLabels, SteerSpec};
use twotail::study::design::ReversalTarget;
use twotail::study::predict::Predictor;
use twotail::study::sweep::Grid;

#[derive(Args)]
pub struct DesignArgs {
    #[command(subcommand)]
    mode: DesignMode,
}

#[derive(Subcommand)]
enum DesignMode {
    /// The length ratio that puts the reversal at a target frequency, with its sensitivities.
    Reversal(ReversalDesignArgs),
    /// Two robots steered independently by frequency alone: ratios and short tails that
    /// maximise the windows where they swim opposite ways.
    Steer(SteerArgs),
}

/// The reference robot, the model and the threads of both designs.
#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The reference robot: its head, tail radii and material, fluid and drive band are kept; \
     the design chooses the ratio (reversal: with the tail length that --geometry keeps) or the \
     ratio and the short tail (steer)",
))))]
struct DesignModel {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    threads: ThreadArgs,
}

#[derive(Args)]
struct ReversalDesignArgs {
    #[command(flatten)]
    base: DesignModel,
    /// The target reversal frequency (Hz), in (0, 1e6].
    #[arg(long, value_name = "F", allow_hyphen_values = true)]
    target_hz: f64,
    /// What stays fixed as the ratio changes: fixed-short (the robot file's short tail),
    /// fixed-long or fixed-total.
    #[arg(long, value_name = "G", default_value = "fixed-short")]
    geometry: String,
    /// Largest ratio searched, in (1.02, 100].
    #[arg(
        long,
        value_name = "R",
        default_value_t = 3.0,
        allow_hyphen_values = true
    )]
    max_ratio: f64,
    /// Output folder (created if missing): design_reversal.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    out: PathBuf,
    /// Format of the picture.
    #[arg(long, value_enum, default_value_t = twotail::plot::PictureFormat::Svg)]
    format: twotail::plot::PictureFormat,
    #[command(flatten)]
    size: SizeArgs,
}

#[derive(Args)]
#[command(mut_arg("chunk_size", |a| a.help(crate::args::chunk_help(
    "candidate robots (ratio x short tail)", "steer",
))))]
struct SteerArgs {
    #[command(flatten)]
    base: DesignModel,
    /// Candidate ratios, each in (1, 100]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "R",
        default_value = "1.1:3:20",
        allow_hyphen_values = true
    )]
    ratio: String,
    /// Candidate short-tail lengths (um), each in (0, 1e4]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "L",
        default_value = "100:400:16",
        allow_hyphen_values = true
    )]
    short_um: String,
    /// How many of the best pairs to report, in [1, 1000].
    #[arg(long, value_name = "N", default_value_t = 5)]
    keep: usize,
    /// Output folder (created if missing): design_steering.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    out: PathBuf,
    /// Format of the picture.
    #[arg(long, value_enum, default_value_t = twotail::plot::PictureFormat::Svg)]
    format: twotail::plot::PictureFormat,
    #[command(flatten)]
    size: SizeArgs,
    #[command(flatten)]
    shard: ShardArgs,
}

pub fn design(args: DesignArgs) -> anyhow::Result<()> {
    match args.mode {
        DesignMode::Reversal(a) => reversal(a),
        DesignMode::Steer(a) => steer(a),
    }
}

fn reversal(args: ReversalDesignArgs) -> anyhow::Result<()> {
    let target = ReversalTarget {
        reference: args.base.robot.robot()?,
        geometry: Geometry::parse("--geometry", &args.geometry)?,
        predictor: Predictor::new(args.base.model.model()?),
        target_hz: args.target_hz,
        max_ratio: args.max_ratio,
        picture_format: args.format,
        picture_size: args.size.size()?,
        config: args.base.robot.label(),
    };
    target.validate().map_err(flagged)?;
    let pool = args.base.threads.pool()?;
    let files = Files::new().input("--config", args.base.robot.file());
    files.check_in_folder("--out", &args.out, &target.output_files())?;
    let designs = pool.install(|| target.designs())?;
    print!("{}", target.table(&designs));
    let band = target.reference.drive.band_hz;
    if !(band[0]..=band[1]).contains(&args.target_hz) {
        eprintln!(
            "twotail: note: {} Hz lies outside the robot's drive band {}-{} Hz",
            args.target_hz, band[0], band[1]
        );
    }
    pool.install(|| target.write(&designs, &args.out))?;
    println!(
        "wrote {}/design_reversal.csv, .json and .{} (error bars: the ratio error that moves the reversal by 10 %)",
        args.out.display(),
        target.picture_format.ext()
    );
    Ok(())
}

impl SteerArgs {
    fn spec(&self) -> anyhow::Result<SteerSpec> {
        use twotail::domain::{RATIO, TAIL_LENGTH_UM};
        let ratios = Grid::parse_in("--ratio", &self.ratio, &RATIO)?;
        let shorts = Grid::parse_in("--short-um", &self.short_um, &TAIL_LENGTH_UM)?;
        let spec = SteerSpec {
            reference: self.base.robot.robot()?,
            model: self.base.model.model()?,
            ratios: ratios.values().to_vec(),
            short_lengths_um: shorts.values().to_vec(),
            keep: self.keep,
            picture_format: self.format,
            picture_size: self.size.size()?,
            labels: SteerLabels {
                config: self.base.robot.label(),
                ratio: self.ratio.clone(),
                short_um: self.short_um.clone(),
            },
        };
        spec.validate().map_err(flagged)?;
        Ok(spec)
    }
}

fn steer(args: SteerArgs) -> anyhow::Result<()> {
    let spec = args.spec()?;
    let pool = args.base.threads.pool()?;
    let files = Files::new().input("--config", args.base.robot.file());
    let files = args.shard.files(files, &args.out)?;
    files.check_in_folder("--out", &args.out, &spec.output_files())?;
    run_study(&pool, &JobSpec::Steer(spec), &args.shard, &args.out)
}
