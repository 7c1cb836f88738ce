//! The periodic steady state of the time-domain model: whole drive periods
//! from a start until the mean velocity stops changing, a start close to
//! that state from the steady model, and the strobe of one more period.

use super::TimeDomainModel;
use crate::error::{Error, Result};
use crate::numerics::ode::{Integrator, OdeInfo, OdeParams};
use nalgebra::{DVector, Vector2};

/// Parameters of [`periodic_state`].
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicParams {
    /// Drive frequency (Hz).
    pub frequency: f64,
    /// The integrator's tolerances; the absolute tolerances default to
    /// `rel_tol` times the robot's length (positions) and 1 rad (angles).
    pub ode: OdeParams,
    /// Relative error of the extrapolated mean velocity ([`extrapolate`])
    /// at which the motion counts as periodic. Default `1e-4`.
    pub tolerance: f64,
    /// Fewest periods run. Default 5, the fewest [`extrapolate`] judges.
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
    /// Checks the frequency (in
    /// [`crate::domain::TIME_DOMAIN_FREQUENCY_HZ`]), the integrator's
    /// tolerances, the periodic tolerance (in `[1e-12, 0.1]`), the period
    /// counts (`1 <= min_periods <= max_periods <= 100000`, a fixed count
    /// in `[2, 100000]`: one period alone has no error estimate) and the steps per period (in `[1, 100000]`).
    pub fn validate(&self) -> Result<()> {
        use crate::error::{require_count, require_within};
        crate::domain::TIME_DOMAIN_FREQUENCY_HZ.check("frequency_hz", self.frequency)?;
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
            require_count("periods", n, 2, 100_000)?;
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
            min_periods: 5,
            max_periods: 400,
            min_steps_per_period: 64,
            fixed_periods: None,
        }
    }
}

/// The periodic steady state of the time-domain model.
#[derive(Debug, Clone)]
pub struct PeriodicResult {
    /// Mean velocity of the periodic state along the mean heading (m/s),
    /// positive toward the body's +x (the long tail pushing): the period
    /// means extrapolated to infinitely many periods ([`extrapolate`]), or
    /// the last period's mean for a fixed number of periods.
    pub mean_velocity: f64,
    /// Half the peak-to-peak head angle over the last period (rad).
    pub head_angle_amplitude: f64,
    /// Periods run.
    pub periods: usize,
    /// Mean velocity of every period run (m/s).
    pub period_velocities: Vec<f64>,
    /// Estimated error of `mean_velocity` against the exactly periodic
    /// state (m/s, >= 0). For a fixed count of fewer than five periods
    /// (too few to extrapolate) it is the last period's change,
    /// `|u_n - u_(n-1)|`, which bounds the error of `u_n` while the
    /// transient at least halves each period.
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
    model: &TimeDomainModel<'_>,
    q0: DVector<f64>,
    heading: f64,
    params: &PeriodicParams,
) -> Result<PeriodicResult> {
    periodic_state_observed(model, q0, heading, params, &mut |_, _| {})
}

/// [`periodic_state`], calling `observe(t, q)` after every accepted step.
pub fn periodic_state_observed(
    model: &TimeDomainModel<'_>,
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
                && n >= params.min_periods
                && run.settled(&trace, params))
        {
            return Ok(run.finish(trace, params.fixed_periods.is_some()));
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
        residual: extrapolate(velocities).1,
        tolerance: params.tolerance,
    })
}

/// A periodic run in progress: the integrator, the state and the mean
/// velocity of every period so far.
struct PeriodicRun<'m, 'a> {
    integrator: Integrator<'m, TimeDomainModel<'a>>,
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

    /// True if the extrapolated mean velocity's error estimate is at most
    /// `params.tolerance` of the velocity scale.
    fn settled(&self, trace: &PeriodTrace, params: &PeriodicParams) -> bool {
        let (mean, error) = extrapolate(&self.velocities);
        // Near a reversal, or for identical tails, U itself is ~0: judge
        // it against the speed of the beat, the head's lateral speed
        // and the rocking of a half-length arm.
        let w = 2.0 * std::f64::consts::PI * params.frequency;
        let length = self.integrator.system.length();
        let beat = w * (trace.lateral_amplitude() + trace.angle_amplitude() * 0.5 * length);
        let scale = mean.abs().max(1e-3 * beat);
        error <= params.tolerance * scale
    }

    /// The result, the last period being `trace`: the extrapolated mean if
    /// the run was to the periodic state, the last period's for a fixed
    /// number of periods.
    fn finish(self, trace: PeriodTrace, fixed: bool) -> PeriodicResult {
        let n = self.velocities.len();
        let (mean, error) = extrapolate(&self.velocities);
        let mean = if fixed { self.velocities[n - 1] } else { mean };
        let error = if fixed && (2..5).contains(&n) {
            (self.velocities[n - 1] - self.velocities[n - 2]).abs()
        } else {
            error
        };
        PeriodicResult {
            mean_velocity: mean,
            periodic_error: error,
            head_angle_amplitude: trace.angle_amplitude(),
            periods: n,
            head_lateral_amplitude: trace.lateral_amplitude(),
            period_velocities: self.velocities,
            info: self.integrator.info,
            state: self.q,
            last_period: trace.samples,
        }
    }
}

/// Largest contraction per period extrapolated by [`extrapolate`]: a
/// larger ratio of successive changes is taken as this one (a transient
/// that decays by 5 % a period has 19 of its changes still to come).
const MAX_CONTRACTION: f64 = 0.95;

