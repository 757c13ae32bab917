//! Merging: every point file of a directory read back ([`read_results`], refusing missing
//! points) and written as one `results.csv` and `results.json` ([`merge`]), byte-identical
//! for identical point files whatever the sharding, the thread count or the interruptions.

use super::config::Quantity;
use super::evaluate::PointResult;
use super::store::{format_number, parse_number, read_point, Manifest, FORMAT_VERSION};
use crate::io::atomic::{self, io_error};
use crate::{FlagellaError, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Reads the manifest and every point result of `dir`, in index order; refuses (saying how
/// many and which) if any point is missing, unreadable or fails its checksum.
pub fn read_results(dir: &Path) -> Result<(Manifest, Vec<PointResult>)> {
    let manifest = Manifest::read(dir)?;
    let mut results = Vec::with_capacity(manifest.points);
    let mut missing = Vec::new();
    for i in 0..manifest.points {
        match read_point(dir, &manifest.hash, i) {
            Some(r) => results.push(r),
            None => missing.push(i),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(FlagellaError::io_message(
            dir,
            format!(
                "{} of {} points are missing, unreadable or corrupt (checksum) (first: {}{}); run the missing shards \
                 (`flagella sweep` resumes) before merging",
                missing.len(),
                manifest.points,
                shown.join(", "),
                if missing.len() > 10 { ", ..." } else { "" }
            ),
        ));
    }
    Ok((manifest, results))
}

/// What [`merge`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Points merged.
    pub points: usize,
    /// Points with an error.
    pub errors: usize,
    /// The CSV file.
    pub csv: PathBuf,
    /// The JSON summary.
    pub json: PathBuf,
}

#[derive(Serialize)]
struct Summary<'a> {
    format: u32,
    name: &'a str,
    quantity: Quantity,
    hash: &'a str,
    points: usize,
    errors: usize,
    axes: Vec<SummaryAxis<'a>>,
    columns: &'a [String],
    failed: Vec<Failed<'a>>,
}

#[derive(Serialize)]
struct SummaryAxis<'a> {
    key: &'a str,
    values: Vec<f64>,
}

#[derive(Serialize)]
struct Failed<'a> {
    index: usize,
    error: &'a str,
}

/// `s` as one CSV field (RFC 4180): quoted, with doubled quotes, only if it holds a comma,
/// a quote or a line break.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Merges the point files of `dir` into `results.csv` and `results.json` in `dir` (or in the
/// directory `out`, created if needed; never the sweep's `points` directory). Refuses if any
/// point is missing, saying how many. Rows are sorted by
/// index; columns are `index`, the axis keys, the outputs (first appearance in index order)
/// and `error`; numbers are written exactly (shortest round trip, `{:e}`). Identical point
/// files give identical bytes.
pub fn merge(dir: &Path, out: Option<&Path>) -> Result<MergeReport> {
    let out_dir = out.unwrap_or(dir);
    let inside_points = |p: &Path| {
        let points = dir.join("points");
        let canonical = |q: &Path| q.canonicalize().unwrap_or_else(|_| q.to_path_buf());
        canonical(p).starts_with(canonical(&points))
    };
    if inside_points(out_dir) {
        return Err(FlagellaError::io_message(
            out_dir,
            "is the sweep's points directory: merge results elsewhere (--out names a directory)",
        ));
    }
    let (manifest, results) = read_results(dir)?;
    let mut outputs: Vec<String> = Vec::new();
    for r in &results {
        for (n, _) in &r.outputs {
            if !outputs.contains(n) {
                outputs.push(n.clone());
            }
        }
    }
    let mut columns = vec!["index".to_string()];
    columns.extend(manifest.axes.iter().map(|a| a.key.clone()));
    columns.extend(outputs.iter().cloned());
    columns.push("error".to_string());
    let mut text = String::new();
    text.push_str(&columns.iter().map(|c| csv_field(c)).collect::<Vec<_>>().join(","));
    text.push('\n');
    let mut errors = 0;
    for r in &results {
        let mut row = vec![r.index.to_string()];
        row.extend(manifest.point(r.index).iter().map(|v| format_number(*v)));
        for n in &outputs {
            row.push(r.output(n).map(format_number).unwrap_or_default());
        }
        row.push(csv_field(r.error.as_deref().unwrap_or("")));
        errors += usize::from(r.error.is_some());
        text.push_str(&row.join(","));
        text.push('\n');
    }
    let csv_path = out_dir.join("results.csv");
    let json_path = out_dir.join("results.json");
    let summary = Summary {
        format: FORMAT_VERSION,
        name: &manifest.name,
        quantity: manifest.quantity,
        hash: &manifest.hash,
        points: manifest.points,
        errors,
        axes: manifest
            .axes
            .iter()
            .map(|a| SummaryAxis {
                key: &a.key,
                values: a
                    .values
                    .iter()
                    .map(|v| parse_number(v).unwrap_or(f64::NAN))
                    .collect(),
            })
            .collect(),
        columns: &columns,
        failed: results
            .iter()
            .filter_map(|r| {
                r.error.as_deref().map(|e| Failed {
                    index: r.index,
                    error: e,
                })
            })
            .collect(),
    };
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| FlagellaError::parse(e.to_string()))? + "\n";
    if let Some(parent) = csv_path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|e| io_error(parent, e))?;
        }
    }
    atomic::write(&csv_path, text.as_bytes())?;
    atomic::write(&json_path, json.as_bytes())?;
    Ok(MergeReport {
        points: manifest.points,
        errors,
        csv: csv_path,
        json: json_path,
    })
}
