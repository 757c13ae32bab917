//! The figure grids on the sweep engine: a [`Grid`] is a base [`RunConfig`] and axes with
//! explicit values, turned into a [`SweepPlan`] named `<group>.<grid>` and evaluated point by
//! point with a custom evaluator, in parallel over the points; with a [`GridRunner::root`]
//! every result goes to `<root>/<group>/<grid>/points/` through [`run_sweep_with`]
//! (resumable: finished points are read back, not recomputed), else in memory through
//! [`evaluate_all_ordered`]. Either way the results come back in index order, so a grid's
//! numbers do not depend on the thread count, the evaluation order or interruptions.
//!
//! The points of a grid are the Cartesian product of its axes in row-major order (the last
//! axis varies fastest), `point.index = sum_a i_a prod_{b > a} n_b`.

use crate::config::RunConfig;
use crate::studies::sweep::{
    self, evaluate_all_ordered, run_sweep_with, AxisConfig, EvaluationOrder, Point, PointResult, Quantity,
    Spacing, SweepConfig, SweepOptions, SweepPlan,
};
use crate::{FlagellaError, Result};
use std::path::Path;

/// How the figure grids run on the sweep engine.
#[derive(Clone, Copy)]
pub struct GridRunner<'a> {
    /// Directory of the grids' point files (`<root>/<group>/<grid>/`, resumable); `None`: in
    /// memory.
    pub root: Option<&'a Path>,
    /// Worker threads (a local pool per grid); `None`: rayon's default.
    pub threads: Option<usize>,
    /// Called with the grid (`group/grid`), the points finished and the grid's size.
    pub progress: &'a (dyn Fn(&str, usize, usize) + Sync),
}

fn no_progress(_: &str, _: usize, _: usize) {}

impl GridRunner<'static> {
    /// In memory, rayon's default thread count, no progress.
    pub const IN_MEMORY: GridRunner<'static> = GridRunner {
        root: None,
        threads: None,
        progress: &no_progress,
    };
}

impl std::fmt::Debug for GridRunner<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GridRunner")
            .field("root", &self.root)
            .field("threads", &self.threads)
            .finish_non_exhaustive()
    }
}

/// One figure grid: a base configuration and axes with explicit values.
#[derive(Debug, Clone)]
pub struct Grid {
    /// The figure group (the first directory level).
    pub group: &'static str,
    /// The grid's name within the group (the second level).
    pub name: &'static str,
    /// The configuration every point starts from.
    pub base: RunConfig,
    /// Phase samples of the period averages.
    pub phase_samples: usize,
    /// Axes, outermost first (sweep keys, e.g. `R_over_lambda`), with their exact values.
    pub axes: Vec<(&'static str, Vec<f64>)>,
    /// The order in which the points start.
    pub order: EvaluationOrder,
}

/// A grid point's evaluation: named outputs from the point's configuration and the grid's
/// phase samples.
pub type GridEvaluator<'a> = dyn Fn(&RunConfig, usize) -> Result<Vec<(String, f64)>> + Sync + 'a;

impl Grid {
    /// The sweep plan: named `<group>.<grid>`, the axes as explicit `values` (never
    /// regenerated from a range, so the coordinates are the producer's bit for bit).
    pub fn plan(&self) -> Result<SweepPlan> {
        SweepPlan::new(SweepConfig {
            name: format!("{}.{}", self.group, self.name),
            // The figure evaluators compute loads (or their steady state); the name tells them apart.
            quantity: Quantity::Loads,
            phase_samples: self.phase_samples,
            base: self.base.clone(),
            axis: self
                .axes
                .iter()
                .map(|(key, values)| AxisConfig {
                    key: key.to_string(),
                    values: Some(values.clone()),
                    start: None,
                    stop: None,
                    count: None,
                    spacing: Spacing::Linear,
                })
                .collect(),
        })
    }

    /// Evaluates every point with `evaluate` (in parallel over points; resumable under
    /// `runner.root`) and returns the results in index order; the first failed point is an
    /// error.
    pub fn run(&self, runner: &GridRunner, evaluate: &GridEvaluator) -> Result<Vec<PointResult>> {
        let plan = self.plan()?;
        let label = format!("{}/{}", self.group, self.name);
        let total = plan.len();
        let progress = |n: usize| (runner.progress)(&label, n, total);
        let wrapped = |plan: &SweepPlan, point: &Point| {
            let result = plan
                .config_at(point)
                .and_then(|c| evaluate(&c, plan.config.phase_samples));
            PointResult::of(point, result)
        };
        let (results, dir) = match runner.root {
            Some(root) => {
                let dir = root.join(self.group).join(self.name);
                let options = SweepOptions {
                    threads: runner.threads,
                    order: self.order.clone(),
                    ..SweepOptions::default()
                };
                run_sweep_with(&plan, &dir, &options, &wrapped, &progress)?;
                (sweep::read_results(&dir)?.1, Some(dir))
            }
            None => (
                evaluate_all_ordered(&plan, runner.threads, &self.order, &wrapped, &progress)?,
                None,
            ),
        };
        if let Some(r) = results.iter().find(|r| r.error.is_some()) {
            let message = r.error.clone().unwrap_or_default();
            return Err(match dir {
                Some(dir) => FlagellaError::io_message(
                    &sweep::point_path(&dir, r.index),
                    format!(
                        "grid {label}, point {} {:?}: {message} (delete the file to retry)",
                        r.index, r.coordinates
                    ),
                ),
                None => FlagellaError::invalid(
                    format!("grid {label}, point {}", r.index),
                    format!("{:?}", r.coordinates),
                    message,
                ),
            });
        }
        Ok(results)
    }
}

/// Output `name` of every result, in index order.
pub fn column(results: &[PointResult], name: &str) -> Result<Vec<f64>> {
    results
        .iter()
        .map(|r| {
            r.output(name).ok_or_else(|| {
                FlagellaError::invalid(
                    format!("grid point {}", r.index),
                    format!(
                        "outputs {:?}",
                        r.outputs.iter().map(|(n, _)| n).collect::<Vec<_>>()
                    ),
                    format!("has no output `{name}`"),
                )
            })
        })
        .collect()
}

/// Named outputs from pairs of static names and values.
pub fn outputs<const N: usize>(values: [(&str, f64); N]) -> Vec<(String, f64)> {
    values.iter().map(|(n, v)| (n.to_string(), *v)).collect()
}
