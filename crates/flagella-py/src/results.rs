//! The result objects: `RunResult` (a run or a control run: `.summary`, the keys of
//! `summary.json`; `.timeseries`, the columns of `timeseries.csv` as 1-D arrays) and
//! `SweepResult` (the counts of the driver, the merged files and the points as columns).

use crate::convert::{json_dict, table_to_py};
use flagella::io::Table;
use flagella::studies::sweep::{Manifest, MergeReport, PointResult, SweepReport};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::{Path, PathBuf};

/// The result of `flagella.run`, `flagella.control` or `Simulation.run`.
#[pyclass(module = "flagella", frozen)]
pub struct RunResult {
    /// `"run"` or `"control"`.
    #[pyo3(get)]
    kind: String,
    /// The summary (the keys of summary.json).
    #[pyo3(get)]
    summary: Py<PyDict>,
    /// The time series: column name (with its unit) -> 1-D float64 array.
    #[pyo3(get)]
    timeseries: Py<PyDict>,
    /// The output directory, when files were written.
    #[pyo3(get)]
    out: Option<PathBuf>,
    samples: usize,
}

impl RunResult {
    /// The result of a run with `summary` and `table`.
    pub fn new(
        py: Python<'_>,
        kind: &str,
        summary: &serde_json::Value,
        table: &Table,
        out: Option<&Path>,
    ) -> PyResult<Self> {
        Ok(RunResult {
            kind: kind.to_string(),
            summary: json_dict(py, summary)?.unbind(),
            timeseries: table_to_py(py, table)?.unbind(),
            out: out.map(Path::to_path_buf),
            samples: table.rows.len(),
        })
    }
}

#[pymethods]
impl RunResult {
    fn __repr__(&self, py: Python<'_>) -> String {
        let setup = self
            .summary
            .bind(py)
            .get_item("setup")
            .ok()
            .flatten()
            .map(|s| s.to_string())
            .unwrap_or_default();
        format!(
            "RunResult(kind={:?}, setup={setup:?}, samples={}, columns={})",
            self.kind,
            self.samples,
            self.timeseries.bind(py).len()
        )
    }
}

/// The result of `flagella.sweep`.
#[pyclass(module = "flagella", frozen)]
pub struct SweepResult {
    /// Points of the sweep.
    #[pyo3(get)]
    total: usize,
    /// Points computed by this call.
    #[pyo3(get)]
    computed: usize,
    /// Points found finished on disk and skipped (resumed).
    #[pyo3(get)]
    skipped: usize,
    /// Points whose result is an error.
    #[pyo3(get)]
    errors: usize,
    /// The merged results.csv.
    #[pyo3(get)]
    csv: PathBuf,
    /// The merged results.json.
    #[pyo3(get)]
    json: PathBuf,
    /// The points as columns: `index`, the axis keys, the outputs (NaN where a point has
    /// none) as arrays, `error` as a list of str or None.
    #[pyo3(get)]
    results: Py<PyDict>,
}

impl SweepResult {
    /// The result of a finished, merged sweep.
    pub fn new(
        py: Python<'_>,
        report: &SweepReport,
        merged: &MergeReport,
        manifest: &Manifest,
        points: &[PointResult],
    ) -> PyResult<Self> {
        let results = PyDict::new(py);
        let index: Vec<i64> = points.iter().map(|p| p.index as i64).collect();
        results.set_item("index", PyArray1::from_vec(py, index))?;
        for (a, axis) in manifest.axes.iter().enumerate() {
            let values: Vec<f64> = points
                .iter()
                .map(|p| p.coordinates.get(a).copied().unwrap_or(f64::NAN))
                .collect();
            results.set_item(&axis.key, PyArray1::from_vec(py, values))?;
        }
        let mut outputs: Vec<&str> = Vec::new();
        for p in points {
            for (name, _) in &p.outputs {
                if !outputs.contains(&name.as_str()) {
                    outputs.push(name);
                }
            }
        }
        for name in outputs {
            let values: Vec<f64> = points
                .iter()
                .map(|p| p.output(name).unwrap_or(f64::NAN))
                .collect();
            results.set_item(name, PyArray1::from_vec(py, values))?;
        }
        let errors = PyList::new(py, points.iter().map(|p| p.error.clone()))?;
        results.set_item("error", errors)?;
        Ok(SweepResult {
            total: report.total,
            computed: report.computed,
            skipped: report.skipped,
            errors: merged.errors,
            csv: merged.csv.clone(),
            json: merged.json.clone(),
            results: results.unbind(),
        })
    }
}

#[pymethods]
impl SweepResult {
    fn __repr__(&self) -> String {
        format!(
            "SweepResult(total={}, computed={}, skipped={}, errors={}, csv={:?})",
            self.total, self.computed, self.skipped, self.errors, self.csv
        )
    }
}
