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
//! The same partition serves a rectangular block of the matrix, the rows at the nodes of one
//! range and the columns at those of another (a pair of filaments, [`pairs`]), with one
//! cluster tree for each side.
//!
//! A product is deterministic on any number of threads: the compressed blocks' `V^T x` are
//! computed block by block, then each leaf of rows sums its blocks' contributions in a fixed
//! order.

pub mod aca;
pub mod cluster;
pub mod entries;
pub mod pairs;

use self::aca::LowRank;
use self::cluster::ClusterTree;
use self::entries::RssEntries;
use super::krylov::LinearOperator;
use crate::geometry::Filament;
use crate::hydro::kernel::batch::Targets;
use crate::{Result, Vec3};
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
    /// Distinct filament-pair blocks stored (`pairs`); 0 for one hierarchical matrix over
    /// all the nodes.
    pub pair_blocks: usize,
}

/// The rows and the columns of a hierarchical matrix: a range of global nodes on each side
/// and its cluster tree (the trees' indices local to the range).
#[derive(Debug, Clone)]
struct Sides {
    rows: ClusterTree,
    /// `None`: the columns are the rows (a square matrix over one tree).
    cols: Option<ClusterTree>,
    /// First global node of the rows.
    row_start: usize,
    /// First global node of the columns.
    col_start: usize,
}

impl Sides {
    fn cols(&self) -> &ClusterTree {
        self.cols.as_ref().unwrap_or(&self.rows)
    }

    fn view(&self) -> View<'_> {
        View {
            rows: &self.rows,
            cols: self.cols(),
            row_start: self.row_start,
            col_start: self.col_start,
        }
    }
}

/// [`Sides`], borrowed.
#[derive(Debug, Clone, Copy)]
struct View<'a> {
    rows: &'a ClusterTree,
    cols: &'a ClusterTree,
    row_start: usize,
    col_start: usize,
}

impl View<'_> {
    /// The global node at row position `p`.
    fn row_node(&self, p: usize) -> usize {
        self.row_start + self.rows.order[p]
    }

    /// The global node at column position `p`.
    fn col_node(&self, p: usize) -> usize {
        self.col_start + self.cols.order[p]
    }

    /// The column of global node `g` inside the block whose columns are the positions
    /// `cols`, or `None` when `g` lies outside it.
    fn local_column(&self, cols: &Range<usize>, g: usize) -> Option<usize> {
        let local = g
            .checked_sub(self.col_start)
            .filter(|&l| l < self.cols.position.len())?;
        let p = self.cols.position[local];
        cols.contains(&p).then(|| p - cols.start)
    }
}

/// The block partition, before any entry is computed: lets the memory be checked first.
#[derive(Debug, Clone)]
pub struct HMatrixPlan {
    sides: Sides,
    /// `(row cluster, column cluster, admissible)`.
    pairs: Vec<(usize, usize, bool)>,
}

impl HMatrixPlan {
    /// Clusters the nodes of `filaments` and partitions the matrix.
    pub fn new(filaments: &[Filament]) -> Self {
        let nodes: Vec<_> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
        Self::between(&nodes, 0..nodes.len(), 0..nodes.len(), cluster::LEAF_NODES)
    }

    /// The partition of the block of rows at the global nodes `rows` and columns at `cols`
    /// (of all the system's `nodes`), each side clustered on its own (one tree when the two
    /// ranges are the same), with leaves of at most `leaf` nodes.
    pub fn between(nodes: &[Vec3], rows: Range<usize>, cols: Range<usize>, leaf: usize) -> Self {
        let row_tree = ClusterTree::new(&nodes[rows.clone()], leaf);
        let col_tree = (cols != rows).then(|| ClusterTree::new(&nodes[cols.clone()], leaf));
        let sides = Sides {
            rows: row_tree,
            cols: col_tree,
            row_start: rows.start,
            col_start: cols.start,
        };
        let mut pairs = Vec::new();
        partition(&sides.rows, sides.cols(), 0, 0, &mut pairs);
        HMatrixPlan { sides, pairs }
    }

