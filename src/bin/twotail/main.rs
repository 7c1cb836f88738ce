//! `twotail`: the command-line face of the library.
//!
//! Parse the flags, build a [`Robot`], call the library, write the files.
//! Bad input exits with code 2 and a message naming the flag or field, its
//! value and the valid range; no output file is written then (every file is
//! written to a temporary file and renamed when complete).

mod calibrate;
mod compare;
mod design;
mod pictures;
mod runs;
mod uncertainty;

use anyhow::Context;
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use twotail::magnet::file::CoilsFile;
use twotail::magnet::map::Plane;
use twotail::magnet::{DriveSignal, DriverGeometry, FieldSample, FourCoilDriver};
use twotail::sweep::{self, Grid, ReversalRow, SweepParams};
use twotail::swim::SteadyParams;
use twotail::{BeamModel, Robot};

#[derive(Parser)]
#[command(
    name = "twotail",
    version,
    about = "Soft two-tailed magnetic microrobots at low Reynolds number"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the default robot (the paper's Figure 2a robot) as JSON.
    Params,
    /// Map the mean velocity over length ratio x frequency (the paper's Figure 2a): CSV and a picture.
    Sweep(SweepArgs),
    /// Find the reversal frequencies (roots of the mean velocity in frequency) at each ratio.
    Reversal(ReversalArgs),
    /// The coil field (mT) and its gradient (T/m) at the points of a CSV file.
    Field(FieldArgs),
    /// Print the default four-coil driver as a coils file (JSON) to edit.
    Coils(SignalArgs),
    /// Pictures of the coil field: |B| and its direction over a plane, and the field at the centre over one period.
    FieldMap(FieldMapArgs),
    /// Swim one robot in the time domain (geometrically nonlinear) to its periodic state.
    Simulate(SimulateArgs),
    /// The tail modulus from nanoindentation load-displacement curves (Oliver-Pharr, paper Eqs. 4-5).
    Indent(IndentArgs),
    /// Calibrate robot parameters to measured reversal frequencies and speeds (Levenberg-Marquardt),
    /// with standard errors, residuals and a leave-one-out check; compare geometry hypotheses.
    Fit(calibrate::FitArgs),
    /// Monte Carlo propagation of measurement spreads (mean +- sd, normal or uniform) to the
    /// reversal frequency and the speeds: mean, sd, 5/50/95 % quantiles, histograms.
    Uncertainty(uncertainty::UncertaintyArgs),
    /// Inverse design in the drive's band: the ratio for a target reversal frequency, or two
    /// robots to steer independently by frequency.
    Design(design::DesignArgs),
    /// The paper's measurements, the paper's model and this project's models side by side:
    /// reversal frequencies and speeds, residuals, pictures.
    Compare(compare::CompareArgs),
    /// Join the parts folders of a sharded `sweep` or `reversal` into its output, byte for byte
    /// that of one unsharded run; refuses incomplete or mismatched sets.
    Merge(runs::MergeArgs),
}

#[derive(Args)]
struct IndentArgs {
    /// A curve: CSV with columns depth_nm,load_un (others, such as time_s, ignored). Repeat for several.
    #[arg(long, value_name = "FILE", required = true, num_args = 1..)]
    curve: Vec<PathBuf>,
    /// Tip shape for the contact area.
    #[arg(long, value_enum, default_value_t = TipArg::Sphere)]
    tip: TipArg,
    /// Tip radius (um) of a sphere or paraboloid, in (0, 1e4].
    #[arg(
        long,
        value_name = "R",
        default_value_t = 25.0,
        allow_hyphen_values = true
    )]
    tip_radius_um: f64,
    /// Tip Young's modulus (Pa), > 0.
    #[arg(
        long,
        value_name = "PA",
        default_value_t = 1141e9,
        allow_hyphen_values = true
    )]
    tip_modulus_pa: f64,
    /// Tip Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.07,
        allow_hyphen_values = true
    )]
    tip_poisson: f64,
    /// Sample Poisson ratio, in (-1, 0.5].
    #[arg(
        long,
        value_name = "NU",
        default_value_t = 0.2,
        allow_hyphen_values = true
    )]
    sample_poisson: f64,
    /// Contact-depth geometry factor epsilon, in (0, 1].
    #[arg(
        long,
        value_name = "EPS",
        default_value_t = 0.75,
        allow_hyphen_values = true
    )]
    epsilon: f64,
    /// Fraction of the unloading fitted, from the top, in (0, 1].
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.8,
        allow_hyphen_values = true
    )]
    fit_fraction: f64,
    /// Output CSV, one row per curve.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write a robot file (the default robot, or --config) with the mean modulus as tails.youngs_modulus_pa.
    #[arg(long, value_name = "FILE")]
    robot_out: Option<PathBuf>,
    /// The robot to update for --robot-out.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Draw each curve with its fitted unloading law into this directory, as <curve name>.svg.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum TipArg {
    /// A sphere: A = pi (2 R h_c - h_c^2).
    Sphere,
    /// Its small-depth approximation: A = 2 pi R h_c.
    Paraboloid,
    /// A Berkovich pyramid: A = 24.5 h_c^2.
    Berkovich,
}

