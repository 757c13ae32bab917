//! Stretches of a filament for the block-Jacobi preconditioner, and the congruent ones.
//!
//! A long filament's self block is factorised by stretches instead of whole: consecutive node
//! ranges of at most `m` nodes, near-equal in length. Factorising `n/m` blocks of `3m`
//! unknowns costs `(m/n)^2` of the whole `3n` block, and congruent stretches share one
//! factorisation, as congruent filaments do (`congruence`): the stretches of a uniformly
//! discretised helix are mapped onto one another by a screw motion, so all its interior
//! stretches share one factor.
//!
//! The block of stretch `[a, b)` (velocities at its nodes due to the force densities at its
//! nodes) involves the nodes `a - 1 ..= b` (a node's force density acts on the segments on
//! either side of it, `rss`) and the regularizations of those segments. Two stretches are
//! congruent when these supports are, node by node and segment by segment, with the
//! stretch at the same place in its support (both or neither at a filament end): then
//! `B_q = Q_blk B_p Q_blk^T` exactly, up to rounding.

use super::congruence::congruent_nodes;
use crate::geometry::Filament;
use crate::Mat3;
use std::ops::Range;

/// A stretch of a filament: the node range whose block is factorised, and the part of it
/// whose solution is kept (the whole block when stretches do not overlap).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Stretch {
    /// Nodes of the factorised block.
    pub block: Range<usize>,
    /// Nodes whose solution is kept, inside `block`; the kept ranges of a filament's
    /// stretches are disjoint and cover it.
    pub kept: Range<usize>,
}

/// The stretches of a filament of `nodes` nodes: `ceil(nodes / max_nodes)` consecutive kept
/// node ranges of near-equal length covering `0..nodes`, each block the kept range widened
/// by `overlap` nodes on either side (within the filament).
pub fn stretches(nodes: usize, max_nodes: usize, overlap: usize) -> Vec<Stretch> {
    let pieces = nodes.div_ceil(max_nodes.max(1)).max(1);
    (0..pieces)
        .map(|p| p * nodes / pieces..(p + 1) * nodes / pieces)
        .filter(|r| !r.is_empty())
        .map(|kept| Stretch {
            block: kept.start.saturating_sub(overlap)..(kept.end + overlap).min(nodes),
            kept,
        })
        .collect()
}

/// The nodes the self block of the node range `block` depends on (see the module
/// documentation).
fn support(block: &Range<usize>, nodes: usize) -> Range<usize> {
    block.start.saturating_sub(1)..(block.end + 1).min(nodes)
}

/// For each stretch of `filament` (regularizations `epsilon` by segment), the first stretch
/// congruent to it (possibly itself) and the rotation from that one to it (`None`: the
/// identity, the stretch is its own class). Congruent stretches also keep the same part of
/// their blocks.
pub fn stretch_classes(
    filament: &Filament,
    epsilon: &[f64],
    stretches: &[Stretch],
) -> Vec<(usize, Option<Mat3>)> {
    let n = filament.node_count();
    let view = |s: &Stretch| {
        let nodes = support(&s.block, n);
        let segments = nodes.start..nodes.end.saturating_sub(1).max(nodes.start);
        let place = (
            s.block.start - nodes.start,
            s.block.len(),
            s.kept.start - s.block.start,
            s.kept.len(),
        );
        (place, &filament.nodes[nodes], &epsilon[segments])
    };
    let mut out: Vec<(usize, Option<Mat3>)> = Vec::with_capacity(stretches.len());
    for (j, s) in stretches.iter().enumerate() {
        let (place, nodes, eps) = view(s);
        let found = (0..j).filter(|&i| out[i].0 == i).find_map(|i| {
            let (other_place, other_nodes, other_eps) = view(&stretches[i]);
            (other_place == place)
                .then(|| congruent_nodes(other_nodes, other_eps, nodes, eps))
                .flatten()
                .map(|q| (i, Some(q)))
        });
        out.push(found.unwrap_or((j, None)));
    }
    out
}

/// Composes a filament's rotation `q` (from its class representative) with its
/// representative's stretch rotation `r`: the block of the stretch is
/// `(q r)_blk B (q r)_blk^T` (`None`: the identity).
pub fn compose(q: Option<Mat3>, r: Option<Mat3>) -> Option<Mat3> {
    match (q, r) {
        (Some(q), Some(r)) => Some(q * r),
        (q, None) => q,
        (None, r) => r,
    }
}
