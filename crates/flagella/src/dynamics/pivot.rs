//! The pivot set-up: 1-DOF pitch `beta` about `y_B` through a pivot point (the paper's
//! steering joint, eq. `I_y beta'' = T_r + T_m + T_tail`).
//!
//! `I_p beta'' = -c beta' - m g r_m sin(beta) + tau(t)` with
//!
//! * `I_p = I_y + m |p|^2`, the head's inertia about the pivot `p` (parallel axes, `p` from
//!   the COG in the `x_B z_B` plane);
//! * `c = D_r,y + D_t,x p_z^2 + D_t,z p_x^2` from the head's drag (paper coupling: the fitted
//!   `C_r 8 pi mu h^3 + C_t 6 pi mu r_h |p|^2` of the cylinder) or, coupled, the head-only
//!   drag plus the flagella's own resistance `K_{yy}` to rotation about the pivot; with the
//!   head as a surface (`[head] hydrodynamics = "surface"`) the head's share of the robot's
//!   resistance about the pivot, `K_head,yy`, replaces the drag, and the torque of the flow
//!   the flagella drive on the head joins `tau`;
//! * `tau(t)` the exact `y_B` torque about the pivot of the spin-induced flagellar forces of
//!   all flagella. The paper's approximation, point forces at the flagella's axes
//!   (`((f1 - f2) x d/2)_y` for its pair), is reported beside it.
//!
//! The flagellar loads depend only on the phases, so the steady state solves
//! `m g r_m sin(beta_ss) = <tau>` with the period-averaged torque.

use super::frame::Frame;
use super::integrator::{step, Integrator, PitchCoefficients, PitchState, TimeStepping};
use super::loads::{LoadProvider, LoadRequest, PhaseResponse};
use super::Coupling;
use crate::body::{Robot, SpinSchedule};
use crate::error::SolveError;
use crate::{FlagellaError, Result, Vec3};
use std::f64::consts::PI;

/// The pivot experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct PivotSetup {
    /// Pivot point in the body frame (m), in the `x_B z_B` plane.
    pub pivot: Vec3,
    /// Initial pitch (rad).
    pub initial_pitch: f64,
    /// Initial pitch rate (rad/s).
    pub initial_rate: f64,
}

impl Default for PivotSetup {
    fn default() -> Self {
        PivotSetup {
            pivot: Vec3::zeros(),
            initial_pitch: 0.0,
            initial_rate: 0.0,
        }
    }
}

/// One recorded time level.
#[derive(Debug, Clone, PartialEq)]
pub struct PivotSample {
    /// Time (s).
    pub time: f64,
    /// Pitch (rad).
    pub beta: f64,
    /// Pitch rate (rad/s).
    pub rate: f64,
    /// Spin rates (rad/s).
    pub omega: Vec<f64>,
    /// Spin-induced force on the body from each flagellum, body frame (N).
    pub force: Vec<Vec3>,
    /// Spin-induced torque on the body from each flagellum about the pivot, body frame (N m).
    pub torque: Vec<Vec3>,
    /// Total flagellar torque about the pivot, `y_B` component, including the coupled
    /// model's resistance to the pitch rate (N m).
    pub torque_y: f64,
    /// The paper's approximation: point forces at the axes, `((f1 - f2) x d/2)_y` (N m).
    pub torque_approx_y: f64,
    /// Total rotational damping `c` at this time (N m s).
    pub damping: f64,
    /// Tip (free end) of each elastic flagellum, lab frame (origin at the pivot; m); empty
    /// for rigid flagella.
    pub tips: Vec<Vec3>,
    /// Elastic flagella: the smallest surface gap between two rods (m; negative: overlap),
    /// `None` for rigid flagella or a single rod.
    pub min_gap: Option<f64>,
}

/// The pivot model assembled from its parts.
#[derive(Debug, Clone)]
pub struct PivotModel {
    /// The robot.
    pub robot: Robot,
    /// Coupling.
    pub coupling: Coupling,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// The experiment.
    pub setup: PivotSetup,
    /// Spin rates.
    pub spin: SpinSchedule,
    /// Time stepping.
    pub time: TimeStepping,
}

