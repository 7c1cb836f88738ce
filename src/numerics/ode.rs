//! A linearly implicit (Rosenbrock) integrator with error control, for the
//! stiff time-domain model.
//!
//! The method is the L-stable Rosenbrock pair of order 2(3) of Shampine &
//! Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18 (1997), the
//! scheme of MATLAB's `ode23s`. With `d = 1 / (2 + sqrt 2)`,
//! `e32 = 6 + sqrt 2`, `J = df/dy`, `T = df/dt` and `W = I - h d J`:
//!
//! ```text
//! F0 = f(t, y)
//! k1 = W^-1 (F0 + h d T)
//! F1 = f(t + h/2, y + h k1 / 2)
//! k2 = W^-1 (F1 - k1) + k1
//! y1 = y + h k2
//! F2 = f(t + h, y1)
//! k3 = W^-1 (F2 - e32 (k2 - F1) - 2 (k1 - F0) + h d T)
//! err = (h / 6) (k1 - 2 k2 + k3)
//! ```
//!
//! Stiffness costs nothing in stability: the elastic relaxation of a tail
//! segment (about 1e-6 s) can be far below the step (1e-3 s). `J` and `T`
//! are forward differences of `f`; the step is accepted when the weighted
//! maximum norm of `err` is at most 1 and adapted as `h (0.8 / err)^(1/3)`,
//! within a factor 0.2 to 5.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// A first-order system `dy/dt = f(t, y)`.
pub trait OdeSystem {
    /// Dimension of `y`.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy`.
    fn rhs(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) -> Result<()>;

    /// Writes `df/dy` at `(t, y)`, where `f = f(t, y)`, into `jac` and
    /// returns true; or returns false (the default) to let the integrator
    /// difference [`Self::rhs`] column by column.
    fn jacobian(
        &self,
        _t: f64,
        _y: &DVector<f64>,
        _f: &DVector<f64>,
        _jac: &mut DMatrix<f64>,
    ) -> Result<bool> {
        Ok(false)
    }
}

/// Tolerances and limits of an [`Integrator`].
#[derive(Debug, Clone, PartialEq)]
pub struct OdeParams {
    /// Relative tolerance. Default `1e-6`.
    pub rel_tol: f64,
    /// Absolute tolerance per component (its scale times `rel_tol` is a good
    /// choice); empty means `rel_tol` for every component.
    pub abs_tol: Vec<f64>,
    /// Largest step (s); 0 for none.
    pub max_step: f64,
    /// Largest number of steps, accepted or not. Default 1,000,000.
    pub max_steps: usize,
}

impl OdeParams {
    /// Checks the tolerances: `rel_tol` in `[1e-12, 1e-2]`, every absolute
    /// tolerance finite and `> 0`, `max_step` finite and `>= 0`, and
    /// `max_steps >= 1`.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_within("rel_tol", self.rel_tol, 1e-12, 1e-2, "[1e-12, 1e-2]")?;
        for &a in &self.abs_tol {
            crate::error::require_positive("abs_tol", a)?;
        }
        crate::error::require_within("max_step", self.max_step, 0.0, f64::MAX, "[0, inf)")?;
        crate::error::require_count("max_steps", self.max_steps, 1, usize::MAX)
    }
}

impl Default for OdeParams {
    fn default() -> Self {
        OdeParams {
            rel_tol: 1e-6,
            abs_tol: Vec::new(),
            max_step: 0.0,
            max_steps: 1_000_000,
        }
    }
}

/// What an integration did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OdeInfo {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of `f`, those for the Jacobians included.
    pub evaluations: usize,
}

/// The integrator's state between calls: the step size to try next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepper {
    /// The next step to try (s); 0 lets the first call choose.
    pub next_step: f64,
}

/// `d = 1 / (2 + sqrt 2)` of the Rosenbrock pair.
const D: f64 = 1.0 / (2.0 + std::f64::consts::SQRT_2);
/// `e32 = 6 + sqrt 2` of the Rosenbrock pair.
const E32: f64 = 6.0 + std::f64::consts::SQRT_2;

