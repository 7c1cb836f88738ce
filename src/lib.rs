//! # twotail
//!
//! Soft, magnetically driven, two-tailed microrobots swimming at low Reynolds
//! number: the system of "Swimming Back and Forth Using Planar Flagellar
//! Propulsion at Low Reynolds Numbers". A rigid magnetic head (a prolate
//! spheroid) carries two collinear, opposite elastic tails of unequal length;
//! an oscillating field makes the head rock, and each tail beats. Below a
//! *reversal frequency* the long tail wins and the robot swims one way; above
//! it the short tail wins and the robot swims back, without a U-turn.
//!
//! ## Units
//! SI everywhere inside the crate (m, s, kg, N, T, A m^2, Pa s). Micrometres,
//! millitesla and hertz appear only at the edges, and every name there
//! carries its unit: robot files ([`Robot`]: `short_length_um`, `field_mt`),
//! CLI flags and CSV columns (`frequency_hz`, `velocity_um_s`).
//!
//! ## Frames and signs
//! Body frame: x along the axis, y in the beat plane, origin at the head
//! centre. Tail A (short) is clamped at `x = +a_h` and points along +x, tail B
//! (long) at `x = -a_h` along -x. A positive velocity is motion toward +x: the
//! long tail trailing and pushing, as at low frequency.
//!
//! ## A tour, in the order the data flows
//! robot -> physics -> model -> study -> run -> files and pictures; the
//! physics of every row is written out in the model document,
//! [`model_doc`]. The folders import only folders below them: `error`,
//! `domain`, `cancel`, `progress`; `numerics`; `fs`; `hydro`, `swimmer`,
//! `beam`, `magnet`; `robot`; `swim`, `model`; `data`; `plot`; `study`;
//! `run`; the faces (the binary, `python/`) last.
//!
//! | layer | piece | where | equations |
//! |---|---|---|---|
//! | robot | robot file, defaults, validation | [`robot`] | the paper's Figure 2a robot |
//! | | the robot in SI | [`swimmer`] | [docs/model.md section 1](crate::model_doc#1-frames-and-signs) |
//! | physics | RFT drag of a tail | [`hydro::rft`] | paper Eq. 3 |
//! | | spheroid head resistances | [`hydro::spheroid`] | Chwang & Wu 1975 |
//! | | 6x6 resistance matrices | [`hydro::resistance`] | paper Eqs. 8-10 |
//! | | Timoshenko-Rayleigh tail, exact harmonic solution (bounded modes; Taylor series for small sperm numbers) | [`beam::harmonic`] | paper Eqs. 1, 6, 7 |
//! | | discrete elastica of the time-domain tails | [`beam::elastica`] | [docs/model.md section 5](crate::model_doc#5-the-time-domain-model) |
//! | | coil field: loops, coils, the four-coil driver, field sources, schedules | [`magnet`] | paper Eqs. 11-17, [docs/model.md section 3](crate::model_doc#3-magnetic-actuation) |
//! | | force-free steady-periodic swimmer | [`swim::steady`] | [docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model) |
//! | | time-domain (nonlinear, overdamped) swimmer, periodic state, strobe, schedules | [`swim::time_domain`] | [docs/model.md section 5](crate::model_doc#5-the-time-domain-model) |
//! | model | [`Model`]: the steady or time-domain model with its settings; prepared for a robot, one [`Point`] a frequency | [`model`] | |
//! | | the one reversal search: sign-change scan and refinement | [`model::reversal`] | [docs/model.md section 10](crate::model_doc#10-studies-reversal-search-calibration-uncertainty-design) |
//! | study | grids, parallel sweeps, reversal frequencies | [`study::sweep`] | Figure 2a |
//! | | speed and reversal frequency of one robot | [`study::predict`] | |
//! | | calibration: stderrs, identifiability, leave-one-out; its report | [`study::fit`], [`study::fit::render`] | |
//! | | Monte Carlo propagation of measurement spreads | [`study::uncertainty`] | |
//! | | inverse design: ratio for a reversal, steering pairs | [`study::design`] | |
//! | | measurements, the paper's model and ours side by side | [`study::compare`] | |
//! | | one robot in the time domain; indentation sets | [`study::simulate`], [`study::indentation`] | paper Eqs. 4-5 |
//! | run | whole, sharded, resumed and merged studies: [`JobSpec`], [`run()`], [`merge()`]; in memory: [`run::compute`]; a finished study's files and summary: [`run::finished`], [`run::merge_into`] | [`mod@run`] | |
//! | | the explorer's view: map, point, design, exports and the command that reproduces them | [`run::explore`] | |
//! | face | the explorer's server, `twotail serve` (feature `serve`) | `serve` | docs/explorer.md |
//! | data | the paper's measurements as files, typed readers | [`data::experiment`] | [docs/model.md section 7](crate::model_doc#7-measurements-in-the-paper) |
//! | | parameters by name, tail-length hypotheses, tables, Oliver-Pharr | [`data`] | |
//! | numerics | Rosenbrock integrator, Brent, Levenberg-Marquardt, random streams | [`numerics`] | Shampine & Reichelt 1997, Brent 1973, Moré 1978 |
//! | files | atomic writes, a study's files in memory ([`fs::Outputs`]) committed as one set, capped reads, output checks, CSV tables | [`fs`] | |
//! | | the valid ranges of the inputs | [`domain`] | |
//! | | pictures (drawing with the feature `plot`), a picture's bytes ([`plot::render`] with `plot`) | [`plot`] | |
//! | | progress reports; interrupting a long call, one call at a time ([`cancel::Token`]) | [`progress`], [`cancel`] | |
//! | | reference problems with known answers | [`mod@reference`] | |
//!
//! ## A whole study from Rust
//! ```
//! use twotail::run::sweep::SweepSpec;
//! use twotail::{JobSpec, Model, Outcome, Output, Robot, RunOptions, sweep::Grid};
//!
//! let ratios = Grid::list("ratio", vec![1.25, 1.5])?;
//! let freqs = Grid::range("frequency_hz", 1.0, 20.0, 20)?;
//! let spec = SweepSpec::new(Robot::default(), Model::steady(), &ratios, &freqs)?;
//! let parts = std::env::temp_dir().join(format!("twotail-doc-{}", std::process::id()));
//! // Sharded: RunOptions { shard: Shard::parse(..)?, .. }, then twotail::merge.
//! // refine_reversals: true also refines the reversals (out.reversals).
//! if let Outcome::Done(Output::Sweep(out), _manifest) = twotail::run(&JobSpec::Sweep(spec), &RunOptions::whole(parts))? {
//!     assert_eq!(out.sweep.points.len(), 40);
//! }
//! # Ok::<(), twotail::Error>(())
//! ```
//!
//! ## Example
//! ```
//! use twotail::{Robot, swim::{SteadyModel, SteadyParams}};
//!
//! let robot = Robot::default(); // the paper's Figure 2a robot, ratio 1.5
//! let model = SteadyModel::new(&robot.swimmer()?, SteadyParams::default())?;
//! let low = model.solve(2.0)?;  // long tail wins: swims toward +x
//! let high = model.solve(10.0)?; // short tail wins: swims back
//! assert!(low.velocity > 0.0 && high.velocity < 0.0);
//! println!("{:.3} um/s at 2 Hz, {:.3} um/s at 10 Hz", low.velocity * 1e6, high.velocity * 1e6);
//! # Ok::<(), twotail::Error>(())
//! ```
//!
//! ## What the model says, and what the paper says
//! The steady model, implemented as docs/model.md states it, gives reversal
//! frequencies that *fall* as the length ratio grows (5.86, 4.38, 3.51 and
//! 3.02 Hz for ratios 1.25, 1.5, 1.75 and 2 on the default robot), while the
//! paper's Figure 2a has them rising (3.2, 4.2, 6.4 Hz and none). The
//! time-domain model at the paper's +-45 degree swing agrees: even with
//! moments 100 times the default, which rock the head by about 0.7 rad, the
//! reversal frequencies still fall with the ratio and move by at most 5 %.
//! No parameter of either model is tuned to the figure; see the README.
//!
//! ## Features
//! `cli` (default) builds the `twotail` binary and pulls in clap, indicatif,
//! anyhow and plotters (through `plot`); `serve` (default) adds the
//! explorer, `twotail serve` (axum and tokio). With `default-features = false` the
//! library needs only nalgebra, num-complex, rayon, serde, serde_json, csv,
//! tempfile and thiserror.