#[derive(Args)]
struct SimulateArgs {
    /// Robot file (JSON); default: the paper's Figure 2a robot.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Length ratio l_long / l_short in [1, 100] (overrides the file's).
    #[arg(long, value_name = "R", allow_hyphen_values = true)]
    ratio: Option<f64>,
    /// Drive frequency (Hz), in (0, 1e4].
    #[arg(
        long,
        value_name = "F",
        allow_hyphen_values = true,
        required_unless_present = "schedule"
    )]
    freq: Option<f64>,
    /// The field: the ideal uniform one, or the paper's four coils (second-order expansion about the
    /// workspace centre, valid within 2 mm), driven so that the centre field is the robot's field_mt.
    #[arg(long, value_enum, default_value_t = DriveArg::Ideal)]
    drive: DriveArg,
    /// A drive schedule instead: CSV with columns duration_s,frequency_hz,omega_z_rad, run segment after segment.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["freq", "periods", "shapes"])]
    schedule: Option<PathBuf>,
    /// Run exactly N periods instead of running until the mean velocity has converged.
    #[arg(long, value_name = "N")]
    periods: Option<usize>,
    /// Segments per tail, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = 32)]
    segments: usize,
    /// Relative tolerance of the time integration, in [1e-12, 1e-2].
    #[arg(
        long,
        value_name = "TOL",
        default_value_t = 1e-6,
        allow_hyphen_values = true
    )]
    rel_tol: f64,
    /// Trajectory CSV: time_s,x_um,y_um,head_angle_rad at every step.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Tail shapes over the last period, 16 instants: time_s,tail,node,x_um,y_um.
    #[arg(long, value_name = "FILE")]
    shapes: Option<PathBuf>,
    /// Summary JSON: mean_velocity_um_s, head_angle_amplitude_rad, periods, steps, ...
    #[arg(long, value_name = "FILE")]
    summary: Option<PathBuf>,
    /// Picture: a strobe of the shapes over the last period and the trajectory, SVG or PNG.
    #[arg(long, value_name = "FILE", conflicts_with = "schedule")]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct FieldMapArgs {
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
enum PlaneArg {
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
struct SignalArgs {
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
struct FieldArgs {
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

/// The robot and the grid, shared by `sweep` and `reversal`.
#[derive(Args)]
struct GridArgs {
    /// Robot file (JSON, see `twotail params`); default: the paper's Figure 2a robot.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Length ratios l_long / l_short, each in [1, 100]: a list `1.25,1.5,2` or a range `START:STOP:COUNT`.
    /// Overrides the robot file's tails.ratio; the short tail keeps its length.
    #[arg(
        long,
        value_name = "R",
        default_value = "1:2:101",
        allow_hyphen_values = true
    )]
    ratio: String,
    /// Drive frequencies in Hz, each in (0, 1e6]: a list or a range `START:STOP:COUNT`.
    #[arg(
        long,
        value_name = "F",
        default_value = "1:20:191",
        allow_hyphen_values = true
    )]
    freq: String,
    /// Beam theory of the tails.
    #[arg(long, value_enum, default_value_t = BeamArg::TimoshenkoRayleigh)]
    beam: BeamArg,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// The model: the steady-periodic (linear) one, or the time-domain
    /// (geometrically nonlinear) one, about 0.5 s a point.
    #[arg(long, value_enum, default_value_t = ModelArg::Steady)]
    model: ModelArg,
    /// Segments per tail of the time-domain model, in [2, 400].
    #[arg(long, value_name = "N", default_value_t = 32)]
    segments: usize,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum DriveArg {
    /// Uniform field of constant magnitude (MODEL.md section 3).
    Ideal,
    /// The four-coil electromagnet, with its gradient force.
    Coils,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ModelArg {
    /// Frequency domain, linear in the beat amplitude (the paper's model).
    Steady,
    /// Time domain, geometrically nonlinear (Euler-Bernoulli tails).
    Nonlinear,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// Output CSV.
    #[arg(long, value_name = "FILE", default_value = "figure2a.csv")]
    out: PathBuf,
    /// Picture of the map, SVG or PNG by extension [default: the output path with .svg].
    #[arg(long, value_name = "FILE", conflicts_with = "no_plot")]
    plot: Option<PathBuf>,
    /// Do not draw the picture.
    #[arg(long)]
    no_plot: bool,
    #[command(flatten)]
    shard: runs::ShardArgs,
}

#[derive(Args)]
struct ReversalArgs {
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    shard: runs::ShardArgs,
    /// Output CSV `ratio,reversal_hz`; without it a table is printed.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum BeamArg {
    /// Shear, rotary inertia and mass of the tails (the paper's model).
    TimoshenkoRayleigh,
    /// The classical limit without them.
    EulerBernoulli,
}

impl From<BeamArg> for BeamModel {
    fn from(b: BeamArg) -> Self {
        match b {
            BeamArg::TimoshenkoRayleigh => BeamModel::TimoshenkoRayleigh,
            BeamArg::EulerBernoulli => BeamModel::EulerBernoulli,
        }
    }
}

/// Largest accepted `--threads`.
const MAX_THREADS: usize = 1024;
/// Largest accepted frequency (Hz).
const MAX_FREQUENCY_HZ: f64 = 1e6;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The crate's errors say everything in their own message (an I/O
            // error includes its cause); others print their chain of causes.
            match e.downcast_ref::<twotail::Error>() {
                Some(ours) => eprintln!("twotail: error: {ours}"),
                None => eprintln!("twotail: error: {e:#}"),
            }
            let input = e
                .downcast_ref::<twotail::Error>()
                .is_none_or(twotail::Error::is_input_error);
            ExitCode::from(if input { 2 } else { 1 })
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Params => {
            println!("{}", Robot::default().to_json());
            Ok(())
        }
        Command::Sweep(args) => run_sweep(args),
        Command::Reversal(args) => run_reversal(args),
        Command::Field(args) => run_field(args),
        Command::FieldMap(args) => run_field_map(args),
        Command::Simulate(args) => run_simulate(args),
        Command::Indent(args) => run_indent(args),
        Command::Fit(args) => calibrate::run_fit(args),
        Command::Uncertainty(args) => uncertainty::run_uncertainty(args),
        Command::Design(args) => design::run_design(args),
        Command::Compare(args) => compare::run_compare(args),
        Command::Merge(args) => runs::run_merge(args),
        Command::Coils(args) => {
            let (signal, i_max, t) = signal(&args)?;
            let currents = FourCoilDriver::currents(&signal, i_max, t);
            println!(
                "{}",
                CoilsFile::default_driver(&DriverGeometry::default(), currents).to_json()
            );
            Ok(())
        }
    }
}

