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
//!
//! When the preconditioner's blocks are the whole self blocks, [`ExactlyPreconditioned`]
//! solves the system as `(I + C D^-1) y = b`, `x = D^-1 y`, with the self blocks moved into
//! their factorisation ([`FilamentBlocks::take_self_blocks`]) and only the coupling `C`
//! applied.

use super::congruence::rotate_nodes;
use super::hmatrix::aca::{self, LowRank};
use super::hmatrix::cluster::Cluster;
use super::hmatrix::entries::RssEntries;
use super::hmatrix::pairs::filament_rows;
use super::hmatrix::ETA;
use super::kernel::batch::Targets;
use super::krylov::{
    gmres, gmres_relative_to, GmresOptions, GmresStats, Identity, LinearOperator, Preconditioner,
};
use super::precondition::BlockJacobi;
use super::rss::{self, assemble_block};
use crate::geometry::Filament;
use crate::{Mat3, Result, Vec3};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::{Mutex, PoisonError};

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

    /// Moves the self blocks out (per filament, `Some` for the class representatives): the
    /// operator then applies the coupling `C = A - diag(A_ii)` between filaments only, for
    /// [`ExactlyPreconditioned`], whose preconditioner factorises the blocks in place.
    pub fn take_self_blocks(&mut self) -> Vec<Option<Mat<f64>>> {
        self.self_blocks.iter_mut().map(Option::take).collect()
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
                // Taken (`take_self_blocks`): no self term. (Other filaments have no outputs.)
                for (_, out) in &mut outputs {
                    out.fill(0.0);
                }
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
        let mut parts = filament_rows(y, &self.ranges);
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

/// The RSS system right-preconditioned by its exact filament blocks, `A D^-1 = I + C D^-1`
/// with `D = diag(A_ii)` (one block per filament, each factorised whole) and `C = A - D` the
/// coupling between filaments: GMRES on `(I + C D^-1) y = b`, then `x = D^-1 y`.
///
/// This is the same operator as `A M^-1` with `M = D` (so the same iterations and the same
/// true residual `|b - A x|`), applied without the self products `A_ii (A_ii^-1 v)`: per
/// iteration one pass over the factors and one over the cross blocks, where `A M^-1` makes a
/// third pass over the self blocks (a quarter to a third of the solve for two helices,
/// docs/benchmarks.md). The self blocks need not be kept beside their factors either: they
/// are factorised in place. The last application's `D^-1 y` is kept, so the solution of a
/// converged solve costs no further pass (GMRES ends on the residual of its solution).
pub struct ExactlyPreconditioned {
    /// `C`: the filament blocks with their self blocks taken.
    coupling: FilamentBlocks,
    /// `D`, factorised.
    blocks: BlockJacobi,
    /// `(y, D^-1 y)` of the last application.
    last: Mutex<Option<(Mat<f64>, Mat<f64>)>>,
}

impl ExactlyPreconditioned {
    /// The operator of `coupling` (whose self blocks were taken) and `blocks`, the
    /// factorisation of exactly those self blocks (one block per filament, in order).
    pub fn new(coupling: FilamentBlocks, blocks: BlockJacobi) -> Self {
        assert!(
            coupling.self_blocks.iter().all(Option::is_none),
            "the self blocks belong to the factorisation"
        );
        assert_eq!(blocks.blocks(), coupling.ranges.len(), "one block per filament");
        ExactlyPreconditioned {
            coupling,
            blocks,
            last: Mutex::new(None),
        }
    }

    /// The factorised blocks `D`.
    pub fn blocks(&self) -> &BlockJacobi {
        &self.blocks
    }

    /// Solves `A x = b` for every column of `b`; `x` holds the initial guesses on entry
    /// (zeros, or the previous time step's solution) and the solutions on return. From zero,
    /// GMRES on `(I + C D^-1) y = b` and `x = D^-1 y`; from a guess `x_0`, the same for the
    /// correction, `(I + C D^-1) z = b - A x_0` and `x = x_0 + D^-1 z`, with the residual
    /// still relative to `|b|` (so a guess that already meets the tolerance is returned as
    /// it is). Zero columns of `b` have the zero solution.
    pub fn solve(
        &self,
        b: MatRef<'_, f64>,
        mut x: MatMut<'_, f64>,
        options: &GmresOptions,
    ) -> Result<GmresStats> {
        let (n, k) = (b.nrows(), b.ncols());
        let guess = x.as_ref().col_iter().any(|c| c.iter().any(|&v| v != 0.0));
        let reference: Vec<f64> = b.col_iter().map(|c| c.norm_l2()).collect();
        let mut correction = Mat::<f64>::zeros(n, k);
        let stats = if guess {
            // b - A x_0 = b - D x_0 - C x_0.
            let mut residual = x.to_owned();
            self.blocks.multiply(residual.as_mut());
            let mut coupled = Mat::<f64>::zeros(n, k);
            self.coupling.apply(x.as_ref(), coupled.as_mut());
            for col in 0..k {
                for row in 0..n {
                    // A zero right-hand side needs no correction: its solution is set to zero below.
                    residual[(row, col)] = if reference[col] == 0.0 {
                        0.0
                    } else {
                        b[(row, col)] - residual[(row, col)] - coupled[(row, col)]
                    };
                }
            }
            gmres_relative_to(
                self,
                &Identity,
                residual.as_ref(),
                correction.as_mut(),
                options,
                Some(&reference),
            )?
        } else {
            gmres(self, &Identity, b, correction.as_mut(), options)?
        };
        self.solution(correction.as_mut());
        for col in 0..k {
            if reference[col] == 0.0 {
                x.as_mut().col_mut(col).fill(0.0);
            } else {
                let mut xc = x.as_mut().col_mut(col);
                xc += correction.col(col);
            }
        }
        Ok(stats)
    }

    /// `D^-1 y` in place: the last application's when `y` was its input.
    fn solution(&self, mut y: MatMut<'_, f64>) {
        let last = self.last.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some((input, solved)) = last.as_ref() {
            if input.as_ref() == y.as_ref() {
                y.copy_from(solved);
                return;
            }
        }
        drop(last);
        self.blocks.apply_inverse(y);
    }
}

impl LinearOperator for ExactlyPreconditioned {
    fn dim(&self) -> usize {
        self.coupling.dim()
    }

    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let mut solved = x.to_owned();
        self.blocks.apply_inverse(solved.as_mut());
        self.coupling.apply(solved.as_ref(), y.as_mut());
        for col in 0..x.ncols() {
            for row in 0..x.nrows() {
                y[(row, col)] += x[(row, col)];
            }
        }
        *self.last.lock().unwrap_or_else(PoisonError::into_inner) = Some((x.to_owned(), solved));
    }
}
