//! The closed-form RSS blocks `A1 = L int (1-a) S da`, `A2 = L int a S da` (docs/model.md
//! section 2) equal an independent adaptive Gauss-Kronrod quadrature of the same integral of
//! the regularized Stokeslet to 1e-10 relative, for targets far from the segment, near it, on
//! it, and collinear with it beyond either end (where the naive `L R + x.v` cancels).

use crate::common;

use flagella::hydro::kernel::{
    regularized_stokeslet, segment_kernel, segment_kernel_analytic, segment_kernel_far,
};
use flagella::{Mat3, Vec3};

fn quadrature_blocks(target: &Vec3, start: &Vec3, end: &Vec3, eps: f64) -> (Mat3, Mat3) {
    let length = (end - start).norm();
    let integrand = |a: f64| {
        let y = start + a * (end - start);
        let s = regularized_stokeslet(&(target - y), eps);
        let mut out = [0.0; 18];
        for i in 0..3 {
            for j in 0..3 {
                out[3 * i + j] = (1.0 - a) * s[(i, j)] * length;
                out[9 + 3 * i + j] = a * s[(i, j)] * length;
            }
        }
        out
    };
    // Split at the point of the segment closest to the target so the peak sits on a node.
    let d = end - start;
    let a_star = ((target - start).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    let mut breaks = vec![0.0, a_star, 1.0];
    breaks.dedup();
    let mut total = [0.0; 18];
    for w in breaks.windows(2) {
        if w[1] > w[0] {
            let part = common::adaptive_integral(&integrand, w[0], w[1], 1e-14, 40);
            for j in 0..18 {
                total[j] += part[j];
            }
        }
    }
    let a1 = Mat3::from_fn(|i, j| total[3 * i + j]);
    let a2 = Mat3::from_fn(|i, j| total[9 + 3 * i + j]);
    (a1, a2)
}

fn relative_error(got: &Mat3, want: &Mat3) -> f64 {
    (got - want).norm() / want.norm()
}

fn check(target: Vec3, eps: f64, label: &str) -> f64 {
    let start = Vec3::new(0.1e-3, -0.2e-3, 0.3e-3);
    let end = Vec3::new(3.1e-3, 1.8e-3, 2.3e-3); // length ~ 3.74 mm
    let kernel = segment_kernel(&target, &start, &end, eps);
    let (a1, a2) = quadrature_blocks(&target, &start, &end, eps);
    let e1 = relative_error(&kernel.a1, &a1);
    let e2 = relative_error(&kernel.a2, &a2);
    assert!(
        e1 < 1e-10 && e2 < 1e-10,
        "{label}: A1 error {e1:.2e}, A2 error {e2:.2e}"
    );
    e1.max(e2)
}

#[test]
fn far_targets() {
    for scale in [6.0, 20.0, 100.0, 1000.0] {
        let t = Vec3::new(1.0, 2.0, -0.5).normalize() * 3.74e-3 * scale;
        check(t, 1.6e-3, &format!("far x{scale}"));
    }
}

#[test]
fn near_targets() {
    for (offset, eps) in [(0.5e-3, 1.6e-3), (2e-3, 0.2e-3), (5e-3, 1.6e-3), (10e-3, 0.05e-3)] {
        let t = Vec3::new(1.6e-3, 0.8e-3, 1.3e-3) + Vec3::new(0.3, -0.5, 0.2).normalize() * offset;
        check(t, eps, &format!("near {offset}"));
    }
}

#[test]
fn targets_on_the_segment() {
    let start = Vec3::new(0.1e-3, -0.2e-3, 0.3e-3);
    let end = Vec3::new(3.1e-3, 1.8e-3, 2.3e-3);
    for a in [0.0, 0.25, 0.5, 1.0] {
        for eps in [1.6e-3, 0.3e-3] {
            check(start + a * (end - start), eps, &format!("on a={a} eps={eps}"));
        }
    }
}

#[test]
fn collinear_beyond_either_end() {
    let start = Vec3::new(0.1e-3, -0.2e-3, 0.3e-3);
    let end = Vec3::new(3.1e-3, 1.8e-3, 2.3e-3);
    let d = end - start;
    for a in [-30.0, -3.0, -1.0, -0.01, 1.01, 2.0, 4.0, 40.0] {
        for eps in [1.6e-3, 0.05e-3] {
            check(start + a * d, eps, &format!("collinear a={a} eps={eps}"));
        }
    }
}

#[test]
fn near_and_far_branches_agree_at_the_switch() {
    // Both evaluations are valid where the switch happens: they must agree tightly there.
    let start = Vec3::new(0.0, 0.0, 0.0);
    let end = Vec3::new(5e-3, 0.0, 0.0);
    let v = start - end;
    for dir in [
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.3).normalize(),
        Vec3::new(1.0, 0.0, 0.0),
    ] {
        let t = Vec3::new(2.5e-3, 0.0, 0.0) + dir * 5.0 * 5e-3;
        let near = segment_kernel_analytic(&t, &start, &v, 1.6e-3);
        let far = segment_kernel_far(&t, &start, &v, 1.6e-3);
        assert!(relative_error(&near.a1, &far.a1) < 1e-12);
        assert!(relative_error(&near.a2, &far.a2) < 1e-12);
    }
}
