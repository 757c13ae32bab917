//! The regularized Stokeslet of a point force, free and above a no-slip plane wall.
//!
//! Free space (Cortez, Fauci & Medovikov 2005, the blob `15 eps^4 / (8 pi (r^2 +
//! eps^2)^(7/2))` of the segment kernel): `8 pi mu u(x) = S(x - x0) f`,
//! `S(r) = ((r^2 + 2 eps^2) I + r r^T) / (r^2 + eps^2)^(3/2)`.
//!
//! Above a plane wall (Ainley, Durkin, Embid, Boindala & Cortez 2008, J. Comput. Phys. 227,
//! 4600, with the sign correction of Smith 2009, Proc. R. Soc. A 465, 3605): in a frame
//! where the wall is `x3 = 0`, the force at `x0 = (x01, x02, h)`, its image point
//! `x0* = (x01, x02, -h)`, `R = x - x0*`, `D = diag(1, 1, -1)`, `d = |R|^2 + eps^2`,
//!
//! ```text
//! 8 pi mu u_i = [S(x - x0) - S(R)]_ij f_j
//!   - 2 h^2 D_ij 3 eps^2 / d^(5/2)                                       (blob)
//!   + 2 h^2 [D_ij / d^(3/2) - 3 R_i R_j D_jj / d^(5/2)]                  (source dipole)
//!   + 2 h [d_i3 R_j D_jj (|R|^2 + 4 eps^2) / d^(5/2) - D_ij R_3 / d^(3/2)
//!          + d_j3 R_i / d^(3/2) + 3 R_3 R_i R_j D_jj / d^(5/2)]           (Stokes dipole)
//!   - 6 h eps^2 [d_i3 R_j - d_ij R_3] / d^(5/2)                          (rotlet difference)
//! ```
//!
//! (`d_ij` the Kronecker delta, the bracket terms multiplying `f_j`). On the wall `u = 0`
//! exactly for every `eps` (tested to rounding). [`Wall::image_kernel`] is the whole
//! expression less the free `S(x - x0)`, rotated to the wall's frame.

use crate::geometry::axis_rotation;
use crate::{FlagellaError, Mat3, Result, Vec3};
use nalgebra::Rotation3;

/// The free-space regularized Stokeslet `S(r)` (`8 pi mu u = S f`).
#[inline]
pub fn stokeslet(r: &Vec3, epsilon: f64) -> Mat3 {
    let r2 = r.norm_squared();
    let e2 = epsilon * epsilon;
    let inv3 = 1.0 / (r2 + e2).powf(1.5);
    Mat3::from_diagonal_element((r2 + 2.0 * e2) * inv3) + r * r.transpose() * inv3
}

/// A no-slip plane wall; the fluid is on the side `normal` points to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// A point of the wall (m).
    pub point: Vec3,
    /// Unit normal into the fluid.
    pub normal: Vec3,
    /// Global to wall frame (`normal` onto `e_z`).
    to_local: Rotation3<f64>,
}

impl Wall {
    /// The wall through `point` with normal `normal` (normalised); `field` names the config
    /// table in errors.
    pub fn new(point: Vec3, normal: Vec3, field: &str) -> Result<Self> {
        crate::limits::require_point(&format!("{field}.point"), &point)?;
        let length = normal.norm();
        if !(length.is_finite() && length > 0.0) {
            return Err(FlagellaError::invalid(
                format!("{field}.normal"),
                format!("{:?}", normal.as_slice()),
                "a finite non-zero vector (pointing into the fluid)",
            ));
        }
        let normal = normal / length;
        Ok(Wall {
            point,
            normal,
            to_local: axis_rotation(&normal).inverse(),
        })
    }

    /// The same wall in another frame, `x' = frame * x` (e.g. the inertial wall in the body
    /// frame of a moving robot).
    pub fn transformed(&self, frame: &nalgebra::Isometry3<f64>) -> Result<Wall> {
        Wall::new(
            frame.transform_point(&self.point.into()).coords,
            frame.rotation * self.normal,
            "wall",
        )
    }

    /// Signed distance of `x` from the wall, positive in the fluid (m).
    pub fn height(&self, x: &Vec3) -> f64 {
        (x - self.point).dot(&self.normal)
    }

    /// The mirror image of `x` in the wall.
    pub fn mirror(&self, x: &Vec3) -> Vec3 {
        x - 2.0 * self.height(x) * self.normal
    }

    /// The image part of the regularized Blakelet: `8 pi mu u(target)` per unit force at
    /// `source` is `stokeslet(target - source) + image_kernel(target, source)`.
    pub fn image_kernel(&self, target: &Vec3, source: &Vec3, epsilon: f64) -> Mat3 {
        let x = self.to_local * (target - self.point);
        let x0 = self.to_local * (source - self.point);
        let local = image_local(&x, &x0, epsilon);
        let q = self.to_local.matrix();
        q.transpose() * local * q
    }
}

/// The image system in the wall frame (wall `x3 = 0`), see the module documentation.
fn image_local(x: &Vec3, x0: &Vec3, epsilon: f64) -> Mat3 {
    let h = x0.z;
    let r = Vec3::new(x.x - x0.x, x.y - x0.y, x.z + h);
    let e2 = epsilon * epsilon;
    let r2 = r.norm_squared();
    let d = r2 + e2;
    let inv3 = 1.0 / d.powf(1.5);
    let inv5 = inv3 / d;
    let delta = [1.0, 1.0, -1.0];
    let kron = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
    Mat3::from_fn(|i, j| {
        let dij = kron(i, j) * delta[i];
        let rr = r[i] * r[j] * delta[j];
        let stokeslet_image = -(kron(i, j) * (r2 + 2.0 * e2) + r[i] * r[j]) * inv3;
        let blob = -2.0 * h * h * dij * 3.0 * e2 * inv5;
        let source_dipole = 2.0 * h * h * (dij * inv3 - 3.0 * rr * inv5);
        let stokes_dipole = 2.0
            * h
            * (kron(i, 2) * r[j] * delta[j] * (r2 + 4.0 * e2) * inv5 - dij * r.z * inv3
                + kron(j, 2) * r[i] * inv3
                + 3.0 * r.z * rr * inv5);
        let rotlet = -6.0 * h * e2 * (kron(i, 2) * r[j] - kron(i, j) * r.z) * inv5;
        stokeslet_image + blob + source_dipole + stokes_dipole + rotlet
    })
}
