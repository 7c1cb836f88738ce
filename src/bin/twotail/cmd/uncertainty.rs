//! `twotail uncertainty`: Monte Carlo propagation of measurement spreads,
//! as a library job ([`twotail::run::monte_carlo`]).

use crate::args::{FolderPictures, ShardArgs, StudyBase, flag_name, flagged, run_study};
use clap::Args;
use std::path::PathBuf;
use twotail::data::geometry::Geometry;
use twotail::domain::FREQUENCY_HZ;
use twotail::run::JobSpec;
use twotail::run::monte_carlo::{MonteCarloSpec, PAPER_DEFAULT_NOTE};
use twotail::run::monte_carlo_request::McRequest;
use twotail::study::sweep::Grid;

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The reference robot: the values of the parameters not varied by --vary, and the tail \
     length that --geometry keeps as a drawn ratio changes",
))))]
#[command(mut_arg("chunk_size", |a| a.help(crate::args::chunk_help(
    "samples (of one group's run)", "monte-carlo",
))))]
pub struct UncertaintyArgs {
    #[command(flatten)]
    base: StudyBase,
    /// An uncertain parameter NAME=MEAN:SD, or NAME=MEAN:SD:uniform (uniform on mean +- sqrt(3) sd);
    /// normal by default, truncated to the valid range. Repeatable. NAME as in the robot file
    /// (ratio, radius_um, youngs_modulus_pa, short_length_um, viscosity_pa_s, ...).
    #[arg(long, value_name = "SPEC")]
    vary: Vec<String>,
    /// Run once per group of a reversal CSV (ratio, ratio_sd, and optionally reversal_hz,
    /// sd_hz to compare with), drawing each group's ratio from N(ratio, ratio_sd) on top of
    /// --vary. `paper` = the Figure 6 groups. Default without --vary: the Figure 6 groups
    /// with the modulus 0.58 +- 0.054 GPa (the paper's own spreads).
    #[arg(long, value_name = "FILE|paper")]
    groups: Option<String>,
    /// How the tail lengths follow a drawn ratio: fixed-short, fixed-long or fixed-total.
    #[arg(long, value_name = "G", default_value = "fixed-short")]
    geometry: String,
    /// Samples per run, in [1, 1000000].
    #[arg(long, value_name = "N", default_value_t = McRequest::default().samples)]
    samples: usize,
    /// Seed of the random streams: the same seed gives the same bytes on any number of threads.
    #[arg(long, value_name = "S", default_value_t = McRequest::default().seed)]
    seed: u64,
    /// Frequencies (Hz) at which to report the speed, comma-separated.
    #[arg(long, value_name = "LIST")]
    speed_at: Option<String>,
    /// Histogram bins, in [1, 1000].
    #[arg(long, value_name = "N", default_value_t = McRequest::default().bins)]
    bins: usize,
    /// Output folder (created if missing): samples.csv, summary.csv, summary.json and histograms.
    #[arg(long, value_name = "DIR", default_value = "uncertainty")]
    out: PathBuf,
    #[command(flatten)]
    pictures: FolderPictures,
    #[command(flatten)]
    shard: ShardArgs,
}

impl UncertaintyArgs {
    /// The Monte Carlo's specification from the flags, validated.
    fn spec(&self) -> anyhow::Result<MonteCarloSpec> {
        let frequencies = match &self.speed_at {
            Some(text) => Grid::parse_in("--speed-at", text, &FREQUENCY_HZ)?
                .values()
                .to_vec(),
            None => Vec::new(),
        };
        let request = McRequest {
            reference: self.base.robot.robot()?,
            config: self.base.robot.label(),
            model: self.base.model.model()?,
            geometry: Geometry::parse("--geometry", &self.geometry)?,
            vary: self.vary.clone(),
            groups: self.groups.clone(),
            group_table: None,
            samples: self.samples,
            seed: self.seed,
            frequencies,
            bins: self.bins,
            picture_format: self.pictures.format,
            picture_size: self.pictures.size,
        };
        let (spec, paper_default) = request.spec().map_err(flagged)?;
        if paper_default {
            eprintln!("twotail: {PAPER_DEFAULT_NOTE}");
        }
        Ok(spec)
    }
}

pub fn uncertainty(args: UncertaintyArgs) -> anyhow::Result<()> {
    let groups = args.groups.as_deref().filter(|g| *g != "paper");
    let files = args.base.robot.inputs(flag_name);
    let files = files.input("groups", groups.map(std::path::Path::new));
    files.check().map_err(flagged)?;
    let spec = args.spec()?;
    let pool = args.base.threads.pool()?;
    let files = args.shard.files(files, &args.out)?;
    let names = spec.output_files()?;
    files
        .check_in_folder("out", &args.out, &names)
        .map_err(flagged)?;
    run_study(&pool, &JobSpec::MonteCarlo(spec), &args.shard, &args.out)
}
