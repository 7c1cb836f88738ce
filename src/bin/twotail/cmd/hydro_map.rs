//! `twotail hydro-map`: the velocity map under both hydrodynamics, their
//! reversal frequencies and difference ([`twotail::study::hydro_map`]).

use crate::args::{Bar, Files, ThreadArgs, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::study::hydro_map::HydroMapRequest;

#[derive(Args)]
pub struct HydroMapArgs {
    #[command(flatten)]
    request: HydroMapRequest,
    #[command(flatten)]
    threads: ThreadArgs,
    /// Output folder (created if missing): reversals.csv and the difference picture.
    #[arg(long, value_name = "DIR", default_value = "hydro-map")]
    out: PathBuf,
}

pub fn hydro_map(args: HydroMapArgs) -> anyhow::Result<()> {
    let pool = args.threads.pool()?;
    let files = (args.request.robot).inputs(crate::args::flag_name);
    files.check().map_err(flagged)?;
    Files::new()
        .check_in_folder("out", &args.out, &args.request.output_files())
        .map_err(flagged)?;
    let map = pool
        .install(|| args.request.compute(&Bar::new("points")))
        .map_err(flagged)?;
    map.outputs(&args.out)?.commit()?;
    crate::out(map.summary())?;
    crate::out(format!("wrote {}\n", args.out.display()))?;
    Ok(())
}
