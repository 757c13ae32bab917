//! Fig. 5 files: the maps (`fig5a_thrust_map`, `fig5b_torque_map`: CSV and log-scale heat
//! maps with the Table II bacteria, the robot and the grid's extreme corners marked) and the
//! spacing curves (`fig5c_torque_vs_spacing`, `fig5d_thrust_vs_spacing` and the insets
//! `fig5cd_inset_force_ratio`, a plot of the 5c CSV's ratio columns and 5d's).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::fig5_maps::{table2_markers, MapKind};
use flagella::studies::figures::{Fig5Maps, Fig5Spacing};
use flagella_plot::{heat_map, line_plot, HeatMap, LinePlot, Marker, MarkerShape, Series, Style};
use std::path::Path;

/// Writes the selected maps.
pub fn write_maps(m: &Fig5Maps, figures: &[&str], out: &Path) -> Result<()> {
    for kind in [MapKind::Thrust, MapKind::Torque] {
        if !figures.contains(&kind.name()) {
            continue;
        }
        match kind {
            MapKind::Thrust => write_rows(&out.join("fig5a_thrust_map.csv"), &m.thrust_rows())?,
            MapKind::Torque => write_rows(&out.join("fig5b_torque_map.csv"), &m.torque_rows())?,
        }
        plot_map(m, kind, out)?;
    }
    Ok(())
}

fn plot_map(m: &Fig5Maps, kind: MapKind, out: &Path) -> Result<()> {
    let grid = m.grid;
    let symbol = kind.symbol();
    let torque = kind == MapKind::Torque;
    let mut markers: Vec<Marker> = table2_markers()
        .into_iter()
        .map(|(label, x, y)| Marker {
            label: label.split(' ').next().unwrap_or(label).to_string(),
            x,
            y,
            shape: if label == "robot" {
                MarkerShape::Circle
            } else {
                MarkerShape::Triangle
            },
        })
        .collect();
    for (x, y) in [
        (grid.lambda_over_l.0, grid.r_over_lambda.0),
        (grid.lambda_over_l.1, grid.r_over_lambda.1),
    ] {
        markers.push(Marker {
            // l/R to two decimals: 1600, 6.25 for the paper's grid.
            label: format!("l = {}R", (100.0 / (x * y)).round() / 100.0),
            x,
            y,
            shape: MarkerShape::Star,
        });
    }
    heat_map(
        &HeatMap {
            title: format!(
                "({}) |{symbol}| (R = {} mm{})",
                kind.panel(),
                grid.helix_radius * 1e3,
                if torque {
                    format!(", d = {}R", grid.spacing_over_radius)
                } else {
                    String::new()
                }
            ),
            x_label: "normalised pitch lambda/l (1)".into(),
            y_label: "normalised radius R/lambda (1)".into(),
            colorbar_label: format!("|{symbol}| (1, log scale)"),
            x: m.lambda_over_l.clone(),
            y: m.r_over_lambda.clone(),
            values: m.magnitudes(kind),
            log_x: true,
            log_y: true,
            log_color: true,
            markers,
            key: map_key(),
            ..HeatMap::default()
        },
        &out.join(kind.name()),
    )?;
    Ok(())
}

/// The maps' marker key: the numbered bacteria of Table II, the robot, the grid's corners.
fn map_key() -> Vec<(MarkerShape, String)> {
    let mut key: Vec<(MarkerShape, String)> = table2_markers()
        .into_iter()
        .filter(|(label, _, _)| *label != "robot")
        .map(|(label, _, _)| (MarkerShape::Triangle, label.to_string()))
        .collect();
    key.push((MarkerShape::Circle, "the robot (Table I)".into()));
    key.push((MarkerShape::Star, "extreme grid corners".into()));
    key
}

/// Writes the selected spacing figures.
pub fn write_spacing(f: &Fig5Spacing, figures: &[&str], out: &Path) -> Result<()> {
    let n = f.d_over_r.len();
    let pts = |y: &[f64]| {
        f.d_over_r
            .iter()
            .zip(y)
            .map(|(x, y)| (*x, *y))
            .collect::<Vec<_>>()
    };
    let abs = |y: &[f64]| y.iter().map(|v| v.abs()).collect::<Vec<_>>();
    if figures.contains(&"fig5c_torque_vs_spacing") {
        write_rows(&out.join("fig5c_torque_vs_spacing.csv"), &f.torque_rows())?;
        line_plot(
            &LinePlot {
                title: "(c) turnover torque of the counter-rotating pair".into(),
                x_label: "normalised spacing d/R (1)".into(),
                y_label: "|T_bar| (1)".into(),
                series: vec![
                    Series::new(
                        "exact (distributed forces)",
                        pts(&abs(&f.torque_bar)),
                        Style::LinePoints,
                    ),
                    Series::new(
                        "paper: (f1 - f2) x d/2",
                        pts(&abs(&f.torque_approx_bar)),
                        Style::Dashed,
                    ),
                ],
                ..LinePlot::default()
            },
            &out.join("fig5c_torque_vs_spacing"),
        )?;
    }
    if figures.contains(&"fig5d_thrust_vs_spacing") {
        write_rows(&out.join("fig5d_thrust_vs_spacing.csv"), &f.thrust_rows())?;
        line_plot(
            &LinePlot {
                title: "(d) thrust of one flagellum of the pair".into(),
                x_label: "normalised spacing d/R (1)".into(),
                y_label: "|F_bar| (1)".into(),
                series: vec![
                    Series::new(
                        "counter-rotating pair",
                        pts(&abs(&f.counter_thrust_bar)),
                        Style::LinePoints,
                    ),
                    Series::new("co-rotating pair", pts(&abs(&f.co_thrust_bar)), Style::LinePoints),
                    Series::new(
                        "isolated (non-interacting)",
                        pts(&vec![f.isolated_thrust_bar.abs(); n]),
                        Style::Dashed,
                    ),
                ],
                ..LinePlot::default()
            },
            &out.join("fig5d_thrust_vs_spacing"),
        )?;
    }
    if figures.contains(&"fig5cd_inset_force_ratio") {
        line_plot(
            &LinePlot {
                title: "Insets: interacting / non-interacting resultant force".into(),
                x_label: "normalised spacing d/R (1)".into(),
                y_label: "ratio to the isolated flagellum (1)".into(),
                series: vec![
                    Series::new(
                        "|F| counter / isolated",
                        pts(&f.force_ratio_counter()),
                        Style::LinePoints,
                    ),
                    Series::new("|F| co / isolated", pts(&f.force_ratio_co()), Style::LinePoints),
                    Series::new(
                        "F_z counter / isolated",
                        pts(&f.thrust_ratio_counter()),
                        Style::Dashed,
                    ),
                    Series::new("F_z co / isolated", pts(&f.thrust_ratio_co()), Style::Dashed),
                    Series::new("1: no interaction", pts(&vec![1.0; n]), Style::Dashed).with_color(7),
                ],
                ..LinePlot::default()
            },
            &out.join("fig5cd_inset_force_ratio"),
        )?;
    }
    Ok(())
}
