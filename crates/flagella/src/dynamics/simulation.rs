//! One place that builds and runs a simulation: robot + fluid + discretisation + set-up
//! (pivot, free or clamped) + time stepping -> samples, snapshots and a summary.
//!
//! [`Simulation::run`] picks the fastest exact load provider ([`provider_for`]: a spectral
//! table along the phase line when the motors keep one sign pattern, the direct solve
//! otherwise), integrates the set-up's equations with its own `advance` step and computes
//! the summary ([`super::summary`]). Front ends (the CLI, Python) only write what it returns.

use super::clamped::{ClampedModel, ClampedRun};
use super::free::{FreeModel, FreeRun, FreeSetup};
use super::integrator::TimeStepping;
use super::loads::{provider_for, DirectLoads, LoadProvider, LoadRequest};
use super::modes::ModesReport;
use super::pivot::{PivotModel, PivotRun, PivotSetup};
use super::pivot_stepper::PivotStepper;
use super::resources::ResourceEstimate;
use super::summary::{self, ClampedSummary, FreeSummary, PivotSummary, RunInfo};
use super::{Coupling, ReynoldsNumbers};
use crate::body::{Robot, SpinSchedule};
use crate::elastic::ElasticFlagellum;
use crate::hydro::{HydroModel, ResistanceReport, RssOptions};
use crate::{Result, Vec3};

/// Samples of the phase table (spectral interpolation: 64 reproduce the direct solve to
/// rounding for the paper's robot, tests/fast_paths.rs).
pub const PHASE_TABLE_SAMPLES: usize = 64;

/// The experiment set-up.
#[derive(Debug, Clone, PartialEq)]
pub enum Setup {
    /// 1-DOF pitch about a pivot (the paper's steering joint).
    Pivot(PivotSetup),
    /// 6-DOF free swimming.
    Free(FreeSetup),
    /// The head held fixed.
    Clamped,
}

impl Setup {
    /// The config word.
    pub fn name(&self) -> &'static str {
        match self {
            Setup::Pivot(_) => "pivot",
            Setup::Free(_) => "free",
            Setup::Clamped => "clamped",
        }
    }
}

/// A complete simulation description.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The robot (its motors drive the run unless `spin` is changed).
    pub robot: Robot,
    /// Hydrodynamic model.
    pub model: HydroModel,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Fluid density (kg/m^3), for the Reynolds numbers only.
    pub density: f64,
    /// Segment length of the discretisation (m).
    pub segment_length: f64,
    /// Coupling of hydrodynamics and body motion.
    pub coupling: Coupling,
    /// Set-up.
    pub setup: Setup,
    /// Motor schedule.
    pub spin: SpinSchedule,
    /// Time stepping.
    pub time: TimeStepping,
    /// A ParaView snapshot every this many steps (0: none).
    pub frame_every: usize,
    /// Elastic flagella: one description per flagellum (`[flagellum.elastic]`), or empty for
    /// rigid flagella (docs/elastic.md).
    pub elastic: Vec<ElasticFlagellum>,
    /// A no-slip plane wall, inertial frame (`[wall]`; docs/bodies.md).
    pub wall: Option<crate::hydro::wall::Wall>,
    /// Rod-rod contact of elastic flagella (`[contact]`; docs/elastic.md), `None`: off.
    pub contact: Option<crate::elastic::contact::ContactModel>,
}

/// What a run produced.
// One value per run, moved a handful of times: boxing the larger summaries would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum SimulationRun {
    /// A pivot run.
    Pivot {
        /// Samples and snapshots.
        run: PivotRun,
        /// Summary.
        summary: PivotSummary,
    },
    /// A free-swimming run.
    Free {
        /// Samples and snapshots.
        run: FreeRun,
        /// Summary.
        summary: FreeSummary,
    },
    /// A clamped run.
    Clamped {
        /// Samples and snapshots.
        run: ClampedRun,
        /// Summary.
        summary: ClampedSummary,
    },
}

impl SimulationRun {
    /// The snapshots.
    pub fn frames(&self) -> &[super::frame::Frame] {
        match self {
            SimulationRun::Pivot { run, .. } => &run.frames,
            SimulationRun::Free { run, .. } => &run.frames,
            SimulationRun::Clamped { run, .. } => &run.frames,
        }
    }

