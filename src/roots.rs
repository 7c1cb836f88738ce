//! Brent's bracketing root finder.
//!
//! R. P. Brent, *Algorithms for Minimization without Derivatives* (1973),
//! chapter 4: inverse quadratic interpolation and secant steps, safeguarded
//! by bisection, so the bracket always shrinks and convergence is guaranteed
//! for any continuous function that changes sign on it.

use crate::error::{Error, Result};

/// Parameters of [`brent`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrentParams {
    /// Relative tolerance on the root: the returned bracket is narrower than
    /// `2 (rel_tol |x| + abs_tol)`. Default `1e-10`.
    pub rel_tol: f64,
    /// Absolute tolerance (in the units of `x`). Default `1e-300`.
    pub abs_tol: f64,
    /// Iteration budget. Default 200.
    pub max_iterations: usize,
}

impl Default for BrentParams {
    fn default() -> Self {
        BrentParams {
            rel_tol: 1e-10,
            abs_tol: 1e-300,
            max_iterations: 200,
        }
    }
}

/// A root and how it was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootInfo {
    /// The root estimate.
    pub root: f64,
    /// `f` at the root estimate.
    pub value: f64,
    /// Function evaluations, the two end points included.
    pub evaluations: usize,
}

/// Finds a root of `f` in `[lower, upper]`, where `f(lower)` and `f(upper)`
/// have opposite signs (or one is zero). `f` may fail; its error is passed
/// on.
pub fn brent<F>(mut f: F, lower: f64, upper: f64, params: &BrentParams) -> Result<RootInfo>
where
    F: FnMut(f64) -> Result<f64>,
{
    let fail = |reason: String| Error::RootFinding {
        lower,
        upper,
        reason,
    };
    if !(lower.is_finite() && upper.is_finite()) {
        return Err(fail("the bracket is not finite".into()));
    }
    let (mut a, mut b) = (lower, upper);
    let (mut fa, mut fb) = (f(a)?, f(b)?);
    let mut evaluations: usize = 2;
    if !(fa.is_finite() && fb.is_finite()) {
        return Err(fail(format!(
            "f is not finite at an end: f(a) = {fa}, f(b) = {fb}"
        )));
    }
    if fa == 0.0 {
        return Ok(RootInfo {
            root: a,
            value: 0.0,
            evaluations,
        });
    }
    if fb == 0.0 {
        return Ok(RootInfo {
            root: b,
            value: 0.0,
            evaluations,
        });
    }
    if fa.signum() == fb.signum() {
        return Err(fail(format!(
            "no sign change: f(a) = {fa:e}, f(b) = {fb:e}"
        )));
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    while evaluations < params.max_iterations + 2 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + params.rel_tol * b.abs() + params.abs_tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(RootInfo {
                root: b,
                value: fb,
                evaluations,
            });
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolate: secant if only two distinct points, else inverse
            // quadratic.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
        evaluations += 1;
        if !fb.is_finite() {
            return Err(fail(format!("f({b}) = {fb} is not finite")));
        }
    }
    Err(fail(format!(
        "no convergence in {} iterations",
        params.max_iterations
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_known_roots_to_tolerance() {
        let p = BrentParams::default();
        let r = brent(|x| Ok(x * x - 2.0), 0.0, 2.0, &p).unwrap();
        assert!((r.root - 2f64.sqrt()).abs() <= 2.0 * (1e-10 * 2f64.sqrt()));
        let r = brent(|x| Ok(x.cos() - x), 0.0, 1.0, &p).unwrap();
        assert!((r.root - 0.739_085_133_215_160_6).abs() < 1e-10);
        // A nasty one: flat near the root.
        let r = brent(|x| Ok((x - 1.0).powi(3)), 0.0, 3.0, &p).unwrap();
        assert!((r.root - 1.0).abs() < 1e-3, "{}", r.root);
        assert!(r.evaluations < 200);
    }

    #[test]
    fn refuses_a_bracket_without_sign_change() {
        let e = brent(|x| Ok(x * x + 1.0), -1.0, 1.0, &BrentParams::default()).unwrap_err();
        assert!(e.to_string().contains("no sign change"), "{e}");
    }

    #[test]
    fn passes_errors_on() {
        let e = brent(
            |_| Err(Error::invalid("x", 1.0, "nothing")),
            0.0,
            1.0,
            &BrentParams::default(),
        );
        assert!(matches!(e, Err(Error::InvalidParameter { .. })));
    }
}
