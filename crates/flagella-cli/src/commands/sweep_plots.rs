//! The plots of a merged sweep (`DIR/plots/`, PNG + SVG): every scalar output column of
//! `results.csv` against the sweep's axes. One axis: the quantity against it
//! (`plots/<column>`); two axes: a map over both (`plots/<column>`, the first axis up, the
//! second across); more: the quantity against each axis with the other axes at their first
//! values (`plots/<column>_vs_<axis>`). Points with an error or a non-finite value are left
//! out (grey cells in a map). The axes and columns come from `results.json`.

use anyhow::{Context, Result};
use flagella_plot::{heat_map, line_plot, HeatMap, LinePlot, Series, Style};
use std::path::Path;

/// A merged sweep read back: axis values and one value per point for every column.
struct Results {
    /// `(key, values)` of each axis, outermost first.
    axes: Vec<(String, Vec<f64>)>,
    /// `(name, value per point)` of each numeric output column.
    columns: Vec<(String, Vec<f64>)>,
}

fn read(dir: &Path) -> Result<Results> {
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("results.json")).context("reading results.json")?,
    )?;
    let axes: Vec<(String, Vec<f64>)> = json["axes"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|a| {
            let values = a["values"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|v| v.as_f64().unwrap_or(f64::NAN))
                .collect();
            (a["key"].as_str().unwrap_or("").to_string(), values)
        })
        .collect();
    let mut reader = csv::Reader::from_path(dir.join("results.csv")).context("reading results.csv")?;
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    let rows: Vec<Vec<String>> = reader
        .records()
        .map(|r| r.map(|r| r.iter().map(str::to_string).collect()))
        .collect::<std::result::Result<_, _>>()?;
    let skip = |name: &str| name == "index" || name == "error" || axes.iter().any(|(k, _)| k == name);
    let columns = header
        .iter()
        .enumerate()
        .filter(|(_, name)| !skip(name))
        .map(|(c, name)| {
            let values = rows
                .iter()
                .map(|r| r.get(c).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN))
                .collect();
            (name.clone(), values)
        })
        .filter(|(_, values): &(String, Vec<f64>)| values.iter().any(|v| v.is_finite()))
        .collect();
    Ok(Results { axes, columns })
}

/// A file-name-safe form of a column or key.
fn stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Whether an axis reads better on a log scale (positive, spanning more than a decade and a half).
fn logarithmic(values: &[f64]) -> bool {
    let (lo, hi) = values
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
    lo > 0.0 && hi / lo > 30.0
}

/// Writes the plots of the merged sweep in `dir` into `dir/plots`; returns how many.
pub fn write(dir: &Path) -> Result<usize> {
    let results = read(dir)?;
    let plots = dir.join("plots");
    let axes = &results.axes;
    let points: usize = axes.iter().map(|(_, v)| v.len()).product();
    if axes.is_empty() || results.columns.iter().any(|(_, v)| v.len() != points) {
        return Ok(0);
    }
    std::fs::create_dir_all(&plots).with_context(|| format!("creating {}", plots.display()))?;
    // Point index of the axis indices (the last axis fastest).
    let index = |at: &[usize]| at.iter().zip(axes).fold(0, |i, (k, (_, v))| i * v.len() + k);
    let mut count = 0;
    for (name, values) in &results.columns {
        if axes.len() == 2 {
            let (ky, y) = &axes[0];
            let (kx, x) = &axes[1];
            let map = HeatMap {
                title: format!("{name} over {ky} and {kx}"),
                x_label: kx.clone(),
                y_label: ky.clone(),
                colorbar_label: name.clone(),
                x: x.clone(),
                y: y.clone(),
                values: (0..y.len())
                    .map(|iy| (0..x.len()).map(|ix| values[index(&[iy, ix])]).collect())
                    .collect(),
                log_x: logarithmic(x),
                log_y: logarithmic(y),
                ..HeatMap::default()
            };
            heat_map(&map, &plots.join(stem(name)))?;
            count += 1;
            continue;
        }
        for (a, (key, axis)) in axes.iter().enumerate() {
            let points: Vec<(f64, f64)> = (0..axis.len())
                .map(|k| {
                    let mut at = vec![0; axes.len()];
                    at[a] = k;
                    (axis[k], values[index(&at)])
                })
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            let others: Vec<String> = axes
                .iter()
                .enumerate()
                .filter(|(b, _)| *b != a)
                .map(|(_, (k, v))| format!("{k} = {}", v[0]))
                .collect();
            let title = if others.is_empty() {
                format!("{name} against {key}")
            } else {
                format!("{name} against {key} ({})", others.join(", "))
            };
            let file = if axes.len() == 1 {
                stem(name)
            } else {
                format!("{}_vs_{}", stem(name), stem(key))
            };
            line_plot(
                &LinePlot {
                    title,
                    x_label: key.clone(),
                    y_label: name.clone(),
                    series: vec![Series::new(name, points, Style::LinePoints)],
                    log_x: logarithmic(axis),
                    ..LinePlot::default()
                },
                &plots.join(file),
            )?;
            count += 1;
        }
    }
    Ok(count)
}
