//! The plant side shared by the free swimmer's controllers (the feedback law of
//! [`super::free_swimming`] and the optimal controller of [`super::optimal::mpc`]): per time
//! step the motors follow the held command under the acceleration limit,
//! `omega_j <- omega_j + clamp(c_j - omega_j, +-alpha h)`, the phases integrate the applied
//! rates (trapezoidal, `turned_j = int omega_j dt`, [`crate::body::Robot::phase_after`]),
//! the 6-DOF body advances with the loads at those phases ([`FreeModel::advance`]), and the
//! motor energy `int sum_i tau_i omega_i dt` accumulates (trapezoidal, [`motor_power`]).
//! It records a ParaView [`Frame`] at the start, every `frame_every` steps and at the last
//! step of the model's time span (`frame_every = 0`: none).

use super::free_swimming::FreeControlSample;
use super::optimal::motor_power;
use crate::dynamics::frame::Frame;
use crate::dynamics::free::{FreeModel, FreeState};
use crate::dynamics::loads::{LoadProvider, PhaseResponse};
use crate::{Result, Vec3};

/// The driven free swimmer.
pub(crate) struct FreePlant<'a> {
    model: &'a FreeModel,
    max_acceleration: f64,
    /// Body state.
    pub state: FreeState,
    /// Applied rates (rad/s).
    pub omega: Vec<f64>,
    /// Motor angles turned, `int omega dt` (rad).
    pub turned: Vec<f64>,
    /// Loads at the current phases.
    pub response: PhaseResponse,
    power: f64,
    /// Motor energy so far (J).
    pub energy: f64,
    /// Largest applied `|omega_j|` (rad/s).
    pub peak_rate: f64,
    /// Largest applied `|d omega_j/dt|` (rad/s^2).
    pub peak_acceleration: f64,
    /// Snapshots for ParaView (see the module doc).
    pub frames: Vec<Frame>,
    frame_every: usize,
    steps_taken: usize,
}

impl<'a> FreePlant<'a> {
    /// At rest at the set-up's pose, motors stopped; `max_acceleration` (rad/s^2); a frame
    /// every `frame_every` steps (0: none).
    pub fn new(
        model: &'a FreeModel,
        loads: &mut dyn LoadProvider,
        max_acceleration: f64,
        frame_every: usize,
    ) -> Result<Self> {
        let n = model.robot.count();
        let turned = vec![0.0; n];
        let omega = vec![0.0; n];
        let response = loads.response(&model.robot.phase_after(&turned))?;
        let power = motor_power(model, &response, &omega);
        let mut plant = FreePlant {
            model,
            max_acceleration,
            state: FreeState {
                position: model.setup.position,
                orientation: model.setup.orientation,
                velocity: Vec3::zeros(),
                angular_velocity: Vec3::zeros(),
            },
            omega,
            turned,
            response,
            power,
            energy: 0.0,
            peak_rate: 0.0,
            peak_acceleration: 0.0,
            frames: Vec::new(),
            frame_every,
            steps_taken: 0,
        };
        plant.record_frame(0.0);
        Ok(plant)
    }

    /// The frame at time `t` after `steps_taken` steps, if it is one to record.
    fn record_frame(&mut self, t: f64) {
        let every = self.frame_every;
        let last = self.steps_taken == self.model.time.steps();
        if every > 0 && (self.steps_taken % every == 0 || last) {
            let frame = self.model.frame(t, &self.state, &self.response, &self.omega);
            self.frames.push(frame);
        }
    }

    /// One step of length `h` ending at time `t` towards `command`.
    pub fn step(&mut self, loads: &mut dyn LoadProvider, command: &[f64], h: f64, t: f64) -> Result<()> {
        let dw = self.max_acceleration * h;
        let n = self.omega.len();
        for j in 0..n {
            let d = (command[j] - self.omega[j]).clamp(-dw, dw);
            let new = self.omega[j] + d;
            self.peak_acceleration = self.peak_acceleration.max(d.abs() / h);
            self.turned[j] += 0.5 * (self.omega[j] + new) * h;
            self.peak_rate = self.peak_rate.max(new.abs());
            self.omega[j] = new;
        }
        self.response = loads.response(&self.model.robot.phase_after(&self.turned))?;
        self.state = self
            .model
            .advance(&self.state, &self.response, &self.omega, h, t)?;
        let power = motor_power(self.model, &self.response, &self.omega);
        self.energy += 0.5 * (self.power + power) * h;
        self.power = power;
        self.steps_taken += 1;
        self.record_frame(t);
        Ok(())
    }

    /// A recorded sample of the current state (the loads at the current phases and rates).
    pub fn sample(&self, time: f64, command: &[f64], angle: f64, roll: f64, phase: u8) -> FreeControlSample {
        let l = self.response.loads(&self.omega);
        FreeControlSample {
            time,
            state: self.state,
            omega_cmd: command.to_vec(),
            omega: self.omega.clone(),
            angle_to_target: angle,
            roll_error: roll,
            phase,
            torque: l.total().1,
            force: l.force,
        }
    }
}
