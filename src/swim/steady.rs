//! The steady-periodic model: first-harmonic beating, second-order mean
//! swimming ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model); the paper's model behind its Figure 2a).
//!
//! # First order
//! Complex amplitudes of the head's lateral displacement `Y_h` and angle
//! `theta`, and of each tail's state ([`crate::beam::harmonic`]). Each tail is
//! clamped to the head (`Y = Y_h + theta x_j`, `psi = theta` at
//! `x_j = +-a_h`) and free at its tip. Through its joint a tail exerts on the
//! head the lateral force `sigma Q_j` and the moment about the head centre
//! `sigma (x_j Q_j + M_j)`, `sigma = +1` for tail A (joint at its lower end)
//! and `-1` for tail B; these are the boundary forms of the volume integrals
//! of [docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model), so the balances of the whole robot read
//!
//! ```text
//! -i w xi_perp Y_h                  + sum sigma Q_j               = 0
//! -i w xi_rot theta + m B0 (swing - theta) + sum sigma (x_j Q_j + M_j) = 0
//! ```
//!
//! With each tail's dynamic stiffness (`M_j`, `Q_j` linear in the joint
//! deflection and rotation) this is a 2x2 complex system for
//! `(Y_h, theta)`. The drive enters only through `m B0 swing`, and the
//! magnetic stiffness `m B0` only in the `theta` equation, so the shape of
//! the response, and hence the sign of the mean velocity and the reversal
//! frequencies, do not depend on `m`, `B0` or `swing`.
//!
//! # Second order
//! With `<a b> = Re(a conj(b)) / 2`: each tail's mean x force
//! `F_i = (zeta_n,i - zeta_t,i) int <dY/dt dY/dx> dx`, the head's
//! `F_h = (xi_perp - xi_par) <theta dY_h/dt>`, and the mean velocity
//!
//! `U = (F_h + F_A + F_B) / (xi_par + zeta_t,A l_A + zeta_t,B l_B)`,
//!
//! positive toward +x (long tail B trailing, pushing).
//!
//! # Timoshenko-Rayleigh against Euler-Bernoulli
//! At the paper's parameters (tail radius 2.2 um, 215-430 um long, 1-20 Hz)
//! the shear, rotary-inertia and mass corrections are tiny: over the default
//! Figure 2a map the velocities of the two beam theories differ by at most
//! 2.2e-4 of the velocity scale (1.1e-3 relative where `|U|` exceeds a tenth
//! of its scale) and the reversal frequencies by at most 5.2e-5 relative.
//! They grow for thick, short tails at high frequency; the tests drive such a
//! tail where they change the speed by more than 1 %.
//!
//! # Balance check
//! Every solve recomputes the lateral force and moment from the volume
//! integrals of drag and inertia over the tails (closed form) and reports the
//! relative residual of both balances; a solve whose residual exceeds
//! [`SteadyParams::max_residual`] is an error.

use crate::beam::harmonic::Method;
use crate::beam::{BeamModel, BeamSolution, End, HarmonicBeam, JointResponse, Section};
use crate::error::{Error, Result};
use crate::hydro::{RftCoefficients, SpheroidResistance};
use crate::swimmer::{Swimmer, Tail};
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// Smallest tail sperm number the steady model accepts. The beam solution
/// of a nearly rigid tail loses about `1e-10 (1.3e-3 / Sp)^4` of the
/// velocity to rounding (measured on the paper's robot: 4e-6 at
/// `Sp = 1.3e-4`, 1.5e-10 at `1.3e-3`); at 0.01 that is below 1e-13.
pub const MIN_SPERM_NUMBER: f64 = 1e-2;

/// Above this sperm number (every tail's) [`SteadyModel::solve_modal`]
/// keeps within about `4e-12` of the velocity scale of the solve.
pub(crate) const MODAL_SPERM_NUMBER: f64 = 0.2;

/// `x` rounded up to three significant digits (for a bound quoted in an
/// error, which must still hold when read back).
fn round3(x: f64) -> f64 {
    let scale = 10f64.powi(x.abs().log10().floor() as i32 - 2);
    (x / scale).ceil() * scale
}

