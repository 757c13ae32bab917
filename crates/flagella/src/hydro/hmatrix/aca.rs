//! Adaptive cross approximation with partial pivoting (Bebendorf 2000; Rjasanow & Steinbach,
//! *The Fast Solution of Boundary Integral Equations*, 2007, Algorithm 3.9).
//!
//! A block `M` (`m x n`) of a kernel smooth on the block (the clusters are well separated)
//! is approximated by `S_k = sum_l u_l v_l^T`, built from `k` residual rows and columns of
//! `M` only: pick a row `i`, take its residual `r = M[i, :] - S[i, :]`, pivot on its largest
//! entry `j`, take the residual column `c = M[:, j] - S[:, j]`, add `u = c / r_j, v = r`;
//! the next row is the largest entry of `u`. It stops when the new term is small,
//! `|u_k| |v_k| <= tolerance |S_k|_F` (the Frobenius norm updated exactly), so the error
//! of the block is about `tolerance` relative to its norm. The RSS kernel gives node rows
//! and columns three at a time (one target, or one node); the last three of each are kept.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// Rows checked before the approximation of a block is accepted.
const CHECK_ROWS: usize = 4;

/// A low-rank block `U V^T`.
#[derive(Debug, Clone)]
pub struct LowRank {
    /// `m x k`.
    pub u: Mat<f64>,
    /// `n x k`.
    pub v: Mat<f64>,
}

impl LowRank {
    /// The rank `k`.
    pub fn rank(&self) -> usize {
        self.u.ncols()
    }

    /// The same block at the smallest rank that keeps it to `tolerance` (relative, in the
    /// Frobenius norm): `U = Q_u R_u`, `V = Q_v R_v` (thin QR), the SVD `R_u R_v^T = W S Z^T`
    /// truncated where the tail of `S` falls below `tolerance |S|`, then
    /// `U' = Q_u W_r S_r`, `V' = Q_v Z_r`. ACA overestimates ranks (each step adds a term
    /// from one row and one column); this typically removes a third of them.
    pub fn recompressed(self, tolerance: f64) -> LowRank {
        let k = self.rank();
        if k < 2 || self.u.nrows() < k || self.v.nrows() < k {
            return self;
        }
        let (qu, qv) = (self.u.qr(), self.v.qr());
        let core = qu.thin_R() * qv.thin_R().transpose();
        let Ok(svd) = core.svd() else {
            return self;
        };
        let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
        let total: f64 = s.iter().map(|x| x * x).sum();
        let mut tail = 0.0;
        let mut rank = k;
        while rank > 1 && tail + s[rank - 1] * s[rank - 1] <= tolerance * tolerance * total {
            tail += s[rank - 1] * s[rank - 1];
            rank -= 1;
        }
        if rank == k {
            return self;
        }
        let w = Mat::from_fn(k, rank, |i, j| svd.U()[(i, j)] * s[j]);
        let z = svd.V().subcols(0, rank).to_owned();
        LowRank {
            u: qu.compute_thin_Q() * &w,
            v: qv.compute_thin_Q() * &z,
        }
    }

    /// Stored numbers.
    pub fn entries(&self) -> usize {
        self.u.nrows() * self.u.ncols() + self.v.nrows() * self.v.ncols()
    }
}

/// The growing factors `U` (`m x k`) and `V` (`n x k`), column-major.
struct Factors {
    m: usize,
    n: usize,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl Factors {
    fn rank(&self) -> usize {
        self.u.len() / self.m.max(1)
    }

    fn u(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.u, self.m, self.rank())
    }

    fn v(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.v, self.n, self.rank())
    }

    /// `raw - V U[i, :]^T`: the residual of row `i` given its raw entries.
    fn residual_row(&self, raw: impl Iterator<Item = f64>, i: usize) -> Vec<f64> {
        let weights: Vec<f64> = (0..self.rank()).map(|l| self.u[l * self.m + i]).collect();
        subtract_product(raw, self.v(), &weights, self.n)
    }

    /// `raw - U V[j, :]^T`: the residual of column `j`.
    fn residual_column(&self, raw: impl Iterator<Item = f64>, j: usize) -> Vec<f64> {
        let weights: Vec<f64> = (0..self.rank()).map(|l| self.v[l * self.n + j]).collect();
        subtract_product(raw, self.u(), &weights, self.m)
    }
}

/// `raw - factor w` for a tall `factor` and a short `w`.
fn subtract_product(
    raw: impl Iterator<Item = f64>,
    factor: MatRef<'_, f64>,
    w: &[f64],
    len: usize,
) -> Vec<f64> {
    let mut out = Mat::<f64>::zeros(len, 1);
    for (slot, value) in out.col_mut(0).iter_mut().zip(raw) {
        *slot = value;
    }
    if !w.is_empty() {
        let w = MatRef::from_column_major_slice(w, w.len(), 1);
        matmul(out.as_mut(), Accum::Add, factor, w, -1.0, Par::Seq);
    }
    out.col(0).iter().copied().collect()
}

