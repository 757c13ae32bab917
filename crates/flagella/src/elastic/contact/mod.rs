//! Contact between rods: a smooth penalty energy on the surface gap of every pair of rod
//! edges, with its exact gradient and Hessian, for an implicit (Newton) elastic step.
//!
//! For edges `a`, `b` with centre-line distance `d` (the segment-segment distance,
//! [`distance`]) and radii `r_a`, `r_b` the surface gap is `g = d - r_a - r_b` and the energy
//!
//! `E(g) = k / 2 (w ln(1 + exp(-g / w)))^2`,
//!
//! the squared softplus of the IMC model (Tong, Choi, Joo, Khalid, Jawed 2023, "A fully
//! implicit method for robust frictional contact handling in elastic rods", Extreme
//! Mechanics Letters): a quadratic penalty `k g^2 / 2` for overlaps deeper than the smoothing
//! width `w`, decaying like `exp(-2 g / w)` for open gaps, smooth everywhere, so Newton needs
//! no active-set logic. The stiffness `k` (N/m) sets the overlap under a contact force `F`:
//! about `-F / k` per active pair; the width `w` (m) sets how far before touching the rods
//! start to repel: a light load `f` per pair leaves them `w/2 ln(k w / f)` apart (the
//! energy's tail `f = k w exp(-2 g / w)`), so a `w` of about 1 % of the radius keeps even
//! light contacts within a few per cent of the radius of touching. Pairs with `g > CUTOFF_WIDTHS w` are dropped (their force is below
//! `1e-8 k w`). The gradient and Hessian over the twelve end-point coordinates come from
//! second-order dual numbers (`num-dual`), exact to round-off for the case of the closest
//! points that applies.
//!
//! * [`distance`]: segment-segment distance, generic over the number type.
//! * [`broad_phase`]: candidate pairs from an R*-tree of inflated boxes.
//! * [`assembly`]: the summed energy of several rods in the implicit step's unknowns.
//! * [`head`]: the same penalty between the rods' nodes and the rigid head.

pub mod assembly;
pub mod broad_phase;
pub mod distance;
pub mod head;

use crate::error::FlagellaError;
use crate::{Result, Vec3};
use distance::{segment_distance, Point};
use nalgebra::{SMatrix, SVector};
use num_dual::{hessian, Dual2SVec64, DualNum};

/// Gaps beyond this many smoothing widths do not interact.
pub const CUTOFF_WIDTHS: f64 = 20.0;

/// One rod edge as contact sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSegment {
    /// Which rod the edge belongs to.
    pub rod: usize,
    /// Contour coordinates (m) of the edge's two ends along its rod.
    pub arc: (f64, f64),
    /// First node (m).
    pub start: Vec3,
    /// Second node (m).
    pub end: Vec3,
    /// Rod radius (m).
    pub radius: f64,
}

/// The penalty: stiffness `k` (N/m) and smoothing width `w` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    /// `k`, N/m.
    pub stiffness: f64,
    /// `w`, m.
    pub width: f64,
}

/// Energy, gradient and Hessian of one edge pair over `(x_a0, x_a1, x_b0, x_b1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PairContact {
    /// The two segment indices.
    pub segments: (usize, usize),
    /// Surface gap `g` (m).
    pub gap: f64,
    /// `E` (J).
    pub energy: f64,
    /// `dE/dx` (N), twelve entries: the four end points in order.
    pub gradient: SVector<f64, 12>,
    /// `d2E/dx2` (N/m).
    pub hessian: SMatrix<f64, 12, 12>,
}

/// `v` as a plain array.
pub fn point(v: &Vec3) -> Point<f64> {
    [v.x, v.y, v.z]
}

impl ContactModel {
    /// A penalty with positive, finite `stiffness` (N/m) and `width` (m).
    pub fn new(stiffness: f64, width: f64) -> Result<Self> {
        for (value, field) in [(stiffness, "contact.stiffness"), (width, "contact.width")] {
            if !(value.is_finite() && value > 0.0) {
                return Err(FlagellaError::invalid(field, value, "finite and > 0"));
            }
        }
        Ok(Self { stiffness, width })
    }

