//! Discrete PID on the pitch error with conditional-integration anti-windup (beyond the
//! paper), in rad/s of differential spin rate:
//!
//! `u = u_ff + k_p e + k_i int e dt - k_d beta'_meas`, `e = beta_ref - beta_meas`,
//!
//! with the derivative taken on the measured rate (the IMU's gyro), not on the error, so a
//! reference step gives no derivative kick. Anti-windup (Astrom & Hagglund 2006, "clamping"):
//! the integral is frozen while the applied rate is saturated (motor or rate limit) and the
//! error would drive it further into saturation.

/// PID gains.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PidGains {
    /// Proportional gain (rad/s per rad).
    pub kp: f64,
    /// Integral gain (rad/s per rad s).
    pub ki: f64,
    /// Derivative gain (rad/s per rad/s).
    pub kd: f64,
}

/// The PID state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// Gains.
    pub gains: PidGains,
    /// Integral of the error (rad s).
    pub integral: f64,
}

impl Pid {
    /// A PID with zero integral.
    pub fn new(gains: PidGains) -> Self {
        Pid { gains, integral: 0.0 }
    }

    /// The unsaturated command for error `error`, measured rate `rate`, feedforward `ff`.
    pub fn command(&self, error: f64, rate: f64, ff: f64) -> f64 {
        ff + self.gains.kp * error + self.gains.ki * self.integral - self.gains.kd * rate
    }

    /// Advances the integral by `dt` unless `saturated` (the sign of the saturation: +1 at
    /// the upper limit, -1 at the lower, 0 free) and the error pushes the same way.
    pub fn integrate(&mut self, error: f64, dt: f64, saturated: f64) {
        if saturated == 0.0 || error * saturated < 0.0 {
            self.integral += error * dt;
        }
    }
}
