//! The four locomotion modes (paper Fig. 4): the sign combinations of `(omega_1, omega_2)` at
//! equal magnitude, each with the period-averaged force and torque on the body and the
//! overdamped rigid motion it produces when free (`D nu = W`, no gravity couple).
//!
//! With the conventions of [`crate::body`] a left turn is a positive rotation about `+y_B`
//! (the pitch `beta` grows), "up" is motion along `+z_B` (towards the flagella tips, which
//! point up at `beta = 0`). The paper's modes: (1) `omega_1 > 0 > omega_2`: left turn;
//! (2) `omega_1 < 0 < omega_2`: right turn; (3) both negative: up; (4) both positive: down.

use super::free::FreeModel;
use super::loads::LoadProvider;
use crate::Result;
use crate::Vec3;
use serde::Serialize;

/// The motion a mode produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Rotation about `+y_B` dominates.
    LeftTurn,
    /// Rotation about `-y_B` dominates.
    RightTurn,
    /// Translation along `+z_B` dominates.
    Up,
    /// Translation along `-z_B` dominates.
    Down,
}

/// One mode's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeResult {
    /// Index 1-4 in the paper's order.
    pub mode: usize,
    /// Spin rates (rad/s).
    pub omega: [f64; 2],
    /// Period-averaged force on the body, body frame (N).
    #[serde(rename = "force_N")]
    pub force: [f64; 3],
    /// Period-averaged torque on the body about the COG, body frame (N m).
    #[serde(rename = "torque_N_m")]
    pub torque: [f64; 3],
    /// Overdamped velocity of the COG, body frame (m/s).
    #[serde(rename = "velocity_m_s")]
    pub velocity: [f64; 3],
    /// Overdamped angular velocity, body frame (rad/s).
    #[serde(rename = "angular_velocity_rad_s")]
    pub angular_velocity: [f64; 3],
    /// Classification.
    pub motion: Motion,
}

/// The paper's four sign combinations at magnitude `omega`.
pub fn mode_rates(omega: f64) -> [[f64; 2]; 4] {
    let w = omega.abs();
    [[w, -w], [-w, w], [-w, -w], [w, w]]
}

/// Evaluates the four modes, averaging over `samples` phases of one period.
pub fn four_modes(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    omega: f64,
    samples: usize,
) -> Result<Vec<ModeResult>> {
    crate::error::require_positive("spin.omega", omega.abs())?;
    let period = 2.0 * std::f64::consts::PI / omega.abs();
    let length = model.robot.head.height + model.robot.flagellum.axial_length;
    mode_rates(omega)
        .iter()
        .enumerate()
        .map(|(index, &rates)| {
            let mut force = Vec3::zeros();
            let mut torque = Vec3::zeros();
            let mut drag = nalgebra::Matrix6::<f64>::zeros();
            for m in 0..samples {
                let t = period * m as f64 / samples as f64;
                let response = loads.response(model.robot.phase_after([rates[0] * t, rates[1] * t]))?;
                let (f, tq) = response.loads(rates).total();
                force += f;
                torque += tq;
                drag += model.drag_matrix(&response);
            }
            let n = samples as f64;
            force /= n;
            torque /= n;
            drag /= n;
            let nu = drag
                .lu()
                .solve(&nalgebra::Vector6::new(
                    force.x, force.y, force.z, torque.x, torque.y, torque.z,
                ))
                .unwrap_or_else(nalgebra::Vector6::zeros);
            let velocity = Vec3::new(nu[0], nu[1], nu[2]);
            let angular = Vec3::new(nu[3], nu[4], nu[5]);
            // Compare the rotation's sweep speed at the flagella tips with the translation.
            let motion = if (angular.y * length).abs() > velocity.z.abs() {
                if angular.y > 0.0 {
                    Motion::LeftTurn
                } else {
                    Motion::RightTurn
                }
            } else if velocity.z > 0.0 {
                Motion::Up
            } else {
                Motion::Down
            };
            Ok(ModeResult {
                mode: index + 1,
                omega: rates,
                force: force.into(),
                torque: torque.into(),
                velocity: velocity.into(),
                angular_velocity: angular.into(),
                motion,
            })
        })
        .collect()
}
