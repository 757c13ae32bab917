//! The RSS matrix as a hierarchical matrix (Hackbusch 1999; Bebendorf 2008): dense blocks
//! between nearby clusters of nodes, low-rank blocks between well-separated ones.
//!
//! The nodes are clustered by recursive bisection ([`cluster`]). A pair of clusters
//! `(t, s)` is *admissible* when `max(diam t, diam s) <= ETA dist(t, s)`: the Stokeslet
//! `S(x - y)` is then smooth in both arguments over the block, and the block is compressed
//! by adaptive cross approximation ([`aca`]) to the relative `tolerance`, from a few of its
//! rows and columns only. Pairs that are not admissible are split, down to pairs of
//! leaves, which are stored dense. For filaments of `N` nodes the storage and the cost of a
//! product grow like `N log N`, instead of the dense matrix's `N^2`.
//!
//! A product is deterministic on any number of threads: the compressed blocks' `V^T x` are
//! computed block by block, then each leaf of rows sums its blocks' contributions in a fixed
//! order.

pub mod aca;
pub mod cluster;
pub mod entries;

use self::aca::LowRank;
use self::cluster::ClusterTree;
use self::entries::RssEntries;
use super::krylov::LinearOperator;
use crate::geometry::Filament;
use crate::hydro::kernel::batch::Targets;
use crate::Result;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::ops::Range;

/// Admissibility parameter: `max(diam t, diam s) <= ETA dist(t, s)`.
pub const ETA: f64 = 2.0;

/// One block of the partition.
#[derive(Debug, Clone)]
enum BlockData {
    Dense(Mat<f64>),
    LowRank(LowRank),
}

#[derive(Debug, Clone)]
struct Block {
    /// Node positions (renumbered order) of the rows.
    rows: Range<usize>,
    /// Node positions of the columns.
    cols: Range<usize>,
    data: BlockData,
}

/// What the hierarchical matrix holds.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct HMatrixStats {
    /// Dense blocks.
    pub dense_blocks: usize,
    /// Compressed blocks.
    pub low_rank_blocks: usize,
    /// Largest rank of a compressed block.
    pub max_rank: usize,
    /// Numbers stored, over the dense matrix's `(3N)^2`.
    pub compression: f64,
    /// Bytes stored.
    pub bytes: f64,
    /// Bytes of the dense blocks.
    pub dense_bytes: f64,
}

/// The block partition, before any entry is computed: lets the memory be checked first.
#[derive(Debug, Clone)]
pub struct HMatrixPlan {
    tree: ClusterTree,
    /// `(row cluster, column cluster, admissible)`.
    pairs: Vec<(usize, usize, bool)>,
}

impl HMatrixPlan {
    /// Clusters the nodes of `filaments` and partitions the matrix.
    pub fn new(filaments: &[Filament]) -> Self {
        let nodes: Vec<_> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
        let tree = ClusterTree::new(&nodes, cluster::LEAF_NODES);
        let mut pairs = Vec::new();
        partition(&tree, 0, 0, &mut pairs);
        HMatrixPlan { tree, pairs }
    }

    /// Bytes of the dense (near-field) blocks, known before anything is computed.
    pub fn dense_bytes(&self) -> f64 {
        self.pairs
            .iter()
            .filter(|p| !p.2)
            .map(|&(t, s, _)| 72.0 * self.tree.clusters[t].len() as f64 * self.tree.clusters[s].len() as f64)
            .sum()
    }

    /// The cluster tree.
    pub fn tree(&self) -> &ClusterTree {
        &self.tree
    }
}

/// Appends the blocks of the pair `(t, s)`: admissible, or split down to leaves.
fn partition(tree: &ClusterTree, t: usize, s: usize, out: &mut Vec<(usize, usize, bool)>) {
    let (ct, cs) = (&tree.clusters[t], &tree.clusters[s]);
    if ct.diameter().max(cs.diameter()) <= ETA * ct.distance(cs) {
        out.push((t, s, true));
        return;
    }
    match (ct.children, cs.children) {
        (None, None) => out.push((t, s, false)),
        (Some((t1, t2)), None) => {
            partition(tree, t1, s, out);
            partition(tree, t2, s, out);
        }
        (None, Some((s1, s2))) => {
            partition(tree, t, s1, out);
            partition(tree, t, s2, out);
        }
        (Some((t1, t2)), Some((s1, s2))) => {
            for a in [t1, t2] {
                for b in [s1, s2] {
                    partition(tree, a, b, out);
                }
            }
        }
    }
}

