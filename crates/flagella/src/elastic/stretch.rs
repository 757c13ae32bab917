//! Stretching of one edge of a discrete elastic rod: energy, gradient and Hessian.
//!
//! `E_s = EA |e_bar| (|e| / |e_bar| - 1)^2 / 2` for the edge `e = x_{j+1} - x_j` with
//! undeformed length `|e_bar|` (Bergou et al. 2010, section 4.1). With `u = e / |e|`:
//! `dE/de = EA (|e|/|e_bar| - 1) u` and
//! `d^2E/de^2 = EA [u u^T / |e_bar| + (1/|e_bar| - 1/|e|) (I - u u^T)]`;
//! the node derivatives follow from `de/dx_j = -I`, `de/dx_{j+1} = I`.

use crate::{Mat3, Vec3};

/// Energy, `dE/de` and `d^2E/de^2` of an edge `e` of undeformed length `rest` and axial
/// stiffness `ea`.
pub fn stretching(e: &Vec3, rest: f64, ea: f64) -> (f64, Vec3, Mat3) {
    let len = e.norm();
    let u = e / len;
    let strain = len / rest - 1.0;
    let uu = u * u.transpose();
    let hess = ea * (uu / rest + (1.0 / rest - 1.0 / len) * (Mat3::identity() - uu));
    (0.5 * ea * rest * strain * strain, ea * strain * u, hess)
}
