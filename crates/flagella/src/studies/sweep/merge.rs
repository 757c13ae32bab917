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

fn csv_field(s: &str) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::sweep::plan::SweepPlan;
    use crate::studies::sweep::store::{point_path, prepare_directory, write_point};

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("thrust_1_N"), "thrust_1_N");
        assert_eq!(csv_field(""), "");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(csv_field("cr\r"), "\"cr\r\"");
        assert_eq!(csv_field("it's; fine"), "it's; fine");
    }

    #[test]
    fn merge_writes_sorted_rows_and_a_summary_with_fixed_bytes() {
        let dir = std::env::temp_dir().join(format!("flagella-sweep-merge-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let plan = SweepPlan::from_toml(
            "name = \"golden\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 1.0, 3.0]\n",
        )
        .unwrap();
        prepare_directory(&dir, &plan).unwrap();
        let result = |index: usize, outputs: &[(&str, f64)], error: Option<&str>| PointResult {
            index,
            coordinates: plan.point(index).coordinates,
            outputs: outputs.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            error: error.map(str::to_string),
        };
        // Written out of order; an output first seen at point 2 comes last.
        write_point(
            &dir,
            &plan,
            &result(2, &[("b", 0.5), ("a_N", -2.0), ("late", 7.0)], None),
        )
        .unwrap();
        write_point(&dir, &plan, &result(1, &[], Some("bad, \"very\" bad"))).unwrap();
        let e = merge(&dir, None).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "1 of 3 points are missing, unreadable or corrupt (checksum) (first: 0); run the missing shards \
                 (`flagella sweep` resumes) before merging"
            ),
            "{e}"
        );
        write_point(&dir, &plan, &result(0, &[("a_N", 1.0), ("b", f64::NAN)], None)).unwrap();

        let report = merge(&dir, None).unwrap();
        assert_eq!(
            report,
            MergeReport {
                points: 3,
                errors: 1,
                csv: dir.join("results.csv"),
                json: dir.join("results.json"),
            }
        );
        let csv = std::fs::read_to_string(&report.csv).unwrap();
        assert_eq!(
            csv,
            "index,head.mass,a_N,b,late,error\n\
             0,2.5e-1,1e0,NaN,,\n\
             1,1e0,,,,\"bad, \"\"very\"\" bad\"\n\
             2,3e0,-2e0,5e-1,7e0,\n"
        );
        let json = std::fs::read_to_string(&report.json).unwrap();
        let expected = r#"{
  "format": 1,
  "name": "golden",
  "quantity": "loads",
  "hash": "HASH",
  "points": 3,
  "errors": 1,
  "axes": [
    {
      "key": "head.mass",
      "values": [
        0.25,
        1.0,
        3.0
      ]
    }
  ],
  "columns": [
    "index",
    "head.mass",
    "a_N",
    "b",
    "late",
    "error"
  ],
  "failed": [
    {
      "index": 1,
      "error": "bad, \"very\" bad"
    }
  ]
}
"#
        .replace("HASH", plan.hash());
        assert_eq!(json, expected);

        // Elsewhere: the directory is created, same bytes; never into the points.
        let out = dir.join("elsewhere/deeper");
        let moved = merge(&dir, Some(&out)).unwrap();
        assert_eq!(moved.json, out.join("results.json"));
        assert_eq!(std::fs::read_to_string(out.join("results.csv")).unwrap(), csv);
        let e = merge(&dir, Some(&dir.join("points"))).unwrap_err().to_string();
        assert!(e.contains("points directory"), "{e}");
        assert_eq!(std::fs::read_to_string(&moved.json).unwrap(), json);

        // read_results: in index order, as written.
        let (manifest, results) = read_results(&dir).unwrap();
        assert_eq!(manifest.points, 3);
        let indices: Vec<usize> = results.iter().map(|r| r.index).collect();
        assert_eq!(indices, [0, 1, 2]);
        assert_eq!(
            results[2],
            result(2, &[("b", 0.5), ("a_N", -2.0), ("late", 7.0)], None)
        );
        std::fs::remove_file(point_path(&dir, 2)).unwrap();
        std::fs::write(point_path(&dir, 0), "{").unwrap();
        let e = read_results(&dir).unwrap_err().to_string();
        assert!(
            e.contains("2 of 3 points are missing, unreadable or corrupt (checksum) (first: 0, 2);"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
