//! The RSS matrix of several filaments held by filament blocks, for the iterative solver.
//!
//! `A = [A_ij]`, `A_ij` the velocities at the nodes of filament `i` due to the forces at
//! the nodes of filament `j`. The self blocks `A_ii` are assembled once per class of
//! congruent filaments (`congruence`: `A_jj = Q_blk A_ii Q_blk^T`) and applied to all the
//! members of a class in one product. A cross block `A_ij` between well-separated
//! filaments (their bounding boxes admissible as in `hmatrix`,
//! `max(diam_i, diam_j) <= ETA dist(i, j)`) is smooth, hence numerically of low rank: it is
//! compressed by adaptive cross approximation (`hmatrix::aca`) to the relative `tolerance`,
//! from a few of its rows and columns, which skips most of its assembly and makes its
//! product cheap. The other cross blocks, and those that do not compress, are assembled
//! dense: between nearby filaments the rank is high and ACA's row-by-row evaluation costs
//! more than the batched dense assembly (measured on two helices 0.1 of their length apart,
//! docs/benchmarks.md). Products run filament by filament in parallel, each
//! sequentially in a fixed order, so the result does not depend on the thread count.

use super::congruence::rotate_nodes;
use super::hmatrix::aca::{self, LowRank};
use super::hmatrix::cluster::Cluster;
use super::hmatrix::entries::RssEntries;
use super::hmatrix::ETA;
use super::kernel::batch::Targets;
use super::krylov::LinearOperator;
use super::rss::{self, assemble_block};
use crate::geometry::Filament;
use crate::{Mat3, Vec3};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::ops::Range;

/// A cross block, dense or compressed.
#[derive(Debug, Clone)]
enum CrossBlock {
    Dense(Mat<f64>),
    LowRank(LowRank),
}

/// The RSS matrix by filament blocks (see the module documentation).
#[derive(Debug, Clone)]
pub struct FilamentBlocks {
    /// Unknowns of each filament.
    ranges: Vec<Range<usize>>,
    /// Each filament's class representative and rotation from it.
    classes: Vec<(usize, Option<Mat3>)>,
    /// The self block of each class representative (`None` for the other filaments).
    self_blocks: Vec<Option<Mat<f64>>>,
    /// Row filament `i`'s cross blocks `(j, A_ij)`, `j` increasing.
    cross: Vec<Vec<(usize, CrossBlock)>>,
    /// Per class representative: its members, in order.
    members: Vec<Vec<usize>>,
    /// Per class representative: reusable buffers of the rotated inputs and the products of
    /// its members (side by side), so that an apply allocates nothing once their shape is set.
    scratch: Vec<Scratch>,
}

/// The buffers of one class's self products (a fresh, empty one when cloned).
#[derive(Debug)]
struct Scratch(std::sync::Mutex<(Mat<f64>, Mat<f64>)>);

impl Default for Scratch {
    fn default() -> Self {
        Scratch(std::sync::Mutex::new((Mat::zeros(0, 0), Mat::zeros(0, 0))))
    }
}

impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch::default()
    }
}

/// The bounding box of a filament's nodes as a cluster (for the box distance).
fn bounding_box(f: &Filament) -> Cluster {
    let first = f.nodes.first().copied().unwrap_or_else(Vec3::zeros);
    let (lower, upper) = f
        .nodes
        .iter()
        .fold((first, first), |(lo, hi), x| (lo.inf(x), hi.sup(x)));
    Cluster {
        range: 0..f.node_count(),
        lower,
        upper,
        children: None,
    }
}

impl FilamentBlocks {
    /// Assembles the blocks of `filaments` (regularizations `epsilon`; `classes` from
    /// `congruence::classes`), the cross blocks of well-separated filaments compressed to the
    /// relative `tolerance`, in parallel.
    pub fn new(
        filaments: &[Filament],
        epsilon: &[Vec<f64>],
        classes: Vec<(usize, Option<Mat3>)>,
        tolerance: f64,
    ) -> Self {
        let offsets = rss::node_offsets(filaments);
        let ranges = (0..filaments.len())
            .map(|i| 3 * offsets[i]..3 * offsets[i + 1])
            .collect();
        let entries = RssEntries::new(filaments, epsilon);
        let boxes: Vec<Cluster> = filaments.iter().map(bounding_box).collect();
        let self_blocks = (0..filaments.len())
            .into_par_iter()
            .map(|i| {
                (classes[i].0 == i).then(|| assemble_block(&filaments[i].nodes, &filaments[i], &epsilon[i]))
            })
            .collect();
        let pairs: Vec<(usize, usize)> = (0..filaments.len())
            .flat_map(|i| (0..filaments.len()).filter(move |&j| j != i).map(move |j| (i, j)))
            .collect();
        let blocks: Vec<CrossBlock> = pairs
            .par_iter()
            .map(|&(i, j)| {
                let diameter = boxes[i].diameter().max(boxes[j].diameter());
                let separated = diameter <= ETA * boxes[i].distance(&boxes[j]);
                let compressed = separated
                    .then(|| compress(&entries, &offsets, filaments, i, j, tolerance))
                    .flatten();
                compressed.map_or_else(
                    || CrossBlock::Dense(assemble_block(&filaments[i].nodes, &filaments[j], &epsilon[j])),
                    CrossBlock::LowRank,
                )
            })
            .collect();
        let mut cross: Vec<Vec<(usize, CrossBlock)>> = vec![Vec::new(); filaments.len()];
        for (&(i, j), block) in pairs.iter().zip(blocks) {
            cross[i].push((j, block));
        }
        let members = (0..filaments.len())
            .map(|r| (0..filaments.len()).filter(|&i| classes[i].0 == r).collect())
            .collect();
        FilamentBlocks {
            ranges,
            classes,
            self_blocks,
            cross,
            members,
            scratch: vec![Scratch::default(); filaments.len()],
        }
    }

