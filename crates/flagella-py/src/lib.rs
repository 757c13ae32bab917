//! `flagella._native`: the Python extension of the flagella simulator (PyO3 + numpy).
//!
//! A thin layer over the `flagella` library, calling the same functions as the CLI so that
//! the numbers are the CLI's to the last bit: configurations are TOML text, a path or a dict
//! with the TOML's keys (`source`), results come back as dicts and numpy arrays
//! (`convert`), library errors become Python exceptions naming the field and line
//! (`errors`), and long calls run with the GIL released and stop on Ctrl-C (`watch`).
//!
//! * `api`: the functions `resistance`, `run`, `modes`, `control`, `sweep`,
//!   `fig5_spacing`.
//! * `objects`: the classes `Robot`, `Simulation`, `PivotStepper`; `results`: the
//!   results `RunResult`, `SweepResult`.
//!
//! The pure-Python package `flagella` (python/flagella) re-exports everything.

mod api;
mod convert;
mod errors;
mod objects;
mod results;
mod source;
mod watch;

use pyo3::prelude::*;

/// The native module `flagella._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("FlagellaError", py.get_type::<errors::FlagellaError>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add("ControlError", py.get_type::<errors::ControlError>())?;
    api::register(m)?;
    objects::register(m)?;
    Ok(())
}
