//! The time-domain model: geometrically nonlinear, inertia-free planar
//! swimming ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).
//!
//! # State
//! `q = (X, Y, theta, phi_A1..phi_AN, phi_B1..phi_BN)`: the head centre (m),
//! the head angle from the lab x axis (rad), and the absolute tangent angles
//! of each tail's segments ([`crate::beam::elastica`]). Inextensibility is
//! exact by construction.
//!
//! # Equations
//! Overdamped (Re ~ 1e-5): at every instant the fluid's forces balance the
//! elastic and magnetic ones. Their virtual work on `dq` gives
//!
//! `R(q) dq/dt = Q_elastic(q) + Q_magnetic(q, t)`,
//!
//! with the generalised resistance `R = sum_segments ds J_k^T K_k J_k
//! + (zeta_n ds^3 / 12) e_k e_k^T + head`: `J_k` maps `dq/dt` to the
//! velocity of segment `k`'s midpoint, `K_k = zeta_t t t^T + zeta_n (1 - t t^T)`
//! is the RFT drag of paper Eq. 8 on the deformed shape, the second term is
//! the drag of the segment's own rotation about its midpoint (exact for a
//! straight segment), and the head adds its spheroid resistances rotated with
//! it. `R` is symmetric positive definite; the rows of `X`, `Y` and of a
//! rigid rotation are the robot's force and torque balance, so the motion is
//! force- and torque-free at every instant. The magnetic torque is exact,
//! `(m x B)_z` with the moment along the head axis, and the force
//! `(m . grad) B` acts on the head centre when the field has a gradient.
//!
//! # Runs
//! The model and its right-hand side are here; integrated with
//! [`crate::numerics::ode::Integrator`] it gives the periodic steady state
//! ([`periodic_state`], from [`start_from_steady`]), the strobe of one more
//! period ([`strobe`]) and runs through a drive schedule ([`run_schedule`]).

mod chain;
mod iteration;
mod periodic;
mod schedule;

pub use periodic::{
    PeriodicParams, PeriodicResult, extrapolate, periodic_state, periodic_state_observed,
    start_from_steady, strobe,
};
pub use schedule::{SegmentResult, run_schedule};

use crate::beam::elastica::Elastica;
use crate::error::{Error, Result};
use crate::hydro::{RftCoefficients, SpheroidResistance};
use crate::magnet::FieldSource;
use crate::numerics::ode::OdeSystem;
use crate::swimmer::Swimmer;
use nalgebra::{DMatrix, DVector, Matrix2, Vector2, Vector3};
use std::cell::RefCell;

/// Parameters of the time-domain model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeDomainParams {
    /// Segments per tail. Default 32: the mean velocity to 0.1 % (the
    /// discretisation error falls as 1/N^2; at 8 Hz it is 0.16 % for N = 20
    /// and 0.06 % for N = 32).
    pub segments: usize,
}

impl TimeDomainParams {
    /// Checks the segments per tail, in `[2, 400]`.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_count("segments", self.segments, 2, 400)
    }
}

impl Default for TimeDomainParams {
    fn default() -> Self {
        TimeDomainParams { segments: 32 }
    }
}

#[derive(Debug, Clone, Copy)]
struct TailGeom {
    sigma: f64,
    elastica: Elastica,
    rft: RftCoefficients,
    /// Index of `phi_1` in `q`.
    offset: usize,
}

/// The robot in the time domain, with a field source.
pub struct TimeDomainModel<'a> {
    swimmer: Swimmer,
    head: SpheroidResistance,
    tails: Vec<TailGeom>,
    dim: usize,
    source: &'a dyn FieldSource,
    /// The factorised resistance and the solves' scratch, reused by every
    /// call.
    work: RefCell<chain::Chain>,
    /// The W-method's iteration matrix (the `iteration` module) and `R` at the
    /// state it was prepared at.
    iteration: RefCell<(chain::Chain, iteration::Iteration)>,
}

