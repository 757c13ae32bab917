//! The object API: `Robot` (the `[head]` and flagella tables of a run configuration),
//! `Simulation` (a robot with the other sections: set-up, fluid, model, time, ...) and
//! `PivotStepper` (a pivot simulation stepped from Python). Objects hold configuration
//! tables and go through the library's `RunConfig`, exactly as a TOML file would: a
//! `Simulation` runs as `flagella.run(simulation.config)` does, to the last bit.

use crate::api::{load, modes_of, report_dict, run_problem};
use crate::convert::json_to_py;
use crate::errors::lift;
use crate::results::{RunResult, SweepResult};
use crate::source::{table_from_dict, to_toml, ConfigSource};
use flagella::config::RunConfig;
use flagella::Vec3;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// Registers the classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_class::<Simulation>()?;
    m.add_class::<PivotStepper>()?;
    m.add_class::<RunResult>()?;
    m.add_class::<SweepResult>()?;
    Ok(())
}

/// A configuration table as TOML text parsed and built by the library.
fn build(
    py: Python<'_>,
    table: &toml::Table,
) -> PyResult<(RunConfig, flagella::config::RunProblem, ConfigSource)> {
    let text =
        toml::to_string(table).map_err(|e| PyTypeError::new_err(format!("config cannot be written: {e}")))?;
    let source = ConfigSource {
        text,
        path: None,
        from_dict: true,
    };
    let (config, problem) = load(py, Some(&source), RunConfig::from_toml, RunConfig::build)?;
    Ok((config, problem, source))
}

/// A TOML table as a Python dict.
fn table_to_dict<'py>(py: Python<'py>, table: &toml::Table) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(table).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    json_to_py(py, &value)
}

/// An optional dict argument as a table entry `key`.
fn insert_dict(table: &mut toml::Table, key: &str, dict: Option<&Bound<'_, PyDict>>) -> PyResult<()> {
    if let Some(d) = dict {
        table.insert(key.into(), toml::Value::Table(table_from_dict(d, key)?));
    }
    Ok(())
}

/// A robot: a head and its flagella, as the `[head]` and `[[flagellum]]` (or `[flagella]` +
/// `[spin]`) tables of a run configuration.
#[pyclass(module = "flagella", frozen)]
#[derive(Clone)]
pub struct Robot {
    tables: toml::Table,
    count: usize,
}

impl Robot {
    fn from_tables(py: Python<'_>, tables: toml::Table) -> PyResult<Self> {
        let (_, problem, _) = build(py, &tables)?;
        Ok(Robot {
            count: problem.robot.count(),
            tables,
        })
    }
}

#[pymethods]
impl Robot {
    /// A robot with one `[[flagellum]]` table (dict) per flagellum and an optional `[head]`.
    #[new]
    #[pyo3(signature = (flagella, head=None))]
    fn new(py: Python<'_>, flagella: &Bound<'_, PyAny>, head: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut tables = toml::Table::new();
        insert_dict(&mut tables, "head", head)?;
        let list = flagella
            .cast::<PyList>()
            .map_err(|_| PyTypeError::new_err("flagella must be a list of dicts, one per flagellum"))?;
        tables.insert("flagellum".into(), to_toml(list.as_any(), "flagellum")?);
        Robot::from_tables(py, tables)
    }

    /// The paper's robot (Table I): cylindrical head, two flagella 22 mm apart,
    /// counter-rotating at 20.94 rad/s.
    #[staticmethod]
    fn paper(py: Python<'_>) -> PyResult<Self> {
        Robot::from_tables(py, toml::Table::new())
    }

    /// The paper's layout with the `[flagella]` and `[spin]` shorthand tables.
    #[staticmethod]
    #[pyo3(signature = (flagella=None, spin=None, head=None))]
    fn pair(
        py: Python<'_>,
        flagella: Option<&Bound<'_, PyDict>>,
        spin: Option<&Bound<'_, PyDict>>,
        head: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut tables = toml::Table::new();
        insert_dict(&mut tables, "head", head)?;
        insert_dict(&mut tables, "flagella", flagella)?;
        insert_dict(&mut tables, "spin", spin)?;
        Robot::from_tables(py, tables)
    }

    /// Number of flagella.
    #[getter]
    fn count(&self) -> usize {
        self.count
    }

