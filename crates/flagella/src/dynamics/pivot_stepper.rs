//! The pivot set-up advanced one step at a time by its caller, who chooses the motor rates
//! of every step: for controllers written outside the library (Python's
//! `Simulation.stepper()`).
//!
//! The same pitch equation and step as [`PivotModel::simulate`] and the closed loops of
//! [`crate::control::closed_loop`]: the loads of the flagella at the new phases (direct
//! solve), [`PivotModel::coefficients`] and [`PivotModel::advance`] (BDF2 by default). The
//! motors go linearly from the current rates to the requested ones over a step, so the phases
//! advance by the trapezoid `int omega dt` (as the rate-limited motors of the closed loops);
//! an external torque about `y_B` acts at the new time level.

use super::integrator::{Integrator, PitchCoefficients, PitchState};
use super::loads::{DirectLoads, LoadProvider};
use super::pivot::{PivotModel, PivotSample};
use crate::{FlagellaError, Result};

/// A pivot simulation stepped by its caller.
#[derive(Debug, Clone)]
pub struct PivotStepper {
    model: PivotModel,
    loads: DirectLoads,
    steps: usize,
    state: PitchState,
    previous: Option<PitchState>,
    omega: Vec<f64>,
    turned: Vec<f64>,
    coefficients: PitchCoefficients,
    sample: PivotSample,
}

/// Checks that `omega` holds one finite rate per flagellum (field `omega`).
fn check_rates(omega: &[f64], count: usize) -> Result<()> {
    if omega.len() != count {
        return Err(FlagellaError::invalid(
            "omega",
            format!("{} rates", omega.len()),
            format!("give one spin rate (rad/s) per flagellum ({count})"),
        ));
    }
    for (j, w) in omega.iter().enumerate() {
        crate::limits::require_spin_rate(&format!("omega[{j}]"), *w)?;
    }
    Ok(())
}

impl PivotStepper {
    /// Starts `model` at its set-up's initial pitch and rate (on the slow manifold for the
    /// overdamped limit) with the motors at `omega` (rad/s, one per flagellum) and the
    /// loads of `loads` (its request must be the model's, [`PivotModel::load_request`]).
    /// The step is `model.time.dt`; the duration is not used.
    pub fn new(model: PivotModel, mut loads: DirectLoads, omega: &[f64]) -> Result<Self> {
        model.validate()?;
        check_rates(omega, model.robot.count())?;
        let turned = vec![0.0; model.robot.count()];
        let response = loads.response(&model.robot.phase_after(&turned))?;
        let coefficients = model.coefficients(&response, omega, 0.0);
        let state = model.initial_state(&coefficients);
        let sample = model.sample(0.0, &state, &response, omega, &coefficients, 0.0);
        Ok(PivotStepper {
            model,
            loads,
            steps: 0,
            state,
            previous: None,
            omega: omega.to_vec(),
            turned,
            coefficients,
            sample,
        })
    }

    /// Advances by one step `dt` with the motors reaching `omega` (rad/s) at its end and the
    /// external torque `external_torque` (N m, about `y_B`) at the new time level; returns the
    /// new sample. On an error (a rate out of range, a diverged step) the state is unchanged.
    pub fn step(&mut self, omega: &[f64], external_torque: f64) -> Result<&PivotSample> {
        check_rates(omega, self.model.robot.count())?;
        crate::error::require_finite("torque", external_torque)?;
        let dt = self.model.time.dt;
        let n = self.steps + 1;
        let t = n as f64 * dt;
        let turned: Vec<f64> = self
            .turned
            .iter()
            .zip(self.omega.iter().zip(omega))
            .map(|(s, (old, new))| s + 0.5 * (old + new) * dt)
            .collect();
        let response = self.loads.response(&self.model.robot.phase_after(&turned))?;
        let coefficients = self.model.coefficients(&response, omega, external_torque);
        let next = self.model.advance(
            self.previous,
            self.state,
            &self.coefficients,
            &coefficients,
            dt,
            t,
        )?;
        self.sample = self
            .model
            .sample(t, &next, &response, omega, &coefficients, external_torque);
        self.previous = Some(self.state);
        self.state = next;
        self.steps = n;
        self.omega = omega.to_vec();
        self.turned = turned;
        self.coefficients = coefficients;
        Ok(&self.sample)
    }

    /// The current sample (time, pitch, rate, rates, loads).
    pub fn sample(&self) -> &PivotSample {
        &self.sample
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The model being stepped.
    pub fn model(&self) -> &PivotModel {
        &self.model
    }

    /// Whether the scheme is the overdamped limit (no head inertia).
    pub fn is_overdamped(&self) -> bool {
        self.model.time.integrator == Integrator::Overdamped
    }
}