    /// The time series (`timeseries.csv`).
    pub fn timeseries(&self) -> crate::io::Table {
        match self {
            SimulationRun::Pivot { run, .. } => crate::io::timeseries::pivot(run),
            SimulationRun::Free { run, .. } => crate::io::timeseries::free(run),
            SimulationRun::Clamped { run, .. } => crate::io::timeseries::clamped(run),
        }
    }

    /// Refuses a run whose summary or time series holds a non-finite number.
    pub fn check_finite(&self) -> Result<()> {
        match self {
            SimulationRun::Pivot { summary, .. } => crate::io::finite::check("the summary", summary)?,
            SimulationRun::Free { summary, .. } => crate::io::finite::check("the summary", summary)?,
            SimulationRun::Clamped { summary, .. } => crate::io::finite::check("the summary", summary)?,
        }
        crate::io::finite::check_table("the time series", &self.timeseries())
    }

    /// The summary as JSON.
    pub fn summary_json(&self) -> serde_json::Value {
        let value = match self {
            SimulationRun::Pivot { summary, .. } => serde_json::to_value(summary),
            SimulationRun::Free { summary, .. } => serde_json::to_value(summary),
            SimulationRun::Clamped { summary, .. } => serde_json::to_value(summary),
        };
        value.unwrap_or(serde_json::Value::Null)
    }
}

impl Simulation {
    /// `robot` on the pivot at its COG in glycerin (viscosity 1 Pa s, density 1260 kg/m^3),
    /// RSS with the paper's regularization and 5 mm segments, the paper coupling, its own
    /// motors, 15 s in steps of 10 ms (BDF2), no snapshots.
    pub fn new(robot: Robot) -> Self {
        let spin = robot.spin_schedule();
        Simulation {
            robot,
            model: HydroModel::Rss(RssOptions::default()),
            viscosity: 1.0,
            density: 1260.0,
            segment_length: 5e-3,
            coupling: Coupling::Paper,
            setup: Setup::Pivot(PivotSetup::default()),
            spin,
            time: TimeStepping::bdf2(0.01, 15.0, 1),
            frame_every: 0,
            elastic: Vec::new(),
            wall: None,
            contact: None,
        }
    }

    /// The same simulation with another set-up.
    pub fn with_setup(mut self, setup: Setup) -> Self {
        self.setup = setup;
        self
    }

    /// The same simulation with another duration and step (s).
    pub fn with_time(mut self, duration: f64, dt: f64) -> Self {
        self.time.duration = duration;
        self.time.dt = dt;
        self
    }

    /// The pivot model of this simulation at `setup`.
    pub fn pivot_model(&self, setup: &PivotSetup) -> PivotModel {
        PivotModel {
            robot: self.robot.clone(),
            coupling: self.coupling,
            viscosity: self.viscosity,
            setup: setup.clone(),
            spin: self.spin.clone(),
            time: self.time,
        }
    }

    /// The free-swimming model of this simulation at `setup`.
    pub fn free_model(&self, setup: &FreeSetup) -> FreeModel {
        FreeModel {
            robot: self.robot.clone(),
            coupling: self.coupling,
            viscosity: self.viscosity,
            setup: setup.clone(),
            spin: self.spin.clone(),
            time: self.time,
        }
    }

    /// The direct load provider for `request`.
    pub fn direct_loads(&self, request: LoadRequest) -> DirectLoads {
        DirectLoads::new(
            self.robot.clone(),
            self.model,
            self.viscosity,
            self.segment_length,
            request,
        )
        .with_wall(self.wall)
    }

    /// The fastest exact load provider of this simulation's motor schedule for `request`.
    pub fn loads(&self, request: LoadRequest) -> Result<Box<dyn LoadProvider>> {
        provider_for(self.direct_loads(request), &self.spin, PHASE_TABLE_SAMPLES)
    }

    /// The locomotion modes of the sign `patterns` at magnitude `omega` (rad/s), averaged
    /// over `samples` phases per period, with the direct loads of the free swimmer at its
    /// default set-up ([`super::modes::modes`]), round-off below
    /// [`super::modes::ROUND_OFF_RELATIVE`] of each quantity's largest component reported as 0.
    pub fn modes(&self, omega: f64, patterns: &[Vec<f64>], samples: usize) -> Result<ModesReport> {
        let model = self.free_model(&FreeSetup::default());
        let mut loads = self.direct_loads(model.load_request());
        let mut modes = super::modes::modes(&model, &mut loads, omega, patterns, samples)?;
        super::modes::clean_round_off(&mut modes);
        Ok(ModesReport {
            model: self.model.name(),
            coupling: self.coupling.name(),
            omega_rad_s: omega,
            frame: super::modes::MODES_FRAME,
            modes,
        })
    }

