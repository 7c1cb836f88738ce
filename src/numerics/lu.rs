//! A dense LU factorisation with partial pivoting that keeps its storage
//! from one factorisation to the next: the iteration matrix of
//! [`crate::numerics::ode`], factorised once per step, and the nonlocal
//! mobility, solved with it and with its transpose.
//!
//! Doolittle's elimination, `P A = L U` (Golub & Van Loan, *Matrix
//! Computations*, 4th ed., Algorithm 3.4.1), on rows stored contiguously so
//! that the update of each row is one vectorisable loop.

use nalgebra::DMatrix;

/// The work of one elimination step (entries updated) from which its rows
/// are updated in parallel: each row's arithmetic is the same either way,
/// so the factors are the same bits on any number of threads.
const PARALLEL_WORK: usize = 65_536;

/// Right-hand sides per parallel task of [`Lu::solve_columns`].
const COLUMNS_PER_TASK: usize = 16;

/// `P A = L U` of a square matrix, row-major, `L` unit lower triangular
/// below the diagonal and `U` on and above it.
#[derive(Debug, Clone, Default)]
pub struct Lu {
    n: usize,
    /// `L` and `U`, row by row.
    lu: Vec<f64>,
    /// Row `i` of `P A` is row `perm[i]` of `A`.
    perm: Vec<usize>,
}

impl Lu {
    /// Factorises `a`, reusing the storage. Returns false if `a` is
    /// singular to working precision (a zero or non-finite pivot).
    pub fn factor(&mut self, a: &DMatrix<f64>) -> bool {
        let n = a.nrows();
        self.n = n;
        self.lu.resize(n * n, 0.0);
        self.perm.clear();
        self.perm.extend(0..n);
        for (j, col) in a.column_iter().enumerate() {
            for (i, &v) in col.iter().enumerate() {
                self.lu[i * n + j] = v;
            }
        }
        for k in 0..n {
            let p = (k..n)
                .max_by(|&x, &y| {
                    self.lu[x * n + k]
                        .abs()
                        .total_cmp(&self.lu[y * n + k].abs())
                })
                .unwrap_or(k);
            let pivot = self.lu[p * n + k];
            if pivot == 0.0 || !pivot.is_finite() {
                return false;
            }
            if p != k {
                for j in 0..n {
                    self.lu.swap(k * n + j, p * n + j);
                }
                self.perm.swap(k, p);
            }
            let (top, rest) = self.lu.split_at_mut((k + 1) * n);
            let row_k = &top[k * n + k + 1..(k + 1) * n];
            let eliminate = |row: &mut [f64]| {
                let l = row[k] / pivot;
                row[k] = l;
                for (x, &u) in row[k + 1..].iter_mut().zip(row_k) {
                    *x -= l * u;
                }
            };
            if (n - k) * (n - k) < PARALLEL_WORK {
                rest.chunks_exact_mut(n).for_each(eliminate);
            } else {
                use rayon::prelude::*;
                rest.par_chunks_exact_mut(n).for_each(eliminate);
            }
        }
        true
    }

