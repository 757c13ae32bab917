//! Free swimming: turn the axis `z_B` to a target direction with the two spin rates, then
//! swim along it (the paper's future work; beyond the paper).
//!
//! Write `omega = u_c c + u_d p` with the [`Actuation`] pattern `p` (the paper's pair:
//! `(1, -1)`) and its common pattern `c` (`(1, 1)`). A short identification ([`FreeTurnMap`])
//! period-averages the overdamped body velocity `D^-1 W` per unit `u_d` and per unit `u_c`
//! at the reference orientation: counter-rotation rotates the body about a fixed body axis
//! `n` (mostly in the `x_B y_B` plane: for the paper's robot its `x_B` part is twice its
//! `y_B` part, from the lateral forces of the interacting pair), co-rotation rolls it about
//! `z_B` (rate `r_z` per unit `u_c`) and swims along `z_B`.
//!
//! Law, at every sample, with `t_B` the target in the body frame, `theta = angle(z_B, t_B)`
//! and `a = z_B x t_B / |z_B x t_B|` the axis that turns `z_B` onto the target:
//!
//! * `psi` = angle from `+-n` (whichever is closer) to `a` about `z_B`, `s = +-1`;
//! * turning phase: roll `u_c = lambda_r psi / r_z` (an inertially fixed `a` turns by
//!   `-Omega_z` in the body frame: `psi' = -lambda_r psi`) and tilt
//!   `u_d = s lambda_t theta cos^2(psi) / |n_perp|` (tilting only once rolled into place);
//! * swimming phase (after `theta < align_tolerance`): `u_c` = the swimming rate with the
//!   sign that swims along `+z_B`, and `u_d = s lambda_t theta cos(psi) / |n_perp|` to hold
//!   the axis;
//! * both rates are scaled together to `|omega_j| <= omega_max` and follow with
//!   `|omega_j'| <= max_spin_acceleration`.
//!
//! The plant is the 6-DOF model of [`crate::dynamics::free`] (semi-implicit Euler with the
//! head's inertia, or overdamped), with the loads at the integrated phases. Gravity's
//! righting couple `m g r_m z_B x z_I` limits the tilt that can be held; a neutrally
//! balanced robot (`com_offset = 0`) can point anywhere.

use super::inverse::MotorLimits;
use super::Actuation;
use crate::dynamics::frame::Frame;
use crate::dynamics::free::{FreeModel, FreeState};
use crate::dynamics::loads::LoadProvider;
use crate::{FlagellaError, Result, Vec3};
use nalgebra::UnitQuaternion;

/// Period-averaged overdamped response of the free swimmer to the two input modes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FreeTurnMap {
    /// Rate used (rad/s).
    pub omega: f64,
    /// Mean body torque per unit `u_d` (N m s/rad), body frame.
    pub differential_torque: [f64; 3],
    /// Mean body torque per unit `u_c` (N m s/rad), body frame.
    pub common_torque: [f64; 3],
    /// Mean body angular velocity per unit `u_d` (1), body frame.
    pub differential_rotation: [f64; 3],
    /// Mean body angular velocity per unit `u_c` (1), body frame.
    pub common_rotation: [f64; 3],
    /// Mean body velocity per unit `u_c` (m/rad), body frame.
    pub common_velocity: [f64; 3],
    /// Mean body velocity per unit `u_d` (m/rad), body frame.
    pub differential_velocity: [f64; 3],
}

