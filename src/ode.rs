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

/// Tolerances and limits of [`integrate`].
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

/// Integrates `sys` from `t0` to `t1` (> `t0`), updating `y` in place and
/// calling `observe(t, y)` after every accepted step.
pub fn integrate<S: OdeSystem>(
    sys: &S,
    (t0, t1): (f64, f64),
    y: &mut DVector<f64>,
    params: &OdeParams,
    stepper: &mut Stepper,
    info: &mut OdeInfo,
    mut observe: impl FnMut(f64, &DVector<f64>),
) -> Result<()> {
    let n = sys.dim();
    if t1.is_nan() || t0.is_nan() || t1 <= t0 || y.len() != n {
        return Err(Error::InvalidInput {
            name: "integrate".into(),
            message: format!(
                "needs t1 > t0 and a state of dimension {n} (t0 = {t0}, t1 = {t1}, state {})",
                y.len()
            ),
        });
    }
    let rel = params.rel_tol;
    let abs = |i: usize| params.abs_tol.get(i).copied().unwrap_or(rel);
    let d = 1.0 / (2.0 + std::f64::consts::SQRT_2);
    let e32 = 6.0 + std::f64::consts::SQRT_2;
    let span = t1 - t0;
    let h_max = if params.max_step > 0.0 {
        params.max_step.min(span)
    } else {
        span
    };
    let mut h = if stepper.next_step > 0.0 {
        stepper.next_step.min(h_max)
    } else {
        (span * 1e-3).min(h_max)
    };
    let mut t = t0;
    let mut f0 = DVector::zeros(n);
    sys.rhs(t, y, &mut f0)?;
    info.evaluations += 1;
    let (mut f1, mut f2, mut tmp) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    let mut jac = DMatrix::zeros(n, n);
    let mut steps_here = 0usize;
    while t < t1 {
        if steps_here >= params.max_steps {
            return Err(Error::Numerical {
                what: format!("time integration stopped at t = {t:e} s of {t1:e} s (step {h:e} s)"),
                residual: steps_here as f64,
                tolerance: params.max_steps as f64,
            });
        }
        steps_here += 1;
        let last = t + h >= t1 * (1.0 - 1e-15) - 1e-300;
        if last {
            h = t1 - t;
        }
        // Jacobian (the system's own, or forward differences) and time
        // derivative by forward differences.
        let own = sys.jacobian(t, y, &f0, &mut jac)?;
        for j in (0..n).filter(|_| !own) {
            let dj = f64::EPSILON.sqrt() * y[j].abs().max(abs(j) / rel.max(1e-300));
            let keep = y[j];
            y[j] = keep + dj;
            sys.rhs(t, y, &mut tmp)?;
            y[j] = keep;
            for i in 0..n {
                jac[(i, j)] = (tmp[i] - f0[i]) / dj;
            }
        }
        let dt = f64::EPSILON.sqrt() * t.abs().max(h);
        sys.rhs(t + dt, y, &mut tmp)?;
        let tdot = (&tmp - &f0) / dt;
        info.evaluations += if own { 1 } else { n + 1 };
        loop {
            let w = DMatrix::<f64>::identity(n, n) - &jac * (h * d);
            let lu = w.lu();
            let solve = |b: &DVector<f64>| lu.solve(b);
            let Some(k1) = solve(&(&f0 + &tdot * (h * d))) else {
                return Err(singular(t, h));
            };
            let y_half = &*y + &k1 * (0.5 * h);
            sys.rhs(t + 0.5 * h, &y_half, &mut f1)?;
            let Some(k2) = solve(&(&f1 - &k1)).map(|v| v + &k1) else {
                return Err(singular(t, h));
            };
            let y_new = &*y + &k2 * h;
            sys.rhs(t + h, &y_new, &mut f2)?;
            info.evaluations += 2;
            let rhs3 = &f2 - (&k2 - &f1) * e32 - (&k1 - &f0) * 2.0 + &tdot * (h * d);
            let Some(k3) = solve(&rhs3) else {
                return Err(singular(t, h));
            };
            let err = (&k1 - &k2 * 2.0 + &k3) * (h / 6.0);
            let mut norm: f64 = 0.0;
            for i in 0..n {
                let scale = abs(i) + rel * y[i].abs().max(y_new[i].abs());
                norm = norm.max(err[i].abs() / scale);
            }
            if !norm.is_finite() {
                norm = 1e10;
            }
            let factor = (0.8 * norm.powf(-1.0 / 3.0)).clamp(0.2, 5.0);
            if norm <= 1.0 {
                t = if last { t1 } else { t + h };
                y.copy_from(&y_new);
                std::mem::swap(&mut f0, &mut f2);
                info.steps += 1;
                observe(t, y);
                stepper.next_step = (h * factor).min(h_max);
                h = stepper.next_step;
                break;
            }
            info.rejected += 1;
            h *= factor;
            if h <= 1e-14 * t.abs().max(span) {
                return Err(Error::Numerical {
                    what: format!("time step underflow at t = {t:e} s"),
                    residual: h,
                    tolerance: 1e-14 * span,
                });
            }
        }
    }
    Ok(())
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
        let mut info = OdeInfo::default();
        let mut st = Stepper { next_step: 0.0 };
        let p = OdeParams {
            rel_tol: 1e-8,
            abs_tol: vec![1e-10, 1e-10],
            ..OdeParams::default()
        };
        integrate(
            &Stiff,
            (0.0, 2.0),
            &mut y,
            &p,
            &mut st,
            &mut info,
            |_, _| {},
        )
        .unwrap();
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
            integrate(
                &Decay,
                (0.0, 3.0),
                &mut y,
                &p,
                &mut Stepper { next_step: 0.0 },
                &mut OdeInfo::default(),
                |_, _| {},
            )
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
