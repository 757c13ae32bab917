//! The SIMD arithmetic of the segment kernel, lane by lane: each lane holds one
//! (target, segment) pair. Shared by the batch over targets (one segment) and the batch over
//! segments (one target) in [`super::batch`]; the rules are those of [`super::segment_kernel`]
//! (docs/model.md section 2).

use super::{FAR_FIELD_RATIO, FAR_FIELD_RATIO_3, FAR_FIELD_RATIO_4, GAUSS_3, GAUSS_4, GAUSS_6};
use crate::Vec3;
use pulp::Simd;

/// Lanes of `f64` in a vector of `S`.
pub(crate) fn lanes<S: Simd>() -> usize {
    core::mem::size_of::<S::f64s>() / core::mem::size_of::<f64>()
}

/// Twelve accumulators: `A1` then `A2`, entries by [`entry`].
pub(crate) type Acc<S> = [<S as Simd>::f64s; 12];

/// The `(row, column)` of each entry index, in [`entry`] order.
const ENTRY_INDICES: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

/// The blocks `A1, A2` of the lanes' (target, segment) pairs, `len` lanes in use: the
/// distance tiers of `segment_kernel`, each rule evaluated only if some lane needs it.
#[inline(always)]
pub(crate) fn lane_blocks<S: Simd>(
    simd: S,
    segment: &Segment<S::f64s>,
    t: &[S::f64s; 3],
    len: usize,
) -> Acc<S> {
    let lanes = lanes::<S>();
    let d = [
        simd.sub_f64s(t[0], segment.mid[0]),
        simd.sub_f64s(t[1], segment.mid[1]),
        simd.sub_f64s(t[2], segment.mid[2]),
    ];
    let d2 = dot(simd, &d, &d);
    let ratio = |r: f64| simd.mul_f64s(simd.splat_f64s(r * r), segment.length_sq);
    let far3 = simd.greater_than_f64s(d2, ratio(FAR_FIELD_RATIO_3));
    let far4 = simd.greater_than_f64s(d2, ratio(FAR_FIELD_RATIO_4));
    let far6 = simd.greater_than_f64s(d2, ratio(FAR_FIELD_RATIO));
    let any = |mask: S::m64s| any_lane(simd, mask, len, lanes);
    // The common case: every lane in one tier, that rule alone and no selects. The masks are
    // tested lazily, in this order: each `any` is a horizontal reduction, and testing all four
    // for every vector made near and mixed vectors 25-35 % slower (measured, kernel/batch_*).
    if !any(simd.not_m64s(far3)) {
        return gauss(simd, segment, t, &GAUSS_3);
    }
    let tier4 = simd.and_m64s(far4, simd.not_m64s(far3));
    let tier6 = simd.and_m64s(far6, simd.not_m64s(far4));
    let near_any = any(simd.not_m64s(far6));
    let far3_any = any(far3);
    if !far3_any && !near_any {
        if !any(tier6) {
            return gauss(simd, segment, t, &GAUSS_4);
        }
        if !any(tier4) {
            return gauss(simd, segment, t, &GAUSS_6);
        }
    }
    if !far3_any && !any(far6) {
        return closed_form(simd, segment, t, lanes);
    }
    let zero: Acc<S> = [simd.splat_f64s(0.0); 12];
    let g3 = if far3_any {
        gauss(simd, segment, t, &GAUSS_3)
    } else {
        zero
    };
    let g4 = if any(tier4) {
        gauss(simd, segment, t, &GAUSS_4)
    } else {
        zero
    };
    let g6 = if any(tier6) {
        gauss(simd, segment, t, &GAUSS_6)
    } else {
        zero
    };
    let near = if near_any {
        closed_form(simd, segment, t, lanes)
    } else {
        zero
    };
    // A plain loop, not `array::from_fn`: a closure passed to a library function is compiled
    // without this function's target features, and the selects would not be inlined.
    let mut out = zero;
    for e in 0..12 {
        out[e] = simd.select_f64s(
            far3,
            g3[e],
            simd.select_f64s(far4, g4[e], simd.select_f64s(far6, g6[e], near[e])),
        );
    }
    out
}

/// Whether any of the first `len` lanes of `mask` is set. (Through a select rather than
/// `first_true_m64s`, which pulp 0.22 computes from the wrong end of AVX-512 bit masks.)
#[inline(always)]
fn any_lane<S: Simd>(simd: S, mask: S::m64s, len: usize, lanes: usize) -> bool {
    let set = simd.select_f64s(mask, simd.splat_f64s(1.0), simd.splat_f64s(0.0));
    if len == lanes {
        simd.reduce_max_f64s(set) > 0.0
    } else {
        let mut values = [0.0f64; 16];
        simd.partial_store_f64s(&mut values[..lanes], set);
        values[..len].iter().any(|&v| v > 0.0)
    }
}