impl FreeTurnMap {
    /// Identifies the map at rate `omega` with `samples` phases per period.
    pub fn identify(
        model: &FreeModel,
        loads: &mut dyn LoadProvider,
        actuation: &Actuation,
        omega: f64,
        samples: usize,
    ) -> Result<Self> {
        crate::error::require_positive("control.identification_omegas", omega.abs())?;
        actuation.validate(model.robot.count())?;
        let period = 2.0 * std::f64::consts::PI / omega.abs();
        let mut run = |w: Vec<f64>| -> Result<(Vec3, Vec3, Vec3)> {
            let mut torque = Vec3::zeros();
            let mut rotation = Vec3::zeros();
            let mut velocity = Vec3::zeros();
            for m in 0..samples {
                let t = period * m as f64 / samples as f64;
                let turned: Vec<f64> = w.iter().map(|r| r * t).collect();
                let response = loads.response(&model.robot.phase_after(&turned))?;
                torque += response.loads(&w).total().1;
                let nu = model.overdamped_velocity(&response, &w, &UnitQuaternion::identity())?;
                velocity += Vec3::new(nu[0], nu[1], nu[2]);
                rotation += Vec3::new(nu[3], nu[4], nu[5]);
            }
            let s = samples as f64 * omega;
            Ok((torque / s, rotation / s, velocity / s))
        };
        let (td, rd, vd) = run(actuation.rates(omega))?;
        let (tc, rc, vc) = run(actuation.common().rates(omega))?;
        Ok(FreeTurnMap {
            omega,
            differential_torque: td.into(),
            common_torque: tc.into(),
            differential_rotation: rd.into(),
            common_rotation: rc.into(),
            common_velocity: vc.into(),
            differential_velocity: vd.into(),
        })
    }
}

/// Options of the free-swimming controller.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FreeControlOptions {
    /// How the commands drive the motors (differential pattern; the common mode drives the
    /// same motors with `+1`).
    pub actuation: Actuation,
    /// Target direction (inertial, normalised on use).
    pub target: [f64; 3],
    /// Motor limits.
    pub limits: MotorLimits,
    /// Tilt gain `lambda_t` (1/s).
    pub turn_gain: f64,
    /// Roll gain `lambda_r` (1/s).
    pub roll_gain: f64,
    /// Swimming rate `|u_c|` once aligned (rad/s).
    pub swim_rate: f64,
    /// Angle below which the swimmer starts swimming (rad).
    pub align_tolerance: f64,
    /// Controller sample period (s).
    pub sample_period: f64,
    /// Record a ParaView [`Frame`] every this many steps (0: none), and at the last step.
    #[serde(skip)]
    pub frame_every: usize,
}

/// One recorded level.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeControlSample {
    /// Time (s).
    pub time: f64,
    /// State.
    pub state: FreeState,
    /// Commanded rates after saturation (rad/s).
    pub omega_cmd: Vec<f64>,
    /// Applied rates (rad/s).
    pub omega: Vec<f64>,
    /// Angle between `z_B` and the target (rad).
    pub angle_to_target: f64,
    /// Roll misalignment `psi` (rad).
    pub roll_error: f64,
    /// 0 turning, 1 swimming.
    pub phase: u8,
    /// Spin-induced force of each flagellum, body frame (N).
    pub force: Vec<Vec3>,
    /// Total spin-induced torque about the COG, body frame (N m).
    pub torque: Vec3,
}

/// Output of a free-swimming control run.
#[derive(Debug, Clone)]
pub struct FreeControlRun {
    /// Samples.
    pub samples: Vec<FreeControlSample>,
    /// Time the axis first came within `align_tolerance` (s).
    pub aligned_at: Option<f64>,
    /// Final angle to the target (rad).
    pub final_angle: f64,
    /// Displacement along the target during the swimming phase (m).
    pub swim_distance: f64,
    /// Angle between the swimming phase's mean velocity and the target (rad).
    pub swim_direction_error: Option<f64>,
    /// Largest applied |omega_j| (rad/s).
    pub peak_spin_rate: f64,
    /// Largest applied |d omega_j/dt| (rad/s^2).
    pub peak_spin_acceleration: f64,
    /// Motor energy over the run, `int sum_j tau_j omega_j dt` (J; trapezoidal in time).
    pub energy: f64,
    /// Motor energy until `aligned_at` (J).
    pub energy_to_align: Option<f64>,
    /// Snapshots for visualisation (every `frame_every` steps of the options).
    pub frames: Vec<Frame>,
}

