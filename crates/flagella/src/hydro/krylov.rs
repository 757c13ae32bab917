//! Restarted GMRES for several right-hand sides in lockstep, right-preconditioned.
//!
//! The RSS matrix is dense and not symmetric, so a Krylov method for general operators is
//! needed: GMRES (Saad & Schultz 1986) minimises the true residual `|b - A x|` over the
//! Krylov space, which makes its tolerance mean what it says. With right preconditioning,
//! `A M^-1 y = b, x = M^-1 y`, the residual GMRES monitors is that of the original system.
//!
//! Every right-hand side has its own Krylov basis, but the operator is applied to all of
//! them at once (one pass over the matrix for the 6 columns of a resistance matrix, or the
//! several motions of a time step), which is what makes the fast and iterative paths pay.
//! Orthogonalisation is classical Gram-Schmidt done twice (CGS2, Giraud et al. 2005): as
//! stable as modified Gram-Schmidt, in matrix-vector products. Nothing depends on the
//! thread count: products are faer's sequential kernels on fixed blocks.

use crate::error::SolveError;
use crate::Result;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// A linear operator `y = A x` on blocks of column vectors.
pub trait LinearOperator: Sync {
    /// Dimension `n` of the (square) operator.
    fn dim(&self) -> usize;
    /// Overwrites `y` (`n x k`) with `A x` (`x` is `n x k`).
    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>);
    /// [`apply`](Self::apply) to the right-hand sides `columns` of the solve (column `c` of
    /// `x` belongs to right-hand side `columns[c]`): an operator that is a different matrix
    /// for each right-hand side (a batch of independent systems solved in lockstep) reads
    /// which one here. By default the same operator for all.
    fn apply_to(&self, columns: &[usize], x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        let _ = columns;
        self.apply(x, y);
    }
}

/// A preconditioner: applies `M^-1` in place to a block of column vectors.
pub trait Preconditioner: Sync {
    /// Overwrites every column of `x` with `M^-1 x`.
    fn apply_inverse(&self, x: MatMut<'_, f64>);
}

/// No preconditioning (`M = I`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Identity;

impl Preconditioner for Identity {
    fn apply_inverse(&self, _x: MatMut<'_, f64>) {}
}

/// Options of a GMRES solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresOptions {
    /// Relative residual `|b - A x| / |b|` to reach in every column.
    pub tolerance: f64,
    /// Krylov basis size before a restart.
    pub restart: usize,
    /// Largest total number of iterations (operator applications per column).
    pub max_iterations: usize,
}

impl Default for GmresOptions {
    fn default() -> Self {
        GmresOptions {
            tolerance: 1e-10,
            restart: 60,
            max_iterations: 600,
        }
    }
}

/// What a solve took.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GmresStats {
    /// Iterations of the column that needed most.
    pub iterations: usize,
    /// Largest relative residual over the columns at the end (recomputed, not the
    /// recurrence's estimate).
    pub residual: f64,
    /// Operator applications (blocks of columns) in all.
    pub applications: usize,
}

/// The Arnoldi state of one right-hand side within a restart cycle.
struct Column {
    /// Orthonormal basis `V` (`n x (restart + 1)`), filled up to `size + 1` columns.
    basis: Mat<f64>,
    /// Hessenberg matrix after the Givens rotations: upper triangular `R`.
    hessenberg: Mat<f64>,
    /// Givens rotations `(cos, sin)`.
    rotations: Vec<(f64, f64)>,
    /// Rotated right-hand side of the least-squares problem.
    g: Vec<f64>,
    /// Basis vectors in use.
    size: usize,
    /// Whether this column has reached the tolerance in this cycle.
    done: bool,
}

