//! Assembly of the Regularized Stokeslet Segments system (docs/model.md section 2).
//!
//! Over the nodes of all filaments (filament-major, three components per node) the
//! velocities and force densities satisfy `8 pi mu U = A F` with
//! `8 pi mu u(x_m) = sum_k (A1^k(x_m) f_k + A2^k(x_m) f_{k+1})`, the sum running over every
//! segment of every filament: the interaction between filaments is exact, not approximated.
//! `A` is dense and not symmetric.

use super::kernel::batch::{self, BlockEntries, Targets};
use crate::geometry::Filament;
use crate::Vec3;
use faer::{Mat, MatMut};
use rayon::prelude::*;
use std::ops::Range;

/// Global index of the first node of each filament, plus the total node count at the end.
pub fn node_offsets(filaments: &[Filament]) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(filaments.len() + 1);
    let mut total = 0;
    for f in filaments {
        offsets.push(total);
        total += f.node_count();
    }
    offsets.push(total);
    offsets
}

/// Assembles the block of `A` mapping the nodal force densities of `source` to the
/// velocities at `targets` (`3 targets x 3 source nodes`), `epsilon[k]` the regularization
/// of segment `k` of `source`.
pub fn assemble_block(targets: &[Vec3], source: &Filament, epsilon: &[f64]) -> Mat<f64> {
    let mut data = Vec::new();
    let (rows, cols) = assemble_block_into(&mut data, targets, source, epsilon);
    Mat::from_fn(rows, cols, |i, j| data[j * rows + i])
}

/// [`assemble_block`] into a reusable column-major buffer (resized and zeroed). Returns
/// `(rows, cols)`; view the result with `faer::MatRef::from_column_major_slice(data, rows,
/// cols)`. The segment blocks come from the batched SIMD kernel ([`batch::segment_blocks`]).
pub fn assemble_block_into(
    data: &mut Vec<f64>,
    targets: &[Vec3],
    source: &Filament,
    epsilon: &[f64],
) -> (usize, usize) {
    let rows = 3 * targets.len();
    let cols = 3 * source.node_count();
    data.clear();
    data.resize(rows * cols, 0.0);
    let batch = Targets::new(targets);
    let mut entries = BlockEntries::default();
    for k in 0..source.segment_count() {
        batch::segment_blocks(
            &batch,
            &source.nodes[k],
            &source.nodes[k + 1],
            epsilon[k],
            &mut entries,
        );
        for j in 0..3 {
            add_block_column(&mut data[(3 * k + j) * rows..][..rows], j, &entries.a1);
            add_block_column(&mut data[(3 * k + 3 + j) * rows..][..rows], j, &entries.a2);
        }
    }
    (rows, cols)
}

/// Adds column `j` of the symmetric 3x3 blocks `entries` (one block per target, entries by
/// [`batch::entry`]) into `column` (three rows per target).
#[inline]
pub(crate) fn add_block_column(column: &mut [f64], j: usize, entries: &[Vec<f64>; 6]) {
    let [e0, e1, e2] = [batch::entry(0, j), batch::entry(1, j), batch::entry(2, j)];
    for (m, node_rows) in column.chunks_exact_mut(3).enumerate() {
        node_rows[0] += entries[e0][m];
        node_rows[1] += entries[e1][m];
        node_rows[2] += entries[e2][m];
    }
}

/// Nodes per column block of the parallel assembly: enough blocks to balance the threads,
/// few enough that the segments shared by neighbouring blocks (computed by both) cost little.
fn column_block_nodes(nodes: usize) -> usize {
    let blocks = 8 * rayon::current_num_threads();
    nodes.div_ceil(blocks).max(16)
}

/// Assembles `A` (without the factor `8 pi mu`) for all `filaments`, where
/// `epsilon[i][k]` is the regularization of segment `k` of filament `i`.
///
/// The columns are split into blocks of consecutive nodes assembled in parallel (rayon's
/// current pool). Column `k` of a filament receives `A1` of segment `k` and `A2` of segment
/// `k - 1`; each block evaluates every segment touching its nodes, so a segment on a block
/// boundary is evaluated by both blocks, with identical results. Every entry is the same
/// sum of the same two terms however the columns are split: the matrix is bit-identical on
/// any number of threads.
pub fn assemble(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Mat<f64> {
    let offsets = node_offsets(filaments);
    let n = *offsets.last().unwrap_or(&0);
    let nodes: Vec<Vec3> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
    let targets = Targets::new(&nodes);
    let mut a = Mat::<f64>::zeros(3 * n, 3 * n);
    let block_nodes = column_block_nodes(n);
    let mut blocks = Vec::with_capacity(n.div_ceil(block_nodes.max(1)));
    let mut rest = a.as_mut();
    let mut first = 0;
    while first < n {
        let last = (first + block_nodes).min(n);
        let (block, remaining) = rest.split_at_col_mut(3 * (last - first));
        blocks.push((first..last, block));
        rest = remaining;
        first = last;
    }
    blocks.into_par_iter().for_each(|(range, block)| {
        assemble_columns(block, range, filaments, &offsets, epsilon, &targets);
    });
    a
}

/// The columns of the nodes `range` (global node indices) of `A` into `block`.
fn assemble_columns(
    block: MatMut<'_, f64>,
    range: Range<usize>,
    filaments: &[Filament],
    offsets: &[usize],
    epsilon: &[Vec<f64>],
    targets: &Targets,
) {
    let Some(mut block) = block.try_as_col_major_mut() else {
        unreachable!("a column block of an owned matrix is contiguous in its columns");
    };
    let mut entries = BlockEntries::default();
    for (fi, filament) in filaments.iter().enumerate() {
        let offset = offsets[fi];
        // Segments `k` whose first node `offset + k` or second node lies in the range.
        let first = range.start.saturating_sub(1).max(offset) - offset;
        let last = range
            .end
            .min(offset + filament.segment_count())
            .saturating_sub(offset);
        for k in first..last {
            let (start, end) = (&filament.nodes[k], &filament.nodes[k + 1]);
            batch::segment_blocks(targets, start, end, epsilon[fi][k], &mut entries);
            for (node, blocks) in [(offset + k, &entries.a1), (offset + k + 1, &entries.a2)] {
                if range.contains(&node) {
                    for j in 0..3 {
                        let column = block.as_mut().col_mut(3 * (node - range.start) + j);
                        add_block_column(column.as_slice_mut(), j, blocks);
                    }
                }
            }
        }
    }
}
