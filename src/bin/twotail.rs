//! `twotail`: the command-line face of the library.
//!
//! Parse the flags, build a [`Robot`], call the library, write the files.
//! Bad input exits with code 2 and a message naming the flag or field, its
//! value and the valid range; no output file is written then (every file is
//! written to a temporary file and renamed when complete).

use anyhow::Context;
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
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
}

#[derive(Args)]
struct ReversalArgs {
    #[command(flatten)]
    grid: GridArgs,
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
    }
}

/// Everything a grid command needs, validated before any work is done.
struct Setup {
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
    Ok(Setup {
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
    let total = (s.ratios.len() * s.freqs.len()) as u64;
    let bar = progress_bar(total);
    let start = Instant::now();
    let (result, rows) = s.pool.install(|| -> twotail::Result<_> {
        let result = sweep::sweep(&s.robot, &s.ratios, &s.freqs, &s.params, &|n| bar.inc(n))?;
        let rows = sweep::reversals_from_sweep(&s.robot, &result, &s.params)?;
        Ok((result, rows))
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    twotail::io::write_sweep_csv(&args.out, &result)?;
    if let Some(p) = &plot {
        twotail::plot::velocity_map(p, &result, &rows)?;
    }
    let with_root = rows.iter().filter(|r| !r.roots.is_empty()).count();
    println!(
        "{} points ({} ratios x {} frequencies) in {:.3} s, {:.0} points/s on {} threads",
        total,
        s.ratios.len(),
        s.freqs.len(),
        elapsed,
        total as f64 / elapsed,
        s.pool.current_num_threads()
    );
    println!(
        "{} of {} ratios reverse in {}..{} Hz",
        with_root,
        rows.len(),
        s.freqs.values()[0],
        s.freqs.values()[s.freqs.len() - 1]
    );
    match &plot {
        Some(p) => println!("wrote {} and {}", args.out.display(), p.display()),
        None => println!("wrote {}", args.out.display()),
    }
    Ok(())
}

fn run_reversal(args: ReversalArgs) -> anyhow::Result<()> {
    let s = setup(&args.grid)?;
    if let Some(out) = &args.out {
        check_output("--out", out)?;
    }
    let bar = progress_bar((s.ratios.len() * s.freqs.len()) as u64);
    let rows = s
        .pool
        .install(|| sweep::reversals(&s.robot, &s.ratios, &s.freqs, &s.params, &|n| bar.inc(n)))?;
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

/// A readable table of reversal frequencies.
fn table(rows: &[ReversalRow], s: &Setup) -> String {
    use std::fmt::Write;
    let f = s.freqs.values();
    let mut t = String::new();
    let _ = writeln!(
        t,
        "reversal frequencies, {} beams, short tail {} um, searched {}..{} Hz on {} frequencies",
        s.params.steady.beam,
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
