//! The functional API: one function per CLI verb, each calling the library exactly as the
//! CLI does (same parse, build and run functions), plus the data of Fig. 5c, d.

use crate::convert::{json_dict, matrix6_to_py};
use crate::errors::{lift, to_py};
use crate::results::{RunResult, SweepResult};
use crate::source::ConfigSource;
use crate::watch::interruptible;
use flagella::config::{ControlConfig, ControlProblem, ResistanceConfig, RunConfig, RunProblem};
use flagella::control::session;
use flagella::hydro::ResistanceReport;
use flagella::io::output::OutputDir;
use flagella::io::{run_files, Table};
use flagella::studies::figures::{self as figs, FigureContext};
use flagella::studies::sweep::{self as sweeps, Shard, SweepOptions, SweepPlan};
use flagella::FlagellaError;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// Registers the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(resistance, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(control, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(flow, m)?)?;
    m.add_function(wrap_pyfunction!(fig5_spacing, m)?)?;
    m.add_function(wrap_pyfunction!(_rust_resistance_seconds, m)?)?;
    Ok(())
}

/// Parses and builds a configuration of type `C` from `source`, or takes `C::default()` (as
/// the CLI without a config file); errors located in the source.
pub fn load<C: Default, P>(
    py: Python<'_>,
    source: Option<&ConfigSource>,
    parse: impl Fn(&str) -> flagella::Result<C>,
    build: impl Fn(&C) -> flagella::Result<P>,
) -> PyResult<(C, P)> {
    let config = match source {
        Some(s) => lift(py, parse(&s.text), source)?,
        None => C::default(),
    };
    let problem = lift(py, build(&config), source)?;
    Ok((config, problem))
}

/// A required configuration.
fn required(config: &Bound<'_, PyAny>, what: &str) -> PyResult<ConfigSource> {
    ConfigSource::from_py(Some(config))?
        .ok_or_else(|| PyTypeError::new_err(format!("{what} needs a config (TOML text, a path or a dict)")))
}

/// The report as a dict, `"resistance"` a (6, 6) array.
pub fn report_dict<'py>(py: Python<'py>, report: &ResistanceReport) -> PyResult<Bound<'py, PyDict>> {
    let dict = json_dict(py, &report.json())?;
    dict.set_item("resistance", matrix6_to_py(py, &report.resistance)?)?;
    Ok(dict)
}

/// The grand resistance matrix of a rigid set of filaments (`flagella resistance`).
///
/// `config`: TOML text, a path or a dict (`model`, `reference_point` m, `[fluid]`
/// `viscosity` Pa s, `[discretization]` `segment_length` m, `[[filament]]` lengths in m).
/// Returns the CLI's JSON as a dict; `"resistance"` is the (6, 6) float64 array `K` with
/// `[F; T]` on the body `= -K [U; Omega]` about `reference_point`, blocks in N s/m, N s and
/// N m s; `axial` holds `drag_A_N_s_per_m`, `thrust_B_N_s`, `torque_D_N_m_s`.
#[pyfunction]
fn resistance<'py>(py: Python<'py>, config: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let source = required(config, "resistance")?;
    let config = lift(py, ResistanceConfig::from_toml(&source.text), Some(&source))?;
    let problem = lift(py, config.build(), Some(&source))?;
    let report = py.detach(|| problem.report());
    report_dict(py, &lift(py, report, Some(&source))?)
}

/// Writes the data files of a run into `out` (complete or nothing new, as the CLI).
fn write_outputs(
    out: Option<OutputDir>,
    table: &Table,
    summary: &serde_json::Value,
    robot: &flagella::body::Robot,
    frames: &[flagella::dynamics::frame::Frame],
    config_text: impl FnOnce() -> flagella::Result<String>,
) -> flagella::Result<()> {
    if let Some(dir) = out {
        run_files::write_run_data(dir.path(), table, summary, robot, frames)?;
        run_files::write_config_used(dir.path(), &config_text()?)?;
        dir.commit()?;
    }
    Ok(())
}

/// Runs a validated run configuration, writing its files into `out` if given.
pub fn run_problem(
    py: Python<'_>,
    config: &RunConfig,
    problem: &RunProblem,
    out: Option<&Path>,
    source: Option<&ConfigSource>,
) -> PyResult<RunResult> {
    let simulation = problem.simulation();
    let outcome = interruptible(py, || {
        let dir = out.map(OutputDir::create).transpose()?;
        let result = simulation.run(&mut |_, _| {})?;
        let (summary, table) = (result.summary_json(), result.timeseries());
        write_outputs(dir, &table, &summary, &simulation.robot, result.frames(), || {
            config.to_toml_string()
        })?;
        Ok((summary, table))
    })?;
    let (summary, table) = lift(py, outcome, source)?;
    RunResult::new(py, "run", &summary, &table, out)
}

