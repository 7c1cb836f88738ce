//! The periodic steady state of the time-domain model: whole drive periods
//! from a start until the mean velocity stops changing, a start close to
//! that state from the steady model, and the strobe of one more period.

use super::TransientModel;
use crate::error::{Error, Result};
use crate::ode::{Integrator, OdeInfo, OdeParams};
use nalgebra::{DVector, Vector2};

/// Parameters of [`periodic_state`].
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicParams {
    /// Drive frequency (Hz).
    pub frequency: f64,
    /// The integrator's tolerances; the absolute tolerances default to
    /// `rel_tol` times the robot's length (positions) and 1 rad (angles).
    pub ode: OdeParams,
    /// Relative change of the mean velocity between consecutive periods at
    /// which the motion counts as periodic. Default `1e-4`.
    pub tolerance: f64,
    /// Fewest periods run. Default 3.
    pub min_periods: usize,
    /// Most periods run before giving up. Default 400.
    pub max_periods: usize,
    /// Steps per period at least (the head angle amplitude is read at step
    /// ends). Default 64.
    pub min_steps_per_period: usize,
    /// Run exactly this many periods and report the last, converged or not.
    /// Default `None`: run until periodic.
    pub fixed_periods: Option<usize>,
}

impl PeriodicParams {
    /// Checks the frequency (in `(0, 1e6]` Hz), the integrator's
    /// tolerances, the periodic tolerance (in `[1e-12, 0.1]`), the period
    /// counts (`1 <= min_periods <= max_periods <= 100000`, a fixed count
    /// in `[1, 100000]`) and the steps per period (in `[1, 100000]`).
    pub fn validate(&self) -> Result<()> {
        use crate::error::{require_count, require_within};
        require_within("frequency_hz", self.frequency, 0.0, 1e6, "(0, 1e6]")?;
        self.ode.validate()?;
        require_within(
            "periodic_tolerance",
            self.tolerance,
            1e-12,
            0.1,
            "[1e-12, 0.1]",
        )?;
        require_count("max_periods", self.max_periods, 1, 100_000)?;
        require_count("min_periods", self.min_periods, 1, self.max_periods)?;
        require_count(
            "min_steps_per_period",
            self.min_steps_per_period,
            1,
            100_000,
        )?;
        if let Some(n) = self.fixed_periods {
            require_count("periods", n, 1, 100_000)?;
        }
        Ok(())
    }
}

impl Default for PeriodicParams {
    fn default() -> Self {
        PeriodicParams {
            frequency: 1.0,
            ode: OdeParams::default(),
            tolerance: 1e-4,
            min_periods: 3,
            max_periods: 400,
            min_steps_per_period: 64,
            fixed_periods: None,
        }
    }
}

/// The periodic steady state of the time-domain model.
#[derive(Debug, Clone)]
pub struct PeriodicResult {
    /// Mean velocity over the last period along the mean heading (m/s),
    /// positive toward the body's +x (the long tail pushing).
    pub mean_velocity: f64,
    /// Half the peak-to-peak head angle over the last period (rad).
    pub head_angle_amplitude: f64,
    /// Periods run.
    pub periods: usize,
    /// Mean velocity of every period run (m/s).
    pub period_velocities: Vec<f64>,
    /// Estimated error of `mean_velocity` against the exactly periodic
    /// state (m/s, >= 0).
    pub periodic_error: f64,
    /// Integrator statistics over the whole run.
    pub info: OdeInfo,
    /// The state at the end.
    pub state: DVector<f64>,
    /// Half the peak-to-peak lateral excursion of the head centre over the
    /// last period (m).
    pub head_lateral_amplitude: f64,
    /// The `(t, q)` of every accepted step of the last period, its start
    /// included.
    pub last_period: Vec<(f64, DVector<f64>)>,
}

/// Runs `model` from `q0` (with mean heading `heading`, the angle of the
/// body's +x axis from the lab x axis) until the mean velocity over whole
/// periods has converged.
pub fn periodic_state(
    model: &TransientModel<'_>,
    q0: DVector<f64>,
    heading: f64,
    params: &PeriodicParams,
) -> Result<PeriodicResult> {
    periodic_state_observed(model, q0, heading, params, &mut |_, _| {})
}

