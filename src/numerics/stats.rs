//! Goodness of fit for weighted least squares with Gaussian errors: the
//! chi-square p-value and the information criteria AIC and AICc.
//!
//! For `n` residuals `(model_i - observed_i) / sd_i` with known sds and `k`
//! fitted parameters, `chi2 = sum residual_i^2` follows the chi-square
//! distribution with `n - k` degrees of freedom if the model is right (and
//! linear enough near the minimum). Then:
//!
//! - **p-value** `P(X >= chi2) = Q((n - k) / 2, chi2 / 2)`, the regularized
//!   upper incomplete gamma function ([`gamma_q`]);
//! - **AIC** `= chi2 + 2 k` (`-2 ln L` up to a constant that is the same
//!   for every model of the same data, so only differences matter; Akaike
//!   1974), plus `sum ln(sd_eff,i^2 / sd_i^2)` where the weights depend on
//!   the model ([`GoodnessOfFit::with_variance_term`]);
//! - **AICc** `= AIC + 2 k (k + 1) / (n - k - 1)`, the small-sample
//!   correction (Hurvich and Tsai 1989), undefined for `n <= k + 1`.

use serde::Serialize;

/// `ln Gamma(x)` for `x > 0` (Lanczos, g = 7, 9 terms; relative error
/// about `1e-15`).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Gamma(x) Gamma(1 - x) = pi / sin(pi x).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let sum = G[1..]
        .iter()
        .enumerate()
        .fold(G[0], |s, (i, g)| s + g / (x + 1.0 + i as f64));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + sum.ln()
}

/// The regularized upper incomplete gamma function `Q(a, x) = Gamma(a, x)
/// / Gamma(a)` for `a > 0`, `x >= 0`: its series below `x = a + 1`, its
/// continued fraction (modified Lentz) above (Numerical Recipes, section
/// 6.2). Relative accuracy about `1e-14`.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let prefactor = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * prefactor).max(0.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let (mut c, mut d) = (1.0 / tiny, 1.0 / b);
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            d = if d.abs() < tiny { tiny } else { d };
            c = b + an / c;
            c = if c.abs() < tiny { tiny } else { c };
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        prefactor * h
    }
}

/// The goodness of fit of `n` weighted residuals with `k` fitted
/// parameters, with the reason for every value that is undefined.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoodnessOfFit {
    /// `chi2 = sum of residual^2`.
    pub chi_square: f64,
    /// Residuals.
    pub observations: usize,
    /// Fitted parameters (identifiable ones).
    pub parameters: usize,
    /// Degrees of freedom `n - k` (0 if `k >= n`).
    pub dof: usize,
    /// `chi2 / dof`; `None` without degrees of freedom.
    pub reduced_chi_square: Option<f64>,
    /// `P(chi2_dof >= chi2)`; `None` without degrees of freedom.
    pub p_value: Option<f64>,
    /// `chi2 + variance_term + 2 k`.
    pub aic: f64,
    /// `AIC + 2 k (k + 1) / (n - k - 1)`; `None` for `n <= k + 1`.
    pub aicc: Option<f64>,
    /// `sum ln(sd_eff,i^2 / sd_i^2)`: what weights that differ from the
    /// measured sds (effective variance) add to `-2 ln L`; 0 without.
    pub variance_term: f64,
    /// Why each `None` above is undefined, keyed by its name.
    pub undefined: std::collections::BTreeMap<&'static str, String>,
}