#![warn(missing_docs)]
#![warn(clippy::too_many_lines)]

pub mod beam;
pub mod cancel;
pub mod data;
pub mod domain;
pub mod error;
pub mod fs;
pub mod hydro;
pub mod magnet;
pub mod model;
pub mod numerics;
pub mod plot;
pub mod progress;
pub mod reference;
pub mod robot;
pub mod run;
#[cfg(feature = "serve")]
pub mod serve;
pub mod study;
pub mod swim;
pub mod swimmer;

// The paths of the modules before they were grouped into `numerics`,
// `data` and `study`, kept so that code written against them still builds.
pub use data::{experiment, geometry, indent, parameter};
pub use fs::table;
pub use numerics::{lm, ode, random, roots, stats};
pub use study::{design, fit, predict, sweep, uncertainty};

/// Shards, parts folders and chunk files: [`run::parts`] (the old path).
pub use run::parts as shard;

/// The model document (`docs/model.md`): frames and signs, every equation
/// the crate implements with the paper's equation numbers, the paper's
/// misprints and the choices made where it is silent, and the known
/// disagreements with its figures.
#[doc = include_str!("../docs/model.md")]
pub mod model_doc {}

/// The README's code blocks, compiled and run as doc tests so they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

pub use beam::BeamModel;
pub use error::{Error, Result};
pub use model::{Model, Point, ReadyModel};
pub use predict::Predictor;
pub use progress::{Progress, Silent};
pub use robot::Robot;
pub use run::{JobSpec, MergeOptions, Outcome, Output, RunOptions, merge, run};
pub use swimmer::Swimmer;
