//! The iteration matrix of the W-method ([`crate::numerics::ode::Method::Ros34pw2`])
//! for the time-domain model, solved along the chain in `O(N)`.
//!
//! A W-method keeps its order with any approximation `A` of the Jacobian
//! in `W = alpha I - A` (`alpha = 1 / (h gamma)`); stability asks only that
//! `A` hold the stiff part. Here `A = R^-1 (E + H)`: `E` the constant
//! elastic band of `dQ/dq` (the fast relaxation of the tails' bending,
//! about 1e-6 s) and `H` the magnetic torque's `theta` derivative. What it
//! leaves out, the drag's dependence on the shape (`(dR/dq) f`, rates of the
//! order of the drive frequency) and the field's dependence on the head's
//! position, is slow. Then `W x = b` is `(alpha R - E - H) x = R b`.
//!
//! # The recursion
//! With the junction moments `mu_k = c (x_(k+1) - x_k)` (`c = EI / ds`;
//! `mu_(-1) = 2c (x_0 - x_theta)` at the clamp, `mu_(N-1) = 0` at the free
//! tip), the row of segment `k` is
//!
//! `alpha (e_k^T (ds G_k + (ds/2) K_k v_k) + c_r x_k) - mu_k + mu_(k-1) = y_k`,
//!
//! with `G_k` the drag on the segments beyond `k` as in [`super::chain`].
//! The pair `z_k = (G_k, mu_k)` is affine in the velocity `P_k` of `k`'s
//! distal node and `k`'s own rate, `z_k = Z_k (P_k, x_k) + beta_k` (a 3 x 3
//! `Z`, zero at the tip). Eliminating `x_k` from its row, given `P` at its
//! proximal node and the rate `x_p` of the segment (or head) before it, with
//! `u = Z_GG ds e + Z_Gx`, `w = Z_muP . ds e + Z_mumu`, `s = (ds/2) K e + u`:
//!
//! `d = alpha (ds e.u + (ds^2/4) e.K e + c_r) - w + c_p`,
//! `g = alpha (ds Z_GG^T e + (ds/2) K e) - Z_muP`,
//! `x_k = r_k - (g . P - c_p x_p) / d`, `r_k = (y_k - alpha ds e.beta_G + beta_mu) / d`,
//!
//! and `z_(k-1) = (K v_k + G_k, c_p (x_k - x_p))`:
//!
//! `Z_(k-1) = [[K + Z_GG - s g^T / d, s c_p / d], [-c_p g^T / d, c_p (c_p / d - 1)]]`,
//! `beta_(k-1) = (beta_G + s r_k, c_p r_k)`.
//!
//! The head's force and torque rows then leave a 3 x 3 system for
//! `(V, x_theta)`, and a forward pass gives every `x_k`: `O(N)` for the
//! factorisation and for each solve, where a dense LU costs `O(N^3)`.

use super::TimeDomainModel;
use super::chain::Chain;
use crate::error::Result;
use nalgebra::{DVector, Matrix3, Vector2, Vector3};

/// One segment's coefficients of the recursion.
#[derive(Debug, Clone, Copy, Default)]
struct WSeg {
    g: Vector2<f64>,
    /// `1 / d`.
    inv_d: f64,
    s: Vector2<f64>,
    /// The spring `c_p` to the segment (or head) before it.
    c_prev: f64,
}

/// The factorised iteration matrix and the scratch of its solves.
#[derive(Debug, Clone)]
pub(super) struct Iteration {
    alpha: f64,
    segs: Vec<WSeg>,
    /// Per tail, the joint's `Z`.
    joints: Vec<Matrix3<f64>>,
    /// The head's 3 x 3 system, LU-factorised.
    head: Option<nalgebra::LU<f64, nalgebra::U3, nalgebra::U3>>,
    /// `R b` of the solve in progress, then the `r_k`.
    y: Vec<f64>,
    /// Per segment, the drag force of a velocity (for `R b`).
    forces: Vec<Vector2<f64>>,
}

