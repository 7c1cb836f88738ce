//! `twotail params`: a robot file to start from, and the shipped robots
//! ([`twotail::data::robots`]).

use crate::args::RobotArgs;
use clap::Args;
use std::path::PathBuf;
use twotail::data::robots;

#[derive(Args)]
#[command(mut_arg("config", |a| a.help(
    "The robot to print, as the FILE|NAME argument: a robot file or a shipped robot's name",
)))]
pub struct ParamsArgs {
    /// The robot to print: a shipped robot's name (see --list) as shipped, or a robot file as
    /// read (validated, every field filled in), with --set's changes; default: the paper's
    /// Figure 2a robot.
    #[arg(value_name = "FILE|NAME", conflicts_with = "config")]
    robot: Option<PathBuf>,
    #[command(flatten)]
    config: RobotArgs,
    /// List the shipped robots, which every command takes by name as --config NAME (an
    /// existing file of that name wins), with the first sentence of their provenance.
    #[arg(long, conflicts_with_all = ["robot", "config", "set"])]
    list: bool,
}

pub fn params(args: ParamsArgs) -> anyhow::Result<()> {
    if args.list {
        crate::out(robots::listing())?;
        return Ok(());
    }
    let (flag, config) = match args.robot {
        Some(p) => ("<FILE|NAME>", Some(p)),
        None => ("--config", args.config.config.clone()),
    };
    let text = RobotArgs {
        config,
        ..args.config
    }
    .text(flag)?;
    crate::out(format!("{text}\n"))?;
    Ok(())
}
