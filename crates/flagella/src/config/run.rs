//! Configuration of a robot run (`flagella run`, `flagella modes`, `flagella control`).
//! Every section and key is optional: the defaults are the paper's robot (Table I) in the
//! pivot set-up, counter-rotating at 20.94 rad/s.

use super::hydro::{DiscretizationConfig, FluidConfig, ModelName};
use super::robot::{FlagellaConfig, FlagellumConfig, HeadConfig, SpinConfig};
use crate::body::{Robot, SpinSchedule};
use crate::dynamics::free::FreeSetup;
use crate::dynamics::integrator::{Integrator, TimeStepping};
use crate::dynamics::pivot::PivotSetup;
use crate::dynamics::Coupling;
use crate::hydro::HydroModel;
use crate::{FlagellaError, Result, Vec3};
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

/// Which experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SetupName {
    /// 1-DOF pitch about a pivot (the paper's steering joint).
    #[default]
    Pivot,
    /// 6-DOF free swimming.
    Free,
    /// The head held fixed (thrust and torque measurements).
    Clamped,
}

impl SetupName {
    /// The config word.
    pub fn name(self) -> &'static str {
        match self {
            SetupName::Pivot => "pivot",
            SetupName::Free => "free",
            SetupName::Clamped => "clamped",
        }
    }
}

/// `[time]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeConfig {
    /// Step (s). Default 0.01 (paper).
    pub dt: f64,
    /// Duration (s). Default 15.
    pub duration: f64,
    /// `"bdf2"` (default), `"implicit-euler"`, `"explicit-euler"`, `"overdamped"`.
    pub integrator: Integrator,
    /// Record every n-th step. Default 1.
    pub output_every: usize,
    /// Write a ParaView frame every n-th step (0: none). Default 2: with the default
    /// `dt = 0.01 s` and the paper's 20.94 rad/s (a 0.30 s spin period) 15 frames per
    /// period, so the animation turns the helices smoothly instead of strobing (aim for
    /// `vtk_every <= 2 pi / (12 |omega| dt)`, at least 12 frames per period).
    pub vtk_every: usize,
}

impl Default for TimeConfig {
    fn default() -> Self {
        TimeConfig {
            dt: 0.01,
            duration: 15.0,
            integrator: Integrator::Bdf2,
            output_every: 1,
            vtk_every: 2,
        }
    }
}

/// `[pivot]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct PivotConfig {
    /// Pivot point, body frame (m), in the x_B z_B plane. Default the COG.
    #[serde(deserialize_with = "super::arrays::exact")]
    pub point: [f64; 3],
    /// Initial pitch (rad). Default 0.
    pub initial_pitch: f64,
    /// Initial pitch rate (rad/s). Default 0.
    pub initial_rate: f64,
}

/// `[free]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct FreeConfig {
    /// Initial COG position, inertial (m).
    #[serde(deserialize_with = "super::arrays::exact")]
    pub position: [f64; 3],
    /// Initial pitch about y (rad), used when `orientation` is absent.
    pub initial_pitch: f64,
    /// Initial orientation as a quaternion `[w, x, y, z]` (normalised on use).
    #[serde(deserialize_with = "super::arrays::exact_option")]
    pub orientation: Option<[f64; 4]>,
}

/// `[modes]`: what `flagella modes` evaluates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ModesConfig {
    /// Sign patterns, one entry (+1, -1 or 0) per flagellum. Default: the paper's four for
    /// two flagella, every pattern for other counts (up to 10 flagella).
    pub patterns: Option<Vec<Vec<f64>>>,
    /// Spin magnitude (rad/s). Default: the largest |omega| of the motors.
    pub omega: Option<f64>,
    /// Phases per period of the averages. Default 32.
    pub samples: Option<usize>,
}

/// The whole run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// Hydrodynamic model.
    pub model: ModelName,
    /// `"paper"` (default) or `"coupled"`.
    pub coupling: Coupling,
    /// `"pivot"` (default), `"free"` or `"clamped"`.
    pub setup: SetupName,
    /// Fluid.
    pub fluid: FluidConfig,
    /// Discretisation.
    pub discretization: DiscretizationConfig,
    /// Head.
    pub head: HeadConfig,
    /// The paper's pair (shorthand; excludes `[[flagellum]]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flagella: Option<FlagellaConfig>,
    /// The pair's motors (shorthand; excludes `[[flagellum]]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spin: Option<SpinConfig>,
    /// One table per flagellum (excludes `[flagella]` and `[spin]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub flagellum: Vec<FlagellumConfig>,
    /// Time stepping.
    pub time: TimeConfig,
    /// Pivot set-up.
    pub pivot: PivotConfig,
    /// Free swimming set-up.
    pub free: FreeConfig,
    /// `flagella modes`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<ModesConfig>,
    /// A no-slip plane wall, inertial frame (docs/bodies.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<super::WallConfig>,
    /// Contact of elastic flagella with each other and with the head (docs/elastic.md).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<super::ContactConfig>,
}

