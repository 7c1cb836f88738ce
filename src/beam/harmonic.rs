//! First-harmonic response of a Timoshenko-Rayleigh tail ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)).
//!
//! With every field `X(x, t) = Re(X^(x) e^(i w t))`, the state
//! `s = (Y, psi, M, Q)` (lateral deflection, cross-section rotation, bending
//! moment, shear force; lab frame, primes are `d/dx`) obeys the
//! constant-coefficient system
//!
//! ```text
//! Y'   = psi + Q / (kappa G A)
//! psi' = M / (E I)
//! M'   = -Q - w^2 rho_t I psi
//! Q'   = beta Y,            beta = i w zeta_n - w^2 rho_t A
//! ```
//!
//! i.e. paper Eq. 1 loaded by the RFT normal drag `-i w zeta_n Y` and with the
//! shear, rotary-inertia and mass corrections of paper Eq. 6. Euler-Bernoulli
//! is the limit `1 / (kappa G A) = 0`, `rho_t = 0`.
//!
//! # Exact solution
//! Seeking `s = v e^(lambda x)` and eliminating `Q = beta Y / lambda`,
//! `psi = (lambda - beta c_s / lambda) Y` (`c_s = 1 / (kappa G A)`) and
//! `M = E I lambda psi` gives the characteristic equation, a quadratic in
//! `mu = lambda^2`:
//!
//! ```text
//! E I mu^2 + (w^2 rho_t I - E I beta c_s) mu + beta (1 - w^2 rho_t I c_s) = 0
//! ```
//!
//! Its roots `mu_1, mu_2` give the four exponents `+-sqrt(mu_1)`,
//! `+-sqrt(mu_2)`. To keep the basis bounded at any sperm number, a mode
//! with `Re lambda >= 0` is written `e^(lambda (x - x_1))` (anchored at the
//! upper end) and one with `Re lambda < 0` as `e^(lambda (x - x_0))`
//! (anchored at the lower end): every basis function has modulus <= 1 on
//! `[x_0, x_1]`, so no exponential ever grows and the boundary-value problem
//! stays well conditioned as `Sp -> inf`. As `Sp -> 0` the four modes
//! approach one another and the basis loses about `3 log10(1/Sp)` digits, so
//! where every `|lambda_k| l < 1` the same problem is solved instead with the
//! Taylor-series fundamental solution of `super::series`, which is well
//! conditioned there (the thrust of the angle-driven filament is then right
//! to 1e-9 down to `Sp = 0.002`, where the modal basis was 5 % off).
//!
//! Integrals over the tail of products of modes (the mean thrust, the lateral
//! force and moment) are evaluated in closed form, (`exp_integral`).

use super::BeamModel;
use super::series::SeriesTail;
use crate::error::{Error, Result};
use crate::swimmer::Tail;
use num_complex::Complex64 as C;

/// Section properties entering the beam equations (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Bending stiffness `E I` (N m^2).
    pub bending_stiffness: f64,
    /// Shear compliance `1 / (kappa G A)` (1/N); 0 for Euler-Bernoulli.
    pub shear_compliance: f64,
    /// Mass per length `rho_t A` (kg/m); 0 for Euler-Bernoulli.
    pub mass_per_length: f64,
    /// Rotary inertia per length `rho_t I` (kg m); 0 for Euler-Bernoulli.
    pub rotary_inertia: f64,
}

impl Section {
    /// The section of `tail` under the beam theory `model`.
    pub fn new(tail: &Tail, model: BeamModel) -> Section {
        let ei = tail.bending_stiffness();
        match model {
            BeamModel::EulerBernoulli => Section {
                bending_stiffness: ei,
                shear_compliance: 0.0,
                mass_per_length: 0.0,
                rotary_inertia: 0.0,
            },
            BeamModel::TimoshenkoRayleigh => Section {
                bending_stiffness: ei,
                shear_compliance: 1.0 / (tail.shear_coefficient * tail.shear_modulus * tail.area()),
                mass_per_length: tail.density * tail.area(),
                rotary_inertia: tail.density * tail.second_moment(),
            },
        }
    }
}

/// Which end of the interval `[x_0, x_1]` a tail is clamped at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// The lower end `x_0` (tail A: clamped at `+a_h`, tip at `+a_h + l`).
    Lower,
    /// The upper end `x_1` (tail B: tip at `-a_h - l`, clamped at `-a_h`).
    Upper,
}

/// The beam operator of one tail at one angular frequency: its four modes.
#[derive(Debug, Clone, Copy)]
pub struct HarmonicBeam {
    section: Section,
    omega: f64,
    /// `beta = i w zeta_n - w^2 rho_t A`.
    beta: C,
    /// Exponents: `[sqrt(mu_1), -sqrt(mu_1), sqrt(mu_2), -sqrt(mu_2)]`, the
    /// principal root having `Re >= 0`.
    lambda: [C; 4],
    /// Mode vectors `(Y, psi, M, Q)` with `Y = 1`.
    vector: [[C; 4]; 4],
}

