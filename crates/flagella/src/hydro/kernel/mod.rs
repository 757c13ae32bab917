//! The regularized Stokeslet segment kernel (Cortez 2018; docs/model.md section 2).
//!
//! For a target `x_m` and a segment from `x_k` to `x_{k+1}` carrying a force density that
//! varies linearly from `f_k` to `f_{k+1}`, the velocity induced at `x_m` is
//! `8 pi mu u(x_m) = A1 f_k + A2 f_{k+1}` with
//!
//! ```text
//! A1 = L int_0^1 (1 - a) S(x_a) da,   A2 = L int_0^1 a S(x_a) da,
//! S(x) = (1/R + eps^2/R^3) I + x x^T / R^3,   R = sqrt(|x|^2 + eps^2),
//! x_a = x0 + a v,   v = x_k - x_{k+1},   L = |v|,   x0 = x_m - x_k,
//! ```
//!
//! the regularized Stokeslet of the blob `15 eps^4 / (8 pi (r^2 + eps^2)^(7/2))`.
//!
//! Near the segment the integrals `T_nm = int a^n R^-m da` are evaluated in closed form by
//! the recursions of docs/model.md section 2, with the cancellation-free form
//! `L R + x_a.v = (L^2 eps^2 + |x_a x v|^2) / (L R - x_a.v)` where `x_a.v < 0` (points
//! collinear with the segment beyond its end node `x_{k+1}`). Far from the segment (distance to the
//! midpoint above [`FAR_FIELD_RATIO`] segment lengths) the recursions lose digits to
//! cancellation while the integrand is smooth, so Gauss-Legendre rules are used: an
//! `n`-point rule errs by about `(4 D/L)^-2n` (Bernstein-ellipse bound), so 6 points beyond
//! 5 segment lengths (`< 3e-16`), 4 beyond 12 (`< 4e-14`) and 3 beyond 40 (`< 6e-14`).

pub mod batch;
mod lanes;

use crate::{Mat3, Vec3};

/// Targets farther than this many segment lengths from the segment midpoint use the
/// Gauss-Legendre far-field rule.
pub const FAR_FIELD_RATIO: f64 = 5.0;

/// The two 3x3 blocks of one segment acting on one target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentKernel {
    /// Block multiplying the force density at the segment's first node.
    pub a1: Mat3,
    /// Block multiplying the force density at the segment's second node.
    pub a2: Mat3,
}

/// Beyond this many segment lengths the 4-point rule is used.
pub const FAR_FIELD_RATIO_4: f64 = 12.0;
/// Beyond this many segment lengths the 3-point rule is used.
pub const FAR_FIELD_RATIO_3: f64 = 40.0;

/// Nodes and weights of 3-point Gauss-Legendre quadrature mapped to `[0, 1]`.
pub(crate) const GAUSS_3: [(f64, f64); 3] = {
    const X: f64 = 0.774_596_669_241_483_4;
    [
        (0.5 - 0.5 * X, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + 0.5 * X, 5.0 / 18.0),
    ]
};

/// Nodes and weights of 4-point Gauss-Legendre quadrature mapped to `[0, 1]`.
pub(crate) const GAUSS_4: [(f64, f64); 4] = {
    const X: [f64; 2] = [0.339_981_043_584_856_3, 0.861_136_311_594_052_6];
    const W: [f64; 2] = [0.652_145_154_862_546_1, 0.347_854_845_137_453_9];
    [
        (0.5 - 0.5 * X[1], 0.5 * W[1]),
        (0.5 - 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[1], 0.5 * W[1]),
    ]
};

/// Nodes and weights of 6-point Gauss-Legendre quadrature mapped to `[0, 1]`.
pub(crate) const GAUSS_6: [(f64, f64); 6] = {
    const X: [f64; 3] = [
        0.238_619_186_083_196_9,
        0.661_209_386_466_264_5,
        0.932_469_514_203_152,
    ];
    const W: [f64; 3] = [
        0.467_913_934_572_691_05,
        0.360_761_573_048_138_6,
        0.171_324_492_379_170_35,
    ];
    [
        (0.5 - 0.5 * X[2], 0.5 * W[2]),
        (0.5 - 0.5 * X[1], 0.5 * W[1]),
        (0.5 - 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[0], 0.5 * W[0]),
        (0.5 + 0.5 * X[1], 0.5 * W[1]),
        (0.5 + 0.5 * X[2], 0.5 * W[2]),
    ]
};

/// The RSS blocks `A1, A2` of the segment `start -> end` with regularization `epsilon` acting
/// on `target` (all in metres; the blocks have units of metres over metres, i.e. none,
/// times length: `8 pi mu u = A1 f_k + A2 f_{k+1}` with `f` in N/m).
#[inline]
pub fn segment_kernel(target: &Vec3, start: &Vec3, end: &Vec3, epsilon: f64) -> SegmentKernel {
    let v = start - end;
    let length_sq = v.norm_squared();
    let distance_sq = (target - 0.5 * (start + end)).norm_squared();
    if distance_sq > FAR_FIELD_RATIO_3 * FAR_FIELD_RATIO_3 * length_sq {
        segment_kernel_gauss(target, start, &v, epsilon, &GAUSS_3)
    } else if distance_sq > FAR_FIELD_RATIO_4 * FAR_FIELD_RATIO_4 * length_sq {
        segment_kernel_gauss(target, start, &v, epsilon, &GAUSS_4)
    } else if distance_sq > FAR_FIELD_RATIO * FAR_FIELD_RATIO * length_sq {
        segment_kernel_gauss(target, start, &v, epsilon, &GAUSS_6)
    } else {
        segment_kernel_analytic(target, start, &v, epsilon)
    }
}

