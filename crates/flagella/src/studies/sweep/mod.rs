//! The sweep engine: a grid over config parameters, evaluated point by point, resumable and
//! shardable (docs/sweeps.md).
//!
//! * [`SweepConfig`]: the sweep file (TOML): a `name`, a [`Quantity`] to evaluate, a `[base]`
//!   [`RunConfig`](crate::config::RunConfig) and `[[axis]]` tables, each a dotted numeric key
//!   of the run configuration (`flagella.pitch`, `spin.omega[0]`, ...) or one of the paper's
//!   normalised ratios ([`NormalisedKey`]) with explicit `values` or `start`/`stop`/`count`.
//! * [`SweepPlan`]: the validated sweep: the expanded axes, the canonical description and its
//!   hash, and the points (the Cartesian product of the axes in row-major order: the last
//!   axis varies fastest).
//! * [`run_sweep`] / [`run_sweep_with`]: the parallel driver over the points of one
//!   [`Shard`] (rayon, in a local pool; each point runs single-threaded linear algebra). Every
//!   result goes atomically to `DIR/points/point_NNNNNN.json`; points whose file exists are
//!   skipped, so an interrupted sweep resumes without recomputing them. An
//!   [`EvaluationOrder`] in the [`SweepOptions`] can start the costliest points first.
//! * [`merge`](fn@merge): checks that every point is present and writes `results.csv` and
//!   `results.json`, byte-identical for identical inputs whatever the sharding, the thread
//!   count or the interruptions.
//!
//! Numbers in the point files and the manifest are decimal strings in Rust's shortest
//! round-trip exponent format (`{:e}`), so they are read back exactly.
//!
//! One concern per file: `config` (the sweep file), `axes` (an axis table expanded into its
//! values), `keys` (plain and normalised axis keys), `plan` (validation, hash, points),
//! `evaluate` (one point), `shard` (shards and the SLURM variables), `store` (the directory
//! layout: manifest and point files), `driver` (the parallel driver) and `merge`
//! (`results.csv`, `results.json`).

pub mod axes;
pub mod config;
pub mod driver;
pub mod evaluate;
pub mod keys;
pub mod merge;
pub mod plan;
pub mod shard;
pub mod store;

pub use axes::Axis;
pub use config::{AxisConfig, Quantity, Spacing, SweepConfig};
pub use driver::{
    evaluate_all, evaluate_all_ordered, run_sweep, run_sweep_with, EvaluationOrder, SweepOptions, SweepReport,
};
pub use evaluate::{evaluate_point, PointResult};
pub use keys::{apply_normalised, NormalisedKey};
pub use merge::{merge, read_results, MergeReport};
pub use plan::{Point, SweepPlan};
pub use shard::{threads_from_env, Shard};
pub use store::{point_path, read_point, Manifest, ManifestAxis};