/// Everything a grid command needs, validated before any work is done.
struct Setup {
    nonlinear: Option<twotail::sweep::NonlinearParams>,
    robot: Robot,
    ratios: Grid,
    freqs: Grid,
    params: SweepParams,
    pool: rayon::ThreadPool,
}

fn setup(g: &GridArgs) -> anyhow::Result<Setup> {
    let robot = match &g.config {
        Some(path) => Robot::from_file(path)?,
        None => Robot::default(),
    };
    let ratios = Grid::parse("--ratio", &g.ratio, 1.0, 100.0)?;
    let freqs = Grid::parse("--freq", &g.freq, 0.0, MAX_FREQUENCY_HZ)?;
    // Every ratio must give a valid robot (the long tail must stay slender).
    for &r in ratios.values() {
        robot
            .with_ratio(r)
            .validate()
            .map_err(|e| twotail::Error::InvalidInput {
                name: "--ratio".into(),
                message: format!("at ratio {r}: {e}"),
            })?;
    }
    let threads = match g.threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => {
            return Err(twotail::Error::invalid(
                "--threads",
                n as f64,
                format!("a whole number in [1, {MAX_THREADS}]"),
            )
            .into());
        }
        None => 0,
    };
    if !(2..=400).contains(&g.segments) {
        return Err(twotail::Error::invalid(
            "--segments",
            g.segments as f64,
            "a whole number in [2, 400]",
        )
        .into());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("could not start the worker threads")?;
    let params = SweepParams {
        steady: SteadyParams {
            beam: g.beam.into(),
            ..SteadyParams::default()
        },
        ..SweepParams::default()
    };
    let nonlinear = (g.model == ModelArg::Nonlinear).then(|| twotail::sweep::NonlinearParams {
        transient: twotail::swim::transient::TransientParams {
            segments: g.segments,
        },
        ..twotail::sweep::NonlinearParams::default()
    });
    Ok(Setup {
        nonlinear,
        robot,
        ratios,
        freqs,
        params,
        pool,
    })
}

/// Fails unless `path`'s directory exists, so that no work is wasted.
fn check_output(flag: &str, path: &Path) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(twotail::Error::InvalidInput {
            name: flag.into(),
            message: format!(
                "directory '{}' of '{}' does not exist",
                dir.display(),
                path.display()
            ),
        }
        .into());
    }
    if path.is_dir() {
        return Err(twotail::Error::InvalidInput {
            name: flag.into(),
            message: format!("'{}' is a directory, expected a file path", path.display()),
        }
        .into());
    }
    Ok(())
}

/// True if two output paths name the same file (their directories exist).
fn same_file(a: &Path, b: &Path) -> bool {
    let resolve = |p: &Path| {
        let dir = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        dir.canonicalize()
            .ok()
            .map(|d| d.join(p.file_name().unwrap_or_default()))
    };
    match (resolve(a), resolve(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Warns on stderr before a long time-domain grid: about 0.4 s a point per core.
fn warn_if_long(s: &Setup, points: usize) {
    if s.nonlinear.is_some() && points > 200 {
        let minutes = points as f64 * 0.4 / s.pool.current_num_threads() as f64 / 60.0;
        eprintln!(
            "twotail: {points} time-domain points take roughly {minutes:.0} min on {} threads (about 0.4 s a point each); a coarser --ratio/--freq grid is quicker",
            s.pool.current_num_threads()
        );
    }
}

fn progress_bar(total: u64) -> ProgressBar {
    // Hidden automatically when stderr is not a terminal.
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} points ({eta} left)",
        )
        .expect("a valid template"),
    );
    bar
}

fn run_sweep(args: SweepArgs) -> anyhow::Result<()> {
    let s = setup(&args.grid)?;
    check_output("--out", &args.out)?;
    let plot = match (&args.plot, args.no_plot) {
        (_, true) => None,
        (Some(p), false) => Some(p.clone()),
        (None, false) => Some(args.out.with_extension("svg")),
    };
    if let Some(p) = &plot {
        check_output("--plot", p)?;
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !matches!(ext, "svg" | "png") {
            return Err(twotail::Error::InvalidInput {
                name: "--plot".into(),
                message: format!("'{}' must end in .svg or .png", p.display()),
            }
            .into());
        }
        if same_file(p, &args.out) {
            return Err(twotail::Error::InvalidInput {
                name: "--plot".into(),
                message: "the picture and the CSV cannot be the same file".into(),
            }
            .into());
        }
    }
    warn_if_long(&s, s.ratios.len() * s.freqs.len());
    runs::sweep_in_chunks(&s, &args.shard, &args.out, plot.as_deref())
}