impl GoodnessOfFit {
    /// The statistics of `chi_square` over `observations` residuals with
    /// `parameters` fitted parameters (see the module docs).
    pub fn new(chi_square: f64, observations: usize, parameters: usize) -> GoodnessOfFit {
        let (n, k) = (observations, parameters);
        let dof = n.saturating_sub(k);
        let mut undefined = std::collections::BTreeMap::new();
        let counts = format!("{n} observations, {k} fitted parameters");
        let (reduced, p_value) = if dof > 0 {
            let nu = dof as f64;
            (
                Some(chi_square / nu),
                Some(gamma_q(nu / 2.0, chi_square / 2.0)),
            )
        } else {
            let why = format!("no degrees of freedom ({counts})");
            undefined.insert("reduced_chi_square", why.clone());
            undefined.insert("p_value", why);
            (None, None)
        };
        let aic = chi_square + 2.0 * k as f64;
        let aicc = if n > k + 1 {
            Some(aic + 2.0 * (k * (k + 1)) as f64 / (n - k - 1) as f64)
        } else {
            undefined.insert(
                "aicc",
                format!("needs more than k + 1 observations ({counts})"),
            );
            None
        };
        GoodnessOfFit {
            chi_square,
            observations: n,
            parameters: k,
            dof,
            reduced_chi_square: reduced,
            p_value,
            aic,
            aicc,
            variance_term: 0.0,
            undefined,
        }
    }

    /// The same with `term = sum ln(sd_eff,i^2 / sd_i^2)` added to AIC and
    /// AICc: with weights that depend on the model (effective variance),
    /// `-2 ln L = chi2 + sum ln(2 pi sd_eff,i^2)`, which is `chi2 + term` up
    /// to a constant of the data alone.
    pub fn with_variance_term(mut self, term: f64) -> GoodnessOfFit {
        self.variance_term = term;
        self.aic += term;
        self.aicc = self.aicc.map(|a| a + term);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_at_known_points() {
        assert!(ln_gamma(1.0).abs() < 1e-14);
        assert!(ln_gamma(2.0).abs() < 1e-14);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-14);
        // 10! = 3628800.
        assert!((ln_gamma(11.0) - 3_628_800f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.1) - 2.252_712_651_734_206).abs() < 1e-13);
    }

    #[test]
    fn p_values_in_closed_form() {
        // 2 dof: Q(1, x/2) = exp(-x/2), so chi2 = 14 gives exp(-7).
        let g = GoodnessOfFit::new(14.0, 3, 1);
        assert!((g.p_value.unwrap() / (-7f64).exp() - 1.0).abs() < 1e-12);
        // 1 dof: P(X >= x) = erfc(sqrt(x / 2)); at x = 3.841459 it is 0.05.
        let p = GoodnessOfFit::new(3.841_458_820_694_124, 2, 1)
            .p_value
            .unwrap();
        assert!((p - 0.05).abs() < 1e-12, "{p}");
        // 4 dof: Q(2, y) = (1 + y) exp(-y), both branches of gamma_q.
        for x in [0.5, 3.0, 9.0, 40.0] {
            let q = GoodnessOfFit::new(x, 6, 2).p_value.unwrap();
            let exact = (1.0 + x / 2.0) * (-x / 2.0).exp();
            assert!((q / exact - 1.0).abs() < 1e-12, "{x}: {q} {exact}");
        }
        assert_eq!(GoodnessOfFit::new(0.0, 5, 1).p_value, Some(1.0));
    }

    #[test]
    fn information_criteria_and_their_undefined_cases() {
        let g = GoodnessOfFit::new(10.0, 6, 2);
        assert_eq!(g.aic, 14.0);
        assert!((g.aicc.unwrap() - (14.0 + 12.0 / 3.0)).abs() < 1e-14);
        assert_eq!(g.reduced_chi_square, Some(2.5));
        let none = GoodnessOfFit::new(1.0, 2, 2);
        assert_eq!((none.dof, none.p_value, none.aicc), (0, None, None));
        assert!(none.undefined["p_value"].contains("no degrees of freedom"));
        assert!(none.undefined.contains_key("aicc"));
        // One dof: AICc is undefined too (n = k + 1).
        let one = GoodnessOfFit::new(1.0, 3, 2);
        assert!(one.p_value.is_some() && one.aicc.is_none());
    }
}