/// Parameters of the steady solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyParams {
    /// Beam theory of the tails. Default: Timoshenko-Rayleigh.
    pub beam: BeamModel,
    /// Largest relative force or torque balance residual accepted.
    /// Default `1e-8`; well-posed solves give about `1e-14`.
    pub max_residual: f64,
}

impl Default for SteadyParams {
    fn default() -> Self {
        SteadyParams {
            beam: BeamModel::TimoshenkoRayleigh,
            max_residual: 1e-8,
        }
    }
}

/// One tail, prepared for repeated solves.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TailModel {
    tail: Tail,
    rft: RftCoefficients,
    section: Section,
    x0: f64,
    x1: f64,
    joint: End,
    /// Joint position `x_j` (m).
    xj: f64,
    /// `+1` for tail A, `-1` for tail B.
    sign: f64,
}

/// A tail's first-order response at one frequency (its dynamic stiffness
/// at the joint and its shape basis), which depends on that tail, its place
/// on the head and the frequency alone: the same for every robot that
/// shares the tail, so a map over the other tail's length computes it once
/// per frequency ([`SteadyModel::tail_response`],
/// [`SteadyModel::solve_with`]).
#[derive(Debug, Clone, Copy)]
pub struct TailResponse {
    tail: TailModel,
    omega: f64,
    response: JointResponse,
}

/// A swimmer prepared for steady solves at any frequency: drag coefficients
/// and sections are computed once.
#[derive(Debug, Clone)]
pub struct SteadyModel {
    swimmer: Swimmer,
    params: SteadyParams,
    head: SpheroidResistance,
    tails: [Option<TailModel>; 2],
}

/// The steady-periodic state of the robot at one frequency (SI).
#[derive(Debug, Clone)]
pub struct SteadySolution {
    /// Drive frequency `f` (Hz).
    pub frequency: f64,
    /// Mean swimming velocity `U` (m/s), positive toward +x.
    pub velocity: f64,
    /// Complex amplitude of the head angle `theta` (rad).
    pub head_angle: C,
    /// Complex amplitude of the head's lateral displacement `Y_h` (m).
    pub head_lateral: C,
    /// Mean x force of the fluid on the head, `F_h` (N).
    pub thrust_head: f64,
    /// Mean x force on tail A (N); 0 without tail A. Negative: it pushes
    /// toward -x.
    pub thrust_a: f64,
    /// Mean x force on tail B (N); 0 without tail B. Positive: toward +x.
    pub thrust_b: f64,
    /// Axial drag coefficient of the straight robot,
    /// `xi_par + zeta_t,A l_A + zeta_t,B l_B` (N s/m).
    pub axial_drag: f64,
    /// Largest relative residual of the lateral force and torque balances:
    /// `|sum of terms| / sum of |terms|`, moduli taken as `|re| + |im|`.
    pub balance_residual: f64,
    /// Sperm numbers of tails A and B at this frequency (0 where absent).
    pub sperm_numbers: [f64; 2],
    /// Shape of tail A, if present.
    pub shape_a: Option<Box<BeamSolution>>,
    /// Shape of tail B, if present.
    pub shape_b: Option<Box<BeamSolution>>,
}

impl SteadyModel {
    /// Prepares `swimmer` for steady solves. Errors if a parameter is out of
    /// range.
    pub fn new(swimmer: &Swimmer, params: SteadyParams) -> Result<Self> {
        swimmer.check()?;
        if !(params.max_residual.is_finite() && params.max_residual > 0.0) {
            return Err(Error::invalid(
                "max_residual",
                params.max_residual,
                "a finite value > 0",
            ));
        }
        let head = swimmer.head_resistances()?;
        let a = swimmer.head.semi_major;
        let prepare = |tail: Option<Tail>, sign: f64| -> Result<Option<TailModel>> {
            let Some(tail) = tail else { return Ok(None) };
            let rft = swimmer.tail_coefficients(&tail)?;
            let (x0, x1, joint, xj) = if sign > 0.0 {
                (a, a + tail.length, End::Lower, a)
            } else {
                (-a - tail.length, -a, End::Upper, -a)
            };
            Ok(Some(TailModel {
                tail,
                rft,
                section: Section::new(&tail, params.beam),
                x0,
                x1,
                joint,
                xj,
                sign,
            }))
        };
        Ok(SteadyModel {
            swimmer: *swimmer,
            params,
            head,
            tails: [
                prepare(swimmer.tail_a, 1.0)?,
                prepare(swimmer.tail_b, -1.0)?,
            ],
        })
    }