/// Output of a pivot run.
#[derive(Debug, Clone)]
pub struct PivotRun {
    /// Recorded samples (every `output_every` steps, plus the first and the last).
    pub samples: Vec<PivotSample>,
    /// Snapshots for visualisation.
    pub frames: Vec<Frame>,
}

impl PivotModel {
    /// The load request of this model (about the pivot; resistance if coupled).
    pub fn load_request(&self) -> LoadRequest {
        LoadRequest {
            reference: self.setup.pivot,
            resistance: self.coupling == Coupling::Coupled,
            check_condition: true,
        }
    }

    /// Moment of inertia about the pivot axis (kg m^2).
    pub fn inertia(&self) -> f64 {
        let p = self.setup.pivot;
        self.robot.head.inertia[1] + self.robot.head.mass * (p.x * p.x + p.z * p.z)
    }

    /// The robot's pose at pitch `beta`: body to inertial, `x_I = R_y(beta) (x_B - p)`.
    pub fn pose(&self, beta: f64) -> nalgebra::Isometry3<f64> {
        let rotation = nalgebra::UnitQuaternion::from_axis_angle(&Vec3::y_axis(), beta);
        nalgebra::Isometry3::from_parts((-(rotation * self.setup.pivot)).into(), rotation)
    }

    /// Head damping about the pivot axis (N m s) of the drag model.
    pub fn head_damping(&self) -> f64 {
        let coupled = self.coupling == Coupling::Coupled;
        let p = self.setup.pivot;
        let (translation, rotation) = self.robot.head.drag(self.viscosity, coupled);
        rotation.y + translation.x * p.z * p.z + translation.z * p.x * p.x
    }

    /// Driving torque and damping of the pitch equation from a phase response.
    pub fn torque_and_damping(&self, response: &PhaseResponse, omega: &[f64]) -> (f64, f64) {
        let loads = response.loads(omega);
        let tau = loads.torque.iter().fold(0.0, |s, t| s + t.y);
        let flagella = response.resistance.map_or(0.0, |k| k[(4, 4)]);
        match &response.head {
            Some(head) => (tau + loads.head.1.y, head.resistance[(4, 4)] + flagella),
            None => (tau, self.head_damping() + flagella),
        }
    }

    /// The paper's approximate tail torque about `y_B`: each flagellum's force applied at
    /// its axis's lateral offset from `z_B`, `sum_j (a_j,perp x f_j)_y`; for the paper's pair
    /// `((f1 - f2) x d/2)_y`.
    pub fn approximate_torque_y(&self, force: &[Vec3]) -> f64 {
        self.robot.flagella.iter().zip(force).fold(0.0, |s, (f, force)| {
            let lever = Vec3::new(f.position.x, f.position.y, 0.0);
            s + lever.cross(force).y
        })
    }

    /// The pitch equation's coefficients at one time level: the response at the current
    /// phases, the rates `omega` and an external torque about `y_B` (N m).
    pub fn coefficients(
        &self,
        response: &PhaseResponse,
        omega: &[f64],
        external_torque: f64,
    ) -> PitchCoefficients {
        let (torque, damping) = self.torque_and_damping(response, omega);
        PitchCoefficients {
            inertia: self.inertia(),
            damping,
            stiffness: self.robot.head.righting_stiffness(),
            torque: torque + external_torque,
        }
    }

    /// The initial state: the set-up's pitch and rate (the overdamped limit starts on its
    /// slow manifold, `c beta' = tau - k sin(beta)`).
    pub fn initial_state(&self, coefficients: &PitchCoefficients) -> PitchState {
        let beta = self.setup.initial_pitch;
        let rate = if self.time.integrator == Integrator::Overdamped {
            (coefficients.torque - coefficients.stiffness * beta.sin()) / coefficients.damping
        } else {
            self.setup.initial_rate
        };
        PitchState { beta, rate }
    }

