//! The generalised resistance `R(q)` of the time-domain model solved along
//! the robot's chain in `O(N)`, and its derivative along a velocity for the
//! analytic Jacobian ([docs/model.md section 5](crate::model_doc#5-the-time-domain-model)).
//!
//! # The recursion
//! Each tail is a chain of segments hanging from the joint. Let `P` be the
//! velocity of the node at the proximal end of segment `k`, `e_k = sigma
//! u'(phi_k)`, `K_k` its drag matrix (with `ds`) and `c_r = zeta_n ds^3 / 12`
//! its rotational drag. If the fluid force on the segments beyond `k` is
//! `G = A_k P_k + b_k` in the velocity `P_k = P + ds e_k w_k` of `k`'s distal
//! node (at the tip `A = 0, b = 0`), the row of `phi_k` in `R dq/dt = Q`,
//!
//! `e_k^T (ds G + (ds / 2) K_k v_k) + c_r w_k = Q_k`, `v_k = P + (ds/2) e_k w_k`,
//!
//! gives `w_k = (Q_k - ds e_k^T b_k - g_k^T P) / d_k` with
//!
//! `d_k = ds^2 e_k^T A_k e_k + (ds^2/4) e_k^T K_k e_k + c_r`,
//! `g_k = (ds A_k + (ds/2) K_k) e_k`,
//!
//! and the force on segment `k` and beyond is again affine in `P`:
//!
//! `A_(k-1) = K_k + A_k - g_k g_k^T / d_k`,
//! `b_(k-1) = b_k + g_k (Q_k - ds e_k^T b_k) / d_k`.
//!
//! At the joint, whose velocity is `V + c theta'` with `c = sigma a u'(theta)`,
//! the head's force and torque rows leave a 3 x 3 symmetric positive
//! definite system for `(V, theta')`; a forward pass then gives every `w_k`.
//! This is the articulated-body recursion (Featherstone, *Rigid Body
//! Dynamics Algorithms*, 2008, ch. 7) with drag in place of inertia: the
//! solution of the dense system `R x = Q` of [`TimeDomainModel::resistance`]
//! in `O(N)` operations, without forming `R`.

use super::TimeDomainModel;
use nalgebra::{DMatrix, Matrix2, Matrix3, Vector2, Vector3};

/// One segment at a state: its tangent, its direction of motion, its drag
/// and the coefficients of the recursion.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Seg {
    /// `u(phi)`.
    t: Vector2<f64>,
    /// `e = sigma u'(phi)`.
    pub(super) e: Vector2<f64>,
    /// `K = ds (zeta_t t t^T + zeta_n (1 - t t^T))`.
    pub(super) k: Matrix2<f64>,
    /// `g_k`.
    g: Vector2<f64>,
    /// `1 / d_k`.
    inv_d: f64,
}

/// The factorised resistance at one state and the scratch of the solves,
/// reused from call to call.
#[derive(Debug, Clone)]
pub(super) struct Chain {
    /// Every tail's segments, in the order of `q` (index `q - 3`).
    pub(super) segs: Vec<Seg>,
    /// Per tail: `c = sigma a u'(theta)` and the joint's `A`.
    pub(super) joints: Vec<(Vector2<f64>, Matrix2<f64>)>,
    /// The head's translational drag `D(theta)`.
    pub(super) head_drag: Matrix2<f64>,
    /// The Cholesky factor of the head's 3 x 3 system.
    head: Option<nalgebra::Cholesky<f64, nalgebra::U3>>,
    /// `(Q_k - ds e_k^T b_k) / d_k` of the last solve, indexed as `q`.
    r: Vec<f64>,
    /// A column being solved.
    pub(super) column: Vec<f64>,
    /// Per segment: the suffix sums of `K`, of the forces, and
    /// `(ds S_(k+1) + (ds/2) K_k) e_k` (the drag derivative's scratch).
    suffix_k: Vec<Matrix2<f64>>,
    suffix_f: Vec<Vector2<f64>>,
    h: Vec<Vector2<f64>>,
    /// The transpose of a block of right-hand sides being solved, and the
    /// per-column `b` (backward) or node velocity (forward) of the
    /// multi-column solve.
    pub(super) rows: DMatrix<f64>,
    bx: Vec<f64>,
    by: Vec<f64>,
}

