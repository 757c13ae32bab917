//! Fig. 4 files: `fig4_modes.csv`, `fig4_modes_field.csv` and the four quiver panels (the
//! head's outline, both flagella, the force density on them and each flagellum's resultant
//! at its tip, in the `x_B z_B` plane, lengths in mm).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::Fig4Modes;
use flagella_plot::{quiver_panels, Arrow, QuiverPanel};
use std::path::Path;

/// Writes the CSVs and the panels.
pub fn write(f: &Fig4Modes, out: &Path) -> Result<()> {
    write_rows(&out.join("fig4_modes.csv"), &f.mode_rows())?;
    write_rows(&out.join("fig4_modes_field.csv"), &f.field_rows())?;
    let max_density = f
        .node_density
        .iter()
        .map(|d| (d[0] * d[0] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    let max_resultant = f
        .resultant
        .iter()
        .flat_map(|r| r.iter().map(|v| (v[0] * v[0] + v[2] * v[2]).sqrt()))
        .fold(0.0, f64::max);
    let head = &f.robot.head;
    let (rh, hh) = (head.shape.lateral_radius() * 1e3, head.shape.half_length() * 1e3);
    let names = ["left turn", "right turn", "up", "down"];
    let mut panels = Vec::new();
    for (mi, m) in f.modes.iter().enumerate() {
        let mut polylines = vec![vec![(-rh, -hh), (rh, -hh), (rh, hh), (-rh, hh), (-rh, -hh)]];
        let mut arrows = Vec::new();
        for fl in 1..=2 {
            let pts: Vec<(f64, f64)> = (0..f.node_mode.len())
                .filter(|&k| f.node_mode[k] == m.mode && f.node_flagellum[k] == fl)
                .map(|k| (f.node_position[k][0] * 1e3, f.node_position[k][2] * 1e3))
                .collect();
            polylines.push(pts);
        }
        for k in (0..f.node_mode.len()).filter(|&k| f.node_mode[k] == m.mode) {
            let p = f.node_position[k];
            let d = f.node_density[k];
            arrows.push(xz_arrow(p, d, 10.0 / max_density, false));
        }
        for (fl, tip) in f.tip.iter().enumerate().take(2) {
            let Some(r) = f.resultant.get(mi).and_then(|r| r.get(fl)) else {
                continue;
            };
            arrows.push(xz_arrow(*tip, *r, 35.0 / max_resultant, true));
        }
        let w = |j: usize| m.omega.get(j).copied().unwrap_or(f64::NAN);
        panels.push(QuiverPanel {
            title: format!(
                "({}) w1 = {:+.2}, w2 = {:+.2} rad/s: {}",
                mi + 1,
                w(0),
                w(1),
                names.get(mi).copied().unwrap_or("")
            ),
            polylines,
            arrows,
            x_label: "x_B (mm)".into(),
            y_label: "z_B (mm)".into(),
        });
    }
    quiver_panels(&panels, 4, &out.join("fig4_modes"), (2400, 1100))?;
    Ok(())
}

/// The arrow of vector `v` (scaled by `scale`, mm per unit) at `at` (m) in the `x`-`z` plane
/// of the panel (mm).
fn xz_arrow(at: [f64; 3], v: [f64; 3], scale: f64, emphasis: bool) -> Arrow {
    Arrow {
        x: at[0] * 1e3,
        y: at[2] * 1e3,
        dx: scale * v[0],
        dy: scale * v[2],
        emphasis,
    }
}