    /// Solves `A x = b` in place.
    pub fn solve(&self, b: &mut [f64], scratch: &mut Vec<f64>) {
        let n = self.n;
        scratch.clear();
        scratch.extend(self.perm.iter().map(|&p| b[p]));
        for i in 0..n {
            let row = &self.lu[i * n..i * n + i];
            let s: f64 = row.iter().zip(&scratch[..i]).map(|(l, x)| l * x).sum();
            scratch[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let s: f64 = row.iter().zip(&scratch[i + 1..]).map(|(u, x)| u * x).sum();
            scratch[i] = (scratch[i] - s) / self.lu[i * n + i];
        }
        b.copy_from_slice(scratch);
    }

    /// Solves `A X = B` in place for the columns of `b` (`n x m`), by rows:
    /// each elimination step is one update of a whole row of `X`.
    /// Columns are solved in parallel, in groups, each by the same
    /// arithmetic whatever the grouping.
    pub fn solve_columns(&self, b: &mut DMatrix<f64>) {
        use rayon::prelude::*;
        let n = self.n;
        b.as_mut_slice()
            .par_chunks_mut(n * COLUMNS_PER_TASK)
            .for_each(|chunk| {
                let mut group = DMatrix::from_column_slice(n, chunk.len() / n, chunk);
                self.solve_group(&mut group);
                chunk.copy_from_slice(group.as_slice());
            });
    }

    /// [`Self::solve_columns`] for one group of columns.
    fn solve_group(&self, b: &mut DMatrix<f64>) {
        let (n, m) = (self.n, b.ncols());
        let rows = b.transpose();
        let mut x = DMatrix::<f64>::zeros(m, n);
        for (i, &p) in self.perm.iter().enumerate() {
            x.column_mut(i).copy_from(&rows.column(p));
        }
        let data = x.as_mut_slice();
        for i in 0..n {
            let (done, rest) = data.split_at_mut(i * m);
            let row = &mut rest[..m];
            for (k, &l) in self.lu[i * n..i * n + i].iter().enumerate() {
                if l != 0.0 {
                    let xk = &done[k * m..(k + 1) * m];
                    row.iter_mut().zip(xk).for_each(|(x, &y)| *x -= l * y);
                }
            }
        }
        for i in (0..n).rev() {
            let (head, done) = data.split_at_mut((i + 1) * m);
            let row = &mut head[i * m..];
            for (k, &u) in self.lu[i * n + i + 1..(i + 1) * n].iter().enumerate() {
                if u != 0.0 {
                    let xk = &done[k * m..(k + 1) * m];
                    row.iter_mut().zip(xk).for_each(|(x, &y)| *x -= u * y);
                }
            }
            let pivot = self.lu[i * n + i];
            row.iter_mut().for_each(|x| *x /= pivot);
        }
        b.copy_from(&x.transpose());
    }

    /// Solves `A^T x = b` in place: `U^T z = b`, then `L^T w = z`, then
    /// `x = P^T w`, each by rows of the factors.
    pub fn solve_transpose(&self, b: &mut [f64], scratch: &mut Vec<f64>) {
        let n = self.n;
        scratch.clear();
        scratch.extend_from_slice(b);
        for k in 0..n {
            let row = &self.lu[k * n..(k + 1) * n];
            let z = scratch[k] / row[k];
            scratch[k] = z;
            for (x, &u) in scratch[k + 1..].iter_mut().zip(&row[k + 1..]) {
                *x -= u * z;
            }
        }
        for k in (0..n).rev() {
            let w = scratch[k];
            let row = &self.lu[k * n..k * n + k];
            for (x, &l) in scratch[..k].iter_mut().zip(row) {
                *x -= l * w;
            }
        }
        for (i, &p) in self.perm.iter().enumerate() {
            b[p] = scratch[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // A zero leading entry: no solution without a row exchange.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 2.0, 1.0, 4.0, //
                3.0, -1.0, 2.0, 0.5, //
                1.0, 1.0, -3.0, 2.0, //
                -2.0, 0.5, 1.0, 1.0,
            ],
        );
        let x = [1.0, -2.0, 0.5, 3.0];
        let mut b: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|j| a[(i, j)] * x[j]).sum())
            .collect();
        let mut lu = Lu::default();
        assert!(lu.factor(&a));
        lu.solve(&mut b, &mut Vec::new());
        for i in 0..4 {
            assert!((b[i] - x[i]).abs() < 1e-13, "{b:?}");
        }
        let mut c: Vec<f64> = (0..4)
            .map(|i| (0..4).map(|j| a[(j, i)] * x[j]).sum())
            .collect();
        lu.solve_transpose(&mut c, &mut Vec::new());
        for i in 0..4 {
            assert!((c[i] - x[i]).abs() < 1e-13, "{c:?}");
        }
        let mut many = DMatrix::from_fn(4, 2, |i, k| {
            (0..4).map(|j| a[(i, j)] * x[j] * (k + 1) as f64).sum()
        });
        lu.solve_columns(&mut many);
        for i in 0..4 {
            for k in 0..2 {
                assert!(
                    (many[(i, k)] - x[i] * (k + 1) as f64).abs() < 1e-13,
                    "{many}"
                );
            }
        }
        let singular = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu.factor(&singular));
    }
}