    /// One step of length `h` ending at `t`, from `state` (and `previous`, the level before,
    /// for BDF2) with the coefficients `old` at the current and `new` at the new time level.
    /// A step shorter than `dt` (the last one) restarts BDF2 with implicit Euler. Shared by
    /// [`simulate`](Self::simulate) and the closed-loop controllers.
    pub fn advance(
        &self,
        previous: Option<PitchState>,
        state: PitchState,
        old: &PitchCoefficients,
        new: &PitchCoefficients,
        h: f64,
        t: f64,
    ) -> Result<PitchState> {
        let dt = self.time.dt;
        let previous = if (h - dt).abs() < 1e-12 * dt {
            previous
        } else {
            None
        };
        let next = step(self.time.integrator, h, previous, state, old, new);
        if !next.beta.is_finite() || !next.rate.is_finite() || next.rate.abs() > 1e6 {
            // Explicit Euler is stable for dt < 2 I / c; the implicit schemes for any dt.
            let limit =
                (self.time.integrator == Integrator::ExplicitEuler).then(|| 2.0 * new.inertia / new.damping);
            return Err(SolveError::Diverged {
                what: format!("the pitch integration ({})", self.time.integrator.name()),
                time: t,
                dt,
                limit,
            }
            .into());
        }
        Ok(next)
    }

    /// The snapshot at pitch `beta`: the inertial origin is the pivot, `x_I = R_y(beta) (x_B - p)`.
    pub fn frame(&self, time: f64, beta: f64, response: &PhaseResponse, omega: &[f64]) -> Frame {
        let pose = self.pose(beta);
        Frame {
            time,
            rotation: pose.rotation,
            translation: pose.translation.vector,
            filaments: response.filaments.clone(),
            densities: response.densities(omega),
            point_scalars: Vec::new(),
        }
    }

    /// Checks the model's parts (fields as in the run configuration).
    pub fn validate(&self) -> Result<()> {
        super::validate_parts(&self.time, &self.spin, &self.robot)?;
        let p = self.setup.pivot;
        crate::geometry::finite_point("pivot.point", &p)?;
        crate::error::require_finite("pivot.initial_pitch", self.setup.initial_pitch)?;
        crate::error::require_finite("pivot.initial_rate", self.setup.initial_rate)?;
        if p.y != 0.0 {
            return Err(FlagellaError::invalid(
                "pivot.point",
                format!("{p:?}"),
                "the pivot must lie in the x_B z_B plane (y = 0)",
            ));
        }
        Ok(())
    }

