//! Graded Gauss-Legendre rules for a coil's winding pack taken as a
//! continuous current density ([docs/model.md section 3](crate::model_doc#3-magnetic-actuation)).
//!
//! The field of the pack is `int int J B_loop(a, z') da dz'` over its
//! cross-section `[r_in, r_out] x [-L/2, L/2]`, `J = N I / ((r_out - r_in) L)`.
//! The integral along the axis is a current sheet's, in closed form
//! ([`super::sheet`]); the one over the radius is this module's. At a point
//! outside the pack, at `(rho, z)` in the coil's frame, the integrand is
//! analytic in `a` except where a loop passes through the point,
//! `alpha^2 = (a - rho)^2 + (z - z')^2 = 0`, nearest at `a = rho +- i delta_z`
//! with `delta_z` the axial distance from `z` to `[-L/2, L/2]` (for a point
//! in the bore or beside the coil, `delta_z = 0` and the singularity is the
//! real `a = rho`, outside the interval).
//!
//! An `n`-point Gauss-Legendre rule on an interval then errs by about
//! `r^(-2n)`, where `r > 1` is the parameter of the Bernstein ellipse
//! (foci at the interval's ends) through the nearest singularity (Trefethen,
//! *Approximation Theory and Approximation Practice*, ch. 19). Each interval
//! gets the order that brings `r^(-2n)` below the tolerance (with `e^-4` of
//! margin), up to [`MAX_ORDER`]; an interval that would need more is halved,
//! so the rule is graded toward a nearby singularity and its cost grows
//! only like the logarithm of the pack's size over the distance to it.

use crate::error::{Error, Result};
use crate::numerics::quadrature;

/// The default relative accuracy of the pack integral.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;

/// The highest Gauss-Legendre order used on one interval.
pub const MAX_ORDER: usize = 20;

/// Halvings allowed before a point is too close to the pack (its distance
/// below `2^-48` of the pack's size).
const MAX_DEPTH: u32 = 48;

/// The `n`-point Gauss-Legendre nodes and weights on `[-1, 1]`, `1 <= n <= MAX_ORDER`:
/// [`quadrature::cached`] (`P_n'` of the weights at the converged node,
/// computed once).
pub fn legendre(n: usize) -> &'static [(f64, f64)] {
    quadrature::cached(n)
}

/// The Bernstein-ellipse parameter `r >= 1` of the point `re + i im`
/// relative to `[lo, hi]`: `r = A + sqrt(A^2 - 1)` with `A` half the sum of
/// the point's distances to the ends over the half-width.
fn bernstein(lo: f64, hi: f64, re: f64, im: f64) -> f64 {
    let half = 0.5 * (hi - lo);
    let (x, y) = ((re - 0.5 * (lo + hi)) / half, im / half);
    let big = 0.5 * ((x - 1.0).hypot(y) + (x + 1.0).hypot(y));
    big + (big * big - 1.0).max(0.0).sqrt()
}

/// A rule on `[lo, hi]` (`lo < hi`) for an integrand analytic but at
/// `re +- i im`: nodes and weights (summing to `hi - lo`) appended to `out`,
/// graded as the module docs say for relative accuracy `tol`.
///
/// # Errors
/// [`Error::Numerical`] if the singularity is too close to the interval
/// (after `MAX_DEPTH` halvings).
pub fn graded_rule(
    lo: f64,
    hi: f64,
    singularity: (f64, f64),
    tol: f64,
    out: &mut Vec<(f64, f64)>,
) -> Result<()> {
    graded(lo, hi, singularity, tol.ln().abs() + 4.0, 0, out)
}

/// [`graded_rule`] with weights summing to 1 (the mean over `[lo, hi]`),
/// or the single node `lo` if the interval is empty (a winding of one
/// layer).
pub fn mean_rule(
    lo: f64,
    hi: f64,
    singularity: (f64, f64),
    tol: f64,
    out: &mut Vec<(f64, f64)>,
) -> Result<()> {
    if hi <= lo {
        out.push((lo, 1.0));
        return Ok(());
    }
    let first = out.len();
    graded_rule(lo, hi, singularity, tol, out)?;
    let width = hi - lo;
    for node in &mut out[first..] {
        node.1 /= width;
    }
    Ok(())
}

fn graded(
    lo: f64,
    hi: f64,
    (re, im): (f64, f64),
    digits: f64,
    depth: u32,
    out: &mut Vec<(f64, f64)>,
) -> Result<()> {
    let r = bernstein(lo, hi, re, im);
    let n = (digits / (2.0 * r.ln())).ceil();
    if n <= MAX_ORDER as f64 {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        for &(x, w) in legendre((n as usize).max(2)) {
            out.push((mid + half * x, half * w));
        }
        return Ok(());
    }
    if depth >= MAX_DEPTH {
        return Err(Error::Numerical {
            what: format!(
                "winding-pack quadrature on [{lo:e}, {hi:e}] m with a singularity at {re:e} +- {im:e}i m"
            ),
            residual: r - 1.0,
            tolerance: 0.0,
        });
    }
    let mid = 0.5 * (lo + hi);
    graded(lo, mid, (re, im), digits, depth + 1, out)?;
    graded(mid, hi, (re, im), digits, depth + 1, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_rule_meets_its_tolerance_next_to_a_pole() {
        // int_0^1 dx / ((x - re)^2 + im^2) = (atan((1 - re)/im) + atan(re/im)) / im.
        for (re, im) in [
            (0.5, 1.0),
            (0.5, 1e-3),
            (1.001, 0.0),
            (1.0 + 1e-6, 0.0),
            (-0.3, 0.2),
        ] {
            for tol in [1e-6, 1e-9, 1e-12] {
                let mut rule = Vec::new();
                graded_rule(0.0, 1.0, (re, im), tol, &mut rule).unwrap();
                let sum: f64 = rule
                    .iter()
                    .map(|&(x, w)| w / ((x - re).powi(2) + im * im))
                    .sum();
                let exact = if im > 0.0 {
                    (((1.0 - re) / im).atan() + (re / im).atan()) / im
                } else {
                    1.0 / (re - 1.0) - 1.0 / re
                };
                // x - re rounds to about 1e-16 absolute: allow for it next to the pole.
                let distance = if im > 0.0 { im } else { re - 1.0 };
                assert!(
                    (sum / exact - 1.0).abs() < tol.max(1e-15 / distance),
                    "({re}, {im}), tol {tol}: {sum} vs {exact} with {} nodes",
                    rule.len()
                );
                let total: f64 = rule.iter().map(|w| w.1).sum();
                assert!((total - 1.0).abs() < 1e-14);
            }
        }
        let mut rule = Vec::new();
        assert!(graded_rule(0.0, 1.0, (0.5, 0.0), 1e-10, &mut rule).is_err());
    }
}