    /// The swimmer this model was built for.
    pub fn swimmer(&self) -> &Swimmer {
        &self.swimmer
    }

    /// The head's resistances.
    pub fn head_resistance(&self) -> &SpheroidResistance {
        &self.head
    }

    /// The settings it was built with.
    pub fn params(&self) -> &SteadyParams {
        &self.params
    }

    /// `xi_par + sum zeta_t l`: the axial drag of the straight robot (N s/m).
    pub fn axial_drag(&self) -> f64 {
        self.head.axial
            + self
                .tails
                .iter()
                .flatten()
                .map(|t| t.rft.tangential * t.tail.length)
                .sum::<f64>()
    }

    /// Solves the steady-periodic problem at drive frequency `frequency` (Hz,
    /// finite and > 0): the 2x2 body balance of the module docs at first
    /// order, then the mean thrusts and velocity at second order, with the
    /// balance check from volume integrals ([docs/model.md section 4](crate::model_doc#4-the-steady-periodic-model)).
    pub fn solve(&self, frequency: f64) -> Result<SteadySolution> {
        self.solve_inner(frequency, &[None, None], true)
    }

    /// The solution at `frequency` (Hz, `omega` rad/s) from the first-order
    /// body balance `body`: the head motion, then the second-order thrusts
    /// and the velocity, with the balance check; `sperm` are the tails'
    /// sperm numbers there.
    fn finish(
        &self,
        frequency: f64,
        omega: f64,
        body: &BodyBalance<'_>,
        sperm: [f64; 2],
        shapes: bool,
    ) -> Result<SteadySolution> {
        let iw = C::new(0.0, omega);
        let (head_lateral, theta) = body.solve(frequency)?;
        let tails = self.tail_loads(omega, &body.responses, shapes, head_lateral, theta);
        let residual = tails.residual;
        if residual.is_nan() || residual > self.params.max_residual {
            return Err(Error::Numerical {
                what: format!("lateral force and torque balance at {frequency} Hz"),
                residual,
                tolerance: self.params.max_residual,
            });
        }
        // F_h = (xi_perp - xi_par) <theta dY_h/dt>.
        let thrust_head = (self.head.transverse - self.head.axial)
            * (theta * (iw * head_lateral).conj()).re
            / 2.0;
        let axial_drag = self.axial_drag();
        let velocity = (thrust_head + tails.thrust[0] + tails.thrust[1]) / axial_drag;
        if !velocity.is_finite() {
            return Err(Error::NonFinite {
                quantity: "velocity".into(),
                context: format!("{frequency} Hz"),
            });
        }
        let [shape_a, shape_b] = tails.shapes;
        Ok(SteadySolution {
            frequency,
            velocity,
            head_angle: theta,
            head_lateral,
            thrust_head,
            thrust_a: tails.thrust[0],
            thrust_b: tails.thrust[1],
            axial_drag,
            balance_residual: residual,
            sperm_numbers: sperm,
            shape_a,
            shape_b,
        })
    }

    /// The first-order response of tail `k` (0 for A, 1 for B) at
    /// `frequency` (Hz), to be reused by [`SteadyModel::solve_with`] of
    /// this model or of any other with the same tail; `None` if the robot
    /// has no such tail or the response cannot be formed there (a solve
    /// then forms it itself, and reports why).
    pub fn tail_response(&self, k: usize, frequency: f64) -> Option<TailResponse> {
        let tm = self.tails.get(k).copied().flatten()?;
        let omega = 2.0 * PI * frequency;
        let response = tail_joint_response(&tm, omega).ok()?;
        Some(TailResponse {
            tail: tm,
            omega,
            response,
        })
    }