    /// Integrates the pitch equation. `frame_every` (steps) controls the snapshots (0: none);
    /// `progress(step, total)` is called after every step.
    pub fn simulate(
        &self,
        loads: &mut dyn LoadProvider,
        frame_every: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<PivotRun> {
        self.validate()?;
        let steps = self.time.steps();
        let dt = self.time.dt;
        // With a wall the loads depend on the pitch: the new level's use the pitch of the
        // current one (lagged by a step).
        let evaluate = |loads: &mut dyn LoadProvider,
                        t: f64,
                        beta: f64|
         -> Result<(PhaseResponse, Vec<f64>, PitchCoefficients)> {
            loads.set_pose(&self.pose(beta));
            let omega = self.spin.omega(t);
            let response = loads.response(&self.robot.phase_after(&self.spin.turned(t)))?;
            let coefficients = self.coefficients(&response, &omega, 0.0);
            Ok((response, omega, coefficients))
        };
        let (mut response, mut omega, mut coefficients) = evaluate(loads, 0.0, self.setup.initial_pitch)?;
        let mut state = self.initial_state(&coefficients);
        let mut samples = vec![self.sample(0.0, &state, &response, &omega, &coefficients, 0.0)];
        let mut frames = Vec::new();
        if frame_every > 0 {
            frames.push(self.frame(0.0, state.beta, &response, &omega));
        }
        let mut previous: Option<PitchState> = None;
        for n in 1..=steps {
            let t = (n as f64 * dt).min(self.time.duration);
            let h = t - (n - 1) as f64 * dt;
            let (new_response, new_omega, new_coefficients) = evaluate(loads, t, state.beta)?;
            let next = self.advance(previous, state, &coefficients, &new_coefficients, h, t)?;
            previous = Some(state);
            state = next;
            response = new_response;
            omega = new_omega;
            coefficients = new_coefficients;
            if n % self.time.output_every == 0 || n == steps {
                samples.push(self.sample(t, &state, &response, &omega, &coefficients, 0.0));
            }
            if frame_every > 0 && (n % frame_every == 0 || n == steps) {
                frames.push(self.frame(t, state.beta, &response, &omega));
            }
            progress(n, steps);
            crate::interrupt::check()?;
        }
        Ok(PivotRun { samples, frames })
    }

    /// The sample at one time level; `torque_y` is the flagella's torque (without the
    /// `external_torque` about `y_B`), with the coupled model's resistance to the pitch rate.
    pub fn sample(
        &self,
        t: f64,
        state: &PitchState,
        response: &PhaseResponse,
        omega: &[f64],
        coefficients: &PitchCoefficients,
        external_torque: f64,
    ) -> PivotSample {
        let l = response.loads(omega);
        let resistance_torque = response.resistance.map_or(0.0, |k| -k[(4, 4)] * state.rate);
        PivotSample {
            time: t,
            beta: state.beta,
            rate: state.rate,
            omega: omega.to_vec(),
            torque_y: coefficients.torque - external_torque + resistance_torque,
            torque_approx_y: self.approximate_torque_y(&l.force),
            force: l.force,
            torque: l.torque,
            damping: coefficients.damping,
            tips: Vec::new(),
            min_gap: None,
        }
    }

    /// Period average of the driving torque and the damping for constant rates `omega`.
    ///
    /// When every non-zero rate has the same magnitude `w`, the configuration repeats after
    /// `2 pi / w`: `samples` equispaced times of that period (spectrally accurate for the
    /// periodic loads). With two distinct magnitudes the long-time average runs over the two
    /// groups' phases independently (`samples^2` points of the 2-torus); more than two
    /// distinct magnitudes are refused.
    pub fn period_average(
        &self,
        loads: &mut dyn LoadProvider,
        omega: &[f64],
        samples: usize,
    ) -> Result<PeriodAverage> {
        let n = self.robot.count();
        let mut torque = Vec::new();
        let mut damping = Vec::new();
        let mut thrust = vec![0.0; n];
        let mut head_thrust = 0.0;
        let mut push = |response: &PhaseResponse, this: &Self| {
            let (t, c) = this.torque_and_damping(response, omega);
            torque.push(t);
            damping.push(c);
            let l = response.loads(omega);
            for (sum, f) in thrust.iter_mut().zip(&l.force) {
                *sum += f.z;
            }
            head_thrust += l.head.0.z;
        };
        let largest = omega.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        let equal = omega
            .iter()
            .all(|w| *w == 0.0 || (w.abs() - largest).abs() <= 1e-12 * largest);
        if equal {
            let period = if largest > 0.0 { 2.0 * PI / largest } else { 1.0 };
            for m in 0..samples {
                let t = period * m as f64 / samples as f64;
                let turned: Vec<f64> = omega.iter().map(|w| w * t).collect();
                push(&loads.response(&self.robot.phase_after(&turned))?, self);
            }
        } else {
            // Two groups of equal |omega|: each group's phases move together.
            let mut magnitudes: Vec<f64> = Vec::new();
            for w in omega.iter().filter(|w| **w != 0.0) {
                if !magnitudes
                    .iter()
                    .any(|m| (m - w.abs()).abs() <= 1e-12 * m.max(w.abs()))
                {
                    magnitudes.push(w.abs());
                }
            }
            if magnitudes.len() > 2 {
                return Err(FlagellaError::invalid(
                    "flagellum",
                    format!("{} distinct spin magnitudes", magnitudes.len()),
                    "period averages need at most two distinct |omega| (the phase torus is sampled \
                     on a grid of samples^groups points)",
                ));
            }
            let group = |w: f64| {
                magnitudes
                    .iter()
                    .position(|m| (m - w.abs()).abs() <= 1e-12 * m.max(w.abs()))
            };
            for a in 0..samples {
                for b in 0..samples {
                    let angle = [
                        2.0 * PI * a as f64 / samples as f64,
                        2.0 * PI * b as f64 / samples as f64,
                    ];
                    let turned: Vec<f64> = omega
                        .iter()
                        .map(|w| group(*w).map_or(0.0, |g| w.signum() * angle[g]))
                        .collect();
                    push(&loads.response(&self.robot.phase_after(&turned))?, self);
                }
            }
        }
        let count = torque.len() as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / count;
        let inverse_damping: Vec<f64> = damping.iter().map(|c| 1.0 / c).collect();
        let weighted: Vec<f64> = torque.iter().zip(&damping).map(|(t, c)| t / c).collect();
        let max = torque.iter().cloned().fold(f64::MIN, f64::max);
        let min = torque.iter().cloned().fold(f64::MAX, f64::min);
        Ok(PeriodAverage {
            torque_y: mean(&torque),
            torque_amplitude: 0.5 * (max - min),
            damping: mean(&damping),
            torque_over_damping: mean(&weighted),
            inverse_damping: mean(&inverse_damping),
            thrust: thrust.iter().map(|t| t / count).collect(),
            head_thrust: head_thrust / count,
        })
    }

    /// The analytic steady state of the model for constant rates. The mean pitch rate
    /// vanishes on the plateau; with the loads oscillating fast compared with the relaxation
    /// (`omega tau_c >> 1`) the rate follows `c(t) beta' = tau(t) - k sin(beta)`, so
    /// `k sin(beta_ss) = <tau / c> / <1 / c>`: the period-averaged torque, weighted by the
    /// phase-dependent mobility (the plain `<tau>` when `c` is constant, as in the paper
    /// coupling). The linearised relaxation time is `<c> / (k cos(beta_ss))`.
    pub fn steady_state(&self, average: &PeriodAverage) -> Result<SteadyState> {
        let k = self.robot.head.righting_stiffness();
        let effective = average.torque_over_damping / average.inverse_damping;
        let ratio = effective / k;
        if ratio.is_nan() || ratio.abs() > 1.0 {
            return Err(FlagellaError::unreachable(
                format!(
                    "the mean flagellar torque {effective:.4e} N m exceeds the largest righting moment \
                     m g r_m = {k:.4e} N m: the robot tumbles over without a steady pitch"
                ),
                Some(k),
            ));
        }
        let beta = ratio.asin();
        Ok(SteadyState {
            pitch: beta,
            torque: effective,
            time_constant: average.damping / (k * beta.cos()),
        })
    }
}

/// Period-averaged loads.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodAverage {
    /// Mean driving torque about `y_B` (N m).
    pub torque_y: f64,
    /// Half the peak-to-peak oscillation of the driving torque (N m).
    pub torque_amplitude: f64,
    /// Mean damping (N m s).
    pub damping: f64,
    /// Mean of torque over damping (rad/s).
    pub torque_over_damping: f64,
    /// Mean of the inverse damping (1/(N m s)).
    pub inverse_damping: f64,
    /// Mean thrust (`z_B` force on the body) of each flagellum (N).
    pub thrust: Vec<f64>,
    /// Mean `z_B` force on the head surface from the flow the flagella drive (N; zero for
    /// the drag model).
    pub head_thrust: f64,
}

/// The analytic steady state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// Steady pitch (rad).
    pub pitch: f64,
    /// The effective mean torque balanced by the righting moment (N m).
    pub torque: f64,
    /// Linearised relaxation time (s).
    pub time_constant: f64,
}
