//! `elastic_modulus` files: the CSV (one row per drag model, motor speed and Young's
//! modulus), the thrust, the steady pitch (torque balance) and the pitch on the pivot relative to the rigid robot against the modulus
//! (`elastic_modulus`), and the tip displacement from the rigid helix against the modulus
//! (`elastic_modulus_deformation`).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::elastic_modulus::{DEFORMATION, NAME};
use flagella::studies::figures::ElasticModulus;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Writes the CSV and the selected plots.
pub fn write(f: &ElasticModulus, figures: &[&str], out: &Path) -> Result<()> {
    write_rows(&out.join(format!("{NAME}.csv")), &f.rows)?;
    let series = |value: &dyn Fn(&flagella::studies::figures::elastic_modulus::ElasticModulusRow) -> f64,
                  what: &str,
                  style: Style| {
        f.keys()
            .into_iter()
            .enumerate()
            .map(|(k, (m, w))| {
                let points = f
                    .series(m, w)
                    .iter()
                    .map(|r| (r.youngs_modulus_pa, value(r)))
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                Series::new(format!("{what}, {m}, omega = {w} rad/s"), points, style).with_color(k)
            })
            .collect::<Vec<_>>()
    };
    if figures.contains(&NAME) {
        let mut all = series(&|r| r.thrust_ratio_1, "thrust", Style::LinePoints);
        all.extend(series(
            &|r| r.steady_pitch_deg / r.rigid_steady_pitch_deg,
            "steady pitch",
            Style::Dashed,
        ));
        all.extend(series(
            &|r| r.pivot_pitch_deg / r.rigid_steady_pitch_deg,
            "pitch on the pivot",
            Style::Points,
        ));
        line_plot(
            &LinePlot {
                title: "Elastic flagella: thrust 1, balance pitch and pivot pitch over rigid".into(),
                x_label: "Young's modulus E (Pa)".into(),
                y_label: "elastic / rigid".into(),
                series: all,
                log_x: true,
                ..LinePlot::default()
            },
            &out.join(NAME),
        )?;
    }
    if figures.contains(&DEFORMATION) {
        line_plot(
            &LinePlot {
                title: "Elastic flagella: tip 1 displacement from the rigid helix's tip".into(),
                x_label: "Young's modulus E (Pa)".into(),
                y_label: "mean tip displacement (m)".into(),
                series: series(&|r| r.tip_displacement_1_m, "tip 1", Style::LinePoints),
                log_x: true,
                log_y: true,
                ..LinePlot::default()
            },
            &out.join(DEFORMATION),
        )?;
    }
    Ok(())
}
