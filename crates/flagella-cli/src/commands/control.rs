//! `flagella control [CONFIG.toml] [--out DIR]`: attitude control of the robot through
//! [`flagella::control::session`] (pivot: identification, the paper's inverse problem and the
//! open-loop, PID or LQR controller on the full simulation; free: turn to
//! `control.target_direction` and swim). Writes `timeseries.csv`, `summary.json`, plots
//! (PNG + SVG) and a ParaView series.

use crate::diagnostics::load_config;
use crate::output::Report;
use crate::plots::{
    averaged, break_wraps, column_series as series, period_title, position_plot, raw_key, spin_period,
    time_plot,
};
use crate::progress::bar;
use flagella::config::{ControlConfig, ControlProblem};
use flagella::control::session::{self, ControlOutcome};
use flagella::io::output::OutputDir;
use flagella::io::{run_files, Table};
use flagella_plot::{Series, Style};
use std::path::Path;

/// Loads a control configuration, or the defaults when `path` is `None`.
pub fn load(path: Option<&Path>) -> miette::Result<(ControlConfig, ControlProblem)> {
    load_config(path, ControlConfig::from_toml, ControlConfig::build)
}

/// Runs the verb.
pub fn run(path: Option<&Path>, out: &Path) -> miette::Result<Report> {
    let (config, problem) = load(path)?;
    let dir = OutputDir::create(out).map_err(|e| miette::miette!("{e}"))?;
    let summary = write_outcome(&problem, dir.path()).map_err(|e| miette::miette!("{e:#}"))?;
    let text = config.used_toml(&problem).map_err(|e| miette::miette!("{e}"))?;
    run_files::write_config_used(dir.path(), &text).map_err(|e| miette::miette!("{e}"))?;
    dir.commit().map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.display());
    let text = headline(&summary);
    Ok(Report::new(summary, text))
}

/// The numbers a user looks at first (the rest is in `summary.json`).
pub fn headline(summary: &serde_json::Value) -> String {
    let number = |v: &serde_json::Value, unit: &str| {
        v.as_f64()
            .map_or("none".to_string(), |x| format!("{x:.4} {unit}"))
    };
    if summary["setup"] == "pivot" {
        let mut text = format!(
            "pivot, {}: peak spin rate {}, motor limits {}",
            summary["controller"].as_str().unwrap_or(""),
            number(&summary["metrics"]["peak_spin_rate_rad_s"], "rad/s"),
            if summary["saturation_exceeded"] == true {
                "exceeded"
            } else {
                "respected"
            }
        );
        for (k, s) in summary["metrics"]["segments"]
            .as_array()
            .into_iter()
            .flatten()
            .enumerate()
        {
            let target = s["target_rad"].as_f64().unwrap_or(f64::NAN).to_degrees();
            text.push_str(&format!(
                "\nsegment {} ({}, target {target:.2} deg): settling time {}, overshoot {}, steady error {:.3} deg",
                k + 1,
                s["kind"].as_str().unwrap_or(""),
                number(&s["settling_time_s"], "s"),
                number(&s["overshoot_percent"], "%"),
                s["steady_error_rad"].as_f64().unwrap_or(f64::NAN).to_degrees()
            ));
        }
        text
    } else {
        format!(
            "free: aligned at {} (final angle to the target {}), swim distance along the target {}, energy {}",
            number(&summary["aligned_at_s"], "s"),
            number(&summary["final_angle_to_target_deg"], "deg"),
            number(&summary["swim_distance_along_target_m"], "m"),
            number(&summary["energy_J"], "J")
        )
    }
}

fn write_outcome(problem: &ControlProblem, out: &Path) -> anyhow::Result<serde_json::Value> {
    let progress = bar(problem.run.time.steps() as u64, "control");
    let outcome =
        session::run(problem, &mut |n, _| progress.set_position(n as u64)).map_err(anyhow::Error::msg)?;
    progress.finish_and_clear();
    let table = outcome.timeseries();
    run_files::write_run_data(
        out,
        &table,
        outcome.summary(),
        &problem.run.robot,
        outcome.frames(),
    )?;
    let n = problem.run.robot.count();
    match &outcome {
        ControlOutcome::Pivot { summary, .. } => {
            pivot_plots(out, &table, summary["controller"].as_str().unwrap_or(""), n)?
        }
        ControlOutcome::Free { .. } => free_plots(out, &table, n)?,
    }
    Ok(outcome.summary().clone())
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// Commanded (dashed, when the table has it) and applied rates of every motor, each motor in
/// its own colour.
fn rate_series(table: &Table, n: usize) -> Vec<Series> {
    let mut out = Vec::new();
    for i in 1..=n {
        let command = format!("omega{i}_cmd_rad_s");
        if table.column(&command).is_some() {
            out.push(
                series(table, &format!("omega{i} command"), &command, 1.0, Style::Dashed).with_color(i - 1),
            );
        }
        let applied = format!("omega{i}_rad_s");
        out.push(series(table, &format!("omega{i} applied"), &applied, 1.0, Style::Line).with_color(i - 1));
    }
    out
}

fn pivot_plots(out: &Path, table: &Table, controller: &str, n: usize) -> anyhow::Result<()> {
    time_plot(
        out,
        "pitch",
        format!("Pitch tracking ({controller})"),
        "pitch beta (deg)",
        vec![
            series(table, "simulated pitch", "pitch_rad", DEG, Style::Line),
            series(table, "reference", "reference_rad", DEG, Style::Dashed),
        ],
    )?;
    time_plot(
        out,
        "commands",
        "Spin rates: command (saturated) and applied (rate-limited)",
        "omega (rad/s)",
        rate_series(table, n),
    )?;
    let period = spin_period(table, n);
    let mut torques = averaged(
        "flagella, exact",
        series(table, "", "torque_y_N_m", 1.0, Style::Line),
        period,
        0,
    );
    torques.extend(averaged(
        "paper: point forces at the axes",
        series(table, "", "torque_approx_y_N_m", 1.0, Style::Dashed),
        period,
        1,
    ));
    torques.push(series(table, "disturbance", "disturbance_N_m", 1.0, Style::Line).with_color(2));
    torques.extend(raw_key(&torques, period));
    time_plot(
        out,
        "torque",
        period_title("Torque about the pivot (y_B)", period),
        "torque (N m)",
        torques,
    )?;
    Ok(())
}

fn free_plots(out: &Path, table: &Table, n: usize) -> anyhow::Result<()> {
    time_plot(
        out,
        "angle",
        "Free swimmer: angle between the axis and the target",
        "angle (deg)",
        vec![
            series(table, "angle to target", "angle_to_target_rad", DEG, Style::Line),
            // psi lies in [-90, 90] deg: its wraps are gaps, not lines across the plot.
            break_wraps(
                series(
                    table,
                    "roll error psi (in [-90, 90] deg)",
                    "roll_error_rad",
                    DEG,
                    Style::Line,
                ),
                180.0,
            ),
        ],
    )?;
    time_plot(
        out,
        "commands",
        "Free swimmer: spin rates",
        "omega (rad/s)",
        rate_series(table, n),
    )?;
    position_plot(out, table)?;
    crate::commands::run::path_plots(out, table)
}
