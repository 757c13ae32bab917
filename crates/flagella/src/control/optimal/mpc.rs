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
//! model than the plant's; the nominal (time-optimal) plan is re-made from the measured
//! state when that map moves by [`NOMINAL_REPLAN_CHANGE`] or when the nominal plan ends off
//! the target. Waypoints (`options.waypoints`): directions of `z_B` reached in turn, the
//! next leg's nominal plan made from the state where the measured axis came within
//! `align_tolerance` of the current one.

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
    /// Directions of `z_B` reached in turn (inertial, normalised on use), replacing
    /// `target` when not empty: each leg is planned from the state where the previous
    /// waypoint came within `align_tolerance`.
    pub waypoints: Vec<[f64; 3]>,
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
    /// The plans are made on another hydrodynamic model than the plant's (for example RFT
    /// planning an RSS plant): only then does the estimator start from a weak prior
    /// ([`IDENTIFICATION_PRIOR_WEIGHT`]) and is the nominal plan re-made when the identified
    /// map moves or the nominal plan ends off the target. With the plant's own model the
    /// prior is one window at full rate ([`SAME_MODEL_PRIOR_WEIGHT`]) and the nominal plan
    /// stands (its noise-driven re-plans would only cost detours).
    pub planning_mismatch: bool,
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
    /// Number of MPC re-plans.
    pub replans: usize,
    /// Number of new nominal plans made for the same target: the identified rate map moved
    /// (see [`NOMINAL_REPLAN_CHANGE`]), or the nominal plan ended off the target (MPC).
    pub nominal_replans: usize,
    /// The online estimate of the body rotation per unit rate at the end (3 x n; `None`
    /// without online identification).
    pub identified_rotation: Option<nalgebra::DMatrix<f64>>,
    /// The waypoints in turn (one leg: the target direction).
    pub waypoints: Vec<WaypointLeg>,
    /// The current waypoint (index) at every recorded sample.
    pub waypoint_index: Vec<usize>,
}

/// Weight of the planning model's rate map as the online estimator's prior, in windows at
/// full rate (see [`super::estimator`]).
pub const IDENTIFICATION_PRIOR_WEIGHT: f64 = 0.05;

/// The estimator's prior weight when the plans use the plant's own hydrodynamic model.
pub const SAME_MODEL_PRIOR_WEIGHT: f64 = 1.0;

/// Relative change of the identified rate map (Frobenius) since the current nominal plan
/// beyond which the time-optimal nominal plan is re-made from the measured state: the
/// first plan's duration is that of the planning model, twice too slow with RFT planning
/// an RSS plant, and it fixes the MPC's remaining time.
pub const NOMINAL_REPLAN_CHANGE: f64 = 0.1;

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

/// One waypoint of a run: the direction, when it was reached and its leg's first plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WaypointLeg {
    /// Target direction of `z_B` (inertial, unit).
    pub direction: [f64; 3],
    /// When the measured axis came within the alignment tolerance (s): the switch to the
    /// next waypoint.
    pub reached_at_s: Option<f64>,
    /// When its leg started (s).
    pub started_at_s: Option<f64>,
    /// The leg's planned duration from its start (s).
    pub planned_duration_s: Option<f64>,
    /// Motor energy spent when it was reached (J).
    #[serde(rename = "energy_at_reach_J")]
    pub energy_at_reach: Option<f64>,
}

/// The targets of `options`: the waypoints in turn, or the one target direction, each
/// checked (finite, non-zero, within the tilt that can be held), with the key it came from.
fn checked_targets(
    model: &FreeModel,
    planning: &PlanningModel,
    options: &OptimalOptions,
) -> Result<Vec<Vec3>> {
    let target = checked_target(model, &options.actuation, options.target)?;
    let balance = super::reachability::largest_hold_tilt(planning, &options.limits)?;
    let keyed: Vec<(String, [f64; 3])> = if options.waypoints.is_empty() {
        vec![("control.target_direction".into(), options.target)]
    } else {
        (options.waypoints.iter().enumerate())
            .map(|(i, w)| (format!("control.waypoints[{i}]"), *w))
            .collect()
    };
    let mut targets = Vec::new();
    for (key, w) in keyed {
        let v = Vec3::from(w);
        if !v.iter().all(|c| c.is_finite()) || v.norm() == 0.0 {
            return Err(FlagellaError::invalid(
                key,
                format!("{w:?}"),
                "must be a finite, non-zero direction",
            ));
        }
        let tilt = super::reachability::tilt_of(&v);
        if tilt > balance.largest_tilt + 1e-9 {
            return Err(super::reachability::unreachable(
                &key,
                &v,
                tilt,
                &balance,
                options.limits.max_spin_rate,
            ));
        }
        targets.push(v.normalize());
    }
    if options.waypoints.is_empty() {
        targets[0] = target;
    }
    Ok(targets)
}

/// Relative change of the rate map `b` against `a` (Frobenius).
fn relative_change(a: &PlanningModel, b: &PlanningModel) -> f64 {
    let (ra, rb) = (a.rotation_per_rate(), b.rotation_per_rate());
    (&rb - &ra).norm() / rb.norm().max(f64::MIN_POSITIVE)
}