    /// Bytes of the dense (near-field) blocks, known before anything is computed.
    pub fn dense_bytes(&self) -> f64 {
        let (rows, cols) = (&self.sides.rows, self.sides.cols());
        self.pairs
            .iter()
            .filter(|p| !p.2)
            .map(|&(t, s, _)| 72.0 * rows.clusters[t].len() as f64 * cols.clusters[s].len() as f64)
            .sum()
    }

    /// The cluster tree of the rows.
    pub fn tree(&self) -> &ClusterTree {
        &self.sides.rows
    }
}

/// Appends the blocks of the pair `(t, s)` (`t` a cluster of `rows`, `s` of `cols`):
/// admissible, or split down to leaves.
fn partition(
    rows: &ClusterTree,
    cols: &ClusterTree,
    t: usize,
    s: usize,
    out: &mut Vec<(usize, usize, bool)>,
) {
    let (ct, cs) = (&rows.clusters[t], &cols.clusters[s]);
    if ct.diameter().max(cs.diameter()) <= ETA * ct.distance(cs) {
        out.push((t, s, true));
        return;
    }
    match (ct.children, cs.children) {
        (None, None) => out.push((t, s, false)),
        (Some((t1, t2)), None) => {
            partition(rows, cols, t1, s, out);
            partition(rows, cols, t2, s, out);
        }
        (None, Some((s1, s2))) => {
            partition(rows, cols, t, s1, out);
            partition(rows, cols, t, s2, out);
        }
        (Some((t1, t2)), Some((s1, s2))) => {
            for a in [t1, t2] {
                for b in [s1, s2] {
                    partition(rows, cols, a, b, out);
                }
            }
        }
    }
}

/// The hierarchical RSS matrix (or a rectangular block of it, [`HMatrixPlan::between`]).
#[derive(Debug, Clone)]
pub struct HMatrix {
    sides: Sides,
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
        Self::from_entries(plan, &RssEntries::new(filaments, epsilon), tolerance)
    }

    /// [`HMatrix::new`] from the entries of the system.
    pub fn from_entries(plan: HMatrixPlan, entries: &RssEntries<'_>, tolerance: f64) -> Result<Self> {
        let HMatrixPlan { sides, pairs } = plan;
        let blocks: Vec<Block> = pairs
            .par_iter()
            .map(|&(t, s, admissible)| compute_block(entries, sides.view(), t, s, admissible, tolerance))
            .collect();
        let tree = &sides.rows;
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
        let (n_rows, n_cols) = (sides.rows.order.len(), sides.cols().order.len());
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
        stats.compression = stored as f64 / (9.0 * (n_rows * n_cols) as f64).max(1.0);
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
            sides,
            blocks,
            leaves,
            stats,
        })
    }

    /// What it holds.
    pub fn stats(&self) -> HMatrixStats {
        self.stats
    }

    /// The cluster tree of the rows.
    pub fn tree(&self) -> &ClusterTree {
        &self.sides.rows
    }

    /// Rows and columns (`3` per node).
    pub fn shape(&self) -> (usize, usize) {
        (3 * self.sides.rows.order.len(), 3 * self.sides.cols().order.len())
    }

    /// `y = H x` with `x` by the column nodes and `y` by the row nodes, each in the order of
    /// its node range (`3 node + component`).
    pub fn product(&self, x: MatRef<'_, f64>, mut y: MatMut<'_, f64>) {
        let (rows, cols) = (&self.sides.rows.order, &self.sides.cols().order);
        let k = x.ncols();
        let xp = Mat::from_fn(x.nrows(), k, |r, j| x[(3 * cols[r / 3] + r % 3, j)]);
        let mut yp = Mat::<f64>::zeros(y.nrows(), k);
        self.apply_renumbered(xp.as_ref(), yp.as_mut());
        for j in 0..k {
            for (r, value) in yp.col(j).iter().enumerate() {
                y[(3 * rows[r / 3] + r % 3, j)] = *value;
            }
        }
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

    /// The permutation of unknowns (of the rows): `result[k]` is the original unknown at
    /// renumbered position `k`.
    pub fn unknown_order(&self) -> Vec<usize> {
        self.sides
            .rows
            .order
            .iter()
            .flat_map(|&node| (0..3).map(move |c| 3 * node + c))
            .collect()
    }
}

