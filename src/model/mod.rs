//! The model abstraction: which model answers, with which settings, and one
//! way to ask it about a robot.
//!
//! A [`Model`] is either the steady-periodic (frequency-domain, linear in
//! the beat amplitude) model of [`crate::swim::steady`] or the time-domain
//! (geometrically nonlinear, overdamped) model of
//! [`crate::swim::time_domain`], each with its own settings and defaults. It
//! serialises (into run manifests), parses from its name (`steady`,
//! `nonlinear`, or `time-domain`), and is checked by [`Model::validate`].
//!
//! [`Model::prepare`] readies it for one robot; the [`ReadyModel`] model's
//! [`ReadyModel::point`] gives everything known at one frequency (a [`Point`]:
//! velocity, head amplitudes, per-tail thrusts, residual and the velocity
//! scale), and [`ReadyModel::velocity`] the mean velocity alone. Reversal
//! frequencies are searched with [`reversal`], one sign-change scan and one
//! refinement for every model and every study.

pub mod reversal;

use crate::beam::BeamModel;
use crate::error::{Error, Result, require_within};
use crate::hydro::Hydrodynamics;
use crate::numerics::roots::BrentParams;
use crate::robot::Robot;
use crate::swim::discrete::{DiscreteModel, Resolution};
use crate::swim::{SteadyModel, SteadyParams, SteadySolution, TailResponse};
use crate::swimmer::Swimmer;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Settings of the steady-periodic model ([`crate::swim::steady`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Steady {
    /// Beam theory of the tails. Default: Timoshenko-Rayleigh.
    pub beam: BeamModel,
    /// Hydrodynamics: resistive-force theory (the default, left out of
    /// serialised specs so that they keep their bytes) or the nonlocal
    /// interaction of every body ([`crate::swim::discrete`], at its default
    /// [`crate::swim::discrete::Resolution`]).
    #[serde(skip_serializing_if = "is_rft")]
    pub hydro: Hydrodynamics,
    /// Largest relative balance residual accepted from a solve, in
    /// `(0, 1e-2]`. Default `1e-8`.
    pub max_residual: f64,
    /// Relative tolerance of a refined reversal frequency, in
    /// `[1e-15, 1e-2]`. Default `1e-10`.
    pub refine_rel_tol: f64,
    /// `|U|` below this times the velocity scale counts as zero in the
    /// sign-change scan, in `[0, 1e-2]`. Default `1e-9`.
    pub zero_tolerance: f64,
}

impl Default for Steady {
    fn default() -> Self {
        Steady {
            beam: BeamModel::TimoshenkoRayleigh,
            hydro: Hydrodynamics::Rft,
            max_residual: SteadyParams::default().max_residual,
            refine_rel_tol: BrentParams::default().rel_tol,
            zero_tolerance: 1e-9,
        }
    }
}

fn is_rft(hydro: &Hydrodynamics) -> bool {
    *hydro == Hydrodynamics::Rft
}

/// Settings of the time-domain model ([`crate::swim::time_domain`]): the
/// tails' discretisation, the integrator's tolerance and the periodic-state
/// run. Its tails are Euler-Bernoulli (inextensible, no shear).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeDomain {
    /// Segments per tail, in `[2, 400]`. Default 32 (the mean velocity to
    /// about 0.1 %).
    pub segments: usize,
    /// Relative tolerance of the time integration, in `[1e-12, 1e-2]`.
    /// Default `1e-6`.
    pub rel_tol: f64,
    /// Relative error of the extrapolated period mean
    /// ([`crate::swim::time_domain::extrapolate`]) at which the motion counts
    /// as periodic, in `[1e-12, 0.1]`. Default `1e-4`.
    pub periodic_tolerance: f64,
    /// Fewest periods run, in `[1, max_periods]`. Default 5 (the
    /// extrapolation of the period means judges its error from five).
    pub min_periods: usize,
    /// Most periods run before giving up, in `[1, 100000]`. Default 400.
    pub max_periods: usize,
    /// Steps per period at least, in `[1, 100000]`. Default 64.
    pub min_steps_per_period: usize,
    /// Relative tolerance of a refined reversal frequency, in
    /// `[1e-15, 1e-2]`. Default `1e-4`, the periodic tolerance.
    pub refine_rel_tol: f64,
    /// As [`Steady::zero_tolerance`]. Default `1e-6`.
    pub zero_tolerance: f64,
}

impl TimeDomain {
    /// The periodic-state run's parameters at `frequency` (Hz), run until
    /// periodic.
    pub fn periodic(&self, frequency: f64) -> crate::swim::time_domain::PeriodicParams {
        let defaults = crate::swim::time_domain::PeriodicParams::default();
        crate::swim::time_domain::PeriodicParams {
            frequency,
            ode: crate::numerics::ode::OdeParams {
                rel_tol: self.rel_tol,
                ..defaults.ode
            },
            tolerance: self.periodic_tolerance,
            min_periods: self.min_periods,
            max_periods: self.max_periods,
            min_steps_per_period: self.min_steps_per_period,
            fixed_periods: None,
        }
    }
}

impl Default for TimeDomain {
    fn default() -> Self {
        let periodic = crate::swim::time_domain::PeriodicParams::default();
        TimeDomain {
            segments: crate::swim::time_domain::TimeDomainParams::default().segments,
            rel_tol: periodic.ode.rel_tol,
            periodic_tolerance: periodic.tolerance,
            min_periods: periodic.min_periods,
            max_periods: periodic.max_periods,
            min_steps_per_period: periodic.min_steps_per_period,
            refine_rel_tol: 1e-4,
            zero_tolerance: 1e-6,
        }
    }
}

/// Which model answers, with its settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Model {
    /// Frequency domain, linear in the beat amplitude: the paper's model.
    Steady(Steady),
    /// Time domain, geometrically nonlinear (named `nonlinear` in files,
    /// outputs and on the command line).
    #[serde(rename = "nonlinear")]
    TimeDomain(TimeDomain),
}