/// Simulates the robot (`flagella run`): default the paper's robot on the pivot,
/// counter-rotating at 20.94 rad/s for 15 s in steps of 0.01 s.
///
/// Returns a `RunResult`: `.summary` (the keys of summary.json, SI units in the names) and
/// `.timeseries` (the columns of timeseries.csv as float64 arrays: `time_s`, `pitch_rad`,
/// `f1z_N`, ...). Writes the CLI's data files into `out` only when it is given. Releases
/// the GIL; Ctrl-C raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (config=None, out=None))]
fn run(py: Python<'_>, config: Option<&Bound<'_, PyAny>>, out: Option<PathBuf>) -> PyResult<RunResult> {
    let source = ConfigSource::from_py(config)?;
    let (config, problem) = load(py, source.as_ref(), RunConfig::from_toml, RunConfig::build)?;
    run_problem(py, &config, &problem, out.as_deref(), source.as_ref())
}

/// The locomotion modes of a validated run configuration as a dict.
pub fn modes_of<'py>(
    py: Python<'py>,
    config: &RunConfig,
    problem: &RunProblem,
    source: Option<&ConfigSource>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = lift(py, config.modes_spec(&problem.robot), source)?;
    let simulation = problem.simulation();
    let report = interruptible(py, || simulation.modes(spec.omega, &spec.patterns, spec.samples))?;
    json_dict(py, &lift(py, report, source)?.json())
}

/// The locomotion modes of the spin-sign patterns (`flagella modes --json`): per mode the
/// period-averaged `force_N`, `torque_N_m` (on the body, about the head centre, body frame),
/// the overdamped `velocity_m_s`, `angular_velocity_rad_s` and the `motion`.
#[pyfunction]
#[pyo3(signature = (config=None))]
fn modes<'py>(py: Python<'py>, config: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyDict>> {
    let source = ConfigSource::from_py(config)?;
    let (config, problem) = load(py, source.as_ref(), RunConfig::from_toml, RunConfig::build)?;
    modes_of(py, &config, &problem, source.as_ref())
}

/// Attitude control (`flagella control`, a `[control]` section; angles in rad, rates in
/// rad/s, times in s): identification, inverse problem and the open-loop, PID or LQR
/// controller on the pivot, or free-swimming steering. Returns a `RunResult`; files into
/// `out` as `run`.
#[pyfunction]
#[pyo3(signature = (config=None, out=None))]
fn control(py: Python<'_>, config: Option<&Bound<'_, PyAny>>, out: Option<PathBuf>) -> PyResult<RunResult> {
    let source = ConfigSource::from_py(config)?;
    let (config, problem): (ControlConfig, ControlProblem) = load(
        py,
        source.as_ref(),
        ControlConfig::from_toml,
        ControlConfig::build,
    )?;
    let out = out.as_deref();
    let outcome = interruptible(py, || {
        let dir = out.map(OutputDir::create).transpose()?;
        let outcome = session::run(&problem, &mut |_, _| {})?;
        let table = outcome.timeseries();
        write_outputs(
            dir,
            &table,
            outcome.summary(),
            &problem.run.robot,
            outcome.frames(),
            || config.used_toml(&problem),
        )?;
        Ok((outcome.summary().clone(), table))
    })?;
    let (summary, table) = lift(py, outcome, source.as_ref())?;
    RunResult::new(py, "control", &summary, &table, out)
}

/// The velocity field around the robot held at rest with its motors spinning (`flagella
/// flow`; the head a regularized Stokeslet surface, a `[wall]` in the solve), at `time` (s)
/// on a grid of about `points` points along the robot ([4, 200]).
///
/// Returns a dict: `x_m`, `y_m`, `z_m` (the grid axes, float64 arrays), `velocity_m_s` (a
/// float64 array of shape (nx, ny, nz, 3): `velocity_m_s[i, j, k]` at `(x_m[i], y_m[j],
/// z_m[k])`, body frame, zero inside the head and beyond a wall) and the keys of flow.json
/// (`time_s`, `grid_origin_m`, `grid_spacing_m`, `grid_dims`, `max_speed_m_per_s`, ...).
/// Writes flow.vti and flow.json into `out` only when it is given (the plots are the CLI's).
#[pyfunction]
#[pyo3(signature = (config=None, time=0.0, points=40, out=None))]
fn flow<'py>(
    py: Python<'py>,
    config: Option<&Bound<'py, PyAny>>,
    time: f64,
    points: usize,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let source = ConfigSource::from_py(config)?;
    let (_, problem) = load(py, source.as_ref(), RunConfig::from_toml, RunConfig::build)?;
    let out = out.as_deref();
    let outcome = interruptible(py, || {
        let field = flagella::studies::flow::problem_flow(&problem, time, points)?;
        let summary = match out {
            Some(path) => {
                let dir = OutputDir::create(path)?;
                let summary = field.write_data(dir.path(), time)?;
                dir.commit()?;
                summary
            }
            None => field.summary(time),
        };
        Ok((field, summary))
    })?;
    let (field, summary) = lift(py, outcome, source.as_ref())?;
    let dict = json_dict(py, &summary)?;
    for (name, axis) in ["x_m", "y_m", "z_m"].into_iter().zip(field.axes()) {
        dict.set_item(name, numpy::PyArray1::from_vec(py, axis))?;
    }
    dict.set_item("velocity_m_s", crate::convert::grid_vectors_to_py(py, &field)?)?;
    Ok(dict)
}