    /// A pivot simulation stepped by the caller ([`PivotStepper`]) with the motors starting at
    /// `omega` (rad/s; the motors' rates at `t = 0` when `None`); the set-up must be the pivot.
    pub fn pivot_stepper(&self, omega: Option<&[f64]>) -> Result<PivotStepper> {
        let Setup::Pivot(setup) = &self.setup else {
            return Err(crate::FlagellaError::invalid(
                "setup",
                self.setup.name(),
                "stepping is offered for setup = \"pivot\"",
            ));
        };
        let model = self.pivot_model(setup);
        let loads = self.direct_loads(model.load_request());
        let initial = omega.map_or_else(|| self.spin.omega(0.0), <[f64]>::to_vec);
        PivotStepper::new(model, loads, &initial)
    }

    /// The grand resistance matrix of the robot's flagella held rigid at `phases` (rad, one
    /// per flagellum), about `reference` (body frame, m), with this simulation's model,
    /// viscosity and segment length.
    pub fn resistance_at(&self, phases: &[f64], reference: &Vec3) -> Result<ResistanceReport> {
        if phases.len() != self.robot.count() {
            return Err(crate::FlagellaError::invalid(
                "phase",
                format!("{} phases", phases.len()),
                format!("give one phase (rad) per flagellum ({})", self.robot.count()),
            ));
        }
        for (j, p) in phases.iter().enumerate() {
            crate::limits::require_angle(&format!("phase[{j}]"), *p)?;
        }
        crate::limits::require_point("reference_point", reference)?;
        self.robot.validate()?;
        let filaments = self.robot.flagella_at(phases, self.segment_length)?;
        ResistanceReport::compute(&self.model, &filaments, self.viscosity, reference)
    }

    /// Reynolds numbers of the run (largest spin rate, helix and filament radius).
    pub fn reynolds(&self) -> ReynoldsNumbers {
        let (helix, filament) = self.robot.flagella.iter().fold((0.0f64, 0.0f64), |(h, f), fl| {
            (h.max(fl.design.helix_radius), f.max(fl.design.filament_radius))
        });
        ReynoldsNumbers::new(self.density, self.spin.max_abs(), helix, filament, self.viscosity)
    }

    fn info(&self) -> RunInfo {
        RunInfo::new(
            self.setup.name(),
            &self.model,
            self.coupling,
            &self.time,
            self.robot.count(),
        )
    }

    /// The run's info with the time its load provider spent in hydrodynamics.
    fn info_after(&self, loads: &dyn LoadProvider) -> RunInfo {
        RunInfo {
            timing_s: loads.hydro_timing(),
            ..self.info()
        }
    }

    /// The estimated cost of the run ([`ResourceEstimate`]).
    pub fn estimate(&self) -> Result<ResourceEstimate> {
        ResourceEstimate::new(&self.robot, self.segment_length, &self.time, self.frame_every)
    }

    /// Runs the simulation; `progress(step, total)` after every step. Refuses first a run
    /// beyond the resource limits ([`ResourceEstimate::check`]), and at the end one whose
    /// outputs are not all finite ([`SimulationRun::check_finite`]).
    pub fn run(&self, progress: &mut dyn FnMut(usize, usize)) -> Result<SimulationRun> {
        self.estimate()?.check()?;
        let run = self.run_unchecked(progress)?;
        run.check_finite()?;
        Ok(run)
    }

    /// The elastic model of this simulation ([`super::elastic::ElasticModel`]).
    pub fn elastic_model(&self) -> super::elastic::ElasticModel {
        super::elastic::ElasticModel {
            robot: self.robot.clone(),
            elastic: self.elastic.clone(),
            model: self.model,
            viscosity: self.viscosity,
            segment_length: self.segment_length,
            spin: self.spin.clone(),
            time: self.time,
            contact: self.contact,
        }
    }

    /// The helix diameter `2 R` of flagellum 1 (m): the tip separation below which two
    /// flagella count as bundled.
    fn helix_diameter(&self) -> f64 {
        self.robot
            .flagella
            .first()
            .map_or(0.0, |f| 2.0 * f.design.helix_radius)
    }

