//! Linearly implicit (Rosenbrock) integrators with error control, for the
//! stiff time-domain model.
//!
//! Stiffness costs nothing in stability: the elastic relaxation of a tail
//! segment (about 1e-6 s) can be far below the step (1e-3 s). Four methods
//! ([`Method`]), each an embedded pair whose step is accepted when the
//! weighted maximum norm of the error estimate is at most 1 and adapted as
//! `h (0.8 / err)^(1/p)` (`p` the estimate's order), within a factor 0.2
//! to 5:
//!
//! - the default, **ROS34PW2** (Rang & Angermann 2005), order 3(2), L-stable
//!   and stiffly accurate, a *W-method*: its order holds with any
//!   approximation of the Jacobian in the iteration matrix, so a system
//!   that supplies a cheap one that keeps the stiff part
//!   ([`OdeSystem::prepare_iteration`]) needs neither `df/dy` nor a dense
//!   factorisation;
//! - **RODAS4** (Hairer & Wanner 1996), order 4(3), and **RODAS3**, order
//!   3(2), with the exact Jacobian and a dense LU (ROS4 of the same book
//!   loses its order on the stiff test problem below and is left out);
//! - the L-stable 2(3) pair of Shampine & Reichelt, "The MATLAB ODE Suite",
//!   SIAM J. Sci. Comput. 18 (1997) (MATLAB's `ode23s`). With
//!   `d = 1 / (2 + sqrt 2)`, `e32 = 6 + sqrt 2`, `J = df/dy`, `T = df/dt`
//!   and `W = I - h d J`:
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
//! The tableau methods are in the form of [`rosenbrock`]. `J` is the
//! system's own ([`OdeSystem::jacobian`]) or forward differences of `f`;
//! `T` is a forward difference.

use super::lu::Lu;
use super::rosenbrock::{self, Tableau};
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

    /// True if the system supplies its own iteration matrix for
    /// W-methods ([`Self::prepare_iteration`], [`Self::solve_iteration`]).
    fn has_iteration(&self) -> bool {
        false
    }

    /// Prepares the solution of `(scale I - A) x = b`, `A` an approximation
    /// of `df/dy` at `(t, y)` that keeps its stiff part, for a W-method's
    /// stages. Only called if [`Self::has_iteration`].
    fn prepare_iteration(&self, _t: f64, _y: &DVector<f64>, _scale: f64) -> Result<()> {
        Err(Error::invalid(
            "iteration",
            0.0,
            "a system with an iteration matrix",
        ))
    }

    /// Solves `(scale I - A) x = b` in place, as prepared.
    fn solve_iteration(&self, _b: &mut DVector<f64>) -> Result<()> {
        Err(Error::invalid(
            "iteration",
            0.0,
            "a system with an iteration matrix",
        ))
    }
}

/// Tolerances and limits of an [`Integrator`].
#[derive(Debug, Clone, PartialEq)]
pub struct OdeParams {
    /// Relative tolerance. Default `3e-7`: with the default method, the
    /// time-domain model's mean velocities are then closer to a tight
    /// reference (rel-tol 1e-8) than `ode23s` at `1e-6` gave them
    /// (docs/model.md section 5).
    pub rel_tol: f64,
    /// Absolute tolerance per component (its scale times `rel_tol` is a good
    /// choice); empty means `rel_tol` for every component.
    pub abs_tol: Vec<f64>,
    /// Largest step (s); 0 for none.
    pub max_step: f64,
    /// Largest number of steps, accepted or not. Default 1,000,000.
    pub max_steps: usize,
    /// The Rosenbrock method. Default [`Method::Ros34pw2`].
    pub method: Method,
}

/// The Rosenbrock methods of the integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The 2(3) pair of Shampine & Reichelt (MATLAB's `ode23s`), of the
    /// module docs.
    Ode23s,
    /// [`rosenbrock::RODAS3`], order 3(2).
    Rodas3,
    /// [`rosenbrock::RODAS4`], order 4(3).
    Rodas4,
    /// [`rosenbrock::ROS34PW2`], order 3(2), a W-method: with a system's
    /// own iteration matrix it needs no Jacobian and no dense factorisation.
    Ros34pw2,
}

