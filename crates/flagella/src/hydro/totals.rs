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

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight rod of length 2 along x from (-1, 0, 0) with a density varying linearly
    /// from `a` at one end to `b` at the other: force `(a + b)`, and about the origin the
    /// torque `int x e_x x f(x) dx`, exact for linear densities at any node count.
    #[test]
    fn totals_are_exact_for_linear_densities() {
        let n = 7;
        let nodes: Vec<Vec3> = (0..=n)
            .map(|i| Vec3::new(-1.0 + 2.0 * i as f64 / n as f64, 0.0, 0.0))
            .collect();
        let rod = Filament::new(nodes.clone(), vec![0.01; n + 1], vec![0.01; n]);
        let (a, b) = (Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 3.0, -1.0));
        let density: Vec<Vec3> = nodes.iter().map(|x| a + (b - a) * (x.x + 1.0) / 2.0).collect();
        let force = total_force(&rod, &density);
        assert!((force - (a + b)).norm() < 1e-14);
        // int_{-1}^{1} x (a + (b - a)(x + 1)/2) dx = (b - a) / 3, so T = e_x x (b - a) / 3.
        let torque = total_torque(&rod, &density, &Vec3::zeros());
        let expected = Vec3::x().cross(&((b - a) / 3.0));
        assert!((torque - expected).norm() < 1e-14, "{torque} vs {expected}");
        // About another point the torque shifts by (origin - point) x F.
        let c = Vec3::new(0.3, -0.2, 0.5);
        let shifted = total_torque(&rod, &density, &c);
        assert!((shifted - (torque - c.cross(&force))).norm() < 1e-14);
    }

    #[test]
    fn rotlet_torque_of_a_rod_spinning_about_its_axis() {
        // 4 pi mu r^2 L Omega for a rod of constant radius spinning about its own axis.
        let nodes: Vec<Vec3> = (0..=4).map(|i| Vec3::new(0.0, 0.0, 0.25 * i as f64)).collect();
        let rod = Filament::new(nodes, vec![0.02; 5], vec![0.02; 4]);
        let t = rotlet_torque(&rod, &Vec3::new(0.0, 0.0, 3.0), 2.0);
        let expected = 4.0 * PI * 2.0 * 0.02f64.powi(2) * 1.0 * 3.0;
        assert!((t.z - expected).abs() < 1e-15 * expected && t.xy().norm() == 0.0);
        // Spin across the axis has no tangential part: no rotlet torque.
        assert_eq!(rotlet_torque(&rod, &Vec3::new(1.0, 0.0, 0.0), 2.0), Vec3::zeros());
    }
}
