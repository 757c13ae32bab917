//! Dense LU with partial pivoting (faer) and a 1-norm condition estimate.
//!
//! The RSS matrix is not symmetric, so LU with partial pivoting is the right factorisation
//! (never LDLT or Cholesky, docs/model.md section 2). The factorisation's parallelism is
//! passed in explicitly (`faer::Par::Seq` inside parallel sweeps); faer's parallel LU (0.24)
//! splits its matrix products by output tiles and its row swaps by columns, never an inner
//! sum, so its factors are bit-identical on any number of threads (test
//! `unit_hydro_kernel::linear::parallel_lu_is_bit_identical_to_sequential`). The triangular
//! solves are always sequential: faer's parallel matrix-vector product splits the inner sum,
//! and its result would depend on the thread count.
//! The condition number is estimated with Hager's method as refined by Higham (1988,
//! LAPACK `dlacon`): a few solves with `A` and `A^T`, `O(n^2)` each.

use crate::error::SolveError;
use crate::{FlagellaError, Result};
use dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Mat, MatMut, MatRef, Par};

/// An LU factorisation `P A = L U` held in place.
#[derive(Debug, Clone)]
pub struct LuFactor {
    lu: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    norm_1: f64,
}

impl LuFactor {
    /// Factorises the square matrix `a` (consumed) with the given parallelism (the factors do
    /// not depend on it).
    pub fn new(mut a: Mat<f64>, par: Par) -> Result<Self> {
        let n = a.nrows();
        assert_eq!(n, a.ncols(), "LU needs a square matrix");
        let norm_1 = (0..n)
            .map(|j| a.col(j).iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        if !norm_1.is_finite() {
            return Err(FlagellaError::non_finite("hydrodynamic matrix"));
        }
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        let mut buffer = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
            n,
            n,
            par,
            Default::default(),
        ));
        factor::lu_in_place(
            a.as_mut(),
            &mut perm,
            &mut perm_inv,
            par,
            MemStack::new(&mut buffer),
            Default::default(),
        );
        if let Some(row) = (0..n).find(|&i| a[(i, i)] == 0.0 || !a[(i, i)].is_finite()) {
            return Err(SolveError::Singular { row }.into());
        }
        Ok(LuFactor {
            lu: a,
            perm,
            perm_inv,
            norm_1,
        })
    }

    /// Dimension of the system.
    pub fn dim(&self) -> usize {
        self.lu.nrows()
    }

    fn perm(&self) -> PermRef<'_, usize> {
        PermRef::new_checked(&self.perm, &self.perm_inv, self.perm.len())
    }

    /// Overwrites the columns of `rhs` with the solutions of `A x = rhs`.
    pub fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        self.solve_with(rhs, false);
    }

    /// Overwrites the columns of `rhs` with the solutions of `A^T x = rhs`.
    pub fn solve_transpose_in_place(&self, rhs: MatMut<'_, f64>) {
        self.solve_with(rhs, true);
    }

    /// The triangular solves with `P A = L U` (or its transpose) in faer's scratch space,
    /// sequentially (module documentation).
    fn solve_with(&self, rhs: MatMut<'_, f64>, transpose: bool) {
        let (n, k, par) = (self.dim(), rhs.ncols(), Par::Seq);
        let scratch = if transpose {
            solve::solve_transpose_in_place_scratch::<usize, f64>(n, k, par)
        } else {
            solve::solve_in_place_scratch::<usize, f64>(n, k, par)
        };
        let mut buffer = MemBuffer::new(scratch);
        let stack = MemStack::new(&mut buffer);
        let lu = self.lu.as_ref();
        if transpose {
            solve::solve_transpose_in_place(lu, lu, self.perm(), rhs, par, stack);
        } else {
            solve::solve_in_place(lu, lu, self.perm(), rhs, par, stack);
        }
    }

    /// Overwrites the columns of `x` with `A x`, the factorised matrix applied through its
    /// factors: `A x = P^-1 L (U x)` (two triangular products, as cheap as a solve; the
    /// result equals the product with `A` to rounding, `|A x - P^-1 L U x| <~ n u |L| |U| |x|`).
    pub fn apply_in_place(&self, mut x: MatMut<'_, f64>) {
        use faer::linalg::matmul::triangular::BlockStructure;
        let upper = self.triangular_product(BlockStructure::TriangularUpper, x.as_ref());
        let lower = self.triangular_product(BlockStructure::UnitTriangularLower, upper.as_ref());
        // Row i of L U is row perm[i] of A.
        for j in 0..x.ncols() {
            for (i, &row) in self.perm.iter().enumerate() {
                x[(row, j)] = lower[(i, j)];
            }
        }
    }

    /// The product of the `structure` part of the packed factors (`U`, or `L` with its unit
    /// diagonal) with `x`.
    fn triangular_product(
        &self,
        structure: faer::linalg::matmul::triangular::BlockStructure,
        x: MatRef<'_, f64>,
    ) -> Mat<f64> {
        use faer::linalg::matmul::triangular::{matmul, BlockStructure};
        let mut product = Mat::<f64>::zeros(x.nrows(), x.ncols());
        matmul(
            product.as_mut(),
            BlockStructure::Rectangular,
            faer::Accum::Replace,
            self.lu.as_ref(),
            structure,
            x,
            BlockStructure::Rectangular,
            1.0,
            Par::Seq,
        );
        product
    }

    /// Solves `A x = b` for one right-hand side.
    pub fn solve_vec(&self, b: &[f64]) -> Vec<f64> {
        let mut rhs = Mat::from_fn(b.len(), 1, |i, _| b[i]);
        self.solve_in_place(rhs.as_mut());
        (0..b.len()).map(|i| rhs[(i, 0)]).collect()
    }

    /// 1-norm of the factorised matrix.
    pub fn norm_1(&self) -> f64 {
        self.norm_1
    }

    /// Estimate of `cond_1(A) = |A|_1 |A^-1|_1` (a lower bound, usually within a factor 3).
    pub fn condition_estimate(&self) -> f64 {
        self.norm_1 * self.inverse_norm_1_estimate()
    }

    /// Hager-Higham estimate of `|A^-1|_1`.
    fn inverse_norm_1_estimate(&self) -> f64 {
        let n = self.dim();
        if n == 0 {
            return 0.0;
        }
        let mut x = Mat::from_fn(n, 1, |_, _| 1.0 / n as f64);
        let mut estimate = 0.0;
        let mut last_index = usize::MAX;
        for _ in 0..5 {
            self.solve_in_place(x.as_mut());
            let norm: f64 = (0..n).map(|i| x[(i, 0)].abs()).sum();
            if norm <= estimate {
                break;
            }
            estimate = norm;
            let mut z = Mat::from_fn(n, 1, |i, _| if x[(i, 0)] >= 0.0 { 1.0 } else { -1.0 });
            self.solve_transpose_in_place(z.as_mut());
            let (j, zmax) =
                (0..n)
                    .map(|i| (i, z[(i, 0)].abs()))
                    .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best });
            if j == last_index {
                break;
            }
            last_index = j;
            let _ = zmax;
            x = Mat::from_fn(n, 1, |i, _| if i == j { 1.0 } else { 0.0 });
        }
        // Higham's alternative vector guards against the worst cases of the iteration.
        let mut alt = Mat::from_fn(n, 1, |i, _| {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            sign * (1.0 + i as f64 / (n.max(2) - 1) as f64)
        });
        self.solve_in_place(alt.as_mut());
        let alt_norm = 2.0 * (0..n).map(|i| alt[(i, 0)].abs()).sum::<f64>() / (3.0 * n as f64);
        estimate.max(alt_norm)
    }
}