/// The feedback law of the module doc, at one sample.
#[derive(Debug, Clone)]
pub(crate) struct SteeringLaw {
    target: Vec3,
    n: Vec3,
    n_norm: f64,
    roll: f64,
    swim_sign: f64,
    turn_gain: f64,
    roll_gain: f64,
    swim_rate: f64,
    common: Vec<f64>,
    differential: Vec<f64>,
    w_max: f64,
}

impl SteeringLaw {
    /// The law for the body rotation `rd` per unit differential command, the roll rate
    /// `roll` and the axial swimming velocity `swim` per unit common command.
    pub(crate) fn new(options: &FreeControlOptions, rd: Vec3, roll: f64, swim: f64) -> Result<Self> {
        let z = Vec3::z();
        let n_perp = rd - z * rd.z;
        let n_norm = n_perp.norm();
        if n_norm == 0.0 || roll == 0.0 {
            return Err(FlagellaError::unreachable(
                "the identified turning map has no tilting or no rolling authority",
                None,
            ));
        }
        Ok(SteeringLaw {
            target: Vec3::from(options.target).normalize(),
            n: n_perp / n_norm,
            n_norm,
            roll,
            swim_sign: if swim >= 0.0 { 1.0 } else { -1.0 },
            turn_gain: options.turn_gain,
            roll_gain: options.roll_gain,
            swim_rate: options.swim_rate,
            common: options.actuation.common().pattern,
            differential: options.actuation.pattern.clone(),
            w_max: options.limits.max_spin_rate,
        })
    }

    /// `(theta, psi, omega)` at `orientation`, turning or (`swimming`) swimming.
    pub(crate) fn command(&self, orientation: &UnitQuaternion<f64>, swimming: bool) -> (f64, f64, Vec<f64>) {
        let z = Vec3::z();
        let n = self.n;
        let t_b = orientation.inverse() * self.target;
        let theta = z.dot(&t_b).clamp(-1.0, 1.0).acos();
        let e = z.cross(&t_b);
        let a = if e.norm() > 1e-12 { e / e.norm() } else { n };
        let mut psi = z.dot(&n.cross(&a)).atan2(n.dot(&a));
        let mut s = 1.0;
        if psi > 0.5 * std::f64::consts::PI {
            psi -= std::f64::consts::PI;
            s = -1.0;
        } else if psi < -0.5 * std::f64::consts::PI {
            psi += std::f64::consts::PI;
            s = -1.0;
        }
        let (uc, ud) = if swimming {
            (
                self.swim_sign * self.swim_rate,
                s * self.turn_gain * theta * psi.cos() / self.n_norm,
            )
        } else {
            (
                self.roll_gain * psi / self.roll,
                s * self.turn_gain * theta * psi.cos().powi(2) / self.n_norm,
            )
        };
        let mut w: Vec<f64> = self
            .common
            .iter()
            .zip(&self.differential)
            .map(|(c, p)| uc * c + ud * p)
            .collect();
        let big = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if big > self.w_max {
            w.iter_mut().for_each(|v| *v = *v * self.w_max / big);
        }
        (theta, psi, w)
    }
}

/// Checks the plant (`model`'s time stepping and robot) and the `actuation` for a free
/// steering run, and returns the unit `target` direction (`control.target_direction`: finite
/// and non-zero).
pub(crate) fn checked_target(model: &FreeModel, actuation: &Actuation, target: [f64; 3]) -> Result<Vec3> {
    model.time.validate()?;
    model.robot.validate()?;
    actuation.validate(model.robot.count())?;
    let direction = Vec3::from(target);
    if !direction.iter().all(|c| c.is_finite()) || direction.norm() == 0.0 {
        return Err(FlagellaError::invalid(
            "control.target_direction",
            format!("{target:?}"),
            "must be a finite, non-zero vector",
        ));
    }
    Ok(direction.normalize())
}

