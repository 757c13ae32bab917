//! The data files of a finished run (`flagella run`, `flagella control`, Python's
//! `flagella.run(out=...)` and `flagella.control(out=...)`) in its output directory:
//! `timeseries.csv`, `summary.json`, `config_used.toml` and, when the run recorded
//! snapshots, the ParaView series `paraview/robot.pvd`. The CLI draws its plots beside them.

use super::atomic;
use super::Table;
use crate::body::Robot;
use crate::dynamics::frame::Frame;
use crate::{FlagellaError, Result};
use std::path::Path;

/// Writes `timeseries.csv` (from `table`), `summary.json` and, when `frames` is not empty, the
/// ParaView series of `robot` under `paraview/` into `dir`.
pub fn write_run_data(
    dir: &Path,
    table: &Table,
    summary: &serde_json::Value,
    robot: &Robot,
    frames: &[Frame],
) -> Result<()> {
    table.write_csv(&dir.join("timeseries.csv"))?;
    atomic::write_json(&dir.join("summary.json"), summary)?;
    if !frames.is_empty() {
        let paraview = dir.join("paraview");
        super::frames::write_frames(&paraview, "robot", robot, frames)
            .map_err(|e| FlagellaError::io(&paraview, e))?;
    }
    Ok(())
}

/// Writes the configuration as used (`config_used.toml`, TOML `text`) into `dir`.
pub fn write_config_used(dir: &Path, text: &str) -> Result<()> {
    atomic::write(&dir.join("config_used.toml"), text.as_bytes())
}
