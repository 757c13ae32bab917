//! Banded matrices and their LU factorisation with partial pivoting.
//!
//! The Hessian of a discrete elastic rod couples only the degrees of freedom of one bending
//! stencil (two edges: 11 unknowns `x_{i-1}, theta_{i-1}, x_i, theta_i, x_{i+1}`), so it is
//! banded with half-bandwidth `kl = ku = 10` whatever the number of nodes. A banded LU costs
//! `O(n kl (kl + ku))` and needs no symbolic analysis (a general sparse LU would find the same
//! band by reordering, at a higher constant cost). Partial pivoting keeps it stable for the
//! indefinite matrices of a buckling rod or an inertial step, where a Cholesky factorisation
//! would fail. The algorithm is LAPACK's `dgbtf2`: row `i` stores columns
//! `i - kl ..= i + kl + ku`, the extra `kl` upper diagonals receiving the fill of the row
//! interchanges.

use crate::error::SolveError;
use crate::Result;

/// A square banded matrix with `kl` sub- and `ku` super-diagonals.
#[derive(Debug, Clone, PartialEq)]
pub struct BandedMatrix {
    n: usize,
    kl: usize,
    ku: usize,
    width: usize,
    data: Vec<f64>,
}

impl BandedMatrix {
    /// A zero `n x n` matrix with bandwidths `kl`, `ku`.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        BandedMatrix {
            n,
            kl,
            ku,
            width,
            data: vec![0.0; n * width],
        }
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    fn index(&self, i: usize, j: usize) -> usize {
        debug_assert!(j + self.kl >= i && j <= i + self.kl + self.ku);
        i * self.width + (j + self.kl - i)
    }

    /// Whether `(i, j)` lies inside the stored band of the unfactorised matrix.
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && j + self.kl >= i && j <= i + self.ku
    }

    /// Entry `(i, j)` (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            0.0
        }
    }

    /// Adds `value` to entry `(i, j)`, which must lie in the band.
    pub fn add(&mut self, i: usize, j: usize, value: f64) {
        assert!(self.in_band(i, j), "entry ({i}, {j}) outside the band");
        let k = self.index(i, j);
        self.data[k] += value;
    }

    /// Replaces row and column `k` by those of the identity (a fixed degree of freedom).
    pub fn fix(&mut self, k: usize) {
        let lo = k.saturating_sub(self.kl.max(self.ku));
        let hi = (k + self.kl.max(self.ku)).min(self.n - 1);
        for j in lo..=hi {
            if self.in_band(k, j) {
                let idx = self.index(k, j);
                self.data[idx] = 0.0;
            }
            if self.in_band(j, k) {
                let idx = self.index(j, k);
                self.data[idx] = 0.0;
            }
        }
        let idx = self.index(k, k);
        self.data[idx] = 1.0;
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        (0..self.n)
            .map(|i| {
                let lo = i.saturating_sub(self.kl);
                let hi = (i + self.ku).min(self.n - 1);
                (lo..=hi).map(|j| self.data[self.index(i, j)] * x[j]).sum()
            })
            .collect()
    }

    /// Solves `A x = b` in place of `b`, consuming the matrix (LU with partial pivoting).
    pub fn solve(mut self, b: &mut [f64]) -> Result<()> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        assert_eq!(b.len(), n);
        let scale = self.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut pivots = vec![0usize; n];
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + kl + ku).min(n - 1);
            let mut p = k;
            let mut best = self.data[self.index(k, k)].abs();
            for i in k + 1..=last_row {
                let v = self.data[self.index(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best.is_nan() || best <= scale * 1e-300 || !best.is_finite() {
                return Err(SolveError::Singular { row: k }.into());
            }
            pivots[k] = p;
            if p != k {
                for j in k..=last_col {
                    let (a, c) = (self.index(k, j), self.index(p, j));
                    self.data.swap(a, c);
                }
            }
            let pivot = self.data[self.index(k, k)];
            for i in k + 1..=last_row {
                let ik = self.index(i, k);
                let l = self.data[ik] / pivot;
                self.data[ik] = l;
                if l != 0.0 {
                    for j in k + 1..=last_col {
                        let kj = self.data[self.index(k, j)];
                        let ij = self.index(i, j);
                        self.data[ij] -= l * kj;
                    }
                }
            }
        }
        // Forward: interleaved interchanges and unit-lower eliminations.
        for k in 0..n {
            b.swap(k, pivots[k]);
            let bk = b[k];
            for i in k + 1..=(k + kl).min(n - 1) {
                b[i] -= self.data[self.index(i, k)] * bk;
            }
        }
        // Backward: upper triangle with kl + ku super-diagonals.
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..=(k + kl + ku).min(n - 1) {
                s -= self.data[self.index(k, j)] * b[j];
            }
            b[k] = s / self.data[self.index(k, k)];
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite {
                quantity: "banded rod solve".into(),
            }
            .into());
        }
        Ok(())
    }
}