impl Default for Model {
    fn default() -> Self {
        Model::Steady(Steady::default())
    }
}

/// The two models as a face names them: `steady` and `nonlinear` (the
/// time-domain model, [`TimeDomain`]; the name its manifests and flags
/// keep).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ModelKind {
    /// Frequency domain, linear in the beat amplitude (the paper's model), about 2 us a point.
    #[default]
    Steady,
    /// Time domain, geometrically nonlinear (Euler-Bernoulli tails), about 20 ms a point.
    Nonlinear,
}

impl ModelKind {
    /// Its name, as [`Model::named`] takes it.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Steady => "steady",
            ModelKind::Nonlinear => "nonlinear",
        }
    }
}

impl Model {
    /// The steady model with its defaults.
    pub fn steady() -> Model {
        Model::Steady(Steady::default())
    }

    /// The drive frequencies the model accepts (Hz): the steady model's
    /// [`crate::domain::FREQUENCY_HZ`], the time-domain model's
    /// narrower [`crate::domain::TIME_DOMAIN_FREQUENCY_HZ`].
    pub fn frequency_domain(&self) -> crate::domain::Domain {
        match self {
            Model::Steady(_) => crate::domain::FREQUENCY_HZ,
            Model::TimeDomain(_) => crate::domain::TIME_DOMAIN_FREQUENCY_HZ,
        }
    }

    /// The time-domain model with its defaults.
    pub fn time_domain() -> Model {
        Model::TimeDomain(TimeDomain::default())
    }

