//! `twotail field`, `field-map` and `coils`: the four-coil electromagnet.

use crate::args::{bad, check_output, check_picture, flagged, same_file};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use twotail::magnet::file::CoilsFile;
use twotail::magnet::map::Plane;
use twotail::magnet::{DriveSignal, DriverGeometry, FourCoilDriver};

/// `twotail coils`: the default driver at the signal's currents, as JSON.
pub fn coils(args: SignalArgs) -> anyhow::Result<()> {
    let (signal, i_max, t) = signal(&args)?;
    let currents = FourCoilDriver::currents(&signal, i_max, t);
    println!(
        "{}",
        CoilsFile::default_driver(&DriverGeometry::default(), currents).to_json()
    );
    Ok(())
}

#[derive(Args)]
pub struct FieldMapArgs {
    /// Coils file (JSON); default: the paper's four-coil driver at the signal's currents.
    #[arg(long, value_name = "FILE")]
    coils: Option<PathBuf>,
    /// The plane through the centre.
    #[arg(long, value_enum, default_value_t = PlaneArg::Xy)]
    plane: PlaneArg,
    /// Half-width of the mapped square (mm), in (0, 1e4].
    #[arg(
        long,
        value_name = "MM",
        default_value_t = 100.0,
        allow_hyphen_values = true
    )]
    extent_mm: f64,
    /// Grid points along each side, in [2, 2000].
    #[arg(long, value_name = "N", default_value_t = 101)]
    resolution: usize,
    /// The map picture, SVG or PNG by extension.
    #[arg(long, value_name = "FILE", default_value = "field-map.svg")]
    out: PathBuf,
    /// The field at the centre over one period of the default driver's signal, SVG or PNG.
    #[arg(long, value_name = "FILE")]
    period_plot: Option<PathBuf>,
    #[command(flatten)]
    signal: SignalArgs,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum PlaneArg {
    /// z = 0 (the plane of the four coils).
    Xy,
    /// y = 0.
    Xz,
    /// x = 0.
    Yz,
}

/// The drive signal of the default four-coil driver (paper Eqs. 11-12):
/// currents I_A = I_C = I_max sin(phi), I_B = I_D = I_max cos(phi),
/// phi = Omega_z + swing cos(2 pi f t).
#[derive(Args, Clone)]
pub struct SignalArgs {
    /// Heading Omega_z (rad), the mean field direction from +y [default: 0].
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    omega_z_rad: Option<f64>,
    /// Drive frequency f (Hz) [default: 1].
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    freq: Option<f64>,
    /// Time t (s) [default: 0].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    time_s: Option<f64>,
    /// Peak current I_max (A) [default: 1].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    imax_a: Option<f64>,
    /// Swing of the field direction (rad) [default: pi/4].
    #[arg(long, value_name = "RAD", allow_hyphen_values = true)]
    swing_rad: Option<f64>,
}

#[derive(Args)]
pub struct FieldArgs {
    /// Coils file (JSON, see `twotail coils`); default: the paper's four-coil driver at the signal's currents.
    #[arg(long, value_name = "FILE")]
    coils: Option<PathBuf>,
    /// Points: CSV with columns x_mm,y_mm,z_mm.
    #[arg(long, value_name = "FILE")]
    points: PathBuf,
    /// Output CSV: the points, bx_mt,by_mt,bz_mt and the gradient dbi_dxj_t_m.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Relative accuracy of the gradient (Biot-Savart quadrature), in (0, 1e-3].
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = 1e-10,
        allow_hyphen_values = true
    )]
    tolerance: f64,
    #[command(flatten)]
    signal: SignalArgs,
}