fn run_reversal(args: ReversalArgs) -> anyhow::Result<()> {
    let s = setup(&args.grid)?;
    if let Some(out) = &args.out {
        check_output("--out", out)?;
        warn_if_long(&s, s.ratios.len() * s.freqs.len());
        return runs::reversal_in_chunks(&s, &args.shard, out);
    }
    if args.shard.shard.is_some() || args.shard.parts.is_some() {
        return Err(twotail::Error::InvalidInput {
            name: "--shard".into(),
            message: "a sharded or resumable reversal search needs --out FILE".into(),
        }
        .into());
    }
    warn_if_long(&s, s.ratios.len() * s.freqs.len());
    let bar = progress_bar((s.ratios.len() * s.freqs.len()) as u64);
    let rows = s.pool.install(|| match &s.nonlinear {
        None => sweep::reversals(&s.robot, &s.ratios, &s.freqs, &s.params, &|n| bar.inc(n)),
        Some(np) => sweep::sweep_nonlinear(&s.robot, &s.ratios, &s.freqs, np, &|n| bar.inc(n))
            .and_then(|result| sweep::reversals_from_sweep_nonlinear(&s.robot, &result, np)),
    })?;
    bar.finish_and_clear();
    match &args.out {
        Some(out) => {
            twotail::io::write_reversal_csv(out, &rows)?;
            println!("wrote {}", out.display());
        }
        None => print!("{}", table(&rows, &s)),
    }
    Ok(())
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

/// Fails unless `path` is a picture path (.svg or .png) in an existing directory.
fn check_picture(flag: &str, path: &Path) -> anyhow::Result<()> {
    check_output(flag, path)?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !matches!(ext, "svg" | "png") {
        return Err(twotail::Error::InvalidInput {
            name: flag.into(),
            message: format!("'{}' must end in .svg or .png", path.display()),
        }
        .into());
    }
    Ok(())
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
                return Err(twotail::Error::InvalidInput {
                    name: "--coils".into(),
                    message: "the currents come from the coils file: --omega-z-rad, --freq, --time-s, --imax-a and --swing-rad apply to the default driver only".into(),
                }
                .into());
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

fn run_field_map(args: FieldMapArgs) -> anyhow::Result<()> {
    check_picture("--out", &args.out)?;
    if let Some(p) = &args.period_plot {
        check_picture("--period-plot", p)?;
        if args.coils.is_some() {
            return Err(twotail::Error::InvalidInput {
                name: "--period-plot".into(),
                message: "the period plot follows the default driver's signal: leave out --coils"
                    .into(),
            }
            .into());
        }
        if same_file(p, &args.out) {
            return Err(twotail::Error::InvalidInput {
                name: "--period-plot".into(),
                message: "the two pictures cannot be the same file".into(),
            }
            .into());
        }
    }
    if !(args.extent_mm.is_finite() && args.extent_mm > 0.0 && args.extent_mm <= 1e4) {
        return Err(
            twotail::Error::invalid("--extent-mm", args.extent_mm, "a value in (0, 1e4]").into(),
        );
    }
    if !(2..=2000).contains(&args.resolution) {
        return Err(twotail::Error::invalid(
            "--resolution",
            args.resolution as f64,
            "a whole number in [2, 2000]",
        )
        .into());
    }
    let coils = coils_from(&args.coils, &args.signal)?;
    let plane = match args.plane {
        PlaneArg::Xy => Plane::Xy,
        PlaneArg::Xz => Plane::Xz,
        PlaneArg::Yz => Plane::Yz,
    };
    let map = twotail::magnet::map::field_map(
        &coils.coils(),
        coils.core_gain,
        plane,
        args.extent_mm / 1e3,
        args.resolution,
    )?;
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
        let period = if s.frequency > 0.0 {
            1.0 / s.frequency
        } else {
            1.0
        };
        let times: Vec<f64> = (0..=64).map(|k| period * k as f64 / 64.0).collect();
        let fields = times
            .iter()
            .map(|&t| {
                driver.field(
                    &nalgebra::Vector3::zeros(),
                    FourCoilDriver::currents(&s, i_max, t),
                )
            })
            .collect::<twotail::Result<Vec<_>>>()?;
        let commanded: Vec<f64> = times.iter().map(|&t| s.angle(t)).collect();
        twotail::plot::field_period(p, &times, &fields, &commanded)?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

fn run_field(args: FieldArgs) -> anyhow::Result<()> {
    check_output("--out", &args.out)?;
    if !(args.tolerance.is_finite() && args.tolerance > 0.0 && args.tolerance <= 1e-3) {
        return Err(
            twotail::Error::invalid("--tolerance", args.tolerance, "a value in (0, 1e-3]").into(),
        );
    }
    let coils = coils_from(&args.coils, &args.signal)?;
    let system = coils.system()?;
    let points = twotail::io::read_points(&args.points)?;
    use rayon::prelude::*;
    let samples = points
        .par_iter()
        .map(|p| {
            // The field from the closed form (round-off accurate), the
            // gradient from the differentiated Biot-Savart quadrature.
            let field = system.field(p)?;
            let (_, gradient) = system.field_and_gradient(p, args.tolerance)?;
            Ok(FieldSample { field, gradient })
        })
        .collect::<twotail::Result<Vec<_>>>()?;
    twotail::io::write_field_csv(&args.out, &points, &samples)?;
    println!(
        "wrote {} ({} points, {} loops)",
        args.out.display(),
        points.len(),
        system.loop_count()
    );
    Ok(())
}

fn run_simulate(args: SimulateArgs) -> anyhow::Result<()> {
    use twotail::swim::transient::{
        PeriodicParams, TransientModel, TransientParams, periodic_state_observed, start_from_steady,
    };
    let mut robot = match &args.config {
        Some(path) => Robot::from_file(path)?,
        None => Robot::default(),
    };
    if let Some(r) = args.ratio {
        robot.tails.ratio = r;
        robot.validate().map_err(|e| twotail::Error::InvalidInput {
            name: "--ratio".into(),
            message: e.to_string(),
        })?;
    }
    if let Some(f) = args.freq {
        if !(f.is_finite() && f > 0.0 && f <= 1e4) {
            return Err(twotail::Error::invalid("--freq", f, "a value in (0, 1e4] Hz").into());
        }
    }
    if !(2..=400).contains(&args.segments) {
        return Err(twotail::Error::invalid(
            "--segments",
            args.segments as f64,
            "a whole number in [2, 400]",
        )
        .into());
    }
    if !(args.rel_tol.is_finite() && (1e-12..=1e-2).contains(&args.rel_tol)) {
        return Err(
            twotail::Error::invalid("--rel-tol", args.rel_tol, "a value in [1e-12, 1e-2]").into(),
        );
    }
    if let Some(n) = args.periods {
        if !(1..=100_000).contains(&n) {
            return Err(twotail::Error::invalid(
                "--periods",
                n as f64,
                "a whole number in [1, 100000]",
            )
            .into());
        }
    }
    for (flag, p) in [
        ("--out", &args.out),
        ("--shapes", &args.shapes),
        ("--summary", &args.summary),
    ] {
        if let Some(p) = p {
            check_output(flag, p)?;
        }
    }
    if let Some(p) = &args.plot {
        check_picture("--plot", p)?;
    }
    let sw = robot.swimmer()?;
    if let Some(path) = &args.schedule {
        return run_schedule_cli(&args, &robot, path);
    }
    let freq = args.freq.expect("clap requires --freq without --schedule");
    let signal = DriveSignal {
        frequency: freq,
        swing: sw.swing,
        heading: 0.0,
    };
    let ideal = twotail::magnet::IdealField {
        magnitude: sw.field,
        signal,
    };
    let source = field_source(
        args.drive,
        Box::new(ideal),
        twotail::magnet::DriveAngle::Signal(signal),
        sw.field,
    )?;
    let model = TransientModel::new(
        &sw,
        TransientParams {
            segments: args.segments,
        },
        source.as_ref(),
    )?;
    // The field's mean direction is +y (heading Omega_z = 0): the robot's axis lies along it.
    let heading = std::f64::consts::FRAC_PI_2;
    let steady = twotail::swim::SteadyModel::new(
        &sw,
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )?
    .solve(freq)?;
    let q0 = start_from_steady(&model, &steady, heading);
    let params = PeriodicParams {
        frequency: freq,
        ode: twotail::ode::OdeParams {
            rel_tol: args.rel_tol,
            ..twotail::ode::OdeParams::default()
        },
        fixed_periods: args.periods,
        ..PeriodicParams::default()
    };
    let mut trajectory: Vec<[f64; 4]> = vec![[0.0, q0[0], q0[1], q0[2]]];
    let start = Instant::now();
    let result = periodic_state_observed(&model, q0, heading, &params, &mut |t, q| {
        trajectory.push([t, q[0], q[1], q[2]])
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let period = 1.0 / freq;
    if let Some(out) = &args.out {
        write_trajectory(out, &trajectory)?;
    }
    // One more period from the final state, sampled at 16 instants, for the
    // shapes file and the strobe picture.
    let strobe = if args.shapes.is_some() || args.plot.is_some() {
        twotail::swim::transient::strobe(
            &model,
            &result.state,
            result.periods as f64 * period,
            period,
            16,
            &twotail::ode::OdeParams {
                abs_tol: Vec::new(),
                ..params.ode.clone()
            },
        )?
    } else {
        Vec::new()
    };
    if let Some(path) = &args.shapes {
        let mut text = String::from("time_s,tail,node,x_um,y_um\n");
        for (t, q) in &strobe {
            for (name, nodes) in model.centrelines(q) {
                for (i, p) in nodes.iter().enumerate() {
                    text.push_str(&format!(
                        "{},{name},{i},{},{}\n",
                        ryu::Buffer::new().format_finite(*t),
                        ryu::Buffer::new().format_finite(p.x * 1e6),
                        ryu::Buffer::new().format_finite(p.y * 1e6)
                    ));
                }
            }
        }
        twotail::io::atomic_write(path, |w| {
            w.write_all(text.as_bytes())
                .map_err(|source| twotail::Error::Io {
                    path: path.clone(),
                    source,
                })
        })?;
    }
    if let Some(path) = &args.plot {
        let shapes: Vec<(f64, Vec<Vec<nalgebra::Vector2<f64>>>)> = strobe
            .iter()
            .map(|(t, q)| {
                (
                    *t,
                    model
                        .centrelines(q)
                        .into_iter()
                        .map(|(_, nodes)| nodes)
                        .collect(),
                )
            })
            .collect();
        let head: Vec<(f64, nalgebra::Vector2<f64>, f64)> = strobe
            .iter()
            .map(|(t, q)| (*t, nalgebra::Vector2::new(q[0], q[1]), q[2]))
            .collect();
        let path_xy: Vec<(f64, nalgebra::Vector2<f64>)> = trajectory
            .iter()
            .map(|[t, x, y, _]| (*t, nalgebra::Vector2::new(*x, *y)))
            .collect();
        let title = format!(
            "time-domain model, {} Hz: {:.3} um/s, head angle amplitude {:.3} rad",
            freq,
            result.mean_velocity * 1e6,
            result.head_angle_amplitude
        );
        twotail::plot::swim_strobe(
            path,
            &shapes,
            &head,
            (sw.head.semi_major, sw.head.semi_minor),
            &path_xy,
            &title,
        )?;
    }
    let summary = serde_json::json!({
        "mean_velocity_um_s": result.mean_velocity * 1e6,
        "head_angle_amplitude_rad": result.head_angle_amplitude,
        "periods": result.periods,
        "steps": result.info.steps,
        "rejected_steps": result.info.rejected,
        "rhs_evaluations": result.info.evaluations,
        "frequency_hz": freq,
        "ratio": robot.tails.ratio,
        "segments": args.segments,
        "rel_tol": args.rel_tol,
        "period_velocities_um_s": result.period_velocities.iter().map(|v| v * 1e6).collect::<Vec<_>>(),
        "steady_velocity_um_s": steady.velocity * 1e6,
        "steady_head_angle_amplitude_rad": steady.head_angle.norm(),
    });
    if let Some(path) = &args.summary {
        let text = serde_json::to_string_pretty(&summary).expect("a JSON value serialises");
        twotail::io::atomic_write(path, |w| {
            w.write_all(text.as_bytes())
                .map_err(|source| twotail::Error::Io {
                    path: path.clone(),
                    source,
                })
        })?;
    }
    println!(
        "mean velocity {:.6} um/s (steady model {:.6} um/s), head angle amplitude {:.5} rad, {} periods, {} steps, {:.2} s",
        result.mean_velocity * 1e6,
        steady.velocity * 1e6,
        result.head_angle_amplitude,
        result.periods,
        result.info.steps,
        elapsed
    );
    Ok(())
}

/// The field the robot swims in: `ideal`, or the four coils following the
/// same direction `angle` with the centre field `field` (T).
fn field_source(
    drive: DriveArg,
    ideal: Box<dyn twotail::magnet::FieldSource>,
    angle: twotail::magnet::DriveAngle,
    field: f64,
) -> anyhow::Result<Box<dyn twotail::magnet::FieldSource>> {
    Ok(match drive {
        DriveArg::Ideal => ideal,
        DriveArg::Coils => Box::new(coil_field(angle, field)?),
    })
}

/// The paper's four coils about the workspace centre (valid within 2 mm),
/// driven by `drive` with the current that gives `field` (T) at the centre.
fn coil_field(
    drive: twotail::magnet::DriveAngle,
    field: f64,
) -> anyhow::Result<twotail::magnet::CoilTaylorField> {
    let driver = FourCoilDriver::new(DriverGeometry::default())?;
    let unit = driver
        .field(
            &nalgebra::Vector3::zeros(),
            FourCoilDriver::currents(&DriveSignal::default(), 1.0, 0.0),
        )?
        .norm();
    Ok(twotail::magnet::CoilTaylorField::with_drive(
        &driver,
        drive,
        field / unit,
        2e-3,
    )?)
}

/// Writes a trajectory CSV `time_s,x_um,y_um,head_angle_rad`.
fn write_trajectory(path: &Path, trajectory: &[[f64; 4]]) -> twotail::Result<()> {
    twotail::io::atomic_write(path, |w| {
        let mut text = String::from("time_s,x_um,y_um,head_angle_rad\n");
        for [t, x, y, th] in trajectory {
            for (i, v) in [*t, x * 1e6, y * 1e6, *th].iter().enumerate() {
                if !v.is_finite() {
                    return Err(twotail::Error::NonFinite {
                        quantity: "trajectory".into(),
                        context: format!("t = {t} s"),
                    });
                }
                if i > 0 {
                    text.push(',');
                }
                text.push_str(ryu::Buffer::new().format_finite(*v));
            }
            text.push('\n');
        }
        w.write_all(text.as_bytes())
            .map_err(|source| twotail::Error::Io {
                path: path.to_owned(),
                source,
            })
    })
}

fn run_schedule_cli(args: &SimulateArgs, robot: &Robot, path: &Path) -> anyhow::Result<()> {
    use twotail::magnet::schedule::{DriveSchedule, ScheduledField};
    use twotail::swim::transient::{
        TransientModel, TransientParams, run_schedule, start_from_steady,
    };
    let schedule = DriveSchedule::from_csv(path)?;
    let sw = robot.swimmer()?;
    let ideal = ScheduledField {
        magnitude: sw.field,
        swing: sw.swing,
        schedule: schedule.clone(),
    };
    let source = field_source(
        args.drive,
        Box::new(ideal),
        twotail::magnet::DriveAngle::Schedule(schedule.clone(), sw.swing),
        sw.field,
    )?;
    let model = TransientModel::new(
        &sw,
        TransientParams {
            segments: args.segments,
        },
        source.as_ref(),
    )?;
    let first = schedule.segments[0];
    let heading = std::f64::consts::FRAC_PI_2 - first.heading;
    let steady = twotail::swim::SteadyModel::new(
        &sw,
        SteadyParams {
            beam: BeamModel::EulerBernoulli,
            ..SteadyParams::default()
        },
    )?
    .solve(first.frequency)?;
    let q0 = start_from_steady(&model, &steady, heading);
    let mut trajectory: Vec<[f64; 4]> = vec![[0.0, q0[0], q0[1], q0[2]]];
    let ode = twotail::ode::OdeParams {
        rel_tol: args.rel_tol,
        ..twotail::ode::OdeParams::default()
    };
    let start = Instant::now();
    let (segments, _, info) = run_schedule(&model, q0, &schedule, &ode, &mut |t, q| {
        trajectory.push([t, q[0], q[1], q[2]])
    })?;
    if let Some(out) = &args.out {
        write_trajectory(out, &trajectory)?;
    }
    let rows: Vec<serde_json::Value> = segments
        .iter()
        .zip(&schedule.segments)
        .map(|(r, s)| {
            serde_json::json!({
                "start_s": r.span.0,
                "end_s": r.span.1,
                "frequency_hz": s.frequency,
                "omega_z_rad": s.heading,
                "mean_velocity_um_s": r.mean_velocity * 1e6,
                "max_heading_deviation_rad": r.max_heading_deviation,
            })
        })
        .collect();
    if let Some(path) = &args.summary {
        let summary = serde_json::json!({ "segments": rows, "steps": info.steps, "rejected_steps": info.rejected });
        let text = serde_json::to_string_pretty(&summary).expect("a JSON value serialises");
        twotail::io::atomic_write(path, |w| {
            w.write_all(text.as_bytes())
                .map_err(|source| twotail::Error::Io {
                    path: path.clone(),
                    source,
                })
        })?;
    }
    println!(
        "{:>10} {:>10} {:>12} {:>12} {:>18} {:>22}",
        "start_s",
        "end_s",
        "frequency_hz",
        "omega_z_rad",
        "mean_velocity_um_s",
        "max_heading_dev_rad"
    );
    for (r, s) in segments.iter().zip(&schedule.segments) {
        println!(
            "{:>10.3} {:>10.3} {:>12} {:>12} {:>18.4} {:>22.4}",
            r.span.0,
            r.span.1,
            s.frequency,
            s.heading,
            r.mean_velocity * 1e6,
            r.max_heading_deviation
        );
    }
    println!(
        "{} steps in {:.2} s",
        info.steps,
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn run_indent(args: IndentArgs) -> anyhow::Result<()> {
    use twotail::indent::{IndentParams, Tip, analyse};
    let in_range = |flag: &str, v: f64, ok: bool, range: &str| -> anyhow::Result<()> {
        if v.is_finite() && ok {
            Ok(())
        } else {
            Err(twotail::Error::invalid(flag, v, range).into())
        }
    };
    let r = args.tip_radius_um;
    in_range(
        "--tip-radius-um",
        r,
        r > 0.0 && r <= 1e4,
        "a value in (0, 1e4]",
    )?;
    in_range(
        "--tip-modulus-pa",
        args.tip_modulus_pa,
        args.tip_modulus_pa > 0.0,
        "a finite value > 0",
    )?;
    for (flag, nu) in [
        ("--tip-poisson", args.tip_poisson),
        ("--sample-poisson", args.sample_poisson),
    ] {
        in_range(flag, nu, nu > -1.0 && nu <= 0.5, "a value in (-1, 0.5]")?;
    }
    in_range(
        "--epsilon",
        args.epsilon,
        args.epsilon > 0.0 && args.epsilon <= 1.0,
        "a value in (0, 1]",
    )?;
    in_range(
        "--fit-fraction",
        args.fit_fraction,
        args.fit_fraction > 0.0 && args.fit_fraction <= 1.0,
        "a value in (0, 1]",
    )?;
    for (flag, p) in [("--out", &args.out), ("--robot-out", &args.robot_out)] {
        if let Some(p) = p {
            check_output(flag, p)?;
        }
    }
    let mut robot = match &args.config {
        Some(path) => Robot::from_file(path)?,
        None => Robot::default(),
    };
    let params = IndentParams {
        tip: match args.tip {
            TipArg::Sphere => Tip::Sphere(r / 1e6),
            TipArg::Paraboloid => Tip::Paraboloid(r / 1e6),
            TipArg::Berkovich => Tip::Berkovich,
        },
        tip_modulus: args.tip_modulus_pa,
        tip_poisson: args.tip_poisson,
        sample_poisson: args.sample_poisson,
        epsilon: args.epsilon,
        fit_fraction: args.fit_fraction,
    };
    if let Some(dir) = &args.plot {
        if !dir.is_dir() {
            return Err(twotail::Error::InvalidInput {
                name: "--plot".into(),
                message: format!("'{}' is not a directory", dir.display()),
            }
            .into());
        }
    }
    let mut results = Vec::new();
    let mut curves = Vec::new();
    for path in &args.curve {
        let rows = twotail::table::read_columns(path, ["depth_nm", "load_un"], 10_000_000)?;
        let h: Vec<f64> = rows.iter().map(|r| r[0] / 1e9).collect();
        let p: Vec<f64> = rows.iter().map(|r| r[1] / 1e6).collect();
        results.push(analyse(&path.display().to_string(), &h, &p, &params)?);
        curves.push((h, p));
    }
    if let Some(dir) = &args.plot {
        for ((path, (h, p)), res) in args.curve.iter().zip(&curves).zip(&results) {
            let stem = path
                .file_stem()
                .map_or("curve".into(), |s| s.to_string_lossy().into_owned());
            let title = format!(
                "{}: E = {:.4} GPa",
                path.display(),
                res.youngs_modulus / 1e9
            );
            twotail::plot::indentation_curve(&dir.join(format!("{stem}.svg")), h, p, res, &title)?;
        }
    }
    println!(
        "{:<28} {:>12} {:>10} {:>12} {:>10} {:>10} {:>10} {:>9} {:>9}",
        "curve",
        "S (N/m)",
        "h_c (nm)",
        "A (um^2)",
        "E_r (GPa)",
        "E (GPa)",
        "H (MPa)",
        "m",
        "fit rms"
    );
    for (path, res) in args.curve.iter().zip(&results) {
        println!(
            "{:<28} {:>12.5e} {:>10.2} {:>12.4} {:>10.4} {:>10.4} {:>10.3} {:>9.4} {:>9.2e}",
            path.display().to_string(),
            res.stiffness,
            res.contact_depth * 1e9,
            res.contact_area * 1e12,
            res.reduced_modulus / 1e9,
            res.youngs_modulus / 1e9,
            res.hardness / 1e6,
            res.fit.2,
            res.fit_rms
        );
    }
    let n = results.len() as f64;
    let mean = results.iter().map(|r| r.youngs_modulus).sum::<f64>() / n;
    let sd = if results.len() > 1 {
        (results
            .iter()
            .map(|r| (r.youngs_modulus - mean).powi(2))
            .sum::<f64>()
            / (n - 1.0))
            .sqrt()
    } else {
        0.0
    };
    println!(
        "E = {:.4} +- {:.4} GPa (mean +- sd, n = {})",
        mean / 1e9,
        sd / 1e9,
        results.len()
    );
    if let Some(out) = &args.out {
        let mut text = String::from(
            "file,stiffness_n_m,contact_depth_nm,contact_area_um2,reduced_modulus_pa,youngs_modulus_pa,hardness_pa,fit_exponent,fit_rms_relative\n",
        );
        for (path, r) in args.curve.iter().zip(&results) {
            let name = path.display().to_string().replace([',', '\n', '"'], "_");
            text.push_str(&name);
            for v in [
                r.stiffness,
                r.contact_depth * 1e9,
                r.contact_area * 1e12,
                r.reduced_modulus,
                r.youngs_modulus,
                r.hardness,
                r.fit.2,
                r.fit_rms,
            ] {
                text.push(',');
                text.push_str(ryu::Buffer::new().format_finite(v));
            }
            text.push('\n');
        }
        twotail::io::atomic_write(out, |w| {
            w.write_all(text.as_bytes())
                .map_err(|source| twotail::Error::Io {
                    path: out.clone(),
                    source,
                })
        })?;
        println!("wrote {}", out.display());
    }
    if let Some(path) = &args.robot_out {
        robot.tails.youngs_modulus_pa = mean;
        robot.provenance = format!(
            "tails.youngs_modulus_pa from Oliver-Pharr nanoindentation: {:.4} +- {:.4} GPa (n = {}) over {}",
            mean / 1e9,
            sd / 1e9,
            results.len(),
            args.curve
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
        robot.validate()?;
        let text = robot.to_json();
        twotail::io::atomic_write(path, |w| {
            w.write_all(text.as_bytes())
                .map_err(|source| twotail::Error::Io {
                    path: path.clone(),
                    source,
                })
        })?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// A readable table of reversal frequencies.
fn table(rows: &[ReversalRow], s: &Setup) -> String {
    use std::fmt::Write;
    let f = s.freqs.values();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "reversal frequencies, {}, short tail {} um, searched {}..{} Hz on {} frequencies",
        match &s.nonlinear {
            None => format!("steady model, {} beams", s.params.steady.beam),
            Some(np) => format!(
                "time-domain model, {} segments per tail",
                np.transient.segments
            ),
        },
        s.robot.tails.short_length_um,
        f[0],
        f[f.len() - 1],
        f.len()
    );
    let _ = writeln!(t, "{:>10}  reversal_hz", "ratio");
    for r in rows {
        let cell = if r.balanced {
            "none (identical tails: no net thrust at any frequency)".to_string()
        } else if r.roots.is_empty() {
            "none in range".to_string()
        } else {
            r.roots
                .iter()
                .map(|x| format!("{x:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(t, "{:>10}  {}", r.ratio, cell);
    }
    t
}
