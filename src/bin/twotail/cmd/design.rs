//! `twotail design`: inverse design within the drive's band
//! ([`twotail::study::design`]): the ratio for a target reversal here, the
//! steering search and the flags both share in `steer.rs`.

use super::steer::DesignModel;
use crate::args::{FolderPictures, flag_name, flagged};
use clap::{Args, Subcommand};
use std::path::PathBuf;
use twotail::data::geometry::Geometry;
use twotail::study::design::ReversalTarget;

#[derive(Args)]
pub struct DesignArgs {
    #[command(subcommand)]
    mode: DesignMode,
}

#[derive(Subcommand)]
enum DesignMode {
    /// The length ratio that puts the reversal at a target frequency, with its sensitivities.
    Reversal(ReversalDesignArgs),
    /// Two robots steered independently by frequency alone: ratios and short tails that
    /// maximise the windows where they swim opposite ways.
    Steer(super::steer::SteerArgs),
}

#[derive(Args)]
struct ReversalDesignArgs {
    #[command(flatten)]
    base: DesignModel,
    /// The target reversal frequency (Hz), in [1e-6, 1e6].
    #[arg(long, value_name = "F")]
    target_hz: f64,
    /// What stays fixed as the ratio changes: fixed-short (the robot file's short tail),
    /// fixed-long or fixed-total.
    #[arg(long, value_name = "G", default_value = "fixed-short")]
    geometry: String,
    /// Largest ratio searched, in (1.02, 100].
    #[arg(long, value_name = "R", default_value_t = twotail::study::design::DEFAULT_MAX_RATIO)]
    max_ratio: f64,
    /// Output folder (created if missing): design_reversal.csv, .json and a picture.
    #[arg(long, value_name = "DIR", default_value = "design")]
    out: PathBuf,
    #[command(flatten)]
    pictures: FolderPictures,
}

pub fn design(args: DesignArgs) -> anyhow::Result<()> {
    match args.mode {
        DesignMode::Reversal(a) => reversal(a),
        DesignMode::Steer(a) => super::steer::steer(a),
    }
}

fn reversal(args: ReversalDesignArgs) -> anyhow::Result<()> {
    let base = &args.base.base;
    let target = ReversalTarget {
        picture_format: args.pictures.format,
        picture_size: args.pictures.size,
        ..ReversalTarget::new(
            base.robot
                .robot_except(&[("tails.ratio", "--target-hz (the ratio found)")])?,
            Geometry::parse("--geometry", &args.geometry)?,
            base.model.model()?,
            (args.target_hz, args.max_ratio),
            base.robot.label(),
        )
    };
    target.validate().map_err(flagged)?;
    let pool = args.base.base.threads.pool()?;
    let files = args.base.base.robot.inputs(flag_name);
    files
        .check_in_folder("out", &args.out, &target.output_files())
        .map_err(flagged)?;
    let designs = pool.install(|| target.designs())?;
    crate::out(target.table(&designs))?;
    for note in target.notes() {
        eprintln!("twotail: note: {note}");
    }
    pool.install(|| target.outputs(&designs, &args.out))?
        .commit()?;
    crate::out(target.report(&args.out))?;
    Ok(())
}
