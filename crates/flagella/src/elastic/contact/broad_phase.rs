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

#[cfg(test)]
mod tests {
    use super::super::{distance::segment_distance, point, ContactSegment};
    use super::*;
    use crate::Vec3;

    #[test]
    fn the_tree_finds_exactly_the_pairs_within_reach() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let segments: Vec<ContactSegment> = (0..400)
            .map(|i| {
                let start = Vec3::new(uniform(), uniform(), uniform());
                let end = start + 0.05 * Vec3::new(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5);
                ContactSegment {
                    rod: i % 3,
                    arc: (i as f64, i as f64 + 0.05),
                    start,
                    end,
                    radius: 0.004,
                }
            })
            .collect();
        let reach = 0.01;
        let got = candidate_pairs(&segments, reach);
        let near = |a: &ContactSegment, b: &ContactSegment| {
            let d = segment_distance(
                &point(&a.start),
                &point(&a.end),
                &point(&b.start),
                &point(&b.end),
                0.0,
            );
            d <= a.radius + b.radius + reach
        };
        // Every pair within reach is a candidate (the boxes may add a few more).
        for i in 0..segments.len() {
            for j in i + 1..segments.len() {
                let (a, b) = (&segments[i], &segments[j]);
                if near(a, b) && may_touch(a, b) {
                    assert!(got.binary_search(&(i, j)).is_ok(), "pair ({i}, {j}) missed");
                }
            }
        }
        assert!(got.windows(2).all(|w| w[0] < w[1]));
        assert!(
            !got.is_empty() && got.len() < segments.len() * 10,
            "{}",
            got.len()
        );
    }

    #[test]
    fn neighbours_along_one_rod_are_excluded() {
        let edge = |k: usize| ContactSegment {
            rod: 0,
            arc: (0.001 * k as f64, 0.001 * (k + 1) as f64),
            start: Vec3::new(0.001 * k as f64, 0.0, 0.0),
            end: Vec3::new(0.001 * (k + 1) as f64, 0.0, 0.0),
            radius: 0.001,
        };
        // pi (r_a + r_b) = 6.3 mm of contour: edges 0 and 7 (6 mm apart) are excluded,
        // edges 0 and 8 (7 mm) may touch.
        assert!(!may_touch(&edge(0), &edge(7)));
        assert!(may_touch(&edge(0), &edge(8)));
        assert!(candidate_pairs(&(0..5).map(edge).collect::<Vec<_>>(), 0.001).is_empty());
    }
}
