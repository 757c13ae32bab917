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
pub(crate) const FORMAT_VERSION: u32 = 1;

/// Formats a number exactly (shortest round trip, exponent form; `NaN`, `inf`, `-inf`).
pub(crate) fn format_number(v: f64) -> String {
    format!("{v:e}")
}

/// Parses a number written by [`format_number`].
pub(crate) fn parse_number(s: &str) -> Option<f64> {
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
    pub(crate) fn of(plan: &SweepPlan) -> Self {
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
    pub(crate) fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| io_error(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| FlagellaError::io_message(&path, format!("not a sweep manifest: {e}")))
    }

    pub(crate) fn point(&self, index: usize) -> Vec<f64> {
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
pub(crate) fn write_point(dir: &Path, plan: &SweepPlan, result: &PointResult) -> Result<()> {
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
pub(crate) fn prepare_directory(dir: &Path, plan: &SweepPlan) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn fresh(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("flagella-sweep-store-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn plan(values: &str) -> SweepPlan {
        SweepPlan::from_toml(&format!(
            "name = \"golden\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [{values}]\n"
        ))
        .unwrap()
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn numbers_are_written_in_shortest_exponent_form_and_read_back_exactly() {
        let cases = [
            (0.0, "0e0"),
            (-0.0, "-0e0"),
            (1.0, "1e0"),
            (0.25, "2.5e-1"),
            (1234.5, "1.2345e3"),
            (-1.5e-300, "-1.5e-300"),
            (0.1, "1e-1"),
            (1.0 / 3.0, "3.333333333333333e-1"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ];
        for (v, text) in cases {
            assert_eq!(format_number(v), text);
            let back = parse_number(text).unwrap();
            assert!(
                back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()),
                "{text}"
            );
        }
        assert_eq!(parse_number("1e"), None);
        assert_eq!(parse_number(""), None);
    }

    #[test]
    fn point_files_have_a_fixed_layout_and_round_trip() {
        let dir = fresh("point");
        let plan = plan("0.25, 1.0");
        prepare_directory(&dir, &plan).unwrap();
        let result = PointResult {
            index: 1,
            coordinates: vec![1.0],
            outputs: vec![("thrust_1_N".into(), 1.5e-3), ("condition".into(), f64::INFINITY)],
            error: Some("partial".into()),
        };
        write_point(&dir, &plan, &result).unwrap();
        assert_eq!(point_path(&dir, 1), dir.join("points").join("point_000001.json"));
        let text = std::fs::read_to_string(point_path(&dir, 1)).unwrap();
        let expected = r#"{
  "format": 1,
  "hash": "HASH",
  "index": 1,
  "coordinates": [
    [
      "head.mass",
      "1e0"
    ]
  ],
  "outputs": [
    [
      "thrust_1_N",
      "1.5e-3"
    ],
    [
      "condition",
      "inf"
    ]
  ],
  "error": "partial",
  "checksum": "CHECKSUM"
}
"#
        .replace("HASH", plan.hash());
        // The checksum is the SHA-256 of the same text without its line (computed
        // independently: Python's hashlib gives 92d31e7d... for the plan hash 462d914234486d50).
        let body = expected.replace(",\n  \"checksum\": \"CHECKSUM\"", "");
        let expected = expected.replace("CHECKSUM", &crate::io::output::sha256_hex(body.as_bytes()));
        assert_eq!(plan.hash(), "462d914234486d50");
        assert!(expected.contains("92d31e7da450a250845404e82b5e7bc1bc82748ccd594496da3612ae48201482"));
        assert_eq!(text, expected);
        assert_eq!(names(&dir.join("points")), ["point_000001.json"]);
        assert_eq!(read_point(&dir, plan.hash(), 1), Some(result));

        // Missing, another sweep's, misplaced, truncated or unparseable files are not results.
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        assert_eq!(read_point(&dir, "0123456789abcdef", 1), None);
        std::fs::copy(point_path(&dir, 1), point_path(&dir, 0)).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        std::fs::write(point_path(&dir, 0), &text[..text.len() / 2]).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        // The checksum covers every field: a moved file, a changed digit or a file without
        // its checksum is not a finished point (resume recomputes it, merge refuses).
        let moved = text.replace("\"index\": 1", "\"index\": 0");
        assert!(read_point_text(&dir, plan.hash(), &moved).is_none());
        let digit = text.replace("\"1.5e-3\"", "\"1.6e-3\"");
        std::fs::write(point_path(&dir, 1), &digit).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 1), None);
        std::fs::write(point_path(&dir, 1), &body).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 1), None);
        std::fs::write(point_path(&dir, 1), &text).unwrap();
        assert!(read_point(&dir, plan.hash(), 1).is_some());
        let version = text
            .replace("\"index\": 1", "\"index\": 0")
            .replace("\"format\": 1", "\"format\": 2");
        assert!(read_point_text(&dir, plan.hash(), &version).is_none());
        let extra = text
            .replace("\"index\": 1", "\"index\": 0")
            .replace("\"error\"", "\"extra\": 1,\n  \"error\"");
        assert!(read_point_text(&dir, plan.hash(), &extra).is_none());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// `text` as the file of point 0, read back.
    fn read_point_text(dir: &Path, hash: &str, text: &str) -> Option<PointResult> {
        std::fs::write(point_path(dir, 0), text).unwrap();
        read_point(dir, hash, 0)
    }

    #[test]
    fn the_manifest_has_a_fixed_layout_and_guards_the_directory() {
        let dir = fresh("manifest");
        let plan = plan("0.25, 1.0");
        prepare_directory(&dir, &plan).unwrap();
        assert_eq!(names(&dir), ["manifest.json", "points"]);
        let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
        let expected = r#"{
  "format": 1,
  "name": "golden",
  "quantity": "loads",
  "hash": "HASH",
  "points": 2,
  "axes": [
    {
      "key": "head.mass",
      "values": [
        "2.5e-1",
        "1e0"
      ]
    }
  ],
  "canonical": CANONICAL
}
"#
        .replace("HASH", plan.hash())
        .replace("CANONICAL", &serde_json::to_string(plan.canonical()).unwrap());
        assert_eq!(text, expected);
        let manifest = Manifest::read(&dir).unwrap();
        assert_eq!(manifest, Manifest::of(&plan));
        assert_eq!(manifest.point(0), [0.25]);
        assert_eq!(manifest.point(1), [1.0]);

        // The same sweep again: accepted, the manifest untouched.
        prepare_directory(&dir, &plan).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("manifest.json")).unwrap(), text);
        // Another sweep: refused, naming both hashes.
        let other =
            SweepPlan::from_toml("name = \"other\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 1.0]\n")
                .unwrap();
        assert_eq!(
            prepare_directory(&dir, &other).unwrap_err(),
            FlagellaError::io_message(
                &dir,
                format!(
                    "holds a different sweep (`golden`, hash {}) than this sweep file (`other`, hash {}): \
                     refusing to resume; use another output directory or delete this one",
                    plan.hash(),
                    other.hash()
                )
            )
        );
        std::fs::write(dir.join("manifest.json"), "{}").unwrap();
        let e = prepare_directory(&dir, &plan).unwrap_err().to_string();
        assert!(e.contains("not a sweep manifest"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
