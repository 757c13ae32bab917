//! The segment kernel for a batch of targets at once: structure-of-arrays targets, SIMD over
//! the targets with runtime dispatch (`pulp`: AVX-512, AVX2+FMA or scalar, whichever the
//! processor has).
//!
//! For one segment the blocks `A1`, `A2` of every target are computed with the rules of
//! [`super::segment_kernel`]: Gauss-Legendre with 3, 4 or 6 points by the target's distance
//! from the segment's midpoint, vectorised; the few targets near the segment (within
//! [`super::FAR_FIELD_RATIO`] segment lengths) by the closed form, one by one (it needs a
//! logarithm, and these are `O(1)` targets per segment). Both blocks are symmetric (the
//! Stokeslet is), so six entries each are kept: `xx, yy, zz, xy, xz, yz`.

use super::lanes::{lane_blocks, lanes, Acc, Segment};
use crate::Vec3;
use pulp::{Simd, WithSimd};

/// Index of the entry `(i, j)` of a symmetric 3x3 block among `xx, yy, zz, xy, xz, yz`.
pub const fn entry(i: usize, j: usize) -> usize {
    match (i, j) {
        (0, 0) => 0,
        (1, 1) => 1,
        (2, 2) => 2,
        (0, 1) | (1, 0) => 3,
        (0, 2) | (2, 0) => 4,
        _ => 5,
    }
}

/// Targets in structure-of-arrays form.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Targets {
    /// `x` coordinates (m).
    pub x: Vec<f64>,
    /// `y` coordinates (m).
    pub y: Vec<f64>,
    /// `z` coordinates (m).
    pub z: Vec<f64>,
}

impl Targets {
    /// The targets `points`.
    pub fn new(points: &[Vec3]) -> Self {
        Targets {
            x: points.iter().map(|p| p.x).collect(),
            y: points.iter().map(|p| p.y).collect(),
            z: points.iter().map(|p| p.z).collect(),
        }
    }

    /// Number of targets.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// The six entries of `A1` and of `A2` for every target of a batch.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BlockEntries {
    /// `A1` (multiplies the density at the segment's first node), entries by [`entry`].
    pub a1: [Vec<f64>; 6],
    /// `A2` (multiplies the density at the segment's second node).
    pub a2: [Vec<f64>; 6],
}

impl BlockEntries {
    /// Buffers for `n` targets.
    pub fn with_len(n: usize) -> Self {
        BlockEntries {
            a1: std::array::from_fn(|_| vec![0.0; n]),
            a2: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    fn resize(&mut self, n: usize) {
        for v in self.a1.iter_mut().chain(self.a2.iter_mut()) {
            v.resize(n, 0.0);
        }
    }
}

/// The blocks of the segment `start -> end` (regularization `epsilon`) for every target, with
/// the best SIMD instruction set of this processor.
pub fn segment_blocks(targets: &Targets, start: &Vec3, end: &Vec3, epsilon: f64, out: &mut BlockEntries) {
    pulp::Arch::new().dispatch(Batch {
        targets,
        start,
        end,
        epsilon,
        out,
    });
}

/// [`segment_blocks`] with the given instruction set (tests compare every level).
pub fn segment_blocks_with<S: Simd>(
    simd: S,
    targets: &Targets,
    start: &Vec3,
    end: &Vec3,
    epsilon: f64,
    out: &mut BlockEntries,
) {
    Batch {
        targets,
        start,
        end,
        epsilon,
        out,
    }
    .with_simd(simd);
}

struct Batch<'a> {
    targets: &'a Targets,
    start: &'a Vec3,
    end: &'a Vec3,
    epsilon: f64,
    out: &'a mut BlockEntries,
}

impl WithSimd for Batch<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let Batch {
            targets,
            start,
            end,
            epsilon,
            out,
        } = self;
        let n = targets.len();
        out.resize(n);
        let v = start - end;
        let mid = 0.5 * (start + end);
        let lanes = lanes::<S>();
        let segment = Segment::splat(simd, start, &mid, &v, epsilon);
        // Whole vectors first (plain loads and stores), then the partial last one.
        let (x_head, _) = S::as_simd_f64s(&targets.x);
        let (y_head, _) = S::as_simd_f64s(&targets.y);
        let (z_head, _) = S::as_simd_f64s(&targets.z);
        let whole = x_head.len();
        {
            let [a0, a1, a2, a3, a4, a5] = &mut out.a1;
            let [b0, b1, b2, b3, b4, b5] = &mut out.a2;
            let slots = [a0, a1, a2, a3, a4, a5, b0, b1, b2, b3, b4, b5]
                .map(|v| S::as_mut_simd_f64s(v.as_mut_slice()).0);
            for w in 0..whole {
                let t = [x_head[w], y_head[w], z_head[w]];
                let acc = lane_blocks(simd, &segment, &t, lanes);
                for e in 0..12 {
                    slots[e][w] = acc[e];
                }
            }
        }
        let mut i = whole * lanes;
        while i < n {
            let len = (n - i).min(lanes);
            let t = [
                simd.partial_load_f64s(&targets.x[i..i + len]),
                simd.partial_load_f64s(&targets.y[i..i + len]),
                simd.partial_load_f64s(&targets.z[i..i + len]),
            ];
            let acc = lane_blocks(simd, &segment, &t, len);
            store(simd, &acc, out, i, len);
            i += lanes;
        }
    }
}