/// Segment data per lane: `v = start - end`.
pub(crate) struct Segment<V> {
    start: [V; 3],
    mid: [V; 3],
    v: [V; 3],
    eps_sq: V,
    length: V,
    length_sq: V,
    inv_length_sq: V,
}

impl<V: Copy> Segment<V> {
    /// One segment in every lane.
    pub(crate) fn splat<S: Simd<f64s = V>>(
        simd: S,
        start: &Vec3,
        mid: &Vec3,
        v: &Vec3,
        epsilon: f64,
    ) -> Self {
        let splat = |p: &Vec3| [simd.splat_f64s(p.x), simd.splat_f64s(p.y), simd.splat_f64s(p.z)];
        let length_sq = v.norm_squared();
        Segment {
            start: splat(start),
            mid: splat(mid),
            v: splat(v),
            eps_sq: simd.splat_f64s(epsilon * epsilon),
            length: simd.splat_f64s(length_sq.sqrt()),
            length_sq: simd.splat_f64s(length_sq),
            inv_length_sq: simd.splat_f64s(1.0 / length_sq),
        }
    }

    /// A segment per lane (`len` lanes in use; the others get a unit segment along `x`
    /// and unit regularization, so nothing is divided by zero).
    pub(crate) fn from_lanes<S: Simd<f64s = V>>(
        simd: S,
        start: [V; 3],
        end: [V; 3],
        epsilon: V,
        len: usize,
    ) -> Self {
        let lanes = lanes::<S>();
        let (start, end, epsilon) = if len < lanes {
            let pad = |value: V, fill: f64| {
                let mut values = [fill; 16];
                simd.partial_store_f64s(&mut values[..len], value);
                simd.partial_load_f64s(&values[..lanes])
            };
            (
                [pad(start[0], 0.0), pad(start[1], 0.0), pad(start[2], 0.0)],
                [pad(end[0], 1.0), pad(end[1], 0.0), pad(end[2], 0.0)],
                pad(epsilon, 1.0),
            )
        } else {
            (start, end, epsilon)
        };
        let half = simd.splat_f64s(0.5);
        let v = [
            simd.sub_f64s(start[0], end[0]),
            simd.sub_f64s(start[1], end[1]),
            simd.sub_f64s(start[2], end[2]),
        ];
        let mid = [
            simd.mul_f64s(half, simd.add_f64s(start[0], end[0])),
            simd.mul_f64s(half, simd.add_f64s(start[1], end[1])),
            simd.mul_f64s(half, simd.add_f64s(start[2], end[2])),
        ];
        let length_sq = dot(simd, &v, &v);
        Segment {
            start,
            mid,
            v,
            eps_sq: simd.mul_f64s(epsilon, epsilon),
            length: simd.sqrt_f64s(length_sq),
            length_sq,
            inv_length_sq: simd.div_f64s(simd.splat_f64s(1.0), length_sq),
        }
    }
}

/// `a . b` of two vectors of 3-vectors.
#[inline(always)]
fn dot<S: Simd>(simd: S, a: &[S::f64s; 3], b: &[S::f64s; 3]) -> S::f64s {
    simd.mul_add_f64s(
        a[0],
        b[0],
        simd.mul_add_f64s(a[1], b[1], simd.mul_f64s(a[2], b[2])),
    )
}

