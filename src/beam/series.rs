//! The harmonic beam for short or stiff tails: a Taylor-series fundamental
//! solution.
//!
//! When every exponent is small, `|lambda_k| l < 1` (sperm numbers below
//! about 1), the four exponential modes of [`super::harmonic`] approach one
//! another and that basis loses about `3 log10(1 / Sp)` digits, and the
//! thrust, which vanishes like `Sp^4` relative to the beat, loses as many
//! again (at `Sp = 0.002` the modal thrust is 5 % off). This module solves the
//! same boundary-value problem with a basis that is well conditioned there:
//! the columns of the fundamental matrix `exp(A (xi - xi_j))` of the
//! dimensionless system, from the joint.
//!
//! With `xi = (x - x_0) / l`, `y = Y / l`, `m = M l / (E I)`,
//! `q = Q l^2 / (E I)`:
//!
//! ```text
//! y'   = psi + eps q        eps = E I / (kappa G A l^2)
//! psi' = m
//! m'   = -q - r psi         r   = w^2 rho_t I l^2 / (E I)
//! q'   = b y                b   = (i w zeta_n - w^2 rho_t A) l^4 / (E I)
//! ```
//!
//! Every entry of `A` is at most 1 in modulus where this path is used, so
//! the Taylor series of `exp(A d)`, `|d| <= 1`, converges like `1 / k!`
//! without cancellation. Integrals over the tail use 16-point
//! Gauss-Legendre quadrature, exact to round-off for these entire functions
//! of small exponent (the neglected Taylor order is beyond 31).

use super::End;
use super::harmonic::HarmonicBeam;
use crate::error::{Error, Result};
use crate::numerics::quadrature::{self, WeightDerivative};
use num_complex::Complex64 as C;
use std::sync::OnceLock;

/// Largest number of Taylor terms; `1 / 40! < 1e-47`.
const MAX_TERMS: usize = 40;

/// Joint moment and shear for unit joint deflection and rotation (SI), and
/// the dimensionless joint states of the two unit solutions.
pub(crate) struct SeriesResponse {
    pub(crate) moment: [C; 2],
    pub(crate) shear: [C; 2],
    pub(crate) unit_y: [C; 4],
    pub(crate) unit_psi: [C; 4],
}

/// A tail on `[x0, x0 + l]` in dimensionless form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SeriesTail {
    /// The entries of `A` other than its constant ones: `eps`, `-r`, `b`.
    eps: f64,
    minus_r: f64,
    b: C,
    len: f64,
    x0: f64,
    /// `xi` of the joint: 0 or 1.
    xi_joint: f64,
    ei: f64,
    omega: f64,
    beta: C,
    rho_i: f64,
}

/// The dimensionless coefficients `(eps, r, b)` of a beam on a tail of
/// length `len`.
pub(crate) fn coefficients(beam: &HarmonicBeam, len: f64) -> (f64, f64, C) {
    let s = beam.section();
    let ei = s.bending_stiffness;
    let w = beam.omega();
    (
        ei * s.shear_compliance / (len * len),
        w * w * s.rotary_inertia * len * len / ei,
        beam.beta() * (len.powi(4) / ei),
    )
}

impl SeriesTail {
    pub(crate) fn new(beam: &HarmonicBeam, x0: f64, x1: f64, joint: End) -> SeriesTail {
        let len = x1 - x0;
        let (eps, r, b) = coefficients(beam, len);
        SeriesTail {
            eps,
            minus_r: -r,
            b,
            len,
            x0,
            xi_joint: if joint == End::Lower { 0.0 } else { 1.0 },
            ei: beam.section().bending_stiffness,
            omega: beam.omega(),
            beta: beam.beta(),
            rho_i: beam.section().rotary_inertia,
        }
    }

    /// `A s` ([`product`]).
    fn apply(&self, s: &[C; 4]) -> [C; 4] {
        product(self.eps, self.minus_r, self.b, s)
    }

    /// `exp(A d) s` by its Taylor series, `|d| <= 1`, summed until a term's
    /// size is at most `1e-18` of the sum's.
    ///
    /// The sum's size is computed only once the term is within `1.1e-18`
    /// of `size(s) + sum of the terms' sizes`, a bound on it (the triangle
    /// inequality, with rounding below `1e-13` relative): before that the
    /// test cannot pass, so the terms and the sum are those of testing at
    /// every term.
    fn propagate(&self, s: [C; 4], d: f64) -> [C; 4] {
        let mut term = s;
        let mut sum = s;
        let size = |v: &[C; 4]| v.iter().map(|c| c.l1_norm()).sum::<f64>();
        let mut bound = size(&s);
        for k in 1..MAX_TERMS {
            let next = self.apply(&term);
            let f = d / k as f64;
            term = std::array::from_fn(|i| next[i] * f);
            for (x, t) in sum.iter_mut().zip(&term) {
                *x += t;
            }
            let term_size = size(&term);
            bound += term_size;
            if term_size <= 1.1e-18 * bound && term_size <= 1e-18 * size(&sum) {
                break;
            }
        }
        sum
    }

