//! What a model predicts for one robot: its mean speed at a frequency and
//! its reversal frequencies, with either model.
//!
//! The calibration ([`crate::fit`]), uncertainty ([`crate::uncertainty`])
//! and design ([`crate::design`]) tools ask these two questions of many
//! robots; a [`Predictor`] answers them with the steady-periodic model
//! ([`crate::swim::steady`], about a millisecond for all the reversals of a
//! robot) or the time-domain model ([`crate::sweep::nonlinear_point`],
//! about half a second a point).
//!
//! **The reversal frequency** of a robot is the lowest frequency at which
//! its mean velocity changes sign, searched over [`Predictor::search_hz`]
//! (0.05-500 Hz by default, wider than any drive band so that a fit can
//! move a reversal across the band's edge continuously). The steady model
//! scans `U` on a logarithmic grid (48 points a decade) and refines each
//! sign change by Brent's method; two roots closer than 5 % in frequency
//! can be missed. The time-domain model starts from the steady model's
//! (Euler-Bernoulli) roots, brackets each within a factor of about 1.7 and
//! refines it to the periodic tolerance; a root the steady model lacks is
//! not searched for (the two models' roots differ by at most 5 % over the
//! paper's range, see the README).

use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::roots::{BrentParams, brent};
use crate::sweep::{NonlinearParams, nonlinear_point};
use crate::swim::{SteadyModel, SteadyParams};

/// Which model answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// Frequency domain, linear in the beat amplitude ([`crate::swim::steady`]).
    Steady,
    /// Time domain, geometrically nonlinear ([`crate::swim::transient`]).
    Nonlinear,
}

impl ModelKind {
    /// The name on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Steady => "steady",
            ModelKind::Nonlinear => "nonlinear",
        }
    }
}

/// Speeds and reversal frequencies of robots, from one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Predictor {
    /// The model.
    pub kind: ModelKind,
    /// Parameters of the steady model (also the time-domain model's seeds,
    /// which always use Euler-Bernoulli tails like the time-domain model).
    pub steady: SteadyParams,
    /// Parameters of the time-domain model.
    pub nonlinear: NonlinearParams,
    /// Frequency range (Hz) searched for reversals. Default `(0.05, 500)`.
    pub search_hz: (f64, f64),
    /// Scan points per decade of frequency. Default 48.
    pub points_per_decade: usize,
}

impl Predictor {
    /// The steady model with default parameters.
    pub fn steady() -> Predictor {
        Predictor {
            kind: ModelKind::Steady,
            steady: SteadyParams::default(),
            nonlinear: NonlinearParams::default(),
            search_hz: (0.05, 500.0),
            points_per_decade: 48,
        }
    }

    /// The time-domain model with `params`.
    pub fn nonlinear(params: NonlinearParams) -> Predictor {
        Predictor {
            kind: ModelKind::Nonlinear,
            nonlinear: params,
            ..Predictor::steady()
        }
    }

    /// Typical relative accuracy of this model's answers, which sets the
    /// finite-difference steps of a fit: `1e-10` (steady), `1e-4` (the
    /// time-domain model's periodic tolerance).
    pub fn relative_accuracy(&self) -> f64 {
        match self.kind {
            ModelKind::Steady => self.steady_brent().rel_tol,
            ModelKind::Nonlinear => self
                .nonlinear
                .periodic
                .tolerance
                .max(self.nonlinear.brent.rel_tol),
        }
    }

    fn steady_brent(&self) -> BrentParams {
        BrentParams::default()
    }

    fn steady_model(&self, robot: &Robot, euler_bernoulli: bool) -> Result<SteadyModel> {
        let params = if euler_bernoulli {
            SteadyParams {
                beam: crate::BeamModel::EulerBernoulli,
                ..self.steady
            }
        } else {
            self.steady
        };
        SteadyModel::new(&robot.swimmer()?, params)
    }

