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
    /// Function evaluations: [`brent`]'s include the two ends,
    /// [`brent_from`]'s do not.
    pub evaluations: usize,
}

/// Finds a root of `f` in `[lower, upper]`, where `f(lower)` and `f(upper)`
/// have opposite signs (or one is zero), by Brent's method (Brent 1973,
/// chapter 4). `f` may fail; its error is passed on.
pub fn brent<F>(mut f: F, lower: f64, upper: f64, params: &BrentParams) -> Result<RootInfo>
where
    F: FnMut(f64) -> Result<f64>,
{
    if !(lower.is_finite() && upper.is_finite()) {
        return Err(Error::RootFinding {
            lower,
            upper,
            reason: "the bracket is not finite".into(),
        });
    }
    let (fa, fb) = (f(lower)?, f(upper)?);
    let r = brent_from(f, (lower, fa), (upper, fb), params)?;
    Ok(RootInfo {
        evaluations: r.evaluations + 2,
        ..r
    })
}

/// [`brent`] from the bracket `[a, b]` with its end values `fa = f(a)` and
/// `fb = f(b)` already known (as a scan of `f` found them): the same
/// steps, without evaluating the ends again. Its evaluations count only
/// those it makes.
pub fn brent_from<F>(
    mut f: F,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
    params: &BrentParams,
) -> Result<RootInfo>
where
    F: FnMut(f64) -> Result<f64>,
{
    let fail = |reason: String| Error::RootFinding {
        lower: a,
        upper: b,
        reason,
    };
    if !(a.is_finite() && b.is_finite()) {
        return Err(fail("the bracket is not finite".into()));
    }
    let mut evaluations: usize = 0;
    if let Some(root) = end_root(a, b, fa, fb).map_err(fail)? {
        return Ok(RootInfo {
            evaluations,
            ..root
        });
    }
    let mut s = Bracket::new((a, fa), (b, fb));
    while evaluations < params.max_iterations {
        s.arrange();
        let tol = 2.0 * f64::EPSILON * s.b.abs() + params.rel_tol * s.b.abs() + params.abs_tol;
        let m = 0.5 * (s.c - s.b);
        if m.abs() <= tol || s.fb == 0.0 {
            return Ok(RootInfo {
                root: s.b,
                value: s.fb,
                evaluations,
            });
        }
        s.choose_step(m, tol);
        s.a = s.b;
        s.fa = s.fb;
        s.b += if s.d.abs() > tol {
            s.d
        } else {
            tol.copysign(m)
        };
        s.fb = f(s.b)?;
        evaluations += 1;
        if !s.fb.is_finite() {
            return Err(fail(format!("f({}) = {} is not finite", s.b, s.fb)));
        }
    }
    Err(fail(format!(
        "no convergence in {} iterations",
        params.max_iterations
    )))
}

/// The end values `f(a)`, `f(b)`: a root if one is zero, `None` if they
/// bracket one, the reason otherwise.
fn end_root(a: f64, b: f64, fa: f64, fb: f64) -> std::result::Result<Option<RootInfo>, String> {
    if !(fa.is_finite() && fb.is_finite()) {
        return Err(format!(
            "f is not finite at an end: f(a) = {fa}, f(b) = {fb}"
        ));
    }
    let at = |root: f64| {
        Some(RootInfo {
            root,
            value: 0.0,
            evaluations: 0,
        })
    };
    if fa == 0.0 {
        return Ok(at(a));
    }
    if fb == 0.0 {
        return Ok(at(b));
    }
    if fa.signum() == fb.signum() {
        return Err(format!("no sign change: f(a) = {fa:e}, f(b) = {fb:e}"));
    }
    Ok(None)
}

/// Brent's state: the best estimate `b`, the previous one `a`, the
/// contrapoint `c` (the root lies between `b` and `c`), their values, the
/// last step `d` and the one before `e`.
struct Bracket {
    a: f64,
    b: f64,
    c: f64,
    fa: f64,
    fb: f64,
    fc: f64,
    d: f64,
    e: f64,
}

impl Bracket {
    /// The start: `b` the upper end, `a` and the contrapoint `c` the lower.
    fn new((a, fa): (f64, f64), (b, fb): (f64, f64)) -> Bracket {
        Bracket {
            a,
            b,
            c: a,
            fa,
            fb,
            fc: fa,
            d: b - a,
            e: b - a,
        }
    }

    /// Keeps the root between `b` and `c`, and `b` the better of the two.
    fn arrange(&mut self) {
        if self.fb.signum() == self.fc.signum() {
            self.c = self.a;
            self.fc = self.fa;
            self.d = self.b - self.a;
            self.e = self.d;
        }
        if self.fc.abs() < self.fb.abs() {
            self.a = self.b;
            self.b = self.c;
            self.c = self.a;
            self.fa = self.fb;
            self.fb = self.fc;
            self.fc = self.fa;
        }
    }

    /// Sets the step `d` (and `e`): interpolation where it is safe and
    /// shrinks fast enough, bisection `m = (c - b) / 2` otherwise.
    fn choose_step(&mut self, m: f64, tol: f64) {
        let (a, b, c, fa, fb, fc) = (self.a, self.b, self.c, self.fa, self.fb, self.fc);
        if self.e.abs() >= tol && fa.abs() > fb.abs() {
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
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((self.e * q).abs()) {
                self.e = self.d;
                self.d = p / q;
            } else {
                self.d = m;
                self.e = m;
            }
        } else {
            self.d = m;
            self.e = m;
        }
    }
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
