//! Linear-quadratic regulator on the linearised pitch model (beyond the paper).
//!
//! Minimises `int (x' Q x + r u^2) dt` for `x' = A x + b u`; the gain is `K = b' P / r` with
//! `P` the stabilising solution of the continuous algebraic Riccati equation (CARE)
//! `A' P + P A - P b b' P / r + Q = 0`. The state is `[beta - beta_ref, beta']`, optionally
//! augmented with the integral of the pitch error (LQI, for zero steady error under model
//! mismatch and constant disturbances): `A_aug = [[A, 0], [1 0, 0]]`.
//!
//! Solver: the matrix sign function of the Hamiltonian `H = [[A, -b b'/r], [-Q, -A']]`
//! (Roberts 1971; Byers 1987, with determinant scaling); `P` solves
//! `[W12; W22 + I] P = -[W11 + I; W21]`, `W = sign(H)`. It is checked against the closed form
//! of the 2x2 companion-form CARE ([`care_companion_closed_form`]), the Riccati residual and
//! the closed-loop eigenvalues in the tests.

use super::state_space::StateSpace;
use crate::{FlagellaError, Result};
use nalgebra::{DMatrix, DVector, Matrix2};

/// LQR weights.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LqrWeights {
    /// Weight of the pitch error (1/rad^2).
    pub q_pitch: f64,
    /// Weight of the pitch rate (s^2/rad^2).
    pub q_rate: f64,
    /// Weight of the integral of the pitch error (1/(rad^2 s^2)); 0: no integral state.
    pub q_integral: f64,
    /// Weight of the differential spin rate (s^2/rad^2).
    pub r: f64,
}

/// A designed LQR.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// Gain row `K` (rad/s per unit state): `u = u_ff - K x`.
    pub gain: DVector<f64>,
    /// Riccati solution `P`.
    pub riccati: DMatrix<f64>,
    /// Closed-loop eigenvalues `(re, im)` of `A - b K` (1/s).
    pub closed_loop_eigenvalues: Vec<(f64, f64)>,
    /// Frobenius norm of the Riccati residual relative to `||Q||`.
    pub relative_residual: f64,
}

/// The CARE residual `A' P + P A - P G P + Q` with `G = B R^-1 B'`.
pub fn riccati_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> DMatrix<f64> {
    a.transpose() * p + p * a - p * g * p + q
}

/// Stabilising solution of `A' P + P A - P G P + Q = 0` (`G = B R^-1 B'` symmetric
/// positive semi-definite, `Q` symmetric) by the scaled matrix sign function.
pub fn care(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let n = a.nrows();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..200 {
        let inv = z.clone().try_inverse().ok_or_else(|| {
            FlagellaError::non_finite(
                "LQR: the Hamiltonian has eigenvalues on the imaginary axis (not stabilisable)",
            )
        })?;
        let det = z.determinant().abs();
        let c = if det.is_finite() && det > 0.0 {
            det.powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = 0.5 * (c * &z + inv / c);
        let change = (&next - &z).norm();
        z = next;
        if change <= 1e-13 * z.norm() {
            converged = true;
            break;
        }
    }
    if !converged || !z.iter().all(|v| v.is_finite()) {
        return Err(FlagellaError::non_finite(
            "LQR: the matrix sign iteration did not converge",
        ));
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-z.view((n, 0), (n, n))));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| FlagellaError::non_finite(format!("LQR: Riccati solve failed ({e})")))?;
    Ok(0.5 * (&p + p.transpose()))
}

/// Closed form of the CARE for the companion form `A = [[0, 1], [-a0, -a1]]`, `b = [0, b]`,
/// `Q = diag(q1, q2)`, scalar `r` (an independent check of [`care`]):
/// `p12 = (r/b^2)(-a0 + sqrt(a0^2 + b^2 q1 / r))`,
/// `p22 = (r/b^2)(-a1 + sqrt(a1^2 + b^2 (2 p12 + q2) / r))`,
/// `p11 = a0 p22 + a1 p12 + b^2 p12 p22 / r`.
pub fn care_companion_closed_form(a0: f64, a1: f64, b: f64, q1: f64, q2: f64, r: f64) -> Matrix2<f64> {
    let s = r / (b * b);
    let p12 = s * (-a0 + (a0 * a0 + q1 / s).sqrt());
    let p22 = s * (-a1 + (a1 * a1 + (2.0 * p12 + q2) / s).sqrt());
    let p11 = a0 * p22 + a1 * p12 + p12 * p22 / s;
    Matrix2::new(p11, p12, p12, p22)
}

/// The (augmented) system matrices `(A, b)` used by [`design`].
pub fn design_system(model: &StateSpace, integral: bool) -> (DMatrix<f64>, DVector<f64>) {
    let n = if integral { 3 } else { 2 };
    let mut a = DMatrix::zeros(n, n);
    a.view_mut((0, 0), (2, 2)).copy_from(&model.a);
    let mut b = DVector::zeros(n);
    b[1] = model.b_differential.y;
    if integral {
        a[(2, 0)] = 1.0;
    }
    (a, b)
}

/// Designs the LQR for the differential input of `model`.
pub fn design(model: &StateSpace, weights: &LqrWeights) -> Result<Lqr> {
    for (name, v) in [
        ("control.lqr_q[0]", weights.q_pitch),
        ("control.lqr_q[1]", weights.q_rate),
        ("control.lqr_q[2]", weights.q_integral),
    ] {
        crate::error::require_non_negative(name, v)?;
    }
    crate::error::require_positive("control.lqr_r", weights.r)?;
    if weights.q_pitch == 0.0 {
        return Err(FlagellaError::invalid(
            "control.lqr_q[0]",
            0,
            "the pitch weight must be > 0 (the pitch error must be observable in the cost)",
        ));
    }
    let integral = weights.q_integral > 0.0;
    let (a, b) = design_system(model, integral);
    let n = a.nrows();
    let mut q = DMatrix::zeros(n, n);
    q[(0, 0)] = weights.q_pitch;
    q[(1, 1)] = weights.q_rate;
    if integral {
        q[(2, 2)] = weights.q_integral;
    }
    let g = &b * b.transpose() / weights.r;
    let p = care(&a, &g, &q)?;
    let residual = riccati_residual(&a, &g, &q, &p).norm() / q.norm();
    let gain = (b.transpose() * &p / weights.r).transpose();
    let closed = &a - &b * gain.transpose();
    let eig = closed.complex_eigenvalues();
    Ok(Lqr {
        gain,
        riccati: p,
        closed_loop_eigenvalues: eig.iter().map(|c| (c.re, c.im)).collect(),
        relative_residual: residual,
    })
}
