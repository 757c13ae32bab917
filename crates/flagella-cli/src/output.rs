//! Result files through the library's atomic writers ([`flagella::io::atomic`]): pretty JSON.
//! (CSV tables are written by the library's `Table::write_csv` or, for the figures, from
//! their serialised row structs.)

use anyhow::Result;
use flagella::io::atomic;
use std::path::Path;

/// Writes pretty JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    atomic::write_json(path, value)?;
    Ok(())
}