/// Runs the controller on `model` (its `spin` schedule is ignored).
pub fn simulate_free(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    map: &FreeTurnMap,
    options: &FreeControlOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<FreeControlRun> {
    let target = checked_target(model, &options.actuation, options.target)?;
    crate::error::require_positive("control.turn_gain", options.turn_gain)?;
    crate::error::require_positive("control.roll_gain", options.roll_gain)?;
    crate::error::require_non_negative("control.swim_rate", options.swim_rate)?;
    crate::error::require_positive("control.align_tolerance", options.align_tolerance)?;
    crate::error::require_positive("control.sample_period", options.sample_period)?;
    crate::error::require_positive("control.max_spin_rate", options.limits.max_spin_rate)?;
    crate::error::require_positive(
        "control.max_spin_acceleration",
        options.limits.max_spin_acceleration,
    )?;
    let law = SteeringLaw::new(
        options,
        Vec3::from(map.differential_rotation),
        map.common_rotation[2],
        map.common_velocity[2],
    )?;
    let law = |state: &FreeState, swimming: bool| -> (f64, f64, f64, Vec<f64>) {
        let (theta, psi, w) = law.command(&state.orientation, swimming);
        (theta, psi, 0.0, w)
    };
    let z = Vec3::z();
    let dt = model.time.dt;
    let steps = model.time.steps();
    let mut plant = super::free_plant::FreePlant::new(
        model,
        loads,
        options.limits.max_spin_acceleration,
        options.frame_every,
    )?;
    let n_motors = model.robot.count();
    let mut energy_to_align = None;
    let mut swimming = false;
    let (theta0, psi0, _, _) = law(&plant.state, false);
    let mut samples = vec![plant.sample(0.0, &vec![0.0; n_motors], theta0, psi0, 0)];
    let mut aligned_at = None;
    let mut swim_start: Option<(f64, Vec3)> = None;
    let mut next_sample = 0.0;
    let mut command = vec![0.0; n_motors];
    let mut psi = psi0;
    for step_index in 1..=steps {
        let t_old = (step_index - 1) as f64 * dt;
        let t = (step_index as f64 * dt).min(model.time.duration);
        let h = t - t_old;
        if t_old >= next_sample - 1e-9 * dt {
            let (theta, ps, _, w) = law(&plant.state, swimming);
            psi = ps;
            if !swimming && theta < options.align_tolerance {
                swimming = true;
                aligned_at = Some(t_old);
                energy_to_align = Some(plant.energy);
                swim_start = Some((t_old, plant.state.position));
                command = law(&plant.state, true).3;
            } else {
                command = w;
            }
            next_sample = super::next_sample_after(next_sample, t_old, options.sample_period, dt);
        }
        plant.step(loads, &command, h, t)?;
        if step_index % model.time.output_every == 0 || step_index == steps {
            let t_b = plant.state.orientation.inverse() * target;
            let angle = z.dot(&t_b).clamp(-1.0, 1.0).acos();
            samples.push(plant.sample(t, &command, angle, psi, u8::from(swimming)));
        }
        progress(step_index, steps);
        crate::interrupt::check()?;
    }
    let state = plant.state;
    let final_angle = (state.orientation * z).dot(&target).clamp(-1.0, 1.0).acos();
    let (swim_distance, swim_direction_error) = match swim_start {
        Some((t0, p0)) if model.time.duration > t0 => {
            let d = state.position - p0;
            let err = if d.norm() > 0.0 {
                Some(d.normalize().dot(&target).clamp(-1.0, 1.0).acos())
            } else {
                None
            };
            (d.dot(&target), err)
        }
        _ => (0.0, None),
    };
    Ok(FreeControlRun {
        samples,
        aligned_at,
        final_angle,
        swim_distance,
        swim_direction_error,
        peak_spin_rate: plant.peak_rate,
        peak_spin_acceleration: plant.peak_acceleration,
        energy: plant.energy,
        energy_to_align,
        frames: plant.frames,
    })
}
