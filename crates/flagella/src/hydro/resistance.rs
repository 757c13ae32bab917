//! The grand resistance (propulsion) matrix of a rigid set of filaments.
//!
//! For a rigid motion with velocity `U` of the reference point `c` and angular velocity
//! `Omega`, the hydrodynamic force and torque (about `c`) on the body are
//! `[F; T] = -K [U; Omega]`, `K = [[A, B], [B^T, D]]` in the classical notation (Purcell
//! 1997): column `i` of `K` is the force and torque exerted on the fluid by the unit motion
//! `e_i`. For an axial helix `A_zz = F/U` is the drag, `B_zz = F/Omega` the thrust
//! coefficient and `D_zz = T/Omega` the torque coefficient. Reciprocity makes the exact `K`
//! symmetric; a discretisation is symmetric only up to its error.

use super::system::HydroSystem;
use crate::{Mat6, Vec3};
use serde::Serialize;

/// A resistance matrix with the point it refers to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResistanceMatrix {
    /// `K` (SI: N s/m, N s, N m s blocks).
    pub matrix: Mat6,
    /// Reference point `c` (m).
    pub reference_point: Vec3,
}

impl ResistanceMatrix {
    /// Relative asymmetry `|K - K^T|_F / |K|_F` after scaling the blocks by a length `ell`
    /// so that all entries share units (`A ell^2`, `B ell`, `D`).
    pub fn relative_asymmetry(&self, length_scale: f64) -> f64 {
        let mut k = self.matrix;
        for i in 0..6 {
            for j in 0..6 {
                let power = (i < 3) as i32 + (j < 3) as i32;
                k[(i, j)] *= length_scale.powi(power);
            }
        }
        (k - k.transpose()).norm() / k.norm()
    }
}

/// The six unit rigid motions `(U, Omega)`: translations along x, y, z, then rotations.
pub fn unit_motions() -> [(Vec3, Vec3); 6] {
    std::array::from_fn(|m| {
        let mut e = [0.0; 6];
        e[m] = 1.0;
        (Vec3::new(e[0], e[1], e[2]), Vec3::new(e[3], e[4], e[5]))
    })
}

/// The 6x6 resistance matrix of every filament of `system`, moving as one rigid body, about
/// `reference_point`.
pub fn resistance_matrix(system: &HydroSystem, reference_point: &Vec3) -> crate::Result<ResistanceMatrix> {
    let motions = unit_motions();
    let velocity_sets: Vec<_> = motions
        .iter()
        .map(|(u, w)| system.rigid_velocities(u, w, reference_point))
        .collect();
    let densities = system.force_densities_multi(&velocity_sets)?;
    let mut matrix = Mat6::zeros();
    for (col, (set, (_, w))) in densities.iter().zip(&motions).enumerate() {
        let (force, torque) = system.totals(set, reference_point, w);
        for r in 0..3 {
            matrix[(r, col)] = force[r];
            matrix[(r + 3, col)] = torque[r];
        }
    }
    Ok(ResistanceMatrix {
        matrix,
        reference_point: *reference_point,
    })
}
