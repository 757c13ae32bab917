//! The clamped set-up: the head held fixed while the motors turn; the flagella's loads on
//! the head (thrust and torque measurements, as on a force sensor) against time.

use super::frame::Frame;
use super::integrator::TimeStepping;
use super::loads::{LoadProvider, LoadRequest, PhaseResponse};
use crate::body::{Robot, SpinSchedule};
use crate::{Result, Vec3};

/// One recorded time level.
#[derive(Debug, Clone, PartialEq)]
pub struct ClampedSample {
    /// Time (s).
    pub time: f64,
    /// Spin rates (rad/s).
    pub omega: Vec<f64>,
    /// Force on the head from each flagellum, body frame (N).
    pub force: Vec<Vec3>,
    /// Torque on the head from each flagellum about the COG, body frame (N m).
    pub torque: Vec<Vec3>,
    /// Tip (free end) of each elastic flagellum, lab frame (m); empty for rigid flagella.
    pub tips: Vec<Vec3>,
    /// Elastic flagella: the smallest surface gap between two rods (m; negative: overlap),
    /// `None` for rigid flagella or a single rod.
    pub min_gap: Option<f64>,
}

/// Output of a clamped run.
#[derive(Debug, Clone)]
pub struct ClampedRun {
    /// Recorded samples.
    pub samples: Vec<ClampedSample>,
    /// Snapshots for visualisation.
    pub frames: Vec<Frame>,
}

/// The clamped robot.
#[derive(Debug, Clone)]
pub struct ClampedModel {
    /// The robot.
    pub robot: Robot,
    /// Spin rates.
    pub spin: SpinSchedule,
    /// Time stepping (only the sampling: nothing moves but the flagella).
    pub time: TimeStepping,
}

impl ClampedModel {
    /// Loads about the COG (the head does not move: no resistance needed).
    pub fn load_request(&self) -> LoadRequest {
        LoadRequest {
            reference: Vec3::zeros(),
            resistance: false,
            check_condition: true,
        }
    }

    /// Records the loads at every step.
    pub fn simulate(
        &self,
        loads: &mut dyn LoadProvider,
        frame_every: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<ClampedRun> {
        super::validate_parts(&self.time, &self.spin, &self.robot)?;
        let steps = self.time.steps();
        let frame = |t: f64, response: &PhaseResponse, omega: &[f64]| Frame {
            time: t,
            rotation: nalgebra::UnitQuaternion::identity(),
            translation: Vec3::zeros(),
            filaments: response.filaments.clone(),
            densities: response.densities(omega),
            point_scalars: Vec::new(),
        };
        let mut samples = Vec::new();
        let mut frames = Vec::new();
        for n in 0..=steps {
            let t = (n as f64 * self.time.dt).min(self.time.duration);
            let omega = self.spin.omega(t);
            let response = loads.response(&self.robot.phase_after(&self.spin.turned(t)))?;
            if n % self.time.output_every == 0 || n == steps {
                let l = response.loads(&omega);
                samples.push(ClampedSample {
                    time: t,
                    omega: omega.clone(),
                    force: l.force,
                    torque: l.torque,
                    tips: Vec::new(),
                    min_gap: None,
                });
            }
            if frame_every > 0 && (n % frame_every == 0 || n == steps) {
                frames.push(frame(t, &response, &omega));
            }
            if n > 0 {
                progress(n, steps);
                crate::interrupt::check()?;
            }
        }
        Ok(ClampedRun { samples, frames })
    }
}