/// Adds the resistance of tail `tg` at `q` to `r`; `c_theta` is the
/// velocity of the tail's joint per unit head rotation rate before the
/// tail's sign, `a u'(theta)`.
///
/// With the segment drags `K_k` (with `ds`) and their suffix sums
/// `S_m = sum_(k >= m) K_k` ([`segment_drags`]) and the midpoint velocity
/// columns `c_X = e_x`, `c_Y = e_y`, `c_theta = sigma a u'(theta)`,
/// `c_i = sigma w_ik u'(phi_i)` (`w = ds` for `i < k`, `ds/2` for `i = k`),
/// every entry of `sum_k c_a^T K_k c_b` is a quadratic form in one of
/// `S_0`, `G_i = ds S_(i+1) + (ds/2) K_i`, or `ds^2 S_(i+1) + (ds^2/4) K_i`:
/// O(N^2) work instead of O(N^3).
fn add_tail_resistance(
    r: &mut DMatrix<f64>,
    q: &DVector<f64>,
    tg: &TailGeom,
    c_theta: Vector2<f64>,
) {
    let ds = tg.elastica.segment;
    let sg = tg.sigma;
    let nseg = tg.elastica.segments;
    let o = tg.offset;
    let (kmats, suffix) = segment_drags(q, tg);
    let ct = c_theta * sg;
    let s0 = suffix[0];
    let mut xy = r.fixed_view_mut::<2, 2>(0, 0);
    xy += s0;
    let s0ct = s0 * ct;
    r[(0, 2)] += s0ct.x;
    r[(1, 2)] += s0ct.y;
    r[(2, 0)] += s0ct.x;
    r[(2, 1)] += s0ct.y;
    r[(2, 2)] += ct.dot(&s0ct);
    let dus: Vec<Vector2<f64>> = (0..nseg).map(|i| du(q[o + i]) * sg).collect();
    for i in 0..nseg {
        let g = suffix[i + 1] * ds + kmats[i] * (0.5 * ds);
        let gdu = g * dus[i];
        r[(0, o + i)] += gdu.x;
        r[(1, o + i)] += gdu.y;
        r[(o + i, 0)] += gdu.x;
        r[(o + i, 1)] += gdu.y;
        let th = ct.dot(&gdu);
        r[(2, o + i)] += th;
        r[(o + i, 2)] += th;
        // phi_j phi_i for j < i: ds u'_j^T G_i u'_i.
        for j in 0..i {
            let v = dus[j].dot(&gdu) * ds;
            r[(o + j, o + i)] += v;
            r[(o + i, o + j)] += v;
        }
        let diag = suffix[i + 1] * (ds * ds) + kmats[i] * (0.25 * ds * ds);
        r[(o + i, o + i)] += dus[i].dot(&(diag * dus[i])) + tg.rft.normal * ds.powi(3) / 12.0;
    }
}

/// The RFT drags `K_k` (with `ds`) of tail `tg`'s segments at `q`, and
/// their suffix sums `S_m = sum_(k >= m) K_k` (`S_N = 0`).
fn segment_drags(q: &DVector<f64>, tg: &TailGeom) -> (Vec<Matrix2<f64>>, Vec<Matrix2<f64>>) {
    let ds = tg.elastica.segment;
    let nseg = tg.elastica.segments;
    let o = tg.offset;
    let kmats: Vec<Matrix2<f64>> = (0..nseg)
        .map(|k| {
            let t = u(q[o + k]);
            let tt = t * t.transpose();
            (tt * tg.rft.tangential + (Matrix2::identity() - tt) * tg.rft.normal) * ds
        })
        .collect();
    let mut suffix = vec![Matrix2::zeros(); nseg + 1];
    for k in (0..nseg).rev() {
        suffix[k] = suffix[k + 1] + kmats[k];
    }
    (kmats, suffix)
}

fn u(a: f64) -> Vector2<f64> {
    Vector2::new(a.cos(), a.sin())
}

fn du(a: f64) -> Vector2<f64> {
    Vector2::new(-a.sin(), a.cos())
}

