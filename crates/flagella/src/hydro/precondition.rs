//! Block-Jacobi preconditioning of the RSS system: `M = diag(A_11, A_22, ...)`, each block
//! factorised by LU.
//!
//! With one block per filament, `M^-1 A = I + M^-1 C` leaves only the coupling `C` between
//! filaments, which is weak compared with each filament's self-interaction (its log-singular
//! local drag), so GMRES converges in a few iterations whatever the discretisation. For
//! filaments too long to factorise whole, the blocks are consecutive stretches of nodes
//! (clusters) instead. The blocks are solved in parallel, each sequentially, so the result
//! does not depend on the thread count.

use super::krylov::Preconditioner;
use super::linear::LuFactor;
use crate::Result;
use faer::{Mat, MatMut, Par};
use rayon::prelude::*;
use std::ops::Range;

/// `M^-1` for a block-diagonal `M` whose blocks cover consecutive ranges of unknowns.
#[derive(Debug, Clone)]
pub struct BlockJacobi {
    /// Unknowns of each block, consecutive and covering `0..dim`.
    ranges: Vec<Range<usize>>,
    /// The factorised blocks.
    factors: Vec<LuFactor>,
    /// The unknowns' order: `permutation[k]` is the unknown at position `k` of the blocks'
    /// order (`None`: the identity).
    permutation: Option<Vec<usize>>,
}

impl BlockJacobi {
    /// Factorises `blocks` (one square matrix per consecutive range of unknowns, in order), in
    /// parallel.
    pub fn new(blocks: Vec<(Range<usize>, Mat<f64>)>) -> Result<Self> {
        let factored: Vec<Result<(Range<usize>, LuFactor)>> = blocks
            .into_par_iter()
            .map(|(range, block)| Ok((range, LuFactor::new(block, Par::Seq)?)))
            .collect();
        let mut ranges = Vec::with_capacity(factored.len());
        let mut factors = Vec::with_capacity(factored.len());
        for item in factored {
            let (range, factor) = item?;
            ranges.push(range);
            factors.push(factor);
        }
        Ok(BlockJacobi {
            ranges,
            factors,
            permutation: None,
        })
    }

    /// The same blocks over unknowns reordered by `permutation` (`permutation[k]` is the
    /// original index of the unknown at position `k` of the blocks' ranges).
    pub fn with_permutation(mut self, permutation: Vec<usize>) -> Self {
        self.permutation = Some(permutation);
        self
    }

    /// The diagonal blocks of a dense matrix `a` over the given consecutive ranges.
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
        Self::new(blocks)
    }

    /// Number of blocks.
    pub fn blocks(&self) -> usize {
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
        self.ranges.iter().map(|r| 8 * r.len() * r.len()).sum()
    }

    fn solve_blocks(&self, mut x: MatMut<'_, f64>) {
        let mut parts = Vec::with_capacity(self.ranges.len());
        let mut rest = x.as_mut();
        let mut taken = 0;
        for (range, factor) in self.ranges.iter().zip(&self.factors) {
            let (part, remaining) = rest.split_at_row_mut(range.end - taken);
            let (_, part) = part.split_at_row_mut(range.start - taken);
            parts.push((part, factor));
            taken = range.end;
            rest = remaining;
        }
        parts
            .into_par_iter()
            .for_each(|(part, factor)| factor.solve_in_place(part));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverts_a_block_diagonal_matrix_exactly_in_any_order() {
        let n = 9;
        let ranges = [0..4, 4..5, 5..9];
        let block_of = |i: usize| ranges.iter().position(|r| r.contains(&i)).unwrap();
        let a = Mat::from_fn(n, n, |i, j| {
            if block_of(i) != block_of(j) {
                0.0
            } else if i == j {
                3.0 + i as f64
            } else {
                1.0 / (1.0 + i as f64 + 2.0 * j as f64)
            }
        });
        let x = Mat::from_fn(n, 2, |i, j| (i as f64 + 0.5 * j as f64).sin());
        let ax = &a * &x;
        let mut y = ax.clone();
        BlockJacobi::from_dense(&a, &ranges)
            .unwrap()
            .apply_inverse(y.as_mut());
        assert!((&y - &x).norm_max() < 1e-14);
        // The same operator on reversed unknowns.
        let reversed: Vec<usize> = (0..n).rev().collect();
        let b = Mat::from_fn(n, n, |i, j| a[(reversed[i], reversed[j])]);
        let mut y = ax.clone();
        BlockJacobi::from_dense(&b, &ranges)
            .unwrap()
            .with_permutation(reversed)
            .apply_inverse(y.as_mut());
        assert!((&y - &x).norm_max() < 1e-14);
    }
}
