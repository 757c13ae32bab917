//! The free swimmer: 6 degrees of freedom with a unit quaternion (paper's `Q = [x, x', q,
//! omega_B]`, docs/model.md section 3).
//!
//! With body-frame velocities `nu = [V_B; W_B]` of the COG,
//! `m (V_B' + W_B x V_B) = F_B`, `J W_B' + W_B x J W_B = T_B`, where the wrench on the body is
//! the spin-induced flagellar wrench, the drag `-D nu` and the gravity-buoyancy couple
//! `m g r_m (z_B x z_I)` of the offset centre of mass (neutral buoyancy: no net force).
//! `D` is the head's diagonal drag (paper: the isotropic `diag(c_t, c_t, c_t, c_r, c_r, c_r)`
//! of the fitted cylinder) or, coupled, the head-only drag plus the flagella's resistance
//! matrix about the COG. The wrench sums over all flagella. With the head as a surface
//! (`[head] hydrodynamics = "surface"`), the head's share of the robot's resistance (a full
//! 6x6 block from the Stokes solve) replaces its diagonal drag, and the wrench includes the
//! flow's load on the head; with a wall the loads are those at the current pose.
//!
//! Step (semi-implicit Euler, first order, stable for any `dt c / m`):
//! `(M/dt + D) nu_{n+1} = M nu_n / dt + W_spin(t_{n+1}) + W_g(q_n) - gyro(nu_n)`, then
//! `q_{n+1} = q_n exp(W_{n+1} dt / 2)` (unit by construction, renormalised) and
//! `x_{n+1} = x_n + dt R(q_{n+1}) V_{n+1}`. Overdamped limit: `D nu = W_spin + W_g`.

use super::frame::Frame;
use super::integrator::{Integrator, TimeStepping};

/// The name of the free swimmer's stepper (with inertia) in run summaries: every `[time]
/// integrator` but `overdamped` runs it.
pub const FREE_STEPPER: &str = "semi_implicit_euler";
use super::loads::{LoadProvider, LoadRequest, PhaseResponse};
use super::Coupling;
use crate::body::{Robot, SpinSchedule};
use crate::{FlagellaError, Mat6, Result, Vec3};
use nalgebra::{UnitQuaternion, Vector6};

/// Initial conditions of the free swimmer.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSetup {
    /// Initial COG position, inertial frame (m).
    pub position: Vec3,
    /// Initial orientation (body to inertial).
    pub orientation: UnitQuaternion<f64>,
}

impl Default for FreeSetup {
    fn default() -> Self {
        FreeSetup {
            position: Vec3::zeros(),
            orientation: UnitQuaternion::identity(),
        }
    }
}

/// The free-swimming state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeState {
    /// COG position, inertial (m).
    pub position: Vec3,
    /// Orientation, body to inertial.
    pub orientation: UnitQuaternion<f64>,
    /// COG velocity, body frame (m/s).
    pub velocity: Vec3,
    /// Angular velocity, body frame (rad/s).
    pub angular_velocity: Vec3,
}

impl FreeState {
    /// The body axis `z_B` in the inertial frame.
    pub fn axis(&self) -> Vec3 {
        self.orientation * Vec3::z()
    }

    /// The pose, body to inertial frame: `x_I = R(q) x_B + x`.
    pub fn pose(&self) -> nalgebra::Isometry3<f64> {
        nalgebra::Isometry3::from_parts(self.position.into(), self.orientation)
    }

    /// Pitch angle between `z_B` and `z_I` (rad).
    pub fn tilt(&self) -> f64 {
        self.axis().z.clamp(-1.0, 1.0).acos()
    }
}

/// One recorded level of a free run.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSample {
    /// Time (s).
    pub time: f64,
    /// State.
    pub state: FreeState,
    /// Spin rates (rad/s).
    pub omega: Vec<f64>,
    /// Spin-induced force on the body from each flagellum, body frame (N).
    pub force: Vec<Vec3>,
    /// Spin-induced torque on the body from each flagellum about the COG, body frame (N m).
    pub torque: Vec<Vec3>,
    /// Tip (free end) of each elastic flagellum, lab frame (m); empty for rigid flagella.
    pub tips: Vec<Vec3>,
    /// Elastic flagella: the smallest surface gap between two rods (m; negative: overlap),
    /// `None` for rigid flagella or a single rod.
    pub min_gap: Option<f64>,
}

/// Output of a free run.
#[derive(Debug, Clone)]
pub struct FreeRun {
    /// Recorded samples.
    pub samples: Vec<FreeSample>,
    /// Snapshots for visualisation.
    pub frames: Vec<Frame>,
}

