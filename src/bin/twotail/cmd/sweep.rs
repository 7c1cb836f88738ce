//! `twotail sweep` and `twotail reversal`: a grid of the model, whole,
//! sharded or resumed through the library's run layer.

use crate::args::{
    Bar, Files, GridArgs, ModelArgs, PlotArgs, RobotArgs, ShardArgs, ThreadArgs, flagged,
    run_study, warn_if_long, with_provenance,
};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;
use twotail::run::JobSpec;
use twotail::run::sweep::{SweepFiles, SweepRun, SweepSpec, reversals_in_memory, run_to_files};

/// The robot, the model and the grid, shared by `sweep` and `reversal`.
#[derive(Args)]
#[command(mut_arg("config", |a| a.help(crate::args::config_help(
    "The robot, whose tail ratio --ratio replaces (its short tail kept)",
))))]
pub struct StudyArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    threads: ThreadArgs,
}

impl StudyArgs {
    /// The specification, validated, and the worker pool.
    fn spec(&self) -> anyhow::Result<(SweepSpec, rayon::ThreadPool)> {
        let robot = self.robot.robot()?;
        let (ratios, freqs) = self.grid.grids()?;
        let model = self.model.model()?;
        let spec = SweepSpec::new(robot, model, &ratios, &freqs).map_err(flagged)?;
        Ok((spec, self.threads.pool()?))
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
    twotail::fs::check_output("--out", &args.out)?;
    let picture = args.plot.picture(&args.out)?;
    let picture_size = args.plot.size.size()?;
    let files = Files::new().input("--config", args.study.robot.file());
    let files = with_provenance(files, "--out", &args.out).output("--plot", picture.as_deref());
    args.shard.files(files, &args.out)?.check()?;
    let (spec, pool) = args.study.spec()?;
    warn_if_long(&spec.model, spec.points(), pool.current_num_threads());
    let start = Instant::now();
    let bar = Bar::new("points");
    let options = args.shard.options(&args.out, &bar)?;
    // The picture draws the refined reversals: the run refines them, with
    // progress and resumably, after the points; without a picture the CSV
    // streams to its file.
    let files = SweepFiles {
        out: &args.out,
        picture: picture.as_deref(),
        picture_size,
    };
    match pool
        .install(|| run_to_files(&spec, &options, &files))
        .map_err(flagged)?
    {
        SweepRun::Share(r) => print!("{}", r.summary(&args.out)),
        SweepRun::Written(written) => {
            let timing = (start.elapsed().as_secs_f64(), pool.current_num_threads());
            print!("{}", written.report(&spec, Some(timing)));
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
        warn_if_long(&spec.model, spec.points(), pool.current_num_threads());
        let bar = Bar::new("points");
        let o = pool
            .install(|| reversals_in_memory(&spec, &bar))
            .map_err(flagged)?;
        print!("{}", spec.reversal_table(&o.rows));
        return Ok(());
    };
    twotail::fs::check_output("--out", out)?;
    let files = with_provenance(
        Files::new().input("--config", args.study.robot.file()),
        "--out",
        out,
    );
    args.shard.files(files, out)?.check()?;
    warn_if_long(&spec.model, spec.points(), pool.current_num_threads());
    run_study(&pool, &JobSpec::Reversal(spec), &args.shard, out)
}