fn norm(v: MatRef<'_, f64>) -> f64 {
    v.col(0).iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Solves `A x = b` for every column of `b`; `x` holds the initial guesses on entry (zeros,
/// or the previous time step's solution) and the solutions on return.
pub fn gmres(
    operator: &dyn LinearOperator,
    preconditioner: &dyn Preconditioner,
    b: MatRef<'_, f64>,
    x: MatMut<'_, f64>,
    options: &GmresOptions,
) -> Result<GmresStats> {
    gmres_relative_to(operator, preconditioner, b, x, options, None)
}

/// [`gmres`] with the tolerance of column `j` relative to `reference[j]` instead of
/// `|b_j|` (a system reduced from a larger one, whose residual is measured against the
/// larger right-hand side; the residuals in the stats are relative to it too). `None`:
/// relative to `|b_j|`.
pub fn gmres_relative_to(
    operator: &dyn LinearOperator,
    preconditioner: &dyn Preconditioner,
    b: MatRef<'_, f64>,
    mut x: MatMut<'_, f64>,
    options: &GmresOptions,
    reference: Option<&[f64]>,
) -> Result<GmresStats> {
    let n = operator.dim();
    let columns = b.ncols();
    let restart = options.restart.clamp(1, n.max(1));
    let rhs_norm: Vec<f64> = (0..columns).map(|j| norm(b.subcols(j, 1))).collect();
    // Zero right-hand sides have the zero solution; the others converge relative to `scale`.
    let b_norm: Vec<f64> = match reference {
        Some(r) => (0..columns)
            .map(|j| match (rhs_norm[j] > 0.0, r[j] > 0.0) {
                (true, true) => r[j],
                (true, false) => rhs_norm[j],
                (false, _) => 0.0,
            })
            .collect(),
        None => rhs_norm,
    };
    let mut stats = GmresStats::default();
    let mut iterations = vec![0usize; columns];
    // From a zero guess the residual is `b` itself: no product needed.
    let zero_guess = (0..columns).all(|j| x.as_ref().col(j).iter().all(|&v| v == 0.0));
    let mut residual = if zero_guess {
        b.to_owned()
    } else {
        residuals(operator, b, x.as_ref(), &mut stats)
    };
    loop {
        let active: Vec<usize> = (0..columns)
            .filter(|&j| b_norm[j] > 0.0 && residual.col(j).norm_l2() > options.tolerance * b_norm[j])
            .collect();
        for j in (0..columns).filter(|&j| b_norm[j] == 0.0) {
            x.as_mut().col_mut(j).fill(0.0);
        }
        if active.is_empty() {
            break;
        }
        if active.iter().any(|&j| iterations[j] >= options.max_iterations) {
            let worst = active
                .iter()
                .map(|&j| residual.col(j).norm_l2() / b_norm[j])
                .fold(0.0, f64::max);
            return Err(SolveError::NotConverged {
                method: "GMRES".into(),
                iterations: options.max_iterations,
                residual: worst,
                tolerance: options.tolerance,
            }
            .into());
        }
        let mut state: Vec<Column> = active
            .iter()
            .map(|&j| {
                let beta = residual.col(j).norm_l2();
                let mut basis = Mat::<f64>::zeros(n, restart + 1);
                for i in 0..n {
                    basis[(i, 0)] = residual[(i, j)] / beta;
                }
                let mut g = vec![0.0; restart + 1];
                g[0] = beta;
                Column {
                    basis,
                    hessenberg: Mat::zeros(restart + 1, restart),
                    rotations: Vec::with_capacity(restart),
                    g,
                    size: 0,
                    done: false,
                }
            })
            .collect();
        for k in 0..restart {
            let running: Vec<usize> = (0..state.len())
                .filter(|&c| !state[c].done && iterations[active[c]] < options.max_iterations)
                .collect();
            if running.is_empty() {
                break;
            }
            // w = A M^-1 v_k for every running column, in one application.
            let mut z = Mat::<f64>::zeros(n, running.len());
            for (slot, &c) in running.iter().enumerate() {
                z.col_mut(slot).copy_from(state[c].basis.col(k));
            }
            preconditioner.apply_inverse(z.as_mut());
            let mut w = Mat::<f64>::zeros(n, running.len());
            let columns: Vec<usize> = running.iter().map(|&c| active[c]).collect();
            operator.apply_to(&columns, z.as_ref(), w.as_mut());
            stats.applications += 1;
            for (slot, &c) in running.iter().enumerate() {
                iterations[active[c]] += 1;
                let column = &mut state[c];
                arnoldi_step(column, w.as_mut().subcols_mut(slot, 1), k);
                let j = active[c];
                if column.g[k + 1].abs() <= options.tolerance * b_norm[j] {
                    column.done = true;
                }
            }
        }
        // x += M^-1 V y for every active column.
        let mut update = Mat::<f64>::zeros(n, active.len());
        for (c, column) in state.iter().enumerate() {
            let y = least_squares(column);
            let basis = column.basis.as_ref().subcols(0, column.size);
            let y = Mat::from_fn(column.size, 1, |i, _| y[i]);
            matmul(
                update.as_mut().subcols_mut(c, 1),
                Accum::Replace,
                basis,
                y.as_ref(),
                1.0,
                Par::Seq,
            );
        }
        preconditioner.apply_inverse(update.as_mut());
        for (c, &j) in active.iter().enumerate() {
            let mut xj = x.as_mut().col_mut(j);
            xj += update.col(c);
        }
        if !(0..columns).all(|j| x.as_ref().col(j).iter().all(|v| v.is_finite())) {
            return Err(crate::FlagellaError::non_finite("the GMRES solution"));
        }
        residual = residuals(operator, b, x.as_ref(), &mut stats);
    }
    stats.iterations = iterations.iter().copied().max().unwrap_or(0);
    stats.residual = (0..columns)
        .filter(|&j| b_norm[j] > 0.0)
        .map(|j| residual.col(j).norm_l2() / b_norm[j])
        .fold(0.0, f64::max);
    Ok(stats)
}

/// `b - A x` for every column.
fn residuals(
    operator: &dyn LinearOperator,
    b: MatRef<'_, f64>,
    x: MatRef<'_, f64>,
    stats: &mut GmresStats,
) -> Mat<f64> {
    let mut ax = Mat::<f64>::zeros(b.nrows(), b.ncols());
    let columns: Vec<usize> = (0..b.ncols()).collect();
    operator.apply_to(&columns, x, ax.as_mut());
    stats.applications += 1;
    let mut r = b.to_owned();
    r -= &ax;
    r
}

/// Orthogonalises `w = A M^-1 v_k` against the basis (CGS2), appends it, and updates the
/// QR factorisation of the Hessenberg matrix by one Givens rotation.
fn arnoldi_step(column: &mut Column, mut w: MatMut<'_, f64>, k: usize) {
    let basis = column.basis.as_ref().subcols(0, k + 1);
    let mut h = Mat::<f64>::zeros(k + 1, 1);
    for _pass in 0..2 {
        let mut correction = Mat::<f64>::zeros(k + 1, 1);
        matmul(
            correction.as_mut(),
            Accum::Replace,
            basis.transpose(),
            w.as_ref(),
            1.0,
            Par::Seq,
        );
        matmul(w.as_mut(), Accum::Add, basis, correction.as_ref(), -1.0, Par::Seq);
        h += &correction;
    }
    let subdiagonal = norm(w.as_ref());
    let mut hk: Vec<f64> = (0..=k).map(|i| h[(i, 0)]).collect();
    hk.push(subdiagonal);
    if subdiagonal > 0.0 {
        for i in 0..w.nrows() {
            column.basis[(i, k + 1)] = w[(i, 0)] / subdiagonal;
        }
    }
    for (i, &(c, s)) in column.rotations.iter().enumerate() {
        let (a, b) = (hk[i], hk[i + 1]);
        hk[i] = c * a + s * b;
        hk[i + 1] = -s * a + c * b;
    }
    let denominator = hk[k].hypot(hk[k + 1]);
    let (c, s) = if denominator == 0.0 {
        (1.0, 0.0)
    } else {
        (hk[k] / denominator, hk[k + 1] / denominator)
    };
    column.rotations.push((c, s));
    hk[k] = denominator;
    for (i, value) in hk.iter().take(k + 1).enumerate() {
        column.hessenberg[(i, k)] = *value;
    }
    column.g[k + 1] = -s * column.g[k];
    column.g[k] *= c;
    column.size = k + 1;
    if subdiagonal == 0.0 {
        // Happy breakdown: the Krylov space is invariant and the solution exact.
        column.done = true;
    }
}

/// Back substitution `R y = g` of the rotated least-squares problem.
fn least_squares(column: &Column) -> Vec<f64> {
    let m = column.size;
    let mut y = vec![0.0; m];
    for i in (0..m).rev() {
        let sum: f64 = (i + 1..m).map(|j| column.hessenberg[(i, j)] * y[j]).sum();
        let diagonal = column.hessenberg[(i, i)];
        y[i] = if diagonal == 0.0 {
            0.0
        } else {
            (column.g[i] - sum) / diagonal
        };
    }
    y
}

/// A dense matrix as an operator; the product runs over fixed row blocks in parallel
/// (rayon's current pool), each with faer's sequential kernel, so the result does not depend
/// on the thread count.
#[derive(Debug, Clone)]
pub struct DenseOperator {
    matrix: Mat<f64>,
}

/// Rows per block of the parallel dense product.
const ROW_BLOCK: usize = 256;

impl DenseOperator {
    /// The operator of `matrix` (square).
    pub fn new(matrix: Mat<f64>) -> Self {
        DenseOperator { matrix }
    }

    /// The matrix.
    pub fn matrix(&self) -> MatRef<'_, f64> {
        self.matrix.as_ref()
    }
}

impl LinearOperator for DenseOperator {
    fn dim(&self) -> usize {
        self.matrix.nrows()
    }

    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        use rayon::prelude::*;
        let n = self.matrix.nrows();
        let mut blocks = Vec::with_capacity(n.div_ceil(ROW_BLOCK));
        let mut rest = y;
        let mut first = 0;
        while first < n {
            let rows = ROW_BLOCK.min(n - first);
            let (block, remaining) = rest.split_at_row_mut(rows);
            blocks.push((first, block));
            rest = remaining;
            first += rows;
        }
        blocks.into_par_iter().for_each(|(first, block)| {
            let rows = block.nrows();
            matmul(
                block,
                Accum::Replace,
                self.matrix.as_ref().subrows(first, rows),
                x,
                1.0,
                Par::Seq,
            );
        });
    }
}
