//! The pair operator of [`super::PairSolver`]: the two-helix system applied without forming
//! it (rotated self blocks through their one LU factorisation, two dense cross blocks, or one
//! and its half turn: [`CrossBlock`]), and its solve by GMRES on the Schur complement of the
//! block-preconditioned system.
//!
//! With the exact block diagonal `P = diag(A_00, A_11)` as left preconditioner the system
//! is `[I K_01; K_10 I] [f_0; f_1] = [b_0; b_1]` with `K_01 = A_00^-1 C_01`,
//! `K_10 = A_11^-1 C_10` and `b_j = A_jj^-1 u_j`. Eliminating `f_0 = b_0 - K_01 f_1` leaves
//!
//! ```text
//! (I - K_10 K_01) f_1 = b_1 - K_10 b_0
//! ```
//!
//! on one flagellum. The coupled operator's spectrum comes in pairs `1 +- sqrt(mu)` about
//! the eigenvalues `mu` of `K_10 K_01`, the Schur complement's is `1 - mu`: GMRES needs
//! about half the iterations on it (Saad, *Iterative Methods for Sparse Linear Systems*,
//! 2nd ed. 2003, section 14.2), each of the same cost (both cross-block products and both
//! triangular solves). With `f_0` from the elimination the first block row holds exactly,
//! so the residual of the whole preconditioned system is that of the Schur complement: the
//! tolerance keeps its meaning, relative to `|[b_0; b_1]|`.
//!
//! **What a solve costs.** The work is the operator's applications (two cross-block products
//! per phase, each a pass over a `3N x 3N` block in memory, and two triangular solves for
//! the batch). GMRES starts from `f_1 = 0`, whose residual is the right-hand side itself
//! (no application): the Krylov space of `b_1 - K_10 b_0` holds the first terms of the
//! Neumann series, so `k` iterations from zero do at least as well as `k - 1` from
//! `b_1 - K_10 b_0` plus its residual's application. The recomputed residual that ends the
//! solve applies `K_01` to the solution; [`solve_phases`] keeps that product for
//! `f_0 = b_0 - K_01 f_1` instead of applying the blocks again (the same product, bit for
//! bit).

use super::rotate_nodes;
use crate::hydro::krylov::{gmres_relative_to, GmresOptions, Identity, LinearOperator};
use crate::hydro::linear::LuFactor;
use crate::{Mat3, Result};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use std::sync::{Mutex, PoisonError};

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
    pub c10: CrossBlock<'a>,
}

/// How a cross block is held.
#[derive(Debug, Clone, Copy)]
pub enum CrossBlock<'a> {
    /// The assembled block.
    Assembled(MatRef<'a, f64>),
    /// `R_pi C R_pi^T` node block by node block, of the assembled block `C` of the half-turned
    /// configuration: `R_pi = diag(-1, -1, 1)`, the half turn about the central axis `z`
    /// that swaps the two helices (`super`'s module docs). Applied as `R_pi (C (R_pi x))`,
    /// with no block of its own.
    HalfTurnOf(MatRef<'a, f64>),
}

impl CrossBlock<'_> {
    /// `out = block x` (one or more columns).
    pub fn apply(&self, x: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
        match *self {
            CrossBlock::Assembled(block) => {
                matmul(out, Accum::Replace, block, x, 1.0, Par::Seq);
            }
            CrossBlock::HalfTurnOf(block) => {
                let mut turned = x.to_owned();
                half_turn_nodes(turned.as_mut());
                matmul(
                    out.as_mut(),
                    Accum::Replace,
                    block,
                    turned.as_ref(),
                    1.0,
                    Par::Seq,
                );
                half_turn_nodes(out);
            }
        }
    }
}

/// `v <- R_pi v` node by node, `R_pi = diag(-1, -1, 1)` (exact: two sign flips per node).
pub fn half_turn_nodes(mut v: MatMut<'_, f64>) {
    for col in 0..v.ncols() {
        for row in (0..v.nrows()).step_by(3) {
            v[(row, col)] = -v[(row, col)];
            v[(row + 1, col)] = -v[(row + 1, col)];
        }
    }
}

/// The Schur complements `I - K_10 K_01` of the preconditioned pair systems of several
/// phases (module docs), one per right-hand side: the batch is solved in lockstep so that
/// the triangular solves with the one factorised self block serve every phase at once (one
/// pass over the factor for all of them, where the cross blocks are one pass each).
struct SchurComplements<'a, 'b> {
    phases: &'a [PairOperator<'b>],
    self_block: &'a LuFactor,
    /// `(x, K_01 x)` of the last application to every phase (columns `0..phases`, in
    /// order): the residual that ends GMRES is such an application to the solution, and
    /// `f_0` needs its `K_01 f_1`.
    last_coupling: Mutex<Option<(Mat<f64>, Mat<f64>)>>,
}

impl SchurComplements<'_, '_> {
    /// `out[:, c] = K_j,1-j(phase columns[c]) x[:, c]` for every column.
    fn coupling(&self, j: usize, columns: &[usize], x: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
        for (slot, &phase) in columns.iter().enumerate() {
            let pair = &self.phases[phase];
            let cross = if j == 0 {
                CrossBlock::Assembled(pair.c01)
            } else {
                pair.c10
            };
            cross.apply(x.subcols(slot, 1), out.as_mut().subcols_mut(slot, 1));
        }
        self.solve_self(j, columns, out);
    }

