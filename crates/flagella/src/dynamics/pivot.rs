//! The pivot set-up: 1-DOF pitch `beta` about `y_B` through a pivot point (the paper's
//! steering joint, eq. `I_y beta'' = T_r + T_m + T_tail`).
//!
//! `I_p beta'' = -c beta' - m g r_m sin(beta) + tau(t)` with
//!
//! * `I_p = I_y + m |p|^2`, the head's inertia about the pivot `p` (parallel axes, `p` from
//!   the COG in the `x_B z_B` plane);
//! * `c = C_r 8 pi mu h^3 + C_t 6 pi mu r_h |p|^2` (paper coupling) or, coupled, the head-only
//!   coefficients plus the flagella's own resistance `K_{yy}` to rotation about the pivot;
//! * `tau(t)` the exact `y_B` torque about the pivot of the spin-induced flagellar forces.
//!   The paper's approximation `((f1 - f2) x d/2)_y` is reported beside it.
//!
//! The flagellar loads depend only on the phases, so the steady state solves
//! `m g r_m sin(beta_ss) = <tau>` with the period-averaged torque.

use super::integrator::{step, Integrator, PitchCoefficients, PitchState};
use super::loads::{LoadProvider, LoadRequest, PhaseResponse};
use super::Coupling;
use crate::body::{Robot, SpinSchedule};
use crate::error::require_positive;
use crate::geometry::Filament;
use crate::{FlagellaError, Result, Vec3};

/// Time-stepping parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepping {
    /// Step (s).
    pub dt: f64,
    /// Duration (s).
    pub duration: f64,
    /// Scheme.
    pub integrator: Integrator,
    /// Record every this many steps.
    pub output_every: usize,
}

impl TimeStepping {
    /// Range checks.
    pub fn validate(&self) -> Result<()> {
        require_positive("time.dt", self.dt)?;
        require_positive("time.duration", self.duration)?;
        if self.dt > self.duration {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.dt,
                format!("must not exceed time.duration = {}", self.duration),
            ));
        }
        if self.output_every == 0 {
            return Err(FlagellaError::invalid(
                "time.output_every",
                0,
                "must be at least 1",
            ));
        }
        if self.duration / self.dt > 5e7 {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.dt,
                "more than 5e7 steps: use a larger dt",
            ));
        }
        Ok(())
    }

    /// Number of steps.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt - 1e-9).ceil() as usize
    }
}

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
    pub omega: [f64; 2],
    /// Spin-induced force on the body from each flagellum, body frame (N).
    pub force: [Vec3; 2],
    /// Spin-induced torque on the body from each flagellum about the pivot, body frame (N m).
    pub torque: [Vec3; 2],
    /// Total flagellar torque about the pivot, `y_B` component, including the coupled
    /// model's resistance to the pitch rate (N m).
    pub torque_y: f64,
    /// The paper's approximation `((f1 - f2) x d/2)_y` (N m).
    pub torque_approx_y: f64,
    /// Total rotational damping `c` at this time (N m s).
    pub damping: f64,
}

