//! `twotail design steer`: two robots steered independently by frequency,
//! a library job ([`twotail::run::steer`]) run whole or sharded.

use crate::args::{FolderPictures, ShardArgs, StudyBase, flag_name, flagged, run_study};
use clap::Args;
use std::path::PathBuf;
use twotail::run::JobSpec;
use twotail::run::steer::SteerSpec;
use twotail::study::produced_by::ProducedBy;
use twotail::study::sweep::Grid;

/// The reference robot, the model and the threads of both designs.
#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The reference robot: its head, tail radii and material, fluid and drive band are kept; \
     the design chooses the ratio (reversal: with the tail length that --geometry keeps) or the \
     ratio and the short tail (steer)",
))))]
pub struct DesignModel {
    #[command(flatten)]
    pub base: StudyBase,
}

#[derive(Args)]
#[command(mut_arg("chunk_size", |a| a.help(crate::args::chunk_help(
    "candidate robots (ratio x short tail)", "steer",
))))]
pub struct SteerArgs {
    #[command(flatten)]
    base: DesignModel,
    /// Candidate ratios, each in (1, 100]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "R",
        default_value = twotail::run::steer::DEFAULT_RATIOS,
        allow_hyphen_values = true
    )]
    ratio: String,
    /// Candidate short-tail lengths (um), each in (0, 1e4]: a list or START:STOP:COUNT.
    #[arg(
        long,
        value_name = "L",
        default_value = twotail::run::steer::DEFAULT_SHORT_UM,
        allow_hyphen_values = true
    )]
    short_um: String,
    /// How many of the best pairs to report, in [1, 1000].
    #[arg(long, value_name = "N", default_value_t = twotail::run::steer::DEFAULT_KEEP)]
    keep: usize,
    /// Output folder (created if missing): design_steering.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    out: PathBuf,
    #[command(flatten)]
    pictures: FolderPictures,
    #[command(flatten)]
    shard: ShardArgs,
}

impl SteerArgs {
    fn spec(&self) -> anyhow::Result<SteerSpec> {
        use twotail::domain::{RATIO, TAIL_LENGTH_UM};
        let ratios = Grid::parse_in("--ratio", &self.ratio, &RATIO)?;
        let shorts = Grid::parse_in("--short-um", &self.short_um, &TAIL_LENGTH_UM)?;
        let spec = SteerSpec {
            reference: (self.base.base.robot).robot_except(&[
                ("tails.ratio", "--ratio"),
                ("tails.short_length_um", "--short-um"),
            ])?,
            model: self.base.base.model.model()?,
            ratios: ratios.values().to_vec(),
            short_lengths_um: shorts.values().to_vec(),
            keep: self.keep,
            picture_format: self.pictures.format,
            picture_size: self.pictures.size,
            labels: ProducedBy::new(self.base.base.robot.label())
                .with("ratio", &self.ratio)
                .with("short_um", &self.short_um),
        };
        spec.validate().map_err(flagged)?;
        Ok(spec)
    }
}

pub fn steer(args: SteerArgs) -> anyhow::Result<()> {
    let spec = args.spec()?;
    let pool = args.base.base.threads.pool()?;
    let files = args
        .shard
        .files(args.base.base.robot.inputs(flag_name), &args.out)?;
    files
        .check_in_folder("out", &args.out, &spec.output_files())
        .map_err(flagged)?;
    run_study(&pool, &JobSpec::Steer(spec), &args.shard, &args.out)
}
