//! A whole control run as `flagella control` (and Python) performs it: identify the linear
//! model from the simulation, solve the paper's inverse problem, run the configured
//! controller on the full nonlinear simulation, and summarise (`summary.json`) and tabulate
//! (`timeseries.csv`) the result. The front ends only write what this returns.

use super::closed_loop::{simulate_pivot, ClosedLoopRun};
use super::free_swimming::{simulate_free, FreeControlRun, FreeTurnMap};
use super::inverse::{self, MotorLimits};
use super::state_space::{Identification, StateSpace};
use crate::config::{ControlProblem, Setup};
use crate::dynamics::free::FreeModel;
use crate::dynamics::pivot::PivotModel;
use crate::dynamics::ReynoldsNumbers;
use crate::io::table::{vector_columns, Table};
use crate::{FlagellaError, Result};
use serde_json::json;

/// What a control run produced.
#[derive(Debug, Clone)]
pub enum ControlOutcome {
    /// Pivot attitude control.
    Pivot {
        /// The closed-loop run.
        run: Box<ClosedLoopRun>,
        /// `summary.json`.
        summary: serde_json::Value,
    },
    /// Free-swimming steering (feedback or optimal).
    Free {
        /// The run.
        run: FreeControlRun,
        /// `summary.json`.
        summary: serde_json::Value,
        /// The optimal controller's first plan: its predicted axis at every sample.
        predicted_axis: Option<(Vec<crate::Vec3>, Vec<usize>)>,
    },
}

impl ControlOutcome {
    /// The summary.
    pub fn summary(&self) -> &serde_json::Value {
        match self {
            ControlOutcome::Pivot { summary, .. } | ControlOutcome::Free { summary, .. } => summary,
        }
    }

    /// The time series.
    pub fn timeseries(&self) -> Table {
        match self {
            ControlOutcome::Pivot { run, .. } => pivot_table(run),
            ControlOutcome::Free {
                run, predicted_axis, ..
            } => {
                let mut table = free_table(run);
                if let Some((axes, waypoint)) = predicted_axis {
                    table = with_plan_columns(table, run, axes, waypoint);
                }
                table
            }
        }
    }

    /// The snapshots.
    pub fn frames(&self) -> &[crate::dynamics::frame::Frame] {
        match self {
            ControlOutcome::Pivot { run, .. } => &run.frames,
            ControlOutcome::Free { run, .. } => &run.frames,
        }
    }
}

/// Runs the control problem; `progress(step, total)` after every step.
pub fn run(problem: &ControlProblem, progress: &mut dyn FnMut(usize, usize)) -> Result<ControlOutcome> {
    let simulation = problem.run.simulation();
    simulation.estimate()?.check()?;
    let idle = crate::body::SpinSchedule::constant(&vec![0.0; simulation.robot.count()]);
    let outcome = match &problem.run.setup {
        Setup::Pivot(setup) => {
            let mut model = simulation.pivot_model(setup);
            model.spin = idle;
            run_pivot(problem, &model, progress)
        }
        Setup::Free(setup) => {
            let mut model = simulation.free_model(setup);
            model.spin = idle;
            run_free(problem, &model, progress)
        }
        Setup::Clamped => Err(FlagellaError::invalid(
            "setup",
            "clamped",
            "control needs a robot that can move: setup = \"pivot\" or \"free\"",
        )),
    }?;
    crate::io::finite::check("the summary", outcome.summary())?;
    crate::io::finite::check_table("the time series", &outcome.timeseries())?;
    Ok(outcome)
}

fn reynolds(problem: &ControlProblem, omega: f64) -> ReynoldsNumbers {
    let mut simulation = problem.run.simulation();
    simulation.spin = crate::body::SpinSchedule::constant(&[omega]);
    simulation.reynolds()
}

/// The inverse-problem report for `beta` with the configured limits and without the motor
/// limit.
fn inverse_report(
    id: &Identification,
    model: &PivotModel,
    beta: f64,
    limits: &MotorLimits,
) -> serde_json::Value {
    let k = model.robot.head.righting_stiffness();
    let d = model.robot.pair_spacing();
    let unlimited = MotorLimits {
        max_spin_rate: f64::MAX,
        f_max: None,
        ..*limits
    };
    let within = inverse::solve(id, k, d, beta, limits);
    let free = inverse::solve(id, k, d, beta, &unlimited);
    json!({
        "beta_ref_rad": beta,
        "beta_ref_deg": beta.to_degrees(),
        "within_limits": match &within { Ok(s) => json!(s), Err(e) => json!({"error": e.to_string()}) },
        "without_motor_limit": match &free { Ok(s) => json!(s), Err(e) => json!({"error": e.to_string()}) },
        "largest_reachable_pitch_deg": inverse::max_reachable_pitch(id, k, limits).to_degrees(),
        "paper_stated_rpm": inverse::PAPER_STATED_RPM,
        "why_they_differ": "the paper's 201.6 rpm does not follow from its Table I (m g r_m = 1.96e-3 N m gives ~8 deg at 201.6 rpm with its own (f1 - f2) d/2 formula, ~866 rpm for 35 deg with K = 6e-4); we use the exact distributed-force torque (about 3/4 of (f1 - f2) d/2) and sin(beta) instead of beta",
    })
}

