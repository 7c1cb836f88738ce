//! `twotail resistance`: the 6x6 resistance of the head or of the robot
//! ([`twotail::study::resistance`]).

use crate::args::flagged;
use clap::Args;
use std::path::PathBuf;
use twotail::study::resistance::ResistanceRequest;

#[derive(Args)]
pub struct ResistanceArgs {
    #[command(flatten)]
    request: ResistanceRequest,
    /// Write the JSON here instead of printing it.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

pub fn resistance(args: ResistanceArgs) -> anyhow::Result<()> {
    let files = (args.request.robot)
        .inputs(crate::args::flag_name)
        .output("out", args.out.as_deref());
    files.check().map_err(flagged)?;
    let result = args.request.compute().map_err(flagged)?;
    match &args.out {
        Some(out) => {
            result.outputs(out).commit()?;
            crate::out(format!("wrote {}\n", out.display()))?;
        }
        None => crate::out(result.json())?,
    }
    Ok(())
}
