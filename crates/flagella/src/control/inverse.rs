//! The inverse problem of the paper's control scheme (eq. `condition`): the spin rates that
//! hold a reference pitch `beta_ref` in steady state,
//!
//! * `f_1 + f_2 = 0` (maximum torque): `omega = (u, -u)`;
//! * steady state `k sin(beta_ref) = G u` with the exact, simulated torque gain `G` (the
//!   paper's linear `(f_1 - f_2) d / (2 m g r_m) = beta_ref` is reported beside it, with our
//!   simulated `K` and with the paper's stated `K = 6e-4 N s/rad`);
//! * `|omega_j| <= omega_max` (motor) and `|f_j| = |K| |omega_j| <= f_max` (thrust).
//!
//! A reference beyond the limits is a [`crate::error::ControlError::Unreachable`] that states the largest
//! reachable pitch `asin(min(1, G u_max / k))`, `u_max = min(omega_max, f_max / |K|)`.

use super::state_space::Identification;
use crate::{FlagellaError, Result};

/// The paper's stated slope `K_1 = 0.0006 N s/rad` (Fig. "control" caption), for comparison only.
pub const PAPER_THRUST_SLOPE: f64 = 6e-4;
/// The paper's stated answer for `beta_ref = 35 deg` (rpm), reported beside ours, never used.
pub const PAPER_STATED_RPM: f64 = 201.6;

/// rad/s to rpm.
pub fn rpm(omega: f64) -> f64 {
    omega * 60.0 / (2.0 * std::f64::consts::PI)
}

/// Motor and thrust limits.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MotorLimits {
    /// Largest |omega_j| (rad/s).
    pub max_spin_rate: f64,
    /// Largest |d omega_j / dt| (rad/s^2).
    pub max_spin_acceleration: f64,
    /// Largest |f_j| (N), if any.
    pub f_max: Option<f64>,
}

impl MotorLimits {
    /// The largest differential rate allowed by the motor and the thrust limit (rad/s).
    pub fn max_differential_rate(&self, id: &Identification) -> f64 {
        let thrust = self.f_max.map_or(f64::INFINITY, |f| f / id.thrust_slope.abs());
        self.max_spin_rate.min(thrust)
    }
}

/// Result of the inverse problem.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InverseSolution {
    /// Reference pitch (rad).
    #[serde(rename = "beta_ref_rad")]
    pub beta_ref: f64,
    /// Spin rates `u p_j` (rad/s).
    #[serde(rename = "omega_rad_s")]
    pub omega: Vec<f64>,
    /// `|u|` in rpm.
    pub rpm: f64,
    /// Thrusts `K omega_j` of the driven motors (N).
    #[serde(rename = "thrust_N")]
    pub thrust: Vec<f64>,
    /// Steady torque `G u = k sin(beta_ref)` (N m).
    #[serde(rename = "torque_N_m")]
    pub torque: f64,
    /// `u` of the linearised model `G u = k beta_ref` (rad/s).
    #[serde(rename = "omega_linearised_rad_s")]
    pub omega_linearised: f64,
    /// `u` of the paper's formula `K u d = k beta_ref` with our simulated `K` (rad/s); the
    /// paper's pair only.
    #[serde(rename = "omega_paper_formula_rad_s")]
    pub omega_paper_formula: Option<f64>,
    /// The same in rpm.
    pub rpm_paper_formula: Option<f64>,
    /// `u` of the paper's formula with the paper's `K = 6e-4 N s/rad` (rad/s).
    #[serde(rename = "omega_paper_formula_paper_k_rad_s")]
    pub omega_paper_formula_paper_k: Option<f64>,
    /// The same in rpm.
    pub rpm_paper_formula_paper_k: Option<f64>,
    /// The paper's stated 201.6 rpm (not derived).
    pub rpm_paper_stated: f64,
    /// Steady pitch the paper's 201.6 rpm gives in our model (rad).
    #[serde(rename = "beta_at_paper_rpm_rad")]
    pub beta_at_paper_rpm: f64,
    /// Largest pitch reachable within the limits (rad).
    #[serde(rename = "max_reachable_pitch_rad")]
    pub max_reachable_pitch: f64,
}

/// Largest steady pitch reachable within `limits` (rad).
pub fn max_reachable_pitch(id: &Identification, stiffness: f64, limits: &MotorLimits) -> f64 {
    let u = limits.max_differential_rate(id);
    (id.differential_gain.abs() * u / stiffness).min(1.0).asin()
}

/// The steady differential rate for `beta` without limits (rad/s), `k sin(beta) / G`.
pub fn steady_rate(id: &Identification, stiffness: f64, beta: f64) -> f64 {
    stiffness * beta.sin() / id.differential_gain
}

/// Solves the inverse problem for `beta_ref` (rad, `|beta_ref| < pi/2`); `spacing` is the
/// pair's axis distance `d` for the paper's formula (`None`: not a pair).
pub fn solve(
    id: &Identification,
    stiffness: f64,
    spacing: Option<f64>,
    beta_ref: f64,
    limits: &MotorLimits,
) -> Result<InverseSolution> {
    if !beta_ref.is_finite() || beta_ref.abs() >= 0.5 * std::f64::consts::PI {
        return Err(FlagellaError::invalid(
            "control.reference",
            beta_ref,
            "a steady pitch must satisfy |beta| < pi/2 rad",
        ));
    }
    let u = steady_rate(id, stiffness, beta_ref);
    let max_pitch = max_reachable_pitch(id, stiffness, limits);
    let u_max = limits.max_differential_rate(id);
    if u.abs() > u_max * (1.0 + 1e-12) {
        let binding = if u_max < limits.max_spin_rate {
            format!(
                "the thrust limit `control.f_max` = {:?} N",
                limits.f_max.unwrap_or(f64::NAN)
            )
        } else {
            format!("`control.max_spin_rate` = {:e} rad/s", limits.max_spin_rate)
        };
        return Err(FlagellaError::unreachable(
            format!(
                "beta_ref = {:.3} deg needs omega = (+-){:.2} rad/s ({:.0} rpm), beyond {binding}; the \
                 largest reachable pitch is {:.3} deg ({:.4} rad, at {:.2} rad/s)",
                beta_ref.to_degrees(),
                u.abs(),
                rpm(u.abs()),
                max_pitch.to_degrees(),
                max_pitch,
                u_max
            ),
            Some(max_pitch),
        ));
    }
    let k = id.thrust_slope;
    let paper = spacing.map(|d| stiffness * beta_ref / (d * k.abs()));
    let paper_k = spacing.map(|d| stiffness * beta_ref / (d * PAPER_THRUST_SLOPE));
    let at_paper = PAPER_STATED_RPM * 2.0 * std::f64::consts::PI / 60.0;
    Ok(InverseSolution {
        beta_ref,
        omega: id.pattern.iter().map(|p| u * p).collect(),
        rpm: rpm(u.abs()),
        thrust: id.pattern.iter().map(|p| k * (u * p)).collect(),
        torque: id.differential_gain * u,
        omega_linearised: stiffness * beta_ref / id.differential_gain,
        omega_paper_formula: paper,
        rpm_paper_formula: paper.map(|u| rpm(u.abs())),
        omega_paper_formula_paper_k: paper_k,
        rpm_paper_formula_paper_k: paper_k.map(|u| rpm(u.abs())),
        rpm_paper_stated: PAPER_STATED_RPM,
        beta_at_paper_rpm: (id.differential_gain.abs() * at_paper / stiffness)
            .min(1.0)
            .asin(),
        max_reachable_pitch: max_pitch,
    })
}