/// Runs the optimal controller on the plant `model` with `loads`; the plans use `planning`.
pub fn simulate_optimal(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    planning: &PlanningModel,
    options: &OptimalOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<OptimalRun> {
    let targets = checked_targets(model, planning, options)?;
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
    let limits = options.limits;
    let mut leg = 0;
    let mut target = targets[0];
    let mut legs: Vec<WaypointLeg> = targets
        .iter()
        .map(|t| WaypointLeg {
            direction: [t.x, t.y, t.z],
            reached_at_s: None,
            started_at_s: None,
            planned_duration_s: None,
            energy_at_reach: None,
        })
        .collect();
    let (plan, t_min) = first_plan(
        &request(
            planning,
            plant.state.orientation,
            vec![0.0; n_motors],
            target,
            limits,
        ),
        options,
    )?;
    legs[0].started_at_s = Some(0.0);
    legs[0].planned_duration_s = Some(plan.duration);
    // The nominal plan of the current leg (the predicted attitude) and its start.
    let (mut nominal, mut nominal_start) = (plan.clone(), 0.0);
    let mut plan_end = plan.duration;
    let mut current = plan.clone();
    let mut current_start = 0.0;
    let mut noise = Noise::new(options.noise_seed);
    let dt = model.time.dt;
    let steps = model.time.steps();
    let angle_to = |s: &FreeState, t: &Vec3| (s.orientation * Vec3::z()).dot(t).clamp(-1.0, 1.0).acos();
    let mut samples = vec![plant.sample(0.0, &plant.omega, angle_to(&plant.state, &target), 0.0, 0)];
    let mut predicted_axis = vec![plan.axis_at(0.0)];
    let mut waypoint_index = vec![0];
    let last_target = *targets.last().unwrap();
    let (mut energy_to_align, mut aligned_at) = (None, None);
    let mut next_sample = 0.0;
    let mut command = plant.omega.clone();
    let (mut replans, mut nominal_replans) = (0, 0);
    let mut estimator = (options.mpc && options.identify_online).then(|| {
        super::estimator::RateMapEstimator::new(
            planning,
            options.identification_window,
            if options.planning_mismatch {
                IDENTIFICATION_PRIOR_WEIGHT
            } else {
                SAME_MODEL_PRIOR_WEIGHT
            },
            options.limits.max_spin_rate,
        )
    });
    let mut corrected = planning.clone();
    // The rate map the current nominal plan was made with.
    let mut nominal_model = planning.clone();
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
            if leg + 1 == targets.len()
                && aligned_at.is_none()
                && angle_to(&plant.state, &last_target) < options.align_tolerance
            {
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
            let measured_angle = (measured * Vec3::z()).dot(&target).clamp(-1.0, 1.0).acos();
            let reached = measured_angle < options.align_tolerance;
            if reached && legs[leg].reached_at_s.is_none() {
                legs[leg].reached_at_s = Some(t_old);
                legs[leg].energy_at_reach = Some(plant.energy);
            }
            // A new nominal plan: the next waypoint once this one is reached, or (time
            // objective, MPC) the same target once the identified map has moved away from
            // the one the nominal plan was made with (its duration was that model's).
            // Also (MPC) when the nominal plan has ended off the target: the receding hold's
            // short horizon sees, to first order, only the tilt about the body's fixed tilt
            // axis, so an error across it (which needs a roll first) would stay.
            let next_leg = reached && leg + 1 < targets.len();
            let map_moved = options.mpc
                && options.planning_mismatch
                && options.objective == Objective::Time
                && !reached
                && relative_change(&nominal_model, &corrected) > NOMINAL_REPLAN_CHANGE;
            let lost = options.mpc && options.planning_mismatch && !reached && t_old > plan_end;
            if step_index > 1 && (next_leg || map_moved || lost) {
                if next_leg {
                    leg += 1;
                    target = targets[leg];
                    legs[leg].started_at_s = Some(t_old);
                } else {
                    nominal_replans += 1;
                }
                let req = request(&corrected, measured, plant.omega.clone(), target, limits);
                nominal = first_plan(&req, options)?.0;
                nominal_start = t_old;
                nominal_model = corrected.clone();
                legs[leg].planned_duration_s = Some(nominal.duration);
                plan_end = t_old + nominal.duration;
                current = nominal.clone();
                current_start = t_old;
            } else if options.mpc && step_index > 1 {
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
                let req = request(&corrected, measured, plant.omega.clone(), target, limits);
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
            samples.push(plant.sample(t, &command, angle_to(&plant.state, &target), 0.0, phase));
            predicted_axis.push(nominal.axis_at(t - nominal_start));
            waypoint_index.push(leg);
        }
        progress(step_index, steps);
        crate::interrupt::check()?;
    }
    let final_angle = angle_to(&plant.state, &last_target);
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
        nominal_replans,
        identified_rotation: estimator.map(|e| e.rotation_per_rate()),
        waypoints: legs,
        waypoint_index,
    })
}
