//! `twotail field` and `coils`, and the coil and signal flags `field-map`
//! and `simulate` share: the four-coil electromagnet
//! ([`twotail::study::field`], [`twotail::magnet::instant`]).

use crate::args::{Files, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::magnet::Layout;
use twotail::magnet::instant::{CoilSource, DriveSettings};
use twotail::study::field::FieldRequest;

#[derive(Args)]
pub struct CoilsArgs {
    /// The layout of the four coils.
    #[arg(long, value_enum, default_value_t = Layout::IronCore)]
    layout: Layout,
    #[command(flatten)]
    signal: DriveSettings,
}

/// `twotail coils`: a layout at the signal's currents, as JSON.
pub fn coils(args: CoilsArgs) -> anyhow::Result<()> {
    let source = CoilSource {
        layout: Some(args.layout),
        drive: Some(args.signal.drive()),
        ..CoilSource::default()
    };
    let file = source.file().map_err(flagged)?;
    warn(file.warnings());
    crate::out(format!("{}\n", file.to_json()))?;
    Ok(())
}

/// Warns on stderr for every pair of coils whose windings intersect.
pub fn warn(warnings: Vec<String>) {
    for w in warnings {
        eprintln!("twotail: warning: {w}");
    }
}

#[derive(Args)]
pub struct FieldArgs {
    #[command(flatten)]
    source: CoilSource,
    /// Points: CSV with columns x_mm,y_mm,z_mm.
    #[arg(long, value_name = "FILE")]
    points: PathBuf,
    /// Output CSV: the points, bx_mt,by_mt,bz_mt and the gradient dbi_dxj_t_m.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Relative accuracy the winding pack's quadrature is chosen for, in [1e-14, 1e-3]
    /// (with --winding pack only) [default: 1e-10].
    #[arg(long, value_name = "TOL")]
    tolerance: Option<f64>,
    #[command(flatten)]
    signal: DriveSettings,
}

pub fn field(args: FieldArgs) -> anyhow::Result<()> {
    let files = Files::new()
        .named_by(crate::args::flag_name)
        .input("points", Some(&args.points))
        .input("coils", args.source.coils.as_deref())
        .output("out", Some(&args.out));
    files.check().map_err(flagged)?;
    let request = FieldRequest {
        source: args.source.driven_by(&args.signal),
        points: twotail::magnet::points::read_points(&args.points)?,
        tolerance: args.tolerance,
    };
    let done = request.compute().map_err(flagged)?;
    warn(done.coils.warnings());
    done.outputs(&args.out)?.commit()?;
    crate::out(done.report(&args.out))?;
    Ok(())
}