impl Chain {
    /// Scratch for a model of dimension `dim` with `tails` tails.
    pub(super) fn new(dim: usize, tails: usize) -> Chain {
        Chain {
            segs: vec![Seg::default(); dim - 3],
            joints: vec![(Vector2::zeros(), Matrix2::zeros()); tails],
            head_drag: Matrix2::zeros(),
            head: None,
            r: vec![0.0; dim],
            column: vec![0.0; dim],
            suffix_k: Vec::new(),
            suffix_f: Vec::new(),
            h: Vec::new(),
            rows: DMatrix::zeros(dim, dim),
            bx: vec![0.0; dim],
            by: vec![0.0; dim],
        }
    }
}

impl TimeDomainModel<'_> {
    /// Factorises `R(q)` into `chain` by the backward recursion of the
    /// module docs: one `sin_cos` per segment, no allocation. Returns false
    /// if the head's system is not positive definite.
    pub(super) fn factorise(&self, q: &[f64], chain: &mut Chain) -> bool {
        let (s, c) = q[2].sin_cos();
        let (axis, normal) = (Vector2::new(c, s), Vector2::new(-s, c));
        let a_h = self.swimmer.head.semi_major;
        let mut head = Matrix3::zeros();
        let aa = axis * axis.transpose();
        let d = aa * self.head.axial + (Matrix2::identity() - aa) * self.head.transverse;
        head.fixed_view_mut::<2, 2>(0, 0).copy_from(&d);
        chain.head_drag = d;
        head[(2, 2)] = self.head.rotation;
        for (i, tg) in self.tails.iter().enumerate() {
            let a = self.tail_backward(tg, q, &mut chain.segs);
            let cj = normal * (tg.sigma * a_h);
            chain.joints[i] = (cj, a);
            let ac = a * cj;
            let mut xy = head.fixed_view_mut::<2, 2>(0, 0);
            xy += a;
            head[(0, 2)] += ac.x;
            head[(1, 2)] += ac.y;
            head[(2, 0)] += ac.x;
            head[(2, 1)] += ac.y;
            head[(2, 2)] += cj.dot(&ac);
        }
        chain.head = head.cholesky();
        chain.head.is_some()
    }

    /// The backward recursion of one tail: fills its segments and returns
    /// the joint's `A`.
    fn tail_backward(&self, tg: &super::TailGeom, q: &[f64], segs: &mut [Seg]) -> Matrix2<f64> {
        let ds = tg.elastica.segment;
        let (zn, dz) = (tg.rft.normal, tg.rft.tangential - tg.rft.normal);
        let cr = zn * ds.powi(3) / 12.0;
        // The symmetric A and K by their entries: the 2 x 2 algebra written
        // out runs about twice as fast as through matrices.
        let (mut a11, mut a12, mut a22) = (0.0, 0.0, 0.0);
        let base = tg.offset - 3;
        for k in (0..tg.elastica.segments).rev() {
            let (s, c) = q[tg.offset + k].sin_cos();
            let (ex, ey) = (-s * tg.sigma, c * tg.sigma);
            let (k11, k12, k22) = (
                ds * (zn + dz * c * c),
                ds * dz * c * s,
                ds * (zn + dz * s * s),
            );
            let (aex, aey) = (a11 * ex + a12 * ey, a12 * ex + a22 * ey);
            let (kex, key) = (k11 * ex + k12 * ey, k12 * ex + k22 * ey);
            let d = ds * ds * (ex * aex + ey * aey) + 0.25 * ds * ds * (ex * kex + ey * key) + cr;
            let (gx, gy) = (ds * aex + 0.5 * ds * kex, ds * aey + 0.5 * ds * key);
            let inv = 1.0 / d;
            a11 += k11 - gx * gx * inv;
            a12 += k12 - gx * gy * inv;
            a22 += k22 - gy * gy * inv;
            segs[base + k] = Seg {
                t: Vector2::new(c, s),
                e: Vector2::new(ex, ey),
                k: Matrix2::new(k11, k12, k12, k22),
                g: Vector2::new(gx, gy),
                inv_d: inv,
            };
        }
        Matrix2::new(a11, a12, a12, a22)
    }

    /// Solves `R x = rhs` with the factorisation in `chain` (see
    /// [`Self::factorise`]): the `b` recursion backward, the head's 3 x 3
    /// system, then every segment's rate forward.
    pub(super) fn solve_factorised(&self, chain: &mut Chain, rhs: &[f64], out: &mut [f64]) {
        let mut head = Vector3::new(rhs[0], rhs[1], rhs[2]);
        for (i, tg) in self.tails.iter().enumerate() {
            let ds = tg.elastica.segment;
            let mut b = Vector2::zeros();
            for k in (0..tg.elastica.segments).rev() {
                let j = tg.offset + k;
                let seg = &chain.segs[j - 3];
                let r = (rhs[j] - ds * seg.e.dot(&b)) * seg.inv_d;
                chain.r[j] = r;
                b += seg.g * r;
            }
            let cj = chain.joints[i].0;
            head.x -= b.x;
            head.y -= b.y;
            head.z -= cj.dot(&b);
        }
        let x = match &chain.head {
            Some(f) => f.solve(&head),
            None => Vector3::repeat(f64::NAN),
        };
        out[..3].copy_from_slice(x.as_slice());
        for (i, tg) in self.tails.iter().enumerate() {
            let ds = tg.elastica.segment;
            let mut p = Vector2::new(x.x, x.y) + chain.joints[i].0 * x.z;
            for k in 0..tg.elastica.segments {
                let j = tg.offset + k;
                let seg = &chain.segs[j - 3];
                let w = chain.r[j] - seg.g.dot(&p) * seg.inv_d;
                out[j] = w;
                p += seg.e * (ds * w);
            }
        }
    }

    /// Solves `R X = B` for every column of `B` at once, with `B^T` in
    /// `chain.rows` (row `i` of `B` is its column `i`, contiguous across the
    /// right-hand sides) and `X^T` left there: the recursion of
    /// [`Self::solve_factorised`] with the inner loops running over the
    /// right-hand sides.
    pub(super) fn solve_rows(&self, chain: &mut Chain) {
        let m = chain.rows.nrows();
        let (mut head0, mut head1, mut head2) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        head0.copy_from_slice(chain.rows.column(0).as_slice());
        head1.copy_from_slice(chain.rows.column(1).as_slice());
        head2.copy_from_slice(chain.rows.column(2).as_slice());
        for (i, tg) in self.tails.iter().enumerate() {
            let cj = chain.joints[i].0;
            self.rows_backward(tg, chain);
            for c in 0..m {
                head0[c] -= chain.bx[c];
                head1[c] -= chain.by[c];
                head2[c] -= cj.x * chain.bx[c] + cj.y * chain.by[c];
            }
        }
        let inverse = match &chain.head {
            Some(f) => f.inverse(),
            None => Matrix3::repeat(f64::NAN),
        };
        for c in 0..m {
            let x = inverse * Vector3::new(head0[c], head1[c], head2[c]);
            (head0[c], head1[c], head2[c]) = (x.x, x.y, x.z);
        }
        chain.rows.column_mut(0).copy_from_slice(&head0);
        chain.rows.column_mut(1).copy_from_slice(&head1);
        chain.rows.column_mut(2).copy_from_slice(&head2);
        for (i, tg) in self.tails.iter().enumerate() {
            let cj = chain.joints[i].0;
            for c in 0..m {
                chain.bx[c] = head0[c] + cj.x * head2[c];
                chain.by[c] = head1[c] + cj.y * head2[c];
            }
            self.rows_forward(tg, chain);
        }
    }

    /// The backward `b` recursion of one tail for every right-hand side in
    /// `chain.rows`, leaving `(Q_k - ds e_k^T b_k) / d_k` in its rows and
    /// the joint's `b` in `chain.bx, chain.by`.
    fn rows_backward(&self, tg: &super::TailGeom, chain: &mut Chain) {
        let ds = tg.elastica.segment;
        chain.bx.fill(0.0);
        chain.by.fill(0.0);
        for k in (0..tg.elastica.segments).rev() {
            let j = tg.offset + k;
            let seg = chain.segs[j - 3];
            let (ex, ey, inv) = (ds * seg.e.x, ds * seg.e.y, seg.inv_d);
            let m = chain.rows.nrows();
            let row = &mut chain.rows.as_mut_slice()[j * m..(j + 1) * m];
            for ((r, bx), by) in row.iter_mut().zip(&mut chain.bx).zip(&mut chain.by) {
                let v = (*r - ex * *bx - ey * *by) * inv;
                *r = v;
                *bx += seg.g.x * v;
                *by += seg.g.y * v;
            }
        }
    }

    /// The forward pass of one tail for every right-hand side, from the
    /// joint velocities in `chain.bx, chain.by`.
    fn rows_forward(&self, tg: &super::TailGeom, chain: &mut Chain) {
        let ds = tg.elastica.segment;
        for k in 0..tg.elastica.segments {
            let j = tg.offset + k;
            let seg = chain.segs[j - 3];
            let (gx, gy) = (seg.g.x * seg.inv_d, seg.g.y * seg.inv_d);
            let (ex, ey) = (ds * seg.e.x, ds * seg.e.y);
            let m = chain.rows.nrows();
            let row = &mut chain.rows.as_mut_slice()[j * m..(j + 1) * m];
            for ((r, px), py) in row.iter_mut().zip(&mut chain.bx).zip(&mut chain.by) {
                let w = *r - gx * *px - gy * *py;
                *r = w;
                *px += ex * w;
                *py += ey * w;
            }
        }
    }

    /// Subtracts `(dR/dq_j) f` from every column `j` of `jac`, with `R`
    /// factorised at `q` in `chain`. `R f = sum_k J_k^T K_k J_k f + ...`
    /// depends on `q` through the columns of `J_k` (each on its own
    /// angle), through `K_k` (on `phi_k`) and through the head's drag (on
    /// `theta`); the velocities `v_k = J_k f` and forces `F_k = K_k v_k`
    /// are formed once, so every column costs `O(N)`.
    pub(super) fn sub_drag_derivative(
        &self,
        q: &[f64],
        f: &[f64],
        chain: &mut Chain,
        jac: &mut DMatrix<f64>,
    ) {
        let (s, c) = q[2].sin_cos();
        let (axis, normal) = (Vector2::new(c, s), Vector2::new(-s, c));
        // The head: d/dtheta of D(theta) V.
        let dd = (normal * axis.transpose() + axis * normal.transpose())
            * (self.head.axial - self.head.transverse);
        let dv = dd * Vector2::new(f[0], f[1]);
        jac[(0, 2)] -= dv.x;
        jac[(1, 2)] -= dv.y;
        for (i, tg) in self.tails.iter().enumerate() {
            self.tail_drag_derivative(tg, chain.joints[i].0, (axis, f), chain, jac);
        }
    }

    /// [`Self::sub_drag_derivative`] for one tail: the `theta` column's
    /// share and every `phi_j` column.
    fn tail_drag_derivative(
        &self,
        tg: &super::TailGeom,
        cj: Vector2<f64>,
        (axis, f): (Vector2<f64>, &[f64]),
        chain: &mut Chain,
        jac: &mut DMatrix<f64>,
    ) {
        let (n, o, ds) = (tg.elastica.segments, tg.offset, tg.elastica.segment);
        self.tail_sums(tg, cj, f, chain);
        let segs = &chain.segs[o - 3..o - 3 + n];
        let (sk, sf, h) = (&chain.suffix_k, &chain.suffix_f, &chain.h);
        let sigma_a = tg.sigma * self.swimmer.head.semi_major;
        // theta: the joint's velocity shifts by d(c)/dtheta theta' for every
        // segment, and the theta row's own arm turns.
        let delta = axis * (-sigma_a * f[2]);
        let total = sk[0] * delta;
        jac[(0, 2)] -= total.x;
        jac[(1, 2)] -= total.y;
        jac[(2, 2)] -= cj.dot(&total) - sigma_a * axis.dot(&sf[0]);
        for i in 0..n {
            jac[(o + i, 2)] -= h[i].dot(&delta);
        }
        let dz = tg.rft.tangential - tg.rft.normal;
        let mut p = Vector2::new(f[0], f[1]) + cj * f[2];
        for j in 0..n {
            let seg = &segs[j];
            let v = p + seg.e * (0.5 * ds * f[o + j]);
            p += seg.e * (ds * f[o + j]);
            // d(e_j)/dphi_j = -sigma t_j; d(K_j)/dphi_j along v_j.
            let delta = seg.t * (-tg.sigma * ds * f[o + j]);
            let tp = seg.e * tg.sigma;
            let df = (tp * seg.t.dot(&v) + seg.t * tp.dot(&v)) * (ds * dz);
            let near = df + seg.k * (0.5 * delta);
            let total = near + sk[j + 1] * delta;
            let col = o + j;
            jac[(0, col)] -= total.x;
            jac[(1, col)] -= total.y;
            jac[(2, col)] -= cj.dot(&total);
            for (i, si) in segs.iter().enumerate().take(j) {
                jac[(o + i, col)] -= ds * si.e.dot(&total);
            }
            let own = seg.e.dot(&(sk[j + 1] * delta * ds + near * (0.5 * ds)))
                - tg.sigma * seg.t.dot(&(sf[j + 1] * ds + seg.k * v * (0.5 * ds)));
            jac[(col, col)] -= own;
            for i in j + 1..n {
                jac[(o + i, col)] -= h[i].dot(&delta);
            }
        }
    }

    /// One tail's suffix sums at velocity `f`: `S_k = sum_(m >= k) K_m`,
    /// `sum_(m >= k) F_m` and `h_k = (ds S_(k+1) + (ds/2) K_k) e_k`.
    fn tail_sums(&self, tg: &super::TailGeom, cj: Vector2<f64>, f: &[f64], chain: &mut Chain) {
        let (n, o, ds) = (tg.elastica.segments, tg.offset, tg.elastica.segment);
        let segs = &chain.segs[o - 3..o - 3 + n];
        chain.suffix_k.resize(n + 1, Matrix2::zeros());
        chain.suffix_f.resize(n + 1, Vector2::zeros());
        chain.h.resize(n, Vector2::zeros());
        let mut p = Vector2::new(f[0], f[1]) + cj * f[2];
        // Forward: the forces F_m, kept in suffix_f until summed.
        for (m, seg) in segs.iter().enumerate() {
            let v = p + seg.e * (0.5 * ds * f[o + m]);
            p += seg.e * (ds * f[o + m]);
            chain.suffix_f[m] = seg.k * v;
        }
        chain.suffix_k[n] = Matrix2::zeros();
        chain.suffix_f[n] = Vector2::zeros();
        for m in (0..n).rev() {
            let seg = &segs[m];
            chain.h[m] = (chain.suffix_k[m + 1] * ds + seg.k * (0.5 * ds)) * seg.e;
            chain.suffix_k[m] = chain.suffix_k[m + 1] + seg.k;
            let beyond = chain.suffix_f[m + 1];
            chain.suffix_f[m] += beyond;
        }
    }
}
