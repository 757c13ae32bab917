//! Totals of piecewise-linear force densities, integrated exactly (docs/model.md section 2).
//!
//! With `f` linear on segment `k` of length `L_k`:
//! `F = sum_k (L_k/2)(f_k + f_{k+1})` and, about a point `c`,
//! `T = sum_k (L_k/6)[(2 x_k + x_{k+1} - 3c) x f_k + (x_k + 2 x_{k+1} - 3c) x f_{k+1}]`.
//! These are forces on the fluid; the force on the body is the negative.
//!
//! The rotlet correction adds the torque a filament of radius `r` exerts on the fluid when
//! spinning about its own tangent, `4 pi mu r^2 (Omega . t) t` per unit length, which a
//! centre-line method misses; it is integrated with Simpson's rule on `r^2` (exact for a
//! spheroid, whose `r^2` is quadratic along the axis).

use crate::geometry::Filament;
use crate::Vec3;
use std::f64::consts::PI;

/// Total force on the fluid from the nodal force densities (N).
pub fn total_force(filament: &Filament, density: &[Vec3]) -> Vec3 {
    (0..filament.segment_count())
        .map(|k| 0.5 * filament.segment_length(k) * (density[k] + density[k + 1]))
        .sum()
}

/// Total torque on the fluid about `about` from the nodal force densities (N m).
pub fn total_torque(filament: &Filament, density: &[Vec3], about: &Vec3) -> Vec3 {
    (0..filament.segment_count())
        .map(|k| {
            let xk = filament.nodes[k];
            let xk1 = filament.nodes[k + 1];
            let lever_first = 2.0 * xk + xk1 - 3.0 * about;
            let lever_second = xk + 2.0 * xk1 - 3.0 * about;
            (filament.segment_length(k) / 6.0)
                * (lever_first.cross(&density[k]) + lever_second.cross(&density[k + 1]))
        })
        .sum()
}

/// Rotlet torque on the fluid (N m) of a filament rotating rigidly with `angular_velocity`:
/// `int 4 pi mu r^2 (Omega . t) t ds`.
pub fn rotlet_torque(filament: &Filament, angular_velocity: &Vec3, viscosity: f64) -> Vec3 {
    (0..filament.segment_count())
        .map(|k| {
            let t = filament.segment_tangent(k);
            let r_sq_integral = filament.segment_length(k) / 6.0
                * (filament.node_radius[k].powi(2)
                    + 4.0 * filament.segment_radius[k].powi(2)
                    + filament.node_radius[k + 1].powi(2));
            4.0 * PI * viscosity * r_sq_integral * angular_velocity.dot(&t) * t
        })
        .sum()
}
