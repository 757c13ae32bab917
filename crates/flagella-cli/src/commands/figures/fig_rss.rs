//! Fig. RSS a.2 files: `fig_rss_a2_forces.csv` and the six normalised force components
//! against time (flagellum 1 solid, flagellum 2 dashed).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::FigRssForces;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Writes the CSV and the plot.
pub fn write(f: &FigRssForces, out: &Path) -> Result<()> {
    write_rows(&out.join("fig_rss_a2_forces.csv"), &f.rows())?;
    let comp = ["x", "y", "z"];
    let mut series = Vec::new();
    for i in 0..2 {
        for c in 0..3 {
            series.push(Series::new(
                format!("F_bar {} flagellum {}", comp[c], i + 1),
                f.time
                    .iter()
                    .zip(&f.force_bar[i][c])
                    .map(|(t, v)| (*t, *v))
                    .collect(),
                if i == 0 { Style::Line } else { Style::Dashed },
            ));
        }
    }
    line_plot(
        &LinePlot {
            title: format!(
                "(a.2) normalised forces, d = 0.022 m, omega = ({}, {}) rad/s",
                f.omega[0], f.omega[1]
            ),
            x_label: "time t (s)".into(),
            y_label: "normalised force F_bar (1)".into(),
            series,
            ..LinePlot::default()
        },
        &out.join("fig_rss_a2_forces"),
    )?;
    Ok(())
}