impl<'a> TimeDomainModel<'a> {
    /// The model of `swimmer` driven by `source`.
    pub fn new(
        swimmer: &Swimmer,
        params: TimeDomainParams,
        source: &'a dyn FieldSource,
    ) -> Result<Self> {
        swimmer.check()?;
        params.validate()?;
        let head = swimmer.head_resistances()?;
        let mut tails = Vec::new();
        let mut offset = 3;
        for (tail, sigma) in [(swimmer.tail_a, 1.0), (swimmer.tail_b, -1.0)] {
            if let Some(t) = tail {
                tails.push(TailGeom {
                    sigma,
                    elastica: Elastica::new(t.bending_stiffness(), t.length, params.segments),
                    rft: swimmer.tail_coefficients(&t)?,
                    offset,
                });
                offset += params.segments;
            }
        }
        let work = RefCell::new(chain::Chain::new(offset, tails.len()));
        let iteration = RefCell::new((
            chain::Chain::new(offset, tails.len()),
            iteration::Iteration::new(offset, tails.len()),
        ));
        Ok(TimeDomainModel {
            swimmer: *swimmer,
            head,
            tails,
            dim: offset,
            source,
            work,
            iteration,
        })
    }

    /// The straight robot at the origin with its axis at angle `theta` (rad).
    pub fn straight(&self, theta: f64) -> DVector<f64> {
        let mut q = DVector::from_element(self.dim, theta);
        q[0] = 0.0;
        q[1] = 0.0;
        q
    }

    /// Segment count per tail.
    pub fn segments(&self) -> usize {
        self.tails.first().map_or(0, |t| t.elastica.segments)
    }

    /// The generalised resistance `R(q)` (SI): the head's, then each
    /// tail's.
    pub fn resistance(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let n = self.dim;
        let mut r = DMatrix::zeros(n, n);
        let theta = q[2];
        self.add_head_resistance(&mut r, theta);
        let ah = self.swimmer.head.semi_major;
        let c_theta = du(theta) * ah;
        for tg in &self.tails {
            add_tail_resistance(&mut r, q, tg, c_theta);
        }
        r
    }

    /// Adds the head's resistance at angle `theta` to `r`: translation of
    /// the centre, rotation.
    fn add_head_resistance(&self, r: &mut DMatrix<f64>, theta: f64) {
        let a = u(theta);
        let aa = a * a.transpose();
        let d = aa * self.head.axial + (Matrix2::identity() - aa) * self.head.transverse;
        let mut head_block = r.fixed_view_mut::<2, 2>(0, 0);
        head_block += d;
        r[(2, 2)] += self.head.rotation;
    }

    /// The generalised forces at `q` and time `t`: elastic, the magnetic
    /// torque on `theta` and the gradient force on the head centre.
    pub fn forces(&self, t: f64, q: &DVector<f64>) -> Result<DVector<f64>> {
        let mut f = DVector::zeros(self.dim);
        self.forces_into(t, q.as_slice(), f.as_mut_slice())?;
        Ok(f)
    }

    /// [`Self::forces`] written into `f`, without allocating.
    fn forces_into(&self, t: f64, q: &[f64], f: &mut [f64]) -> Result<()> {
        f.fill(0.0);
        let (head, phis) = f.split_at_mut(3);
        for tg in &self.tails {
            let (o, n) = (tg.offset, tg.elastica.segments);
            let phi = &q[o..o + n];
            tg.elastica
                .add_forces(q[2], phi, &mut head[2], &mut phis[o - 3..o - 3 + n]);
        }
        let (force, torque) = self.magnetic(t, q)?;
        f[0] += force.x;
        f[1] += force.y;
        f[2] += torque;
        Ok(())
    }

    /// The magnetic force on the head centre (N) and torque (N m) at `q`.
    fn magnetic(&self, t: f64, q: &[f64]) -> Result<(Vector2<f64>, f64)> {
        self.magnetic_on(t, q, false)
    }

