//! The pair operator of [`super::PairSolver`]: the two-helix system applied without forming
//! it (rotated self blocks through their one LU factorisation, two dense cross blocks), and
//! GMRES on it preconditioned by the exact block diagonal.

use super::rotate_nodes;
use crate::error::SolveError;
use crate::hydro::linear::LuFactor;
use crate::{Mat3, Result};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

/// The full pair matrix applied without forming it.
#[derive(Debug)]
pub struct PairOperator<'a> {
    /// Rows of one flagellum's block (3 per node).
    pub n3: usize,
    /// The rotation of each flagellum's frame from the base helix's.
    pub rotation: [Mat3; 2],
    /// The cross block: velocities on flagellum 0 from forces on flagellum 1.
    pub c01: MatRef<'a, f64>,
    /// The cross block: velocities on flagellum 1 from forces on flagellum 0.
    pub c10: MatRef<'a, f64>,
}

impl PairOperator<'_> {
    /// `y = x + P^-1 C x`: the pair operator left-preconditioned by its exact block diagonal
    /// `P = diag(A11, A22)`, so only the coupling `C` (the cross blocks) remains.
    fn preconditioned(&self, lu: &LuFactor, x: &[Mat<f64>; 2]) -> [Mat<f64>; 2] {
        let mut out = [Mat::<f64>::zeros(self.n3, 1), Mat::<f64>::zeros(self.n3, 1)];
        matmul(
            out[0].as_mut(),
            Accum::Replace,
            self.c01,
            x[1].as_ref(),
            1.0,
            Par::Seq,
        );
        matmul(
            out[1].as_mut(),
            Accum::Replace,
            self.c10,
            x[0].as_ref(),
            1.0,
            Par::Seq,
        );
        for j in 0..2 {
            rotate_nodes(out[j].as_mut(), &self.rotation[j].transpose());
            lu.solve_in_place(out[j].as_mut());
            rotate_nodes(out[j].as_mut(), &self.rotation[j]);
            out[j] += &x[j];
        }
        out
    }

    /// GMRES (restarted every 60 iterations, modified Gram-Schmidt Arnoldi, Givens
    /// rotations; Saad & Schultz 1986) on the block-preconditioned system
    /// `(I + P^-1 C) f = P^-1 b`, converged to relative residual `tolerance`. One iteration
    /// costs two cross-block products and two triangular solves, like a Gauss-Seidel sweep,
    /// but the Krylov space converges in far fewer iterations when the flagella interact
    /// strongly (long flagella close together).
    pub(super) fn gmres(
        &self,
        lu: &LuFactor,
        rhs: &[Mat<f64>; 2],
        tolerance: f64,
    ) -> Result<([Mat<f64>; 2], usize)> {
        let n = self.n3;
        let solve_diagonal = |j: usize, mut v: Mat<f64>| {
            rotate_nodes(v.as_mut(), &self.rotation[j].transpose());
            lu.solve_in_place(v.as_mut());
            rotate_nodes(v.as_mut(), &self.rotation[j]);
            v
        };
        let flatten = |v: &[Mat<f64>; 2]| -> Vec<f64> { (0..2 * n).map(|i| v[i / n][(i % n, 0)]).collect() };
        let unflatten = |v: &[f64]| -> [Mat<f64>; 2] {
            [
                Mat::from_fn(n, 1, |i, _| v[i]),
                Mat::from_fn(n, 1, |i, _| v[n + i]),
            ]
        };
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let b = flatten(&[
            solve_diagonal(0, rhs[0].clone()),
            solve_diagonal(1, rhs[1].clone()),
        ]);
        let b_norm = dot(&b, &b).sqrt();
        // The block-diagonal solution is the initial guess (no interaction).
        let mut x = b.clone();
        let restart = 60;
        let mut total = 0;
        for _cycle in 0..10 {
            let ax = flatten(&self.preconditioned(lu, &unflatten(&x)));
            let r: Vec<f64> = b.iter().zip(&ax).map(|(bi, ai)| bi - ai).collect();
            let beta = dot(&r, &r).sqrt();
            if beta <= tolerance * b_norm {
                return Ok((unflatten(&x), total));
            }
            let mut basis: Vec<Vec<f64>> = vec![r.iter().map(|v| v / beta).collect()];
            let mut h = vec![vec![0.0; restart]; restart + 1];
            let mut cs = vec![0.0; restart];
            let mut sn = vec![0.0; restart];
            let mut g = vec![0.0; restart + 1];
            g[0] = beta;
            let mut k_used = 0;
            for k in 0..restart {
                total += 1;
                let mut w = flatten(&self.preconditioned(lu, &unflatten(&basis[k])));
                for (i, v) in basis.iter().enumerate() {
                    h[i][k] = dot(&w, v);
                    w.iter_mut().zip(v).for_each(|(wi, vi)| *wi -= h[i][k] * vi);
                }
                h[k + 1][k] = dot(&w, &w).sqrt();
                for i in 0..k {
                    let t = cs[i] * h[i][k] + sn[i] * h[i + 1][k];
                    h[i + 1][k] = -sn[i] * h[i][k] + cs[i] * h[i + 1][k];
                    h[i][k] = t;
                }
                let denom = h[k][k].hypot(h[k + 1][k]);
                cs[k] = h[k][k] / denom;
                sn[k] = h[k + 1][k] / denom;
                h[k][k] = denom;
                h[k + 1][k] = 0.0;
                g[k + 1] = -sn[k] * g[k];
                g[k] *= cs[k];
                k_used = k + 1;
                let subdiagonal = dot(&w, &w).sqrt();
                if g[k + 1].abs() <= tolerance * b_norm || subdiagonal == 0.0 {
                    break;
                }
                basis.push(w.iter().map(|v| v / subdiagonal).collect());
            }
            // Back substitution for the Krylov coefficients, then update x.
            let mut y = vec![0.0; k_used];
            for i in (0..k_used).rev() {
                let sum: f64 = (i + 1..k_used).map(|j| h[i][j] * y[j]).sum();
                y[i] = (g[i] - sum) / h[i][i];
            }
            for (yi, v) in y.iter().zip(&basis) {
                x.iter_mut().zip(v).for_each(|(xi, vi)| *xi += yi * vi);
            }
            if !x.iter().all(|v| v.is_finite()) {
                break;
            }
        }
        let ax = flatten(&self.preconditioned(lu, &unflatten(&x)));
        let residual = b
            .iter()
            .zip(&ax)
            .map(|(bi, ai)| (bi - ai).powi(2))
            .sum::<f64>()
            .sqrt()
            / b_norm;
        if residual <= tolerance {
            return Ok((unflatten(&x), total));
        }
        Err(SolveError::NotConverged {
            method: "GMRES pair solve".into(),
            iterations: total,
            residual,
            tolerance,
        }
        .into())
    }
}