pub use crate::dynamics::simulation::Setup;

/// What `flagella modes` evaluates, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesSpec {
    /// Sign patterns.
    pub patterns: Vec<Vec<f64>>,
    /// Magnitude (rad/s).
    pub omega: f64,
    /// Phases per period.
    pub samples: usize,
}

/// A validated run.
#[derive(Debug, Clone)]
pub struct RunProblem {
    /// Hydrodynamic model.
    pub model: HydroModel,
    /// Coupling.
    pub coupling: Coupling,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Density (kg/m^3).
    pub density: f64,
    /// Segment length (m).
    pub segment_length: f64,
    /// Robot (with its motors).
    pub robot: Robot,
    /// The motors' schedule (the robot's).
    pub spin: SpinSchedule,
    /// Time stepping.
    pub time: TimeStepping,
    /// ParaView cadence (steps; 0 none).
    pub vtk_every: usize,
    /// Set-up.
    pub setup: Setup,
    /// Elastic flagella (`[flagellum.elastic]`, one per flagellum), empty when rigid.
    pub elastic: Vec<crate::elastic::ElasticFlagellum>,
    /// A no-slip plane wall, inertial frame.
    pub wall: Option<crate::hydro::wall::Wall>,
    /// Rod-rod and rod-head contact (`[contact]`), `None` when off.
    pub contact: Option<crate::elastic::contact::ContactModel>,
}

impl RunConfig {
    /// Parses TOML.
    pub fn from_toml(source: &str) -> Result<Self> {
        super::from_toml_str(source)
    }

