//! Online identification of the planning model's rate map from the plant's measured
//! response (the MPC's correction for model mismatch).
//!
//! The planning model predicts the body rotation `Omega_B = B omega + Mob_rr tau_g(q)`
//! ([`PlanningModel::body_velocity`]); a model tabulated from another hydrodynamic
//! model (RFT planning an RSS plant) has the wrong `B`: for the paper's pair RFT tilts
//! about `y_B` at 2.36e-3 rad/s per rad/s of counter-rotation, RSS about `(-0.89, 0.45, 0)`
//! at 4.94e-3 (the interaction of the pair). Re-planning from the measured attitude alone
//! cannot absorb a tilt axis 63 deg off (docs/optimal_control.md section 4), so the MPC
//! re-identifies `B` from what the plant does, a standard input-gain estimator:
//! over a window `[t_a, t_b]` of the measured attitudes `q_k` (one per sample period),
//!
//! `y = sum_k log(q_{k-1}^-1 q_k) - int Mob_rr tau_g(q) dt = B phi + e`, `phi = int omega dt`
//!
//! (`phi`: the motor angles turned, known exactly). The body-frame increments are summed
//! sample by sample, so `y` is the integral of `Omega_B` to second order in one sample's
//! rotation, not in the window's (a roll of 0.1 rad over the window would otherwise mix
//! the tilt components by 5 %); the sensor noise telescopes to that of the window's two
//! ends (`log(e^-n_a d e^n_b) = d + n_b - n_a + ...`). `e`: that noise, the phase ripple
//! and the second-order terms. Recursive least squares with the planning model's `B_0` as the prior
//! (Ljung, "System Identification", 2nd ed., section 11.2, with a Gaussian prior):
//!
//! `A = a_0 I + sum phi phi^T`, `C = a_0 B_0^T + sum phi y^T`, `B = (A^-1 C)^T`,
//!
//! `a_0 = prior_weight (omega_max T_w)^2` (the prior counts as `prior_weight` windows at full
//! rate). A direction of the rates that the plan never excites keeps its prior; the window
//! (default 0.5 s, a few spin periods) averages the phase ripple down against the signal.

use super::planning_model::PlanningModel;
use crate::Vec3;
use nalgebra::{DMatrix, UnitQuaternion};

/// The rate-map estimator of the module doc.
#[derive(Debug, Clone)]
pub struct RateMapEstimator {
    /// Information matrix `A` (n x n).
    information: DMatrix<f64>,
    /// Moment matrix `C` (n x 3).
    moment: DMatrix<f64>,
    /// Window length (s).
    window: f64,
    /// The previous measured attitude.
    previous: Option<UnitQuaternion<f64>>,
    /// `sum log(q_{k-1}^-1 q_k)` since the window's start (rad).
    increments: Vec3,
    /// Motor angles turned at the window's start (rad).
    start_turned: Vec<f64>,
    /// `int Mob_rr tau_g dt` since the window's start (rad).
    righting: Vec3,
    /// Time since the window's start (s).
    elapsed: f64,
    /// Windows used.
    pub windows: usize,
}

impl RateMapEstimator {
    /// An estimator with the prior of `model`; `window` (s) and `prior_weight` (windows at
    /// full rate `omega_max`, rad/s).
    pub fn new(model: &PlanningModel, window: f64, prior_weight: f64, omega_max: f64) -> Self {
        let n = model.count();
        let a0 = prior_weight * (omega_max * window).powi(2);
        let information = DMatrix::identity(n, n) * a0;
        let moment = model.rotation_per_rate().transpose() * a0;
        RateMapEstimator {
            information,
            moment,
            window,
            previous: None,
            increments: Vec3::zeros(),
            start_turned: vec![0.0; n],
            righting: Vec3::zeros(),
            elapsed: 0.0,
            windows: 0,
        }
    }

    /// The current estimate of `B_rot` (3 x n: body rotation per unit rate).
    pub fn rotation_per_rate(&self) -> DMatrix<f64> {
        match self.information.clone().cholesky() {
            Some(c) => c.solve(&self.moment).transpose(),
            None => DMatrix::zeros(3, self.information.nrows()),
        }
    }

    /// One sample: the `measured` attitude, the motor angles `turned` so far, the sample
    /// period `dt` that led to it, and the planning model (for the righting term). Returns
    /// true when a window closed and the estimate changed.
    pub fn sample(
        &mut self,
        model: &PlanningModel,
        measured: &UnitQuaternion<f64>,
        turned: &[f64],
        dt: f64,
    ) -> bool {
        let Some(previous) = self.previous else {
            self.restart(turned);
            self.previous = Some(*measured);
            return false;
        };
        self.increments += (previous.inverse() * measured).scaled_axis();
        self.previous = Some(*measured);
        let mrr = model.rotational_mobility();
        self.righting += mrr * model.righting_torque(measured) * dt;
        self.elapsed += dt;
        if self.elapsed < self.window - 1e-9 * dt {
            return false;
        }
        let rotation = self.increments - self.righting;
        let phi = nalgebra::DVector::from_iterator(
            turned.len(),
            turned.iter().zip(&self.start_turned).map(|(a, b)| a - b),
        );
        self.information += &phi * phi.transpose();
        for (j, p) in phi.iter().enumerate() {
            for (r, y) in rotation.iter().enumerate() {
                self.moment[(j, r)] += p * y;
            }
        }
        self.windows += 1;
        self.restart(turned);
        true
    }

    fn restart(&mut self, turned: &[f64]) {
        self.increments = Vec3::zeros();
        self.start_turned = turned.to_vec();
        self.righting = Vec3::zeros();
        self.elapsed = 0.0;
    }
}

impl PlanningModel {
    /// The model with its rotation rows of `B` replaced by `rotation` (3 x n).
    pub fn with_rotation_per_rate(&self, rotation: &DMatrix<f64>) -> PlanningModel {
        let mut m = self.clone();
        m.velocity_per_rate.rows_mut(3, 3).copy_from(rotation);
        m
    }
}
