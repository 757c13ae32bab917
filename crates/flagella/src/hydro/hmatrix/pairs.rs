//! The RSS matrix by filament pairs, each pair block a hierarchical matrix, congruent pairs
//! sharing one.
//!
//! `A = [A_ij]`, `A_ij` the velocities at the nodes of filament `i` due to the forces at the
//! nodes of filament `j`. When one rigid motion `x -> Q x + t` moves filaments `i` and `j`
//! onto `i'` and `j'`, node by node, the regularized Stokeslet's invariance under
//! translation and covariance under rotation, `S(Q r) = Q S(r) Q^T`, give
//! `A_i'j' = Q_blk A_ij Q_blk^T` with `Q_blk = I (x) Q` (`congruence::pair_classes`). Robots
//! and bundles are built from identical flagella: `N` copies side by side make `N^2` pair
//! blocks but only as many distinct blocks as relative positions (20 helices on a 4 x 5 grid:
//! 400 blocks, 63 distinct). Each distinct block is compressed once, as a rectangular
//! hierarchical matrix over the two filaments' own cluster trees ([`HMatrixPlan::between`]),
//! and a product applies it to the inputs of all the pairs of its class side by side: one
//! pass over its entries for all of them, a matrix product instead of many matrix-vector
//! ones.
//!
//! A product is deterministic on any number of threads: each class's product is computed on
//! its own, then each filament's rows sum their pairs' contributions in the order of `j`.

use super::cluster::PAIR_LEAF_NODES;
use super::{HMatrix, HMatrixPlan, HMatrixStats};
use crate::geometry::Filament;
use crate::hydro::congruence::{rotate_nodes, PairClasses};
use crate::hydro::hmatrix::entries::RssEntries;
use crate::hydro::krylov::LinearOperator;
use crate::hydro::rss::node_offsets;
use crate::{Mat3, Result};
use faer::{Mat, MatMut, MatRef};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::{Mutex, PoisonError};

/// One class of congruent pairs: its block and the pairs it serves.
#[derive(Debug)]
struct PairClass {
    /// `A_i0j0` of the representative pair.
    block: HMatrix,
    /// The pairs `(i, j)` of the class with the rotation from the representative, in order.
    members: Vec<(usize, usize, Option<Mat3>)>,
    /// Reusable buffers of the rotated inputs and the products of the members, side by side.
    scratch: Mutex<(Mat<f64>, Mat<f64>)>,
}

/// The RSS matrix by congruent filament pairs (see the module documentation).
#[derive(Debug)]
pub struct PairHMatrix {
    /// Unknowns of each filament.
    ranges: Vec<Range<usize>>,
    classes: Vec<PairClass>,
    /// Per row filament `i`: `(class, slot)` of its pairs `(i, j)`, `j` increasing.
    row_terms: Vec<Vec<(usize, usize)>>,
    stats: HMatrixStats,
}

/// The partitions of the representative pairs' blocks, before any entry is computed, so
/// that their memory can be checked first.
pub fn plans(filaments: &[Filament], pairs: &PairClasses) -> Vec<HMatrixPlan> {
    let offsets = node_offsets(filaments);
    let nodes: Vec<_> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
    pairs
        .representatives
        .par_iter()
        .map(|&(i, j)| {
            let (rows, cols) = (offsets[i]..offsets[i + 1], offsets[j]..offsets[j + 1]);
            HMatrixPlan::between(&nodes, rows, cols, PAIR_LEAF_NODES)
        })
        .collect()
}