impl Iteration {
    /// Scratch for a model of dimension `dim` with `tails` tails.
    pub(super) fn new(dim: usize, tails: usize) -> Iteration {
        Iteration {
            alpha: 0.0,
            segs: vec![WSeg::default(); dim - 3],
            joints: vec![Matrix3::zeros(); tails],
            head: None,
            y: vec![0.0; dim],
            forces: vec![Vector2::zeros(); dim - 3],
        }
    }
}

impl TimeDomainModel<'_> {
    /// Factorises `alpha R - E - H` at `(t, q)` by the recursion of the
    /// module docs, with `R`'s segments factorised into `chain` (its own:
    /// the stages' evaluations of `f` refactorise the model's).
    pub(super) fn prepare_w(
        &self,
        t: f64,
        q: &[f64],
        alpha: f64,
        (chain, it): (&mut Chain, &mut Iteration),
    ) -> Result<()> {
        if !self.factorise(q, chain) {
            return Err(super::not_definite(t));
        }
        it.alpha = alpha;
        let (_, h_theta) = self.magnetic_on(t, q, true)?;
        let mut head = Matrix3::zeros();
        head.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&(chain.head_drag * alpha));
        head[(2, 2)] = alpha * self.head.rotation - h_theta;
        for (i, tg) in self.tails.iter().enumerate() {
            let z = self.w_backward(tg, chain, it);
            it.joints[i] = z;
            head += joint_rows(alpha, chain.joints[i].0) * z * joint_map(chain.joints[i].0);
        }
        it.head = Some(head.lu());
        Ok(())
    }

    /// The backward recursion of one tail: fills its segments' coefficients
    /// and returns the joint's `Z`.
    fn w_backward(&self, tg: &super::TailGeom, chain: &Chain, it: &mut Iteration) -> Matrix3<f64> {
        let ds = tg.elastica.segment;
        let alpha = it.alpha;
        let cr = tg.rft.normal * ds.powi(3) / 12.0;
        let spring = tg.elastica.bending_stiffness / ds;
        let mut z = Matrix3::zeros();
        for k in (0..tg.elastica.segments).rev() {
            let j = tg.offset + k - 3;
            let (e, kmat) = (chain.segs[j].e, chain.segs[j].k);
            let c_prev = if k == 0 { 2.0 * spring } else { spring };
            let zgg = z.fixed_view::<2, 2>(0, 0).into_owned();
            let zgx = Vector2::new(z[(0, 2)], z[(1, 2)]);
            let zmp = Vector2::new(z[(2, 0)], z[(2, 1)]);
            let ke = kmat * e;
            let u = zgg * e * ds + zgx;
            let w = zmp.dot(&e) * ds + z[(2, 2)];
            let d = alpha * (ds * e.dot(&u) + 0.25 * ds * ds * e.dot(&ke) + cr) - w + c_prev;
            let g = (zgg.transpose() * e * ds + ke * (0.5 * ds)) * alpha - zmp;
            let s = ke * (0.5 * ds) + u;
            let top = kmat + zgg - s * g.transpose() / d;
            z = Matrix3::new(
                top[(0, 0)],
                top[(0, 1)],
                s.x * c_prev / d,
                top[(1, 0)],
                top[(1, 1)],
                s.y * c_prev / d,
                -c_prev * g.x / d,
                -c_prev * g.y / d,
                c_prev * (c_prev / d - 1.0),
            );
            it.segs[j] = WSeg {
                g,
                inv_d: 1.0 / d,
                s,
                c_prev,
            };
        }
        z
    }

    /// Solves `(alpha R - E - H) x = R b` in place of `b`, as prepared by
    /// [`Self::prepare_w`] into `chain` and `it`.
    pub(super) fn solve_w(&self, b: &mut DVector<f64>, (chain, it): (&Chain, &mut Iteration)) {
        let mut y = std::mem::take(&mut it.y);
        self.resist(b.as_slice(), chain, &mut it.forces, &mut y);
        let mut head = Vector3::new(y[0], y[1], y[2]);
        let alpha = it.alpha;
        for (i, tg) in self.tails.iter().enumerate() {
            let beta = self.w_rates(tg, chain, it, &mut y);
            head -= joint_rows(alpha, chain.joints[i].0) * beta;
        }
        let x = match &it.head {
            Some(lu) => lu.solve(&head).unwrap_or(Vector3::repeat(f64::NAN)),
            None => Vector3::repeat(f64::NAN),
        };
        b.as_mut_slice()[..3].copy_from_slice(x.as_slice());
        for (i, tg) in self.tails.iter().enumerate() {
            let ds = tg.elastica.segment;
            let mut p = Vector2::new(x.x, x.y) + chain.joints[i].0 * x.z;
            let mut prev = x.z;
            for k in 0..tg.elastica.segments {
                let j = tg.offset + k;
                let ws = &it.segs[j - 3];
                let rate = y[j] - (ws.g.dot(&p) - ws.c_prev * prev) * ws.inv_d;
                b[j] = rate;
                p += chain.segs[j - 3].e * (ds * rate);
                prev = rate;
            }
        }
        it.y = y;
    }

    /// The backward `beta` recursion of one tail for the right-hand side
    /// `y`, leaving `r_k` in `y`'s segment entries; returns the joint's
    /// `beta`.
    fn w_rates(
        &self,
        tg: &super::TailGeom,
        chain: &Chain,
        it: &Iteration,
        y: &mut [f64],
    ) -> Vector3<f64> {
        let (ds, alpha) = (tg.elastica.segment, it.alpha);
        let (mut bg, mut bm) = (Vector2::zeros(), 0.0);
        for k in (0..tg.elastica.segments).rev() {
            let j = tg.offset + k;
            let ws = &it.segs[j - 3];
            let e = chain.segs[j - 3].e;
            let r = (y[j] - alpha * ds * e.dot(&bg) + bm) * ws.inv_d;
            y[j] = r;
            bg += ws.s * r;
            bm = ws.c_prev * r;
        }
        Vector3::new(bg.x, bg.y, bm)
    }

    /// `R x` into `out`, with `R`'s segments factorised in `chain`: the
    /// segments' velocities from the rates `x`, their drag, and the rows
    /// of [`super::chain`].
    fn resist(&self, x: &[f64], chain: &Chain, forces: &mut [Vector2<f64>], out: &mut [f64]) {
        let v = Vector2::new(x[0], x[1]);
        let mut xy = chain.head_drag * v;
        let mut th = self.head.rotation * x[2];
        for (i, tg) in self.tails.iter().enumerate() {
            let (o, ds) = (tg.offset, tg.elastica.segment);
            let cr = tg.rft.normal * ds.powi(3) / 12.0;
            let cj = chain.joints[i].0;
            let mut p = v + cj * x[2];
            for k in 0..tg.elastica.segments {
                let seg = &chain.segs[o + k - 3];
                forces[o + k - 3] = seg.k * (p + seg.e * (0.5 * ds * x[o + k]));
                p += seg.e * (ds * x[o + k]);
            }
            let mut beyond = Vector2::zeros();
            for k in (0..tg.elastica.segments).rev() {
                let (seg, f) = (&chain.segs[o + k - 3], forces[o + k - 3]);
                out[o + k] = seg.e.dot(&(beyond * ds + f * (0.5 * ds))) + cr * x[o + k];
                beyond += f;
            }
            xy += beyond;
            th += cj.dot(&beyond);
        }
        out[0] = xy.x;
        out[1] = xy.y;
        out[2] = th;
    }
}

/// How a tail's `z = (G, mu)` enters the head's rows `(X, Y, theta)`:
/// `alpha G`, and `alpha c . G - mu` (the clamp's moment on the head).
fn joint_rows(alpha: f64, c: Vector2<f64>) -> Matrix3<f64> {
    Matrix3::new(
        alpha,
        0.0,
        0.0,
        0.0,
        alpha,
        0.0,
        alpha * c.x,
        alpha * c.y,
        -1.0,
    )
}

/// `(P_joint, x_theta)` from `(V, x_theta)`: `P_joint = V + c x_theta`.
fn joint_map(c: Vector2<f64>) -> Matrix3<f64> {
    Matrix3::new(1.0, 0.0, c.x, 0.0, 1.0, c.y, 0.0, 0.0, 1.0)
}