/// The Rosenbrock 2(3) integrator of the module docs (Shampine & Reichelt
/// 1997) applied to one system: its tolerances, the step size carried from
/// one span to the next, and the counters of everything it did.
///
/// Successive calls of [`Integrator::integrate`] over adjacent spans
/// continue with the step size the previous one chose, and accumulate
/// [`Integrator::info`].
#[derive(Debug)]
pub struct Integrator<'a, S: OdeSystem + ?Sized> {
    /// The system `dy/dt = f(t, y)`.
    pub system: &'a S,
    /// Tolerances and limits; they may change between spans.
    pub params: OdeParams,
    /// The step size to try next.
    pub stepper: Stepper,
    /// Steps and evaluations so far, over every span.
    pub info: OdeInfo,
}

/// One span of an integration in progress: where it is, the step to try,
/// the span's bounds and the work vectors of the Rosenbrock stages.
struct Pass {
    /// Current time.
    t: f64,
    /// Step to try.
    h: f64,
    /// End of the span.
    t1: f64,
    /// `t1 - t0`.
    span: f64,
    /// Largest step.
    h_max: f64,
    /// True if the step to try ends the span.
    last: bool,
    /// `f(t, y)`.
    f0: DVector<f64>,
    /// `f` at the half step.
    f1: DVector<f64>,
    /// `f` at the end of the step.
    f2: DVector<f64>,
    /// Scratch for the differences.
    tmp: DVector<f64>,
    /// `T = df/dt`.
    tdot: DVector<f64>,
    /// `J = df/dy`.
    jac: DMatrix<f64>,
}

impl<'a, S: OdeSystem + ?Sized> Integrator<'a, S> {
    /// An integrator of `system` with `params`, letting the first span
    /// choose its first step.
    pub fn new(system: &'a S, params: OdeParams) -> Self {
        Integrator {
            system,
            params,
            stepper: Stepper { next_step: 0.0 },
            info: OdeInfo::default(),
        }
    }

    /// Integrates from `t0` to `t1` (> `t0`), updating `y` in place and
    /// calling `observe(t, y)` after every accepted step: the Rosenbrock
    /// stages of the module docs, each step accepted when the weighted
    /// maximum norm of `err` is at most 1 and the next one
    /// `h (0.8 / err)^(1/3)`, within a factor 0.2 to 5.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] unless `t1 > t0` and `y` has the system's
    /// dimension; [`Error::Numerical`] after `params.max_steps` steps, for
    /// a singular iteration matrix or a step underflow; any error of the
    /// system.
    pub fn integrate(
        &mut self,
        (t0, t1): (f64, f64),
        y: &mut DVector<f64>,
        mut observe: impl FnMut(f64, &DVector<f64>),
    ) -> Result<()> {
        let mut pass = self.begin((t0, t1), y)?;
        let mut steps_here = 0usize;
        while pass.t < t1 {
            if steps_here >= self.params.max_steps {
                return Err(Error::Numerical {
                    what: format!(
                        "time integration stopped at t = {:e} s of {t1:e} s (step {:e} s)",
                        pass.t, pass.h
                    ),
                    residual: steps_here as f64,
                    tolerance: self.params.max_steps as f64,
                });
            }
            steps_here += 1;
            pass.last = pass.t + pass.h >= t1 * (1.0 - 1e-15) - 1e-300;
            if pass.last {
                pass.h = t1 - pass.t;
            }
            self.linearise(&mut pass, y)?;
            self.step(&mut pass, y, &mut observe)?;
        }
        Ok(())
    }

    /// Absolute tolerance of component `i`.
    fn abs_tol(&self, i: usize) -> f64 {
        self.params
            .abs_tol
            .get(i)
            .copied()
            .unwrap_or(self.params.rel_tol)
    }

