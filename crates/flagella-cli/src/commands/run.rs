//! `flagella run [CONFIG.toml] [--out DIR]`: simulate the robot (pivot, free or clamped) with
//! the library's [`Simulation`] and write `timeseries.csv`, `summary.json`, plots (PNG + SVG)
//! and a ParaView time series; prints the headline numbers (or, with `--json`, the summary).

use crate::diagnostics::load_config;
use crate::output::Report;
use crate::plots::{averaged, column_series, period_title, position_plot, raw_key, spin_period, time_plot};
use crate::progress::bar;
use flagella::config::{RunConfig, RunProblem};
use flagella::dynamics::simulation::{Simulation, SimulationRun};
use flagella::io::output::OutputDir;
use flagella::io::{run_files, Table};
use flagella_plot::{line_plot, quiver_panels, Arrow, LinePlot, QuiverPanel, Series, Style};
use std::path::Path;

/// Loads a run configuration, or the built-in paper robot when `path` is `None`.
pub fn load(path: Option<&Path>) -> miette::Result<(RunConfig, RunProblem)> {
    load_config(path, RunConfig::from_toml, RunConfig::build)
}

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path) -> miette::Result<Report> {
    let (config, problem) = load(path)?;
    let simulation = problem.simulation();
    // Everything goes to a staging directory that replaces `out` only when complete.
    let dir = OutputDir::create(out).map_err(|e| miette::miette!("{e}"))?;
    let result = simulate_and_write(&simulation, dir.path()).map_err(|e| miette::miette!("{e:#}"))?;
    let config_copy = config.to_toml_string().map_err(|e| miette::miette!("{e}"))?;
    run_files::write_config_used(dir.path(), &config_copy).map_err(|e| miette::miette!("{e}"))?;
    dir.commit().map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    Ok(Report::new(result.summary_json(), headline(&result)))
}

/// The numbers a user looks at first (the rest is in `summary.json`).
pub fn headline(result: &SimulationRun) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    match result {
        SimulationRun::Pivot { summary, .. } => {
            let analytic = summary
                .steady_pitch_analytic_rad
                .map_or("none (see steady_state_note)".to_string(), |b| {
                    format!("{:.2} deg", b.to_degrees())
                });
            let rise = summary
                .rise_time_63_percent_s
                .map_or("not reached".to_string(), |t| format!("{t:.2} s"));
            format!(
                "pivot: steady pitch {:.2} deg (mean over the last period; analytic {analytic}), \
                 63 % rise time {rise}\nmean thrust per flagellum (N): {}; mean torque about the pivot {:.4e} N m",
                summary.steady_pitch_deg,
                list(&summary.mean_thrust),
                summary.mean_torque_y
            )
        }
        SimulationRun::Free { summary, .. } => format!(
            "free: mean speed {:.4e} m/s, {:.4e} m along the initial axis, lateral drift {:.4e} m, \
             final tilt {:.2} deg\nmean thrust per flagellum (N): {}",
            summary.mean_speed_m_s,
            summary.distance_along_initial_axis_m,
            summary.lateral_drift_m,
            summary.final_tilt_rad.to_degrees(),
            list(&summary.mean_thrust)
        ),
        SimulationRun::Clamped { summary, .. } => format!(
            "clamped: mean thrust per flagellum (N): {}; mean force on the head (N): {}; mean torque about the COG (N m): {}",
            list(&summary.mean_thrust),
            list(&summary.mean_force),
            list(&summary.mean_torque)
        ),
    }
}

/// Runs `simulation` with a progress bar and writes its outputs into `out`.
pub fn simulate_and_write(simulation: &Simulation, out: &Path) -> anyhow::Result<SimulationRun> {
    let progress = bar(simulation.time.steps() as u64, simulation.setup.name());
    let result = simulation
        .run(&mut |n, _| progress.set_position(n as u64))
        .map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let table = result.timeseries();
    run_files::write_run_data(
        out,
        &table,
        &result.summary_json(),
        &simulation.robot,
        result.frames(),
    )?;
    match &result {
        SimulationRun::Pivot { summary, .. } => {
            pivot_plots(out, simulation, &table, summary.steady_pitch_analytic_rad)?
        }
        SimulationRun::Free { .. } => free_plots(out, simulation, &table)?,
        SimulationRun::Clamped { .. } => force_plot(out, simulation, &table)?,
    }
    Ok(result)
}

/// Thrust (`z` force) of every flagellum, plus the lateral force of flagellum 1: each the
/// mean over one spin period over its pale raw trace.
fn force_plot(out: &Path, simulation: &Simulation, table: &Table) -> anyhow::Result<()> {
    let n = simulation.robot.count();
    let period = spin_period(table, n);
    let mut columns: Vec<(String, String, Style)> = (1..=n)
        .map(|i| (format!("f{i} z (thrust {i})"), format!("f{i}z_N"), Style::Line))
        .collect();
    columns.push(("f1 x".into(), "f1x_N".into(), Style::Dashed));
    columns.push(("f1 y".into(), "f1y_N".into(), Style::Dashed));
    let mut series: Vec<Series> = columns
        .iter()
        .enumerate()
        .flat_map(|(k, (label, column, style))| {
            averaged(label, column_series(table, "", column, 1.0, *style), period, k)
        })
        .collect();
    series.extend(raw_key(&series, period));
    line_plot(
        &LinePlot {
            title: period_title("Forces on the body (body frame)", period),
            x_label: "time t (s)".into(),
            y_label: "force (N)".into(),
            series,
            ..LinePlot::default()
        },
        &out.join("forces"),
    )?;
    Ok(())
}