    /// The gap (m) beyond which pairs are dropped.
    pub fn cutoff(&self) -> f64 {
        CUTOFF_WIDTHS * self.width
    }

    /// `E(g)` (J) in any number type.
    pub fn energy_of_gap<T: DualNum<Primitive = f64> + Copy>(&self, gap: T) -> T {
        let z = -gap / self.width;
        // Softplus ln(1 + e^z), written so that neither branch overflows.
        let softplus = if z.re() > 0.0 {
            z + (-z).exp().ln_1p()
        } else {
            z.exp().ln_1p()
        };
        let length = softplus * self.width;
        length * length * (0.5 * self.stiffness)
    }

    /// The repulsive force `-dE/dg` (N) at gap `g`.
    pub fn force_of_gap(&self, gap: f64) -> f64 {
        let z = -gap / self.width;
        let softplus = if z > 0.0 {
            z + (-z).exp().ln_1p()
        } else {
            z.exp().ln_1p()
        };
        let logistic = 1.0 / (1.0 + (-z).exp());
        self.stiffness * self.width * softplus * logistic
    }

    /// The gap (m) at which the penalty pushes with `force` (N > 0): the root of the monotone
    /// [`force_of_gap`](Self::force_of_gap) by bisection within `[-span, span]` (a bracket
    /// that holds it, e.g. the rod radius), to round-off.
    pub fn gap_of_force(&self, force: f64, span: f64) -> f64 {
        let (mut lo, mut hi) = (-span, span);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.force_of_gap(mid) > force {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The contact of segments `i` and `j`, or `None` when their gap exceeds the cutoff.
    pub fn pair(&self, segments: &[ContactSegment], i: usize, j: usize) -> Option<PairContact> {
        let (a, b) = (&segments[i], &segments[j]);
        let contact = a.radius + b.radius;
        let floor = 1e-9 * contact;
        let (p0, p1, q0, q1) = (point(&a.start), point(&a.end), point(&b.start), point(&b.end));
        let gap = segment_distance(&p0, &p1, &q0, &q1, floor) - contact;
        if gap > self.cutoff() {
            return None;
        }
        let x = SVector::<f64, 12>::from_iterator(p0.into_iter().chain(p1).chain(q0).chain(q1));
        let energy_of = |x: SVector<Dual2SVec64<12>, 12>| {
            let at = |k: usize| [x[3 * k], x[3 * k + 1], x[3 * k + 2]];
            let d = segment_distance(&at(0), &at(1), &at(2), &at(3), floor);
            self.energy_of_gap(d - contact)
        };
        let (energy, gradient, hessian) = hessian(energy_of, &x);
        Some(PairContact {
            segments: (i, j),
            gap,
            energy,
            gradient,
            hessian,
        })
    }

    /// Every interacting pair of `segments` (broad phase within the cutoff).
    pub fn contacts(&self, segments: &[ContactSegment]) -> Vec<PairContact> {
        broad_phase::candidate_pairs(segments, self.cutoff())
            .into_iter()
            .filter_map(|(i, j)| self.pair(segments, i, j))
            .collect()
    }
}

/// The surface gap (m) between edges `a` and `b`: the distance of their centre lines minus
/// both radii (negative: overlap).
pub fn surface_gap(a: &ContactSegment, b: &ContactSegment) -> f64 {
    let d = segment_distance(
        &point(&a.start),
        &point(&a.end),
        &point(&b.start),
        &point(&b.end),
        0.0,
    );
    d - a.radius - b.radius
}

/// The smallest surface gap (m) between edges of different rods (negative: overlap), by
/// checking every pair (an output, not the solver's broad phase); `None` for a single rod.
pub fn min_gap_between_rods(segments: &[ContactSegment]) -> Option<f64> {
    let mut smallest: Option<f64> = None;
    for (i, a) in segments.iter().enumerate() {
        for b in segments[i + 1..].iter().filter(|b| b.rod != a.rod) {
            let gap = surface_gap(a, b);
            smallest = Some(smallest.map_or(gap, |g| g.min(gap)));
        }
    }
    smallest
}