    /// The model named `name` (`steady` or `nonlinear`) with its own
    /// settings, each defaulting to the model's: the steady model's `beam`
    /// theory and `hydro`dynamics, the time-domain model's `segments` per
    /// tail. A setting the
    /// model does not take is refused, naming it, as is an unknown name or
    /// a setting out of range.
    pub fn named(
        name: &str,
        beam: Option<BeamModel>,
        hydro: Option<Hydrodynamics>,
        segments: Option<usize>,
    ) -> Result<Model> {
        let refuse = |setting: &str, why: &str| Error::InvalidInput {
            name: setting.into(),
            message: why.into(),
        };
        let model = match name {
            "steady" => {
                if segments.is_some() {
                    return Err(refuse(
                        "segments",
                        "applies to the time-domain model (model nonlinear) only",
                    ));
                }
                Model::Steady(Steady {
                    beam: beam.unwrap_or_default(),
                    hydro: hydro.unwrap_or_default(),
                    ..Steady::default()
                })
            }
            "nonlinear" => {
                if beam == Some(BeamModel::TimoshenkoRayleigh) {
                    return Err(refuse(
                        "beam",
                        "the time-domain model's tails are euler-bernoulli; timoshenko-rayleigh needs model steady",
                    ));
                }
                if hydro == Some(Hydrodynamics::Nonlocal) {
                    return Err(refuse(
                        "hydro",
                        "the time-domain model has resistive-force theory only (a nonlocal mobility would be refactorised at every step); nonlocal needs model steady",
                    ));
                }
                let d = TimeDomain::default();
                Model::TimeDomain(TimeDomain {
                    segments: segments.unwrap_or(d.segments),
                    ..d
                })
            }
            other => {
                return Err(refuse(
                    "model",
                    &format!("'{other}' is not a model: expected steady or nonlinear"),
                ));
            }
        };
        model.validate()?;
        Ok(model)
    }