impl HarmonicBeam {
    /// The modes of a tail of section `section` with normal drag coefficient
    /// `zeta_n` (N s/m^2) at angular frequency `omega` (rad/s, > 0).
    pub fn new(section: Section, zeta_n: f64, omega: f64) -> Result<Self> {
        crate::error::require_positive("omega", omega)?;
        crate::error::require_positive("zeta_n", zeta_n)?;
        let Section {
            bending_stiffness: ei,
            shear_compliance: cs,
            rotary_inertia: rho_i,
            ..
        } = section;
        let beta = C::new(-omega * omega * section.mass_per_length, omega * zeta_n);
        let w2ri = omega * omega * rho_i;
        // E I mu^2 + b mu + c = 0.
        let b = C::from(w2ri) - beta * (ei * cs);
        let c = beta * (1.0 - w2ri * cs);
        let [mu1, mu2] = quadratic_roots(C::from(ei), b, c);
        let mut lambda = [C::default(); 4];
        let mut vector = [[C::default(); 4]; 4];
        for (j, mu) in [mu1, mu2].into_iter().enumerate() {
            let s = csqrt(mu);
            for (k, l) in [(2 * j, s), (2 * j + 1, -s)] {
                if l.norm() == 0.0 || !l.is_finite() {
                    return Err(Error::Numerical {
                        what: "beam exponents (degenerate characteristic roots)".into(),
                        residual: l.norm(),
                        tolerance: 0.0,
                    });
                }
                let q = beta / l;
                let psi = l - q * cs;
                lambda[k] = l;
                vector[k] = [C::from(1.0), psi, psi * l * ei, q];
            }
        }
        Ok(HarmonicBeam {
            section,
            omega,
            beta,
            lambda,
            vector,
        })
    }

    /// The four exponents `lambda_k` (1/m).
    pub fn exponents(&self) -> [C; 4] {
        self.lambda
    }

    /// The section the beam was built with.
    pub fn section(&self) -> Section {
        self.section
    }

    /// Angular frequency (rad/s).
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// `beta = i w zeta_n - w^2 rho_t A` (N/m^2): `Q' = beta Y`.
    pub fn beta(&self) -> C {
        self.beta
    }

    /// Where mode `k` is anchored on `[x0, x1]`: the end at which its modulus
    /// is 1.
    fn anchor(&self, k: usize, x0: f64, x1: f64) -> f64 {
        if self.lambda[k].re >= 0.0 { x1 } else { x0 }
    }

    /// The response of a tail occupying `[x0, x1]` with a free tip at one end
    /// (`M = Q = 0`) and clamped at `joint`: the two solutions with unit joint
    /// deflection and unit joint rotation, and the joint moment and shear
    /// they produce (the tail's dynamic stiffness).
    ///
    /// Uses the bounded exponential basis, except for short or stiff tails
    /// (every `|lambda_k| l < 1`, and the dimensionless coefficients of
    /// `series` at most 1), where that basis is ill conditioned and
    /// the Taylor-series fundamental solution is used instead.
    pub fn clamped_free(&self, x0: f64, x1: f64, joint: End) -> Result<JointResponse> {
        let method = if self.series_suits(x1 - x0) {
            Method::Series
        } else {
            Method::Modal
        };
        self.clamped_free_with(x0, x1, joint, method)
    }

    /// True where the series path is accurate and the modal one is not:
    /// [`Self::clamped_free`] of a tail of length `len` takes it.
    pub(crate) fn series_suits(&self, len: f64) -> bool {
        let (eps, r, b) = super::series::coefficients(self, len);
        self.lambda.iter().all(|l| l.norm_sqr() * len * len < 1.0)
            && eps <= 1.0
            && r <= 1.0
            && b.norm_sqr() <= 1.0
    }

