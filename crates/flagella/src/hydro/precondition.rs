//! Block-Jacobi preconditioning of the RSS system: `M = diag(A_11, A_22, ...)`, each block
//! factorised by LU.
//!
//! With one block per filament, `M^-1 A = I + M^-1 C` leaves only the coupling `C` between
//! filaments, which is weak compared with each filament's self-interaction (its log-singular
//! local drag), so GMRES converges in a few iterations whatever the discretisation. For
//! filaments too long to factorise whole, the blocks are consecutive stretches of nodes
//! (clusters) instead, possibly overlapping: then only a disjoint part of each block's
//! solution is kept (restricted additive Schwarz, Cai & Sarkis 1999; `stretch`). Congruent filaments (`congruence`) share one factorisation: a block
//! `A_jj = Q_blk A_ii Q_blk^T` is solved as `Q_blk A_ii^-1 Q_blk^T b`, all the blocks of one
//! factor in one multi-column solve. The factors are solved in parallel, each sequentially,
//! and factorised in parallel, block by block or (fewer blocks than threads) each by faer's
//! parallel LU, whose factors are bit-identical to the sequential ones: the result does not
//! depend on the thread count.

use super::congruence::rotate_nodes;
use super::krylov::Preconditioner;
use super::linear::LuFactor;
use crate::{Mat3, Result};
use faer::{Mat, MatMut, Par};
use rayon::prelude::*;
use std::ops::Range;

/// `M^-1` for a block-diagonal `M` whose blocks cover consecutive ranges of unknowns.
#[derive(Debug, Clone)]
pub struct BlockJacobi {
    /// Unknowns of each block, consecutive and covering `0..dim`.
    ranges: Vec<Range<usize>>,
    /// The factorisations.
    factors: Vec<LuFactor>,
    /// For each range: the factor of its block and the rotation `Q` with
    /// `block = Q_blk factor Q_blk^T` (`None`: the factor's own block).
    uses: Vec<(usize, Option<Mat3>)>,
    /// The unknowns of each block's solution that are kept (`None`: all, the ranges do not
    /// overlap). Overlapping blocks keep disjoint parts covering `0..dim`: restricted
    /// additive Schwarz.
    kept: Option<Vec<Range<usize>>>,
    /// The blocks of each factor, in order (a block's place in its factor's multi-column
    /// solve).
    members: Vec<Vec<usize>>,
    /// The unknowns' order: `permutation[k]` is the unknown at position `k` of the blocks'
    /// order (`None`: the identity).
    permutation: Option<Vec<usize>>,
}

impl BlockJacobi {
    /// Factorises `blocks` (one square matrix per consecutive range of unknowns, in order), in
    /// parallel: one block per thread of `par`, or, with fewer blocks than threads, each by
    /// faer's parallel LU (the factors do not depend on the thread count).
    pub fn new(blocks: Vec<(Range<usize>, Mat<f64>)>, par: Par) -> Result<Self> {
        let (ranges, blocks): (Vec<_>, Vec<_>) = blocks.into_iter().unzip();
        let factors = factorise(blocks, par)?;
        let uses = (0..factors.len()).map(|f| (f, None)).collect();
        Ok(Self::assembled(ranges, factors, uses))
    }

    /// Blocks that share factorisations: `blocks` are the distinct blocks (factorised in
    /// parallel as by [`new`](Self::new)), and range `k` of `ranges` has the block
    /// `Q_blk blocks[f] Q_blk^T` for `uses[k] = (f, Some(Q))` (`None`: `blocks[f]` itself).
    pub fn shared(
        ranges: Vec<Range<usize>>,
        blocks: Vec<Mat<f64>>,
        uses: Vec<(usize, Option<Mat3>)>,
        par: Par,
    ) -> Result<Self> {
        assert_eq!(ranges.len(), uses.len(), "one use per range");
        let factors = factorise(blocks, par)?;
        Ok(Self::assembled(ranges, factors, uses))
    }

    fn assembled(
        ranges: Vec<Range<usize>>,
        factors: Vec<LuFactor>,
        uses: Vec<(usize, Option<Mat3>)>,
    ) -> Self {
        let mut members = vec![Vec::new(); factors.len()];
        for (b, &(f, _)) in uses.iter().enumerate() {
            members[f].push(b);
        }
        BlockJacobi {
            ranges,
            factors,
            uses,
            kept: None,
            members,
            permutation: None,
        }
    }

    /// Overlapping blocks of which only the unknowns `kept[k]` (inside range `k`, disjoint,
    /// covering `0..dim`) of block `k`'s solution are kept: the restricted additive Schwarz
    /// preconditioner (Cai & Sarkis 1999), `M^-1 = sum_k R~_k^T A_k^-1 R_k`.
    pub fn restricted_to(mut self, kept: Vec<Range<usize>>) -> Self {
        assert_eq!(kept.len(), self.ranges.len(), "one kept range per block");
        for (k, r) in kept.iter().zip(&self.ranges) {
            assert!(r.start <= k.start && k.end <= r.end, "kept inside its block");
        }
        self.kept = Some(kept);
        self
    }

    /// The same blocks over unknowns reordered by `permutation` (`permutation[k]` is the
    /// original index of the unknown at position `k` of the blocks' ranges).
    pub fn with_permutation(mut self, permutation: Vec<usize>) -> Self {
        self.permutation = Some(permutation);
        self
    }