    /// The name in files, outputs and on the command line: `steady` or
    /// `nonlinear`.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Steady(_) => "steady",
            Model::TimeDomain(_) => "nonlinear",
        }
    }

    /// The name a comparison of models labels it by: [`Model::name`], or
    /// `nonlocal` for the steady model with nonlocal hydrodynamics (as
    /// `FromStr` takes it).
    pub fn label(&self) -> &'static str {
        if self.is_nonlocal() {
            "nonlocal"
        } else {
            self.name()
        }
    }

    /// True for the steady model.
    pub fn is_steady(&self) -> bool {
        matches!(self, Model::Steady(_))
    }

    /// The hydrodynamics (the time-domain model's is resistive-force
    /// theory).
    pub fn hydro(&self) -> Hydrodynamics {
        match self {
            Model::Steady(s) => s.hydro,
            Model::TimeDomain(_) => Hydrodynamics::Rft,
        }
    }

    /// True for the steady model with nonlocal hydrodynamics: a
    /// finite-element solve per point and an assembly per robot.
    pub fn is_nonlocal(&self) -> bool {
        self.hydro() == Hydrodynamics::Nonlocal
    }

    /// The beam theory of the tails (the time-domain tails are
    /// Euler-Bernoulli).
    pub fn beam(&self) -> BeamModel {
        match self {
            Model::Steady(s) => s.beam,
            Model::TimeDomain(_) => BeamModel::EulerBernoulli,
        }
    }

    /// One line for tables: `steady model, timoshenko-rayleigh beams` (and
    /// `, nonlocal hydrodynamics`) or `time-domain model, 32 segments per
    /// tail`.
    pub fn describe(&self) -> String {
        match self {
            Model::Steady(s) if s.hydro == Hydrodynamics::Nonlocal => {
                format!("steady model, {} beams, nonlocal hydrodynamics", s.beam)
            }
            Model::Steady(s) => format!("steady model, {} beams", s.beam),
            Model::TimeDomain(t) => {
                format!("time-domain model, {} segments per tail", t.segments)
            }
        }
    }

    /// Checks every setting; the error names the setting, its value and
    /// the valid range.
    pub fn validate(&self) -> Result<()> {
        match self {
            Model::Steady(s) => {
                require_within("max_residual", s.max_residual, 0.0, 1e-2, "(0, 1e-2]")?;
                refinement_valid(s.refine_rel_tol, s.zero_tolerance)
            }
            Model::TimeDomain(t) => {
                let params = crate::swim::time_domain::TimeDomainParams {
                    segments: t.segments,
                };
                params.validate()?;
                t.periodic(1.0).validate()?;
                refinement_valid(t.refine_rel_tol, t.zero_tolerance)
            }
        }
    }

    /// The reversal refinement: Brent's method to the model's tolerance.
    pub fn refinement(&self) -> BrentParams {
        let rel_tol = match self {
            Model::Steady(s) => s.refine_rel_tol,
            Model::TimeDomain(t) => t.refine_rel_tol,
        };
        BrentParams {
            rel_tol,
            ..BrentParams::default()
        }
    }

    /// `|U|` below this times the velocity scale counts as zero.
    pub fn zero_tolerance(&self) -> f64 {
        match self {
            Model::Steady(s) => s.zero_tolerance,
            Model::TimeDomain(t) => t.zero_tolerance,
        }
    }

    /// Typical relative accuracy of the model's answers (it sets the
    /// finite-difference steps of a fit): the refinement tolerance of the
    /// steady model, the larger of the periodic and refinement tolerances
    /// of the time-domain one.
    pub fn relative_accuracy(&self) -> f64 {
        match self {
            Model::Steady(s) => s.refine_rel_tol,
            Model::TimeDomain(t) => t.periodic_tolerance.max(t.refine_rel_tol),
        }
    }

    /// Rough cost of one point on one core (s): about 2 us steady, 0.2 ms
    /// steady with nonlocal hydrodynamics (0.18 ms measured, besides about
    /// 0.11 s per robot for the assembly), 0.65 ms per tail segment
    /// time-domain (21 ms at the default 32), as measured on the 2-core test
    /// machine over 1-20 Hz (16, 32 and 64 segments: 11, 21 and 38 ms a
    /// point). For warnings and the size limit's message.
    pub fn seconds_per_point(&self) -> f64 {
        match self {
            Model::Steady(s) if s.hydro == Hydrodynamics::Nonlocal => 2e-4,
            Model::Steady(_) => 2e-6,
            Model::TimeDomain(t) => 6.5e-4 * t.segments as f64,
        }
    }

    /// Roughly how long `points` points of this model take on `threads`
    /// threads ([`Model::seconds_per_point`]), as a face says it: the time
    /// (`41 s`, `3 min`) and the threads (`2 threads`, `1 thread`).
    pub fn rough_time(&self, points: usize, threads: usize) -> (String, String) {
        let seconds = points as f64 * self.seconds_per_point() / threads.max(1) as f64;
        let time = if seconds < 90.0 {
            format!("{:.0} s", seconds.max(1.0))
        } else {
            format!("{:.0} min", seconds / 60.0)
        };
        let on = match threads {
            1 => "1 thread".to_string(),
            n => format!("{n} threads"),
        };
        (time, on)
    }

    /// A warning before `points` time-domain points (more than 200 of
    /// them) or nonlocal points (more than 500,000) on `threads` threads,
    /// with a rough time estimate.
    pub fn warning(&self, points: usize, threads: usize) -> Option<String> {
        let (kind, digits) = match self {
            Model::TimeDomain(_) if points > 200 => ("time-domain", 2),
            Model::Steady(s) if s.hydro == Hydrodynamics::Nonlocal && points > 500_000 => {
                ("nonlocal", 4)
            }
            _ => return None,
        };
        let s = self.seconds_per_point();
        let (time, on) = self.rough_time(points, threads);
        Some(format!(
            "{points} {kind} points take roughly {time} on {on} (about {s:.digits$} s a point each); a coarser --ratio/--freq grid is quicker"
        ))
    }

    /// The steady model that seeds the time-domain one (Euler-Bernoulli
    /// tails, default tolerances); the steady model itself otherwise.
    pub fn linear_seed(&self) -> Model {
        match self {
            Model::Steady(_) => *self,
            Model::TimeDomain(_) => Model::Steady(Steady {
                beam: BeamModel::EulerBernoulli,
                ..Steady::default()
            }),
        }
    }

    /// Readies the model for `robot` (validated first): drag coefficients,
    /// sections and the steady start of the time-domain runs.
    pub fn prepare(&self, robot: &Robot) -> Result<ReadyModel> {
        self.validate()?;
        let swimmer = robot.swimmer()?;
        let (params, time_domain) = match self {
            Model::Steady(s) => (
                SteadyParams {
                    beam: s.beam,
                    max_residual: s.max_residual,
                },
                None,
            ),
            Model::TimeDomain(t) => (seed_params(), Some((swimmer, *t))),
        };
        let nonlocal = match self {
            Model::Steady(s) if s.hydro == Hydrodynamics::Nonlocal => Some(Box::new(
                DiscreteModel::nonlocal(&swimmer, s.beam, &Resolution::default())?,
            )),
            _ => None,
        };
        Ok(ReadyModel {
            ratio: robot.tails.ratio,
            steady: SteadyModel::new(&swimmer, params)?,
            time_domain,
            nonlocal,
        })
    }
}

