//! The optimal controller on the full simulation: plan on the planning model, then drive
//! the 6-DOF plant of [`crate::dynamics::free`] (its own `advance`, with the loads at the
//! phases integrated from the applied rates), open loop or by model-predictive control.
//!
//! Open loop: at every sample `t_s` the command is the plan's rate at `t_s + T_s` (so the
//! motors' acceleration limit, a ramp towards the held command, reproduces the plan's
//! linear pieces), and the last knot after the plan ends (at rest on the target).
//! MPC: at every sample the plan is re-optimised from the measured attitude (true attitude
//! times a seeded Gaussian rotation of `sensor_noise_std` per axis) and the applied rates,
//! over the remaining horizon (at least `min_horizon`), warm-started from the previous
//! plan, with `mpc_iterations` SCP iterations (a real-time iteration scheme); after the
//! nominal end it keeps re-planning a `min_horizon` hold of the target. With
//! `identify_online` the plans use the rate map re-identified from the measured attitudes
//! ([`super::estimator`]): the correction for a planning model of another hydrodynamic
//! model than the plant's.

use super::planning_model::PlanningModel;
use super::trajectory::{self, Objective, Plan, PlanRequest, PlanSettings};
use crate::control::free_plant::FreePlant;
use crate::control::free_swimming::{checked_target, FreeControlOptions, FreeControlRun, SteeringLaw};
use crate::control::inverse::MotorLimits;
use crate::control::{Actuation, Noise};
use crate::dynamics::free::{FreeModel, FreeState};
use crate::dynamics::loads::LoadProvider;
use crate::{FlagellaError, Result, Vec3};
use nalgebra::UnitQuaternion;

/// Options of the optimal controller.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimalOptions {
    /// The motors it drives (the differential pattern; its common mode too).
    pub actuation: Actuation,
    /// Target direction (inertial, normalised on use).
    pub target: [f64; 3],
    /// Motor limits.
    pub limits: MotorLimits,
    /// Objective.
    pub objective: Objective,
    /// Energy-optimal horizon (s); default 1.5 x the time-optimal one.
    pub horizon: Option<f64>,
    /// Controller sample period (s).
    pub sample_period: f64,
    /// Angle that counts as aligned (rad).
    pub align_tolerance: f64,
    /// Re-plan every sample (MPC) instead of applying the first plan.
    pub mpc: bool,
    /// SCP iterations per re-plan.
    pub mpc_iterations: usize,
    /// Shortest MPC horizon (s).
    pub min_horizon: f64,
    /// Longest MPC horizon (s); `None`: the first plan's remaining time. A short one makes
    /// the time objective greedy (closest to the target within it), robust to a planning
    /// model that is slower than the plant.
    pub mpc_horizon: Option<f64>,
    /// Attitude measurement noise, per axis (rad).
    pub sensor_noise_std: f64,
    /// Noise seed.
    pub noise_seed: u64,
    /// Re-identify the planning model's rate map online from the measured attitudes (MPC).
    pub identify_online: bool,
    /// Window of the online identification (s).
    pub identification_window: f64,
    /// Planner settings.
    pub plan: PlanSettings,
    /// Gains of the feedback law that seeds the first plan (1/s).
    pub seed_gains: [f64; 2],
    /// Record a ParaView frame every this many steps (0: none), and at the last step.
    #[serde(skip)]
    pub frame_every: usize,
}

/// Output of an optimal control run.
#[derive(Debug, Clone)]
pub struct OptimalRun {
    /// The run (same quantities as the feedback controller's).
    pub run: FreeControlRun,
    /// The first plan.
    pub plan: Plan,
    /// The time-optimal horizon found (s).
    pub time_optimal_duration: f64,
    /// Predicted (plan) axis at every recorded sample, inertial.
    pub predicted_axis: Vec<Vec3>,
    /// Number of re-plans.
    pub replans: usize,
    /// The online estimate of the body rotation per unit rate at the end (3 x n; `None`
    /// without online identification).
    pub identified_rotation: Option<nalgebra::DMatrix<f64>>,
}