/// `L sum_q w_q ((1 - a_q), a_q) S(x0 + a_q v)` for the lanes' targets `t`.
///
/// The `1 / r_q^2` of the rule's points come from one division (Montgomery's batch
/// inversion: the prefix products of `r_q^2`, one reciprocal, and back-substitution), so a
/// rule of `n` points costs `n` square roots and one division instead of `n` of each; the
/// divider is the kernel's bottleneck. Each `1 / r_q^2` is then within `3 n` rounding
/// errors of the direct quotient (at most 18 ulp, 4e-15 relative, for the 6-point rule).
#[inline(always)]
fn gauss<S: Simd>(simd: S, c: &Segment<S::f64s>, t: &[S::f64s; 3], rule: &[(f64, f64)]) -> Acc<S> {
    const MAX_POINTS: usize = 6;
    debug_assert!(rule.len() <= MAX_POINTS);
    let x0 = [
        simd.sub_f64s(t[0], c.start[0]),
        simd.sub_f64s(t[1], c.start[1]),
        simd.sub_f64s(t[2], c.start[2]),
    ];
    let one = simd.splat_f64s(1.0);
    let zero = simd.splat_f64s(0.0);
    let mut points = [[zero; 3]; MAX_POINTS];
    let mut r_sq = [one; MAX_POINTS];
    // prefix[q] = r_0^2 ... r_(q-1)^2.
    let mut prefix = [one; MAX_POINTS];
    let mut running = one;
    for (q, &(a, _)) in rule.iter().enumerate() {
        let av = simd.splat_f64s(a);
        let x = [
            simd.mul_add_f64s(av, c.v[0], x0[0]),
            simd.mul_add_f64s(av, c.v[1], x0[1]),
            simd.mul_add_f64s(av, c.v[2], x0[2]),
        ];
        r_sq[q] = simd.add_f64s(dot(simd, &x, &x), c.eps_sq);
        points[q] = x;
        prefix[q] = running;
        running = simd.mul_f64s(running, r_sq[q]);
    }
    // inverse = 1 / (r_q^2 ... r_(n-1)^2) while q runs down.
    let mut inverse = simd.div_f64s(one, running);
    let mut inv_r_sq = [one; MAX_POINTS];
    for q in (0..rule.len()).rev() {
        inv_r_sq[q] = simd.mul_f64s(inverse, prefix[q]);
        inverse = simd.mul_f64s(inverse, r_sq[q]);
    }
    let mut acc: Acc<S> = [zero; 12];
    for (q, &(a, w)) in rule.iter().enumerate() {
        let x = &points[q];
        let inv_r = simd.sqrt_f64s(inv_r_sq[q]);
        let inv_r3 = simd.mul_f64s(inv_r, inv_r_sq[q]);
        let diag = simd.mul_add_f64s(c.eps_sq, inv_r3, inv_r);
        let xr = [
            simd.mul_f64s(x[0], inv_r3),
            simd.mul_f64s(x[1], inv_r3),
            simd.mul_f64s(x[2], inv_r3),
        ];
        let s = [
            simd.mul_add_f64s(x[0], xr[0], diag),
            simd.mul_add_f64s(x[1], xr[1], diag),
            simd.mul_add_f64s(x[2], xr[2], diag),
            simd.mul_f64s(x[0], xr[1]),
            simd.mul_f64s(x[0], xr[2]),
            simd.mul_f64s(x[1], xr[2]),
        ];
        let w1 = simd.splat_f64s(w * (1.0 - a));
        let w2 = simd.splat_f64s(w * a);
        for e in 0..6 {
            acc[e] = simd.mul_add_f64s(w1, s[e], acc[e]);
            acc[6 + e] = simd.mul_add_f64s(w2, s[e], acc[6 + e]);
        }
    }
    for value in acc.iter_mut() {
        *value = simd.mul_f64s(*value, c.length);
    }
    acc
}

/// `L R + x.v` without cancellation (docs/model.md section 2): where `x.v < 0` the form
/// `(L^2 eps^2 + |x x v|^2) / (L R - x.v)`.
#[inline(always)]
fn log_argument<S: Simd>(
    simd: S,
    c: &Segment<S::f64s>,
    x: &[S::f64s; 3],
    big_r: S::f64s,
    x_dot_v: S::f64s,
) -> S::f64s {
    let direct = simd.mul_add_f64s(c.length, big_r, x_dot_v);
    let cross = [
        simd.sub_f64s(simd.mul_f64s(x[1], c.v[2]), simd.mul_f64s(x[2], c.v[1])),
        simd.sub_f64s(simd.mul_f64s(x[2], c.v[0]), simd.mul_f64s(x[0], c.v[2])),
        simd.sub_f64s(simd.mul_f64s(x[0], c.v[1]), simd.mul_f64s(x[1], c.v[0])),
    ];
    let numerator = simd.mul_add_f64s(c.length_sq, c.eps_sq, dot(simd, &cross, &cross));
    let denominator = simd.sub_f64s(simd.mul_f64s(c.length, big_r), x_dot_v);
    let stable = simd.div_f64s(numerator, denominator);
    let positive = simd.greater_than_or_equal_f64s(x_dot_v, simd.splat_f64s(0.0));
    simd.select_f64s(positive, direct, stable)
}

