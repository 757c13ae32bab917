//! The contact energy of several rods in the unknowns of the implicit step: the penalty of
//! [`super::ContactModel`] summed over every candidate pair of edges (between rods, and
//! within one rod for edges far enough apart along it, [`super::broad_phase::may_touch`]),
//! with its gradient per rod and its Hessian as stacked `(row, column, value)` entries.
//!
//! Edge `j` of rod `r` runs from node `x_j` (unknowns `4 j .. 4 j + 2` of the rod) to
//! `x_{j+1}` (unknowns `4 j + 4 .. 4 j + 6`); the pair energy `E(g(x_a0, x_a1, x_b0, x_b1))`
//! depends on those twelve node coordinates only (not on the edge angles), so
//!
//! `E_c(q) = sum_pairs E(g)`, `grad E_c` and `H_c` scatter the twelve-entry gradient and the
//! 12 x 12 Hessian of each pair ([`super::PairContact`]) onto those unknowns.
//!
//! The broad phase ([`super::broad_phase::candidate_pairs`], reach: the energy's cutoff
//! `CUTOFF_WIDTHS w`) is redone at every evaluation, i.e. at every Newton iterate, so a pair
//! that comes within reach during the iteration is never missed.
//!
//! With a head ([`super::head::HeadObstacle`]) every free node's penalty against it joins
//! `E_c`; its 3 x 3 Hessian stays within the node's own unknowns (`rod_hessian`, banded), and
//! the head's reaction (force, and torque about the lab origin) is kept per rod.

use super::head::HeadObstacle;
use super::{ContactModel, ContactSegment};
use crate::elastic::rod::{node, ElasticRod};
use crate::Vec3;

/// The contact terms of stacked rods at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactTerms {
    /// `E_c` (J).
    pub energy: f64,
    /// `grad E_c` per rod (N at node components, 0 at edge angles), each `dof` long.
    pub gradient: Vec<Vec<f64>>,
    /// `H_c` (N/m) of the rod-rod pairs as `(stacked row, stacked column, value)`,
    /// duplicates to be summed.
    pub hessian: Vec<(usize, usize, f64)>,
    /// `H_c` (N/m) of the rod-head terms per rod as `(row, column, value)` of that rod's
    /// unknowns (within one node: inside the rod's band).
    pub rod_hessian: Vec<Vec<(usize, usize, f64)>>,
    /// The smallest surface gap among the interacting pairs (m), `None` without any.
    pub min_gap: Option<f64>,
    /// The head's reaction to each rod's contact: force (N) and torque about the lab
    /// origin (N m), lab frame.
    pub head_load: Vec<(Vec3, Vec3)>,
    /// The smallest rod-head gap among the interacting nodes (m), `None` without any.
    pub min_head_gap: Option<f64>,
}

/// The head the rods may touch and, per rod, which unknowns the constraints fix (nodes
/// with all three coordinates fixed, the clamp's, are left out).
#[derive(Debug, Clone, Copy)]
pub struct HeadContact<'a> {
    /// The head at its pose over the step.
    pub obstacle: &'a HeadObstacle,
    /// `fixed[r][k]`: unknown `k` of rod `r` is prescribed.
    pub fixed: &'a [&'a [bool]],
}

/// The edges of `rods` at unknowns `q[r]` as contact segments, with `(rod, edge)` of each;
/// the contour coordinate along a rod is its rest length.
pub fn rod_segments(rods: &[&ElasticRod], q: &[&[f64]]) -> (Vec<ContactSegment>, Vec<(usize, usize)>) {
    let mut segments = Vec::new();
    let mut owners = Vec::new();
    for (r, (rod, qr)) in rods.iter().zip(q).enumerate() {
        let mut arc = 0.0;
        for (j, l) in rod.rest_length.iter().enumerate() {
            segments.push(ContactSegment {
                rod: r,
                arc: (arc, arc + l),
                start: node(qr, j),
                end: node(qr, j + 1),
                radius: rod.material.radius,
            });
            owners.push((r, j));
            arc += l;
        }
    }
    (segments, owners)
}

/// `E_c`, its gradient and Hessian for rods `rods` at unknowns `q` whose stacked unknowns
/// start at `offsets[r]`, with the rod-head terms when `head` is given.
pub fn contact_terms(
    model: &ContactModel,
    rods: &[&ElasticRod],
    q: &[Vec<f64>],
    offsets: &[usize],
    head: Option<HeadContact>,
) -> ContactTerms {
    let views: Vec<&[f64]> = q.iter().map(|v| v.as_slice()).collect();
    let (segments, owners) = rod_segments(rods, &views);
    let mut terms = ContactTerms {
        energy: 0.0,
        gradient: rods.iter().map(|r| vec![0.0; r.dof()]).collect(),
        hessian: Vec::new(),
        rod_hessian: vec![Vec::new(); rods.len()],
        min_gap: None,
        head_load: vec![(Vec3::zeros(), Vec3::zeros()); rods.len()],
        min_head_gap: None,
    };
    for pair in model.contacts(&segments) {
        let (a, b) = (owners[pair.segments.0], owners[pair.segments.1]);
        // (rod, local unknown) of each of the twelve coordinates.
        let nodes = [(a.0, a.1), (a.0, a.1 + 1), (b.0, b.1), (b.0, b.1 + 1)];
        let at = |k: usize| {
            let (rod, i) = nodes[k / 3];
            (rod, 4 * i + k % 3)
        };
        terms.energy += pair.energy;
        terms.min_gap = Some(terms.min_gap.map_or(pair.gap, |g: f64| g.min(pair.gap)));
        for k in 0..12 {
            let (rk, lk) = at(k);
            terms.gradient[rk][lk] += pair.gradient[k];
            for l in 0..12 {
                let (rl, ll) = at(l);
                let value = pair.hessian[(k, l)];
                if value != 0.0 {
                    terms.hessian.push((offsets[rk] + lk, offsets[rl] + ll, value));
                }
            }
        }
    }
    if let Some(head) = head {
        add_head_terms(&mut terms, model, rods, q, head);
    }
    terms
}

/// Adds every free node's penalty against the head to `terms`.
fn add_head_terms(
    terms: &mut ContactTerms,
    model: &ContactModel,
    rods: &[&ElasticRod],
    q: &[Vec<f64>],
    head: HeadContact,
) {
    for (r, (rod, qr)) in rods.iter().zip(q).enumerate() {
        let held = |i: usize| (0..3).all(|c| head.fixed[r][4 * i + c]);
        for i in (0..=rod.rest_length.len()).filter(|&i| !held(i)) {
            let x = node(qr, i);
            let Some(c) = head.obstacle.node(model, &x, rod.material.radius) else {
                continue;
            };
            terms.energy += c.energy;
            terms.min_head_gap = Some(terms.min_head_gap.map_or(c.gap, |g: f64| g.min(c.gap)));
            for a in 0..3 {
                terms.gradient[r][4 * i + a] += c.gradient[a];
                for b in 0..3 {
                    terms.rod_hessian[r].push((4 * i + a, 4 * i + b, c.hessian[(a, b)]));
                }
            }
            let (force, torque) = &mut terms.head_load[r];
            *force += c.gradient;
            *torque += x.cross(&c.gradient);
        }
    }
}

/// The smallest surface gap (m) between two different rods at unknowns `q` (all edge pairs;
/// negative: overlap), `None` for a single rod.
pub fn min_gap_between(rods: &[&ElasticRod], q: &[&[f64]]) -> Option<f64> {
    super::min_gap_between_rods(&rod_segments(rods, q).0)
}