    /// The magnetic force and torque of [`Self::magnetic`] on the moment
    /// as it is or, if `turned`, turned by a right angle: their `theta`
    /// derivatives, since both are linear in the moment.
    fn magnetic_on(&self, t: f64, q: &[f64], turned: bool) -> Result<(Vector2<f64>, f64)> {
        let sample = self.source.sample(&Vector3::new(q[0], q[1], 0.0), t)?;
        let (s, c) = q[2].sin_cos();
        let direction = if turned {
            Vector3::new(-s, c, 0.0)
        } else {
            Vector3::new(c, s, 0.0)
        };
        let m = direction * self.swimmer.head.magnetic_moment;
        let torque = crate::magnet::magnetic_torque(&m, &sample.field);
        let force = crate::magnet::magnetic_force(&m, &sample.gradient);
        Ok((Vector2::new(force.x, force.y), torque.z))
    }

    /// `dq/dt = R(q)^-1 Q(t, q)`.
    pub fn velocity(&self, t: f64, q: &DVector<f64>) -> Result<DVector<f64>> {
        let mut dq = DVector::zeros(self.dim);
        self.velocity_into(t, q.as_slice(), dq.as_mut_slice())?;
        Ok(dq)
    }

    /// [`Self::velocity`] written into `dq`: the forces, then `R` factorised
    /// and solved along the chain in `O(N)` ([`chain`]), without allocating.
    fn velocity_into(&self, t: f64, q: &[f64], dq: &mut [f64]) -> Result<()> {
        let mut work = self.work.borrow_mut();
        self.forces_into(t, q, &mut work.column)?;
        if !self.factorise(q, &mut work) {
            return Err(not_definite(t));
        }
        let rhs = std::mem::take(&mut work.column);
        self.solve_factorised(&mut work, &rhs, dq);
        work.column = rhs;
        Ok(())
    }

    /// `dq/dt` by the dense route: `R(q)` assembled and Cholesky-factorised
    /// (`O(N^3)`); the check of the chain solve.
    pub fn velocity_dense(&self, t: f64, q: &DVector<f64>) -> Result<DVector<f64>> {
        let chol = self
            .resistance(q)
            .cholesky()
            .ok_or_else(|| not_definite(t))?;
        Ok(chol.solve(&self.forces(t, q)?))
    }

    /// The net force (N) and torque about the head centre (N m) of the
    /// fluid and the field on the whole robot at `(t, q)` moving with `dq`:
    /// zero for a force-free swimmer (the balance check).
    pub fn net_load(
        &self,
        t: f64,
        q: &DVector<f64>,
        dq: &DVector<f64>,
    ) -> Result<(Vector2<f64>, f64)> {
        // The rows of X and Y, and the sum of the rotation rows (a rigid
        // rotation turns theta and every phi), of Q - R dq.
        let res = self.forces(t, q)? - self.resistance(q) * dq;
        let force = Vector2::new(res[0], res[1]);
        let mut torque = res[2];
        for tg in &self.tails {
            for k in 0..tg.elastica.segments {
                torque += res[tg.offset + k];
            }
        }
        Ok((force, torque))
    }

    /// Dimension of `q`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Length of the straight robot, tip to tip (m).
    pub fn length(&self) -> f64 {
        2.0 * self.swimmer.head.semi_major
            + self.swimmer.tail_a.map_or(0.0, |t| t.length)
            + self.swimmer.tail_b.map_or(0.0, |t| t.length)
    }

    /// `ode` with its absolute tolerances filled in if empty: `rel_tol`
    /// times the robot's length for the positions, `rel_tol` (rad) for the
    /// angles.
    pub fn tolerances(
        &self,
        ode: &crate::numerics::ode::OdeParams,
    ) -> crate::numerics::ode::OdeParams {
        let mut ode = ode.clone();
        if ode.abs_tol.is_empty() {
            let length = self.length();
            ode.abs_tol = (0..self.dim)
                .map(|i| {
                    if i < 2 {
                        ode.rel_tol * length
                    } else {
                        ode.rel_tol
                    }
                })
                .collect();
        }
        ode
    }

