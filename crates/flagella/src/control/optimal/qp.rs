//! A small dense front end to the Clarabel interior-point solver for the convex quadratic
//! programs of the trajectory optimiser:
//! `min 1/2 x^T P x + q^T x` subject to `l <= x <= u`, `a_r^T x <= b_r` and `e_r^T x = d_r`.
//!
//! Clarabel (Goulart & Chen 2024, "Clarabel: an interior-point solver for conic programs
//! with quadratic objectives") takes `A x + s = b`, `s` in a cone; bounds and inequalities
//! are rows of the nonnegative cone here.

use crate::{FlagellaError, Result};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{DMatrix, DVector};

/// One sparse inequality row `sum_k coeff_k x_{index_k} <= bound`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// `(index, coefficient)` pairs.
    pub terms: Vec<(usize, f64)>,
    /// Right-hand side.
    pub bound: f64,
}

/// The quadratic program.
#[derive(Debug, Clone)]
pub struct QuadraticProgram {
    /// Hessian `P` (symmetric positive semidefinite): its upper triangle as CSC
    /// ([`upper_csc`], [`upper_csc_of`]), sparse so that long horizons stay cheap.
    pub hessian: CscMatrix<f64>,
    /// Linear term `q`.
    pub gradient: DVector<f64>,
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
    /// Inequalities `terms . x <= bound`.
    pub rows: Vec<Row>,
    /// Equalities `terms . x = bound`.
    pub equalities: Vec<Row>,
}

/// Upper triangle of a dense symmetric matrix as CSC.
pub fn upper_csc(m: &DMatrix<f64>) -> CscMatrix<f64> {
    upper_csc_of(m.ncols(), |r, c| m[(r, c)])
}

/// Upper triangle as CSC of the `n x n` matrix with entries `entry(r, c)`, symmetrised
/// (`(P_rc + P_cr) / 2`) and without its zeros.
pub fn upper_csc_of(n: usize, entry: impl Fn(usize, usize) -> f64) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..n {
        for r in 0..=c {
            let v = 0.5 * (entry(r, c) + entry(c, r));
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

impl QuadraticProgram {
    /// Solves; an error when Clarabel reports anything but (almost) solved.
    pub fn solve(&self) -> Result<DVector<f64>> {
        let n = self.gradient.len();
        // Rows: the equalities (zero cone), then x <= u, -x <= -l and the inequalities
        // (nonnegative cone); built column by column.
        let e = self.equalities.len();
        let m = 2 * n + self.rows.len();
        let mut columns: Vec<Vec<(usize, f64)>> =
            (0..n).map(|k| vec![(e + k, 1.0), (e + n + k, -1.0)]).collect();
        let mut b: Vec<f64> = Vec::with_capacity(e + m);
        for (r, row) in self.equalities.iter().enumerate() {
            for &(k, v) in &row.terms {
                columns[k].push((r, v));
            }
            b.push(row.bound);
        }
        b.extend(self.upper.iter().copied());
        b.extend(self.lower.iter().map(|l| -l));
        for (r, row) in self.rows.iter().enumerate() {
            for &(k, v) in &row.terms {
                columns[k].push((e + 2 * n + r, v));
            }
            b.push(row.bound);
        }
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        for col in &mut columns {
            col.sort_by_key(|e| e.0);
            for &(r, v) in col.iter() {
                rowval.push(r);
                nzval.push(v);
            }
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(e + m, n, colptr, rowval, nzval);
        let cones = [SupportedConeT::ZeroConeT(e), SupportedConeT::NonnegativeConeT(m)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .build()
            .map_err(|e| FlagellaError::non_finite(format!("QP settings: {e}")))?;
        let mut solver =
            DefaultSolver::new(&self.hessian, self.gradient.as_slice(), &a, &b, &cones, settings)
                .map_err(|e| FlagellaError::non_finite(format!("QP set-up: {e}")))?;
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let x = DVector::from_vec(solver.solution.x.clone());
                // Interior-point iterates sit strictly inside: clip onto the bounds.
                Ok(DVector::from_iterator(
                    n,
                    x.iter()
                        .enumerate()
                        .map(|(k, v)| v.clamp(self.lower[k], self.upper[k])),
                ))
            }
            status => Err(FlagellaError::non_finite(format!(
                "trajectory QP not solved ({status:?})"
            ))),
        }
    }
}
