//! The free-swimming head with elastic flagella: the head's 6-DOF rigid-body motion as the
//! rigid free swimmer's ([`super::free`]) while its rods, clamped to it and turned by the
//! motors, are advanced by their implicit step ([`super::elastic`]).
//!
//! With body-frame velocities `nu = [V_B; W_B]` of the COG, mass matrix `M = diag(m, m, m, J)`
//! and the head-only drag `D_head = diag(D_t, D_r)` (the coupled model's head factors: the
//! rods resist the head's motion through their own drag), each step `n -> n + 1` is
//!
//! 1. `(M/dt + D_head) nu_{n+1} = M nu_n / dt + W_rods,n + W_g(q_n) - gyro(nu_n)`
//!    ([`FreeModel::inertial_velocity`]), `W_g` the gravity-buoyancy couple of the offset
//!    centre of mass, `gyro = [m W x V; W x J W]`;
//! 2. `q_{n+1} = q_n exp(W_{n+1} dt / 2)`, `x_{n+1} = x_n + dt R(q_{n+1}) V_{n+1}`
//!    ([`FreeModel::integrate_pose`]);
//! 3. the clamps move with the head to `(x_{n+1}, q_{n+1})` and the rods take their implicit
//!    step; minus the constraint forces on their clamped edges ([`head_loads`]), taken about
//!    the COG and into the body frame, are the wrench `W_rods,n+1` of the next step.
//!
//! Partitioned coupling, as on the pivot ([`super::elastic_pivot`]): the rods' resistance
//! `R` to the head's velocity (6x6, body frame, about the COG) enters lagged, and so does the
//! rods' own inertia `M_rods` (their lumped masses carried by the head's rigid motion: the
//! constraint forces include the force that accelerated them). For one direction `k` with a
//! stiff rod the head velocity then obeys
//! `(M_k/dt + D_k) nu_{n+1} = (M_k/dt - R_k) nu_n - M_rods,k (nu_n - nu_{n-1}) / dt`, whose
//! roots stay in the unit circle while `M_rods,k < M_k` and
//! `dt < 2 (M_k - M_rods,k) / (R_k - D_k)`. With the translation-rotation coupling of the
//! rods the directions mix; the binding rate is the largest eigenvalue `lambda_max` of
//! `(M - M_rods)^-1 R` (`>= max_k R_k / (M_k - M_rods,k)`). The run requires
//! `dt <= 1 / lambda_max` from the resistive-force estimate of `R` at the start
//! ([`StabilityLimit`]: a factor two of margin, covering RSS drag up to twice the RFT value),
//! refuses rods heavier than the head (`M - M_rods` not positive definite) and the overdamped
//! integrator (no head inertia to carry the lag). Measured for the paper's robot (two 3-turn
//! helices, E 1e12 Pa, RFT, docs/elastic.md): limit 5.59e-3 s massless, stable at 12 ms and
//! unstable at 13 ms; 2.70e-3 s at density 1000 kg/m^3, stable at 6.0 ms, unstable at 6.5 ms.

use super::elastic::{head_loads, ElasticModel, ElasticRods, HeadPose};
use super::free::{FreeModel, FreeRun, FreeSample, FreeState};
use super::integrator::Integrator;
use crate::elastic::system::SystemReport;
use crate::{FlagellaError, Mat6, Result, Vec3};

/// The free swimmer with elastic flagella.
#[derive(Debug, Clone)]
pub struct ElasticFree {
    /// The rods.
    pub elastic: ElasticModel,
    /// The free head (its `coupling` is replaced by the head-only drag).
    pub free: FreeModel,
}

/// The time-step limit of the partitioned coupling at the start of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityLimit {
    /// `(M_k - M_rods,k) / R_k` per body direction (translation x, y, z; rotation x, y, z)
    /// (s), `R_k` and `M_rods,k` the diagonals of the rods' RFT resistance and lumped mass
    /// about the COG.
    pub directions: [f64; 6],
    /// `1 / lambda_max((M - M_rods)^-1 R)` (s): the largest step a run accepts.
    pub limit: f64,
}