/// The steady parameters of the time-domain model's start and seeds.
fn seed_params() -> SteadyParams {
    SteadyParams {
        beam: BeamModel::EulerBernoulli,
        ..SteadyParams::default()
    }
}

fn refinement_valid(rel_tol: f64, zero_tolerance: f64) -> Result<()> {
    require_within("refine_rel_tol", rel_tol, 1e-15, 1e-2, "[1e-15, 1e-2]")?;
    require_within("zero_tolerance", zero_tolerance, 0.0, 1e-2, "[0, 1e-2]")
}

impl fmt::Display for Model {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Model {
    type Err = Error;
    /// `steady`, `nonlinear` (also `time-domain`) or `nonlocal` (the steady
    /// model with nonlocal hydrodynamics), with default settings.
    fn from_str(s: &str) -> Result<Model> {
        match s.trim() {
            "steady" => Ok(Model::steady()),
            "nonlocal" => Ok(Model::Steady(Steady {
                hydro: Hydrodynamics::Nonlocal,
                ..Steady::default()
            })),
            "nonlinear" | "time-domain" => Ok(Model::time_domain()),
            other => Err(Error::InvalidInput {
                name: "model".into(),
                message: format!("unknown model '{other}': expected steady, nonlinear or nonlocal"),
            }),
        }
    }
}

/// Everything a model gives at one (ratio, frequency), in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Length ratio `l_B / l_A`.
    pub ratio: f64,
    /// Drive frequency (Hz).
    pub frequency: f64,
    /// Mean velocity (m/s), positive toward +x (long tail pushing).
    pub velocity: f64,
    /// Head angle amplitude `|theta|` (rad).
    pub head_angle_amplitude: f64,
    /// Head lateral amplitude `|Y_h|` (m).
    pub head_lateral_amplitude: f64,
    /// Mean x force on the short tail A (N).
    pub thrust_short: f64,
    /// Mean x force on the long tail B (N).
    pub thrust_long: f64,
    /// Mean x force on the head (N).
    pub thrust_head: f64,
    /// Sperm number of the short tail.
    pub sperm_short: f64,
    /// Sperm number of the long tail.
    pub sperm_long: f64,
    /// Relative residual of the balances.
    pub balance_residual: f64,
    /// The velocity one tail alone would give, against which `velocity` is
    /// judged zero: [`velocity_scale`].
    pub velocity_scale: f64,
    /// Estimated error of `velocity` against the exactly periodic state
    /// (m/s, >= 0): 0 for the steady model, which solves for the periodic
    /// state itself; the time-domain run's own estimate
    /// ([`crate::swim::time_domain::PeriodicResult::periodic_error`]).
    pub periodic_error: f64,
}

/// `(|F_A| + |F_B| + |F_h|) / xi` (m/s): the mean thrusts over the axial
/// drag of the whole robot, `xi = xi_par + zeta_t,A l_A + zeta_t,B l_B`
/// (the denominator of the mean speed, [docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)). A velocity
/// below a small fraction of it is round-off, not a direction.
pub fn velocity_scale(thrusts: [f64; 3], axial_drag: f64) -> f64 {
    (thrusts[0].abs() + thrusts[1].abs() + thrusts[2].abs()) / axial_drag
}

/// A model readied for one robot: see [`Model::prepare`].
#[derive(Debug, Clone)]
pub struct ReadyModel {
    ratio: f64,
    /// The steady model, or the time-domain model's steady
    /// (Euler-Bernoulli) start.
    steady: SteadyModel,
    /// The robot in SI and the settings of the time-domain model.
    time_domain: Option<(Swimmer, TimeDomain)>,
    /// The steady model with nonlocal hydrodynamics (its sperm numbers and
    /// checks are the steady model's).
    nonlocal: Option<Box<DiscreteModel>>,
}

