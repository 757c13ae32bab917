//! Which linear solver serves an RSS system, and what a solve cost.
//!
//! * `dense`: LU with partial pivoting of the assembled `3N x 3N` matrix (exact to rounding,
//!   `O(N^3)` time, `O(N^2)` memory), with a condition estimate.
//! * `iterative`: the matrix by filament blocks as an operator (congruent filaments share
//!   one self block, cross blocks of well-separated filaments compressed), GMRES with the
//!   LU-factorised blocks of overlapping stretches of the filaments as preconditioner,
//!   congruent stretches sharing one factor (`O(N^2)` per iteration, a few iterations).
//! * `fast`: a hierarchical matrix (near blocks dense, far blocks compressed by adaptive
//!   cross approximation to `tolerance`) with GMRES and a block preconditioner: memory and
//!   time per iteration about `N log N` (see `hmatrix`).
//! * `auto` picks by size: dense for small systems, iterative while the dense matrix is cheap
//!   to hold and apply, fast beyond. The thresholds are set from the benchmarks in
//!   docs/benchmarks.md.

use serde::{Deserialize, Serialize};

/// The `[discretization] solver` key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// By problem size.
    #[default]
    Auto,
    /// Dense LU.
    Dense,
    /// Dense operator, block-preconditioned GMRES.
    Iterative,
    /// Hierarchical-matrix operator, block-preconditioned GMRES.
    Fast,
}

/// The solver a system actually uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// Dense LU.
    Dense,
    /// Dense operator, GMRES.
    Iterative,
    /// Hierarchical matrix, GMRES.
    Fast,
}

impl SolverKind {
    /// The config word.
    pub fn name(&self) -> &'static str {
        match self {
            SolverKind::Dense => "dense",
            SolverKind::Iterative => "iterative",
            SolverKind::Fast => "fast",
        }
    }
}

/// Up to this many nodes `auto` factorises the dense matrix. Measured on two congruent
/// helices (docs/benchmarks.md): the iterative path, one shared `3N/2` block LU and about
/// ten GMRES iterations, is already faster than the `3N` dense LU at 64 nodes (1.6 against
/// 1.9 ms) and 1.7 times faster at 128; the threshold stays at 128 so that small systems,
/// and single filaments (whose preconditioner block is the whole matrix, iterating only
/// adding to the LU), keep the exact dense solve and its condition estimate.
pub const AUTO_DENSE_MAX_NODES: usize = 128;
/// Up to this many nodes `auto` applies the dense matrix iteratively; beyond, the
/// hierarchical matrix.
pub const AUTO_ITERATIVE_MAX_NODES: usize = 800;

/// Below this shortest segment length over regularization `auto` does not pick the fast
/// solver while the dense matrix fits: the system is then ill-conditioned, and the
/// compression error, amplified by the preconditioner, stalls GMRES.
pub const AUTO_FAST_MIN_LENGTH_OVER_EPSILON: f64 = 1.0;

impl SolverChoice {
    /// The solver for a system of `nodes` nodes whose shortest segment is
    /// `length_over_epsilon` regularization lengths long; `dense_fits`: whether the dense
    /// matrix fits in the memory allowed.
    pub fn resolve(&self, nodes: usize, length_over_epsilon: f64, dense_fits: bool) -> SolverKind {
        match self {
            SolverChoice::Dense => SolverKind::Dense,
            SolverChoice::Iterative => SolverKind::Iterative,
            SolverChoice::Fast => SolverKind::Fast,
            SolverChoice::Auto if nodes <= AUTO_DENSE_MAX_NODES => SolverKind::Dense,
            SolverChoice::Auto if nodes <= AUTO_ITERATIVE_MAX_NODES && dense_fits => SolverKind::Iterative,
            SolverChoice::Auto if length_over_epsilon < AUTO_FAST_MIN_LENGTH_OVER_EPSILON && dense_fits => {
                SolverKind::Iterative
            }
            SolverChoice::Auto => SolverKind::Fast,
        }
    }
}

/// Wall-clock time spent in the stages of the hydrodynamic solves (s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HydroTiming {
    /// Kernel evaluation and assembly (dense matrix or hierarchical blocks).
    pub assemble: f64,
    /// LU factorisation (the whole matrix, or the preconditioner's blocks).
    pub factor: f64,
    /// Triangular solves or GMRES iterations.
    pub solve: f64,
    /// The three together.
    pub total: f64,
}

impl HydroTiming {
    /// Adds `other` to `self`.
    pub fn accumulate(&mut self, other: &HydroTiming) {
        self.assemble += other.assemble;
        self.factor += other.factor;
        self.solve += other.solve;
        self.total += other.total;
    }
}

/// Seconds since `start`.
pub(crate) fn seconds_since(start: std::time::Instant) -> f64 {
    start.elapsed().as_secs_f64()
}
