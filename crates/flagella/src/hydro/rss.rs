//! Assembly of the Regularized Stokeslet Segments system (docs/model.md section 2).
//!
//! Over the nodes of all filaments (filament-major, three components per node) the
//! velocities and force densities satisfy `8 pi mu U = A F` with
//! `8 pi mu u(x_m) = sum_k (A1^k(x_m) f_k + A2^k(x_m) f_{k+1})`, the sum running over every
//! segment of every filament: the interaction between filaments is exact, not approximated.
//! `A` is dense and not symmetric.

use super::columns::{self, ColumnStores, Stores};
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
/// of segment `k` of `source`. The columns are assembled by blocks of nodes in parallel
/// (rayon's current pool), bit-identical on any number of threads as in [`assemble_into`].
pub fn assemble_block(targets: &[Vec3], source: &Filament, epsilon: &[f64]) -> Mat<f64> {
    let n = source.node_count();
    let mut block = super::dense::zeroed_matrix(3 * targets.len(), 3 * n);
    let targets = Targets::new(targets);
    let stores = Stores::for_matrix_bytes(matrix_bytes(block.as_ref()));
    node_column_blocks(block.as_mut(), n)
        .into_par_iter()
        .for_each(|(nodes, piece)| {
            write_node_columns(piece, nodes, source, epsilon, &targets, stores);
        });
    block
}

/// [`assemble_block`] into a reusable column-major buffer (resized, its memory kept when it is
/// large enough; every entry is overwritten). Returns `(rows, cols)`; view the result with
/// `faer::MatRef::from_column_major_slice(data, rows, cols)`. The segment blocks come from the
/// batched SIMD kernel ([`batch::segment_blocks`]).
pub fn assemble_block_into(
    data: &mut Vec<f64>,
    targets: &[Vec3],
    source: &Filament,
    epsilon: &[f64],
) -> (usize, usize) {
    let rows = 3 * targets.len();
    let cols = 3 * source.node_count();
    let len = rows * cols;
    if data.capacity() >= len {
        // Within the buffer's memory: truncated, or grown by zeroed entries.
        data.resize(len, 0.0);
    } else {
        // A fresh allocation comes zeroed from the allocator (no pass over the memory).
        *data = vec![0.0; len];
    }
    // The columns below overwrite every entry either way.
    let block = MatMut::from_column_major_slice_mut(data.as_mut_slice(), rows, cols);
    write_node_columns(
        block,
        0..source.node_count(),
        source,
        epsilon,
        &Targets::new(targets),
        Stores::Cached,
    );
    (rows, cols)
}

/// Writes the columns of the nodes `nodes` of `source` (local node indices; `block` holds
/// their `3 |nodes|` columns, one column-major slice each) for the velocities at `targets`:
/// node `k`'s columns are `A1` of segment `k` plus `A2` of segment `k - 1` (the ends have
/// one of the two). Each column is written once, from the kernel's buffers, with no pass to
/// zero or accumulate into the matrix; a segment whose two nodes lie in different calls is
/// evaluated by both, with identical results. `stores` says how the columns are written
/// ([`columns`]); the values are the same either way.
fn write_node_columns(
    block: MatMut<'_, f64>,
    nodes: Range<usize>,
    source: &Filament,
    epsilon: &[f64],
    targets: &Targets,
    stores: Stores,
) {
    #[cfg(target_arch = "x86_64")]
    if stores == Stores::Streaming {
        if let Some(v4) = pulp::x86::V4::try_new() {
            let columns = NodeColumns {
                stores: columns::StreamingStores(v4),
                block,
                nodes,
                source,
                epsilon,
                targets,
            };
            return pulp::Simd::vectorize(v4, columns);
        }
    }
    // Elsewhere (or without AVX-512) every matrix gets plain stores.
    #[cfg(not(target_arch = "x86_64"))]
    let _ = stores;
    pulp::Arch::new().dispatch(NodeColumns {
        stores: columns::CachedStores,
        block,
        nodes,
        source,
        epsilon,
        targets,
    });
}

/// [`write_node_columns`] as one SIMD dispatch: the kernel and the column writes are compiled
/// for this processor's instruction set together, so the stride-3 column writes are
/// vectorised too.
struct NodeColumns<'a, W> {
    stores: W,
    block: MatMut<'a, f64>,
    nodes: Range<usize>,
    source: &'a Filament,
    epsilon: &'a [f64],
    targets: &'a Targets,
}

impl<W: ColumnStores> pulp::WithSimd for NodeColumns<'_, W> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let NodeColumns {
            stores,
            mut block,
            nodes,
            source,
            epsilon,
            targets,
        } = self;
        let segments = source.segment_count();
        // `previous` holds segment `k - 1` when node `k` is written, `current` segment `k`.
        let mut previous = BlockEntries::default();
        let mut current = BlockEntries::default();
        if nodes.start > 0 {
            segment_blocks(simd, source, epsilon, targets, nodes.start - 1, &mut previous);
        }
        for k in nodes.clone() {
            let after = k < segments;
            if after {
                segment_blocks(simd, source, epsilon, targets, k, &mut current);
            }
            for j in 0..3 {
                let column = block.as_mut().col_mut(3 * (k - nodes.start) + j);
                let Some(column) = column.try_as_col_major_mut() else {
                    unreachable!("a column of a column-major block is contiguous");
                };
                let column = column.as_slice_mut();
                match (k > 0, after) {
                    (true, true) => stores.write(column, j, &current.a1, Some(&previous.a2)),
                    (false, true) => stores.write(column, j, &current.a1, None),
                    (true, false) => stores.write(column, j, &previous.a2, None),
                    (false, false) => column.fill(0.0),
                }
            }
            std::mem::swap(&mut previous, &mut current);
        }
        stores.finish();
    }
}

