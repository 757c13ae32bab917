//! The pivot set-up with elastic flagella: the head pitches about `y_B` through the pivot
//! (`I_p beta'' = -c beta' - m g r_m sin(beta) + tau`, [`super::pivot`]) while its rods,
//! clamped to it and turned by the motors, are advanced by their implicit step
//! ([`super::elastic`]).
//!
//! Coupling (partitioned, documented in docs/elastic.md): each step first advances the head
//! with the configured integrator and the rods' torque `tau_n` about the pivot from the
//! previous step (minus the constraint force on their clamped edges), then moves the clamps
//! with the head to `beta_{n+1}` and takes the rods' implicit step, whose constraint forces
//! give `tau_{n+1}`. `c` is the head's own drag (the head-only coefficients of the coupled
//! model: the rods resist the pitch through their own drag). The rods' resistance `R` to the
//! pitch rate enters lagged, so the amplification of the pitch rate is
//! `(I_p/dt - R) / (I_p/dt + c)`: stable while `dt < 2 I_p / (R - c)`. The run requires
//! `dt <= I_p / R_RFT` with `R_RFT` the resistive-force estimate of `R` at the start (a
//! factor two of margin, covering RSS drag up to twice the RFT value), and refuses the
//! overdamped integrator (no head inertia to carry the lag).

use super::elastic::{head_loads, ElasticModel, HeadPose};
use super::frame::Frame;
use super::integrator::{Integrator, PitchCoefficients, PitchState};
use super::pivot::{PivotModel, PivotRun, PivotSample};
use crate::{FlagellaError, Result, Vec3};

/// The pivot with elastic flagella.
#[derive(Debug, Clone)]
pub struct ElasticPivot {
    /// The rods.
    pub elastic: ElasticModel,
    /// The head on its pivot (its `coupling` is replaced by the head-only drag).
    pub pivot: PivotModel,
}

impl ElasticPivot {
    fn pose(&self, beta: f64) -> HeadPose {
        HeadPose {
            rotation: nalgebra::UnitQuaternion::from_axis_angle(&Vec3::y_axis(), beta),
            origin: self.pivot.setup.pivot,
        }
    }

    /// Head damping about the pivot: the head-only drag (N m s).
    fn head_damping(&self) -> f64 {
        let p = self.pivot.setup.pivot;
        let (translation, rotation) = self.pivot.robot.head.drag(self.pivot.viscosity, true);
        rotation.y + translation.x * p.z * p.z + translation.z * p.x * p.x
    }

    /// The RFT resistance of the undeformed rods to a unit pitch rate about the pivot
    /// (N m s): `u^T D u` with the node velocities `u = e_y x (x - p)`.
    fn rod_resistance(&self, rods: &super::elastic::ElasticRods) -> Result<f64> {
        let (resistance, _) =
            rods.rigid_motion_matrices(&[&|x: &Vec3| Vec3::y().cross(x)], self.pivot.time.dt)?;
        Ok(resistance[(0, 0)])
    }

    /// Checks the set-up and the time step against the coupling's stability limit.
    pub fn validate(&self) -> Result<()> {
        self.elastic.validate()?;
        self.pivot.validate()?;
        if self.pivot.time.integrator == Integrator::Overdamped {
            return Err(FlagellaError::invalid(
                "time.integrator",
                "overdamped",
                "elastic flagella on the pivot need the head's inertia (the rods' torque enters \
                 lagged): use \"bdf2\", \"implicit-euler\" or \"explicit-euler\"",
            ));
        }
        let rods = self.elastic.rods(&self.pose(self.pivot.setup.initial_pitch))?;
        let resistance = self.rod_resistance(&rods)?;
        let limit = self.pivot.inertia() / resistance;
        if self.pivot.time.dt > limit {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.pivot.time.dt,
                format!(
                    "a step the pivot's partitioned coupling with elastic flagella can take: \
                     time.dt <= I_p / R = {limit:.4e} s (head inertia about the pivot {:.4e} kg m^2, \
                     the rods' resistance to pitching {resistance:.4e} N m s)",
                    self.pivot.inertia()
                ),
            ));
        }
        Ok(())
    }

    /// Runs the pivot with elastic flagella; samples as the rigid pivot's, with the tips.
    pub fn simulate(&self, frame_every: usize, progress: &mut dyn FnMut(usize, usize)) -> Result<PivotRun> {
        self.validate()?;
        let setup = &self.pivot.setup;
        let mut rods = self.elastic.rods(&self.pose(setup.initial_pitch))?;
        let steps = self.pivot.time.steps();
        let dt = self.pivot.time.dt;
        let n = self.pivot.robot.count();
        let coefficients = |torque: f64| PitchCoefficients {
            inertia: self.pivot.inertia(),
            damping: self.head_damping(),
            stiffness: self.pivot.robot.head.righting_stiffness(),
            torque,
        };
        let mut state = PitchState {
            beta: setup.initial_pitch,
            rate: setup.initial_rate,
        };
        let mut previous = None;
        let zero = vec![Vec3::zeros(); n];
        let mut torque_y = 0.0;
        let mut samples = vec![self.sample(&rods, &state, &zero, &zero)];
        let mut frames = Vec::new();
        if frame_every > 0 {
            frames.push(self.frame(&rods, state.beta, None));
        }
        for step in 1..=steps {
            let t = step as f64 * dt;
            let c = coefficients(torque_y);
            let next = self.pivot.advance(previous, state, &c, &c, dt, t)?;
            previous = Some(state);
            state = next;
            let pose = self.pose(state.beta);
            let report = rods.step(&self.elastic, &pose)?;
            let (force, torque) = head_loads(&rods, &report);
            let to_body = |v: &Vec3| pose.rotation.inverse_transform_vector(v);
            let force: Vec<Vec3> = force.iter().map(to_body).collect();
            let torque: Vec<Vec3> = torque.iter().map(to_body).collect();
            torque_y = torque.iter().map(|t| t.y).sum();
            if step % self.pivot.time.output_every == 0 || step == steps {
                samples.push(self.sample(&rods, &state, &force, &torque));
            }
            if frame_every > 0 && (step % frame_every == 0 || step == steps) {
                frames.push(self.frame(&rods, state.beta, Some(&report)));
            }
            progress(step, steps);
            crate::interrupt::check()?;
        }
        Ok(PivotRun { samples, frames })
    }

    fn sample(
        &self,
        rods: &super::elastic::ElasticRods,
        state: &PitchState,
        force: &[Vec3],
        torque: &[Vec3],
    ) -> PivotSample {
        let time = rods.states[0].time;
        PivotSample {
            time,
            beta: state.beta,
            rate: state.rate,
            omega: self.elastic.spin.omega(time),
            force: force.to_vec(),
            torque: torque.to_vec(),
            torque_y: torque.iter().map(|t| t.y).sum(),
            torque_approx_y: self.pivot.approximate_torque_y(force),
            damping: self.head_damping(),
            tips: rods.tips(),
            min_gap: rods.min_gap(),
        }
    }

    /// The snapshot: the rods taken back to the body frame, posed as the rigid pivot's.
    fn frame(
        &self,
        rods: &super::elastic::ElasticRods,
        beta: f64,
        report: Option<&crate::elastic::system::SystemReport>,
    ) -> Frame {
        self.elastic.body_frame(rods, &self.pose(beta), report)
    }
}
