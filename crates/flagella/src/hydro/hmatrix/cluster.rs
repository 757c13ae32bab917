//! The cluster tree of the nodes: recursive bisection of bounding boxes.
//!
//! Each cluster is a box around a set of nodes; a cluster is split at the median of its
//! longest side until it holds at most [`LEAF_NODES`] nodes. The nodes are renumbered so
//! that every cluster is one consecutive range of the new order, which makes every block of
//! the hierarchical matrix a plain submatrix. Ties are broken by node index, so the tree is
//! the same on every run.

use crate::Vec3;
use std::ops::Range;

/// Largest number of nodes in a leaf cluster.
pub const LEAF_NODES: usize = 32;

/// Largest number of nodes in a leaf cluster of a filament-pair block (`pairs`): between
/// neighbouring filaments the near field is a dense band along the pair, and larger leaves
/// store it in fewer, larger blocks. Measured on the twenty helices
/// (`examples/twenty_helices.toml`, docs/benchmarks.md): 64 nodes took the assembly from
/// 17.5 to 13.3 s and the solve from 40.4 to 38.8 s against 32, for 4 % more memory.
pub const PAIR_LEAF_NODES: usize = 64;

/// One cluster: a consecutive range of the renumbered nodes and its bounding box.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Positions in the renumbered order.
    pub range: Range<usize>,
    /// Lower corner of the bounding box (m).
    pub lower: Vec3,
    /// Upper corner (m).
    pub upper: Vec3,
    /// The two halves, if split.
    pub children: Option<(usize, usize)>,
}

impl Cluster {
    /// Diagonal of the bounding box (m).
    pub fn diameter(&self) -> f64 {
        (self.upper - self.lower).norm()
    }

    /// Distance between two bounding boxes (0 if they overlap).
    pub fn distance(&self, other: &Cluster) -> f64 {
        let gap = |lo_a: f64, hi_a: f64, lo_b: f64, hi_b: f64| (lo_b - hi_a).max(lo_a - hi_b).max(0.0);
        Vec3::new(
            gap(self.lower.x, self.upper.x, other.lower.x, other.upper.x),
            gap(self.lower.y, self.upper.y, other.lower.y, other.upper.y),
            gap(self.lower.z, self.upper.z, other.lower.z, other.upper.z),
        )
        .norm()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.range.len()
    }

    /// Whether it has no nodes.
    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }
}

/// The tree: clusters (the root first) and the renumbering.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterTree {
    /// All clusters; index 0 is the root.
    pub clusters: Vec<Cluster>,
    /// `order[k]`: the original index of the node at position `k`.
    pub order: Vec<usize>,
    /// `position[i]`: the position of original node `i`.
    pub position: Vec<usize>,
}

impl ClusterTree {
    /// The tree of `points`, leaves of at most `leaf` nodes.
    pub fn new(points: &[Vec3], leaf: usize) -> Self {
        let mut order: Vec<usize> = (0..points.len()).collect();
        let mut clusters = Vec::new();
        split(points, &mut order, 0..points.len(), leaf.max(1), &mut clusters);
        let mut position = vec![0; points.len()];
        for (k, &i) in order.iter().enumerate() {
            position[i] = k;
        }
        ClusterTree {
            clusters,
            order,
            position,
        }
    }

    /// Indices of the leaves, in order of position.
    pub fn leaves(&self) -> Vec<usize> {
        let mut out = Vec::new();
        self.collect_cut(0, 0, &mut out);
        out
    }

    /// The largest clusters of at most `nodes` nodes: consecutive, covering every position.
    pub fn cut(&self, nodes: usize) -> Vec<usize> {
        let mut out = Vec::new();
        self.collect_cut(0, nodes, &mut out);
        out
    }

    fn collect_cut(&self, c: usize, nodes: usize, out: &mut Vec<usize>) {
        match self.clusters[c].children {
            Some((a, b)) if self.clusters[c].len() > nodes => {
                self.collect_cut(a, nodes, out);
                self.collect_cut(b, nodes, out);
            }
            _ => out.push(c),
        }
    }
}

/// Appends the cluster of `order[range]` and its descendants; returns its index.
fn split(
    points: &[Vec3],
    order: &mut [usize],
    range: Range<usize>,
    leaf: usize,
    clusters: &mut Vec<Cluster>,
) -> usize {
    let (lower, upper) = bounds(points, &order[range.clone()]);
    let index = clusters.len();
    clusters.push(Cluster {
        range: range.clone(),
        lower,
        upper,
        children: None,
    });
    if range.len() > leaf {
        let extent = upper - lower;
        let axis = (0..3)
            .max_by(|&a, &b| extent[a].total_cmp(&extent[b]).then(b.cmp(&a)))
            .unwrap_or(0);
        order[range.clone()].sort_by(|&i, &j| points[i][axis].total_cmp(&points[j][axis]).then(i.cmp(&j)));
        let middle = range.start + range.len() / 2;
        let first = split(points, order, range.start..middle, leaf, clusters);
        let second = split(points, order, middle..range.end, leaf, clusters);
        clusters[index].children = Some((first, second));
    }
    index
}

fn bounds(points: &[Vec3], indices: &[usize]) -> (Vec3, Vec3) {
    let mut lower = Vec3::repeat(f64::INFINITY);
    let mut upper = Vec3::repeat(f64::NEG_INFINITY);
    for &i in indices {
        lower = lower.inf(&points[i]);
        upper = upper.sup(&points[i]);
    }
    if indices.is_empty() {
        (Vec3::zeros(), Vec3::zeros())
    } else {
        (lower, upper)
    }
}