/// The head's pose of a free state: lab `x = R(q) x_B + x_COG`.
pub fn pose(state: &FreeState) -> HeadPose {
    HeadPose {
        rotation: state.orientation,
        origin: -(state.orientation.inverse() * state.position),
    }
}

impl ElasticFree {
    /// The rods' RFT resistance `R` and lumped mass `M_rods` for unit head velocities about
    /// the COG, body-frame directions (N s/m, N s, N m s; kg, kg m, kg m^2): `u_a^T D u_b` and
    /// `u_a^T M u_b` with `u = R(q) e_k` (translation) and `(R(q) e_k) x (x - x_COG)` (rotation)
    /// at the nodes.
    pub fn rod_matrices(&self, rods: &ElasticRods, state: &FreeState) -> Result<(Mat6, Mat6)> {
        let q = state.orientation;
        let c = state.position;
        let e: [Vec3; 3] = std::array::from_fn(|k| q * Vec3::ith(k, 1.0));
        let translation = |k: usize| move |_: &Vec3| e[k];
        let rotation = |k: usize| move |x: &Vec3| e[k].cross(&(x - c));
        let (t0, t1, t2) = (translation(0), translation(1), translation(2));
        let (r0, r1, r2) = (rotation(0), rotation(1), rotation(2));
        let fields: [&dyn Fn(&Vec3) -> Vec3; 6] = [&t0, &t1, &t2, &r0, &r1, &r2];
        let (r, m) = rods.rigid_motion_matrices(&fields, self.free.time.dt)?;
        Ok((Mat6::from_fn(|a, b| r[(a, b)]), Mat6::from_fn(|a, b| m[(a, b)])))
    }

    /// The coupling's time-step limit for the rods `rods` at `state` (module doc); refuses
    /// rods whose lagged inertia alone would make the coupling unstable.
    pub fn stability_limit(&self, rods: &ElasticRods, state: &FreeState) -> Result<StabilityLimit> {
        let (r, rod_mass) = self.rod_matrices(rods, state)?;
        let m = self.free.mass_matrix() - rod_mass;
        let directions = std::array::from_fn(|k| m[(k, k)] / r[(k, k)]);
        // With M - M_rods = L L^T, L^-1 R L^-T is symmetric with the eigenvalues of
        // (M - M_rods)^-1 R.
        let l = m.cholesky().map(|c| c.l()).ok_or_else(|| {
            FlagellaError::invalid(
                "flagellum.elastic.density",
                "rods heavier than the head",
                "rods whose mass (about the COG, in some direction) is less than the head's: the \
                 rods' inertia enters the free head's coupling lagged",
            )
        })?;
        let inverse = l
            .try_inverse()
            .ok_or_else(|| FlagellaError::non_finite("the free head's mass matrix"))?;
        let s = inverse * r * inverse.transpose();
        let s = (s + s.transpose()) * 0.5;
        let lambda = s.symmetric_eigen().eigenvalues.max();
        Ok(StabilityLimit {
            directions,
            limit: 1.0 / lambda,
        })
    }

    fn initial_state(&self) -> FreeState {
        FreeState {
            position: self.free.setup.position,
            orientation: self.free.setup.orientation,
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
        }
    }

