//! `head_wall_drag` files: the factor table (`head_wall_drag.csv`: the head's predicted drag
//! factors and the flagella's loads, free and near a tank wall), the dynamics table
//! (`head_wall_drag_dynamics.csv`), and the head's `C_t` (axial) and `C_r` (tumbling) against
//! the wall's gap, beside their free values and the paper's fitted ones.

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::head_wall::{FactorRow, Surroundings, NAME};
use flagella::studies::figures::HeadWallDrag;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// A factor of a row.
type Factor = fn(&FactorRow) -> f64;

/// Writes the CSVs and the plot.
pub fn write(f: &HeadWallDrag, out: &Path) -> Result<()> {
    write_rows(&out.join(format!("{NAME}.csv")), &f.factors)?;
    write_rows(&out.join(format!("{NAME}_dynamics.csv")), &f.dynamics)?;
    let gaps: Vec<f64> = f.request.gaps.iter().map(|g| g * 1e3).collect();
    let (lo, hi) = (
        gaps.iter().copied().fold(f64::INFINITY, f64::min),
        gaps.iter().copied().fold(0.0, f64::max),
    );
    let level = |v: f64| vec![(lo, v), (hi, v)];
    let mut series = Vec::new();
    let factors: [(&str, Factor, f64); 2] = [
        ("C_t axial", |r| r.head_c_t_axial, f.fitted.0),
        ("C_r tumble", |r| r.head_c_r_tumble, f.fitted.1),
    ];
    for (k, (what, value, fitted)) in factors.into_iter().enumerate() {
        for (place, style) in [
            (Surroundings::Floor, Style::LinePoints),
            (Surroundings::Side, Style::Points),
        ] {
            let points = f
                .factors
                .iter()
                .filter(|r| r.surroundings == place.name())
                .map(|r| (r.gap_m * 1e3, value(r)))
                .collect();
            series.push(Series::new(format!("head {what}, {}", place.name()), points, style).with_color(k));
        }
        if let Some(free) = f.free() {
            series.push(
                Series::new(
                    format!("head {what}, free fluid"),
                    level(value(free)),
                    Style::Dashed,
                )
                .with_color(k),
            );
        }
        series.push(
            Series::new(
                format!("paper's fitted {what} = {fitted}"),
                level(fitted),
                Style::Faint,
            )
            .with_color(k),
        );
    }
    line_plot(
        &LinePlot {
            title: format!(
                "Head drag factors predicted by the full model (surface resolution {}) against the wall's gap",
                f.request.resolution
            ),
            x_label: "gap between the wall and the robot (mm)".into(),
            y_label: "C_t = K / (6 pi mu r_h), C_r = K / (8 pi mu h^3)".into(),
            series,
            log_x: true,
            log_y: true,
            ..LinePlot::default()
        },
        &out.join(NAME),
    )?;
    Ok(())
}
