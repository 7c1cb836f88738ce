//! Scheduled runs: the time-domain model through a drive schedule, segment
//! by segment, with each segment's mean velocity and heading deviation.

use super::TimeDomainModel;
use crate::error::Result;
use crate::magnet::schedule::DriveSchedule;
use crate::numerics::ode::{Integrator, OdeInfo, OdeParams};
use nalgebra::{DVector, Vector2};

/// What a scheduled run did in each segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentResult {
    /// Start and end time (s).
    pub span: (f64, f64),
    /// Mean velocity over the segment along its heading (m/s): positive
    /// when the robot swims toward the body's +x, the long tail pushing.
    pub mean_velocity: f64,
    /// Largest deviation of the head angle from the segment's heading (rad):
    /// about the beat amplitude when the robot keeps its line, near pi after
    /// a U-turn.
    pub max_heading_deviation: f64,
}

/// Runs `model` (whose field source follows `schedule`) from `q0` through
/// the whole schedule, calling `observe` after every step. The heading of
/// segment `i` is the body +x axis along the mean field, at `pi/2 - Omega_z,i`
/// from the lab x axis.
pub fn run_schedule(
    model: &TimeDomainModel<'_>,
    q0: DVector<f64>,
    schedule: &DriveSchedule,
    ode: &OdeParams,
    observe: &mut dyn FnMut(f64, &DVector<f64>),
) -> Result<(Vec<SegmentResult>, DVector<f64>, OdeInfo)> {
    let ode = model.tolerances(ode);
    let mut q = q0;
    let mut integrator = Integrator::new(model, ode.clone());
    let mut out = Vec::new();
    for (i, seg) in schedule.segments.iter().enumerate() {
        let t0 = schedule.start(i);
        let t1 = t0 + seg.duration;
        let heading = std::f64::consts::FRAC_PI_2 - seg.heading;
        let e = Vector2::new(heading.cos(), heading.sin());
        let start = Vector2::new(q[0], q[1]);
        let mut dev: f64 = 0.0;
        // At least 64 steps a drive period, as in periodic runs.
        integrator.params = capped(&ode, 1.0 / seg.frequency / 64.0);
        integrator.integrate((t0, t1), &mut q, |t, y| {
            observe(t, y);
            // Angle difference wrapped to (-pi, pi].
            let d = (y[2] - heading + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            dev = dev.max(d.abs());
        })?;
        out.push(SegmentResult {
            span: (t0, t1),
            mean_velocity: (Vector2::new(q[0], q[1]) - start).dot(&e) / seg.duration,
            max_heading_deviation: dev,
        });
    }
    Ok((out, q, integrator.info))
}

/// `ode` with its largest step at most `cap` (s).
pub(super) fn capped(ode: &OdeParams, cap: f64) -> OdeParams {
    let mut o = ode.clone();
    o.max_step = if o.max_step > 0.0 {
        o.max_step.min(cap)
    } else {
        cap
    };
    o
}
