//! The on-disk layout of a sweep directory: `DIR/manifest.json` ([`Manifest`]: the sweep, its
//! hash and axes) and one `DIR/points/point_NNNNNN.json` per finished point, each written
//! atomically ([`crate::io::atomic::write`]) and read back exactly: numbers are decimal
//! strings in Rust's shortest round-trip exponent format (`{:e}`).

use super::config::Quantity;
use super::evaluate::PointResult;
use super::plan::SweepPlan;
use crate::io::atomic::{self, io_error};
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version of the on-disk layout (manifest and point files).
pub const FORMAT_VERSION: u32 = 1;

/// Formats a number exactly (shortest round trip, exponent form; `NaN`, `inf`, `-inf`).
pub fn format_number(v: f64) -> String {
    format!("{v:e}")
}

/// Parses a number written by [`format_number`].
pub fn parse_number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok()
}

/// The manifest of an output directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Version of the on-disk layout (1).
    pub format: u32,
    /// Sweep name.
    pub name: String,
    /// Quantity.
    pub quantity: Quantity,
    /// Hash of `canonical`.
    pub hash: String,
    /// Number of points.
    pub points: usize,
    /// Axis keys with their values (exact decimal strings).
    pub axes: Vec<ManifestAxis>,
    /// The canonical description.
    pub canonical: String,
}

/// An axis in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestAxis {
    /// Key.
    pub key: String,
    /// Values, exact decimal strings (shortest round trip, `{:e}`).
    pub values: Vec<String>,
}

impl Manifest {
    /// The manifest of a plan.
    pub fn of(plan: &SweepPlan) -> Self {
        Manifest {
            format: FORMAT_VERSION,
            name: plan.config.name.clone(),
            quantity: plan.config.quantity,
            hash: plan.hash().to_string(),
            points: plan.len(),
            axes: plan
                .axes
                .iter()
                .map(|a| ManifestAxis {
                    key: a.key.clone(),
                    values: a.values.iter().map(|v| format_number(*v)).collect(),
                })
                .collect(),
            canonical: plan.canonical().to_string(),
        }
    }

    /// Reads `DIR/manifest.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| io_error(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| FlagellaError::io_message(&path, format!("not a sweep manifest: {e}")))
    }

    /// The axis values of point `index` (row-major over the axes, the last fastest).
    pub fn point(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut coordinates = vec![0.0; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            coordinates[a] = parse_number(&axis.values[rest % n]).unwrap_or(f64::NAN);
            rest /= n;
        }
        coordinates
    }
}

/// On-disk form of a point result.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    format: u32,
    hash: String,
    index: usize,
    coordinates: Vec<(String, String)>,
    outputs: Vec<(String, String)>,
    error: Option<String>,
    /// SHA-256 of the file's text without this field: a changed digit is detected.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    checksum: Option<String>,
}

impl PointFile {
    /// The pretty JSON without the checksum, and its SHA-256.
    fn body_and_checksum(&self) -> Option<(String, String)> {
        let body = PointFile {
            checksum: None,
            coordinates: self.coordinates.clone(),
            outputs: self.outputs.clone(),
            error: self.error.clone(),
            hash: self.hash.clone(),
            ..*self
        };
        let text = serde_json::to_string_pretty(&body).ok()? + "\n";
        let sum = crate::io::output::sha256_hex(text.as_bytes());
        Some((text, sum))
    }
}

/// The file of point `index`: `DIR/points/point_NNNNNN.json`.
pub fn point_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("points").join(format!("point_{index:06}.json"))
}

/// Reads the result of point `index` if its file exists, parses and belongs to the sweep
/// with `hash`.
pub fn read_point(dir: &Path, hash: &str, index: usize) -> Option<PointResult> {
    let text = std::fs::read_to_string(point_path(dir, index)).ok()?;
    let file: PointFile = serde_json::from_str(&text).ok()?;
    if file.format != FORMAT_VERSION || file.hash != hash || file.index != index {
        return None;
    }
    // A file without its checksum, or whose contents changed, is not a finished point.
    let (_, sum) = file.body_and_checksum()?;
    if file.checksum.as_deref() != Some(sum.as_str()) {
        return None;
    }
    let mut outputs = Vec::with_capacity(file.outputs.len());
    for (name, v) in file.outputs {
        outputs.push((name, parse_number(&v)?));
    }
    let mut coordinates = Vec::with_capacity(file.coordinates.len());
    for (_, v) in file.coordinates {
        coordinates.push(parse_number(&v)?);
    }
    Some(PointResult {
        index,
        coordinates,
        outputs,
        error: file.error,
    })
}

/// Writes the result of a point atomically.
pub fn write_point(dir: &Path, plan: &SweepPlan, result: &PointResult) -> Result<()> {
    let file = PointFile {
        format: FORMAT_VERSION,
        hash: plan.hash().to_string(),
        index: result.index,
        coordinates: plan
            .axes
            .iter()
            .zip(&result.coordinates)
            .map(|(a, v)| (a.key.clone(), format_number(*v)))
            .collect(),
        outputs: result
            .outputs
            .iter()
            .map(|(n, v)| (n.clone(), format_number(*v)))
            .collect(),
        error: result.error.clone(),
        checksum: None,
    };
    let (_, sum) = file
        .body_and_checksum()
        .ok_or_else(|| FlagellaError::parse("cannot serialise a point result"))?;
    let file = PointFile {
        checksum: Some(sum),
        ..file
    };
    let text = serde_json::to_string_pretty(&file).map_err(|e| FlagellaError::parse(e.to_string()))? + "\n";
    atomic::write(&point_path(dir, result.index), text.as_bytes())
}

/// Creates `DIR`, `DIR/points` and `DIR/manifest.json`, or checks that an existing manifest
/// describes the same sweep (same hash).
pub fn prepare_directory(dir: &Path, plan: &SweepPlan) -> Result<()> {
    let points = dir.join("points");
    std::fs::create_dir_all(&points).map_err(|e| io_error(&points, e))?;
    let path = dir.join("manifest.json");
    if path.exists() {
        let existing = Manifest::read(dir)?;
        if existing.hash != plan.hash() {
            return Err(FlagellaError::io_message(
                dir,
                format!(
                    "holds a different sweep (`{}`, hash {}) than this sweep file (`{}`, hash {}): \
                     refusing to resume; use another output directory or delete this one",
                    existing.name,
                    existing.hash,
                    plan.config.name,
                    plan.hash()
                ),
            ));
        }
        return Ok(());
    }
    let text = serde_json::to_string_pretty(&Manifest::of(plan))
        .map_err(|e| FlagellaError::parse(e.to_string()))?
        + "\n";
    atomic::write(&path, text.as_bytes())
}