/// A body-frame snapshot for visualisation, with the pose mapping body to inertial
/// coordinates: `x_I = rotation x_B + translation`.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Time (s).
    pub time: f64,
    /// Orientation of the body (body to inertial).
    pub rotation: nalgebra::UnitQuaternion<f64>,
    /// Inertial position of the body-frame origin (m).
    pub translation: Vec3,
    /// Flagella, body frame.
    pub filaments: Vec<Filament>,
    /// Force densities exerted on the fluid (N/m) at their nodes.
    pub densities: Vec<Vec<Vec3>>,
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

    /// Head damping about the pivot axis (N m s).
    pub fn head_damping(&self) -> f64 {
        let coupled = self.coupling == Coupling::Coupled;
        let p = self.setup.pivot;
        self.robot.head.rotational_drag(self.viscosity, coupled)
            + self.robot.head.translational_drag(self.viscosity, coupled) * (p.x * p.x + p.z * p.z)
    }

    /// Driving torque and damping of the pitch equation from a phase response.
    pub fn torque_and_damping(&self, response: &PhaseResponse, omega: [f64; 2]) -> (f64, f64) {
        let loads = response.loads(omega);
        let tau = loads.torque[0].y + loads.torque[1].y;
        let flagella = response.resistance.map_or(0.0, |k| k[(4, 4)]);
        (tau, self.head_damping() + flagella)
    }

    /// The paper's approximate tail torque `((f1 - f2) x d/2)_y` with `d/2` along `x_B`.
    pub fn approximate_torque_y(&self, force: &[Vec3; 2]) -> f64 {
        let half = Vec3::new(0.5 * self.robot.spacing, 0.0, 0.0);
        half.cross(&(force[0] - force[1])).y
    }

    /// Integrates the pitch equation. `frame_every` (steps) controls the snapshots (0: none);
    /// `progress(step, total)` is called after every step.
    pub fn simulate(
        &self,
        loads: &mut dyn LoadProvider,
        frame_every: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<PivotRun> {
        self.time.validate()?;
        self.spin.validate()?;
        self.robot.validate()?;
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
        let steps = self.time.steps();
        let dt = self.time.dt;
        let inertia = self.inertia();
        let stiffness = self.robot.head.righting_stiffness();
        let evaluate =
            |loads: &mut dyn LoadProvider, t: f64| -> Result<(PhaseResponse, [f64; 2], PitchCoefficients)> {
                let omega = self.spin.omega(t);
                let phase = self.robot.phase_after(self.spin.turned(t));
                let response = loads.response(phase)?;
                let (torque, damping) = self.torque_and_damping(&response, omega);
                Ok((
                    response,
                    omega,
                    PitchCoefficients {
                        inertia,
                        damping,
                        stiffness,
                        torque,
                    },
                ))
            };
        let record = |t: f64,
                      state: &PitchState,
                      response: &PhaseResponse,
                      omega: [f64; 2],
                      coefficients: &PitchCoefficients| {
            let l = response.loads(omega);
            let resistance_torque = response.resistance.map_or(0.0, |k| -k[(4, 4)] * state.rate);
            PivotSample {
                time: t,
                beta: state.beta,
                rate: state.rate,
                omega,
                force: l.force,
                torque: l.torque,
                torque_y: coefficients.torque + resistance_torque,
                torque_approx_y: self.approximate_torque_y(&l.force),
                damping: coefficients.damping,
            }
        };
        let frame = |t: f64, state: &PitchState, response: &PhaseResponse, omega: [f64; 2]| {
            // The inertial origin is the pivot: x_I = R_y(beta) (x_B - p).
            let rotation = nalgebra::UnitQuaternion::from_axis_angle(&Vec3::y_axis(), state.beta);
            Frame {
                time: t,
                rotation,
                translation: -(rotation * p),
                filaments: response.filaments.clone(),
                densities: response.densities(omega),
            }
        };
        let mut state = PitchState {
            beta: self.setup.initial_pitch,
            rate: if self.time.integrator == Integrator::Overdamped {
                0.0
            } else {
                self.setup.initial_rate
            },
        };
        let (mut response, mut omega, mut coefficients) = evaluate(loads, 0.0)?;
        if self.time.integrator == Integrator::Overdamped {
            state.rate = (coefficients.torque - stiffness * state.beta.sin()) / coefficients.damping;
        }
        let mut samples = vec![record(0.0, &state, &response, omega, &coefficients)];
        let mut frames = Vec::new();
        if frame_every > 0 {
            frames.push(frame(0.0, &state, &response, omega));
        }
        let mut previous: Option<PitchState> = None;
        for n in 1..=steps {
            let t = (n as f64 * dt).min(self.time.duration);
            let h = t - (n - 1) as f64 * dt;
            let (new_response, new_omega, new_coefficients) = evaluate(loads, t)?;
            // BDF2 needs equal steps: the shortened last step restarts with implicit Euler.
            let prev = if (h - dt).abs() < 1e-12 * dt {
                previous
            } else {
                None
            };
            let next = step(
                self.time.integrator,
                h,
                prev,
                state,
                &coefficients,
                &new_coefficients,
            );
            if !next.beta.is_finite() || !next.rate.is_finite() || next.rate.abs() > 1e6 {
                return Err(FlagellaError::NonFinite {
                    quantity: format!(
                        "pitch at t = {t:.4} s: the {} integration diverged (dt = {dt} s; explicit Euler \
                         needs dt < 2 I/c = {:.4e} s)",
                        self.time.integrator.name(),
                        2.0 * inertia / new_coefficients.damping
                    ),
                });
            }
            previous = Some(state);
            state = next;
            response = new_response;
            omega = new_omega;
            coefficients = new_coefficients;
            if n % self.time.output_every == 0 || n == steps {
                samples.push(record(t, &state, &response, omega, &coefficients));
            }
            if frame_every > 0 && (n % frame_every == 0 || n == steps) {
                frames.push(frame(t, &state, &response, omega));
            }
            progress(n, steps);
        }
        Ok(PivotRun { samples, frames })
    }

    /// Period average of the driving torque and the damping for constant rates `omega`,
    /// sampling `samples` phases over one period of the relative motion (spectrally accurate
    /// for the periodic loads). Equal magnitudes give the period `2 pi / |omega|`; otherwise the
    /// average runs over both phases independently (the long-time average for incommensurate
    /// rates).
    pub fn period_average(
        &self,
        loads: &mut dyn LoadProvider,
        omega: [f64; 2],
        samples: usize,
    ) -> Result<PeriodAverage> {
        let mut torque = Vec::new();
        let mut damping = Vec::new();
        let mut thrust = [0.0; 2];
        let mut push = |response: &PhaseResponse, this: &Self| {
            let (t, c) = this.torque_and_damping(response, omega);
            torque.push(t);
            damping.push(c);
            let l = response.loads(omega);
            thrust[0] += l.force[0].z;
            thrust[1] += l.force[1].z;
        };
        let equal = (omega[0].abs() - omega[1].abs()).abs() <= 1e-12 * omega[0].abs().max(omega[1].abs())
            || omega[0] == 0.0
            || omega[1] == 0.0;
        if equal {
            let w = omega[0].abs().max(omega[1].abs());
            let period = if w > 0.0 {
                2.0 * std::f64::consts::PI / w
            } else {
                1.0
            };
            for m in 0..samples {
                let t = period * m as f64 / samples as f64;
                let phase = self.robot.phase_after([omega[0] * t, omega[1] * t]);
                push(&loads.response(phase)?, self);
            }
        } else {
            for a in 0..samples {
                for b in 0..samples {
                    let phase = [
                        2.0 * std::f64::consts::PI * a as f64 / samples as f64,
                        2.0 * std::f64::consts::PI * b as f64 / samples as f64,
                    ];
                    push(&loads.response(phase)?, self);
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
            thrust: [thrust[0] / count, thrust[1] / count],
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
            return Err(FlagellaError::Unreachable {
                message: format!(
                    "the mean flagellar torque {effective:.4e} N m exceeds the largest righting moment \
                     m g r_m = {k:.4e} N m: the robot tumbles over without a steady pitch"
                ),
            });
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
#[derive(Debug, Clone, Copy, PartialEq)]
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
    pub thrust: [f64; 2],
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