/// [`periodic_state`], calling `observe(t, q)` after every accepted step.
pub fn periodic_state_observed(
    model: &TransientModel<'_>,
    q0: DVector<f64>,
    heading: f64,
    params: &PeriodicParams,
    observe: &mut dyn FnMut(f64, &DVector<f64>),
) -> Result<PeriodicResult> {
    params.validate()?;
    let period = 1.0 / params.frequency;
    let cap = period / params.min_steps_per_period.max(1) as f64;
    let ode = super::schedule::capped(&model.tolerances(&params.ode), cap);
    let mut run = PeriodicRun {
        integrator: Integrator::new(model, ode),
        q: q0,
        e: Vector2::new(heading.cos(), heading.sin()),
        period,
        velocities: Vec::new(),
    };
    let max_periods = params.fixed_periods.unwrap_or(params.max_periods);
    if max_periods == 0 {
        return Err(Error::invalid("periods", 0.0, "a whole number >= 1"));
    }
    let mut amplitude = 0.0;
    for p in 0..max_periods {
        let trace = run.period(p, observe)?;
        amplitude = trace.angle_amplitude();
        let n = run.velocities.len();
        if params.fixed_periods == Some(n)
            || (params.fixed_periods.is_none()
                && n >= params.min_periods.max(2)
                && run.settled(&trace, params))
        {
            return Ok(run.finish(trace));
        }
    }
    let velocities = &run.velocities;
    let n = velocities.len();
    Err(Error::Numerical {
        what: format!(
            "periodic steady state not reached in {} periods (last mean velocities {:e}, {:e} m/s; head amplitude {amplitude:e} rad)",
            max_periods,
            velocities[n.saturating_sub(2)],
            velocities[n - 1]
        ),
        residual: (velocities[n - 1] - velocities[n.saturating_sub(2)]).abs(),
        tolerance: params.tolerance,
    })
}

/// A periodic run in progress: the integrator, the state and the mean
/// velocity of every period so far.
struct PeriodicRun<'m, 'a> {
    integrator: Integrator<'m, TransientModel<'a>>,
    q: DVector<f64>,
    /// The unit mean heading.
    e: Vector2<f64>,
    /// The drive period (s).
    period: f64,
    velocities: Vec<f64>,
}

/// What the accepted steps of one period show: every sample, and the
/// ranges of the head angle and of the head centre's lateral position.
struct PeriodTrace {
    samples: Vec<(f64, DVector<f64>)>,
    /// Lowest and highest head angle (rad).
    angle: (f64, f64),
    /// Lowest and highest lateral position, across the heading (m).
    lateral: (f64, f64),
}

impl PeriodTrace {
    /// Half the peak-to-peak head angle (rad).
    fn angle_amplitude(&self) -> f64 {
        0.5 * (self.angle.1 - self.angle.0)
    }

    /// Half the peak-to-peak lateral position (m).
    fn lateral_amplitude(&self) -> f64 {
        0.5 * (self.lateral.1 - self.lateral.0)
    }
}

impl PeriodicRun<'_, '_> {
    /// Integrates period `p`, calling `observe` after every step, and
    /// records its mean velocity along the heading.
    fn period(
        &mut self,
        p: usize,
        observe: &mut dyn FnMut(f64, &DVector<f64>),
    ) -> Result<PeriodTrace> {
        let (period, e) = (self.period, self.e);
        let q = &mut self.q;
        let start = Vector2::new(q[0], q[1]);
        let (t0, t1) = (p as f64 * period, (p + 1) as f64 * period);
        let mut trace = PeriodTrace {
            samples: vec![(t0, q.clone())],
            angle: (q[2], q[2]),
            lateral: (f64::INFINITY, f64::NEG_INFINITY),
        };
        let normal = Vector2::new(-e.y, e.x);
        self.integrator.integrate((t0, t1), q, |t, y| {
            observe(t, y);
            trace.samples.push((t, y.clone()));
            trace.angle = (trace.angle.0.min(y[2]), trace.angle.1.max(y[2]));
            let lateral = Vector2::new(y[0], y[1]).dot(&normal);
            trace.lateral = (trace.lateral.0.min(lateral), trace.lateral.1.max(lateral));
        })?;
        let u = (Vector2::new(q[0], q[1]) - start).dot(&e) / period;
        if !u.is_finite() {
            return Err(Error::NonFinite {
                quantity: "mean velocity".into(),
                context: format!("period {p}"),
            });
        }
        self.velocities.push(u);
        Ok(trace)
    }