/// The hierarchical RSS matrix.
#[derive(Debug, Clone)]
pub struct HMatrix {
    tree: ClusterTree,
    blocks: Vec<Block>,
    /// Leaves of rows (node positions) with the blocks covering them, in block order.
    leaves: Vec<(Range<usize>, Vec<usize>)>,
    stats: HMatrixStats,
}

impl HMatrix {
    /// Computes the blocks of `plan` for `filaments` (regularizations `epsilon`), compressed
    /// to the relative `tolerance`, in parallel.
    pub fn new(
        plan: HMatrixPlan,
        filaments: &[Filament],
        epsilon: &[Vec<f64>],
        tolerance: f64,
    ) -> Result<Self> {
        let entries = RssEntries::new(filaments, epsilon);
        let HMatrixPlan { tree, pairs } = plan;
        let blocks: Vec<Block> = pairs
            .par_iter()
            .map(|&(t, s, admissible)| compute_block(&entries, &tree, t, s, admissible, tolerance))
            .collect();
        let mut leaves: Vec<(Range<usize>, Vec<usize>)> = tree
            .leaves()
            .into_iter()
            .map(|c| (tree.clusters[c].range.clone(), Vec::new()))
            .collect();
        let starts: Vec<usize> = leaves.iter().map(|l| l.0.start).collect();
        for (b, block) in blocks.iter().enumerate() {
            let first = starts.partition_point(|&s| s < block.rows.start);
            for leaf in leaves[first..].iter_mut() {
                if leaf.0.start >= block.rows.end {
                    break;
                }
                leaf.1.push(b);
            }
        }
        let n = entries.nodes.len();
        let mut stats = HMatrixStats::default();
        let mut stored = 0usize;
        for block in &blocks {
            match &block.data {
                BlockData::Dense(d) => {
                    stats.dense_blocks += 1;
                    stored += d.nrows() * d.ncols();
                    stats.dense_bytes += 8.0 * (d.nrows() * d.ncols()) as f64;
                }
                BlockData::LowRank(l) => {
                    stats.low_rank_blocks += 1;
                    stats.max_rank = stats.max_rank.max(l.rank());
                    stored += l.entries();
                }
            }
        }
        stats.bytes = 8.0 * stored as f64;
        stats.compression = stored as f64 / (9.0 * (n * n) as f64).max(1.0);
        let values_finite = blocks.iter().all(|b| match &b.data {
            BlockData::Dense(d) => d.col_iter().all(|c| c.iter().all(|x| x.is_finite())),
            BlockData::LowRank(l) => [&l.u, &l.v]
                .iter()
                .all(|m| m.col_iter().all(|c| c.iter().all(|x| x.is_finite()))),
        });
        if !values_finite {
            return Err(crate::FlagellaError::non_finite("the hierarchical RSS matrix"));
        }
        Ok(HMatrix {
            tree,
            blocks,
            leaves,
            stats,
        })
    }

    /// What it holds.
    pub fn stats(&self) -> HMatrixStats {
        self.stats
    }

    /// The cluster tree.
    pub fn tree(&self) -> &ClusterTree {
        &self.tree
    }

    /// `y = A x` in the renumbered order of unknowns (`3 position + component`).
    fn apply_renumbered(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        let k = x.ncols();
        let projected: Vec<Option<Mat<f64>>> = self
            .blocks
            .par_iter()
            .map(|block| match &block.data {
                BlockData::LowRank(l) => {
                    let xs = x.subrows(3 * block.cols.start, 3 * block.cols.len());
                    let mut t = Mat::<f64>::zeros(l.rank(), k);
                    matmul(t.as_mut(), Accum::Replace, l.v.transpose(), xs, 1.0, Par::Seq);
                    Some(t)
                }
                BlockData::Dense(_) => None,
            })
            .collect();
        let mut parts = Vec::with_capacity(self.leaves.len());
        let mut rest = y;
        for (range, list) in &self.leaves {
            let (part, remaining) = rest.split_at_row_mut(3 * range.len());
            parts.push((range.start, part, list));
            rest = remaining;
        }
        parts.into_par_iter().for_each(|(start, mut part, list)| {
            part.fill(0.0);
            let rows = part.nrows();
            for &b in list {
                let block = &self.blocks[b];
                match &block.data {
                    BlockData::Dense(d) => {
                        // A leaf pair, or an admissible pair that ACA could not compress.
                        let xs = x.subrows(3 * block.cols.start, 3 * block.cols.len());
                        let offset = 3 * (start - block.rows.start);
                        let d = d.as_ref().subrows(offset, rows);
                        matmul(part.as_mut(), Accum::Add, d, xs, 1.0, Par::Seq);
                    }
                    BlockData::LowRank(l) => {
                        if let Some(t) = &projected[b] {
                            let offset = 3 * (start - block.rows.start);
                            let u = l.u.as_ref().subrows(offset, rows);
                            matmul(part.as_mut(), Accum::Add, u, t.as_ref(), 1.0, Par::Seq);
                        }
                    }
                }
            }
        });
    }