impl ReadyModel {
    /// The robot's length ratio.
    pub fn ratio(&self) -> f64 {
        self.ratio
    }

    /// The mean velocity (m/s) at `frequency` (Hz).
    pub fn velocity(&self, frequency: f64) -> Result<f64> {
        match (&self.time_domain, &self.nonlocal) {
            (None, None) => Ok(self.steady.solve_with(frequency, &[None, None])?.velocity),
            _ => Ok(self.point(frequency)?.velocity),
        }
    }

    /// Everything known at `frequency` (Hz); an error if a value is not
    /// finite.
    pub fn point(&self, frequency: f64) -> Result<Point> {
        self.point_with(frequency, &[None, None])
    }

    /// [`ReadyModel::point`] without the finiteness check (the reversal scan
    /// checks the velocity itself).
    pub(crate) fn point_unchecked(&self, frequency: f64) -> Result<Point> {
        self.solved(frequency, &[None, None])
    }

    /// [`ReadyModel::point`] reusing the steady model's tail responses
    /// `known` ([`SteadyModel::solve_with`]; the time-domain model does not
    /// use them): the same point, bit for bit, and the same check.
    pub(crate) fn point_with(
        &self,
        frequency: f64,
        known: &[Option<TailResponse>; 2],
    ) -> Result<Point> {
        let p = self.solved(frequency, known)?;
        check_finite(&p, self.time_domain.is_none())?;
        Ok(p)
    }

    /// The steady point at `frequency` (Hz) with every tail in the modal
    /// basis ([`SteadyModel::solve_modal`]), if this is the steady model
    /// and every tail's sperm number there is at least
    /// [`crate::swim::steady::MODAL_SPERM_NUMBER`]; unchecked.
    pub(crate) fn modal_point(&self, frequency: f64) -> Option<Point> {
        if self.time_domain.is_some() || self.nonlocal.is_some() {
            return None;
        }
        let s = self.steady.solve_modal(frequency).ok()??;
        Some(steady_point(self.ratio, &s))
    }

    /// True if a sample of [`crate::model::reversal::scan_point`] at
    /// `frequency` (Hz) is the full solve's own, bit for bit: always with
    /// the time-domain model, and with the steady one where no tail takes
    /// the Taylor-series path.
    pub(crate) fn scan_sample_is_full(&self, frequency: f64) -> bool {
        self.time_domain.is_some() || self.nonlocal.is_some() || self.steady.all_modal(frequency)
    }

    /// The point at `frequency` (Hz), unchecked, reusing `known`.
    fn solved(&self, frequency: f64, known: &[Option<TailResponse>; 2]) -> Result<Point> {
        if let Some(model) = &self.nonlocal {
            return self.nonlocal_point(model, frequency);
        }
        match &self.time_domain {
            None => Ok(steady_point(
                self.ratio,
                &self.steady.solve_with(frequency, known)?,
            )),
            Some((sw, t)) => time_domain::point(sw, &self.steady, t, self.ratio, frequency),
        }
    }

    /// The nonlocal steady point at `frequency` (Hz), with the steady
    /// model's frequency and sperm-number checks and its residual bound.
    fn nonlocal_point(&self, model: &DiscreteModel, frequency: f64) -> Result<Point> {
        let sperm = self.steady.checked_sperm_numbers(frequency)?;
        let mut s = model.solve(frequency)?;
        s.sperm_numbers = sperm;
        let bound = self.steady.params().max_residual;
        if s.balance_residual.is_nan() || s.balance_residual > bound {
            return Err(Error::Numerical {
                what: format!("the nonlocal finite-element balance at {frequency} Hz"),
                residual: s.balance_residual,
                tolerance: bound,
            });
        }
        Ok(steady_point(self.ratio, &s))
    }

