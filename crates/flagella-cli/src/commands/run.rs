//! `flagella run [CONFIG.toml] [--out DIR]`: simulate the robot (pivot, free or clamped) with
//! the library's [`Simulation`] and write `timeseries.csv`, `summary.json`, plots (PNG + SVG)
//! and a ParaView time series.

use crate::diagnostics::load_config;
use crate::plots::{averaged, column_series, period_title, raw_key, spin_period};
use crate::progress::bar;
use flagella::config::{RunConfig, RunProblem};
use flagella::dynamics::simulation::{Simulation, SimulationRun};
use flagella::io::output::OutputDir;
use flagella::io::{run_files, Table};
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Loads a run configuration, or the built-in paper robot when `path` is `None`.
pub fn load(path: Option<&Path>) -> miette::Result<(RunConfig, RunProblem)> {
    load_config(path, RunConfig::from_toml, RunConfig::build)
}

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path) -> miette::Result<()> {
    let (config, problem) = load(path)?;
    let simulation = problem.simulation();
    // Everything goes to a staging directory that replaces `out` only when complete.
    let dir = OutputDir::create(out).map_err(|e| miette::miette!("{e}"))?;
    simulate_and_write(&simulation, dir.path()).map_err(|e| miette::miette!("{e:#}"))?;
    let config_copy = config.to_toml_string().map_err(|e| miette::miette!("{e}"))?;
    run_files::write_config_used(dir.path(), &config_copy).map_err(|e| miette::miette!("{e}"))?;
    dir.commit().map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    Ok(())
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
    line_plot(
        &LinePlot {
            title: format!("Pitch ({} coupling)", simulation.coupling.name()),
            x_label: "time t (s)".into(),
            y_label: "pitch beta (deg)".into(),
            series: pitch_series,
            ..LinePlot::default()
        },
        &out.join("pitch"),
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
    line_plot(
        &LinePlot {
            title: "Free swimmer: tilt of the axis from the vertical".into(),
            x_label: "time t (s)".into(),
            y_label: "tilt (deg)".into(),
            series: vec![column_series(
                table,
                "tilt",
                "tilt_rad",
                180.0 / std::f64::consts::PI,
                Style::Line,
            )],
            ..LinePlot::default()
        },
        &out.join("pitch"),
    )?;
    line_plot(
        &LinePlot {
            title: "Free swimmer: position of the head".into(),
            x_label: "time t (s)".into(),
            y_label: "position (m)".into(),
            series: ["x", "y", "z"]
                .iter()
                .map(|c| column_series(table, c, &format!("position_{c}_m"), 1.0, Style::Line))
                .collect(),
            ..LinePlot::default()
        },
        &out.join("position"),
    )?;
    force_plot(out, simulation, table)
}