    /// `v[:, c] <- A_jj(phase columns[c])^-1 v[:, c]`: the rotated self blocks
    /// `Q_j S^-1 Q_j^T` through the one factorisation, all columns in one triangular solve.
    fn solve_self(&self, j: usize, columns: &[usize], mut v: MatMut<'_, f64>) {
        for (slot, &phase) in columns.iter().enumerate() {
            rotate_nodes(
                v.as_mut().subcols_mut(slot, 1),
                &self.phases[phase].rotation[j].transpose(),
            );
        }
        self.self_block.solve_in_place(v.as_mut());
        for (slot, &phase) in columns.iter().enumerate() {
            rotate_nodes(v.as_mut().subcols_mut(slot, 1), &self.phases[phase].rotation[j]);
        }
    }
}

impl LinearOperator for SchurComplements<'_, '_> {
    fn dim(&self) -> usize {
        self.phases.first().map_or(0, |p| p.n3)
    }

    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        let columns: Vec<usize> = (0..x.ncols()).collect();
        self.apply_to(&columns, x, y);
    }

    fn apply_to(&self, columns: &[usize], x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let mut on_first = Mat::<f64>::zeros(x.nrows(), x.ncols());
        self.coupling(0, columns, x, on_first.as_mut());
        self.coupling(1, columns, on_first.as_ref(), y.as_mut());
        if columns.len() == self.phases.len() && columns.iter().enumerate().all(|(c, &p)| c == p) {
            *self.last_coupling.lock().unwrap_or_else(PoisonError::into_inner) =
                Some((x.to_owned(), on_first));
        }
        for col in 0..x.ncols() {
            for row in 0..x.nrows() {
                y[(row, col)] = x[(row, col)] - y[(row, col)];
            }
        }
    }
}

/// Solves the pair systems of `phases` (all of one geometry, so of one factorised
/// `self_block`) for the force densities of both flagella: `rhs[p][j]` is `8 pi mu` times
/// flagellum `j`'s node velocities in phase `p`. GMRES (restarted every 60 iterations;
/// [`crate::hydro::krylov`]) on the Schur complements (module docs), every phase its own
/// Krylov space but all in lockstep, from zero (module docs), each to relative residual
/// `tolerance` of its whole block-preconditioned system (so a phase's result does not depend
/// on the others in the batch). `f_0` reuses the `K_01 f_1` of the last residual. Returns
/// the densities of each phase and the most GMRES iterations any phase needed.
pub fn solve_phases(
    self_block: &LuFactor,
    phases: &[PairOperator<'_>],
    rhs: &[[Mat<f64>; 2]],
    tolerance: f64,
) -> Result<(Vec<[Mat<f64>; 2]>, usize)> {
    let count = phases.len();
    let Some(n3) = phases.first().map(|p| p.n3) else {
        return Ok((Vec::new(), 0));
    };
    let schur = SchurComplements {
        phases,
        self_block,
        last_coupling: Mutex::new(None),
    };
    let all: Vec<usize> = (0..count).collect();
    // b_j = A_jj^-1 u_j: the non-interacting solutions, one column per phase.
    let isolated = |j: usize| {
        let mut b = Mat::from_fn(n3, count, |row, p| rhs[p][j][(row, 0)]);
        schur.solve_self(j, &all, b.as_mut());
        b
    };
    let (b0, b1) = (isolated(0), isolated(1));
    let mut schur_rhs = Mat::<f64>::zeros(n3, count);
    schur.coupling(1, &all, b0.as_ref(), schur_rhs.as_mut());
    schur_rhs = &b1 - &schur_rhs;
    // Each phase's residual relative to its whole system's `|[b_0; b_1]|`.
    let whole: Vec<f64> = (0..count)
        .map(|p| b0.col(p).norm_l2().hypot(b1.col(p).norm_l2()))
        .collect();
    let options = GmresOptions {
        tolerance,
        ..GmresOptions::default()
    };
    // From zero: the residual is the right-hand side, with no application (module docs).
    let mut f1 = Mat::<f64>::zeros(n3, count);
    let iterations = gmres_relative_to(
        &schur,
        &Identity,
        schur_rhs.as_ref(),
        f1.as_mut(),
        &options,
        Some(&whole),
    )?
    .iterations;
    // K_01 f_1 from the residual that ended GMRES (an application to the solution itself).
    let last = schur
        .last_coupling
        .lock()
        .unwrap_or_else(PoisonError::into_inner)
        .take();
    let coupled = match last {
        Some((x, coupled)) if x == f1 => coupled,
        _ => {
            let mut coupled = Mat::<f64>::zeros(n3, count);
            schur.coupling(0, &all, f1.as_ref(), coupled.as_mut());
            coupled
        }
    };
    let f0 = &b0 - &coupled;
    let densities = (0..count)
        .map(|p| [f0.subcols(p, 1).to_owned(), f1.subcols(p, 1).to_owned()])
        .collect();
    Ok((densities, iterations))
}