    /// The robot's configuration tables as a dict.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        table_to_dict(py, &self.tables)
    }

    /// The grand resistance matrix of the flagella held rigid at `phase` (rad, one per
    /// flagellum; default the initial phases) about `reference_point` (body frame, m).
    #[pyo3(signature = (phase=None, reference_point=None, model=None, fluid=None, discretization=None))]
    fn resistance<'py>(
        &self,
        py: Python<'py>,
        phase: Option<Vec<f64>>,
        reference_point: Option<[f64; 3]>,
        model: Option<&str>,
        fluid: Option<&Bound<'py, PyDict>>,
        discretization: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut tables = self.tables.clone();
        if let Some(m) = model {
            tables.insert("model".into(), toml::Value::String(m.into()));
        }
        insert_dict(&mut tables, "fluid", fluid)?;
        insert_dict(&mut tables, "discretization", discretization)?;
        let (_, problem, source) = build(py, &tables)?;
        resistance_of(py, &problem, phase, reference_point, &source)
    }

    fn __repr__(&self) -> String {
        format!("Robot({} flagella)", self.count)
    }
}

/// The resistance report of `problem`'s robot at `phase` about `reference_point`.
fn resistance_of<'py>(
    py: Python<'py>,
    problem: &flagella::config::RunProblem,
    phase: Option<Vec<f64>>,
    reference_point: Option<[f64; 3]>,
    source: &ConfigSource,
) -> PyResult<Bound<'py, PyDict>> {
    let simulation = problem.simulation();
    let phase = phase.unwrap_or_else(|| simulation.robot.initial_phases());
    let reference = Vec3::from(reference_point.unwrap_or_default());
    let report = py.detach(|| simulation.resistance_at(&phase, &reference));
    report_dict(py, &lift(py, report, Some(source))?)
}

/// A robot in a set-up: the sections of a run configuration besides the robot's.
#[pyclass(module = "flagella", frozen)]
pub struct Simulation {
    tables: toml::Table,
}

#[pymethods]
impl Simulation {
    /// `robot` (default the paper's) with the given sections (dicts with the TOML's keys;
    /// None: the defaults).
    #[new]
    #[pyo3(signature = (robot=None, *, setup=None, model=None, coupling=None, fluid=None,
        discretization=None, pivot=None, free=None, time=None, modes=None))]
    fn new(
        py: Python<'_>,
        robot: Option<&Robot>,
        setup: Option<&str>,
        model: Option<&str>,
        coupling: Option<&str>,
        fluid: Option<&Bound<'_, PyDict>>,
        discretization: Option<&Bound<'_, PyDict>>,
        pivot: Option<&Bound<'_, PyDict>>,
        free: Option<&Bound<'_, PyDict>>,
        time: Option<&Bound<'_, PyDict>>,
        modes: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut tables = robot.map(|r| r.tables.clone()).unwrap_or_default();
        for (key, word) in [("setup", setup), ("model", model), ("coupling", coupling)] {
            if let Some(w) = word {
                tables.insert(key.into(), toml::Value::String(w.into()));
            }
        }
        insert_dict(&mut tables, "fluid", fluid)?;
        insert_dict(&mut tables, "discretization", discretization)?;
        insert_dict(&mut tables, "pivot", pivot)?;
        insert_dict(&mut tables, "free", free)?;
        insert_dict(&mut tables, "time", time)?;
        insert_dict(&mut tables, "modes", modes)?;
        build(py, &tables)?;
        Ok(Simulation { tables })
    }

    /// The whole run configuration as a dict (`flagella.run(simulation.config)` is this
    /// simulation).
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        table_to_dict(py, &self.tables)
    }

    /// The configuration as TOML text (for `flagella run CONFIG.toml`).
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.tables).map_err(|e| PyTypeError::new_err(e.to_string()))
    }

    /// Runs the simulation for `duration` (s) in steps of `dt` (s) (default the `time`
    /// section's), writing its files into `out` if given.
    #[pyo3(signature = (duration=None, dt=None, out=None))]
    fn run(
        &self,
        py: Python<'_>,
        duration: Option<f64>,
        dt: Option<f64>,
        out: Option<PathBuf>,
    ) -> PyResult<RunResult> {
        let mut tables = self.tables.clone();
        let time = tables
            .entry("time")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let toml::Value::Table(time) = time {
            if let Some(d) = duration {
                time.insert("duration".into(), toml::Value::Float(d));
            }
            if let Some(d) = dt {
                time.insert("dt".into(), toml::Value::Float(d));
            }
        }
        let (config, problem, source) = build(py, &tables)?;
        run_problem(py, &config, &problem, out.as_deref(), Some(&source))
    }

    /// The locomotion modes of the robot (as `flagella.modes`).
    fn modes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (config, problem, source) = build(py, &self.tables)?;
        modes_of(py, &config, &problem, Some(&source))
    }

    /// The grand resistance matrix of the robot's flagella at `phase` with this
    /// simulation's model, fluid and discretisation (as `Robot.resistance`).
    #[pyo3(signature = (phase=None, reference_point=None))]
    fn resistance<'py>(
        &self,
        py: Python<'py>,
        phase: Option<Vec<f64>>,
        reference_point: Option<[f64; 3]>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (_, problem, source) = build(py, &self.tables)?;
        resistance_of(py, &problem, phase, reference_point, &source)
    }

    /// A pivot simulation to step from Python, the motors starting at `omega` (rad/s;
    /// default the motors' rates at t = 0); the step is the `time` section's `dt`.
    #[pyo3(signature = (omega=None))]
    fn stepper(&self, py: Python<'_>, omega: Option<Vec<f64>>) -> PyResult<PivotStepper> {
        let (_, problem, source) = build(py, &self.tables)?;
        let simulation = problem.simulation();
        let inner = py.detach(|| simulation.pivot_stepper(omega.as_deref()));
        Ok(PivotStepper {
            inner: lift(py, inner, Some(&source))?,
        })
    }

    fn __repr__(&self) -> String {
        let word = |k: &str, d: &str| {
            self.tables
                .get(k)
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_else(|| d.to_string())
        };
        format!(
            "Simulation(setup={:?}, model={:?}, coupling={:?})",
            word("setup", "pivot"),
            word("model", "rss"),
            word("coupling", "paper")
        )
    }
}