    /// True if this model and `other` have the same tail `k` (0 for A, 1
    /// for B), in the same place: their [`TailResponse`]s are the same.
    pub fn same_tail(&self, other: &SteadyModel, k: usize) -> bool {
        match (self.tails.get(k), other.tails.get(k)) {
            (Some(Some(a)), Some(Some(b))) => a == b,
            _ => false,
        }
    }

    /// [`SteadyModel::solve`] with the responses `known` reused where one is
    /// that of this model's tail at `frequency` (and formed otherwise), and
    /// without the tails' shapes (`shape_a` and `shape_b` are `None`): the
    /// rest of the solution bit for bit, with less work, for a map's point.
    pub fn solve_with(
        &self,
        frequency: f64,
        known: &[Option<TailResponse>; 2],
    ) -> Result<SteadySolution> {
        self.solve_inner(frequency, known, false)
    }

    /// The solve at `frequency` (Hz) reusing `known`, with the tails'
    /// shapes if `shapes`.
    fn solve_inner(
        &self,
        frequency: f64,
        known: &[Option<TailResponse>; 2],
        shapes: bool,
    ) -> Result<SteadySolution> {
        let sperm = self.checked_sperm_numbers(frequency)?;
        let omega = 2.0 * PI * frequency;
        let mut formed = [None, None];
        let body = self.body_balance(omega, known, &mut formed, None)?;
        self.finish(frequency, omega, &body, sperm, shapes)
    }

    /// [`SteadyModel::solve_with`] with no response known and every tail
    /// in the bounded exponential basis, also where its sperm number is
    /// below about 1 and the Taylor-series basis is used: within about
    /// `4e-12` of the velocity scale of the solve where every tail's sperm
    /// number is at least [`MODAL_SPERM_NUMBER`] (the basis loses about
    /// `6 log10(1 / Sp)` digits in the thrust), and several times cheaper
    /// there; `None` below that. The reversal scan takes its signs from it
    /// ([`crate::model::reversal::scan_point`]).
    pub(crate) fn solve_modal(&self, frequency: f64) -> Result<Option<SteadySolution>> {
        let sperm = self.checked_sperm_numbers(frequency)?;
        // A missing tail's 0 is no sperm number.
        if sperm.iter().any(|&sp| sp > 0.0 && sp < MODAL_SPERM_NUMBER) {
            return Ok(None);
        }
        let omega = 2.0 * PI * frequency;
        let mut formed = [None, None];
        let body = self.body_balance(omega, &[None, None], &mut formed, Some(Method::Modal))?;
        self.finish(frequency, omega, &body, sperm, false).map(Some)
    }

    /// True if no tail takes the Taylor-series path at `frequency` (Hz):
    /// there [`SteadyModel::solve_modal`] is the solve itself, bit for bit.
    pub(crate) fn all_modal(&self, frequency: f64) -> bool {
        let omega = 2.0 * PI * frequency;
        self.tails
            .iter()
            .flatten()
            .all(|tm| tail_beam(tm, omega).is_ok_and(|b| !b.series_suits(tm.x1 - tm.x0)))
    }

    /// Checks that `frequency` (Hz) lies in
    /// [`crate::domain::FREQUENCY_HZ`] and that every tail's sperm
    /// number there is at least [`MIN_SPERM_NUMBER`]; the error gives the
    /// lowest frequency this robot allows.
    pub fn check_frequency(&self, frequency: f64) -> Result<()> {
        self.checked_sperm_numbers(frequency).map(drop)
    }