    /// [`Self::clamped_free`] with the method forced.
    pub(crate) fn clamped_free_with(
        &self,
        x0: f64,
        x1: f64,
        joint: End,
        method: Method,
    ) -> Result<JointResponse> {
        if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
            return Err(Error::invalid(
                "tail interval length",
                x1 - x0,
                "a finite value > 0",
            ));
        }
        match method {
            Method::Series => self.series_response(x0, x1, joint),
            Method::Modal => self.modal_response(x0, x1, joint),
        }
    }

    /// [`Self::clamped_free`] by the Taylor-series fundamental solution of
    /// `super::series`.
    fn series_response(&self, x0: f64, x1: f64, joint: End) -> Result<JointResponse> {
        let tail = SeriesTail::new(self, x0, x1, joint);
        let super::series::SeriesResponse {
            moment,
            shear,
            unit_y,
            unit_psi,
        } = tail.joint_response()?;
        Ok(JointResponse {
            beam: *self,
            x0,
            x1,
            joint,
            repr: Repr::Series {
                tail,
                unit_y,
                unit_psi,
            },
            moment,
            shear,
        })
    }

    /// [`Self::clamped_free`] in the bounded exponential basis: the 4x4
    /// boundary-value problem (tip `M = Q = 0`, unit joint deflection or
    /// rotation), rows equilibrated, solved for both unit solutions.
    fn modal_response(&self, x0: f64, x1: f64, joint: End) -> Result<JointResponse> {
        let ends = self.end_values(x1 - x0);
        let (ji, ti) = match joint {
            End::Lower => (0, 1),
            End::Upper => (1, 0),
        };
        let ej: [C; 4] = std::array::from_fn(|k| ends[k][ji]);
        let et: [C; 4] = std::array::from_fn(|k| ends[k][ti]);
        let (a, rhs) = self.boundary_system(&ej, &et)?;
        let coef = solve4(a, rhs).ok_or_else(|| Error::Numerical {
            what: "tail boundary-value problem (singular matrix)".into(),
            residual: f64::INFINITY,
            tolerance: 0.0,
        })?;
        let unit_y: [C; 4] = std::array::from_fn(|k| coef[k][0]);
        let unit_psi: [C; 4] = std::array::from_fn(|k| coef[k][1]);
        let joint_value = |c: &[C; 4], comp: usize| -> C {
            (0..4).map(|k| c[k] * self.vector[k][comp] * ej[k]).sum()
        };
        Ok(JointResponse {
            beam: *self,
            x0,
            x1,
            joint,
            moment: [joint_value(&unit_y, 2), joint_value(&unit_psi, 2)],
            shear: [joint_value(&unit_y, 3), joint_value(&unit_psi, 3)],
            repr: Repr::Modal {
                ends,
                unit_y,
                unit_psi,
            },
        })
    }

    /// Basis values `E_k(x0)`, `E_k(x1)` on an interval of length `len`: 1
    /// at a mode's anchor, `e^(-|..|)` at the other end.
    fn end_values(&self, len: f64) -> [[C; 2]; 4] {
        std::array::from_fn(|k| {
            let l = self.lambda[k];
            if l.re >= 0.0 {
                [(-l * len).exp(), C::from(1.0)]
            } else {
                [C::from(1.0), (l * len).exp()]
            }
        })
    }

    /// The boundary conditions on the mode coefficients, from the basis
    /// values at the joint `ej` and at the tip `et`: rows tip `M = 0`, tip
    /// `Q = 0`, joint `Y = Y_j`, joint `psi = psi_j`, with the right-hand
    /// sides of the unit deflection and the unit rotation; each row (one
    /// physical quantity with its own unit) divided by its largest entry.
    fn boundary_system(&self, ej: &[C; 4], et: &[C; 4]) -> Result<(Matrix4, Rhs4)> {
        let mut a = [[C::default(); 4]; 4];
        for k in 0..4 {
            let v = &self.vector[k];
            a[0][k] = v[2] * et[k];
            a[1][k] = v[3] * et[k];
            a[2][k] = v[0] * ej[k];
            a[3][k] = v[1] * ej[k];
        }
        let mut rhs = [[C::default(); 2]; 4];
        rhs[2][0] = C::from(1.0);
        rhs[3][1] = C::from(1.0);
        // Equilibrate: each row is one physical quantity with its own unit.
        for (row, b) in a.iter_mut().zip(rhs.iter_mut()) {
            // The 1-norm |re| + |im| avoids four hypot calls per row.
            let scale = row.iter().map(|v| v.l1_norm()).fold(0.0, f64::max);
            if !(scale.is_finite() && scale > 0.0) {
                return Err(Error::Numerical {
                    what: "tail boundary-value problem (row scale)".into(),
                    residual: scale,
                    tolerance: 0.0,
                });
            }
            let inv = 1.0 / scale;
            row.iter_mut().for_each(|v| *v *= inv);
            b.iter_mut().for_each(|v| *v *= inv);
        }
        Ok((a, rhs))
    }
}

/// Principal square root (`Re >= 0`), by the half-angle formulas rather
/// than through polar form: `t = sqrt((|x| + |z|) / 2)`, then
/// `(t, y / 2t)` for `x >= 0` and `(|y| / 2t, sign(y) t)` otherwise. Same
/// branch cut as [`num_complex::Complex::sqrt`] (tested), a fraction of
/// the cost (no atan2, no sin/cos).
fn csqrt(z: C) -> C {
    let (x, y) = (z.re, z.im);
    let m = x.abs().max(y.abs());
    if m == 0.0 {
        return C::default();
    }
    let modulus = m * ((x / m).powi(2) + (y / m).powi(2)).sqrt();
    let t = ((x.abs() + modulus) / 2.0).sqrt();
    if x >= 0.0 {
        C::new(t, y / (2.0 * t))
    } else {
        C::new(y.abs() / (2.0 * t), t.copysign(y))
    }
}

