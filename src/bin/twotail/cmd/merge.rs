//! `twotail merge`: the parts folders of a sharded run joined into its
//! output, through the library's [`twotail::run::merge`].

use crate::args::{Bar, Files, PlotArgs, flagged, with_provenance};
use clap::Args;
use std::path::{Path, PathBuf};
use twotail::run::{JobSpec, MergeFiles, MergeOptions, merge_into};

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
}

pub fn merge(args: MergeArgs) -> anyhow::Result<()> {
    let size = args.plot.size.size()?;
    let first = args.parts.first().expect("clap requires --parts");
    let job = twotail::run::job_in_parts(first).map_err(flagged)?;
    let mut files = Files::new();
    for dir in &args.parts {
        files = files.input_folder("--parts", dir);
    }
    let out = &args.out;
    let picture = match &job {
        JobSpec::Sweep(_) => {
            twotail::fs::check_output("--out", out)?;
            args.plot.picture(out)?
        }
        _ => None,
    };
    let files = match &job {
        JobSpec::Sweep(_) => {
            with_provenance(files, "--out", out).output("--plot", picture.as_deref())
        }
        JobSpec::Reversal(_) => {
            twotail::fs::check_output("--out", out)?;
            with_provenance(files, "--out", out)
        }
        JobSpec::MonteCarlo(m) => folder(files, out, &m.output_files()?)?,
        JobSpec::Steer(s) => folder(files, out, &s.output_files())?,
    };
    files.check()?;
    // A sweep's picture draws its reversals: the merge refines them, with
    // progress and resumably, in the first parts folder.
    let bar = Bar::new(twotail::run::refine::STAGE);
    let options = MergeOptions {
        refine_reversals: picture.is_some(),
        progress: &bar,
        command: Some(crate::args::command_line()),
    };
    let target = MergeFiles {
        out: out.clone(),
        picture,
        picture_size: size,
    };
    print!(
        "{}",
        merge_into(&args.parts, &options, &target).map_err(flagged)?
    );
    Ok(())
}

/// `files` with the output folder `out` of `names`, checked.
fn folder(files: Files, out: &Path, names: &[String]) -> anyhow::Result<Files> {
    twotail::fs::check_output_dir("--out", out, names)?;
    Ok(files.outputs_in("--out", out, names))
}
