//! Parameter studies: grids over config parameters, evaluated point by point.
//!
//! * [`sweep`]: the sweep engine. A [`SweepConfig`](sweep::SweepConfig) (TOML) names a base
//!   [`RunConfig`](crate::config::RunConfig), a quantity to evaluate and a list of axes
//!   (dotted config keys or the paper's normalised ratios); the Cartesian product of the axes
//!   is evaluated in parallel over points (each point single-threaded), every result is
//!   written atomically to its own file so that an interrupted sweep resumes where it
//!   stopped, and a sweep can be split into shards (SLURM job arrays) and merged into one
//!   deterministic CSV.
//! * [`flow`]: the velocity field around a held robot (head as a body surface) on a grid.

pub mod design;
pub mod figures;
pub mod flow;
pub mod sweep;
