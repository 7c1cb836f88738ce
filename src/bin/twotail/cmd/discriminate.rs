//! `twotail discriminate`: which model explains the measurements, data set
//! by data set ([`twotail::study::discriminate`]).

use crate::args::{Bar, Files, ThreadArgs, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::study::discriminate::{DiscriminateRequest, discrimination_outputs};

#[derive(Args)]
pub struct DiscriminateArgs {
    #[command(flatten)]
    request: DiscriminateRequest,
    #[command(flatten)]
    threads: ThreadArgs,
    /// Output folder (created if missing): the table (CSV, JSON, Markdown) and pictures.
    #[arg(long, value_name = "DIR", default_value = "discriminate")]
    out: PathBuf,
}

pub fn discriminate(args: DiscriminateArgs) -> anyhow::Result<()> {
    let pool = args.threads.pool()?;
    let files = args
        .request
        .inputs(Files::new().named_by(crate::args::flag_name));
    files.check().map_err(flagged)?;
    let spec = args.request.spec().map_err(flagged)?;
    files
        .check_in_folder("out", &args.out, &spec.output_files())
        .map_err(flagged)?;
    eprintln!("twotail: {}", spec.note());
    let started = std::time::Instant::now();
    let d = pool.install(|| spec.compute(&Bar::new("variants")))?;
    let outputs = pool.install(|| discrimination_outputs(&spec, &d, &args.out))?;
    outputs.commit()?;
    crate::out(spec.report(&d, &outputs, started.elapsed().as_secs_f64()))?;
    Ok(())
}
