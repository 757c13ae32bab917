//! `reachable_directions` files: the CSV (polar angle, azimuth, reachable, time to reach)
//! and the map of the time to reach over polar angle and azimuth (grey: beyond the largest
//! held tilt).

use super::write_rows;
use anyhow::Result;
use flagella::studies::figures::reachable::NAME;
use flagella::studies::figures::ReachableDirections;
use flagella_plot::{heat_map, HeatMap};
use std::path::Path;

/// Writes the CSV and the map.
pub fn write(f: &ReachableDirections, out: &Path) -> Result<()> {
    write_rows(&out.join(format!("{NAME}.csv")), &f.rows())?;
    heat_map(
        &HeatMap {
            title: format!(
                "Time to turn to and hold a direction ({} mm COM offset, {} rad/s; largest tilt {:.2} deg)",
                f.com_offset * 1e3,
                f.limits.max_spin_rate,
                f.balance.largest_tilt.to_degrees()
            ),
            x_label: "azimuth of the target phi (deg)".into(),
            y_label: "polar angle of the target theta (deg)".into(),
            colorbar_label: "time-optimal time from upright (s)".into(),
            x: f.azimuth_deg.clone(),
            y: f.polar_deg.clone(),
            values: f.values(),
            ..HeatMap::default()
        },
        &out.join(NAME),
    )?;
    Ok(())
}
