//! The `[control]` section: its keys, SI units (angles in rad), and their defaults.

use crate::control::ReferenceInterpolation;
use serde::{Deserialize, Serialize};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerName {
    /// The inverse-problem rates of the current reference (the paper's scheme).
    OpenLoop,
    /// PID with anti-windup (plus the feedforward).
    #[default]
    Pid,
    /// LQR / LQI on the linearised model (plus the feedforward).
    Lqr,
    /// Free setup: time- or energy-optimal plans on the phase-averaged planning model,
    /// applied by MPC (or open loop) to the full simulation.
    Optimal,
}

/// `[control]`: every key optional, SI units (angles in rad).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlSection {
    /// `"open-loop"`, `"pid"` (default) or `"lqr"`.
    pub controller: ControllerName,
    /// Actuation pattern: motor `j` runs at `u * pattern[j]` for the differential command
    /// `u` (entries in [-1, 1], the largest magnitude 1; 0: the motor is not driven and stays
    /// at rest). Default `[1, -1]` for two flagella (the paper's `f_1 + f_2 = 0`); required
    /// for other counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern: Option<Vec<f64>>,
    /// Reference points `[time s, pitch rad]`, times non-decreasing (a repeated time is a
    /// step). Default: 5 deg at 0 s, a step to 2 deg at 8 s, a ramp to 6 deg over 14-20 s,
    /// held to 28 s (reachable at 30 rad/s: at most 8.68 deg for the paper's robot).
    #[serde(deserialize_with = "crate::config::arrays::exact_rows")]
    pub reference: Vec<[f64; 2]>,
    /// `"linear"` (default) or `"step"`.
    pub reference_interpolation: ReferenceInterpolation,
    /// PID proportional gain (rad/s per rad). Default 2000.
    pub kp: f64,
    /// PID integral gain (rad/s per rad s). Default 850 (`k_i/k_p = k/c`, cancelling the
    /// righting pole).
    pub ki: f64,
    /// PID derivative gain on the measured rate (rad/s per rad/s). Default 0.
    pub kd: f64,
    /// LQR weights `[pitch 1/rad^2, rate s^2/rad^2, integral 1/(rad^2 s^2)]`; integral 0: no
    /// integral state. Default `[1/(0.5 deg)^2, 0, 1/(0.5 deg)^2]`.
    #[serde(deserialize_with = "crate::config::arrays::exact")]
    pub lqr_q: [f64; 3],
    /// LQR input weight (s^2/rad^2). Default `1/(30 rad/s)^2`.
    pub lqr_r: f64,
    /// Add the inverse-problem feedforward `k sin(beta_ref)/G` (pid, lqr). Default true.
    pub feedforward: bool,
    /// Controller sample period (s). Default: `time.dt`.
    pub sample_period: Option<f64>,
    /// Pitch measurement noise, standard deviation (rad). Default 0.
    pub sensor_noise_std: f64,
    /// Pitch-rate measurement noise, standard deviation (rad/s). Default 0.
    pub rate_noise_std: f64,
    /// Noise seed. Default 1.
    pub noise_seed: u64,
    /// Disturbance torque pulse `[t_start s, t_end s, torque N m]` about `y_B`. Default none.
    #[serde(deserialize_with = "crate::config::arrays::exact_option")]
    pub disturbance: Option<[f64; 3]>,
    /// Motor limit |omega_j| (rad/s). Default 30 (the paper's test platform, 0-30 rad/s).
    pub max_spin_rate: f64,
    /// Motor rate limit |d omega_j/dt| (rad/s^2). Default 200.
    pub max_spin_acceleration: f64,
    /// Thrust limit |f_j| (N). Default none.
    pub f_max: Option<f64>,
    /// Settling band |beta - beta_ref| (rad). Default 0.5 deg.
    pub settle_tolerance: f64,
    /// Rates of the identification of the torque and thrust slopes (rad/s). Default [10, 20.94].
    pub identification_omegas: Vec<f64>,
    /// Phases per period in the identification. Default 32.
    pub identification_samples: usize,
    /// Reference of the paper's example for the inverse-problem report (rad). Default 35 deg.
    pub paper_reference: f64,
    /// Free setup: target direction of the axis `z_B`, inertial. Default [1, 1, 1].
    #[serde(deserialize_with = "crate::config::arrays::exact")]
    pub target_direction: [f64; 3],
    /// Optimal controller: directions of `z_B` (inertial, `[x, y, z]`, normalised) reached
    /// in turn, replacing `target_direction`; the next leg is planned once the axis is
    /// within `align_tolerance` of the current one. Default none.
    #[serde(deserialize_with = "crate::config::arrays::exact_rows")]
    pub waypoints: Vec<[f64; 3]>,
    /// Free setup: tilt gain (1/s). Default 1.
    pub turn_gain: f64,
    /// Free setup: roll gain (1/s). Default 1.
    pub roll_gain: f64,
    /// Free setup: co-rotation rate once aligned (rad/s). Default 20.
    pub swim_rate: f64,
    /// Free setup: angle to the target below which it starts swimming (rad). Default 2 deg.
    pub align_tolerance: f64,
    /// Optimal controller: `"time"` (default) or `"energy"`.
    pub objective: crate::control::optimal::Objective,
    /// Optimal controller, energy objective: the manoeuvre's duration (s). Default 1.5 x
    /// the time-optimal one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon: Option<f64>,
    /// Optimal controller: hydrodynamic model of the planning model (`"rss"`,
    /// `"rft-gray-hancock"`, `"rft-lighthill"`). Default: the run's `model`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planning_model: Option<crate::config::ModelName>,
    /// Optimal controller: phase samples per motor of the planning model (`M^N` solves).
    /// Default 8.
    pub planning_samples: usize,
    /// Optimal controller: re-plan every sample period (MPC); false applies the first plan
    /// open loop. Default true.
    pub mpc: bool,
    /// Optimal controller: SCP iterations per MPC re-plan. Default 2.
    pub mpc_iterations: usize,
    /// Optimal controller: shortest MPC horizon, also the receding hold horizon (s).
    /// Default 0.3.
    pub min_horizon: f64,
    /// Optimal controller: longest MPC horizon (s). Default: the first plan's remaining time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mpc_horizon: Option<f64>,
    /// Optimal controller: knot spacing of the planned rates (s). Default 0.1.
    pub knot_spacing: f64,
    /// Optimal controller, MPC: re-identify the planning model's rate map online from the
    /// measured attitudes (the correction for a planning model of another hydrodynamic
    /// model than the plant's). Default false: with the plant's own model there is nothing
    /// to correct (docs/optimal_control.md section 4); turn it on with `planning_model`.
    pub identify_online: bool,
    /// Optimal controller, MPC: window of the online identification (s). Default 0.5.
    pub identification_window: f64,
}