/// A parameter sweep into the directory `out` (`flagella sweep`, unsharded, then merged):
/// one point file as soon as each point is done (points on disk are skipped: resume), then
/// results.csv and results.json. `threads` workers (default SLURM_CPUS_PER_TASK, else the
/// CPUs). Ctrl-C raises KeyboardInterrupt, the finished points kept. Returns a
/// `SweepResult`.
#[pyfunction]
#[pyo3(signature = (config, out, threads=None))]
fn sweep(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    out: PathBuf,
    threads: Option<usize>,
) -> PyResult<SweepResult> {
    let source = required(config, "sweep")?;
    let plan = lift(py, SweepPlan::from_toml(&source.text), Some(&source))?;
    let threads = match threads {
        Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
        Some(n) => Some(n),
        None => lift(py, sweeps::threads_from_env(), None)?,
    };
    let options = SweepOptions {
        shard: Shard::ALL,
        threads,
        ..SweepOptions::default()
    };
    let outcome = interruptible(py, || {
        let report = sweeps::run_sweep(&plan, &out, &options, &|_| {})?;
        let merged = sweeps::merge(&out, None)?;
        let (manifest, points) = sweeps::read_results(&out)?;
        Ok((report, merged, manifest, points))
    })?;
    let (report, merged, manifest, points) = lift(py, outcome, Some(&source))?;
    SweepResult::new(py, &report, &merged, &manifest, &points)
}

/// The data of the paper's Fig. 5c, d: the turnover torque `torque_bar` and the thrust
/// `counter_thrust_bar`, `co_thrust_bar` of a pair of the Fig. 5 flagellum (R = 6.4 mm)
/// against the axis spacing `d_over_r` (d/R; default the figure's grid), dimensionless:
/// `F_bar = F / (mu omega R L)`, `T_bar = T / (mu omega R^2 L)`; `phase_samples` phases per
/// period (default 32).
#[pyfunction]
#[pyo3(signature = (d_over_r=None, phase_samples=None))]
fn fig5_spacing<'py>(
    py: Python<'py>,
    d_over_r: Option<Vec<f64>>,
    phase_samples: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let defaults = FigureContext::default();
    let ctx = FigureContext {
        phase_samples: phase_samples.unwrap_or(defaults.phase_samples),
        ..defaults
    };
    if ctx.phase_samples == 0 || ctx.phase_samples > 4096 {
        let e = FlagellaError::invalid("phase_samples", ctx.phase_samples, "must be in 1..=4096");
        return Err(to_py(py, e, None));
    }
    let design = figs::fig5_spacing::spacing_design();
    let grid = d_over_r.unwrap_or_else(|| figs::fig5_spacing::spacing_values(&design));
    let figure = interruptible(py, || {
        figs::fig5_spacing(&ctx, &design, &grid, &figs::GridRunner::IN_MEMORY)
    })?;
    let f = lift(py, figure, None)?;
    let dict = PyDict::new(py);
    let array = |v: &[f64]| numpy::PyArray1::from_slice(py, v);
    dict.set_item("d_over_r", array(&f.d_over_r))?;
    dict.set_item("torque_bar", array(&f.torque_bar))?;
    dict.set_item("torque_approx_bar", array(&f.torque_approx_bar))?;
    dict.set_item("counter_thrust_bar", array(&f.counter_thrust_bar))?;
    dict.set_item("co_thrust_bar", array(&f.co_thrust_bar))?;
    dict.set_item("counter_force_bar", array(&f.counter_force_bar))?;
    dict.set_item("co_force_bar", array(&f.co_force_bar))?;
    dict.set_item("isolated_thrust_bar", f.isolated_thrust_bar)?;
    dict.set_item("isolated_force_bar", f.isolated_force_bar)?;
    let design = PyDict::new(py);
    design.set_item("helix_radius_m", f.design.helix_radius)?;
    design.set_item("pitch_m", f.design.pitch)?;
    design.set_item("axial_length_m", f.design.axial_length)?;
    design.set_item("filament_radius_m", f.design.filament_radius)?;
    dict.set_item("design", design)?;
    Ok(dict)
}

/// Benchmark support (benches/python_overhead.py): the wall time (s) of each of `repeats`
/// resistance computations of the TOML text `config` done entirely in Rust (parse, build,
/// solve, report as JSON), the work one `resistance(config)` call does besides its Python
/// conversions.
#[pyfunction]
fn _rust_resistance_seconds(py: Python<'_>, config: &str, repeats: usize) -> PyResult<Vec<f64>> {
    let source = ConfigSource::text(config.to_string());
    let once = || -> flagella::Result<serde_json::Value> {
        let problem = ResistanceConfig::from_toml(config)?.build()?;
        Ok(problem.report()?.json())
    };
    lift(py, once(), Some(&source))?;
    Ok(py.detach(|| {
        (0..repeats)
            .map(|_| {
                let start = std::time::Instant::now();
                let value = once();
                let seconds = start.elapsed().as_secs_f64();
                std::hint::black_box(value).ok();
                seconds
            })
            .collect()
    }))
}