    /// True if the last two periods' mean velocities differ by at most
    /// `params.tolerance` of the velocity scale.
    fn settled(&self, trace: &PeriodTrace, params: &PeriodicParams) -> bool {
        let velocities = &self.velocities;
        let n = velocities.len();
        let change = (velocities[n - 1] - velocities[n - 2]).abs();
        // Near a reversal, or for identical tails, U itself is ~0: judge
        // it against the speed of the beat, the head's lateral speed
        // and the rocking of a half-length arm.
        let w = 2.0 * std::f64::consts::PI * params.frequency;
        let length = self.integrator.system.length();
        let beat = w * (trace.lateral_amplitude() + trace.angle_amplitude() * 0.5 * length);
        let scale = velocities[n - 1].abs().max(1e-3 * beat);
        change <= params.tolerance * scale
    }

    /// The result, the last period being `trace`.
    fn finish(self, trace: PeriodTrace) -> PeriodicResult {
        let n = self.velocities.len();
        PeriodicResult {
            mean_velocity: self.velocities[n - 1],
            periodic_error: if n >= 2 {
                (self.velocities[n - 1] - self.velocities[n - 2]).abs()
            } else {
                0.0
            },
            head_angle_amplitude: trace.angle_amplitude(),
            periods: self.velocities.len(),
            head_lateral_amplitude: trace.lateral_amplitude(),
            period_velocities: self.velocities,
            info: self.integrator.info,
            state: self.q,
            last_period: trace.samples,
        }
    }
}

/// A starting state close to the periodic one: the steady model's
/// first-harmonic shape at `t = 0`, laid along `heading`.
///
/// The ideal field's angle from the body axis is `-swing cos(2 pi f t)`
/// (the field's direction is measured from +y, [docs/model.md section 3](crate::model_doc#3-magnetic-actuation)), the
/// steady model's `+swing cos(2 pi f t)`: the linear response is the
/// steady one negated. Starting there rather than straight removes most of
/// the slow rotational transient (its time scale, the rotational drag over
/// `m B0`, is seconds).
pub fn start_from_steady(
    model: &TransientModel<'_>,
    steady: &crate::swim::SteadySolution,
    heading: f64,
) -> DVector<f64> {
    let mut q = model.straight(heading);
    let n = Vector2::new(-heading.sin(), heading.cos());
    let lateral = -steady.head_lateral.re;
    q[0] = n.x * lateral;
    q[1] = n.y * lateral;
    q[2] = heading - steady.head_angle.re;
    let a = model.swimmer.head.semi_major;
    for tg in &model.tails {
        let shape = if tg.sigma > 0.0 {
            &steady.shape_a
        } else {
            &steady.shape_b
        };
        let Some(shape) = shape else { continue };
        let ds = tg.elastica.segment;
        for k in 0..tg.elastica.segments {
            let x = tg.sigma * (a + (k as f64 + 0.5) * ds);
            q[tg.offset + k] = heading - shape.slope(x).re;
        }
    }
    q
}

/// The strobe of one more period: `instants` states evenly spaced in time
/// over the period (s) `period` from `state` at `t_start`, the first being
/// `state` itself, each found by integrating on from the one before (with
/// `ode`, its absolute tolerances filled in by
/// [`TransientModel::tolerances`] if empty). For the shapes file and the
/// strobe picture of a periodic run: pass its final state and
/// `t_start = periods / frequency`.
///
/// # Errors
/// [`Error::InvalidParameter`] unless `period` is finite and > 0; any
/// error of the integration.
pub fn strobe(
    model: &TransientModel<'_>,
    state: &DVector<f64>,
    t_start: f64,
    period: f64,
    instants: usize,
    ode: &OdeParams,
) -> Result<Vec<(f64, DVector<f64>)>> {
    crate::error::require_positive("period", period)?;
    let mut q = state.clone();
    let mut integrator = Integrator::new(model, model.tolerances(ode));
    let count = instants as f64;
    let mut out = Vec::with_capacity(instants);
    for k in 0..instants {
        let t = t_start + period * k as f64 / count;
        if k > 0 {
            integrator.integrate((t - period / count, t), &mut q, |_, _| {})?;
        }
        out.push((t, q.clone()));
    }
    Ok(out)
}