impl Default for ControlSection {
    fn default() -> Self {
        ControlSection {
            controller: ControllerName::Pid,
            pattern: None,
            reference: vec![
                [0.0, 5.0 * DEG],
                [8.0, 5.0 * DEG],
                [8.0, 2.0 * DEG],
                [14.0, 2.0 * DEG],
                [20.0, 6.0 * DEG],
                [28.0, 6.0 * DEG],
            ],
            reference_interpolation: ReferenceInterpolation::Linear,
            kp: 2000.0,
            ki: 850.0,
            kd: 0.0,
            lqr_q: [1.0 / (0.5 * DEG).powi(2), 0.0, 1.0 / (0.5 * DEG).powi(2)],
            lqr_r: 1.0 / 900.0,
            feedforward: true,
            sample_period: None,
            sensor_noise_std: 0.0,
            rate_noise_std: 0.0,
            noise_seed: 1,
            disturbance: None,
            max_spin_rate: 30.0,
            max_spin_acceleration: 200.0,
            f_max: None,
            settle_tolerance: 0.5 * DEG,
            identification_omegas: vec![10.0, 20.94],
            identification_samples: 32,
            paper_reference: 35.0 * DEG,
            target_direction: [1.0, 1.0, 1.0],
            waypoints: Vec::new(),
            turn_gain: 1.0,
            roll_gain: 1.0,
            swim_rate: 20.0,
            align_tolerance: 2.0 * DEG,
            objective: crate::control::optimal::Objective::Time,
            horizon: None,
            planning_model: None,
            planning_samples: 8,
            mpc: true,
            mpc_iterations: 2,
            min_horizon: 0.3,
            mpc_horizon: None,
            knot_spacing: 0.1,
            identify_online: false,
            identification_window: 0.5,
        }
    }
}
