//! `twotail merge`: the parts folders of a sharded run joined into its
//! output, through the library's [`twotail::run::merge`].

use crate::args::{Bar, Files, PlotArgs, ThreadArgs, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::run::{MergeFiles, MergeOptions, merge_into};

#[derive(Args)]
pub struct MergeArgs {
    /// The parts folders of the shards (one shared folder, or one per shard).
    #[arg(long, value_name = "DIR", required = true, num_args = 1..)]
    parts: Vec<PathBuf>,
    /// The output: the sweep or reversal CSV, or the uncertainty or design folder, byte for
    /// byte that of one unsharded run.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Picture of a merged sweep (its --plot and --no-plot).
    #[command(flatten)]
    plot: PlotArgs,
    /// Threads of a sweep's reversal refinement (the merge itself reads and joins).
    #[command(flatten)]
    threads: ThreadArgs,
}

pub fn merge(args: MergeArgs) -> anyhow::Result<()> {
    let pool = args.threads.pool()?;
    let plot = (args.plot.plot.as_deref(), args.plot.no_plot);
    let inputs = Files::new().named_by(crate::args::flag_name);
    let target = MergeFiles::checked(&args.parts, args.out, plot, args.plot.size, inputs)
        .map_err(flagged)?;
    // A sweep's picture draws its reversals: the merge refines them, with
    // progress and resumably, in the first parts folder.
    let bar = Bar::new(twotail::run::refine::STAGE);
    let options = MergeOptions {
        refine_reversals: target.picture.is_some(),
        progress: &bar,
        command: Some(crate::args::command_line()),
    };
    let lines = pool
        .install(|| merge_into(&args.parts, &options, &target))
        .map_err(flagged)?;
    crate::out(lines)?;
    Ok(())
}