    /// Each tail's sperm number at `frequency` (Hz; 0 where the robot has
    /// no such tail), once [`SteadyModel::check_frequency`]'s checks pass.
    pub(crate) fn checked_sperm_numbers(&self, frequency: f64) -> Result<[f64; 2]> {
        crate::domain::FREQUENCY_HZ.check("frequency_hz", frequency)?;
        let omega = 2.0 * PI * frequency;
        let numbers: [Option<f64>; 2] = std::array::from_fn(|k| {
            let tm = self.tails[k].as_ref()?;
            Some(tm.tail.sperm_number(tm.rft.normal, omega))
        });
        let sperm = numbers
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min);
        if sperm < MIN_SPERM_NUMBER {
            // Sp grows as f^(1/4).
            let lowest = round3(frequency * (MIN_SPERM_NUMBER / sperm).powi(4));
            // Three digits, read back so that 24.9 prints as 24.9.
            let lowest: f64 = format!("{lowest:.2e}").parse().unwrap_or(lowest);
            let lowest = crate::error::readable(lowest);
            return Err(Error::invalid(
                "frequency_hz",
                frequency,
                format!(
                    "a value >= {lowest} Hz for this robot (below it a tail's sperm number is under {MIN_SPERM_NUMBER}, where the steady model loses accuracy)",
                ),
            ));
        }
        Ok(numbers.map(|n| n.unwrap_or(0.0)))
    }

    /// The first-order balances of the whole robot at `omega` (rad/s), a
    /// 2x2 system for `(Y_h, theta)`, with each tail's dynamic stiffness.
    /// A response of `known` is used where it is the tail's at `omega`; the
    /// others are formed into `formed`.
    fn body_balance<'r>(
        &self,
        omega: f64,
        known: &'r [Option<TailResponse>; 2],
        formed: &'r mut [Option<JointResponse>; 2],
        method: Option<Method>,
    ) -> Result<BodyBalance<'r>> {
        let iw = C::new(0.0, omega);
        let mb = self.swimmer.head.magnetic_moment * self.swimmer.field;
        let mut a11 = -iw * self.head.transverse;
        let mut a12 = C::default();
        let mut a21 = C::default();
        let mut a22 = -iw * self.head.rotation - mb;
        let rhs2 = C::from(-mb * self.swimmer.swing);
        for ((slot, tm), known) in formed.iter_mut().zip(&self.tails).zip(known) {
            let Some(tm) = tm else { continue };
            if !known.is_some_and(|k| k.tail == *tm && k.omega == omega) {
                *slot = Some(match method {
                    None => tail_joint_response(tm, omega)?,
                    Some(m) => {
                        tail_beam(tm, omega)?.clamped_free_with(tm.x0, tm.x1, tm.joint, m)?
                    }
                });
            }
        }
        let formed: &'r [Option<JointResponse>; 2] = formed;
        let mut responses = [None, None];
        for (k, tm) in self.tails.iter().enumerate() {
            let Some(tm) = tm else { continue };
            let reused = known[k].as_ref().map(|k| &k.response);
            let Some(r) = formed[k].as_ref().or(reused) else {
                continue;
            };
            // Joint deflection Y_h + theta x_j and rotation theta.
            let (q_y, q_t) = (r.shear[0], r.shear[0] * tm.xj + r.shear[1]);
            let (m_y, m_t) = (r.moment[0], r.moment[0] * tm.xj + r.moment[1]);
            a11 += q_y * tm.sign;
            a12 += q_t * tm.sign;
            a21 += (q_y * tm.xj + m_y) * tm.sign;
            a22 += (q_t * tm.xj + m_t) * tm.sign;
            responses[k] = Some(r);
        }
        Ok(BodyBalance {
            a: [[a11, a12], [a21, a22]],
            rhs2,
            responses,
        })
    }

    /// The tails' shapes (if `shapes`) for the head motion `(Y_h, theta)`, their mean
    /// thrusts, and the relative residual of the lateral
    /// force and torque balances recomputed from volume integrals.
    fn tail_loads(
        &self,
        omega: f64,
        responses: &[Option<&JointResponse>; 2],
        shapes: bool,
        head_lateral: C,
        theta: C,
    ) -> TailLoads {
        let iw = C::new(0.0, omega);
        let mb = self.swimmer.head.magnetic_moment * self.swimmer.field;
        let mut force_sum = -iw * self.head.transverse * head_lateral;
        let mut force_scale = force_sum.l1_norm();
        let magnetic = (C::from(self.swimmer.swing) - theta) * mb;
        let mut torque_sum = -iw * self.head.rotation * theta + magnetic;
        // The magnetic torque is the sum `mb swing - mb theta`; when the
        // field dominates (low frequency, strong head) theta is close to
        // the swing and the sum cancels, so its rounding is relative to
        // the two terms, not to their difference.
        let mut torque_scale = (iw * self.head.rotation * theta).l1_norm()
            + mb.abs() * (self.swimmer.swing.abs() + theta.l1_norm());
        let mut out = TailLoads {
            thrust: [0.0; 2],
            shapes: [None, None],
            residual: 0.0,
        };
        for (i, pair) in self.tails.iter().zip(responses).enumerate() {
            let (Some(tm), Some(r)) = pair else {
                continue;
            };
            let sol = r.solution(head_lateral + theta * tm.xj, theta);
            let (thrust, (f, t)) = sol.thrust_and_load_integrals();
            out.thrust[i] = (tm.rft.normal - tm.rft.tangential) * thrust;
            force_sum += f;
            force_scale += f.l1_norm();
            torque_sum += t;
            torque_scale += t.l1_norm();
            if shapes {
                out.shapes[i] = Some(Box::new(sol));
            }
        }
        let rel = |sum: C, scale: f64| {
            if scale > 0.0 {
                sum.l1_norm() / scale
            } else {
                0.0
            }
        };
        out.residual = rel(force_sum, force_scale).max(rel(torque_sum, torque_scale));
        out
    }
}

