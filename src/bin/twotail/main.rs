//! `twotail`: the command-line face of the library.
//!
//! Each command turns its flags into a library configuration, calls the
//! library and writes or prints what it returns (`cmd/`); the flag groups
//! several commands share are defined once (`args.rs`). Bad input exits with
//! code 2 and a message naming the flag or field, its value and the valid
//! range; no output file is written then (every file is written to a
//! temporary file and renamed when complete). A numerical failure exits
//! with 1.

#![warn(clippy::too_many_lines)]

mod args;
mod cmd;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// The command line: one subcommand a study.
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
    /// Print a robot file (JSON) to edit: the default robot (the paper's Figure 2a robot), a
    /// shipped robot by name or a file as read; --list names the shipped robots.
    Params(cmd::params::ParamsArgs),
    /// Map the mean velocity over length ratio x frequency (the paper's Figure 2a): CSV and a picture.
    Sweep(cmd::sweep::SweepArgs),
    /// Find the reversal frequencies (roots of the mean velocity in frequency) at each ratio.
    Reversal(cmd::sweep::ReversalArgs),
    /// The coil field (mT) and its gradient (T/m) at the points of a CSV file.
    Field(cmd::field::FieldArgs),
    /// Print a layout of the four-coil driver as a coils file (JSON) to edit.
    Coils(cmd::field::CoilsArgs),
    /// Pictures of the coil field: |B| and its direction over a plane, and the field at the centre over one period.
    FieldMap(cmd::field_map::FieldMapArgs),
    /// Swim one robot in the time domain (geometrically nonlinear) to its periodic state.
    Simulate(cmd::simulate::SimulateArgs),
    /// The tail modulus from nanoindentation load-displacement curves (Oliver-Pharr, paper Eqs. 4-5).
    Indent(cmd::indent::IndentArgs),
    /// Calibrate robot parameters to measured reversal frequencies and speeds (Levenberg-Marquardt),
    /// with standard errors, residuals and a leave-one-out check; compare geometry hypotheses.
    Fit(cmd::fit::FitArgs),
    /// Monte Carlo propagation of measurement spreads (mean +- sd, normal or uniform) to the
    /// reversal frequency and the speeds: mean, sd, 5/50/95 % quantiles, histograms.
    Uncertainty(cmd::uncertainty::UncertaintyArgs),
    /// Inverse design in the drive's band: the ratio for a target reversal frequency, or two
    /// robots to steer independently by frequency.
    Design(cmd::design::DesignArgs),
    /// The paper's measurements, the paper's model and this project's models side by side:
    /// reversal frequencies and speeds, residuals, pictures.
    Compare(cmd::compare::CompareArgs),
    /// Which model explains the measurements: every variant fitted to the reversals alone, the
    /// speeds alone and jointly (at several assumed speed sds), with AIC and leave-one-out.
    Discriminate(cmd::discriminate::DiscriminateArgs),
    /// The explorer: a local web page over the model (the velocity map, its reversal curve, a
    /// point's shapes, the time-domain model, the inverse design, exports), until Ctrl-C.
    #[cfg(feature = "serve")]
    Serve(twotail::serve::ServeOptions),
    /// The 6x6 resistance matrix of the robot or of a spheroid, under resistive-force theory or
    /// the nonlocal hydrodynamics, unbounded or at a wall (JSON).
    Resistance(cmd::resistance::ResistanceArgs),
    /// The velocity map under resistive-force theory and under the nonlocal hydrodynamics: each
    /// ratio's reversal frequency under both (CSV) and the map's difference (picture).
    HydroMap(cmd::hydro_map::HydroMapArgs),
    /// Join the parts folders of a sharded `sweep`, `reversal`, `uncertainty` or `design steer`
    /// into its output, byte for byte that of one unsharded run; refuses incomplete or
    /// mismatched sets.
    Merge(cmd::merge::MergeArgs),
    /// Print the shell completion script of twotail for bash, zsh, fish, elvish or powershell
    /// (e.g. `twotail completions bash > ~/.local/share/bash-completion/completions/twotail`).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// The command line in which every option takes a negative number as its
/// value (`--omega-z-rad -0.5`, `--samples -3`), so that the library's
/// range check, not the parser, names a bad one.
fn command() -> clap::Command {
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            let takes = a.get_action().takes_values();
            a.allow_negative_numbers(takes)
        })
        .mut_subcommands(negatives)
    }
    negatives(Cli::command())
}

/// Prints `text`. A closed pipe (`twotail ... | head`) ends the program
/// quietly, with status 0, after what was written.
fn out(text: impl std::fmt::Display) -> anyhow::Result<()> {
    use std::io::Write;
    let written = write!(std::io::stdout(), "{text}").and_then(|()| std::io::stdout().flush());
    if written
        .as_ref()
        .is_err_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    {
        std::process::exit(0);
    }
    Ok(written?)
}

fn main() -> ExitCode {
    let cli = Cli::from_arg_matches(&command().get_matches()).unwrap_or_else(|e| e.exit());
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
        Command::Params(a) => cmd::params::params(a),
        Command::Sweep(a) => cmd::sweep::sweep(a),
        Command::Reversal(a) => cmd::sweep::reversal(a),
        Command::Field(a) => cmd::field::field(a),
        Command::Coils(a) => cmd::field::coils(a),
        Command::FieldMap(a) => cmd::field_map::field_map(a),
        Command::Simulate(a) => cmd::simulate::simulate(a),
        Command::Indent(a) => cmd::indent::indent(a),
        Command::Resistance(a) => cmd::resistance::resistance(a),
        Command::HydroMap(a) => cmd::hydro_map::hydro_map(a),
        Command::Fit(a) => cmd::fit::fit(a),
        Command::Uncertainty(a) => cmd::uncertainty::uncertainty(a),
        Command::Design(a) => cmd::design::design(a),
        Command::Compare(a) => cmd::compare::compare(a),
        Command::Discriminate(a) => cmd::discriminate::discriminate(a),
        Command::Merge(a) => cmd::merge::merge(a),
        #[cfg(feature = "serve")]
        Command::Serve(a) => twotail::serve::run(&a).map_err(args::flagged),
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut command(), "twotail", &mut std::io::stdout());
            Ok(())
        }
    }
}