impl Method {
    /// The tableau of the method, `None` for [`Method::Ode23s`].
    pub fn tableau(self) -> Option<&'static Tableau> {
        match self {
            Method::Ode23s => None,
            Method::Rodas3 => Some(&rosenbrock::RODAS3),
            Method::Rodas4 => Some(&rosenbrock::RODAS4),
            Method::Ros34pw2 => Some(&rosenbrock::ROS34PW2),
        }
    }

    /// The order of the error estimate's leading term.
    fn order(self) -> f64 {
        self.tableau().map_or(3.0, |t| t.order)
    }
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
            rel_tol: 3e-7,
            abs_tol: Vec::new(),
            max_step: 0.0,
            max_steps: 1_000_000,
            method: Method::Ros34pw2,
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
    /// The stages `k_i` of a tableau method.
    k: Vec<DVector<f64>>,
    /// The iteration matrix, its factors and the scratch of the solves.
    w: DMatrix<f64>,
    lu: Lu,
    scratch: Vec<f64>,
    /// A stage's state and right-hand side.
    stage: DVector<f64>,
    rhs: DVector<f64>,
    /// True if the stages solve with the system's own iteration matrix
    /// (a W-method and a system that has one).
    own_iteration: bool,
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
            crate::cancel::check()?;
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
            k: vec![DVector::zeros(n); self.params.method.tableau().map_or(0, |t| t.stages())],
            w: DMatrix::zeros(n, n),
            lu: Lu::default(),
            scratch: Vec::with_capacity(n),
            stage: DVector::zeros(n),
            rhs: DVector::zeros(n),
            own_iteration: self.params.method.tableau().is_some_and(|t| t.w_method)
                && self.system.has_iteration(),
        })
    }

    /// The Jacobian `J` at `(t, y)` (the system's own, or forward
    /// differences) and the time derivative `T` by a forward difference.
    fn linearise(&mut self, pass: &mut Pass, y: &mut DVector<f64>) -> Result<()> {
        let (n, t, rel) = (self.system.dim(), pass.t, self.params.rel_tol);
        let own = pass.own_iteration || self.system.jacobian(t, y, &pass.f0, &mut pass.jac)?;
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
            let (y_new, norm) = match self.params.method.tableau() {
                None => self.stages(pass, y)?,
                Some(tableau) => self.tableau_stages(tableau, pass, y)?,
            };
            let order = self.params.method.order();
            let factor = (0.8 * norm.powf(-1.0 / order)).clamp(0.2, 5.0);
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

    /// The stages of one step of size `h` from `(t, y)` of a tableau
    /// method ([`rosenbrock`]): the new state `y1` (with `f(t + h, y1)`
    /// left in `pass.f2`) and the weighted maximum norm of the error
    /// estimate `sum_i e_i k_i`.
    fn tableau_stages(
        &mut self,
        tab: &Tableau,
        pass: &mut Pass,
        y: &DVector<f64>,
    ) -> Result<(DVector<f64>, f64)> {
        let (t, h) = (pass.t, pass.h);
        self.factor_iteration(tab, pass, y)?;
        pass.f1.copy_from(&pass.f0);
        for i in 0..tab.stages() {
            if i > 0 && tab.new_f[i] {
                pass.stage.copy_from(y);
                for j in 0..i {
                    pass.stage.axpy(tab.a(i, j), &pass.k[j], 1.0);
                }
                self.system
                    .rhs(t + tab.alpha[i] * h, &pass.stage, &mut pass.f1)?;
                self.info.evaluations += 1;
            }
            pass.rhs.copy_from(&pass.f1);
            for j in 0..i {
                pass.rhs.axpy(tab.c(i, j) / h, &pass.k[j], 1.0);
            }
            pass.rhs.axpy(tab.gammas[i] * h, &pass.tdot, 1.0);
            if pass.own_iteration {
                self.system.solve_iteration(&mut pass.rhs)?;
            } else {
                pass.lu.solve(pass.rhs.as_mut_slice(), &mut pass.scratch);
            }
            pass.k[i].copy_from(&pass.rhs);
        }
        let mut y_new = y.clone();
        pass.stage.fill(0.0);
        for i in 0..tab.stages() {
            y_new.axpy(tab.m[i], &pass.k[i], 1.0);
            pass.stage.axpy(tab.e[i], &pass.k[i], 1.0);
        }
        self.system.rhs(t + h, &y_new, &mut pass.f2)?;
        self.info.evaluations += 1;
        let norm = self.error_norm(&pass.stage, y, &y_new);
        Ok((y_new, norm))
    }

    /// Factorises `W = I / (h gamma) - J` for the step from `(t, y)`: the
    /// system's own iteration matrix for a W-method, if it has one, or
    /// `J` and an LU factorisation.
    fn factor_iteration(&mut self, tab: &Tableau, pass: &mut Pass, y: &DVector<f64>) -> Result<()> {
        let (t, h) = (pass.t, pass.h);
        if pass.own_iteration {
            return self.system.prepare_iteration(t, y, 1.0 / (h * tab.gamma));
        }
        pass.w.copy_from(&pass.jac);
        pass.w.neg_mut();
        for i in 0..pass.w.nrows() {
            pass.w[(i, i)] += 1.0 / (h * tab.gamma);
        }
        if !pass.lu.factor(&pass.w) {
            return Err(singular(t, h));
        }
        Ok(())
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

    const METHODS: [Method; 4] = [
        Method::Ode23s,
        Method::Rodas3,
        Method::Rodas4,
        Method::Ros34pw2,
    ];

    /// `y2(2)` of [`Stiff`] from `y = (1, 0)`: `y1 = (k^2 cos t + k sin t +
    /// e^(-kt)) / (k^2 + 1)`, `y2` its integral.
    fn stiff_exact() -> f64 {
        let (k, t) = (1e6f64, 2f64);
        (k * k * t.sin() - k * t.cos() + k) / (k * k + 1.0) + 1.0 / ((k * k + 1.0) * k)
    }

    #[test]
    fn stiff_problem_at_large_steps() {
        for method in METHODS {
            let mut y = DVector::from_vec(vec![1.0, 0.0]);
            let p = OdeParams {
                rel_tol: 1e-8,
                abs_tol: vec![1e-10, 1e-10],
                method,
                ..OdeParams::default()
            };
            let mut integrator = Integrator::new(&Stiff, p);
            integrator.integrate((0.0, 2.0), &mut y, |_, _| {}).unwrap();
            let info = integrator.info;
            let exact = stiff_exact();
            assert!(
                (y[1] - exact).abs() < 1e-8,
                "{method:?}: {} vs {exact}",
                y[1]
            );
            assert!(info.steps < 20_000, "{method:?}: {info:?}");
        }
    }

    #[test]
    fn each_method_has_its_order_on_the_stiff_problem() {
        // Fixed steps h = 2/5, 2/10, 2/20 (every step accepted: a loose
        // tolerance, a step cap), 1e5 times the relaxation time 1e-6:
        // the error of y2(2) falls as h^p.
        for (method, order) in [
            (Method::Ode23s, 2.0),
            (Method::Rodas3, 3.0),
            (Method::Rodas4, 4.0),
            (Method::Ros34pw2, 3.0),
        ] {
            let error = |steps: f64| {
                let mut y = DVector::from_vec(vec![1.0, 0.0]);
                let p = OdeParams {
                    rel_tol: 1e-2,
                    abs_tol: vec![1e3, 1e3],
                    max_step: 2.0 / steps,
                    method,
                    ..OdeParams::default()
                };
                let mut integrator = Integrator::new(&Stiff, p);
                integrator.stepper.next_step = 2.0 / steps;
                integrator.integrate((0.0, 2.0), &mut y, |_, _| {}).unwrap();
                let taken = integrator.info.steps;
                assert!(
                    taken == steps as usize || taken == steps as usize + 1,
                    "{method:?}: {taken}"
                );
                (y[1] - stiff_exact()).abs()
            };
            let (e1, e2, e3) = (error(5.0), error(10.0), error(20.0));
            let observed = (e1 / e3).log2() / 2.0;
            assert!(
                observed > order - 0.3,
                "{method:?}: order {observed:.2} ({e1:e}, {e2:e}, {e3:e})"
            );
        }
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
        // Under local error control the global error of a method of order
        // p, whose estimate has order q + 1, falls like tol^(p / (q + 1)):
        // tol^(2/3) for ode23s, tol for the others (p = q + 1).
        for (method, exponent) in [
            (Method::Ode23s, 2.0 / 3.0),
            (Method::Rodas3, 1.0),
            (Method::Rodas4, 1.0),
            (Method::Ros34pw2, 1.0),
        ] {
            let run = |tol: f64| {
                let mut y = DVector::from_vec(vec![1.0]);
                let p = OdeParams {
                    rel_tol: tol,
                    abs_tol: vec![tol * 1e-3],
                    method,
                    ..OdeParams::default()
                };
                Integrator::new(&Decay, p)
                    .integrate((0.0, 3.0), &mut y, |_, _| {})
                    .unwrap();
                (y[0] - (-3f64).exp()).abs() / (-3f64).exp()
            };
            let (e1, e2) = (run(1e-5), run(1e-8));
            assert!(e1 < 1e-3 && e2 < 1e-5, "{method:?}: {e1} {e2}");
            let order = (e1 / e2).log10() / 3.0;
            assert!((order - exponent).abs() < 0.15, "{method:?}: {order}");
        }
    }
}
