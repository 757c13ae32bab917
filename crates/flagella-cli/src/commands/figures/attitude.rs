//! `attitude_map` files: the CSV (one row per cell of the two motor speeds), the flexible
//! robot's steady pitch as a heat map over `(omega1, omega2)` (`attitude_map.png/svg`) with the
//! rigid robot's four modes named at the corners and the cells where the rods touched or the
//! pitch did not settle marked, and the rigid robot's map beside it
//! (`attitude_map_rigid.png/svg`).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::attitude_map::{AttitudeMapRow, NAME};
use flagella::studies::figures::AttitudeMap;
use flagella_plot::{heat_map, HeatMap, Marker, MarkerShape};
use std::path::Path;

/// The rigid robot's four modes (paper Fig. 4) at the map's corners.
fn mode_markers(f: &AttitudeMap) -> Vec<Marker> {
    let w = f.request.omega_max;
    [
        ("1 left turn", w, -w),
        ("2 right turn", -w, w),
        ("3 up", -w, -w),
        ("4 down", w, w),
    ]
    .into_iter()
    .map(|(label, x, y)| Marker {
        label: format!("mode {label}"),
        x,
        y,
        shape: MarkerShape::Circle,
    })
    .collect()
}

fn map(f: &AttitudeMap, title: String, value: fn(&AttitudeMapRow) -> f64, markers: Vec<Marker>) -> HeatMap {
    HeatMap {
        title,
        x_label: "motor 1 speed omega1 (rad/s)".into(),
        y_label: "motor 2 speed omega2 (rad/s)".into(),
        colorbar_label: "pitch (deg)".into(),
        x: f.request.omegas(),
        y: f.request.omegas(),
        values: f.matrix(value),
        markers,
        ..HeatMap::default()
    }
}

/// Writes the CSV and the two maps.
pub fn write(f: &AttitudeMap, out: &Path) -> Result<()> {
    write_rows(&out.join(format!("{NAME}.csv")), &f.rows)?;
    let mut markers = mode_markers(f);
    for r in &f.rows {
        let mut mark = |shape: MarkerShape| {
            markers.push(Marker {
                label: String::new(),
                x: r.omega1_rad_s,
                y: r.omega2_rad_s,
                shape,
            })
        };
        if f.touched(r) {
            mark(MarkerShape::Star);
        }
        if r.settled == 0 {
            mark(MarkerShape::Triangle);
        }
    }
    let mut flexible = map(
        f,
        format!(
            "Flexible robot on the pivot (E = {:.1e} Pa, RFT): pitch after {} s (mean of the last window)",
            f.request.youngs_modulus, f.request.duration
        ),
        |r| r.pitch_flexible_deg,
        markers,
    );
    flexible.key = vec![
        (
            MarkerShape::Circle,
            "the rigid robot's modes (paper Fig. 4)".into(),
        ),
        (
            MarkerShape::Star,
            "the rods touched (gap below 0.1 filament radius)".into(),
        ),
        (MarkerShape::Triangle, "the pitch had not settled".into()),
    ];
    heat_map(&flexible, &out.join(NAME))?;
    let mut rigid = map(
        f,
        "Rigid robot on the pivot: analytic steady pitch over the motor speeds".into(),
        |r| r.pitch_rigid_deg,
        mode_markers(f),
    );
    rigid.key = vec![(
        MarkerShape::Circle,
        "the rigid robot's modes (paper Fig. 4)".into(),
    )];
    heat_map(&rigid, &out.join(format!("{NAME}_rigid")))?;
    Ok(())
}