/// The clamped-free response of the tail `tm` at `omega` (rad/s), for unit
/// joint deflection and rotation.
fn tail_joint_response(tm: &TailModel, omega: f64) -> Result<JointResponse> {
    tail_beam(tm, omega)?.clamped_free(tm.x0, tm.x1, tm.joint)
}

/// The beam operator of the tail `tm` at `omega` (rad/s).
fn tail_beam(tm: &TailModel, omega: f64) -> Result<HarmonicBeam> {
    HarmonicBeam::new(tm.section, tm.rft.normal, omega)
}

/// The first-order body balance `a (Y_h, theta) = (0, rhs2)` and the
/// tails' joint responses behind it.
struct BodyBalance<'r> {
    a: [[C; 2]; 2],
    /// The drive, `-m B0 swing`.
    rhs2: C,
    responses: [Option<&'r JointResponse>; 2],
}

impl BodyBalance<'_> {
    /// `(Y_h, theta)` by Cramer's rule; an error if the system is singular
    /// at `frequency` (Hz).
    fn solve(&self, frequency: f64) -> Result<(C, C)> {
        let [[a11, a12], [a21, a22]] = self.a;
        let det = a11 * a22 - a12 * a21;
        let det_scale = (a11 * a22).l1_norm() + (a12 * a21).l1_norm();
        let det_size = det.l1_norm();
        if det_size.is_nan() || det_size <= 1e-14 * det_scale {
            return Err(Error::Numerical {
                what: format!("body balance at {frequency} Hz (singular 2x2 system)"),
                residual: det.l1_norm() / det_scale,
                tolerance: 1e-14,
            });
        }
        Ok((-a12 * self.rhs2 / det, a11 * self.rhs2 / det))
    }
}

/// What the tails do at second order, and the balance check.
struct TailLoads {
    /// Mean x forces on tails A and B (N).
    thrust: [f64; 2],
    shapes: [Option<Box<BeamSolution>>; 2],
    /// Largest relative residual of the lateral force and torque balances.
    residual: f64,
}

/// One-shot steady solve: [`SteadyModel::new`] then [`SteadyModel::solve`].
pub fn solve(swimmer: &Swimmer, frequency: f64, params: SteadyParams) -> Result<SteadySolution> {
    SteadyModel::new(swimmer, params)?.solve(frequency)
}