/// The drive signal, peak current and time from the flags, validated.
fn signal(a: &SignalArgs) -> anyhow::Result<(DriveSignal, f64, f64)> {
    let finite = |flag: &str, v: f64| -> anyhow::Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(twotail::Error::invalid(flag, v, "a finite value").into())
        }
    };
    let s = DriveSignal {
        frequency: finite("--freq", a.freq.unwrap_or(1.0))?,
        swing: finite(
            "--swing-rad",
            a.swing_rad.unwrap_or(std::f64::consts::FRAC_PI_4),
        )?,
        heading: finite("--omega-z-rad", a.omega_z_rad.unwrap_or(0.0))?,
    };
    if s.frequency < 0.0 {
        return Err(twotail::Error::invalid("--freq", s.frequency, "a finite value >= 0").into());
    }
    let i_max = finite("--imax-a", a.imax_a.unwrap_or(1.0))?;
    let t = finite("--time-s", a.time_s.unwrap_or(0.0))?;
    Ok((s, i_max, t))
}

/// The coils of `--coils`, or of the default driver at the signal's currents.
fn coils_from(path: &Option<PathBuf>, s: &SignalArgs) -> anyhow::Result<CoilsFile> {
    match path {
        Some(path) => {
            if s.omega_z_rad.is_some()
                || s.freq.is_some()
                || s.time_s.is_some()
                || s.imax_a.is_some()
                || s.swing_rad.is_some()
            {
                return Err(bad("--coils", "the currents come from the coils file: --omega-z-rad, --freq, --time-s, --imax-a and --swing-rad apply to the default driver only".into()));
            }
            Ok(CoilsFile::from_file(path)?)
        }
        None => {
            let (signal, i_max, t) = signal(s)?;
            Ok(CoilsFile::default_driver(
                &DriverGeometry::default(),
                FourCoilDriver::currents(&signal, i_max, t),
            ))
        }
    }
}

pub fn field_map(args: FieldMapArgs) -> anyhow::Result<()> {
    check_picture("--out", &args.out)?;
    if let Some(p) = &args.period_plot {
        check_picture("--period-plot", p)?;
        if args.coils.is_some() {
            let why = "the period plot follows the default driver's signal: leave out --coils";
            return Err(bad("--period-plot", why.into()));
        }
        if same_file(p, &args.out) {
            let why = "the two pictures cannot be the same file";
            return Err(bad("--period-plot", why.into()));
        }
    }
    let coils = coils_from(&args.coils, &args.signal)?;
    let plane = match args.plane {
        PlaneArg::Xy => Plane::Xy,
        PlaneArg::Xz => Plane::Xz,
        PlaneArg::Yz => Plane::Yz,
    };
    let half_width = args.extent_mm / 1e3;
    let map = twotail::magnet::map::field_map(
        &coils.coils(),
        coils.core_gain,
        plane,
        half_width,
        args.resolution,
    )
    .map_err(flagged)?;
    let (u, v) = plane.names();
    let title = match &args.coils {
        Some(p) => format!("|B| over the {u}{v} plane, {}", p.display()),
        None => {
            let (s, i_max, t) = signal(&args.signal)?;
            format!(
                "|B| over the {u}{v} plane, four-coil driver, I_max = {i_max} A, t = {t} s (phi = {:.3} rad)",
                s.angle(t)
            )
        }
    };
    twotail::plot::field_map(&args.out, &map, &title)?;
    println!("wrote {}", args.out.display());
    if let Some(p) = &args.period_plot {
        let (s, i_max, _) = signal(&args.signal)?;
        let driver = FourCoilDriver::new(DriverGeometry::default())?;
        let (times, fields, commanded) = driver.centre_over_period(&s, i_max, 64)?;
        twotail::plot::field_period(p, &times, &fields, &commanded)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

pub fn field(args: FieldArgs) -> anyhow::Result<()> {
    check_output("--out", &args.out)?;
    let coils = coils_from(&args.coils, &args.signal)?;
    let system = coils.system()?;
    let points = twotail::io::read_points(&args.points)?;
    let samples = system.samples(&points, args.tolerance).map_err(flagged)?;
    twotail::io::write_field_csv(&args.out, &points, &samples)?;
    println!(
        "wrote {} ({} points, {} loops)",
        args.out.display(),
        points.len(),
        system.loop_count()
    );
    Ok(())
}