/// The two roots of `a z^2 + b z + c = 0` (complex), without cancellation.
fn quadratic_roots(a: C, b: C, c: C) -> [C; 2] {
    let d = csqrt(b * b - a * c * 4.0);
    // Choose the sign that adds |b| and |d| rather than cancelling them.
    let q = if (b.conj() * d).re >= 0.0 {
        -(b + d) * 0.5
    } else {
        -(b - d) * 0.5
    };
    [q / a, c / q]
}

/// A 4x4 complex matrix, by rows.
type Matrix4 = [[C; 4]; 4];
/// Two right-hand sides of a 4x4 system, by rows.
type Rhs4 = [[C; 2]; 4];

/// Solves `a x = b` (4x4, two right-hand sides) by Gaussian elimination with
/// partial pivoting on the 1-norm `|re| + |im|`. `None` if a pivot vanishes.
fn solve4(mut a: [[C; 4]; 4], mut b: [[C; 2]; 4]) -> Option<[[C; 2]; 4]> {
    for col in 0..4 {
        let p = (col..4).max_by(|&i, &j| a[i][col].l1_norm().total_cmp(&a[j][col].l1_norm()))?;
        let pivot = a[p][col].l1_norm();
        if pivot.is_nan() || pivot == 0.0 {
            return None;
        }
        a.swap(col, p);
        b.swap(col, p);
        let inv = a[col][col].inv();
        for r in col + 1..4 {
            let f = a[r][col] * inv;
            let (pivot_row, a_r) = (a[col], &mut a[r]);
            for (x, v) in a_r.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * v;
            }
            let (pivot_b, b_r) = (b[col], &mut b[r]);
            for (x, v) in b_r.iter_mut().zip(pivot_b) {
                *x -= f * v;
            }
        }
    }
    let mut x = [[C::default(); 2]; 4];
    for r in (0..4).rev() {
        for c in 0..2 {
            let mut s = b[r][c];
            for k in r + 1..4 {
                s -= a[r][k] * x[k][c];
            }
            x[r][c] = s / a[r][r];
        }
    }
    if x.iter().flatten().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

/// How a tail's boundary-value problem is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    /// Bounded exponential modes (any sperm number, best above about 1).
    Modal,
    /// Taylor-series fundamental solution (sperm numbers below about 1).
    Series,
}

/// The two unit solutions behind a joint response. (Kept unboxed, the
/// series variant larger: one is built per tail and point, and a box
/// would cost an allocation each.)
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Repr {
    /// Mode coefficients, and the modes' values `E_k(x0)`, `E_k(x1)`.
    Modal {
        ends: [[C; 2]; 4],
        unit_y: [C; 4],
        unit_psi: [C; 4],
    },
    /// Dimensionless joint states, propagated by series.
    Series {
        tail: SeriesTail,
        unit_y: [C; 4],
        unit_psi: [C; 4],
    },
}

/// One solution, in the representation it was solved in (unboxed, as
/// [`Repr`]).
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Shape {
    Modal {
        ends: [[C; 2]; 4],
        coef: [C; 4],
    },
    Series {
        tail: SeriesTail,
        joint_state: [C; 4],
    },
}

/// A tail's dynamic stiffness at its joint and the two solutions behind it.
#[derive(Debug, Clone, Copy)]
pub struct JointResponse {
    beam: HarmonicBeam,
    x0: f64,
    x1: f64,
    joint: End,
    repr: Repr,
    /// Joint bending moment `M_j` for unit joint deflection and for unit
    /// joint rotation: `M_j = moment[0] Y_j + moment[1] psi_j`.
    pub moment: [C; 2],
    /// Joint shear force `Q_j = shear[0] Y_j + shear[1] psi_j`.
    pub shear: [C; 2],
}

impl JointResponse {
    /// The tail's solution for joint deflection `y_joint` (m) and joint
    /// rotation `psi_joint` (rad).
    pub fn solution(&self, y_joint: C, psi_joint: C) -> BeamSolution {
        let mix =
            |a: &[C; 4], b: &[C; 4]| std::array::from_fn(|k| a[k] * y_joint + b[k] * psi_joint);
        BeamSolution {
            beam: self.beam,
            x0: self.x0,
            x1: self.x1,
            joint: self.joint,
            shape: match &self.repr {
                Repr::Modal {
                    ends,
                    unit_y,
                    unit_psi,
                } => Shape::Modal {
                    ends: *ends,
                    coef: mix(unit_y, unit_psi),
                },
                Repr::Series {
                    tail,
                    unit_y,
                    unit_psi,
                } => Shape::Series {
                    tail: *tail,
                    joint_state: mix(unit_y, unit_psi),
                },
            },
        }
    }
}