/// `L R + x.v` without cancellation (docs/model.md section 2).
#[inline]
fn log_argument(x: &Vec3, v: &Vec3, length: f64, big_r: f64, x_dot_v: f64, eps_sq: f64) -> f64 {
    if x_dot_v >= 0.0 {
        length * big_r + x_dot_v
    } else {
        (length * length * eps_sq + x.cross(v).norm_squared()) / (length * big_r - x_dot_v)
    }
}

/// Closed-form evaluation by the `T_nm` recursions; `v = start - end`.
#[inline]
pub fn segment_kernel_analytic(target: &Vec3, start: &Vec3, v: &Vec3, epsilon: f64) -> SegmentKernel {
    let eps_sq = epsilon * epsilon;
    let length_sq = v.norm_squared();
    let length = length_sq.sqrt();
    let x0 = target - start;
    let x1 = x0 + v;
    let x0_dot_v = x0.dot(v);
    let x1_dot_v = x1.dot(v);
    let r0 = (x0.norm_squared() + eps_sq).sqrt();
    let r1 = (x1.norm_squared() + eps_sq).sqrt();
    let q0 = log_argument(&x0, v, length, r0, x0_dot_v, eps_sq);
    let q1 = log_argument(&x1, v, length, r1, x1_dot_v, eps_sq);
    // [R]: r1 - r0 = (r1^2 - r0^2)/(r1 + r0) with r1^2 - r0^2 = 2 x0.v + L^2 exactly.
    let delta_r = (2.0 * x0_dot_v + length_sq) / (r0 + r1);
    let inv_r0 = 1.0 / r0;
    let inv_r1 = 1.0 / r1;
    let t01 = (q1 / q0).ln() / length;
    let t03 = -(1.0 / (r1 * q1) - 1.0 / (r0 * q0));
    let t11 = (delta_r - x0_dot_v * t01) / length_sq;
    let t13 = (-(inv_r1 - inv_r0) - x0_dot_v * t03) / length_sq;
    let t23 = (-inv_r1 + t01 - x0_dot_v * t13) / length_sq;
    let t33 = (-inv_r1 + 2.0 * t11 - x0_dot_v * t23) / length_sq;
    let x0x0 = x0 * x0.transpose();
    let x0v = x0 * v.transpose();
    let sym = x0v + x0v.transpose();
    let vv = v * v.transpose();
    let identity = Mat3::identity();
    let a2 = length * ((t11 + eps_sq * t13) * identity + t13 * x0x0 + t23 * sym + t33 * vv);
    let a_full = length * ((t01 + eps_sq * t03) * identity + t03 * x0x0 + t13 * sym + t23 * vv);
    SegmentKernel { a1: a_full - a2, a2 }
}

/// Far-field evaluation by 6-point Gauss-Legendre quadrature; `v = start - end`.
#[inline]
pub fn segment_kernel_far(target: &Vec3, start: &Vec3, v: &Vec3, epsilon: f64) -> SegmentKernel {
    segment_kernel_gauss(target, start, v, epsilon, &GAUSS_6)
}

/// Gauss-Legendre evaluation with the given nodes and weights on `[0, 1]`.
#[inline]
fn segment_kernel_gauss(
    target: &Vec3,
    start: &Vec3,
    v: &Vec3,
    epsilon: f64,
    rule: &[(f64, f64)],
) -> SegmentKernel {
    let eps_sq = epsilon * epsilon;
    let length = v.norm();
    let x0 = target - start;
    let mut a1 = Mat3::zeros();
    let mut a2 = Mat3::zeros();
    for &(a, w) in rule.iter() {
        let x = x0 + a * v;
        let r_sq = x.norm_squared() + eps_sq;
        let inv_r = 1.0 / r_sq.sqrt();
        let inv_r3 = inv_r / r_sq;
        let stokeslet = Mat3::from_diagonal_element(inv_r + eps_sq * inv_r3) + (x * x.transpose()) * inv_r3;
        a1 += stokeslet * (w * (1.0 - a));
        a2 += stokeslet * (w * a);
    }
    SegmentKernel {
        a1: a1 * length,
        a2: a2 * length,
    }
}

/// The regularized Stokeslet `S(x)` itself (units 1/m): `8 pi mu u = S f` for a point force.
pub fn regularized_stokeslet(x: &Vec3, epsilon: f64) -> Mat3 {
    let eps_sq = epsilon * epsilon;
    let r_sq = x.norm_squared() + eps_sq;
    let inv_r = 1.0 / r_sq.sqrt();
    let inv_r3 = inv_r / r_sq;
    Mat3::from_diagonal_element(inv_r + eps_sq * inv_r3) + (x * x.transpose()) * inv_r3
}