/// A 2x2 matrix as nested rows.
fn rows(m: &nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

/// The options of the `setup` controller, which the configuration must have given.
fn controller_options<'a, T>(options: &'a Option<T>, setup: &str) -> Result<&'a T> {
    options.as_ref().ok_or_else(|| {
        FlagellaError::invalid(
            "control",
            setup,
            format!("the {setup} controller's options are missing"),
        )
    })
}

fn run_pivot(
    problem: &ControlProblem,
    model: &PivotModel,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ControlOutcome> {
    let options = controller_options(&problem.pivot, "pivot")?;
    let mut loads = problem.run.simulation().direct_loads(model.load_request());
    let id = Identification::identify(
        model,
        &mut loads,
        &options.actuation,
        &problem.section.identification_omegas,
        problem.section.identification_samples,
    )?;
    let ss = StateSpace::new(model, &id);
    let paper = inverse_report(&id, model, problem.section.paper_reference, &options.limits);
    let run = simulate_pivot(model, &mut loads, &id, options, progress)?;
    let k = model.robot.head.righting_stiffness();
    let reference_solutions: Vec<_> = options
        .reference
        .points
        .iter()
        .map(|p| inverse::solve(&id, k, model.robot.pair_spacing(), p.1, &options.limits).ok())
        .collect();
    let summary = json!({
        "setup": "pivot",
        "controller": options.controller.name(),
        "model": problem.run.model.name(),
        "coupling": problem.run.coupling.name(),
        "integrator": problem.run.time.integrator.name(),
        "dt_s": problem.run.time.dt,
        "duration_s": problem.run.time.duration,
        "sample_period_s": options.sample_period,
        "sensor_noise_std_rad": options.sensor_noise_std,
        "rate_noise_std_rad_s": options.rate_noise_std,
        "feedforward": options.feedforward,
        "disturbance": options.disturbance,
        "limits": options.limits,
        "actuation": options.actuation,
        "identification": id,
        "state_space": {
            "A": rows(&ss.a),
            "B_omega": ss.b.as_ref().map(rows),
            "b_differential": [ss.b_differential.x, ss.b_differential.y],
            "B_paper_thrust": ss.b_paper_thrust.as_ref().map(rows),
            "eigenvalues": ss.eigenvalues(),
            "stable": ss.is_stable(),
            "controllable": ss.is_controllable(),
            "inertia_kg_m2": ss.inertia,
            "damping_N_m_s": ss.damping,
            "stiffness_N_m": ss.stiffness,
            "gain_N_m_s_rad": ss.gain,
        },
        "lqr": run.lqr.as_ref().map(|l| json!({
            "gain": l.gain.as_slice(),
            "closed_loop_eigenvalues": l.closed_loop_eigenvalues,
            "relative_riccati_residual": l.relative_residual,
        })),
        "inverse_problem_paper_example": paper,
        "reference_feedforward": reference_solutions,
        "metrics": run.metrics,
        "saturation_exceeded": !run.metrics.limits_respected,
        "reynolds": reynolds(problem, run.metrics.peak_spin_rate),
        "fluid_inertia": "neglected (Stokes flow); see reynolds",
    });
    Ok(ControlOutcome::Pivot {
        run: Box::new(run),
        summary,
    })
}

fn run_free(
    problem: &ControlProblem,
    model: &FreeModel,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ControlOutcome> {
    let options = controller_options(&problem.free, "free")?;
    if let Some(optimal) = &problem.optimal {
        return run_optimal(problem, model, optimal, progress);
    }
    let mut loads = problem.run.simulation().direct_loads(model.load_request());
    let omega = problem
        .section
        .identification_omegas
        .last()
        .copied()
        .unwrap_or(20.94);
    let map = FreeTurnMap::identify(
        model,
        &mut loads,
        &options.actuation,
        omega,
        problem.section.identification_samples,
    )?;
    let run = simulate_free(model, &mut loads, &map, options, progress)?;
    let summary = free_run_summary(
        problem,
        model,
        &run,
        &options.limits,
        json!({
            "options": options,
            "turn_map": map,
            "swim_distance_along_target_m": run.swim_distance,
            "swim_direction_error_deg": run.swim_direction_error.map(f64::to_degrees),
        }),
    );
    Ok(ControlOutcome::Free {
        run,
        summary,
        predicted_axis: None,
    })
}

fn run_optimal(
    problem: &ControlProblem,
    model: &FreeModel,
    options: &super::optimal::OptimalOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ControlOutcome> {
    use super::optimal::{largest_hold_tilt, simulate_optimal, PlanningModel};
    let simulation = problem.run.simulation();
    let mut planning_loads = crate::dynamics::loads::DirectLoads::new(
        simulation.robot.clone(),
        problem.planning_model,
        simulation.viscosity,
        simulation.segment_length,
        model.load_request(),
    );
    let planning = PlanningModel::tabulate(model, &mut planning_loads, problem.section.planning_samples)?;
    let balance = largest_hold_tilt(&planning, &options.limits)?;
    let mut loads = simulation.direct_loads(model.load_request());
    let options = &super::optimal::OptimalOptions {
        planning_mismatch: problem.planning_model != simulation.model,
        ..options.clone()
    };
    let out = simulate_optimal(model, &mut loads, &planning, options, progress)?;
    let run = out.run;
    // Plan against the simulation, once per second of the plan.
    let check: Vec<_> = run
        .samples
        .iter()
        .zip(&out.predicted_axis)
        .filter(|(s, _)| {
            let k = (s.time + 1e-9).floor();
            (s.time - k).abs() < 0.5 * problem.run.time.dt * problem.run.time.output_every as f64
                || s.time >= problem.run.time.duration - 1e-9
        })
        .map(|(s, p)| {
            let target = crate::Vec3::from(options.target).normalize();
            json!({
                "time_s": s.time,
                "plan_angle_to_target_deg": p.dot(&target).clamp(-1.0, 1.0).acos().to_degrees(),
                "simulated_angle_to_target_deg": s.angle_to_target.to_degrees(),
                "plan_vs_simulated_axis_deg": p.dot(&s.state.axis()).clamp(-1.0, 1.0).acos().to_degrees(),
            })
        })
        .collect();
    let summary = free_run_summary(
        problem,
        model,
        &run,
        &options.limits,
        json!({
            "controller": "optimal",
            "objective": options.objective,
            "planning_model": problem.planning_model.name(),
            "options": options,
            "planning": {
                "phase_samples_per_motor": planning.samples,
                "velocity_per_rate": planning.velocity_per_rate.column_iter().map(|c| c.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>(),
                "power_matrix_W_s2": planning.power.row_iter().map(|r| r.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>(),
                "power_asymmetry": planning.power_asymmetry,
                "ripple_angle_bound_rad": planning.ripple_angle,
                "inertial_time_s": planning.inertial_time,
            },
            "hold_balance": balance,
            "largest_reachable_tilt_deg": balance.largest_tilt.to_degrees(),
            "plan": {
                "duration_s": out.plan.duration,
                "time_optimal_duration_s": out.time_optimal_duration,
                "knots": out.plan.rates.len() - 1,
                "predicted_energy_J": out.plan.energy,
                "predicted_final_angle_deg": out.plan.final_angle.to_degrees(),
                "scp_iterations": out.plan.iterations,
            },
            "replans": out.replans,
            "nominal_replans": out.nominal_replans,
            "waypoints": out.waypoints,
            "identified_rotation_per_rate": out.identified_rotation.as_ref().map(|b| {
                b.column_iter().map(|c| c.iter().copied().collect::<Vec<f64>>()).collect::<Vec<_>>()
            }),
            "plan_check": check,
        }),
    );
    Ok(ControlOutcome::Free {
        run,
        summary,
        predicted_axis: Some((out.predicted_axis, out.waypoint_index)),
    })
}

/// The summary of a free-swimming control run: the keys every free controller writes
/// (setup, model, time stepping, alignment, energy, saturation, final state, Reynolds
/// numbers) with the controller's own `extra` keys added.
fn free_run_summary(
    problem: &ControlProblem,
    model: &FreeModel,
    run: &FreeControlRun,
    limits: &MotorLimits,
    extra: serde_json::Value,
) -> serde_json::Value {
    let last = run.samples.last().map(|s| s.state);
    let mut summary = json!({
        "setup": "free",
        "model": problem.run.model.name(),
        "coupling": problem.run.coupling.name(),
        "dt_s": problem.run.time.dt,
        "duration_s": problem.run.time.duration,
        "com_offset_m": model.robot.head.com_offset,
        "aligned_at_s": run.aligned_at,
        "final_angle_to_target_deg": run.final_angle.to_degrees(),
        "peak_spin_rate_rad_s": run.peak_spin_rate,
        "peak_spin_acceleration_rad_s2": run.peak_spin_acceleration,
        "energy_J": run.energy,
        "energy_to_align_J": run.energy_to_align,
        "saturation_exceeded": run.peak_spin_rate > limits.max_spin_rate * (1.0 + 1e-12)
            || run.peak_spin_acceleration > limits.max_spin_acceleration * (1.0 + 1e-9),
        "final_axis": last.map(|s| [s.axis().x, s.axis().y, s.axis().z]),
        "final_position_m": last.map(|s| [s.position.x, s.position.y, s.position.z]),
        "reynolds": reynolds(problem, run.peak_spin_rate),
        "fluid_inertia": "neglected (Stokes flow); see reynolds",
    });
    if let (Some(map), serde_json::Value::Object(extra)) = (summary.as_object_mut(), extra) {
        map.extend(extra);
    }
    summary
}

/// The free table with the plan's predicted axis, its angle to the simulated one and the
/// current waypoint (index into `control.waypoints`; 0 for the one target direction).
fn with_plan_columns(table: Table, run: &FreeControlRun, axes: &[crate::Vec3], waypoint: &[usize]) -> Table {
    let mut header = table.header.clone();
    header.extend(vector_columns("plan_axis_", "dimensionless"));
    header.push("plan_vs_simulated_axis_rad".into());
    header.push("waypoint_index".into());
    let mut out = Table::new(header);
    out.integer_columns = table.integer_columns.clone();
    out.integer_columns.push("waypoint_index".into());
    for (((row, s), p), w) in table.rows.iter().zip(&run.samples).zip(axes).zip(waypoint) {
        let mut row = row.clone();
        row.extend(p.iter());
        row.push(p.dot(&s.state.axis()).clamp(-1.0, 1.0).acos());
        row.push(*w as f64);
        out.push(row);
    }
    out
}

/// Per-motor columns `omega{i}_cmd_rad_s` then `omega{i}_rad_s`.
fn command_columns(n: usize) -> Vec<String> {
    let mut header: Vec<String> = (1..=n).map(|i| format!("omega{i}_cmd_rad_s")).collect();
    header.extend((1..=n).map(|i| format!("omega{i}_rad_s")));
    header
}

/// The pivot controller's time series.
pub fn pivot_table(run: &ClosedLoopRun) -> Table {
    let n = run.samples.first().map_or(0, |s| s.omega.len());
    let mut header: Vec<String> = [
        "time_s",
        "pitch_rad",
        "pitch_deg",
        "pitch_rate_rad_s",
        "reference_rad",
        "reference_deg",
        "measured_pitch_rad",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(command_columns(n));
    header.extend((1..=n).flat_map(|i| vector_columns(&format!("f{i}"), "N")));
    header.extend((1..=n).flat_map(|i| vector_columns(&format!("t{i}"), "N_m")));
    header.extend([
        "torque_y_N_m".to_string(),
        "torque_approx_y_N_m".into(),
        "disturbance_N_m".into(),
    ]);
    let mut table = Table::new(header);
    for s in &run.samples {
        let mut row = vec![
            s.time,
            s.beta,
            s.beta.to_degrees(),
            s.rate,
            s.reference,
            s.reference.to_degrees(),
            s.measured,
        ];
        row.extend(&s.omega_cmd);
        row.extend(&s.omega);
        for v in s.force.iter().chain(&s.torque) {
            row.extend(v.iter());
        }
        row.extend([s.torque_y, s.torque_approx_y, s.disturbance]);
        table.push(row);
    }
    table
}

/// The free-swimming controller's time series.
pub fn free_table(run: &FreeControlRun) -> Table {
    let n = run.samples.first().map_or(0, |s| s.omega.len());
    let mut header: Vec<String> = vec!["time_s".into()];
    header.extend(crate::io::timeseries::pose_columns());
    header.extend(vector_columns("axis_", "dimensionless"));
    header.extend([
        "angle_to_target_rad".to_string(),
        "roll_error_rad".into(),
        "phase_0turn_1swim".into(),
    ]);
    header.extend(command_columns(n));
    header.extend((1..=n).flat_map(|i| vector_columns(&format!("f{i}"), "N")));
    header.extend(vector_columns("torque_", "N_m"));
    let mut table = Table::new(header).with_integer_column("phase_0turn_1swim");
    for s in &run.samples {
        let mut row = vec![s.time];
        row.extend(crate::io::timeseries::pose_values(&s.state));
        row.extend(s.state.axis().iter());
        row.extend([s.angle_to_target, s.roll_error, f64::from(s.phase)]);
        row.extend(&s.omega_cmd);
        row.extend(&s.omega);
        for f in &s.force {
            row.extend(f.iter());
        }
        row.extend(s.torque.iter());
        table.push(row);
    }
    table
}