/// Stores the lanes' blocks at `out[i..i + len]`.
#[inline(always)]
fn store<S: Simd>(simd: S, acc: &Acc<S>, out: &mut BlockEntries, i: usize, len: usize) {
    for (e, value) in acc.iter().enumerate() {
        let slot = if e < 6 { &mut out.a1[e] } else { &mut out.a2[e - 6] };
        simd.partial_store_f64s(&mut slot[i..i + len], *value);
    }
}

/// Segments in structure-of-arrays form (for one target and many segments).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Segments {
    start: [Vec<f64>; 3],
    end: [Vec<f64>; 3],
    epsilon: Vec<f64>,
}

impl Segments {
    /// The segments `start -> end` with regularizations `epsilon`.
    pub fn new(segments: impl IntoIterator<Item = (Vec3, Vec3, f64)>) -> Self {
        let mut out = Segments::default();
        for (start, end, epsilon) in segments {
            for c in 0..3 {
                out.start[c].push(start[c]);
                out.end[c].push(end[c]);
            }
            out.epsilon.push(epsilon);
        }
        out
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.epsilon.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.epsilon.is_empty()
    }
}

/// The blocks of every segment of `segments` at one `target` (entry `k` of `out` for segment
/// `k`): the same rules as [`segment_blocks`], SIMD over the segments.
pub fn target_blocks(target: &Vec3, segments: &Segments, out: &mut BlockEntries) {
    pulp::Arch::new().dispatch(RowBatch {
        target,
        segments,
        out,
    });
}

/// [`target_blocks`] with the given instruction set (tests compare every level).
pub fn target_blocks_with<S: Simd>(simd: S, target: &Vec3, segments: &Segments, out: &mut BlockEntries) {
    RowBatch {
        target,
        segments,
        out,
    }
    .with_simd(simd);
}

struct RowBatch<'a> {
    target: &'a Vec3,
    segments: &'a Segments,
    out: &'a mut BlockEntries,
}

impl WithSimd for RowBatch<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> Self::Output {
        let RowBatch {
            target,
            segments,
            out,
        } = self;
        let n = segments.len();
        out.resize(n);
        let lanes = lanes::<S>();
        let t = [
            simd.splat_f64s(target.x),
            simd.splat_f64s(target.y),
            simd.splat_f64s(target.z),
        ];
        let mut i = 0;
        while i < n {
            let len = (n - i).min(lanes);
            let load = |v: &[f64]| simd.partial_load_f64s(&v[i..i + len]);
            let start = [
                load(&segments.start[0]),
                load(&segments.start[1]),
                load(&segments.start[2]),
            ];
            let end = [
                load(&segments.end[0]),
                load(&segments.end[1]),
                load(&segments.end[2]),
            ];
            // Padding lanes get a unit segment (their values are never stored).
            let epsilon = load(&segments.epsilon);
            let segment = Segment::from_lanes(simd, start, end, epsilon, len);
            let acc = lane_blocks(simd, &segment, &t, len);
            store(simd, &acc, out, i, len);
            i += lanes;
        }
    }
}