/// The first-harmonic shape of one tail, exact in `x`.
#[derive(Debug, Clone, Copy)]
pub struct BeamSolution {
    beam: HarmonicBeam,
    x0: f64,
    x1: f64,
    joint: End,
    shape: Shape,
}

impl BeamSolution {
    /// The tail's interval `[x0, x1]` (m, lab x).
    pub fn interval(&self) -> (f64, f64) {
        (self.x0, self.x1)
    }

    /// Where the tail is clamped.
    pub fn joint(&self) -> End {
        self.joint
    }

    /// Complex amplitudes of the state `[Y, psi, M, Q]` at `x` (m, rad, N m,
    /// N). Valid on `[x0, x1]`; outside it the basis may overflow.
    pub fn state(&self, x: f64) -> [C; 4] {
        let coef = match &self.shape {
            Shape::Modal { coef, .. } => coef,
            Shape::Series { tail, joint_state } => return tail.state(joint_state, x),
        };
        let mut s = [C::default(); 4];
        for (k, c) in coef.iter().enumerate() {
            let e = c * (self.beam.lambda[k] * (x - self.anchor(k))).exp();
            for (comp, sc) in s.iter_mut().enumerate() {
                *sc += e * self.beam.vector[k][comp];
            }
        }
        s
    }

    /// Complex amplitude of the centreline slope `dY/dx` at `x` (differs
    /// from `psi` by the shear strain `Q / (kappa G A)`).
    pub fn slope(&self, x: f64) -> C {
        let coef = match &self.shape {
            Shape::Modal { coef, .. } => coef,
            Shape::Series { tail, joint_state } => return tail.slope(joint_state, x),
        };
        (0..4)
            .map(|k| {
                coef[k] * self.beam.lambda[k] * (self.beam.lambda[k] * (x - self.anchor(k))).exp()
            })
            .sum()
    }

    fn anchor(&self, k: usize) -> f64 {
        self.beam.anchor(k, self.x0, self.x1)
    }

    /// [`BeamSolution::thrust_integral`] and
    /// [`BeamSolution::load_integrals`] together, with the series shape
    /// propagated once to each quadrature node.
    pub fn thrust_and_load_integrals(&self) -> (f64, (C, C)) {
        match &self.shape {
            Shape::Series { tail, joint_state } => tail.integrals(joint_state),
            Shape::Modal { .. } => (self.thrust_integral(), self.load_integrals()),
        }
    }

    /// The mean-thrust integral `int <dY/dt dY/dx> dx` over the tail
    /// (m^2/s), where `<a b> = Re(a conj(b)) / 2`. Multiplied by
    /// `zeta_n - zeta_t` it is the mean x force of the fluid on the tail
    /// ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model); paper Eq. 3 in the small-amplitude limit).
    ///
    /// With `Y = sum_k c_k E_k` and `Y' = sum_k c_k lambda_k E_k`:
    /// `int Y conj(Y') = sum_kl c_k conj(c_l lambda_l) int E_k conj(E_l)`,
    /// where `E_k conj(E_l)` is the exponential of rate
    /// `lambda_k + conj(lambda_l)`, integrated in closed form by
    /// `exp_integral`; `int E_l conj(E_k)` is the conjugate, so ten
    /// integrals serve all sixteen terms.
    pub fn thrust_integral(&self) -> f64 {
        let (e, c) = match &self.shape {
            Shape::Modal { ends, coef } => (ends, coef),
            Shape::Series { tail, joint_state } => return tail.integrals(joint_state).0,
        };
        let len = self.x1 - self.x0;
        let lam = &self.beam.lambda;
        let mut total = C::default();
        for k in 0..4 {
            for l in k..4 {
                let rate = lam[k] + lam[l].conj();
                let i_kl = exp_integral(
                    rate,
                    e[k][0] * e[l][0].conj(),
                    e[k][1] * e[l][1].conj(),
                    len,
                );
                total += c[k] * (c[l] * lam[l]).conj() * i_kl;
                if l != k {
                    total += c[l] * (c[k] * lam[k]).conj() * i_kl.conj();
                }
            }
        }
        // <Y_t Y'> = Re(i w Y conj(Y')) / 2.
        (C::i() * total).re * self.beam.omega / 2.0
    }

