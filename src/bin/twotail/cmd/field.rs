//! `twotail field` and `coils`, and the coil and signal flags `field-map`
//! and `simulate` share: the four-coil electromagnet
//! ([`twotail::study::field`], [`twotail::magnet::instant`]).

use crate::args::{Files, flagged};
use clap::Args;
use std::path::PathBuf;
use twotail::magnet::instant::{CoilSource, DriveSettings};
use twotail::magnet::{Layout, Winding};
use twotail::study::field::FieldRequest;

#[derive(Args)]
pub struct CoilsArgs {
    /// The layout of the four coils.
    #[arg(long, value_enum, default_value_t = Layout::IronCore)]
    layout: Layout,
    #[command(flatten)]
    signal: SignalArgs,
}

/// `twotail coils`: a layout at the signal's currents, as JSON.
pub fn coils(args: CoilsArgs) -> anyhow::Result<()> {
    let source = CoilSource {
        layout: Some(args.layout),
        drive: Some(args.signal.settings().drive()),
        ..CoilSource::default()
    };
    let file = source.file().map_err(flagged)?;
    warn(file.warnings());
    println!("{}", file.to_json());
    Ok(())
}

/// Where the coils come from: a coils file or a named layout, and the
/// winding model.
#[derive(Args, Clone)]
pub struct CoilArgs {
    /// Coils file (JSON, see `twotail coils`); default: the four coils of --layout.
    #[arg(long, value_name = "FILE", conflicts_with = "layout")]
    pub coils: Option<PathBuf>,
    /// The layout of the four coils, when there is no --coils file [default: iron-core].
    #[arg(long, value_enum)]
    pub layout: Option<Layout>,
    /// The winding model [default: the coils file's, else turns].
    #[arg(long, value_enum)]
    pub winding: Option<Winding>,
}

impl CoilArgs {
    /// The library's coil source of these flags, without a drive.
    pub fn coils(&self) -> CoilSource {
        CoilSource {
            coils: self.coils.clone(),
            layout: self.layout,
            winding: self.winding,
            drive: None,
        }
    }

    /// The coil source of these flags driven by the signal's flags.
    pub fn driven(&self, signal: &SignalArgs) -> CoilSource {
        CoilSource {
            drive: signal.settings().given(),
            ..self.coils()
        }
    }
}

/// Warns on stderr for every pair of coils whose windings intersect.
pub fn warn(warnings: Vec<String>) {
    for w in warnings {
        eprintln!("twotail: warning: {w}");
    }
}

/// The drive signal of the default four-coil driver (paper Eqs. 11-12):
/// currents I_A = I_C = I_max sin(phi), I_B = I_D = I_max cos(phi),
/// phi = Omega_z + swing cos(2 pi f t). Each flag left out is the
/// library's default ([`DriveInstant::default`]).
#[derive(Args, Clone)]
pub struct SignalArgs {
    /// Heading Omega_z (rad), the mean field direction from +y [default: 0].
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    omega_z_rad: Option<f64>,
    /// Drive frequency f (Hz), in [0, 1e6] (0: a still field) [default: 1].
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    freq: Option<f64>,
    /// Time t (s) [default: 0].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    time_s: Option<f64>,
    /// Peak current I_max (A), in (0, 1e6] [default: 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    imax_a: Option<f64>,
    /// Swing of the field direction (rad), in [1e-6, pi/2] as a robot's drive.swing_rad
    /// [default: pi/4].
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    swing_rad: Option<f64>,
}

impl SignalArgs {
    /// The library's drive settings of the flags.
    fn settings(&self) -> DriveSettings {
        DriveSettings {
            omega_z_rad: self.omega_z_rad,
            frequency_hz: self.freq,
            time_s: self.time_s,
            imax_a: self.imax_a,
            swing_rad: self.swing_rad,
        }
    }
}

#[derive(Args)]
pub struct FieldArgs {
    #[command(flatten)]
    source: CoilArgs,
    /// Points: CSV with columns x_mm,y_mm,z_mm.
    #[arg(long, value_name = "FILE")]
    points: PathBuf,
    /// Output CSV: the points, bx_mt,by_mt,bz_mt and the gradient dbi_dxj_t_m.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Relative accuracy the winding pack's quadrature is chosen for, in [1e-14, 1e-3]
    /// (with --winding pack only) [default: 1e-10].
    #[arg(long, value_name = "TOL", allow_hyphen_values = true)]
    tolerance: Option<f64>,
    #[command(flatten)]
    signal: SignalArgs,
}

pub fn field(args: FieldArgs) -> anyhow::Result<()> {
    twotail::fs::check_output("--out", &args.out)?;
    let files = Files::new()
        .input("--points", Some(&args.points))
        .input("--coils", args.source.coils.as_deref())
        .output("--out", Some(&args.out));
    files.check()?;
    let request = FieldRequest {
        source: args.source.driven(&args.signal),
        points: twotail::magnet::points::read_points(&args.points)?,
        tolerance: args.tolerance,
    };
    let done = request.compute().map_err(flagged)?;
    warn(done.coils.warnings());
    done.outputs(&args.out)?.commit()?;
    print!("{}", done.report(&args.out));
    Ok(())
}
