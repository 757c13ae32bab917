//! Fig. 6 files: the pitch against time of every run with its analytic steady state dashed
//! (`fig6a_pitch_vs_time`), the simulated plateaus and the analytic steady pitch against
//! `omega` (`fig6b_steady_vs_omega`), and the steady pitch against `R/lambda` and `lambda/l`
//! (`fig6c_steady_vs_radius`, `fig6d_steady_vs_pitch`).

use super::{write_rows, write_rows_with_header};
use anyhow::Result;
use flagella::studies::figures::deg;
use flagella::studies::figures::fig6::{SWEEP_D_OVER_R, SWEEP_L_OVER_R, SWEEP_OMEGA, SWEEP_R_OVER_LAMBDA};
use flagella::studies::figures::Fig6Pitch;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Writes the selected panels.
pub fn write(f: &Fig6Pitch, figures: &[&str], out: &Path) -> Result<()> {
    if figures.contains(&"fig6a_pitch_vs_time") {
        write_rows_with_header(
            &out.join("fig6a_pitch_vs_time.csv"),
            &f.pitch_columns(),
            &f.pitch_rows(),
        )?;
        // Each run and its analytic steady state (dashed) in one colour.
        let series: Vec<Series> = f
            .runs
            .iter()
            .enumerate()
            .flat_map(|(k, r)| {
                [
                    Series::new(
                        format!("omega = {:.2} rad/s", r.omega),
                        r.time.iter().zip(&r.pitch).map(|(t, b)| (*t, deg(*b))).collect(),
                        Style::Line,
                    )
                    .with_color(k),
                    Series::new(
                        "",
                        vec![(0.0, deg(r.steady)), (f.request.duration, deg(r.steady))],
                        Style::Dashed,
                    )
                    .with_color(k),
                ]
            })
            .collect();
        line_plot(
            &LinePlot {
                title: "(a) pitch on the pivot, counter-rotation (dashed: analytic steady state)".into(),
                x_label: "time t (s)".into(),
                y_label: "pitch beta (deg)".into(),
                series,
                ..LinePlot::default()
            },
            &out.join("fig6a_pitch_vs_time"),
        )?;
    }
    if figures.contains(&"fig6b_steady_vs_omega") {
        write_rows(&out.join("fig6b_steady_vs_omega.csv"), &f.steady_rows())?;
        line_plot(
            &LinePlot {
                title: "(b) steady pitch against spin rate".into(),
                x_label: "spin rate omega (rad/s)".into(),
                y_label: "steady pitch beta_ss (deg)".into(),
                series: vec![
                    Series::new(
                        "simulated plateau",
                        f.runs.iter().map(|r| (r.omega, deg(r.plateau))).collect(),
                        Style::Points,
                    ),
                    Series::new(
                        "analytic: m g r_m sin(beta) = <tau>",
                        f.runs.iter().map(|r| (r.omega, deg(r.steady))).collect(),
                        Style::Line,
                    ),
                ],
                ..LinePlot::default()
            },
            &out.join("fig6b_steady_vs_omega"),
        )?;
    }
    let steady = |title: String, x_label: &str, x: &[f64], y: &[f64], stem: &str| {
        line_plot(
            &LinePlot {
                title,
                x_label: x_label.into(),
                y_label: "steady pitch beta_ss (deg)".into(),
                series: vec![Series::new(
                    "simulation (analytic steady state)",
                    x.iter().zip(y).map(|(x, b)| (*x, deg(*b))).collect(),
                    Style::LinePoints,
                )],
                ..LinePlot::default()
            },
            &out.join(stem),
        )
    };
    if figures.contains(&"fig6c_steady_vs_radius") {
        write_rows(&out.join("fig6c_steady_vs_radius.csv"), &f.radius_rows())?;
        steady(
            format!(
                "(c) steady pitch, l/R = {SWEEP_L_OVER_R}, d/R = {SWEEP_D_OVER_R}, omega = {SWEEP_OMEGA} rad/s"
            ),
            "normalised radius R/lambda (1)",
            &f.r_over_lambda,
            &f.steady_vs_radius,
            "fig6c_steady_vs_radius",
        )?;
    }
    if figures.contains(&"fig6d_steady_vs_pitch") {
        write_rows(&out.join("fig6d_steady_vs_pitch.csv"), &f.length_rows())?;
        steady(
            format!(
                "(d) steady pitch, R/lambda = {SWEEP_R_OVER_LAMBDA}, d/R = {SWEEP_D_OVER_R}, omega = {SWEEP_OMEGA} \
                 rad/s"
            ),
            "normalised pitch lambda/l (1)",
            &f.lambda_over_l,
            &f.steady_vs_length,
            "fig6d_steady_vs_pitch",
        )?;
    }
    Ok(())
}