    /// The lateral force and the moment about `x = 0` that the fluid and the
    /// tail's inertia exert on the rest of the robot through this tail,
    /// computed as volume integrals:
    /// `int (w^2 rho_t A - i w zeta_n) Y dx` and
    /// `int [x (w^2 rho_t A - i w zeta_n) Y + w^2 rho_t I psi] dx`.
    /// They equal the boundary terms `-[Q]` and `-[x Q + M]`, which the
    /// steady solve uses; the pair is its balance check.
    pub fn load_integrals(&self) -> (C, C) {
        let (ends, coef) = match &self.shape {
            Shape::Modal { ends, coef } => (ends, coef),
            Shape::Series { tail, joint_state } => return tail.integrals(joint_state).1,
        };
        let len = self.x1 - self.x0;
        let (mut int_y, mut int_xy, mut int_psi) = (C::default(), C::default(), C::default());
        for k in 0..4 {
            let [e0, e1] = ends[k];
            let l = self.beam.lambda[k];
            let i0 = exp_integral(l, e0, e1, len);
            let i1 = exp_moment(l, e0, e1, len, i0) + i0 * self.x0;
            int_y += coef[k] * i0;
            int_xy += coef[k] * i1;
            int_psi += coef[k] * self.beam.vector[k][1] * i0;
        }
        let w2 = self.beam.omega * self.beam.omega;
        let force = -self.beam.beta * int_y;
        let torque = -self.beam.beta * int_xy + int_psi * (w2 * self.beam.section.rotary_inertia);
        (force, torque)
    }
}

/// Below this `|rate L|` the integrals use power series instead of the
/// difference of end values, whose relative rounding error grows like
/// `eps / |rate L|`.
const SERIES_BELOW: f64 = 0.25;

/// `(e^z - 1) / z` for `|z| < SERIES_BELOW`: `sum z^n / (n + 1)!`, to
/// `0.25^14 / 15! < 1e-20`.
fn phi1(z: C) -> C {
    let (mut term, mut sum) = (C::from(1.0), C::from(1.0));
    for n in 1..15 {
        term = term * z / (n as f64 + 1.0);
        sum += term;
    }
    sum
}

/// `int_0^1 u e^(z u) du = (e^z (z - 1) + 1) / z^2` for `|z| <
/// SERIES_BELOW`: `sum z^n / (n! (n + 2))`.
fn phi2(z: C) -> C {
    let (mut fact, mut sum) = (C::from(1.0), C::from(0.5));
    for n in 1..15 {
        fact = fact * z / n as f64;
        sum += fact / (n as f64 + 2.0);
    }
    sum
}

/// `int_{x0}^{x0+L} p(x) dx` for an exponential `p` of rate `rate` (1/m)
/// with end values `p0 = p(x0)` and `p1 = p(x0 + L)`. Since `p' = rate p`,
/// the integral is `(p1 - p0) / rate`; for `|rate L| < SERIES_BELOW` it is
/// the larger end value times `L phi1(-+rate L)`, which avoids the
/// cancellation. The end values are never larger than 1 for this crate's
/// bounded basis, so nothing overflows.
pub(crate) fn exp_integral(rate: C, p0: C, p1: C, len: f64) -> C {
    let z = rate * len;
    if z.norm_sqr() >= SERIES_BELOW * SERIES_BELOW {
        (p1 - p0) / rate
    } else if p1.norm_sqr() >= p0.norm_sqr() {
        p1 * phi1(-z) * len
    } else {
        p0 * phi1(z) * len
    }
}