    /// Dimensionless state to SI `(Y, psi, M, Q)`.
    fn in_si(&self, s: &[C; 4]) -> [C; 4] {
        let l = self.len;
        [
            s[0] * l,
            s[1],
            s[2] * (self.ei / l),
            s[3] * (self.ei / (l * l)),
        ]
    }

    /// The joint response: joint moment and shear per unit joint deflection
    /// (1 m) and per unit rotation (1 rad), SI, and the dimensionless joint
    /// states of those two solutions.
    pub(crate) fn joint_response(&self) -> Result<SeriesResponse> {
        let d = (1.0 - self.xi_joint) - self.xi_joint; // to the tip: +1 or -1
        // Columns of the fundamental matrix: the states at the tip of the
        // four unit joint states.
        let col = |j: usize| {
            let mut e = [C::default(); 4];
            e[j] = C::from(1.0);
            self.propagate(e, d)
        };
        let cols = [col(0), col(1), col(2), col(3)];
        // Tip M = Q = 0: [[P_22, P_23], [P_32, P_33]] (m, q) = -(P_2j, P_3j) for j = 0, 1.
        let (p22, p23, p32, p33) = (cols[2][2], cols[3][2], cols[2][3], cols[3][3]);
        let det = p22 * p33 - p23 * p32;
        let scale = (p22 * p33).l1_norm() + (p23 * p32).l1_norm();
        if det.is_nan() || det.l1_norm() <= 1e-14 * scale {
            return Err(Error::Numerical {
                what: "tail boundary-value problem (series, singular tip block)".into(),
                residual: det.l1_norm() / scale,
                tolerance: 1e-14,
            });
        }
        let mq = |j: usize| {
            let (r2, r3) = (-cols[j][2], -cols[j][3]);
            ((r2 * p33 - p23 * r3) / det, (p22 * r3 - p32 * r2) / det)
        };
        let (my, qy) = mq(0);
        let (mp, qp) = mq(1);
        let one = C::from(1.0);
        let unit_y = [one / self.len, C::default(), my / self.len, qy / self.len];
        let unit_psi = [C::default(), one, mp, qp];
        let (sy, sp) = (self.in_si(&unit_y), self.in_si(&unit_psi));
        Ok(SeriesResponse {
            moment: [sy[2], sp[2]],
            shear: [sy[3], sp[3]],
            unit_y,
            unit_psi,
        })
    }

    fn xi(&self, x: f64) -> f64 {
        (x - self.x0) / self.len
    }

    /// SI state at `x` of the solution with dimensionless joint state `js`.
    pub(crate) fn state(&self, js: &[C; 4], x: f64) -> [C; 4] {
        self.in_si(&self.propagate(*js, self.xi(x) - self.xi_joint))
    }

    /// `dY/dx` at `x`: `dy/dxi = psi + eps q`.
    pub(crate) fn slope(&self, js: &[C; 4], x: f64) -> C {
        self.apply(&self.propagate(*js, self.xi(x) - self.xi_joint))[0]
    }

    /// The thrust integral `int <dY/dt dY/dx> dx = (w / 2) Re(i l^2
    /// int_0^1 y conj(y') dxi)` and the volume integrals of
    /// [`super::BeamSolution::load_integrals`], from one propagation of the
    /// joint state `js` to each node of the 16-point Gauss-Legendre rule.
    pub(crate) fn integrals(&self, js: &[C; 4]) -> (f64, (C, C)) {
        let mut total = C::default();
        let (mut iy, mut ixy, mut ipsi) = (C::default(), C::default(), C::default());
        let l = self.len;
        for &(xi, w) in gauss_legendre() {
            let s = self.propagate(*js, xi - self.xi_joint);
            let slope = self.apply(&s)[0];
            total += s[0] * slope.conj() * w;
            let y = s[0] * l;
            iy += y * (w * l);
            ixy += y * (w * l * (self.x0 + xi * l));
            ipsi += s[1] * (w * l);
        }
        let thrust = (C::i() * total).re * self.omega / 2.0 * self.len * self.len;
        let force = -self.beta * iy;
        let torque = -self.beta * ixy + ipsi * (self.omega * self.omega * self.rho_i);
        (thrust, (force, torque))
    }
}

/// `A s` for the matrix `A` of the module docs, rows `(0, 1, 0, eps)`,
/// `(0, 0, 1, 0)`, `(0, -r, 0, -1)` and `(b, 0, 0, 0)`, each row summed from
/// +0 in column order. These are the bits of the dense complex product
/// `sum_k A_ik s_k`: a product with a zero entry is a signed zero, which
/// changes no sum started at +0; a product with the real entry `a` is
/// `(a x - 0 y, a y + 0 x)`, whose value is `(a x, a y)`; and `1 x`, `-1 x`
/// are exact.
fn product(eps: f64, minus_r: f64, b: C, s: &[C; 4]) -> [C; 4] {
    let zero = C::default();
    [
        (zero + s[1]) + s[3] * eps,
        zero + s[2],
        (zero + s[1] * minus_r) + -s[3],
        zero + b * s[0],
    ]
}

