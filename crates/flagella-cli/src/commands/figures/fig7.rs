//! Fig. 7 files: the thrust of each flagellum against its own rate with the fitted lines
//! (`fig7a_thrust_vs_omega`), and the pitch at the open-loop rates for `beta_ref` beside the
//! run at the paper's 201.6 rpm (`fig7b_controlled_pitch`).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::{deg, last, Fig7Control};
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Writes the selected panels.
pub fn write(f: &Fig7Control, figures: &[&str], out: &Path) -> Result<()> {
    if figures.contains(&"fig7a_thrust_vs_omega") {
        write_rows(&out.join("fig7a_thrust_vs_omega.csv"), &f.thrust_rows())?;
        let wmax = last(&f.omegas);
        line_plot(
            &LinePlot {
                title: format!(
                    "(a) thrust, K1 = {:.3e}, K2 = {:.3e} N s/rad",
                    f.thrust_slope[0], f.thrust_slope[1]
                ),
                x_label: "spin rate of the flagellum omega_j (rad/s)".into(),
                y_label: "period-averaged thrust f_j (N)".into(),
                series: vec![
                    Series::new(
                        "flagellum 1 (omega_1 > 0)",
                        f.omegas.iter().zip(&f.thrust[0]).map(|(w, t)| (*w, *t)).collect(),
                        Style::Points,
                    )
                    .with_color(0),
                    Series::new(
                        "flagellum 2 (omega_2 < 0)",
                        f.omegas.iter().zip(&f.thrust[1]).map(|(w, t)| (-w, *t)).collect(),
                        Style::Points,
                    )
                    .with_color(1),
                    Series::new(
                        "fit K1 omega",
                        vec![(0.0, 0.0), (wmax, f.thrust_slope[0] * wmax)],
                        Style::Dashed,
                    )
                    .with_color(0),
                    Series::new(
                        "fit K2 omega",
                        vec![(0.0, 0.0), (-wmax, -f.thrust_slope[1] * wmax)],
                        Style::Dashed,
                    )
                    .with_color(1),
                ],
                ..LinePlot::default()
            },
            &out.join("fig7a_thrust_vs_omega"),
        )?;
    }
    if figures.contains(&"fig7b_controlled_pitch") {
        write_rows(&out.join("fig7b_controlled_pitch.csv"), &f.pitch_rows())?;
        let rpm = f.rpm();
        let reference = deg(f.beta_ref);
        let tend = last(&f.time);
        line_plot(
            &LinePlot {
                title: format!(
                    "(b) pitch with beta_ref = {reference:.0} deg (open-loop inverse: {rpm:.0} rpm)"
                ),
                x_label: "time t (s)".into(),
                y_label: "pitch beta (deg)".into(),
                series: vec![
                    Series::new(
                        format!("omega = ±{:.1} rad/s ({rpm:.0} rpm, ours)", f.omega_ref.abs()),
                        f.time.iter().zip(&f.pitch).map(|(t, b)| (*t, deg(*b))).collect(),
                        Style::Line,
                    ),
                    Series::new(
                        "paper's 201.6 rpm in our model",
                        f.time
                            .iter()
                            .zip(&f.pitch_paper_rpm)
                            .map(|(t, b)| (*t, deg(*b)))
                            .collect(),
                        Style::Line,
                    ),
                    Series::new(
                        "beta_ref",
                        vec![(0.0, reference), (tend, reference)],
                        Style::Dashed,
                    ),
                ],
                ..LinePlot::default()
            },
            &out.join("fig7b_controlled_pitch"),
        )?;
    }
    Ok(())
}
