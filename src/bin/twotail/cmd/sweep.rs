//! `twotail sweep` and `twotail reversal`: a grid of the model, whole,
//! sharded or resumed through the library's run layer.

use crate::args::{Bar, GridArgs, PlotArgs, ShardArgs, StudyBase, flag_name, flagged, run_study};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use twotail::run::JobSpec;
use twotail::run::provenance::with_record;
use twotail::run::sweep::{SweepFiles, SweepRun, SweepSpec, reversals_in_memory, run_to_files};

/// The robot, the model and the grid, shared by `sweep` and `reversal`.
#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The robot, whose tail ratio --ratio replaces (its short tail kept)",
))))]
pub struct StudyArgs {
    #[command(flatten)]
    base: StudyBase,
    #[command(flatten)]
    grid: GridArgs,
}

impl StudyArgs {
    /// The specification, validated, and the worker pool.
    fn spec(&self) -> anyhow::Result<(SweepSpec, rayon::ThreadPool)> {
        let robot = self
            .base
            .robot
            .robot_except(&[("tails.ratio", "--ratio")])?;
        let (ratios, freqs) = self.grid.grids()?;
        let model = self.base.model.model()?;
        let spec = SweepSpec::new(robot, model, &ratios, &freqs).map_err(flagged)?;
        Ok((spec, self.base.threads.pool()?))
    }
}

#[derive(Args)]
#[command(mut_arg("chunk_size", |a| a.help(crate::args::chunk_help(
    "points (ratio x frequency)", "sweep",
))))]
pub struct SweepArgs {
    #[command(flatten)]
    study: StudyArgs,
    /// Output CSV.
    #[arg(long, value_name = "FILE", default_value = "figure2a.csv")]
    out: PathBuf,
    #[command(flatten)]
    plot: PlotArgs,
    #[command(flatten)]
    shard: ShardArgs,
}

#[derive(Args)]
#[command(mut_arg("chunk_size", |a| a.help(crate::args::chunk_help(
    "ratios (each scanned over every --freq)", "reversal",
))))]
pub struct ReversalArgs {
    #[command(flatten)]
    study: StudyArgs,
    #[command(flatten)]
    shard: ShardArgs,
    /// Output CSV `ratio,reversal_hz`; without it a table is printed.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    let picture = args.plot.picture(&args.out)?;
    let files = SweepFiles {
        out: &args.out,
        picture: picture.as_deref(),
        picture_size: args.plot.size,
    };
    let inputs = args.study.base.robot.inputs(flag_name);
    files
        .check(args.shard.files(inputs, &args.out)?)
        .map_err(flagged)?;
    let (spec, pool) = args.study.spec()?;
    let start = Instant::now();
    let bar = Bar::new("points");
    let options = args.shard.options(&args.out, &bar)?;
    // The picture draws the refined reversals: the run refines them, with
    // progress and resumably, after the points; without a picture the CSV
    // streams to its file.
    match pool
        .install(|| run_to_files(&spec, &options, &files))
        .map_err(flagged)?
    {
        SweepRun::Share(r) => crate::out(r.summary(&args.out))?,
        SweepRun::Written(written) => {
            let timing = (start.elapsed().as_secs_f64(), pool.current_num_threads());
            crate::out(written.report(&spec, Some(timing)))?;
        }
    }
    Ok(())
}

pub fn reversal(args: ReversalArgs) -> anyhow::Result<()> {
    let (spec, pool) = args.study.spec()?;
    let Some(out) = &args.out else {
        if let Some(flag) = args.shard.given() {
            let why = "a sharded or resumable reversal search needs --out FILE";
            return Err(crate::args::bad(flag, why.into()));
        }
        let bar = Bar::new("points");
        let o = pool
            .install(|| reversals_in_memory(&spec, &bar))
            .map_err(flagged)?;
        crate::out(spec.reversal_table(&o.rows))?;
        return Ok(());
    };
    let files = with_record(args.study.base.robot.inputs(flag_name), "out", out);
    args.shard.files(files, out)?.check().map_err(flagged)?;
    run_study(&pool, &JobSpec::Reversal(spec), &args.shard, out)
}