    /// The self block of a class representative `i` (`None` for the other filaments).
    pub fn self_block(&self, i: usize) -> Option<&Mat<f64>> {
        self.self_blocks[i].as_ref()
    }

    /// Cross blocks stored compressed, and all cross blocks.
    pub fn compressed_cross_blocks(&self) -> (usize, usize) {
        let all = self.cross.iter().flatten();
        let low = all
            .clone()
            .filter(|(_, b)| matches!(b, CrossBlock::LowRank(_)))
            .count();
        (low, all.count())
    }

    /// `A_ii x_i` for every filament into its rows `parts[i]` of the result, the members of
    /// a class in one product with its representative's block (`Q_blk A Q_blk^T x`).
    fn self_products(&self, x: MatRef<'_, f64>, parts: &mut [MatMut<'_, f64>]) {
        let k = x.ncols();
        let mut by_class: Vec<Vec<(usize, &mut MatMut<'_, f64>)>> =
            (0..self.ranges.len()).map(|_| Vec::new()).collect();
        for (i, part) in parts.iter_mut().enumerate() {
            by_class[self.classes[i].0].push((i, part));
        }
        by_class.into_par_iter().enumerate().for_each(|(r, mut outputs)| {
            let Some(block) = self.self_blocks[r].as_ref() else {
                return;
            };
            let n = block.nrows();
            let width = k * self.members[r].len();
            let mut guard = self.scratch[r].0.lock().unwrap_or_else(|e| e.into_inner());
            let (rotated, product) = &mut *guard;
            if rotated.shape() != (n, width) {
                *rotated = Mat::zeros(n, width);
                *product = Mat::zeros(n, width);
            }
            for (slot, &i) in self.members[r].iter().enumerate() {
                let mut part = rotated.as_mut().subcols_mut(slot * k, k);
                part.copy_from(x.subrows(self.ranges[i].start, n));
                if let Some(q) = &self.classes[i].1 {
                    rotate_nodes(part, &q.transpose());
                }
            }
            matmul(
                product.as_mut(),
                Accum::Replace,
                block.as_ref(),
                rotated.as_ref(),
                1.0,
                Par::Seq,
            );
            for (slot, (i, out)) in outputs.iter_mut().enumerate() {
                let mut own = product.as_mut().subcols_mut(slot * k, k);
                if let Some(q) = &self.classes[*i].1 {
                    rotate_nodes(own.as_mut(), q);
                }
                out.copy_from(own.as_ref());
            }
        });
    }
}

/// The cross block `A_ij` by adaptive cross approximation, or `None` when it does not
/// compress below its dense size.
fn compress(
    entries: &RssEntries<'_>,
    offsets: &[usize],
    filaments: &[Filament],
    i: usize,
    j: usize,
    tolerance: f64,
) -> Option<LowRank> {
    let targets = Targets::new(&filaments[i].nodes);
    let cols = offsets[j]..offsets[j + 1];
    let (m, n) = (3 * filaments[i].node_count(), 3 * cols.len());
    let column_nodes: Vec<usize> = cols.clone().collect();
    let segments = entries.segment_set(&column_nodes);
    let column_of = |g: usize| cols.contains(&g).then(|| g - cols.start);
    let mut node_rows = |local: usize| {
        let mut out = Mat::<f64>::zeros(3, n);
        entries.node_rows(&filaments[i].nodes[local], &segments, &column_of, out.as_mut());
        out
    };
    let mut node_columns = |local: usize| {
        let mut out = Mat::<f64>::zeros(m, 3);
        entries.node_columns(&targets, cols.start + local, out.as_mut());
        out
    };
    let max_rank = (m * n) / (m + n);
    aca::aca(m, n, &mut node_rows, &mut node_columns, tolerance, max_rank).map(|l| l.recompressed(tolerance))
}

impl LinearOperator for FilamentBlocks {
    fn dim(&self) -> usize {
        self.ranges.last().map_or(0, |r| r.end)
    }

    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        let mut parts: Vec<MatMut<'_, f64>> = Vec::with_capacity(self.ranges.len());
        let mut rest = y;
        for range in &self.ranges {
            let (part, remaining) = rest.split_at_row_mut(range.len());
            parts.push(part);
            rest = remaining;
        }
        self.self_products(x, &mut parts);
        parts.into_par_iter().enumerate().for_each(|(i, mut part)| {
            for (j, block) in &self.cross[i] {
                let xj = x.subrows(self.ranges[*j].start, self.ranges[*j].len());
                match block {
                    CrossBlock::Dense(d) => matmul(part.as_mut(), Accum::Add, d.as_ref(), xj, 1.0, Par::Seq),
                    CrossBlock::LowRank(l) => {
                        let mut t = Mat::<f64>::zeros(l.rank(), xj.ncols());
                        matmul(t.as_mut(), Accum::Replace, l.v.transpose(), xj, 1.0, Par::Seq);
                        matmul(part.as_mut(), Accum::Add, l.u.as_ref(), t.as_ref(), 1.0, Par::Seq);
                    }
                }
            }
        });
    }
}