    /// The diagonal blocks of a dense matrix `a` over the given consecutive ranges, factorised
    /// block by block in parallel.
    pub fn from_dense(a: &Mat<f64>, ranges: &[Range<usize>]) -> Result<Self> {
        let blocks = ranges
            .iter()
            .map(|r| {
                (
                    r.clone(),
                    a.as_ref()
                        .submatrix(r.start, r.start, r.len(), r.len())
                        .to_owned(),
                )
            })
            .collect();
        Self::new(blocks, Par::Seq)
    }

    /// Number of blocks.
    pub fn blocks(&self) -> usize {
        self.ranges.len()
    }

    /// Number of distinct factorisations (fewer than the blocks when blocks are congruent).
    pub fn factorisations(&self) -> usize {
        self.factors.len()
    }

    /// The largest estimated 1-norm condition number of the blocks: a lower bound of the
    /// whole system's (a block's condition cannot exceed the matrix's by much for these
    /// diagonally dominant systems, and over-resolved filaments show in their own block).
    pub fn max_condition_estimate(&self) -> f64 {
        self.factors
            .par_iter()
            .map(|f| f.condition_estimate())
            .reduce(|| 0.0, f64::max)
    }

    /// Bytes held by the factors.
    pub fn bytes(&self) -> usize {
        self.factors.iter().map(|f| 8 * f.dim() * f.dim()).sum()
    }

    /// Overwrites every column of `x` with `M x`, the block diagonal applied through its
    /// factors ([`LuFactor::apply_in_place`]; the blocks must not overlap, nor be permuted).
    /// With `M = diag(A_ii)` this is the self part `D x_0` of the residual `b - A x_0` of a
    /// guess (`coupling::ExactlyPreconditioned`).
    pub fn multiply(&self, x: MatMut<'_, f64>) {
        assert!(
            self.kept.is_none() && self.permutation.is_none(),
            "multiply needs disjoint blocks in the unknowns' order"
        );
        self.each_block(x, LuFactor::apply_in_place);
    }

    /// Solves every block in place.
    fn solve_blocks(&self, x: MatMut<'_, f64>) {
        self.each_block(x, LuFactor::solve_in_place);
    }

    /// `operation` (a solve or a product with a factor) on every block of `x`: per factor, the
    /// parts of all its blocks (rotated by `Q^T`) side by side in one call, rotated back by
    /// `Q`; of overlapping blocks only the kept unknowns are written back.
    fn each_block(&self, mut x: MatMut<'_, f64>, operation: fn(&LuFactor, MatMut<'_, f64>)) {
        let k = x.ncols();
        let solved: Vec<Mat<f64>> = (0..self.factors.len())
            .into_par_iter()
            .map(|f| {
                let members = &self.members[f];
                let n = self.factors[f].dim();
                let mut rhs = Mat::<f64>::zeros(n, k * members.len());
                for (slot, &b) in members.iter().enumerate() {
                    let mut part = rhs.as_mut().subcols_mut(slot * k, k);
                    part.copy_from(x.as_ref().subrows(self.ranges[b].start, n));
                    if let Some(q) = &self.uses[b].1 {
                        rotate_nodes(part, &q.transpose());
                    }
                }
                operation(&self.factors[f], rhs.as_mut());
                for (slot, &b) in members.iter().enumerate() {
                    if let Some(q) = &self.uses[b].1 {
                        rotate_nodes(rhs.as_mut().subcols_mut(slot * k, k), q);
                    }
                }
                rhs
            })
            .collect();
        for (f, members) in self.members.iter().enumerate() {
            for (slot, &b) in members.iter().enumerate() {
                let range = &self.ranges[b];
                let keep = self.kept.as_ref().map_or(range, |kept| &kept[b]);
                x.as_mut()
                    .subrows_mut(keep.start, keep.len())
                    .copy_from(solved[f].as_ref().submatrix(
                        keep.start - range.start,
                        slot * k,
                        keep.len(),
                        k,
                    ));
            }
        }
    }
}

/// LU factors of `blocks`, in order. As many blocks as the threads of `par` or more: one
/// block per task of rayon's pool, each factorised sequentially. Fewer (one self block of two
/// congruent helices): one after the other, each with faer's parallel LU over the threads of
/// `par`, whose factors do not depend on the thread count (test
/// `unit_hydro_kernel::linear::parallel_lu_is_bit_identical_to_sequential`).
fn factorise(blocks: Vec<Mat<f64>>, par: Par) -> Result<Vec<LuFactor>> {
    if blocks.len() < par.degree() {
        blocks
            .into_iter()
            .map(|block| LuFactor::new(block, par))
            .collect()
    } else {
        blocks
            .into_par_iter()
            .map(|block| LuFactor::new(block, Par::Seq))
            .collect()
    }
}

impl Preconditioner for BlockJacobi {
    fn apply_inverse(&self, mut x: MatMut<'_, f64>) {
        match &self.permutation {
            None => self.solve_blocks(x),
            Some(permutation) => {
                let mut permuted = Mat::from_fn(x.nrows(), x.ncols(), |k, j| x[(permutation[k], j)]);
                self.solve_blocks(permuted.as_mut());
                for j in 0..x.ncols() {
                    for (k, &original) in permutation.iter().enumerate() {
                        x[(original, j)] = permuted[(k, j)];
                    }
                }
            }
        }
    }
}