    /// Which tails (A, B) every model of `models` shares, in the steady
    /// model ([`SteadyModel::same_tail`]): none for fewer than two models or
    /// for the time-domain model.
    pub(crate) fn shared_tails(models: &[ReadyModel]) -> [bool; 2] {
        let first = models
            .first()
            .filter(|m| m.time_domain.is_none() && m.nonlocal.is_none());
        std::array::from_fn(|k| {
            first.is_some_and(|f| {
                models.len() > 1 && models.iter().all(|m| m.steady.same_tail(&f.steady, k))
            })
        })
    }

    /// The responses at `frequency` (Hz) of this model's tails marked in
    /// `tails` ([`ReadyModel::shared_tails`]), for
    /// [`ReadyModel::point_with`] of every model that shares them.
    pub(crate) fn tail_responses(
        &self,
        tails: [bool; 2],
        frequency: f64,
    ) -> [Option<TailResponse>; 2] {
        std::array::from_fn(|k| {
            tails[k]
                .then(|| self.steady.tail_response(k, frequency))
                .flatten()
        })
    }
}

/// The steady solution as a [`Point`].
fn steady_point(ratio: f64, s: &SteadySolution) -> Point {
    Point {
        ratio,
        frequency: s.frequency,
        velocity: s.velocity,
        head_angle_amplitude: s.head_angle.norm(),
        head_lateral_amplitude: s.head_lateral.norm(),
        thrust_short: s.thrust_a,
        thrust_long: s.thrust_b,
        thrust_head: s.thrust_head,
        sperm_short: s.sperm_numbers[0],
        sperm_long: s.sperm_numbers[1],
        balance_residual: s.balance_residual,
        velocity_scale: velocity_scale([s.thrust_a, s.thrust_b, s.thrust_head], s.axial_drag),
        periodic_error: 0.0,
    }
}

/// Fails with [`Error::NonFinite`] if a value of `p` that reaches the
/// outputs is not finite.
fn check_finite(p: &Point, steady: bool) -> Result<()> {
    let thrust = p.thrust_short + p.thrust_long + p.thrust_head;
    let fields: &[(&str, f64)] = if steady {
        &[
            ("velocity", p.velocity),
            ("head angle amplitude", p.head_angle_amplitude),
            ("head lateral amplitude", p.head_lateral_amplitude),
            ("thrust", thrust),
            ("balance residual", p.balance_residual),
        ]
    } else {
        &[
            ("velocity", p.velocity),
            ("thrust", thrust),
            ("balance residual", p.balance_residual),
            ("periodic error", p.periodic_error),
        ]
    };
    for &(name, v) in fields {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                quantity: name.into(),
                context: format!(
                    "ratio {}, {} Hz{}",
                    p.ratio,
                    p.frequency,
                    if steady { "" } else { " (time domain)" }
                ),
            });
        }
    }
    Ok(())
}

mod time_domain {
    //! One point of the time-domain model with the ideal drive.
    use super::{Point, TimeDomain, velocity_scale};
    use crate::error::Result;
    use crate::magnet::{DriveSignal, IdealField};
    use crate::swim::SteadyModel;
    use crate::swim::time_domain::{
        TimeDomainModel, TimeDomainParams, periodic_state, start_from_steady,
    };
    use crate::swimmer::Swimmer;

