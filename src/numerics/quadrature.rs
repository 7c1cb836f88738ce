//! Gauss-Legendre quadrature on `[-1, 1]`: the one rule behind the beam's
//! tail integrals ([`crate::beam`]) and the coil's winding-pack integrals
//! ([`crate::magnet::pack`]).
//!
//! The `n`-point rule
//!
//! ```text
//! int_{-1}^{1} f(x) dx ~= sum_i w_i f(x_i)
//! ```
//!
//! is exact for polynomials of degree up to `2n - 1`. Its nodes `x_i` are
//! the roots of the Legendre polynomial `P_n`, found by Newton's method
//! from the guesses `cos(pi (i + 3/4) / (n + 1/2))` (Press et al.,
//! *Numerical Recipes*, 3rd ed., section 4.6.1, `gauleg`), with `P_n` from
//! the three-term recurrence
//!
//! ```text
//! k P_k(x) = (2k - 1) x P_{k-1}(x) - (k - 1) P_{k-2}(x)      (A&S 22.7.10)
//! (x^2 - 1) P_n'(x) = n (x P_n(x) - P_{n-1}(x))             (A&S 22.8.5)
//! ```
//!
//! and the weights
//!
//! ```text
//! w_i = 2 / ((1 - x_i^2) P_n'(x_i)^2)                       (A&S 25.4.29)
//! ```
//!
//! (Abramowitz & Stegun, *Handbook of Mathematical Functions*). Newton
//! stops when a step is below `1e-16` (or after 100 steps).
//!
//! Where `P_n'` is evaluated for the weight is a policy,
//! [`WeightDerivative`]: at the converged node, or at the last Newton
//! iterate (the evaluation that gave the last step, saving one recurrence).
//! The two agree to round-off but, for some `n`, not in the last bits, and
//! each caller's results are kept bit for bit with its own.

/// Largest number of Newton steps per node.
const MAX_NEWTON: usize = 100;

/// Newton stops once a step is smaller than this.
const STEP_TOLERANCE: f64 = 1e-16;

/// Where the derivative `P_n'` in the weight `2 / ((1 - x^2) P_n'(x)^2)`
/// is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WeightDerivative {
    /// At the converged node, one more evaluation of the recurrence (the
    /// winding-pack rules of [`crate::magnet::pack`]).
    AtNode,
    /// At the last Newton iterate, before the final step (the beam's
    /// 16-point rule on its tails).
    AtLastIterate,
}

/// The `n`-point Gauss-Legendre nodes and weights `(x_i, w_i)` on
/// `[-1, 1]`, nodes in decreasing order, weights summing to 2, with `P_n'`
/// of the weights evaluated as `derivative` says. `n = 0` gives no nodes.
pub fn gauss_legendre(n: usize, derivative: WeightDerivative) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..MAX_NEWTON {
            let (p, d) = legendre_and_derivative(n, x);
            dp = d;
            let step = p / d;
            x -= step;
            if step.abs() < STEP_TOLERANCE {
                break;
            }
        }
        if derivative == WeightDerivative::AtNode {
            dp = legendre_and_derivative(n, x).1;
        }
        rule.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    rule
}

/// The largest `n` of [`cached`].
pub const MAX_CACHED: usize = 32;

/// The `n`-point rule of [`gauss_legendre`] with `P_n'` at the converged
/// node ([`WeightDerivative::AtNode`]), computed once per `n`, for
/// `n <= MAX_CACHED` (hot loops that would otherwise recompute the nodes at
/// every call).
///
/// # Panics
/// If `n > MAX_CACHED` (a caller's constant, never user data).
pub fn cached(n: usize) -> &'static [(f64, f64)] {
    static RULES: std::sync::OnceLock<Vec<Vec<(f64, f64)>>> = std::sync::OnceLock::new();
    &RULES.get_or_init(|| {
        (0..=MAX_CACHED)
            .map(|n| gauss_legendre(n, WeightDerivative::AtNode))
            .collect()
    })[n]
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence (A&S 22.7.10,
/// 22.8.5; `x` not `+-1`).
fn legendre_and_derivative(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    const POLICIES: [WeightDerivative; 2] =
        [WeightDerivative::AtNode, WeightDerivative::AtLastIterate];

    /// `int_{-1}^{1} x^k dx`.
    fn monomial(k: usize) -> f64 {
        if k.is_multiple_of(2) {
            2.0 / (k + 1) as f64
        } else {
            0.0
        }
    }

    #[test]
    fn exact_up_to_degree_2n_minus_1_and_not_beyond() {
        for derivative in POLICIES {
            for n in 1..=20 {
                let rule = gauss_legendre(n, derivative);
                assert_eq!(rule.len(), n);
                let total: f64 = rule.iter().map(|&(_, w)| w).sum();
                assert!(
                    (total - 2.0).abs() < 1e-14,
                    "n = {n}: weights sum to {total}"
                );
                for k in 0..2 * n {
                    let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                    let exact = monomial(k);
                    assert!((sum - exact).abs() < 1e-14, "n = {n}, x^{k}: {sum}");
                }
                // Degree 2n is not exact: the rule falls short by
                // 2^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^2) (A&S 25.4.30).
                let k = 2 * n;
                let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                let c: f64 = (1..=n).map(|j| j as f64 / (n + j) as f64).product();
                let short = 2.0_f64.powi(k as i32 + 1) * c * c / (k + 1) as f64;
                let error = monomial(k) - sum;
                assert!(
                    (error / short - 1.0).abs() < 1e-3,
                    "n = {n}, x^{k}: {error}"
                );
            }
        }
    }

    #[test]
    fn known_nodes_and_weights() {
        for derivative in POLICIES {
            let two = gauss_legendre(2, derivative);
            let r = 1.0 / 3.0_f64.sqrt();
            assert!((two[0].0 - r).abs() < 1e-15 && (two[1].0 + r).abs() < 1e-15);
            assert!((two[0].1 - 1.0).abs() < 1e-15 && (two[1].1 - 1.0).abs() < 1e-15);
            let three = gauss_legendre(3, derivative);
            let r = 0.6_f64.sqrt();
            assert!((three[0].0 - r).abs() < 1e-15 && three[1].0.abs() < 1e-15);
            assert!((three[0].1 - 5.0 / 9.0).abs() < 1e-15);
            assert!((three[1].1 - 8.0 / 9.0).abs() < 1e-15);
            // The largest node of the 16-point rule (A&S table 25.4).
            let sixteen = gauss_legendre(16, derivative);
            assert!((sixteen[0].0 - 0.989_400_934_991_650).abs() < 1e-15);
            assert!((sixteen[0].1 - 0.027_152_459_411_754_095).abs() < 1e-15);
        }
    }

    #[test]
    fn the_two_weight_policies_agree_to_round_off() {
        for n in 1..=20 {
            let a = gauss_legendre(n, WeightDerivative::AtNode);
            let b = gauss_legendre(n, WeightDerivative::AtLastIterate);
            for (p, q) in a.iter().zip(&b) {
                assert_eq!(p.0.to_bits(), q.0.to_bits(), "n = {n}: nodes");
                assert!((p.1 / q.1 - 1.0).abs() < 5e-14, "n = {n}: weights");
            }
        }
    }
}