/// `int_{x0}^{x0+L} (x - x0) p(x) dx` for the exponential of
/// [`exp_integral`], given that integral `i0`: by parts,
/// `(L p1 - i0) / rate`; for small `|rate L|`, with `t = L - u` about the
/// larger end, `L i0 - p1 L^2 phi2(-rate L)` or `p0 L^2 phi2(rate L)`.
pub(crate) fn exp_moment(rate: C, p0: C, p1: C, len: f64, i0: C) -> C {
    let z = rate * len;
    if z.norm_sqr() >= SERIES_BELOW * SERIES_BELOW {
        (p1 * len - i0) / rate
    } else if p1.norm_sqr() >= p0.norm_sqr() {
        i0 * len - p1 * phi2(-z) * (len * len)
    } else {
        p0 * phi2(z) * (len * len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(f: impl Fn(f64) -> C, a: f64, b: f64, n: usize) -> C {
        // Composite Simpson.
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for i in 1..n {
            s += f(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * (h / 3.0)
    }

    #[test]
    fn exp_integrals_match_quadrature() {
        // Rates on both sides of the series threshold, end values <= 1.
        for &(rate, p0) in &[
            (C::new(-3.0, 2.0), C::new(1.0, 0.0)),
            (C::new(5.0, -1.0), C::new(-5f64.exp(), 0.0)),
            (C::new(0.04, 0.08), C::new(0.3, -0.4)),
            (C::new(-0.01, 0.0), C::new(0.0, 1.0)),
            (C::new(0.0, 7.0), C::new(0.6, 0.8)),
            (C::new(-16.0, -3.0), C::new(1.0, 0.0)),
        ] {
            let len = 2.5;
            let p1 = p0 * (rate * len).exp();
            let f = |t: f64| p0 * (rate * t).exp();
            let g = |t: f64| p0 * (rate * t).exp() * t;
            let i = exp_integral(rate, p0, p1, len);
            let m = exp_moment(rate, p0, p1, len, i);
            let (qi, qm) = (quad(f, 0.0, len, 20000), quad(g, 0.0, len, 20000));
            assert!(
                (i - qi).norm() < 1e-11 * (qi.norm() + 1e-3),
                "{rate}: {i} vs {qi}"
            );
            assert!(
                (m - qm).norm() < 1e-11 * (qm.norm() + 1e-3),
                "{rate}: {m} vs {qm}"
            );
        }
    }

    #[test]
    fn series_and_closed_forms_meet_at_the_threshold() {
        for dir in [C::new(1.0, 0.0), C::new(0.0, 1.0), C::new(-0.6, 0.8)] {
            let z = dir * (SERIES_BELOW * 0.999);
            assert!(((z.exp() - 1.0) / z - phi1(z)).norm() < 1e-14);
            assert!(((z.exp() * (z - 1.0) + 1.0) / (z * z) - phi2(z)).norm() < 1e-13);
        }
    }

    #[test]
    fn csqrt_matches_the_library_branch() {
        for &(x, y) in &[
            (4.0, 0.0),
            (-4.0, 0.0),
            (-4.0, -0.0),
            (0.0, 2.0),
            (0.0, -2.0),
            (-1.0, 1e-300),
            (3.0, -7.0),
            (-1e-200, 5e-201),
            (1e150, -3e150),
        ] {
            let z = C::new(x, y);
            let (a, b) = (csqrt(z), z.sqrt());
            assert!((a - b).norm() <= 1e-15 * b.norm(), "{z}: {a} vs {b}");
            assert!(a.re >= 0.0);
        }
    }

    #[test]
    fn solve4_solves() {
        let a: [[C; 4]; 4] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                C::new((i * 3 + j) as f64 % 5.0 - 2.0, (i + 2 * j) as f64 % 3.0)
            })
        });
        let x: [[C; 2]; 4] =
            std::array::from_fn(|i| [C::new(i as f64, 1.0), C::new(-1.0, i as f64 * 0.5)]);
        let mut b = [[C::default(); 2]; 4];
        for i in 0..4 {
            for c in 0..2 {
                b[i][c] = (0..4).map(|k| a[i][k] * x[k][c]).sum();
            }
        }
        let got = solve4(a, b).unwrap();
        for i in 0..4 {
            for c in 0..2 {
                assert!((got[i][c] - x[i][c]).norm() < 1e-12, "{i} {c}");
            }
        }
        assert!(solve4([[C::default(); 4]; 4], b).is_none());
    }

    #[test]
    fn modal_and_series_paths_agree_where_both_work() {
        // A thick, soft, heavy tail so that the TR terms are visible; the
        // frequency sets |lambda| l from about 0.4 to 2.
        let tail = Tail::isotropic(300e-6, 6e-6, 2e6, 0.3, 3000.0);
        for model in [BeamModel::TimoshenkoRayleigh, BeamModel::EulerBernoulli] {
            let sec = Section::new(&tail, model);
            for f in [0.002, 0.05, 0.5] {
                let beam = HarmonicBeam::new(sec, 3.0, 2.0 * std::f64::consts::PI * f).unwrap();
                let lmax = beam.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max) * tail.length;
                for joint in [End::Lower, End::Upper] {
                    let (x0, x1) = (-0.1e-3, -0.1e-3 + tail.length);
                    let m = beam
                        .clamped_free_with(x0, x1, joint, Method::Modal)
                        .unwrap();
                    let s = beam
                        .clamped_free_with(x0, x1, joint, Method::Series)
                        .unwrap();
                    let ctx = format!("{model} |lambda| l = {lmax:.2} {joint:?}");
                    for i in 0..2 {
                        assert!(
                            (m.moment[i] - s.moment[i]).norm() < 1e-9 * m.moment[i].norm(),
                            "{ctx}: M"
                        );
                        assert!(
                            (m.shear[i] - s.shear[i]).norm() < 1e-9 * m.shear[i].norm(),
                            "{ctx}: Q"
                        );
                    }
                    let (ym, ys) = (
                        m.solution(C::new(2e-6, 1e-6), C::new(0.1, 0.03)),
                        s.solution(C::new(2e-6, 1e-6), C::new(0.1, 0.03)),
                    );
                    let (tm, ts) = (ym.thrust_integral(), ys.thrust_integral());
                    assert!(
                        (tm - ts).abs() < 1e-8 * tm.abs(),
                        "{ctx}: thrust {tm} vs {ts}"
                    );
                    let (fm, qm) = ym.load_integrals();
                    let (fs, qs) = ys.load_integrals();
                    assert!(
                        (fm - fs).norm() < 1e-9 * fm.norm() && (qm - qs).norm() < 1e-9 * qm.norm(),
                        "{ctx}: loads"
                    );
                    let xm = 0.5 * (x0 + x1);
                    let (am, as_) = (ym.state(xm), ys.state(xm));
                    for c in 0..4 {
                        assert!(
                            (am[c] - as_[c]).norm() < 1e-9 * am[c].norm().max(1e-30),
                            "{ctx}: state {c}"
                        );
                    }
                    assert!((ym.slope(xm) - ys.slope(xm)).norm() < 1e-9 * ym.slope(xm).norm());
                }
            }
        }
    }

    #[test]
    fn the_series_path_is_chosen_for_small_sperm_numbers_only() {
        let tail = Tail::isotropic(300e-6, 2e-6, 1e9, 0.3, 1000.0);
        let sec = Section::new(&tail, BeamModel::EulerBernoulli);
        let series = |f: f64| {
            HarmonicBeam::new(sec, 3.0, 2.0 * std::f64::consts::PI * f)
                .unwrap()
                .series_suits(tail.length)
        };
        assert!(series(1e-4));
        assert!(!series(100.0));
    }

    fn tr_section() -> Section {
        let tail = Tail::isotropic(200e-6, 8e-6, 1e6, 0.3, 2000.0);
        Section::new(&tail, BeamModel::TimoshenkoRayleigh)
    }

    #[test]
    fn modes_satisfy_the_state_equations() {
        let sec = tr_section();
        let beam = HarmonicBeam::new(sec, 3.0, 2.0 * std::f64::consts::PI * 500.0).unwrap();
        for k in 0..4 {
            let l = beam.lambda[k];
            let [y, psi, m, q] = beam.vector[k];
            let r = [
                l * y - psi - q * sec.shear_compliance,
                l * psi - m / sec.bending_stiffness,
                l * m + q + psi * (beam.omega.powi(2) * sec.rotary_inertia),
                l * q - beam.beta * y,
            ];
            let scale = [
                y.norm() * l.norm(),
                psi.norm() * l.norm(),
                m.norm() * l.norm(),
                q.norm() * l.norm(),
            ];
            for i in 0..4 {
                assert!(r[i].norm() < 1e-12 * scale[i], "mode {k} eq {i}: {}", r[i]);
            }
        }
    }

    #[test]
    fn boundary_conditions_and_balance_identities_hold() {
        let sec = tr_section();
        let beam = HarmonicBeam::new(sec, 3.0, 2.0 * std::f64::consts::PI * 50.0).unwrap();
        for joint in [End::Lower, End::Upper] {
            let (x0, x1) = (-0.3e-3, -0.1e-3);
            let resp = beam.clamped_free(x0, x1, joint).unwrap();
            let sol = resp.solution(C::new(1e-6, 2e-7), C::new(0.1, -0.05));
            let (xj, xt) = if joint == End::Lower {
                (x0, x1)
            } else {
                (x1, x0)
            };
            let sj = sol.state(xj);
            let st = sol.state(xt);
            assert!((sj[0] - C::new(1e-6, 2e-7)).norm() < 1e-18);
            assert!((sj[1] - C::new(0.1, -0.05)).norm() < 1e-13);
            assert!(st[2].norm() < 1e-12 * sj[2].norm().max(1e-30));
            assert!(st[3].norm() < 1e-12 * sj[3].norm().max(1e-30));
            // Volume integrals = boundary terms.
            let (f, t) = sol.load_integrals();
            let (s0, s1) = (sol.state(x0), sol.state(x1));
            let f_b = -(s1[3] - s0[3]);
            let t_b = -((s1[3] * x1 + s1[2]) - (s0[3] * x0 + s0[2]));
            assert!((f - f_b).norm() < 1e-10 * f_b.norm(), "{f} vs {f_b}");
            assert!((t - t_b).norm() < 1e-10 * t_b.norm(), "{t} vs {t_b}");
            // Closed-form thrust against quadrature of the same shape.
            let q = quad(
                |x| {
                    let y = sol.state(x)[0];
                    let yp = sol.slope(x);
                    C::from((C::i() * beam.omega * y * yp.conj()).re / 2.0)
                },
                x0,
                x1,
                4000,
            );
            let th = sol.thrust_integral();
            assert!((th - q.re).abs() < 1e-9 * q.re.abs(), "{th} vs {}", q.re);
        }
    }
}
