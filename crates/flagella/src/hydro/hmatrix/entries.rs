//! Blocks, node rows and node columns of the RSS matrix `A` without assembling it.
//!
//! Column `k` of a filament's nodes receives `A1` of its segment `k` and `A2` of its segment
//! `k - 1` (docs/model.md section 2); a block over the targets of one cluster and the
//! nodes of another evaluates every segment touching those nodes once, with the batched
//! kernel, and scatters each segment's blocks into the columns of the nodes it touches.

use crate::geometry::Filament;
use crate::hydro::columns::add_block_column;
use crate::hydro::kernel::batch::{self, BlockEntries, Segments, Targets};
use crate::hydro::rss::node_offsets;
use crate::Vec3;
use faer::MatMut;

/// The geometry the entries are computed from.
#[derive(Debug, Clone)]
pub struct RssEntries<'a> {
    filaments: &'a [Filament],
    epsilon: &'a [Vec<f64>],
    offsets: Vec<usize>,
    /// Every node (original global order).
    pub nodes: Vec<Vec3>,
    /// Filament and local index of every node.
    owner: Vec<(usize, usize)>,
}

/// A segment: filament and index along it.
pub type SegmentId = (usize, usize);

/// Segments (those touching the columns of a block) and their data for the batched kernel.
#[derive(Debug, Clone)]
pub struct SegmentSet {
    /// The segments, sorted.
    pub ids: Vec<SegmentId>,
    soa: Segments,
}

impl<'a> RssEntries<'a> {
    /// The entries of the system of `filaments` with regularizations `epsilon`.
    pub fn new(filaments: &'a [Filament], epsilon: &'a [Vec<f64>]) -> Self {
        let offsets = node_offsets(filaments);
        let nodes = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
        let owner = filaments
            .iter()
            .enumerate()
            .flat_map(|(fi, f)| (0..f.node_count()).map(move |k| (fi, k)))
            .collect();
        RssEntries {
            filaments,
            epsilon,
            offsets,
            nodes,
            owner,
        }
    }

    /// Global index of the first node of segment `s`.
    fn first_node(&self, s: SegmentId) -> usize {
        self.offsets[s.0] + s.1
    }

    /// The segments touching any of `nodes` (global indices), sorted, each once.
    pub fn segments_touching(&self, nodes: &[usize]) -> Vec<SegmentId> {
        let mut out = Vec::with_capacity(nodes.len() + 2);
        for &g in nodes {
            let (fi, k) = self.owner[g];
            if k > 0 {
                out.push((fi, k - 1));
            }
            if k + 1 < self.filaments[fi].node_count() {
                out.push((fi, k));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Adds the block of `A` with rows at `targets` and columns at the nodes for which
    /// `column_of` gives a column (node) index, over `segments` (those touching the nodes),
    /// into `out` (`3 targets x 3 nodes`).
    pub fn add_block(
        &self,
        targets: &Targets,
        segments: &[SegmentId],
        column_of: &dyn Fn(usize) -> Option<usize>,
        mut out: MatMut<'_, f64>,
    ) {
        let mut entries = BlockEntries::default();
        for &s in segments {
            let (fi, k) = s;
            let f = &self.filaments[fi];
            batch::segment_blocks(
                targets,
                &f.nodes[k],
                &f.nodes[k + 1],
                self.epsilon[fi][k],
                &mut entries,
            );
            let g = self.first_node(s);
            for (node, blocks) in [(g, &entries.a1), (g + 1, &entries.a2)] {
                if let Some(c) = column_of(node) {
                    for j in 0..3 {
                        let column = out.as_mut().col_mut(3 * c + j);
                        let Some(column) = column.try_as_col_major_mut() else {
                            unreachable!("blocks are column-major");
                        };
                        add_block_column(column.as_slice_mut(), j, blocks);
                    }
                }
            }
        }
    }

    /// The dense diagonal block of the consecutive global nodes `nodes` (`3 n x 3 n`).
    pub fn self_block(&self, nodes: std::ops::Range<usize>) -> faer::Mat<f64> {
        let ids: Vec<usize> = nodes.clone().collect();
        let targets = Targets::new(&ids.iter().map(|&g| self.nodes[g]).collect::<Vec<_>>());
        let segments = self.segments_touching(&ids);
        let mut out = faer::Mat::<f64>::zeros(3 * ids.len(), 3 * ids.len());
        let column_of = |g: usize| nodes.contains(&g).then(|| g - nodes.start);
        self.add_block(&targets, &segments, &column_of, out.as_mut());
        out
    }

    /// The three columns of node `g` at `targets` into `out` (`3 targets x 3`, zeroed).
    pub fn node_columns(&self, targets: &Targets, g: usize, mut out: MatMut<'_, f64>) {
        out.fill(0.0);
        let segments = self.segments_touching(&[g]);
        self.add_block(targets, &segments, &|node| (node == g).then_some(0), out);
    }

    /// The segments touching `nodes`, with their data in structure-of-arrays form for the
    /// batch over segments.
    pub fn segment_set(&self, nodes: &[usize]) -> SegmentSet {
        let ids = self.segments_touching(nodes);
        let soa = Segments::new(ids.iter().map(|&(fi, k)| {
            let f = &self.filaments[fi];
            (f.nodes[k], f.nodes[k + 1], self.epsilon[fi][k])
        }));
        SegmentSet { ids, soa }
    }

    /// The three rows of the target `target` over the nodes with a column index
    /// (`column_of`), from the segments touching them (`set`), into `out` (`3 x 3 nodes`,
    /// zeroed).
    pub fn node_rows(
        &self,
        target: &Vec3,
        set: &SegmentSet,
        column_of: &dyn Fn(usize) -> Option<usize>,
        mut out: MatMut<'_, f64>,
    ) {
        out.fill(0.0);
        let mut entries = BlockEntries::default();
        batch::target_blocks(target, &set.soa, &mut entries);
        for (k, &s) in set.ids.iter().enumerate() {
            let g = self.first_node(s);
            for (node, blocks) in [(g, &entries.a1), (g + 1, &entries.a2)] {
                if let Some(c) = column_of(node) {
                    for i in 0..3 {
                        for j in 0..3 {
                            out[(i, 3 * c + j)] += blocks[batch::entry(i, j)][k];
                        }
                    }
                }
            }
        }
    }
}