fn pivot_plots(
    out: &Path,
    simulation: &Simulation,
    table: &Table,
    steady: Option<f64>,
) -> anyhow::Result<()> {
    let t = table.column("time_s").unwrap_or_default();
    let mut pitch_series = vec![column_series(
        table,
        "simulated pitch",
        "pitch_deg",
        1.0,
        Style::Line,
    )];
    if let Some(beta) = steady {
        pitch_series.push(Series::new(
            "analytic steady state",
            vec![
                (t.first().copied().unwrap_or(0.0), beta.to_degrees()),
                (t.last().copied().unwrap_or(0.0), beta.to_degrees()),
            ],
            Style::Dashed,
        ));
    }
    time_plot(
        out,
        "pitch",
        format!("Pitch ({} coupling)", simulation.coupling.name()),
        "pitch beta (deg)",
        pitch_series,
    )?;
    force_plot(out, simulation, table)?;
    let n = simulation.robot.count();
    let period = spin_period(table, n);
    let exact: Vec<String> = (1..=n).map(|i| format!("t{i}y_N_m")).collect();
    let columns: Vec<Vec<f64>> = exact
        .iter()
        .map(|c| table.column(c).unwrap_or_default())
        .collect();
    let total: Vec<(f64, f64)> = t
        .iter()
        .enumerate()
        .map(|(k, t)| (*t, columns.iter().map(|c| c[k]).sum()))
        .collect();
    let mut series = averaged(
        "exact, distributed forces",
        Series::new("", total, Style::Line),
        period,
        0,
    );
    series.extend(averaged(
        "paper: point forces at the axes",
        column_series(table, "", "torque_approx_y_N_m", 1.0, Style::Dashed),
        period,
        1,
    ));
    series.extend(raw_key(&series, period));
    line_plot(
        &LinePlot {
            title: period_title("Torque about the pivot (y_B)", period),
            x_label: "time t (s)".into(),
            y_label: "torque (N m)".into(),
            series,
            ..LinePlot::default()
        },
        &out.join("torque"),
    )?;
    Ok(())
}

fn free_plots(out: &Path, simulation: &Simulation, table: &Table) -> anyhow::Result<()> {
    time_plot(
        out,
        "pitch",
        "Free swimmer: tilt of the axis from the vertical",
        "tilt (deg)",
        vec![column_series(
            table,
            "tilt",
            "tilt_rad",
            180.0 / std::f64::consts::PI,
            Style::Line,
        )],
    )?;
    position_plot(out, table)?;
    path_plots(out, table)?;
    force_plot(out, simulation, table)
}

/// The head's path projected on the three inertial coordinate planes (`path`, equal aspect,
/// mm), with the body axis drawn as arrows at ten instants, and its speed against time
/// (`speed`: the magnitude of the body-frame velocity, which is the inertial speed; only when
/// the table has the velocity columns).
pub fn path_plots(out: &Path, table: &Table) -> anyhow::Result<()> {
    let mm = 1e3;
    let column = |c: &str| table.column(c).unwrap_or_default();
    let p = [
        column("position_x_m"),
        column("position_y_m"),
        column("position_z_m"),
    ];
    let a = [
        column("axis_x_dimensionless"),
        column("axis_y_dimensionless"),
        column("axis_z_dimensionless"),
    ];
    let n = p[0].len();
    let extent = (0..3)
        .map(|c| {
            let (lo, hi) = p[c]
                .iter()
                .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
            hi - lo
        })
        .fold(0.0, f64::max);
    let arrow_length = if extent > 0.0 { 0.1 * mm * extent } else { 1.0 };
    let panel = |i: usize, j: usize, title: &str| {
        let names = ["x", "y", "z"];
        let arrows = if a[0].len() == n && n > 1 {
            (0..10)
                .map(|k| k * (n - 1) / 9)
                .map(|k| Arrow {
                    x: mm * p[i][k],
                    y: mm * p[j][k],
                    dx: arrow_length * a[i][k],
                    dy: arrow_length * a[j][k],
                    emphasis: k == n - 1,
                })
                .collect()
        } else {
            Vec::new()
        };
        QuiverPanel {
            title: title.to_string(),
            polylines: vec![(0..n).map(|k| (mm * p[i][k], mm * p[j][k])).collect()],
            arrows,
            x_label: format!("{} (mm)", names[i]),
            y_label: format!("{} (mm)", names[j]),
        }
    };
    quiver_panels(
        &[
            panel(0, 1, "path, top view (x-y); arrows: body axis"),
            panel(0, 2, "side view (x-z)"),
            panel(1, 2, "side view (y-z)"),
        ],
        3,
        &out.join("path"),
        (1800, 700),
    )?;
    let t = column("time_s");
    let v = [
        column("velocity_body_x_m_s"),
        column("velocity_body_y_m_s"),
        column("velocity_body_z_m_s"),
    ];
    if v[0].is_empty() {
        return Ok(());
    }
    let speed = (0..t.len().min(v[0].len()))
        .map(|k| {
            (
                t[k],
                mm * (v[0][k].powi(2) + v[1][k].powi(2) + v[2][k].powi(2)).sqrt(),
            )
        })
        .collect();
    time_plot(
        out,
        "speed",
        "Free swimmer: speed of the head",
        "speed (mm/s)",
        vec![Series::new("speed", speed, Style::Line)],
    )?;
    Ok(())
}