    /// Mean loads over the samples `(t, q)` of one period (trapezoid rule
    /// in time) along the unit heading `e`: the mean force of the fluid on
    /// tail A, on tail B and on the head (N), each in the frame that moves
    /// with the mean swimming velocity `u e` (so that, at small amplitude,
    /// they are the steady model's thrusts), and the largest relative
    /// residual of the instantaneous force balance of the whole robot
    /// (fluid plus magnetic force), recomputed from the segments' velocities.
    pub fn mean_loads(
        &self,
        samples: &[(f64, DVector<f64>)],
        u_mean: f64,
        e: Vector2<f64>,
    ) -> Result<([f64; 3], f64)> {
        let mut means = [0.0; 3];
        let mut residual: f64 = 0.0;
        let mut prev: Option<(f64, [f64; 3])> = None;
        let a = self.swimmer.head.semi_major;
        for (t, q) in samples {
            let dq = self.velocity(*t, q)?;
            let mut loads = [0.0; 3];
            let (mut total, mut size) = (Vector2::zeros(), 0.0);
            for tg in &self.tails {
                let ds = tg.elastica.segment;
                let mut base = Vector2::new(dq[0], dq[1]) + du(q[2]) * (tg.sigma * a * dq[2]);
                let mut f_tail = Vector2::zeros();
                for k in 0..tg.elastica.segments {
                    let phi = q[tg.offset + k];
                    let w = du(phi) * (tg.sigma * ds * dq[tg.offset + k]);
                    let v = base + w * 0.5;
                    base += w;
                    let tv = u(phi);
                    let tt = tv * tv.transpose();
                    let kmat =
                        (tt * tg.rft.tangential + (Matrix2::identity() - tt) * tg.rft.normal) * ds;
                    let f = -(kmat * v);
                    total += f;
                    size += f.norm();
                    f_tail += f + kmat * e * u_mean;
                }
                loads[if tg.sigma > 0.0 { 0 } else { 1 }] = f_tail.dot(&e);
            }
            let ah = u(q[2]);
            let aa = ah * ah.transpose();
            let d = aa * self.head.axial + (Matrix2::identity() - aa) * self.head.transverse;
            let fh = -(d * Vector2::new(dq[0], dq[1]));
            total += fh;
            size += fh.norm();
            loads[2] = (fh + d * e * u_mean).dot(&e);
            let sample = self.source.sample(&Vector3::new(q[0], q[1], 0.0), *t)?;
            let m = Vector3::new(q[2].cos(), q[2].sin(), 0.0) * self.swimmer.head.magnetic_moment;
            let fm = crate::magnet::magnetic_force(&m, &sample.gradient);
            total += Vector2::new(fm.x, fm.y);
            if size > 0.0 {
                residual = residual.max(total.norm() / size);
            }
            if let Some((tp, lp)) = prev {
                for i in 0..3 {
                    means[i] += 0.5 * (t - tp) * (lp[i] + loads[i]);
                }
            }
            prev = Some((*t, loads));
        }
        let span = samples.last().map_or(0.0, |s| s.0) - samples.first().map_or(0.0, |s| s.0);
        if span > 0.0 {
            for m in &mut means {
                *m /= span;
            }
        }
        Ok((means, residual))
    }

    /// The tails' centrelines at `q`: for each tail present, its name (`"A"`
    /// or `"B"`) and the lab positions (m) of its `N + 1` nodes, joint first.
    pub fn centrelines(&self, q: &DVector<f64>) -> Vec<(&'static str, Vec<Vector2<f64>>)> {
        let a = self.swimmer.head.semi_major;
        self.tails
            .iter()
            .map(|tg| {
                let mut p = Vector2::new(q[0], q[1]) + u(q[2]) * (tg.sigma * a);
                let mut nodes = vec![p];
                for k in 0..tg.elastica.segments {
                    p += u(q[tg.offset + k]) * (tg.sigma * tg.elastica.segment);
                    nodes.push(p);
                }
                (if tg.sigma > 0.0 { "A" } else { "B" }, nodes)
            })
            .collect()
    }
}