    /// Checks the span and the state, and starts a pass at `t0` with
    /// `f(t0, y)` evaluated and the first step chosen.
    fn begin(&mut self, (t0, t1): (f64, f64), y: &DVector<f64>) -> Result<Pass> {
        let n = self.system.dim();
        if t1.is_nan() || t0.is_nan() || t1 <= t0 || y.len() != n {
            return Err(Error::InvalidInput {
                name: "integrate".into(),
                message: format!(
                    "needs t1 > t0 and a state of dimension {n} (t0 = {t0}, t1 = {t1}, state {})",
                    y.len()
                ),
            });
        }
        let span = t1 - t0;
        let h_max = if self.params.max_step > 0.0 {
            self.params.max_step.min(span)
        } else {
            span
        };
        let h = if self.stepper.next_step > 0.0 {
            self.stepper.next_step.min(h_max)
        } else {
            (span * 1e-3).min(h_max)
        };
        let mut f0 = DVector::zeros(n);
        self.system.rhs(t0, y, &mut f0)?;
        self.info.evaluations += 1;
        Ok(Pass {
            t: t0,
            h,
            t1,
            span,
            h_max,
            last: false,
            f0,
            f1: DVector::zeros(n),
            f2: DVector::zeros(n),
            tmp: DVector::zeros(n),
            tdot: DVector::zeros(n),
            jac: DMatrix::zeros(n, n),
        })
    }

    /// The Jacobian `J` at `(t, y)` (the system's own, or forward
    /// differences) and the time derivative `T` by a forward difference.
    fn linearise(&mut self, pass: &mut Pass, y: &mut DVector<f64>) -> Result<()> {
        let (n, t, rel) = (self.system.dim(), pass.t, self.params.rel_tol);
        let own = self.system.jacobian(t, y, &pass.f0, &mut pass.jac)?;
        for j in (0..n).filter(|_| !own) {
            let dj = f64::EPSILON.sqrt() * y[j].abs().max(self.abs_tol(j) / rel.max(1e-300));
            let keep = y[j];
            y[j] = keep + dj;
            self.system.rhs(t, y, &mut pass.tmp)?;
            y[j] = keep;
            for i in 0..n {
                pass.jac[(i, j)] = (pass.tmp[i] - pass.f0[i]) / dj;
            }
        }
        let dt = f64::EPSILON.sqrt() * t.abs().max(pass.h);
        self.system.rhs(t + dt, y, &mut pass.tmp)?;
        pass.tdot = (&pass.tmp - &pass.f0) / dt;
        self.info.evaluations += if own { 1 } else { n + 1 };
        Ok(())
    }

    /// Tries steps from `(t, y)`, shrinking a rejected one, until one is
    /// accepted: then advances `t` and `y`, calls `observe` and chooses
    /// the next step.
    fn step(
        &mut self,
        pass: &mut Pass,
        y: &mut DVector<f64>,
        observe: &mut impl FnMut(f64, &DVector<f64>),
    ) -> Result<()> {
        loop {
            let (y_new, norm) = self.stages(pass, y)?;
            let factor = (0.8 * norm.powf(-1.0 / 3.0)).clamp(0.2, 5.0);
            if norm <= 1.0 {
                pass.t = if pass.last { pass.t1 } else { pass.t + pass.h };
                y.copy_from(&y_new);
                std::mem::swap(&mut pass.f0, &mut pass.f2);
                self.info.steps += 1;
                observe(pass.t, y);
                self.stepper.next_step = (pass.h * factor).min(pass.h_max);
                pass.h = self.stepper.next_step;
                return Ok(());
            }
            self.info.rejected += 1;
            pass.h *= factor;
            if pass.h <= 1e-14 * pass.t.abs().max(pass.span) {
                return Err(Error::Numerical {
                    what: format!("time step underflow at t = {:e} s", pass.t),
                    residual: pass.h,
                    tolerance: 1e-14 * pass.span,
                });
            }
        }
    }