    /// Runs a simulation with elastic flagella.
    fn run_elastic(&self, progress: &mut dyn FnMut(usize, usize)) -> Result<SimulationRun> {
        match &self.setup {
            Setup::Clamped => {
                let model = self.elastic_model();
                let run = model.simulate_clamped(self.frame_every, progress)?;
                let mut summary = summary::clamped_summary(self.info(), &run, self.reynolds());
                let samples = run.samples.iter().map(|s| (s.time, s.min_gap, s.tips.as_slice()));
                (summary.rods.min_gap, summary.rods.bundled) =
                    summary::rod_pair_summary(samples, self.helix_diameter());
                Ok(SimulationRun::Clamped { run, summary })
            }
            Setup::Pivot(setup) => {
                let model = super::elastic_pivot::ElasticPivot {
                    elastic: self.elastic_model(),
                    pivot: self.pivot_model(setup),
                };
                let run = model.simulate(self.frame_every, progress)?;
                // The analytic steady state and the period averages of the summary are those
                // of rigid flagella of the same geometry in the elastic pivot's own model, the
                // coupled one (head-only drag, the flagella resisting the pitch with their own
                // drag: its steady state is the mobility-weighted balance, whatever `coupling`
                // says); the simulated values replace the averages of the loads.
                let rigid = PivotModel {
                    coupling: Coupling::Coupled,
                    ..model.pivot.clone()
                };
                let mut direct = self.direct_loads(rigid.load_request());
                let mut summary =
                    summary::pivot_summary(self.info(), &rigid, &mut direct, &run, self.reynolds())?;
                summary::elastic_pivot_averages(&mut summary, &rigid, &run);
                let samples = run.samples.iter().map(|s| (s.time, s.min_gap, s.tips.as_slice()));
                (summary.rods.min_gap, summary.rods.bundled) =
                    summary::rod_pair_summary(samples, self.helix_diameter());
                Ok(SimulationRun::Pivot { run, summary })
            }
            Setup::Free(setup) => {
                let model = super::elastic_free::ElasticFree {
                    elastic: self.elastic_model(),
                    free: self.free_model(setup),
                };
                let run = model.simulate(self.frame_every, progress)?;
                let mut summary = summary::free_summary(self.info(), &model.free, &run, self.reynolds());
                let samples = run.samples.iter().map(|s| (s.time, s.min_gap, s.tips.as_slice()));
                (summary.rods.min_gap, summary.rods.bundled) =
                    summary::rod_pair_summary(samples, self.helix_diameter());
                Ok(SimulationRun::Free { run, summary })
            }
        }
    }

    fn run_unchecked(&self, progress: &mut dyn FnMut(usize, usize)) -> Result<SimulationRun> {
        if !self.elastic.is_empty() {
            return self.run_elastic(progress);
        }
        match &self.setup {
            Setup::Pivot(setup) => {
                let model = self.pivot_model(setup);
                model.validate()?;
                let mut loads = self.loads(model.load_request())?;
                let run = model.simulate(loads.as_mut(), self.frame_every, progress)?;
                let mut direct = self.direct_loads(model.load_request());
                let info = self.info_after(loads.as_ref());
                let summary = summary::pivot_summary(info, &model, &mut direct, &run, self.reynolds())?;
                Ok(SimulationRun::Pivot { run, summary })
            }
            Setup::Free(setup) => {
                let model = self.free_model(setup);
                model.validate()?;
                let mut loads = self.loads(model.load_request())?;
                let run = model.simulate(loads.as_mut(), self.frame_every, progress)?;
                let summary =
                    summary::free_summary(self.info_after(loads.as_ref()), &model, &run, self.reynolds());
                Ok(SimulationRun::Free { run, summary })
            }
            Setup::Clamped => {
                let model = ClampedModel {
                    robot: self.robot.clone(),
                    spin: self.spin.clone(),
                    time: self.time,
                };
                let mut loads = self.loads(model.load_request())?;
                let run = model.simulate(loads.as_mut(), self.frame_every, progress)?;
                let summary =
                    summary::clamped_summary(self.info_after(loads.as_ref()), &run, self.reynolds());
                Ok(SimulationRun::Clamped { run, summary })
            }
        }
    }
}