/// The closed form of [`super::segment_kernel_analytic`] (the `T_nm` recursions) for the
/// lanes' targets `t`; the logarithm is taken lane by lane with the standard library's `ln`.
#[inline(always)]
fn closed_form<S: Simd>(simd: S, c: &Segment<S::f64s>, t: &[S::f64s; 3], lanes: usize) -> Acc<S> {
    let one = simd.splat_f64s(1.0);
    let two = simd.splat_f64s(2.0);
    let x0 = [
        simd.sub_f64s(t[0], c.start[0]),
        simd.sub_f64s(t[1], c.start[1]),
        simd.sub_f64s(t[2], c.start[2]),
    ];
    let x1 = [
        simd.add_f64s(x0[0], c.v[0]),
        simd.add_f64s(x0[1], c.v[1]),
        simd.add_f64s(x0[2], c.v[2]),
    ];
    let x0_dot_v = dot(simd, &x0, &c.v);
    let x1_dot_v = dot(simd, &x1, &c.v);
    let r0 = simd.sqrt_f64s(simd.add_f64s(dot(simd, &x0, &x0), c.eps_sq));
    let r1 = simd.sqrt_f64s(simd.add_f64s(dot(simd, &x1, &x1), c.eps_sq));
    let q0 = log_argument(simd, c, &x0, r0, x0_dot_v);
    let q1 = log_argument(simd, c, &x1, r1, x1_dot_v);
    // ln(q1 / q0), lane by lane.
    let mut ratio = [0.0f64; 16];
    simd.partial_store_f64s(&mut ratio[..lanes], simd.div_f64s(q1, q0));
    for value in ratio[..lanes].iter_mut() {
        *value = value.ln();
    }
    let log_ratio = simd.partial_load_f64s(&ratio[..lanes]);
    // [R]: r1 - r0 = (2 x0.v + L^2) / (r0 + r1).
    let delta_r = simd.div_f64s(
        simd.mul_add_f64s(two, x0_dot_v, c.length_sq),
        simd.add_f64s(r0, r1),
    );
    let inv_r0 = simd.div_f64s(one, r0);
    let inv_r1 = simd.div_f64s(one, r1);
    let t01 = simd.div_f64s(log_ratio, c.length);
    let t03 = simd.sub_f64s(
        simd.div_f64s(one, simd.mul_f64s(r0, q0)),
        simd.div_f64s(one, simd.mul_f64s(r1, q1)),
    );
    // T = (p - x0.v T') / L^2 for each recursion step.
    let step = |p: S::f64s, previous: S::f64s| {
        simd.mul_f64s(simd.negate_mul_add_f64s(x0_dot_v, previous, p), c.inv_length_sq)
    };
    let t11 = step(delta_r, t01);
    let t13 = step(simd.sub_f64s(inv_r0, inv_r1), t03);
    let t23 = step(simd.sub_f64s(t01, inv_r1), t13);
    let t33 = step(simd.mul_add_f64s(two, t11, simd.neg_f64s(inv_r1)), t23);
    // a2 = L ((t11 + e^2 t13) I + t13 x0 x0^T + t23 (x0 v^T + v x0^T) + t33 v v^T),
    // a_full = L ((t01 + e^2 t03) I + t03 x0 x0^T + t13 (x0 v^T + v x0^T) + t23 v v^T).
    let diag2 = simd.mul_add_f64s(c.eps_sq, t13, t11);
    let diag_full = simd.mul_add_f64s(c.eps_sq, t03, t01);
    let mut acc: Acc<S> = [simd.splat_f64s(0.0); 12];
    for (e, &(i, j)) in ENTRY_INDICES.iter().enumerate() {
        let xx = simd.mul_f64s(x0[i], x0[j]);
        let sym = simd.mul_add_f64s(x0[i], c.v[j], simd.mul_f64s(c.v[i], x0[j]));
        let vv = simd.mul_f64s(c.v[i], c.v[j]);
        let mut a2 = simd.mul_add_f64s(t13, xx, simd.mul_add_f64s(t23, sym, simd.mul_f64s(t33, vv)));
        let mut full = simd.mul_add_f64s(t03, xx, simd.mul_add_f64s(t13, sym, simd.mul_f64s(t23, vv)));
        if i == j {
            a2 = simd.add_f64s(a2, diag2);
            full = simd.add_f64s(full, diag_full);
        }
        let a2 = simd.mul_f64s(c.length, a2);
        let full = simd.mul_f64s(c.length, full);
        acc[e] = simd.sub_f64s(full, a2);
        acc[6 + e] = a2;
    }
    acc
}