    /// Mean swimming velocity (m/s, positive toward the short tail's side,
    /// i.e. long tail pushing) of `robot` at `frequency` (Hz).
    pub fn velocity(&self, robot: &Robot, frequency: f64) -> Result<f64> {
        crate::error::require_positive("frequency_hz", frequency)?;
        let u = match self.kind {
            ModelKind::Steady => self.steady_model(robot, false)?.solve(frequency)?.velocity,
            ModelKind::Nonlinear => {
                nonlinear_point(robot, robot.tails.ratio, frequency, &self.nonlinear)?.velocity
            }
        };
        if !u.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("ratio {}, {frequency} Hz", robot.tails.ratio),
            });
        }
        Ok(u)
    }

    /// Every reversal frequency (Hz) of `robot` in `[lower, upper]`, in
    /// increasing order; empty if `U` keeps its sign (or vanishes, as for
    /// identical tails).
    pub fn reversals(&self, robot: &Robot, lower: f64, upper: f64) -> Result<Vec<f64>> {
        if !(lower.is_finite() && upper.is_finite() && 0.0 < lower && lower < upper) {
            return Err(Error::InvalidInput {
                name: "reversal search range".into(),
                message: format!("[{lower}, {upper}] Hz: expected 0 < lower < upper, finite"),
            });
        }
        match self.kind {
            ModelKind::Steady => self.steady_roots(robot, lower, upper, false),
            ModelKind::Nonlinear => {
                // Seeds a little beyond the range, so that a root the
                // nonlinearity moves into it is not lost.
                let seeds = self.steady_roots(robot, lower / 1.2, upper * 1.2, true)?;
                let mut out = Vec::new();
                for f0 in seeds {
                    let f = self.refine_nonlinear(robot, f0)?;
                    if (lower..=upper).contains(&f) {
                        out.push(f);
                    }
                }
                Ok(out)
            }
        }
    }

    /// The lowest reversal frequency (Hz) in [`Predictor::search_hz`], or
    /// `None` if there is none.
    pub fn first_reversal(&self, robot: &Robot) -> Result<Option<f64>> {
        let (lo, hi) = self.search_hz;
        match self.kind {
            ModelKind::Steady => Ok(self.steady_roots(robot, lo, hi, false)?.first().copied()),
            ModelKind::Nonlinear => match self.steady_roots(robot, lo, hi, true)?.first() {
                Some(&f0) => Ok(Some(self.refine_nonlinear(robot, f0)?)),
                None => Ok(None),
            },
        }
    }

    /// Sign changes of the steady `U` on a log grid over `[lower, upper]`,
    /// refined by Brent's method.
    fn steady_roots(
        &self,
        robot: &Robot,
        lower: f64,
        upper: f64,
        euler_bernoulli: bool,
    ) -> Result<Vec<f64>> {
        let model = self.steady_model(robot, euler_bernoulli)?;
        let decades = (upper / lower).log10();
        let n = ((decades * self.points_per_decade.max(4) as f64).ceil() as usize).max(2);
        let zero = crate::sweep::SweepParams::default().zero_tolerance;
        let mut signed: Vec<(f64, f64)> = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let f = lower * (upper / lower).powf(i as f64 / n as f64);
            let s = model.solve(f)?;
            let scale = (s.thrust_a.abs() + s.thrust_b.abs() + s.thrust_head.abs()) / s.axial_drag;
            if !s.velocity.is_finite() {
                return Err(Error::NonFinite {
                    quantity: "velocity".into(),
                    context: format!("ratio {}, {f} Hz", robot.tails.ratio),
                });
            }
            if s.velocity.abs() > zero * scale {
                signed.push((f, s.velocity));
            }
        }
        let mut roots = Vec::new();
        for w in signed.windows(2) {
            if w[0].1.signum() != w[1].1.signum() {
                let info = brent(
                    |f| Ok(model.solve(f)?.velocity),
                    w[0].0,
                    w[1].0,
                    &self.steady_brent(),
                )?;
                roots.push(info.root);
            }
        }
        Ok(roots)
    }

    /// The time-domain root near the steady seed `f0`: bracketed by
    /// widening `[f0 / q, f0 q]` (q = 1.05, 1.1, 1.2, 1.4, 1.7), then refined
    /// by Brent's method to the time-domain tolerance.
    fn refine_nonlinear(&self, robot: &Robot, f0: f64) -> Result<f64> {
        let u = |f: f64| -> Result<f64> {
            Ok(nonlinear_point(robot, robot.tails.ratio, f, &self.nonlinear)?.velocity)
        };
        for q in [1.05, 1.1, 1.2, 1.4, 1.7] {
            let (a, b) = (f0 / q, f0 * q);
            let (ua, ub) = (u(a)?, u(b)?);
            if ua.signum() != ub.signum() {
                return Ok(brent(u, a, b, &self.nonlinear.brent)?.root);
            }
        }
        Err(Error::RootFinding {
            lower: f0 / 1.7,
            upper: f0 * 1.7,
            reason: format!(
                "the time-domain velocity of the ratio-{} robot does not change sign within a factor 1.7 of the steady model's reversal at {f0} Hz",
                robot.tails.ratio
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_steady_first_reversal_is_the_sweep_root() {
        // The default robot's reversal (Hz) at ratio 1.5 (README, issue 2).
        let p = Predictor::steady();
        let f = p.first_reversal(&Robot::default()).unwrap().unwrap();
        assert!((f - 4.375107).abs() < 2e-6, "{f}");
        let u_lo = p.velocity(&Robot::default(), f * 0.99).unwrap();
        let u_hi = p.velocity(&Robot::default(), f * 1.01).unwrap();
        assert!(u_lo > 0.0 && u_hi < 0.0);
        // Identical tails: no reversal at all.
        assert_eq!(
            p.first_reversal(&Robot::default().with_ratio(1.0)).unwrap(),
            None
        );
    }
}
