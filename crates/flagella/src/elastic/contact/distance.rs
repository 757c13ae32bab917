//! The distance between two straight segments (the centre-lines of two rod edges), generic
//! over the number type so that one routine gives the value (`f64`) and its exact gradient
//! and Hessian (second-order dual numbers, `num-dual`).
//!
//! The closest points `p(s) = p0 + s (p1 - p0)`, `q(t) = q0 + t (q1 - q0)`, `s, t in [0, 1]`,
//! follow the clamped normal equations of Ericson ("Real-Time Collision Detection", 2005,
//! section 5.1.9; the same case split as Lumelsky 1985): the unconstrained `s` from
//! `(b f - c e) / (a e - b^2)`, clamped, then `t = (b s + f) / e`, and if `t` leaves `[0, 1]`
//! it is clamped and `s` recomputed. Which case applies is decided on the real parts; inside
//! one case every step is a smooth expression, so dual numbers carry the exact derivatives
//! of that case. Near-parallel edges (`a e - b^2 <= PARALLEL a e`) take `s = 0` as in the
//! reference algorithm: there the distance is still continuous, its Hessian is not.

use num_dual::DualNum;

/// A point or direction in any number type.
pub type Point<T> = [T; 3];

/// Relative threshold on `a e - b^2` (the squared sine of the angle between the edges) below
/// which two edges count as parallel.
pub const PARALLEL: f64 = 1e-12;

fn sub<T: DualNum<Primitive = f64> + Copy>(a: &Point<T>, b: &Point<T>) -> Point<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot<T: DualNum<Primitive = f64> + Copy>(a: &Point<T>, b: &Point<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `x` clamped to `[0, 1]`, the case chosen on the real part.
fn unit_clamp<T: DualNum<Primitive = f64> + Copy>(x: T) -> T {
    if x.re() < 0.0 {
        T::zero()
    } else if x.re() > 1.0 {
        T::one()
    } else {
        x
    }
}

/// The closest-point parameters `(s, t)` of the segments `p0 p1` and `q0 q1`.
pub fn closest_parameters<T: DualNum<Primitive = f64> + Copy>(
    p0: &Point<T>,
    p1: &Point<T>,
    q0: &Point<T>,
    q1: &Point<T>,
) -> (T, T) {
    let d1 = sub(p1, p0);
    let d2 = sub(q1, q0);
    let r = sub(p0, q0);
    let (a, e, f) = (dot(&d1, &d1), dot(&d2, &d2), dot(&d2, &r));
    let (b, c) = (dot(&d1, &d2), dot(&d1, &r));
    let denominator = a * e - b * b;
    let mut s = if denominator.re() > PARALLEL * a.re() * e.re() {
        unit_clamp((b * f - c * e) / denominator)
    } else {
        T::zero()
    };
    let mut t = (b * s + f) / e;
    if t.re() < 0.0 {
        t = T::zero();
        s = unit_clamp(-c / a);
    } else if t.re() > 1.0 {
        t = T::one();
        s = unit_clamp((b - c) / a);
    }
    (s, t)
}

/// The distance between the segments `p0 p1` and `q0 q1` (m), never below `floor` (a tiny
/// length that keeps the derivatives finite when the centre-lines cross).
pub fn segment_distance<T: DualNum<Primitive = f64> + Copy>(
    p0: &Point<T>,
    p1: &Point<T>,
    q0: &Point<T>,
    q1: &Point<T>,
    floor: f64,
) -> T {
    let (s, t) = closest_parameters(p0, p1, q0, q1);
    let on_p = |k: usize| p0[k] + (p1[k] - p0[k]) * s;
    let on_q = |k: usize| q0[k] + (q1[k] - q0[k]) * t;
    let gap: Point<T> = [on_p(0) - on_q(0), on_p(1) - on_q(1), on_p(2) - on_q(2)];
    (dot(&gap, &gap) + floor * floor).sqrt()
}
