//! Result files through the library's atomic writers ([`flagella::io::atomic`]): CSV with a
//! header row carrying units, pretty JSON.

use anyhow::Result;
use flagella::io::{atomic, Table};
use std::path::Path;

/// Writes a CSV file with `header` and one row per entry of `rows`.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<()> {
    Table {
        header: header.to_vec(),
        rows: rows.to_vec(),
    }
    .write_csv(path)?;
    Ok(())
}

/// Writes pretty JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    atomic::write_json(path, value)?;
    Ok(())
}