    /// The configuration as TOML (`config_used.toml`).
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| FlagellaError::parse(e.to_string()))
    }

    /// The robot described by `[head]` and the flagella.
    pub fn robot(&self) -> Result<Robot> {
        super::robot::robot(
            &self.head,
            self.flagella.as_ref(),
            self.spin.as_ref(),
            &self.flagellum,
        )
    }

    /// Whether the flagella are given by the `[flagella]` + `[spin]` shorthand (or the
    /// default pair).
    pub fn uses_pair_shorthand(&self) -> bool {
        self.flagellum.is_empty()
    }

    /// The same configuration with the defaults of the flagella written out: the shorthand
    /// sections (when no `[[flagellum]]` is given) with the default rates. Keys of the
    /// result can be addressed by dotted paths (sweeps).
    pub fn with_explicit_flagella(&self) -> RunConfig {
        let mut c = self.clone();
        if c.flagellum.is_empty() {
            c.flagella.get_or_insert_with(FlagellaConfig::default);
            let spin = c.spin.get_or_insert_with(SpinConfig::default);
            if spin.omega.is_none() && spin.table_time.is_none() && spin.table_omega.is_none() {
                spin.omega = Some(super::robot::DEFAULT_OMEGA);
            }
        }
        c
    }

    fn pivot_setup(&self) -> Result<PivotSetup> {
        let p = self.pivot.point;
        let point = Vec3::new(p[0], p[1], p[2]);
        crate::geometry::finite_point("pivot.point", &point)?;
        if p[1] != 0.0 {
            return Err(FlagellaError::invalid(
                "pivot.point",
                format!("{p:?}"),
                "y must be 0 (the pivot axis is y_B)",
            ));
        }
        crate::limits::require_angle("pivot.initial_pitch", self.pivot.initial_pitch)?;
        crate::limits::require_spin_rate("pivot.initial_rate", self.pivot.initial_rate)?;
        Ok(PivotSetup {
            pivot: point,
            initial_pitch: self.pivot.initial_pitch,
            initial_rate: self.pivot.initial_rate,
        })
    }

    fn free_setup(&self) -> Result<FreeSetup> {
        let p = self.free.position;
        let position = Vec3::new(p[0], p[1], p[2]);
        crate::geometry::finite_point("free.position", &position)?;
        let orientation = match self.free.orientation {
            Some(q) => {
                let quaternion = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
                if !q.iter().all(|c| c.is_finite() && c.abs() <= 1e6) || quaternion.norm() < 1e-12 {
                    return Err(FlagellaError::invalid(
                        "free.orientation",
                        format!("{q:?}"),
                        "must be a finite, non-zero quaternion [w, x, y, z]",
                    ));
                }
                UnitQuaternion::new_normalize(quaternion)
            }
            None => {
                crate::limits::require_angle("free.initial_pitch", self.free.initial_pitch)?;
                UnitQuaternion::from_axis_angle(&Vec3::y_axis(), self.free.initial_pitch)
            }
        };
        Ok(FreeSetup {
            position,
            orientation,
        })
    }

    /// What `flagella modes` evaluates for `robot` (the `[modes]` section, validated).
    pub fn modes_spec(&self, robot: &Robot) -> Result<ModesSpec> {
        let m = self.modes.clone().unwrap_or_default();
        let patterns = match m.patterns {
            Some(p) => {
                if p.is_empty() {
                    return Err(FlagellaError::invalid(
                        "modes.patterns",
                        "[]",
                        "list at least one sign pattern",
                    ));
                }
                for (i, pattern) in p.iter().enumerate() {
                    if pattern.len() != robot.count() {
                        return Err(FlagellaError::invalid(
                            format!("modes.patterns[{i}]"),
                            format!("{} entries", pattern.len()),
                            format!("needs one sign per flagellum ({})", robot.count()),
                        ));
                    }
                    if let Some(j) = pattern.iter().position(|s| ![-1.0, 0.0, 1.0].contains(s)) {
                        return Err(FlagellaError::invalid(
                            format!("modes.patterns[{i}][{j}]"),
                            pattern[j],
                            "signs are +1, -1 or 0 (at rest)",
                        ));
                    }
                }
                p
            }
            None => crate::dynamics::modes::all_patterns(robot.count())?,
        };
        let omega = match m.omega {
            Some(w) => {
                crate::error::require_positive("modes.omega", w)?;
                crate::limits::require_spin_rate("modes.omega", w)?
            }
            None => robot.spin_schedule().max_abs(),
        };
        let samples = m.samples.unwrap_or(32);
        if samples == 0 || samples > 4096 {
            return Err(FlagellaError::invalid(
                "modes.samples",
                samples,
                "must be in 1..=4096",
            ));
        }
        Ok(ModesSpec {
            patterns,
            omega,
            samples,
        })
    }

    /// An error about `flagellum[j].<key>` of the shorthand pair renamed `flagella.<key>`
    /// (the section the user wrote).
    fn shorthand_field(&self, e: FlagellaError) -> FlagellaError {
        match e {
            FlagellaError::Config(crate::error::ConfigError::InvalidParameter {
                field,
                value,
                allowed,
            }) if self.uses_pair_shorthand() && field.starts_with("flagellum[") => {
                let key = field.split_once("].").map_or("", |(_, k)| k);
                FlagellaError::invalid(format!("flagella.{key}"), value, allowed)
            }
            other => other,
        }
    }

    /// Validates everything.
    pub fn build(&self) -> Result<RunProblem> {
        self.fluid.validate()?;
        self.discretization.validate()?;
        let robot = self.robot()?;
        // Discretise once to check the segment length against every flagellum (errors of
        // the shorthand pair named by its own section).
        robot
            .flagella_at(&robot.initial_phases(), self.discretization.segment_length)
            .map_err(|e| self.shorthand_field(e))?;
        let time = TimeStepping {
            dt: self.time.dt,
            duration: self.time.duration,
            integrator: self.time.integrator,
            output_every: self.time.output_every,
        };
        time.validate()?;
        let setup = match self.setup {
            SetupName::Pivot => Setup::Pivot(self.pivot_setup()?),
            SetupName::Free => Setup::Free(self.free_setup()?),
            SetupName::Clamped => Setup::Clamped,
        };
        let elastic = super::elastic::elastic_flagella(&self.flagellum)?;
        let contact = match &self.contact {
            Some(c) => c.model(&elastic)?,
            None => None,
        };
        let model = self.discretization.model(self.model)?;
        let wall = self.wall.as_ref().map(|w| w.wall()).transpose()?;
        if robot.head.is_surface() || wall.is_some() {
            crate::dynamics::loads::scene::scene_options(&model)?;
            super::run_wall::check_clearance(
                &robot,
                &setup,
                wall.as_ref(),
                self.discretization.segment_length,
            )?;
        }
        Ok(RunProblem {
            model,
            wall,
            coupling: self.coupling,
            viscosity: self.fluid.viscosity,
            density: self.fluid.density,
            segment_length: self.discretization.segment_length,
            spin: robot.spin_schedule(),
            robot,
            time,
            vtk_every: self.time.vtk_every,
            setup,
            elastic,
            contact,
        })
    }
}

impl RunProblem {
    /// The simulation this run describes.
    pub fn simulation(&self) -> crate::dynamics::simulation::Simulation {
        crate::dynamics::simulation::Simulation {
            robot: self.robot.clone(),
            model: self.model,
            viscosity: self.viscosity,
            density: self.density,
            segment_length: self.segment_length,
            coupling: self.coupling,
            setup: self.setup.clone(),
            spin: self.spin.clone(),
            time: self.time,
            frame_every: self.vtk_every,
            elastic: self.elastic.clone(),
            wall: self.wall,
            contact: self.contact,
        }
    }
}
