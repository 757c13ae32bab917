//! `flagella control [CONFIG.toml] [--out DIR]`: attitude control of the robot. Pivot set-up:
//! identifies the linear model from the simulation, solves the paper's inverse problem (the
//! paper's 35 deg example beside the configured reference), runs the configured controller
//! (open loop, PID or LQR) on the full nonlinear simulation and writes `timeseries.csv`,
//! `summary.json` and plots (PNG + SVG). Free set-up: turns the axis to
//! `control.target_direction` and swims along it.

use crate::diagnostics::load_config;
use crate::output::{vector_columns, write_csv, write_json};
use crate::progress::bar;
use flagella::body::SpinSchedule;
use flagella::config::{ControlConfig, ControlProblem, Setup};
use flagella::control::inverse::{self, MotorLimits};
use flagella::control::{
    simulate_free, simulate_pivot, ClosedLoopRun, FreeControlRun, FreeTurnMap, Identification, StateSpace,
};
use flagella::dynamics::free::FreeModel;
use flagella::dynamics::loads::DirectLoads;
use flagella::dynamics::pivot::PivotModel;
use flagella::dynamics::ReynoldsNumbers;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use serde_json::json;
use std::path::Path;

/// Loads a control configuration, or the defaults when `path` is `None`.
pub fn load(path: Option<&Path>) -> miette::Result<(ControlConfig, ControlProblem)> {
    load_config(path, ControlConfig::from_toml, ControlConfig::build)
}

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path) -> miette::Result<()> {
    let (config, problem) = load(path)?;
    std::fs::create_dir_all(out)
        .map_err(|e| miette::miette!("cannot create output directory {}: {e}", out.display()))?;
    let p = &problem.run;
    let result = match &p.setup {
        Setup::Pivot(setup) => {
            let model = p.pivot_model(setup, SpinSchedule::Constant([0.0; 2]));
            run_pivot(&problem, &model, out)
        }
        Setup::Free(setup) => {
            let model = p.free_model(setup, SpinSchedule::Constant([0.0; 2]));
            run_free(&problem, &model, out)
        }
    };
    result.map_err(|e| miette::miette!("{e:#}"))?;
    let text = config.to_toml_string().map_err(|e| miette::miette!("{e}"))?;
    std::fs::write(out.join("config_used.toml"), text).map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

fn reynolds(problem: &ControlProblem, omega: f64) -> ReynoldsNumbers {
    let p = &problem.run;
    ReynoldsNumbers::new(
        p.density,
        omega,
        p.robot.flagellum.helix_radius,
        p.robot.flagellum.filament_radius,
        p.viscosity,
    )
}

fn loads_for(
    problem: &ControlProblem,
    robot: &flagella::body::Robot,
    request: flagella::dynamics::loads::LoadRequest,
) -> DirectLoads {
    DirectLoads::new(
        robot.clone(),
        problem.run.model,
        problem.run.viscosity,
        problem.run.segment_length,
        request,
    )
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
    let d = model.robot.spacing;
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

fn run_pivot(problem: &ControlProblem, model: &PivotModel, out: &Path) -> anyhow::Result<()> {
    let options = problem.pivot.as_ref().expect("pivot options");
    let mut loads = loads_for(problem, &model.robot, model.load_request());
    let id = Identification::identify(
        model,
        &mut loads,
        &problem.section.identification_omegas,
        problem.section.identification_samples,
    )
    .map_err(anyhow::Error::msg)?;
    let ss = StateSpace::new(model, &id);
    let paper = inverse_report(&id, model, problem.section.paper_reference, &options.limits);
    let progress = bar(model.time.steps() as u64, options.controller.name());
    let run = simulate_pivot(model, &mut loads, &id, options, &mut |n, _| {
        progress.set_position(n as u64)
    })
    .map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let k = model.robot.head.righting_stiffness();
    let reference_solutions: Vec<_> = options
        .reference
        .points
        .iter()
        .map(|p| inverse::solve(&id, k, model.robot.spacing, p.1, &options.limits).ok())
        .collect();
    let eig = ss.eigenvalues();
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
        "identification": id,
        "state_space": {
            "A": [[ss.a[(0, 0)], ss.a[(0, 1)]], [ss.a[(1, 0)], ss.a[(1, 1)]]],
            "B_omega": [[ss.b[(0, 0)], ss.b[(0, 1)]], [ss.b[(1, 0)], ss.b[(1, 1)]]],
            "B_paper_thrust": [[ss.b_paper_thrust[(0, 0)], ss.b_paper_thrust[(0, 1)]], [ss.b_paper_thrust[(1, 0)], ss.b_paper_thrust[(1, 1)]]],
            "eigenvalues": eig,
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
    write_pivot_outputs(out, &model.robot, &run, &summary)
}

fn write_pivot_outputs(
    out: &Path,
    robot: &flagella::body::Robot,
    run: &ClosedLoopRun,
    summary: &serde_json::Value,
) -> anyhow::Result<()> {
    let mut header: Vec<String> = [
        "time_s",
        "pitch_rad",
        "pitch_deg",
        "pitch_rate_rad_s",
        "reference_rad",
        "reference_deg",
        "measured_pitch_rad",
        "omega1_cmd_rad_s",
        "omega2_cmd_rad_s",
        "omega1_rad_s",
        "omega2_rad_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(vector_columns("f1", "N"));
    header.extend(vector_columns("f2", "N"));
    header.extend(vector_columns("t1", "N_m"));
    header.extend(vector_columns("t2", "N_m"));
    header.extend([
        "torque_y_N_m".to_string(),
        "torque_approx_y_N_m".into(),
        "disturbance_N_m".into(),
    ]);
    let rows: Vec<Vec<f64>> = run
        .samples
        .iter()
        .map(|s| {
            let mut row = vec![
                s.time,
                s.beta,
                s.beta.to_degrees(),
                s.rate,
                s.reference,
                s.reference.to_degrees(),
                s.measured,
                s.omega_cmd[0],
                s.omega_cmd[1],
                s.omega[0],
                s.omega[1],
            ];
            for v in [s.force[0], s.force[1], s.torque[0], s.torque[1]] {
                row.extend(v.iter());
            }
            row.extend([s.torque_y, s.torque_approx_y, s.disturbance]);
            row
        })
        .collect();
    write_csv(&out.join("timeseries.csv"), &header, &rows)?;
    write_json(&out.join("summary.json"), summary)?;
    if !run.frames.is_empty() {
        flagella::io::frames::write_frames(&out.join("paraview"), "robot", robot, &run.frames)?;
    }
    let series = |label: &str, f: &dyn Fn(&flagella::control::ControlSample) -> f64, style: Style| {
        Series::new(label, run.samples.iter().map(|s| (s.time, f(s))).collect(), style)
    };
    let name = summary["controller"].as_str().unwrap_or("");
    line_plot(
        &LinePlot {
            title: format!("Pitch tracking ({name})"),
            x_label: "time t (s)".into(),
            y_label: "pitch beta (deg)".into(),
            series: vec![
                series("simulated pitch", &|s| s.beta.to_degrees(), Style::Line),
                series("reference", &|s| s.reference.to_degrees(), Style::Dashed),
            ],
            ..LinePlot::default()
        },
        &out.join("pitch"),
    )?;
    line_plot(
        &LinePlot {
            title: "Spin rates: command (saturated) and applied (rate-limited)".into(),
            x_label: "time t (s)".into(),
            y_label: "omega (rad/s)".into(),
            series: vec![
                series("omega1 command", &|s| s.omega_cmd[0], Style::Dashed),
                series("omega1 applied", &|s| s.omega[0], Style::Line),
                series("omega2 applied", &|s| s.omega[1], Style::Line),
            ],
            ..LinePlot::default()
        },
        &out.join("commands"),
    )?;
    line_plot(
        &LinePlot {
            title: "Torque about the pivot (y_B)".into(),
            x_label: "time t (s)".into(),
            y_label: "torque (N m)".into(),
            series: vec![
                series("flagella, exact", &|s| s.torque_y, Style::Line),
                series("paper: (f1 - f2) x d/2", &|s| s.torque_approx_y, Style::Dashed),
                series("disturbance", &|s| s.disturbance, Style::Line),
            ],
            ..LinePlot::default()
        },
        &out.join("torque"),
    )?;
    Ok(())
}

fn run_free(problem: &ControlProblem, model: &FreeModel, out: &Path) -> anyhow::Result<()> {
    let options = problem.free.as_ref().expect("free options");
    let mut loads = loads_for(problem, &model.robot, model.load_request());
    let omega = problem
        .section
        .identification_omegas
        .last()
        .copied()
        .unwrap_or(20.94);
    let map = FreeTurnMap::identify(model, &mut loads, omega, problem.section.identification_samples)
        .map_err(anyhow::Error::msg)?;
    let progress = bar(model.time.steps() as u64, "free control");
    let run: FreeControlRun = simulate_free(model, &mut loads, &map, options, &mut |n, _| {
        progress.set_position(n as u64)
    })
    .map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let mut header: Vec<String> = vec!["time_s".into()];
    header.extend(vector_columns("position_", "m"));
    header.extend(["q_w", "q_x", "q_y", "q_z"].iter().map(|s| s.to_string()));
    header.extend(vector_columns("axis_", "1"));
    header.extend([
        "angle_to_target_rad".to_string(),
        "roll_error_rad".into(),
        "phase_0turn_1swim".into(),
        "omega1_cmd_rad_s".into(),
        "omega2_cmd_rad_s".into(),
        "omega1_rad_s".into(),
        "omega2_rad_s".into(),
    ]);
    header.extend(vector_columns("f1", "N"));
    header.extend(vector_columns("f2", "N"));
    header.extend(vector_columns("torque_", "N_m"));
    let rows: Vec<Vec<f64>> = run
        .samples
        .iter()
        .map(|s| {
            let q = s.state.orientation.quaternion();
            let mut row = vec![s.time];
            row.extend(s.state.position.iter());
            row.extend([q.w, q.i, q.j, q.k]);
            row.extend(s.state.axis().iter());
            row.extend([
                s.angle_to_target,
                s.roll_error,
                f64::from(s.phase),
                s.omega_cmd[0],
                s.omega_cmd[1],
                s.omega[0],
                s.omega[1],
            ]);
            row.extend(s.force[0].iter());
            row.extend(s.force[1].iter());
            row.extend(s.torque.iter());
            row
        })
        .collect();
    write_csv(&out.join("timeseries.csv"), &header, &rows)?;
    let last = run.samples.last().map(|s| s.state);
    let summary = json!({
        "setup": "free",
        "model": problem.run.model.name(),
        "coupling": problem.run.coupling.name(),
        "dt_s": problem.run.time.dt,
        "duration_s": problem.run.time.duration,
        "com_offset_m": model.robot.head.com_offset,
        "options": options,
        "turn_map": map,
        "aligned_at_s": run.aligned_at,
        "final_angle_to_target_deg": run.final_angle.to_degrees(),
        "swim_distance_along_target_m": run.swim_distance,
        "swim_direction_error_deg": run.swim_direction_error.map(f64::to_degrees),
        "peak_spin_rate_rad_s": run.peak_spin_rate,
        "peak_spin_acceleration_rad_s2": run.peak_spin_acceleration,
        "saturation_exceeded": run.peak_spin_rate > options.limits.max_spin_rate * (1.0 + 1e-12)
            || run.peak_spin_acceleration > options.limits.max_spin_acceleration * (1.0 + 1e-9),
        "final_axis": last.map(|s| [s.axis().x, s.axis().y, s.axis().z]),
        "final_position_m": last.map(|s| [s.position.x, s.position.y, s.position.z]),
        "reynolds": reynolds(problem, run.peak_spin_rate),
        "fluid_inertia": "neglected (Stokes flow); see reynolds",
    });
    write_json(&out.join("summary.json"), &summary)?;
    let series = |label: &str, f: &dyn Fn(&flagella::control::FreeControlSample) -> f64| {
        Series::new(
            label,
            run.samples.iter().map(|s| (s.time, f(s))).collect(),
            Style::Line,
        )
    };
    line_plot(
        &LinePlot {
            title: "Free swimmer: angle between the axis and the target".into(),
            x_label: "time t (s)".into(),
            y_label: "angle (deg)".into(),
            series: vec![
                series("angle to target", &|s| s.angle_to_target.to_degrees()),
                series("roll error psi", &|s| s.roll_error.to_degrees()),
            ],
            ..LinePlot::default()
        },
        &out.join("angle"),
    )?;
    line_plot(
        &LinePlot {
            title: "Free swimmer: spin rates".into(),
            x_label: "time t (s)".into(),
            y_label: "omega (rad/s)".into(),
            series: vec![
                series("omega1", &|s| s.omega[0]),
                series("omega2", &|s| s.omega[1]),
            ],
            ..LinePlot::default()
        },
        &out.join("commands"),
    )?;
    line_plot(
        &LinePlot {
            title: "Free swimmer: position of the head".into(),
            x_label: "time t (s)".into(),
            y_label: "position (m)".into(),
            series: vec![
                series("x", &|s| s.state.position.x),
                series("y", &|s| s.state.position.y),
                series("z", &|s| s.state.position.z),
            ],
            ..LinePlot::default()
        },
        &out.join("position"),
    )?;
    Ok(())
}