/// The free swimmer assembled from its parts.
#[derive(Debug, Clone)]
pub struct FreeModel {
    /// The robot.
    pub robot: Robot,
    /// Coupling.
    pub coupling: Coupling,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Initial conditions.
    pub setup: FreeSetup,
    /// Spin rates.
    pub spin: SpinSchedule,
    /// Time stepping.
    pub time: TimeStepping,
}

impl FreeModel {
    /// Loads about the COG; the resistance if coupled.
    pub fn load_request(&self) -> LoadRequest {
        LoadRequest {
            reference: Vec3::zeros(),
            resistance: self.coupling == Coupling::Coupled,
            check_condition: true,
        }
    }

    /// The drag matrix `D` of the body at a phase response (body frame, about the COG).
    pub fn drag_matrix(&self, response: &PhaseResponse) -> Mat6 {
        let coupled = self.coupling == Coupling::Coupled;
        let mut d = match &response.head {
            Some(head) => head.resistance,
            None => self.head_drag(coupled),
        };
        if let Some(k) = response.resistance {
            d += k;
        }
        d
    }

    /// The head's diagonal drag `diag(D_t, D_r)` (body frame, about the COG): the fitted
    /// paper factors, or with `coupled` the head-only ones.
    pub fn head_drag(&self, coupled: bool) -> Mat6 {
        let (t, r) = self.robot.head.drag(self.viscosity, coupled);
        Mat6::from_diagonal(&Vector6::new(t.x, t.y, t.z, r.x, r.y, r.z))
    }

    /// The generalised mass matrix `diag(m, m, m, J)`.
    pub fn mass_matrix(&self) -> Mat6 {
        let m = self.robot.head.mass;
        let j = self.robot.head.inertia;
        Mat6::from_diagonal(&Vector6::new(m, m, m, j[0], j[1], j[2]))
    }

    /// Gravity-buoyancy couple on the body (body frame, N m).
    pub fn righting_torque(&self, orientation: &UnitQuaternion<f64>) -> Vec3 {
        let up_in_body = orientation.inverse() * Vec3::z();
        self.robot.head.righting_stiffness() * Vec3::z().cross(&up_in_body)
    }

    /// Checks the model's parts (fields as in the run configuration).
    pub fn validate(&self) -> Result<()> {
        super::validate_parts(&self.time, &self.spin, &self.robot)?;
        crate::geometry::finite_point("free.position", &self.setup.position)
    }

    /// The snapshot of `state` for visualisation.
    pub fn frame(&self, time: f64, state: &FreeState, response: &PhaseResponse, omega: &[f64]) -> Frame {
        Frame {
            time,
            rotation: state.orientation,
            translation: state.position,
            filaments: response.filaments.clone(),
            densities: response.densities(omega),
            point_scalars: Vec::new(),
        }
    }