    /// The time-domain model at one point, with the ideal drive: heading
    /// along the mean field (+y), started from the steady (Euler-Bernoulli)
    /// shape `linear`, run to its periodic state ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).
    pub(super) fn point(
        sw: &Swimmer,
        linear: &SteadyModel,
        t: &TimeDomain,
        ratio: f64,
        frequency: f64,
    ) -> Result<Point> {
        let lin = linear.solve(frequency)?;
        let source = IdealField {
            magnitude: sw.field,
            signal: DriveSignal {
                frequency,
                swing: sw.swing,
                heading: 0.0,
            },
        };
        let params = TimeDomainParams {
            segments: t.segments,
        };
        let model = TimeDomainModel::new(sw, params, &source)?;
        let heading = std::f64::consts::FRAC_PI_2;
        let start = start_from_steady(&model, &lin, heading);
        let r = periodic_state(&model, start, heading, &t.periodic(frequency))?;
        let e = nalgebra::Vector2::new(heading.cos(), heading.sin());
        let ([fa, fb, fh], residual) = model.mean_loads(&r.last_period, r.mean_velocity, e)?;
        Ok(Point {
            ratio,
            frequency,
            velocity: r.mean_velocity,
            head_angle_amplitude: r.head_angle_amplitude,
            head_lateral_amplitude: r.head_lateral_amplitude,
            thrust_short: fa,
            thrust_long: fb,
            thrust_head: fh,
            sperm_short: lin.sperm_numbers[0],
            sperm_long: lin.sperm_numbers[1],
            balance_residual: residual,
            velocity_scale: velocity_scale([fa, fb, fh], linear.axial_drag()),
            periodic_error: r.periodic_error,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_print_and_serialise() {
        for (text, name) in [
            ("steady", "steady"),
            ("nonlinear", "nonlinear"),
            ("time-domain", "nonlinear"),
        ] {
            let m: Model = text.parse().unwrap();
            assert_eq!(m.to_string(), name);
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(serde_json::from_str::<Model>(&json).unwrap(), m);
        }
        assert!("linear".parse::<Model>().is_err());
        let json = r#"{"kind":"nonlinear","segments":20}"#;
        let m: Model = serde_json::from_str(json).unwrap();
        assert_eq!(
            m,
            Model::TimeDomain(TimeDomain {
                segments: 20,
                ..TimeDomain::default()
            })
        );
        assert!(serde_json::from_str::<Model>(r#"{"kind":"steady","segments":20}"#).is_err());
    }

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        let bad = [
            (
                Model::TimeDomain(TimeDomain {
                    segments: 1,
                    ..TimeDomain::default()
                }),
                "segments",
            ),
            (
                Model::TimeDomain(TimeDomain {
                    min_periods: 500,
                    ..TimeDomain::default()
                }),
                "min_periods",
            ),
            (
                Model::Steady(Steady {
                    zero_tolerance: f64::NAN,
                    ..Steady::default()
                }),
                "zero_tolerance",
            ),
        ];
        for (m, name) in bad {
            let e = m.validate().unwrap_err();
            assert!(
                matches!(&e, Error::InvalidParameter { name: n, .. } if n == name),
                "{e}"
            );
        }
        Model::steady().validate().unwrap();
        Model::time_domain().validate().unwrap();
    }

    #[test]
    fn the_hydrodynamics_is_a_steady_setting_left_out_when_default() {
        let rft = serde_json::to_string(&Model::steady()).unwrap();
        assert!(!rft.contains("hydro"), "{rft}");
        let nonlocal = Model::named("steady", None, Some(Hydrodynamics::Nonlocal), None).unwrap();
        let json = serde_json::to_string(&nonlocal).unwrap();
        assert!(json.contains(r#""hydro":"nonlocal""#), "{json}");
        assert_eq!(serde_json::from_str::<Model>(&json).unwrap(), nonlocal);
        assert!(nonlocal.is_nonlocal() && nonlocal.describe().contains("nonlocal"));
        assert_eq!("nonlocal".parse::<Model>().unwrap(), nonlocal);
        assert_eq!(
            (nonlocal.label(), Model::steady().label()),
            ("nonlocal", "steady")
        );
        let refused = Model::named("nonlinear", None, Some(Hydrodynamics::Nonlocal), None);
        assert!(
            matches!(&refused, Err(Error::InvalidInput { name, .. }) if name == "hydro"),
            "{refused:?}"
        );
        assert!(
            serde_json::from_str::<Model>(r#"{"kind":"nonlinear","hydro":"nonlocal"}"#).is_err()
        );
    }

    #[test]
    fn the_velocity_scale_bounds_the_velocity() {
        // U = (F_A + F_B + F_h) / xi can never exceed the scale.
        let robot = Robot::default();
        let p = Model::steady().prepare(&robot).unwrap().point(3.0).unwrap();
        assert!(p.velocity.abs() <= p.velocity_scale * (1.0 + 1e-12));
        assert!(p.velocity_scale > 0.0);
    }
}
