//! Broad phase of rod contact: the pairs of rod edges close enough to interact, found with
//! an R*-tree (`rstar`) over the edges' inflated bounding boxes, so the cost grows like
//! `n log n` in the number of edges instead of `n^2`.
//!
//! Two edges are candidates when their boxes, each grown by its rod radius plus half the
//! interaction reach, overlap: every pair whose centre-line distance is within
//! `r_a + r_b + reach` is found (a box distance never exceeds the Euclidean one). Edges of the
//! same rod are excluded when they are closer along the rod than `pi (r_a + r_b)` (a rod cannot
//! touch itself there without bending tighter than its own radius; this also drops the
//! neighbours that share a node).

use super::ContactSegment;
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};

/// Index pairs `(i, j)`, `i < j`, of the segments that may interact within `reach` (m) of
/// surface contact, sorted, so results do not depend on the tree's internal order.
pub fn candidate_pairs(segments: &[ContactSegment], reach: f64) -> Vec<(usize, usize)> {
    let boxes: Vec<GeomWithData<Rectangle<[f64; 3]>, usize>> = segments
        .iter()
        .enumerate()
        .map(|(i, s)| GeomWithData::new(inflated_box(s, 0.5 * reach), i))
        .collect();
    let tree = RTree::bulk_load(boxes);
    let mut pairs = Vec::new();
    for (i, s) in segments.iter().enumerate() {
        let r = inflated_box(s, 0.5 * reach);
        let envelope = AABB::from_corners(r.lower(), r.upper());
        for other in tree.locate_in_envelope_intersecting(envelope) {
            let j = other.data;
            if j > i && may_touch(s, &segments[j]) {
                pairs.push((i, j));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Whether two segments may be in contact at all: different rods, or the same rod far enough
/// apart along its contour.
pub fn may_touch(a: &ContactSegment, b: &ContactSegment) -> bool {
    if a.rod != b.rod {
        return true;
    }
    let contour_gap = (b.arc.0 - a.arc.1).max(a.arc.0 - b.arc.1);
    contour_gap > std::f64::consts::PI * (a.radius + b.radius)
}

fn inflated_box(s: &ContactSegment, margin: f64) -> Rectangle<[f64; 3]> {
    let grow = s.radius + margin;
    let lower = [0, 1, 2].map(|k| s.start[k].min(s.end[k]) - grow);
    let upper = [0, 1, 2].map(|k| s.start[k].max(s.end[k]) + grow);
    Rectangle::from_corners(lower, upper)
}
