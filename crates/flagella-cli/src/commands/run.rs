//! `flagella run [CONFIG.toml] [--out DIR]`: simulate the robot (pivot or free) and write
//! `timeseries.csv`, `summary.json`, plots (PNG + SVG) and a ParaView time series.

use crate::diagnostics::load_config;
use crate::output::{vector_columns, write_csv, write_json};
use crate::progress::bar;
use anyhow::Context;
use flagella::body::SpinSchedule;
use flagella::config::{RunConfig, RunProblem, Setup};
use flagella::dynamics::free::{FreeModel, FreeRun};
use flagella::dynamics::loads::DirectLoads;
use flagella::dynamics::pivot::{PivotModel, PivotRun};
use flagella::dynamics::ReynoldsNumbers;
use flagella::studies::phase_table::provider_for;
use flagella_plot::{line_plot, LinePlot, Series, Style};

/// Samples of the phase table (spectral interpolation: 64 reproduce the direct solve to
/// rounding for the paper's robot, see tests/fast_paths.rs).
pub const PHASE_SAMPLES: usize = 64;
use serde_json::json;
use std::path::Path;

/// Loads a run configuration, or the built-in paper robot when `path` is `None`.
pub fn load(path: Option<&Path>) -> miette::Result<(RunConfig, RunProblem)> {
    load_config(path, RunConfig::from_toml, RunConfig::build)
}

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path) -> miette::Result<()> {
    let (config, problem) = load(path)?;
    std::fs::create_dir_all(out)
        .map_err(|e| miette::miette!("cannot create output directory {}: {e}", out.display()))?;
    let result = match &problem.setup {
        Setup::Pivot(setup) => {
            let model = problem.pivot_model(setup, problem.spin.clone());
            run_pivot(&problem, &model, out)
        }
        Setup::Free(setup) => {
            let model = problem.free_model(setup, problem.spin.clone());
            run_free(&problem, &model, out)
        }
    };
    result.map_err(|e| miette::miette!("{e:#}"))?;
    let config_copy = toml::to_string_pretty(&config).map_err(|e| miette::miette!("{e}"))?;
    std::fs::write(out.join("config_used.toml"), config_copy).map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

fn reynolds(problem: &RunProblem) -> ReynoldsNumbers {
    ReynoldsNumbers::new(
        problem.density,
        problem.spin.max_abs(),
        problem.robot.flagellum.helix_radius,
        problem.robot.flagellum.filament_radius,
        problem.viscosity,
    )
}

/// The rates at the end of the run if they are constant from some time on.
fn final_constant_rates(spin: &SpinSchedule, duration: f64) -> Option<[f64; 2]> {
    match spin {
        SpinSchedule::Constant(w) => Some(*w),
        SpinSchedule::Table { .. } => Some(spin.omega(duration)),
    }
}

/// Runs the pivot model and writes its outputs; returns the summary JSON.
pub fn run_pivot(problem: &RunProblem, model: &PivotModel, out: &Path) -> anyhow::Result<serde_json::Value> {
    let mut direct = problem.direct_loads(model.load_request());
    let mut loads = provider_for(direct.clone(), &model.spin, PHASE_SAMPLES).map_err(anyhow::Error::msg)?;
    let progress = bar(model.time.steps() as u64, "pivot");
    let run = model
        .simulate(loads.as_mut(), problem.vtk_every, &mut |n, _| {
            progress.set_position(n as u64)
        })
        .map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let summary = pivot_summary(problem, model, &mut direct, &run)?;
    write_pivot_outputs(out, model, &run, &summary)?;
    Ok(summary)
}

/// Summary of a pivot run: steady state (simulated and analytic), thrusts, oscillation.
pub fn pivot_summary(
    problem: &RunProblem,
    model: &PivotModel,
    loads: &mut DirectLoads,
    run: &PivotRun,
) -> anyhow::Result<serde_json::Value> {
    let samples = &run.samples;
    let end = samples.last().context("no samples")?.time;
    let omega_end = final_constant_rates(&model.spin, model.time.duration).unwrap_or([0.0; 2]);
    let w = omega_end[0].abs().max(omega_end[1].abs());
    let window = if w > 0.0 {
        (2.0 * std::f64::consts::PI / w).min(0.5 * end)
    } else {
        0.1 * end
    };
    let last: Vec<_> = samples.iter().filter(|s| s.time > end - window + 1e-12).collect();
    let mean = |f: &dyn Fn(&flagella::dynamics::pivot::PivotSample) -> f64| {
        last.iter().map(|s| f(s)).sum::<f64>() / last.len() as f64
    };
    let amplitude = |f: &dyn Fn(&flagella::dynamics::pivot::PivotSample) -> f64| {
        let values: Vec<f64> = last.iter().map(|s| f(s)).collect();
        0.5 * (values.iter().cloned().fold(f64::MIN, f64::max)
            - values.iter().cloned().fold(f64::MAX, f64::min))
    };
    let steady_simulated = mean(&|s| s.beta);
    let average = model
        .period_average(loads, omega_end, 64)
        .map_err(anyhow::Error::msg)?;
    let steady = model.steady_state(&average);
    let (steady_analytic, time_constant, steady_error) = match &steady {
        Ok(s) => (Some(s.pitch), Some(s.time_constant), None),
        Err(e) => (None, None, Some(e.to_string())),
    };
    // The time the simulated pitch first reaches 1 - 1/e of its plateau.
    let start = samples[0].beta;
    let rise = samples
        .iter()
        .find(|s| (s.beta - start).abs() >= (1.0 - (-1.0f64).exp()) * (steady_simulated - start).abs())
        .map(|s| s.time);
    Ok(json!({
        "setup": "pivot",
        "model": problem.model.name(),
        "coupling": problem.coupling.name(),
        "integrator": problem.time.integrator.name(),
        "dt_s": problem.time.dt,
        "duration_s": problem.time.duration,
        "rotlet_correction": problem.model.rotlet_correction(),
        "omega_final_rad_s": omega_end,
        "steady_pitch_rad": steady_simulated,
        "steady_pitch_deg": steady_simulated.to_degrees(),
        "steady_pitch_analytic_rad": steady_analytic,
        "steady_state_note": steady_error,
        "steady_torque_balance": "m g r_m sin(beta_ss) = <tau / c> / <1 / c> (period averages over the spin phase)",
        "mean_thrust_N": average.thrust,
        "mean_torque_y_N_m": average.torque_y,
        "torque_oscillation_amplitude_N_m": average.torque_amplitude,
        "mean_torque_y_simulated_window_N_m": mean(&|s| s.torque[0].y + s.torque[1].y),
        "mean_torque_y_paper_approximation_N_m": mean(&|s| s.torque_approx_y),
        "thrust_oscillation_amplitude_N": [amplitude(&|s| s.force[0].z), amplitude(&|s| s.force[1].z)],
        "pitch_oscillation_amplitude_rad": amplitude(&|s| s.beta),
        "force_period_s": if w > 0.0 { Some(2.0 * std::f64::consts::PI / w) } else { None },
        "time_constant_analytic_s": time_constant,
        "rise_time_63_percent_s": rise,
        "mean_damping_N_m_s": average.damping,
        "inertia_kg_m2": model.inertia(),
        "righting_stiffness_N_m": model.robot.head.righting_stiffness(),
        "reynolds": reynolds(problem),
        "fluid_inertia": "neglected (Stokes flow); see reynolds",
        "pivot_point_m": [model.setup.pivot.x, model.setup.pivot.y, model.setup.pivot.z],
        "condition_estimate_1norm": loads_condition(loads, model)?,
    }))
}

fn loads_condition(loads: &mut DirectLoads, model: &PivotModel) -> anyhow::Result<Option<f64>> {
    use flagella::dynamics::loads::phase_response;
    let request = flagella::dynamics::loads::LoadRequest {
        check_condition: true,
        ..model.load_request()
    };
    let r = phase_response(
        &loads.robot,
        &loads.model,
        loads.viscosity,
        loads.segment_length,
        model.robot.initial_phase,
        &request,
    )
    .map_err(anyhow::Error::msg)?;
    Ok(r.condition)
}

fn write_pivot_outputs(
    out: &Path,
    model: &PivotModel,
    run: &PivotRun,
    summary: &serde_json::Value,
) -> anyhow::Result<()> {
    let mut header: Vec<String> = [
        "time_s",
        "pitch_rad",
        "pitch_deg",
        "pitch_rate_rad_s",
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
    header.extend(vector_columns("torque_", "N_m"));
    header.extend(["torque_approx_y_N_m".to_string(), "damping_N_m_s".to_string()]);
    let rows: Vec<Vec<f64>> = run
        .samples
        .iter()
        .map(|s| {
            let total = s.torque[0] + s.torque[1];
            let mut row = vec![
                s.time,
                s.beta,
                s.beta.to_degrees(),
                s.rate,
                s.omega[0],
                s.omega[1],
            ];
            for v in [s.force[0], s.force[1], s.torque[0], s.torque[1]] {
                row.extend(v.iter());
            }
            row.extend([total.x, s.torque_y, total.z, s.torque_approx_y, s.damping]);
            row
        })
        .collect();
    write_csv(&out.join("timeseries.csv"), &header, &rows)?;
    write_json(&out.join("summary.json"), summary)?;
    let t: Vec<f64> = run.samples.iter().map(|s| s.time).collect();
    let series = |label: &str, f: &dyn Fn(&flagella::dynamics::pivot::PivotSample) -> f64, style: Style| {
        Series::new(
            label,
            t.iter().zip(&run.samples).map(|(t, s)| (*t, f(s))).collect(),
            style,
        )
    };
    let mut pitch_series = vec![series("simulated pitch", &|s| s.beta.to_degrees(), Style::Line)];
    if let Some(beta) = summary["steady_pitch_analytic_rad"].as_f64() {
        pitch_series.push(Series::new(
            "analytic steady state",
            vec![
                (t[0], beta.to_degrees()),
                (*t.last().unwrap_or(&0.0), beta.to_degrees()),
            ],
            Style::Dashed,
        ));
    }
    line_plot(
        &LinePlot {
            title: format!("Pitch ({} coupling)", model.coupling.name()),
            x_label: "time t (s)".into(),
            y_label: "pitch beta (deg)".into(),
            series: pitch_series,
            ..LinePlot::default()
        },
        &out.join("pitch"),
    )?;
    line_plot(
        &LinePlot {
            title: "Flagellar forces on the body (body frame)".into(),
            x_label: "time t (s)".into(),
            y_label: "force (N)".into(),
            series: vec![
                series("f1 z (thrust 1)", &|s| s.force[0].z, Style::Line),
                series("f2 z (thrust 2)", &|s| s.force[1].z, Style::Line),
                series("f1 x", &|s| s.force[0].x, Style::Dashed),
                series("f1 y", &|s| s.force[0].y, Style::Dashed),
            ],
            ..LinePlot::default()
        },
        &out.join("forces"),
    )?;
    line_plot(
        &LinePlot {
            title: "Torque about the pivot (y_B)".into(),
            x_label: "time t (s)".into(),
            y_label: "torque (N m)".into(),
            series: vec![
                series(
                    "exact, distributed forces",
                    &|s| s.torque[0].y + s.torque[1].y,
                    Style::Line,
                ),
                series("paper: (f1 - f2) x d/2", &|s| s.torque_approx_y, Style::Dashed),
            ],
            ..LinePlot::default()
        },
        &out.join("torque"),
    )?;
    if !run.frames.is_empty() {
        flagella::io::frames::write_frames(&out.join("paraview"), "robot", &model.robot, &run.frames)?;
    }
    Ok(())
}

/// Runs the free swimmer and writes its outputs.
pub fn run_free(problem: &RunProblem, model: &FreeModel, out: &Path) -> anyhow::Result<serde_json::Value> {
    let direct = problem.direct_loads(model.load_request());
    let mut loads = provider_for(direct, &model.spin, PHASE_SAMPLES).map_err(anyhow::Error::msg)?;
    let progress = bar(model.time.steps() as u64, "free swimming");
    let run: FreeRun = model
        .simulate(loads.as_mut(), problem.vtk_every, &mut |n, _| {
            progress.set_position(n as u64)
        })
        .map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let mut header: Vec<String> = vec!["time_s".into()];
    header.extend(vector_columns("position_", "m"));
    header.extend(["q_w", "q_x", "q_y", "q_z"].iter().map(|s| s.to_string()));
    header.extend(vector_columns("velocity_body_", "m_s"));
    header.extend(vector_columns("angular_velocity_body_", "rad_s"));
    header.extend(vector_columns("axis_", "1"));
    header.extend([
        "tilt_rad".to_string(),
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
            row.extend(s.state.velocity.iter());
            row.extend(s.state.angular_velocity.iter());
            row.extend(s.state.axis().iter());
            row.extend([s.state.tilt(), s.omega[0], s.omega[1]]);
            row.extend(s.force[0].iter());
            row.extend(s.force[1].iter());
            row.extend((s.torque[0] + s.torque[1]).iter());
            row
        })
        .collect();
    write_csv(&out.join("timeseries.csv"), &header, &rows)?;
    let last = run.samples.last().context("no samples")?;
    let n = run.samples.len() as f64;
    let summary = json!({
        "setup": "free",
        "model": problem.model.name(),
        "coupling": problem.coupling.name(),
        "integrator": problem.time.integrator.name(),
        "dt_s": problem.time.dt,
        "duration_s": problem.time.duration,
        "final_position_m": [last.state.position.x, last.state.position.y, last.state.position.z],
        "final_axis": [last.state.axis().x, last.state.axis().y, last.state.axis().z],
        "final_tilt_rad": last.state.tilt(),
        "steady_pitch_rad": last.state.tilt(),
        "mean_thrust_N": [run.samples.iter().map(|s| s.force[0].z).sum::<f64>() / n, run.samples.iter().map(|s| s.force[1].z).sum::<f64>() / n],
        "reynolds": reynolds(problem),
        "fluid_inertia": "neglected (Stokes flow); see reynolds",
        "rotlet_correction": problem.model.rotlet_correction(),
    });
    write_json(&out.join("summary.json"), &summary)?;
    let t: Vec<f64> = run.samples.iter().map(|s| s.time).collect();
    let series = |label: &str, f: &dyn Fn(&flagella::dynamics::free::FreeSample) -> f64| {
        Series::new(
            label,
            t.iter().zip(&run.samples).map(|(t, s)| (*t, f(s))).collect(),
            Style::Line,
        )
    };
    line_plot(
        &LinePlot {
            title: "Free swimmer: tilt of the axis from the vertical".into(),
            x_label: "time t (s)".into(),
            y_label: "tilt (deg)".into(),
            series: vec![series("tilt", &|s| s.state.tilt().to_degrees())],
            ..LinePlot::default()
        },
        &out.join("pitch"),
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
    line_plot(
        &LinePlot {
            title: "Flagellar forces on the body (body frame)".into(),
            x_label: "time t (s)".into(),
            y_label: "force (N)".into(),
            series: vec![
                series("f1 z", &|s| s.force[0].z),
                series("f2 z", &|s| s.force[1].z),
            ],
            ..LinePlot::default()
        },
        &out.join("forces"),
    )?;
    if !run.frames.is_empty() {
        flagella::io::frames::write_frames(&out.join("paraview"), "robot", &model.robot, &run.frames)?;
    }
    Ok(summary)
}