/// `factor^T x`.
fn project(factor: MatRef<'_, f64>, x: &[f64]) -> Vec<f64> {
    let mut out = Mat::<f64>::zeros(factor.ncols(), 1);
    if factor.ncols() > 0 {
        let x = MatRef::from_column_major_slice(x, x.len(), 1);
        matmul(out.as_mut(), Accum::Replace, factor.transpose(), x, 1.0, Par::Seq);
    }
    out.col(0).iter().copied().collect()
}

/// The index of the largest `|values[i]|` with `allowed(i)`, the first on ties.
fn argmax(values: &[f64], allowed: impl Fn(usize) -> bool) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (i, v) in values.iter().enumerate() {
        if allowed(i) && best.is_none_or(|b| v.abs() > b.1) {
            best = Some((i, v.abs()));
        }
    }
    best.map(|b| b.0)
}

/// The approximation of an `m x n` block whose rows come three at a time from
/// `node_rows(node) -> 3 x n` and columns from `node_columns(node) -> m x 3`; `None` when
/// the rank would reach `max_rank` (the block is then cheaper stored dense).
pub fn aca(
    m: usize,
    n: usize,
    node_rows: &mut dyn FnMut(usize) -> Mat<f64>,
    node_columns: &mut dyn FnMut(usize) -> Mat<f64>,
    tolerance: f64,
    max_rank: usize,
) -> Option<LowRank> {
    let mut factors = Factors {
        m,
        n,
        u: Vec::new(),
        v: Vec::new(),
    };
    let mut used_rows = vec![false; m];
    let mut used_cols = vec![false; n];
    let mut norm_sq = 0.0f64;
    let mut row_cache: Option<(usize, Mat<f64>)> = None;
    let mut col_cache: Option<(usize, Mat<f64>)> = None;
    let mut fetch_row = |i: usize, cache: &mut Option<(usize, Mat<f64>)>| {
        if cache.as_ref().map(|c| c.0) != Some(i / 3) {
            *cache = Some((i / 3, node_rows(i / 3)));
        }
    };
    let mut row = 0usize;
    let mut zero_rows = 0;
    let mut small_terms = 0;
    loop {
        fetch_row(row, &mut row_cache);
        let raw = &row_cache.as_ref()?.1;
        let r = factors.residual_row((0..n).map(|j| raw[(row % 3, j)]), row);
        used_rows[row] = true;
        let Some(col) = argmax(&r, |j| !used_cols[j]).filter(|&j| r[j] != 0.0) else {
            // This row is already reproduced: try another, a few times.
            zero_rows += 1;
            match (0..m).find(|&i| !used_rows[i]) {
                Some(next) if zero_rows <= 3 => {
                    row = next;
                    continue;
                }
                _ => break,
            }
        };
        let delta = r[col];
        if col_cache.as_ref().map(|c| c.0) != Some(col / 3) {
            col_cache = Some((col / 3, node_columns(col / 3)));
        }
        let raw = &col_cache.as_ref()?.1;
        let c = factors.residual_column((0..m).map(|i| raw[(i, col % 3)]), col);
        used_cols[col] = true;
        let u: Vec<f64> = c.iter().map(|x| x / delta).collect();
        let uu: f64 = u.iter().map(|x| x * x).sum();
        let vv: f64 = r.iter().map(|x| x * x).sum();
        let (a, b) = (project(factors.u(), &u), project(factors.v(), &r));
        let cross: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
        norm_sq = (norm_sq + 2.0 * cross + uu * vv).max(0.0);
        let mut next = argmax(&u, |i| !used_rows[i]);
        factors.u.extend_from_slice(&u);
        factors.v.extend_from_slice(&r);
        if !(uu * vv).is_finite() || factors.rank() >= max_rank {
            return None;
        }
        // The term is small: stop when it is so twice in a row and a few rows spread over
        // the block (not pivots so far) agree, since one small term can come from a pivot
        // that missed the rest of the block (the known failure of partial pivoting).
        if (uu * vv).sqrt() <= tolerance * norm_sq.sqrt() {
            small_terms += 1;
            if small_terms >= 2 {
                let row_limit = tolerance * norm_sq.sqrt() / (m as f64).sqrt();
                let unused: Vec<usize> = (0..m).filter(|&i| !used_rows[i]).collect();
                let samples =
                    (1..=CHECK_ROWS).filter_map(|s| unused.get(s * unused.len() / (CHECK_ROWS + 1)).copied());
                let mut failing = None;
                for i in samples {
                    fetch_row(i, &mut row_cache);
                    let raw = &row_cache.as_ref()?.1;
                    let residual = factors.residual_row((0..n).map(|j| raw[(i % 3, j)]), i);
                    if residual.iter().map(|x| x * x).sum::<f64>().sqrt() > row_limit {
                        failing = Some(i);
                        break;
                    }
                }
                match failing {
                    None => break,
                    Some(i) => {
                        small_terms = 0;
                        next = Some(i);
                    }
                }
            }
        } else {
            small_terms = 0;
        }
        match next {
            Some(i) => row = i,
            None => break,
        }
    }
    Some(LowRank {
        u: factors.u().to_owned(),
        v: factors.v().to_owned(),
    })
}