/// A pivot simulation stepped from Python.
#[pyclass(module = "flagella")]
pub struct PivotStepper {
    inner: flagella::dynamics::pivot_stepper::PivotStepper,
}

#[pymethods]
impl PivotStepper {
    /// One step of `dt` with the motors reaching `omega` (rad/s, one per flagellum) at its
    /// end and an external torque `torque` (N m, about y_B); returns the new sample.
    #[pyo3(signature = (omega, torque=0.0))]
    fn step<'py>(&mut self, py: Python<'py>, omega: Vec<f64>, torque: f64) -> PyResult<Bound<'py, PyDict>> {
        let inner = &mut self.inner;
        let result = py.detach(|| inner.step(&omega, torque).map(|_| ()));
        lift(py, result, None)?;
        self.sample(py)
    }

    /// The current sample: `time_s`, `pitch_rad`, `pitch_rate_rad_s`, `omega_rad_s`,
    /// `force_N` and `torque_N_m` (one row per flagellum, body frame, about the pivot),
    /// `torque_y_N_m`, `torque_approx_y_N_m`, `damping_N_m_s`.
    fn sample<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.sample();
        let rows = |v: &[Vec3]| -> Vec<Vec<f64>> { v.iter().map(|x| vec![x.x, x.y, x.z]).collect() };
        let d = PyDict::new(py);
        d.set_item("time_s", s.time)?;
        d.set_item("pitch_rad", s.beta)?;
        d.set_item("pitch_rate_rad_s", s.rate)?;
        d.set_item("omega_rad_s", PyArray1::from_slice(py, &s.omega))?;
        let matrix =
            |v: &[Vec3]| PyArray2::from_vec2(py, &rows(v)).map_err(|e| PyTypeError::new_err(e.to_string()));
        d.set_item("force_N", matrix(&s.force)?)?;
        d.set_item("torque_N_m", matrix(&s.torque)?)?;
        d.set_item("torque_y_N_m", s.torque_y)?;
        d.set_item("torque_approx_y_N_m", s.torque_approx_y)?;
        d.set_item("damping_N_m_s", s.damping)?;
        Ok(d)
    }

    /// Time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.sample().time
    }

    /// Pitch (rad).
    #[getter]
    fn pitch(&self) -> f64 {
        self.inner.sample().beta
    }

    /// Pitch rate (rad/s).
    #[getter]
    fn rate(&self) -> f64 {
        self.inner.sample().rate
    }

    /// The step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.model().time.dt
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps()
    }

    /// The righting stiffness `m g r_m` (N m): the torque that holds a pitch of 90 deg.
    #[getter]
    fn righting_stiffness(&self) -> f64 {
        self.inner.model().robot.head.righting_stiffness()
    }

    fn __repr__(&self) -> String {
        let s = self.inner.sample();
        format!(
            "PivotStepper(t={} s, pitch={} rad, steps={})",
            s.time,
            s.beta,
            self.inner.steps()
        )
    }
}