/// The kernel's blocks of segment `k` of `source` for every target (a function inlined into
/// the SIMD dispatch: a closure would be compiled without its instruction set).
#[inline(always)]
fn segment_blocks<S: pulp::Simd>(
    simd: S,
    source: &Filament,
    epsilon: &[f64],
    targets: &Targets,
    k: usize,
    out: &mut BlockEntries,
) {
    let (start, end) = (&source.nodes[k], &source.nodes[k + 1]);
    batch::segment_blocks_with(simd, targets, start, end, epsilon[k], out);
}

/// Nodes per column block of the parallel assembly: enough blocks to balance the threads,
/// few enough that the segments shared by neighbouring blocks (computed by both) cost little.
fn column_block_nodes(nodes: usize) -> usize {
    let blocks = 8 * rayon::current_num_threads();
    nodes.div_ceil(blocks).max(16)
}

/// Assembles `A` (without the factor `8 pi mu`) for all `filaments`, where
/// `epsilon[i][k]` is the regularization of segment `k` of filament `i`: a fresh matrix
/// filled by [`assemble_into`].
pub fn assemble(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Mat<f64> {
    let mut a = Mat::new();
    assemble_into(&mut a, filaments, epsilon);
    a
}

/// [`assemble`] into `a`, reusing its memory when it already has the shape `3N x 3N`
/// (every entry is overwritten; a matrix of another shape is replaced by a fresh one).
/// Repeated assemblies of the same size (time stepping, sweeps) then touch no new memory.
///
/// The columns are split into blocks of consecutive nodes assembled in parallel (rayon's
/// current pool). Column `k` of a filament receives `A1` of segment `k` and `A2` of segment
/// `k - 1`; each block evaluates every segment touching its nodes, so a segment on a block
/// boundary is evaluated by both blocks, with identical results. Every entry is the same
/// sum of the same two terms however the columns are split: the matrix is bit-identical on
/// any number of threads. Matrices of [`columns::STREAMING_MIN_BYTES`] or more are written
/// with non-temporal stores where the processor has them ([`Stores::Streaming`]).
pub fn assemble_into(a: &mut Mat<f64>, filaments: &[Filament], epsilon: &[Vec<f64>]) {
    let nodes: usize = filaments.iter().map(Filament::node_count).sum();
    let bytes = (3 * nodes).pow(2) * std::mem::size_of::<f64>();
    assemble_into_with(a, filaments, epsilon, Stores::for_matrix_bytes(bytes));
}

/// [`assemble_into`] with the given [`Stores`] (the same matrix, bit for bit, either way;
/// the choice only changes the speed).
pub fn assemble_into_with(a: &mut Mat<f64>, filaments: &[Filament], epsilon: &[Vec<f64>], stores: Stores) {
    let offsets = node_offsets(filaments);
    let n = *offsets.last().unwrap_or(&0);
    let nodes: Vec<Vec3> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
    let targets = Targets::new(&nodes);
    if a.nrows() != 3 * n || a.ncols() != 3 * n {
        *a = super::dense::zeroed_matrix(3 * n, 3 * n);
    }
    node_column_blocks(a.as_mut(), n)
        .into_par_iter()
        .for_each(|(range, block)| {
            assemble_columns(block, range, filaments, &offsets, epsilon, &targets, stores);
        });
}

/// The bytes of the entries of `matrix`.
fn matrix_bytes(matrix: faer::MatRef<'_, f64>) -> usize {
    matrix.nrows() * matrix.ncols() * std::mem::size_of::<f64>()
}

/// The columns of `matrix` (three per node of `nodes` nodes) split into consecutive blocks
/// of [`column_block_nodes`] nodes, each with its node range, for the parallel assembly.
fn node_column_blocks(matrix: MatMut<'_, f64>, nodes: usize) -> Vec<(Range<usize>, MatMut<'_, f64>)> {
    let block_nodes = column_block_nodes(nodes);
    let mut blocks = Vec::with_capacity(nodes.div_ceil(block_nodes));
    let mut rest = matrix;
    let mut first = 0;
    while first < nodes {
        let last = (first + block_nodes).min(nodes);
        let (block, remaining) = rest.split_at_col_mut(3 * (last - first));
        blocks.push((first..last, block));
        rest = remaining;
        first = last;
    }
    blocks
}

/// The columns of the nodes `range` (global node indices) of `A` into `block`.
fn assemble_columns(
    mut block: MatMut<'_, f64>,
    range: Range<usize>,
    filaments: &[Filament],
    offsets: &[usize],
    epsilon: &[Vec<f64>],
    targets: &Targets,
    stores: Stores,
) {
    for (fi, filament) in filaments.iter().enumerate() {
        let offset = offsets[fi];
        // This filament's nodes within the range, as local indices.
        let first = range.start.max(offset);
        let last = range.end.min(offsets[fi + 1]);
        if first >= last {
            continue;
        }
        let columns = block
            .as_mut()
            .subcols_mut(3 * (first - range.start), 3 * (last - first));
        write_node_columns(
            columns,
            first - offset..last - offset,
            filament,
            &epsilon[fi],
            targets,
            stores,
        );
    }
}
