//! Result files: CSV with a header row carrying units, pretty JSON; each written atomically
//! (to `<name>.tmp`, then renamed) so an interrupted run never leaves a half-written file.

use anyhow::{Context, Result};
use std::path::Path;

/// Writes a CSV file with `header` and one row per entry of `rows`.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<()> {
    let tmp = path.with_extension("csv.tmp");
    {
        let mut writer =
            csv::Writer::from_path(&tmp).with_context(|| format!("cannot write {}", tmp.display()))?;
        writer.write_record(header)?;
        for row in rows {
            writer.write_record(row.iter().map(|v| format_number(*v)))?;
        }
        writer.flush()?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("cannot move {} into place", path.display()))?;
    Ok(())
}

/// Round-trip formatting; non-finite values (never expected) become empty cells.
fn format_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        String::new()
    }
}

/// Writes pretty JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(value)? + "\n")
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot move {} into place", path.display()))?;
    Ok(())
}

/// Column names for a 3-vector: `<prefix>x_<unit>`, `<prefix>y_<unit>`, `<prefix>z_<unit>`.
pub fn vector_columns(prefix: &str, unit: &str) -> Vec<String> {
    ["x", "y", "z"]
        .iter()
        .map(|c| format!("{prefix}{c}_{unit}"))
        .collect()
}