impl PairHMatrix {
    /// Computes the blocks of `plans` (from [`plans`] for the same `pairs`) for `filaments`
    /// (regularizations `epsilon`), compressed to the relative `tolerance`, in parallel.
    pub fn new(
        filaments: &[Filament],
        epsilon: &[Vec<f64>],
        pairs: &PairClasses,
        plans: Vec<HMatrixPlan>,
        tolerance: f64,
    ) -> Result<Self> {
        let n = filaments.len();
        assert_eq!(pairs.of_pair.len(), n * n, "one class per ordered pair");
        assert_eq!(plans.len(), pairs.representatives.len(), "one plan per class");
        let offsets = node_offsets(filaments);
        let ranges: Vec<Range<usize>> = (0..n).map(|i| 3 * offsets[i]..3 * offsets[i + 1]).collect();
        let entries = RssEntries::new(filaments, epsilon);
        let blocks: Vec<HMatrix> = plans
            .into_par_iter()
            .map(|plan| HMatrix::from_entries(plan, &entries, tolerance))
            .collect::<Result<_>>()?;
        let mut members: Vec<Vec<(usize, usize, Option<Mat3>)>> = vec![Vec::new(); blocks.len()];
        let mut row_terms = vec![Vec::with_capacity(n); n];
        for i in 0..n {
            for j in 0..n {
                let (class, rotation) = pairs.of_pair[i * n + j];
                row_terms[i].push((class, members[class].len()));
                members[class].push((i, j, rotation));
            }
        }
        let stats = total_stats(&blocks, offsets[n]);
        let classes = blocks
            .into_iter()
            .zip(members)
            .map(|(block, members)| PairClass {
                block,
                members,
                scratch: Mutex::new((Mat::zeros(0, 0), Mat::zeros(0, 0))),
            })
            .collect();
        Ok(PairHMatrix {
            ranges,
            classes,
            row_terms,
            stats,
        })
    }

    /// What the distinct blocks hold together; the compression is relative to the dense
    /// matrix of all the nodes.
    pub fn stats(&self) -> HMatrixStats {
        self.stats
    }

    /// Distinct blocks stored, and pair blocks served.
    pub fn distinct_blocks(&self) -> (usize, usize) {
        (self.classes.len(), self.ranges.len() * self.ranges.len())
    }
}

/// `y` split into the rows of each filament (`ranges`: consecutive, from the first row).
pub fn filament_rows<'a>(y: MatMut<'a, f64>, ranges: &[Range<usize>]) -> Vec<MatMut<'a, f64>> {
    let mut parts = Vec::with_capacity(ranges.len());
    let mut rest = y;
    for range in ranges {
        let (part, remaining) = rest.split_at_row_mut(range.len());
        parts.push(part);
        rest = remaining;
    }
    parts
}

/// The statistics of `blocks` together, over the dense matrix of `nodes` nodes.
fn total_stats(blocks: &[HMatrix], nodes: usize) -> HMatrixStats {
    let mut total = HMatrixStats::default();
    for block in blocks {
        let s = block.stats();
        total.dense_blocks += s.dense_blocks;
        total.low_rank_blocks += s.low_rank_blocks;
        total.max_rank = total.max_rank.max(s.max_rank);
        total.bytes += s.bytes;
        total.dense_bytes += s.dense_bytes;
    }
    total.compression = total.bytes / 8.0 / (9.0 * (nodes * nodes) as f64).max(1.0);
    total.pair_blocks = blocks.len();
    total
}

impl LinearOperator for PairHMatrix {
    fn dim(&self) -> usize {
        self.ranges.last().map_or(0, |r| r.end)
    }

    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        let k = x.ncols();
        self.classes.par_iter().for_each(|class| {
            let (rows, cols) = class.block.shape();
            let width = k * class.members.len();
            let mut guard = class.scratch.lock().unwrap_or_else(PoisonError::into_inner);
            let (input, product) = &mut *guard;
            if input.shape() != (cols, width) {
                *input = Mat::zeros(cols, width);
                *product = Mat::zeros(rows, width);
            }
            for (slot, &(_, j, rotation)) in class.members.iter().enumerate() {
                let mut part = input.as_mut().subcols_mut(slot * k, k);
                part.copy_from(x.subrows(self.ranges[j].start, cols));
                if let Some(q) = &rotation {
                    rotate_nodes(part, &q.transpose());
                }
            }
            class.block.product(input.as_ref(), product.as_mut());
            for (slot, &(_, _, rotation)) in class.members.iter().enumerate() {
                if let Some(q) = &rotation {
                    rotate_nodes(product.as_mut().subcols_mut(slot * k, k), q);
                }
            }
        });
        let products: Vec<_> = self
            .classes
            .iter()
            .map(|c| c.scratch.lock().unwrap_or_else(PoisonError::into_inner))
            .collect();
        let parts = filament_rows(y, &self.ranges);
        let products = &products;
        parts.into_par_iter().enumerate().for_each(|(i, mut part)| {
            part.fill(0.0);
            for &(class, slot) in &self.row_terms[i] {
                let term = products[class].1.as_ref().subcols(slot * k, k);
                part += term;
            }
        });
    }
}