impl LinearOperator for HMatrix {
    fn dim(&self) -> usize {
        3 * self.sides.rows.order.len()
    }

    fn apply(&self, x: MatRef<'_, f64>, y: MatMut<'_, f64>) {
        self.product(x, y);
    }
}

/// The dense block `A[t, s]` (rows: nodes of cluster `t`, columns: nodes of `s`) of the
/// square matrix over all the nodes of `entries`, clustered by `tree`.
pub fn dense_block(entries: &RssEntries<'_>, tree: &ClusterTree, t: usize, s: usize) -> Mat<f64> {
    let sides = View {
        rows: tree,
        cols: tree,
        row_start: 0,
        col_start: 0,
    };
    sides_dense_block(entries, sides, t, s)
}

/// The dense block of row cluster `t` and column cluster `s` of `sides`.
fn sides_dense_block(entries: &RssEntries<'_>, sides: View<'_>, t: usize, s: usize) -> Mat<f64> {
    let (rows, cols) = (
        sides.rows.clusters[t].range.clone(),
        sides.cols.clusters[s].range.clone(),
    );
    let (targets, column_nodes) = block_nodes(entries, sides, &rows, &cols);
    let segments = entries.segments_touching(&column_nodes);
    let mut out = Mat::<f64>::zeros(3 * rows.len(), 3 * cols.len());
    let column_of = |g: usize| sides.local_column(&cols, g);
    entries.add_block(&targets, &segments, &column_of, out.as_mut());
    out
}

/// The target points of the row positions `rows` and the global node indices of the column
/// positions `cols` of a block.
fn block_nodes(
    entries: &RssEntries<'_>,
    sides: View<'_>,
    rows: &std::ops::Range<usize>,
    cols: &std::ops::Range<usize>,
) -> (Targets, Vec<usize>) {
    let row_points: Vec<_> = rows.clone().map(|p| entries.nodes[sides.row_node(p)]).collect();
    let column_nodes = cols.clone().map(|p| sides.col_node(p)).collect();
    (Targets::new(&row_points), column_nodes)
}

fn compute_block(
    entries: &RssEntries<'_>,
    sides: View<'_>,
    t: usize,
    s: usize,
    admissible: bool,
    tolerance: f64,
) -> Block {
    let (rows, cols) = (
        sides.rows.clusters[t].range.clone(),
        sides.cols.clusters[s].range.clone(),
    );
    let dense = || Block {
        rows: rows.clone(),
        cols: cols.clone(),
        data: BlockData::Dense(sides_dense_block(entries, sides, t, s)),
    };
    if !admissible {
        return dense();
    }
    let (m, n) = (3 * rows.len(), 3 * cols.len());
    let (targets, column_nodes) = block_nodes(entries, sides, &rows, &cols);
    let segments = entries.segment_set(&column_nodes);
    let column_of = |g: usize| sides.local_column(&cols, g);
    let mut node_rows = |local: usize| {
        let mut out = Mat::<f64>::zeros(3, n);
        let target = entries.nodes[sides.row_node(rows.start + local)];
        entries.node_rows(&target, &segments, &column_of, out.as_mut());
        out
    };
    let mut node_columns = |local: usize| {
        let mut out = Mat::<f64>::zeros(m, 3);
        entries.node_columns(&targets, sides.col_node(cols.start + local), out.as_mut());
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