    /// The permutation of unknowns: `result[k]` is the original unknown at renumbered
    /// position `k`.
    pub fn unknown_order(&self) -> Vec<usize> {
        self.tree
            .order
            .iter()
            .flat_map(|&node| (0..3).map(move |c| 3 * node + c))
            .collect()
    }
}

impl LinearOperator for HMatrix {
    fn dim(&self) -> usize {
        3 * self.tree.order.len()
    }

    fn apply(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let order = &self.tree.order;
        let k = x.ncols();
        let xp = Mat::from_fn(x.nrows(), k, |r, j| x[(3 * order[r / 3] + r % 3, j)]);
        let mut yp = Mat::<f64>::zeros(x.nrows(), k);
        self.apply_renumbered(xp.as_ref(), yp.as_mut());
        for j in 0..k {
            for (r, value) in yp.col(j).iter().enumerate() {
                y[(3 * order[r / 3] + r % 3, j)] = *value;
            }
        }
    }
}

/// The dense block `A[t, s]` (rows: nodes of cluster `t`, columns: nodes of `s`).
pub fn dense_block(entries: &RssEntries<'_>, tree: &ClusterTree, t: usize, s: usize) -> Mat<f64> {
    let (rows, cols) = (tree.clusters[t].range.clone(), tree.clusters[s].range.clone());
    let (targets, column_nodes) = block_nodes(entries, tree, &rows, &cols);
    let segments = entries.segments_touching(&column_nodes);
    let mut out = Mat::<f64>::zeros(3 * rows.len(), 3 * cols.len());
    let column_of = |g: usize| local_column(tree, &cols, g);
    entries.add_block(&targets, &segments, &column_of, out.as_mut());
    out
}

/// The target points of the rows `rows` (cluster-tree positions) and the global node
/// indices of the columns `cols` of a block.
fn block_nodes(
    entries: &RssEntries<'_>,
    tree: &ClusterTree,
    rows: &std::ops::Range<usize>,
    cols: &std::ops::Range<usize>,
) -> (Targets, Vec<usize>) {
    let row_points: Vec<_> = rows.clone().map(|p| entries.nodes[tree.order[p]]).collect();
    let column_nodes = cols.clone().map(|p| tree.order[p]).collect();
    (Targets::new(&row_points), column_nodes)
}

/// The column of global node `g` inside the block whose columns are the tree positions
/// `cols`, or `None` when `g` lies outside it.
fn local_column(tree: &ClusterTree, cols: &std::ops::Range<usize>, g: usize) -> Option<usize> {
    let p = tree.position[g];
    cols.contains(&p).then(|| p - cols.start)
}

fn compute_block(
    entries: &RssEntries<'_>,
    tree: &ClusterTree,
    t: usize,
    s: usize,
    admissible: bool,
    tolerance: f64,
) -> Block {
    let (rows, cols) = (tree.clusters[t].range.clone(), tree.clusters[s].range.clone());
    let dense = || Block {
        rows: rows.clone(),
        cols: cols.clone(),
        data: BlockData::Dense(dense_block(entries, tree, t, s)),
    };
    if !admissible {
        return dense();
    }
    let (m, n) = (3 * rows.len(), 3 * cols.len());
    let (targets, column_nodes) = block_nodes(entries, tree, &rows, &cols);
    let segments = entries.segment_set(&column_nodes);
    let column_of = |g: usize| local_column(tree, &cols, g);
    let mut node_rows = |local: usize| {
        let mut out = Mat::<f64>::zeros(3, n);
        let target = entries.nodes[tree.order[rows.start + local]];
        entries.node_rows(&target, &segments, &column_of, out.as_mut());
        out
    };
    let mut node_columns = |local: usize| {
        let mut out = Mat::<f64>::zeros(m, 3);
        entries.node_columns(&targets, tree.order[cols.start + local], out.as_mut());
        out
    };
    // Beyond this rank the dense block is smaller.
    let max_rank = (m * n) / (m + n);
    match aca::aca(m, n, &mut node_rows, &mut node_columns, tolerance, max_rank) {
        Some(low) => Block {
            rows,
            cols,
            data: BlockData::LowRank(low.recompressed(tolerance)),
        },
        None => dense(),
    }
}
