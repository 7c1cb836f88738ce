//! `twotail field-map`: pictures of the coil field over a plane and over
//! one period ([`twotail::study::field::FieldMapRequest`]).

use super::field::warn;
use crate::args::{Files, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::magnet::instant::{CoilSource, DriveSettings};
use twotail::magnet::map::Plane;
use twotail::study::field::{FieldMapFiles, FieldMapRequest};

#[derive(Args)]
pub struct FieldMapArgs {
    #[command(flatten)]
    source: CoilSource,
    /// The plane through the centre.
    #[arg(long, value_enum, default_value_t = FieldMapRequest::default().plane)]
    plane: Plane,
    /// Half-width of the mapped square (mm), in (0, 1e4].
    #[arg(long, value_name = "MM", default_value_t = FieldMapRequest::default().extent_mm)]
    extent_mm: f64,
    /// Grid points along each side, in [2, 2000].
    #[arg(long, value_name = "N", default_value_t = FieldMapRequest::default().resolution)]
    resolution: usize,
    /// The map picture, SVG or PNG by extension.
    #[arg(long, value_name = "FILE", default_value = "field-map.svg")]
    out: PathBuf,
    /// The field at the centre over one period of the default driver's signal, SVG or PNG.
    #[arg(long, value_name = "FILE")]
    period_plot: Option<PathBuf>,
    #[command(flatten)]
    size: twotail::plot::PictureSize,
    #[command(flatten)]
    signal: DriveSettings,
}

pub fn field_map(args: FieldMapArgs) -> anyhow::Result<()> {
    let files = FieldMapFiles {
        map: args.out.clone(),
        period: args.period_plot.clone(),
        size: args.size,
    };
    let inputs = Files::new()
        .named_by(crate::args::flag_name)
        .input("coils", args.source.coils.as_deref());
    files.check(inputs).map_err(flagged)?;
    let request = FieldMapRequest {
        source: args.source.driven_by(&args.signal),
        plane: args.plane,
        extent_mm: args.extent_mm,
        resolution: args.resolution,
    };
    let (outputs, report, warnings) = request.outputs(&files).map_err(flagged)?;
    warn(warnings);
    outputs.commit()?;
    crate::out(report)?;
    Ok(())
}