/// The feedback law of [`crate::control::free_swimming`] run on the planning model until
/// within `tolerance` of the target, then ramped to rest: rates every `dt`, and the time.
fn seed(request: &PlanRequest, options: &OptimalOptions, tolerance: f64) -> Result<(Vec<Vec<f64>>, f64)> {
    let model = request.model;
    let law_options = FreeControlOptions {
        actuation: options.actuation.clone(),
        target: request.target.into(),
        limits: options.limits,
        turn_gain: options.seed_gains[0],
        roll_gain: options.seed_gains[1],
        swim_rate: 0.0,
        align_tolerance: tolerance,
        sample_period: options.sample_period,
        frame_every: 0,
    };
    let common = options.actuation.common().pattern;
    let law = SteeringLaw::new(
        &law_options,
        model.rotation_per_pattern(&options.actuation.pattern),
        model.rotation_per_pattern(&common)[2],
        model.velocity_per_pattern(&common)[2],
    )?;
    let dt = 0.01;
    let dw = options.limits.max_spin_acceleration * dt;
    let mut q = request.start;
    let mut w = request.start_rates.clone();
    let mut rates = vec![w.clone()];
    let mut resting = false;
    for _ in 0..20_000 {
        let (theta, _, command) = law.command(&q, false);
        if theta < tolerance {
            resting = true;
        }
        let command = if resting { vec![0.0; w.len()] } else { command };
        let next: Vec<f64> = w
            .iter()
            .zip(&command)
            .map(|(a, c)| a + (c - a).clamp(-dw, dw))
            .collect();
        q = trajectory::propagate(model, q, &[w.clone(), next.clone()], dt, 1)[1];
        w = next;
        rates.push(w.clone());
        if resting && w.iter().all(|v| *v == 0.0) {
            break;
        }
    }
    let duration = dt * (rates.len() - 1) as f64;
    Ok((rates, duration))
}

/// Plans the first manoeuvre: (plan, time-optimal horizon).
pub fn first_plan(request: &PlanRequest, options: &OptimalOptions) -> Result<(Plan, f64)> {
    let (guess, guess_duration) = seed(request, options, options.align_tolerance.min(1f64.to_radians()))?;
    let fastest = trajectory::time_optimal(request, &options.plan, &guess, guess_duration)?;
    let t_min = fastest.duration;
    match options.objective {
        Objective::Time => Ok((fastest, t_min)),
        Objective::Energy => {
            let horizon = options.horizon.unwrap_or(1.5 * t_min);
            if horizon < t_min {
                return Err(FlagellaError::invalid(
                    "control.horizon",
                    horizon,
                    format!(
                        "must be at least the time-optimal horizon {t_min:.3} s for this target and limits"
                    ),
                ));
            }
            let plan = trajectory::energy_optimal(request, &options.plan, &fastest.rates, horizon)?;
            Ok((plan, t_min))
        }
    }
}