    /// The three stages of one step of size `h` from `(t, y)`: the new
    /// state `y1` (with `f(t + h, y1)` left in `pass.f2`) and the weighted
    /// maximum norm of the error estimate `(h / 6) (k1 - 2 k2 + k3)`.
    fn stages(&mut self, pass: &mut Pass, y: &DVector<f64>) -> Result<(DVector<f64>, f64)> {
        let (n, t, h) = (self.system.dim(), pass.t, pass.h);
        let w = DMatrix::<f64>::identity(n, n) - &pass.jac * (h * D);
        let lu = w.lu();
        let solve = |b: &DVector<f64>| lu.solve(b);
        let Some(k1) = solve(&(&pass.f0 + &pass.tdot * (h * D))) else {
            return Err(singular(t, h));
        };
        let y_half = y + &k1 * (0.5 * h);
        self.system.rhs(t + 0.5 * h, &y_half, &mut pass.f1)?;
        let Some(k2) = solve(&(&pass.f1 - &k1)).map(|v| v + &k1) else {
            return Err(singular(t, h));
        };
        let y_new = y + &k2 * h;
        self.system.rhs(t + h, &y_new, &mut pass.f2)?;
        self.info.evaluations += 2;
        let rhs3 =
            &pass.f2 - (&k2 - &pass.f1) * E32 - (&k1 - &pass.f0) * 2.0 + &pass.tdot * (h * D);
        let Some(k3) = solve(&rhs3) else {
            return Err(singular(t, h));
        };
        let err = (&k1 - &k2 * 2.0 + &k3) * (h / 6.0);
        let norm = self.error_norm(&err, y, &y_new);
        Ok((y_new, norm))
    }

    /// `max_i |err_i| / (abs_i + rel max(|y_i|, |y1_i|))`, `1e10` if not
    /// finite.
    fn error_norm(&self, err: &DVector<f64>, y: &DVector<f64>, y_new: &DVector<f64>) -> f64 {
        let rel = self.params.rel_tol;
        let mut norm: f64 = 0.0;
        for i in 0..err.len() {
            let scale = self.abs_tol(i) + rel * y[i].abs().max(y_new[i].abs());
            norm = norm.max(err[i].abs() / scale);
        }
        if !norm.is_finite() {
            norm = 1e10;
        }
        norm
    }
}

fn singular(t: f64, h: f64) -> Error {
    Error::Numerical {
        what: format!("singular iteration matrix at t = {t:e} s, step {h:e} s"),
        residual: f64::INFINITY,
        tolerance: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Robertson-like stiff linear test: y1' = -1e6 (y1 - cos t), y2' = y1.
    struct Stiff;
    impl OdeSystem for Stiff {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) -> Result<()> {
            dy[0] = -1e6 * (y[0] - t.cos());
            dy[1] = y[0];
            Ok(())
        }
    }

    #[test]
    fn stiff_problem_at_large_steps() {
        let mut y = DVector::from_vec(vec![1.0, 0.0]);
        let p = OdeParams {
            rel_tol: 1e-8,
            abs_tol: vec![1e-10, 1e-10],
            ..OdeParams::default()
        };
        let mut integrator = Integrator::new(&Stiff, p);
        integrator.integrate((0.0, 2.0), &mut y, |_, _| {}).unwrap();
        let info = integrator.info;
        // Exact: y1 = (k^2 cos t + k sin t) / (k^2 + 1) + e^(-kt) / (k^2 + 1),
        // y2 its integral.
        let k = 1e6f64;
        let t = 2f64;
        let exact = (k * k * t.sin() - k * t.cos() + k) / (k * k + 1.0) + 1.0 / ((k * k + 1.0) * k);
        assert!((y[1] - exact).abs() < 1e-8, "{} vs {exact}", y[1]);
        assert!(info.steps < 20_000, "{info:?}");
    }

    struct Decay;
    impl OdeSystem for Decay {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&self, _t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) -> Result<()> {
            dy[0] = -y[0];
            Ok(())
        }
    }

    #[test]
    fn error_falls_with_the_tolerance() {
        let run = |tol: f64| {
            let mut y = DVector::from_vec(vec![1.0]);
            let p = OdeParams {
                rel_tol: tol,
                abs_tol: vec![tol * 1e-3],
                ..OdeParams::default()
            };
            Integrator::new(&Decay, p)
                .integrate((0.0, 3.0), &mut y, |_, _| {})
                .unwrap();
            (y[0] - (-3f64).exp()).abs() / (-3f64).exp()
        };
        // A second-order method under local error control: the global error
        // falls like tol^(2/3).
        let (e1, e2) = (run(1e-5), run(1e-8));
        assert!(e1 < 1e-3 && e2 < 1e-5, "{e1} {e2}");
        let order = (e1 / e2).log10() / 3.0;
        assert!((order - 2.0 / 3.0).abs() < 0.1, "{order}");
    }
}