/// The mean velocity of the exactly periodic state from the period means
/// `u_1..u_n`, and an estimate of its error.
///
/// A transient that decays by a factor `rho` a period leaves
/// `u_m = u* + C rho^m`; with the changes `d_m = u_m - u_(m-1)`,
/// `rho_m = d_m / d_(m-1)` (within `[-MAX_CONTRACTION, MAX_CONTRACTION]`)
/// and Aitken's extrapolation (Aitken, Proc. R. Soc. Edinb. 46 (1926) 289)
///
/// `A_m = u_m + d_m rho_m / (1 - rho_m)`
///
/// is `u*` exactly. The estimate is `A_n`; its error estimate the larger of
/// `|A_n - A_(n-1)|` and `|A_(n-1) - A_(n-2)|`, so that two successive
/// extrapolations must agree (a second, slower mode hidden under a fast
/// one shows in the second). A steady drift, the last two ratios equal to
/// 5 % and at least 1 (a robot moving through the coils' non-uniform
/// field), has no periodic state: the estimate is then the last period's
/// mean and its error the last change. Fewer than five means give
/// `(u_n, infinity)`.
pub fn extrapolate(u: &[f64]) -> (f64, f64) {
    let n = u.len();
    if n < 5 {
        return (u.last().copied().unwrap_or(f64::NAN), f64::INFINITY);
    }
    let ratio = |m: usize| {
        let (d, before) = (u[m] - u[m - 1], u[m - 1] - u[m - 2]);
        if before == 0.0 { 0.0 } else { d / before }
    };
    let (r1, r2) = (ratio(n - 1), ratio(n - 2));
    if r1 >= 1.0 && r2 >= 1.0 && (r1 - r2).abs() <= 0.05 * r2 {
        return (u[n - 1], (u[n - 1] - u[n - 2]).abs());
    }
    let aitken = |m: usize| {
        let rho = ratio(m).clamp(-MAX_CONTRACTION, MAX_CONTRACTION);
        u[m] + (u[m] - u[m - 1]) * rho / (1.0 - rho)
    };
    let (a, b, c) = (aitken(n - 1), aitken(n - 2), aitken(n - 3));
    (a, (a - b).abs().max((b - c).abs()))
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
    model: &TimeDomainModel<'_>,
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
/// [`TimeDomainModel::tolerances`] if empty). For the shapes file and the
/// strobe picture of a periodic run: pass its final state and
/// `t_start = periods / frequency`.
///
/// # Errors
/// [`Error::InvalidParameter`] unless `period` is finite and > 0; any
/// error of the integration.
pub fn strobe(
    model: &TimeDomainModel<'_>,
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

#[cfg(test)]
mod tests {
    use super::extrapolate;

    #[test]
    fn a_geometric_transient_extrapolates_to_its_limit() {
        for rho in [0.3f64, 0.66, 0.95, -0.4] {
            let u: Vec<f64> = (0..7).map(|m| 2.0 + 0.5 * rho.powi(m)).collect();
            let (mean, error) = extrapolate(&u);
            assert!((mean - 2.0).abs() < 1e-12, "rho {rho}: {mean}");
            assert!(error < 1e-12, "rho {rho}: {error}");
        }
    }

    #[test]
    fn the_error_estimate_covers_a_slow_mode_under_a_fast_one() {
        // The period means (um/s) of the default robot at 5 Hz, 32 segments,
        // rel-tol 1e-8: a fast mode dies in three periods while a slow one
        // (rho 0.85) of the opposite sign carries on. Its limit, from 33
        // periods extrapolated, is -0.13493022 um/s.
        let u = [
            -0.1081673146789,
            -0.1345712524080,
            -0.1349795591198,
            -0.1349784907004,
            -0.1349712646277,
            -0.1349650185113,
            -0.1349597180843,
            -0.1349552226294,
            -0.1349514106720,
        ];
        let limit = -0.13493022;
        for n in 5..=u.len() {
            let (mean, error) = extrapolate(&u[..n]);
            let actual = (mean - limit).abs();
            assert!(
                error >= actual,
                "n = {n}: estimate {error:e} below the error {actual:e}"
            );
        }
        // Settled at the default tolerance (1e-4) after eight periods, to
        // 1e-6 of the limit; the change between the last two periods
        // (3.8e-6) would have passed after four, 3e-4 away from it.
        let (mean, error) = extrapolate(&u[..8]);
        assert!(error < 1e-4 * mean.abs() && (mean - limit).abs() < 1e-6 * limit.abs());
        let (mean, error) = extrapolate(&u[..7]);
        assert!(error > 1e-4 * mean.abs());
        assert!(
            (u[3] - u[2]).abs() < 1e-4 * u[3].abs() && (u[3] - limit).abs() > 3e-4 * limit.abs()
        );
    }

    #[test]
    fn too_few_periods_have_no_error_estimate() {
        let (mean, error) = extrapolate(&[1.0, 1.1, 1.2, 1.25]);
        assert_eq!(mean, 1.25);
        assert!(error.is_infinite());
        let (mean, error) = extrapolate(&[0.0; 6]);
        assert_eq!((mean, error), (0.0, 0.0));
    }

    #[test]
    fn a_steady_drift_is_reported_as_its_last_period() {
        // The coils' field: the mean grows by about 1e-4 a period, faster
        // and faster; nothing to extrapolate to.
        let u: Vec<f64> = (0..8)
            .map(|m| 0.45 + 1e-4 * m as f64 * (1.0 + 0.01 * m as f64))
            .collect();
        let (mean, error) = extrapolate(&u);
        assert_eq!(mean, u[7]);
        assert!((error - (u[7] - u[6])).abs() < 1e-15);
    }
}