/// Runs the optimal controller on the plant `model` with `loads`; the plans use `planning`.
pub fn simulate_optimal(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    planning: &PlanningModel,
    options: &OptimalOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<OptimalRun> {
    let target = checked_target(model, &options.actuation, options.target)?;
    let balance = super::reachability::largest_hold_tilt(planning, &options.limits)?;
    let tilt = super::reachability::tilt_of(&target);
    if tilt > balance.largest_tilt + 1e-9 {
        return Err(super::reachability::unreachable(
            &Vec3::from(options.target),
            tilt,
            &balance,
            options.limits.max_spin_rate,
        ));
    }
    let n_motors = model.robot.count();
    let mut plant = FreePlant::new(
        model,
        loads,
        options.limits.max_spin_acceleration,
        options.frame_every,
    )?;
    fn request(
        model: &PlanningModel,
        start: UnitQuaternion<f64>,
        rates: Vec<f64>,
        target: Vec3,
        limits: MotorLimits,
    ) -> PlanRequest<'_> {
        PlanRequest {
            model,
            start,
            start_rates: rates,
            target,
            limits,
        }
    }
    let (plan, t_min) = first_plan(
        &request(
            planning,
            plant.state.orientation,
            vec![0.0; n_motors],
            target,
            options.limits,
        ),
        options,
    )?;
    let plan_end = plan.duration;
    let mut current = plan.clone();
    let mut current_start = 0.0;
    let mut noise = Noise::new(options.noise_seed);
    let dt = model.time.dt;
    let steps = model.time.steps();
    let z = Vec3::z();
    let angle = |s: &FreeState| (s.orientation * z).dot(&target).clamp(-1.0, 1.0).acos();
    let mut samples = vec![plant.sample(0.0, &plant.omega, angle(&plant.state), 0.0, 0)];
    let mut predicted_axis = vec![plan.axis_at(0.0)];
    let (mut energy_to_align, mut aligned_at) = (None, None);
    let mut next_sample = 0.0;
    let mut command = plant.omega.clone();
    let mut replans = 0;
    let mut estimator = (options.mpc && options.identify_online).then(|| {
        super::estimator::RateMapEstimator::new(
            planning,
            options.identification_window,
            1.0,
            options.limits.max_spin_rate,
        )
    });
    let mut corrected = planning.clone();
    let mut last_sample = 0.0;
    let mpc_settings = PlanSettings {
        max_iterations: options.mpc_iterations,
        time_energy_weight: 1e-3,
        ..options.plan
    };
    for step_index in 1..=steps {
        let t_old = (step_index - 1) as f64 * dt;
        let t = (step_index as f64 * dt).min(model.time.duration);
        let h = t - t_old;
        if t_old >= next_sample - 1e-9 * dt {
            if aligned_at.is_none() && angle(&plant.state) < options.align_tolerance {
                aligned_at = Some(t_old);
                energy_to_align = Some(plant.energy);
            }
            let measured = if options.sensor_noise_std > 0.0 && options.mpc && step_index > 1 {
                let e = Vec3::new(noise.gaussian(), noise.gaussian(), noise.gaussian());
                plant.state.orientation * UnitQuaternion::from_scaled_axis(e * options.sensor_noise_std)
            } else {
                plant.state.orientation
            };
            if let Some(est) = estimator.as_mut() {
                if est.sample(planning, &measured, &plant.turned, t_old - last_sample) {
                    corrected = planning.with_rotation_per_rate(&est.rotation_per_rate());
                }
            }
            last_sample = t_old;
            if options.mpc && step_index > 1 {
                let remaining = plan_end - t_old;
                let (horizon, objective) = if remaining > options.min_horizon {
                    let cap = options
                        .mpc_horizon
                        .unwrap_or(f64::INFINITY)
                        .max(options.min_horizon);
                    (remaining.min(cap), options.objective)
                } else {
                    (options.min_horizon, Objective::Time)
                };
                let offset = t_old - current_start;
                let knots = ((horizon / options.plan.knot_spacing).ceil() as usize).max(2);
                let mut guess: Vec<Vec<f64>> = (0..=knots)
                    .map(|k| current.rates_at(offset + horizon * k as f64 / knots as f64))
                    .collect();
                guess[0] = plant.omega.clone();
                let req = request(&corrected, measured, plant.omega.clone(), target, options.limits);
                current = trajectory::optimise(&req, &mpc_settings, horizon, &guess, objective)?;
                current_start = t_old;
                replans += 1;
            }
            command = current.rates_at(t_old - current_start + options.sample_period);
            next_sample = crate::control::next_sample_after(next_sample, t_old, options.sample_period, dt);
        }
        plant.step(loads, &command, h, t)?;
        if step_index % model.time.output_every == 0 || step_index == steps {
            let phase = u8::from(t > plan_end);
            samples.push(plant.sample(t, &command, angle(&plant.state), 0.0, phase));
            predicted_axis.push(plan.axis_at(t));
        }
        progress(step_index, steps);
        crate::interrupt::check()?;
    }
    let final_angle = angle(&plant.state);
    Ok(OptimalRun {
        run: FreeControlRun {
            samples,
            aligned_at,
            final_angle,
            swim_distance: 0.0,
            swim_direction_error: None,
            peak_spin_rate: plant.peak_rate,
            peak_spin_acceleration: plant.peak_acceleration,
            energy: plant.energy,
            energy_to_align,
            frames: std::mem::take(&mut plant.frames),
        },
        plan,
        time_optimal_duration: t_min,
        predicted_axis,
        replans,
        identified_rotation: estimator.map(|e| e.rotation_per_rate()),
    })
}