/// 16-point Gauss-Legendre nodes and weights on `[0, 1]`, increasing:
/// [`quadrature::gauss_legendre`] with `P_n'` of the weights at the last
/// Newton iterate, mapped by `xi = (1 - x) / 2`.
fn gauss_legendre() -> &'static [(f64, f64); 16] {
    static RULE: OnceLock<[(f64, f64); 16]> = OnceLock::new();
    RULE.get_or_init(|| {
        let rule = quadrature::gauss_legendre(16, WeightDerivative::AtLastIterate);
        std::array::from_fn(|i| ((1.0 - rule[i].0) / 2.0, rule[i].1 / 2.0))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dense matrix of [`product`].
    fn dense(eps: f64, r: f64, b: C) -> [[C; 4]; 4] {
        let zero = C::default();
        [
            [zero, C::from(1.0), zero, C::from(eps)],
            [zero, zero, C::from(1.0), zero],
            [zero, C::from(-r), zero, -C::from(1.0)],
            [b, zero, zero, zero],
        ]
    }

    fn bits(c: C) -> (u64, u64) {
        (c.re.to_bits(), c.im.to_bits())
    }

    #[test]
    fn the_product_has_the_bits_of_the_dense_sum() {
        // Signed zeros, ones, tiny and ordinary values in the state, and
        // matrices with and without their optional entries (eps, r).
        let values = [0.0, -0.0, 1.0, -2.5, 3.0e-7, -1.0e5, 5e-310, -0.1];
        let pick = |i: usize| C::new(values[i % 8], values[(i / 8) % 8]);
        for (eps, r) in [(0.0, 0.0), (1e-3, 0.2), (0.0, -0.5), (2.0, 0.0)] {
            let b = C::new(-0.3, 0.7);
            let a = dense(eps, r, b);
            for seed in 0..4096 {
                let s: [C; 4] = std::array::from_fn(|k| pick(seed * 7 + k * 13));
                let want: [C; 4] = std::array::from_fn(|i| (0..4).map(|k| a[i][k] * s[k]).sum());
                let got = product(eps, -r, b, &s);
                for i in 0..4 {
                    assert_eq!(bits(want[i]), bits(got[i]), "eps {eps}, r {r}, {s:?}");
                }
            }
        }
    }

    #[test]
    fn the_propagation_has_the_bits_of_testing_every_term() {
        // The loop that tests the sum's size at every term, with the dense
        // product, over steps of both signs and sizes up to 1.
        let reference = |a: &[[C; 4]; 4], s: [C; 4], d: f64| {
            let size = |v: &[C; 4]| v.iter().map(|c| c.l1_norm()).sum::<f64>();
            let (mut term, mut sum) = (s, s);
            for k in 1..MAX_TERMS {
                let next: [C; 4] = std::array::from_fn(|i| (0..4).map(|j| a[i][j] * term[j]).sum());
                term = std::array::from_fn(|i| next[i] * (d / k as f64));
                for (x, t) in sum.iter_mut().zip(&term) {
                    *x += t;
                }
                if size(&term) <= 1e-18 * size(&sum) {
                    break;
                }
            }
            sum
        };
        let mut stream = crate::numerics::random::Stream::new(7, 0);
        for case in 0..2000 {
            let mut u = || 2.0 * stream.uniform() - 1.0;
            let (eps, r, b) = (u().abs() * 0.5, u().abs(), C::new(u(), u()));
            let tail = SeriesTail {
                eps,
                minus_r: -r,
                b,
                len: 1.0,
                x0: 0.0,
                xi_joint: 0.0,
                ei: 1.0,
                omega: 1.0,
                beta: b,
                rho_i: 0.0,
            };
            let s: [C; 4] = std::array::from_fn(|_| C::new(u(), u()));
            let d = [1.0, -1.0, u(), 1e-3 * u()][case % 4];
            let want = reference(&dense(eps, r, b), s, d);
            let got = tail.propagate(s, d);
            for i in 0..4 {
                assert_eq!(bits(want[i]), bits(got[i]), "case {case}");
            }
        }
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let rule = gauss_legendre();
        let total: f64 = rule.iter().map(|&(_, w)| w).sum();
        assert!((total - 1.0).abs() < 1e-15);
        for p in [1, 7, 20, 31] {
            let q: f64 = rule.iter().map(|&(x, w)| w * x.powi(p)).sum();
            assert!((q - 1.0 / (p as f64 + 1.0)).abs() < 1e-15, "x^{p}");
        }
    }
}