impl OdeSystem for TimeDomainModel<'_> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, t: f64, y: &DVector<f64>, dy: &mut DVector<f64>) -> Result<()> {
        self.velocity_into(t, y.as_slice(), dy.as_mut_slice())
    }

    fn has_iteration(&self) -> bool {
        true
    }

    /// `alpha I - R^-1 (E + H)`, factorised along the chain (the `iteration` module).
    fn prepare_iteration(&self, t: f64, y: &DVector<f64>, scale: f64) -> Result<()> {
        let (chain, it) = &mut *self.iteration.borrow_mut();
        self.prepare_w(t, y.as_slice(), scale, (chain, it))
    }

    fn solve_iteration(&self, b: &mut DVector<f64>) -> Result<()> {
        let (chain, it) = &mut *self.iteration.borrow_mut();
        self.solve_w(b, (chain, it));
        Ok(())
    }

    /// The analytic Jacobian `d(R^-1 Q)/dq = R^-1 (dQ/dq - (dR/dq) f)`:
    /// the elastic part of `dQ/dq` is a constant band, the magnetic part
    /// is exact in `theta` and centrally differenced in the head position
    /// `X, Y` (exact zeros for a uniform field; for the coils, to about
    /// 1e-8); `(dR/dq) f` comes from
    /// `TimeDomainModel::sub_drag_derivative` in `O(N^2)`; every column is
    /// then solved along the chain, `O(N)` each, all at once
    /// (`TimeDomainModel::solve_rows`).
    fn jacobian(
        &self,
        t: f64,
        y: &DVector<f64>,
        f: &DVector<f64>,
        jac: &mut DMatrix<f64>,
    ) -> Result<bool> {
        let q = y.as_slice();
        jac.fill(0.0);
        self.add_force_jacobian(t, q, jac)?;
        let mut work = self.work.borrow_mut();
        if !self.factorise(q, &mut work) {
            return Err(not_definite(t));
        }
        self.sub_drag_derivative(q, f.as_slice(), &mut work, jac);
        jac.transpose_to(&mut work.rows);
        self.solve_rows(&mut work);
        work.rows.transpose_to(jac);
        Ok(true)
    }
}

impl TimeDomainModel<'_> {
    /// Adds `dQ/dq` to `jac`: the elastic band of [`Elastica::add_forces`],
    /// the magnetic torque's and force's `theta` derivatives (the moment
    /// turned by a right angle) and, by forward differences, their head
    /// position derivatives (the field's second derivatives are not at hand).
    fn add_force_jacobian(&self, t: f64, q: &[f64], jac: &mut DMatrix<f64>) -> Result<()> {
        for tg in &self.tails {
            let c = tg.elastica.bending_stiffness / tg.elastica.segment;
            let o = tg.offset;
            jac[(2, 2)] -= 2.0 * c;
            jac[(2, o)] += 2.0 * c;
            jac[(o, 2)] += 2.0 * c;
            jac[(o, o)] -= 2.0 * c;
            for k in o..o + tg.elastica.segments - 1 {
                jac[(k, k)] -= c;
                jac[(k, k + 1)] += c;
                jac[(k + 1, k)] += c;
                jac[(k + 1, k + 1)] -= c;
            }
        }
        let (force, torque) = self.magnetic_on(t, q, true)?;
        jac[(0, 2)] += force.x;
        jac[(1, 2)] += force.y;
        jac[(2, 2)] += torque;
        // Central differences over 0.1 um (the coils' field varies over
        // millimetres): their error is about 1e-8 of the column.
        let mut p = [q[0], q[1], q[2]];
        for j in 0..2 {
            let h = 1e-7_f64.max(1e-4 * q[j].abs());
            p[j] = q[j] + h;
            let (fp, tp) = self.magnetic(t, &p)?;
            p[j] = q[j] - h;
            let (fm, tm) = self.magnetic(t, &p)?;
            p[j] = q[j];
            jac[(0, j)] += (fp.x - fm.x) / (2.0 * h);
            jac[(1, j)] += (fp.y - fm.y) / (2.0 * h);
            jac[(2, j)] += (tp - tm) / (2.0 * h);
        }
        Ok(())
    }
}

fn not_definite(t: f64) -> Error {
    Error::Numerical {
        what: format!("generalised resistance not positive definite at t = {t:e} s"),
        residual: f64::NAN,
        tolerance: 0.0,
    }
}