    /// Integrates the motion, recording a [`Frame`] every `frame_every` steps (0: none);
    /// `progress(step, total)` after every step.
    pub fn simulate(
        &self,
        loads: &mut dyn LoadProvider,
        frame_every: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<FreeRun> {
        self.validate()?;
        let steps = self.time.steps();
        let dt = self.time.dt;
        let overdamped = self.time.integrator == Integrator::Overdamped;
        let mut state = FreeState {
            position: self.setup.position,
            orientation: self.setup.orientation,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
        };
        // With a wall the loads at a new time level use the pose of the current one.
        let evaluate =
            |loads: &mut dyn LoadProvider, t: f64, state: &FreeState| -> Result<(PhaseResponse, Vec<f64>)> {
                loads.set_pose(&state.pose());
                let omega = self.spin.omega(t);
                let phase = self.robot.phase_after(&self.spin.turned(t));
                Ok((loads.response(&phase)?, omega))
            };
        let sample = |t: f64, state: &FreeState, response: &PhaseResponse, omega: &[f64]| {
            let l = response.loads(omega);
            FreeSample {
                time: t,
                state: *state,
                omega: omega.to_vec(),
                force: l.force,
                torque: l.torque,
                tips: Vec::new(),
                min_gap: None,
            }
        };
        let mut frames = Vec::new();
        let (response, omega) = evaluate(loads, 0.0, &state)?;
        if frame_every > 0 {
            frames.push(self.frame(0.0, &state, &response, &omega));
        }
        if overdamped {
            let nu = self.overdamped_velocity(&response, &omega, &state.orientation)?;
            state.velocity = Vec3::new(nu[0], nu[1], nu[2]);
            state.angular_velocity = Vec3::new(nu[3], nu[4], nu[5]);
        }
        let mut samples = vec![sample(0.0, &state, &response, &omega)];
        for n in 1..=steps {
            let t = (n as f64 * dt).min(self.time.duration);
            let h = t - (n - 1) as f64 * dt;
            let (response, omega) = evaluate(loads, t, &state)?;
            state = self.advance(&state, &response, &omega, h, t)?;
            if n % self.time.output_every == 0 || n == steps {
                samples.push(sample(t, &state, &response, &omega));
            }
            if frame_every > 0 && (n % frame_every == 0 || n == steps) {
                frames.push(self.frame(t, &state, &response, &omega));
            }
            progress(n, steps);
            crate::interrupt::check()?;
        }
        Ok(FreeRun { samples, frames })
    }

    /// One step of length `h` ending at time `t` with the loads `response` at the new phases
    /// and the rates `omega`: the semi-implicit Euler step of the module doc (or the
    /// overdamped velocity), the quaternion exponential, the position update.
    pub fn advance(
        &self,
        state: &FreeState,
        response: &PhaseResponse,
        omega: &[f64],
        h: f64,
        t: f64,
    ) -> Result<FreeState> {
        let nu = if self.time.integrator == Integrator::Overdamped {
            self.overdamped_velocity(response, omega, &state.orientation)?
        } else {
            let (f, tq) = response.loads(omega).total();
            self.inertial_velocity(state, &f, &tq, &self.drag_matrix(response), h)?
        };
        self.integrate_pose(state, &nu, h, t)
    }

    /// The body velocity at the end of a step of length `h` with inertia: the solution of
    /// `(M/dt + D) nu_{n+1} = M nu_n / dt + W + W_g(q_n) - gyro(nu_n)` for the driving wrench
    /// `W = (force, torque)` (body frame, about the COG) and the drag matrix `drag`.
    pub fn inertial_velocity(
        &self,
        state: &FreeState,
        force: &Vec3,
        torque: &Vec3,
        drag: &Mat6,
        h: f64,
    ) -> Result<Vector6<f64>> {
        let mass = self.mass_matrix();
        let tq = torque + self.righting_torque(&state.orientation);
        let v = state.velocity;
        let w = state.angular_velocity;
        let j = Vec3::from(self.robot.head.inertia);
        let momentum = mass * Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let gyro_force = self.robot.head.mass * w.cross(&v);
        let gyro_torque = w.cross(&j.component_mul(&w));
        let rhs = momentum / h
            + Vector6::new(
                force.x - gyro_force.x,
                force.y - gyro_force.y,
                force.z - gyro_force.z,
                tq.x - gyro_torque.x,
                tq.y - gyro_torque.y,
                tq.z - gyro_torque.z,
            );
        (mass / h + drag)
            .lu()
            .solve(&rhs)
            .ok_or_else(|| FlagellaError::non_finite("free-swimming velocity (singular drag)"))
    }

    /// The state after a step of length `h` ending at `t` with the body velocity `nu`:
    /// `q_{n+1} = q_n exp(W dt / 2)` (renormalised), `x_{n+1} = x_n + dt R(q_{n+1}) V`;
    /// refuses a non-finite state.
    pub fn integrate_pose(&self, state: &FreeState, nu: &Vector6<f64>, h: f64, t: f64) -> Result<FreeState> {
        let w = Vec3::new(nu[3], nu[4], nu[5]);
        let v = Vec3::new(nu[0], nu[1], nu[2]);
        let rotation = UnitQuaternion::from_scaled_axis(w * h);
        let orientation = UnitQuaternion::new_normalize((state.orientation * rotation).into_inner());
        let next = FreeState {
            position: state.position + h * (orientation * v),
            orientation,
            velocity: v,
            angular_velocity: w,
        };
        if !next
            .position
            .iter()
            .chain(v.iter())
            .chain(w.iter())
            .all(|c| c.is_finite())
        {
            return Err(FlagellaError::non_finite(format!(
                "free-swimming state at t = {t:.4} s"
            )));
        }
        Ok(next)
    }

    /// Overdamped body velocity `D^-1 (W_spin + W_g)`.
    pub fn overdamped_velocity(
        &self,
        response: &PhaseResponse,
        omega: &[f64],
        orientation: &UnitQuaternion<f64>,
    ) -> Result<Vector6<f64>> {
        let (f, t) = response.loads(omega).total();
        let t = t + self.righting_torque(orientation);
        self.drag_matrix(response)
            .lu()
            .solve(&Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z))
            .ok_or_else(|| FlagellaError::non_finite("free-swimming velocity (singular drag)"))
    }
}
