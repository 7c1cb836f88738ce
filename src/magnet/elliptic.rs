//! Complete elliptic integrals by the arithmetic-geometric mean.
//!
//! With parameter `m = k^2` and complementary parameter `m1 = 1 - m`:
//! `K(m) = int_0^(pi/2) dt / sqrt(1 - m sin^2 t)`,
//! `E(m) = int_0^(pi/2) sqrt(1 - m sin^2 t) dt` and Bulirsch's
//! `D(m) = (K - E) / m = int_0^(pi/2) sin^2 t / sqrt(1 - m sin^2 t) dt`.
//!
//! The AGM (Abramowitz & Stegun 17.6): `a_0 = 1`, `b_0 = sqrt(m1)`,
//! `c_0 = sqrt(m)`, `a_(n+1) = (a_n + b_n) / 2`, `b_(n+1) = sqrt(a_n b_n)`,
//! and `K = pi / (2 a_N)`, `K - E = K sum_n 2^(n-1) c_n^2`. The caller passes
//! `m` and `m1` separately, each computed without cancellation, so that `K`
//! keeps full precision as `m -> 1` (next to a wire, where `K ~ ln(4 /
//! sqrt(m1))`), and `c_(n+1) = c_n^2 / (4 a_(n+1))` replaces the difference
//! `(a_n - b_n) / 2`, so that `D` keeps full precision as `m -> 0` (on the
//! axis of a loop).

use std::f64::consts::FRAC_PI_2;

/// `K(m)`, `E(m)` and `D(m) = (K - E) / m` for `0 <= m < 1`, given both
/// `m` and `m1 = 1 - m` (`m1 > 0`).
pub fn complete_k_e_d(m: f64, m1: f64) -> (f64, f64, f64) {
    let (mut a, mut b) = (1.0f64, m1.sqrt());
    // First step: c_1 = c_0^2 / (4 a_1) = m / (4 a_1), so c_1^2 / m = m / (16 a_1^2),
    // exact for small m where (a_0 - b_0) / 2 would cancel.
    let a1 = 0.5 * (a + b);
    let b1 = (a * b).sqrt();
    // sum_{n>=0} 2^(n-1) c_n^2 / m: 1/2 from n = 0, then n = 1.
    let mut sum_over_m = 0.5 + m / (16.0 * a1 * a1);
    (a, b) = (a1, b1);
    // Later c_n = (a_(n-1) - b_(n-1)) / 2 are O(m^(2^(n-1))): their rounding
    // is far below the sum's, so the plain difference serves.
    let mut weight = 1.0;
    let inv_m = if m > 0.0 { 1.0 / m } else { 0.0 };
    for _ in 0..40 {
        if (a - b).abs() <= 1e-15 * a {
            break;
        }
        let c = 0.5 * (a - b);
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
        weight *= 2.0;
        sum_over_m += weight * c * c * inv_m;
    }
    let k = FRAC_PI_2 / a;
    let d = k * sum_over_m;
    (k, k - m * d, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Trapezoid rule on the periodic integrands: exponentially convergent
    /// for m < 1, an independent route to K, E and D.
    fn by_quadrature(m: f64) -> (f64, f64, f64) {
        let n = 4000;
        let (mut k, mut e, mut d) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let t = std::f64::consts::PI * i as f64 / n as f64;
            let s2 = t.sin().powi(2);
            let delta = (1.0 - m * s2).sqrt();
            k += 1.0 / delta;
            e += delta;
            d += s2 / delta;
        }
        let h = std::f64::consts::PI / n as f64 / 2.0;
        (k * h, e * h, d * h)
    }

    #[test]
    fn against_quadrature_and_tables() {
        for m in [0.0, 1e-9, 0.1, 0.5, 0.9, 0.99] {
            let (k, e, d) = complete_k_e_d(m, 1.0 - m);
            let (qk, qe, qd) = by_quadrature(m);
            // The 4000-term sums carry about 1e-14 of rounding.
            assert!((k / qk - 1.0).abs() < 5e-14, "K({m})");
            assert!((e / qe - 1.0).abs() < 5e-14, "E({m})");
            assert!((d / qd - 1.0).abs() < 5e-14, "D({m})");
        }
        // Abramowitz & Stegun table 17.1.
        let (k, e, _) = complete_k_e_d(0.5, 0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-15);
        assert!((e - 1.350_643_881_047_675_5).abs() < 1e-15);
        assert_eq!(
            complete_k_e_d(0.0, 1.0),
            (FRAC_PI_2, FRAC_PI_2, FRAC_PI_2 / 2.0)
        );
    }

    #[test]
    fn logarithmic_limit_next_to_a_wire() {
        // K = L + (m1/4)(L - 1) + O(m1^2 L), L = ln(4 / sqrt(m1)); E = 1 + (m1/2)(L - 1/2).
        for m1 in [1e-8f64, 1e-12, 1e-16] {
            let l = (4.0 / m1.sqrt()).ln();
            let (k, e, _) = complete_k_e_d(1.0 - m1, m1);
            assert!(
                (k - (l + m1 / 4.0 * (l - 1.0))).abs() < 1e-14 * l,
                "m1 = {m1}"
            );
            // E = K - m D cancels to about eps K here.
            assert!(
                (e - (1.0 + m1 / 2.0 * (l - 0.5))).abs() < 1e-15 * l * 4.0,
                "m1 = {m1}"
            );
        }
    }

    #[test]
    fn d_has_its_series_near_zero() {
        // D = (pi/4)(1 + 3m/8 + 15 m^2 / 64 + ...).
        for m in [1e-12f64, 1e-6, 1e-3] {
            let (_, _, d) = complete_k_e_d(m, 1.0 - m);
            let series = std::f64::consts::FRAC_PI_4 * (1.0 + 3.0 * m / 8.0 + 45.0 * m * m / 192.0);
            assert!(
                (d / series - 1.0).abs() < 1e-15 + m.powi(3),
                "m = {m}: {d} vs {series}"
            );
        }
    }
}