    /// Checks the set-up and the time step against the coupling's stability limit.
    pub fn validate(&self) -> Result<()> {
        self.elastic.validate()?;
        self.free.validate()?;
        if self.free.time.integrator == Integrator::Overdamped {
            return Err(FlagellaError::invalid(
                "time.integrator",
                "overdamped",
                "elastic flagella on the free head need the head's inertia (the rods' wrench enters \
                 lagged): use \"bdf2\", \"implicit-euler\" or \"explicit-euler\" (the free head always \
                 takes semi-implicit Euler steps)",
            ));
        }
        let state = self.initial_state();
        let rods = self.elastic.rods(&pose(&state))?;
        let limit = self.stability_limit(&rods, &state)?;
        if self.free.time.dt > limit.limit {
            let d = limit.directions;
            return Err(FlagellaError::invalid(
                "time.dt",
                self.free.time.dt,
                format!(
                    "a step the free head's partitioned coupling with elastic flagella can take: \
                     time.dt <= 1 / lambda_max((M - M_rods)^-1 R) = {:.4e} s (M the head's mass and \
                     inertia, M_rods and R the rods' mass and resistance for the head's motion about \
                     the COG; per direction (M_k - M_rods,k) / R_k \
                     = {:.4e}, {:.4e}, {:.4e} s in translation x, y, z and {:.4e}, {:.4e}, {:.4e} s \
                     in rotation x, y, z)",
                    limit.limit, d[0], d[1], d[2], d[3], d[4], d[5]
                ),
            ));
        }
        Ok(())
    }

    /// The rods' loads on the head from a step's constraint forces: force and torque about
    /// the COG of each rod, body frame.
    fn loads(&self, rods: &ElasticRods, report: &SystemReport, state: &FreeState) -> (Vec<Vec3>, Vec<Vec3>) {
        let (force, torque) = head_loads(rods, report);
        let to_body = |v: Vec3| state.orientation.inverse_transform_vector(&v);
        let torque = torque
            .iter()
            .zip(&force)
            .map(|(t, f)| to_body(t - state.position.cross(f)))
            .collect();
        (force.into_iter().map(to_body).collect(), torque)
    }

    /// Runs the free swimmer with elastic flagella; samples as the rigid free swimmer's, with
    /// the tips and gaps.
    pub fn simulate(&self, frame_every: usize, progress: &mut dyn FnMut(usize, usize)) -> Result<FreeRun> {
        self.validate()?;
        let time = &self.free.time;
        let (steps, dt) = (time.steps(), time.dt);
        let mut state = self.initial_state();
        let mut rods = self.elastic.rods(&pose(&state))?;
        let drag = self.free.head_drag(true);
        let zero = vec![Vec3::zeros(); self.free.robot.count()];
        let (mut force, mut torque) = (zero.clone(), zero);
        let mut samples = vec![self.sample(&rods, &state, &force, &torque)];
        let mut frames = Vec::new();
        if frame_every > 0 {
            frames.push(self.elastic.body_frame(&rods, &pose(&state), None));
        }
        for step in 1..=steps {
            let t = step as f64 * dt;
            let total = |v: &[Vec3]| v.iter().fold(Vec3::zeros(), |a, b| a + b);
            let nu = self
                .free
                .inertial_velocity(&state, &total(&force), &total(&torque), &drag, dt)?;
            state = self.free.integrate_pose(&state, &nu, dt, t)?;
            let report = rods.step(&self.elastic, &pose(&state))?;
            (force, torque) = self.loads(&rods, &report, &state);
            if step % time.output_every == 0 || step == steps {
                samples.push(self.sample(&rods, &state, &force, &torque));
            }
            if frame_every > 0 && (step % frame_every == 0 || step == steps) {
                frames.push(self.elastic.body_frame(&rods, &pose(&state), Some(&report)));
            }
            progress(step, steps);
            crate::interrupt::check()?;
        }
        Ok(FreeRun { samples, frames })
    }

    fn sample(&self, rods: &ElasticRods, state: &FreeState, force: &[Vec3], torque: &[Vec3]) -> FreeSample {
        let time = rods.states[0].time;
        FreeSample {
            time,
            state: *state,
            omega: self.elastic.spin.omega(time),
            force: force.to_vec(),
            torque: torque.to_vec(),
            tips: rods.tips(),
            min_gap: rods.min_gap(),
        }
    }
}
