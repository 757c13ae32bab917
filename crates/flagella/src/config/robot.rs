//! Configuration of a robot run (`flagella run`, `flagella modes`, `flagella control`).
//! Every section and key is optional: the defaults are the paper's robot (Table I) in the
//! pivot set-up, counter-rotating at 20.94 rad/s.

use super::hydro::{DiscretizationConfig, FluidConfig, ModelName};
use crate::body::{FlagellumDesign, Head, Robot, SpinInterpolation, SpinSchedule};
use crate::dynamics::free::FreeSetup;
use crate::dynamics::integrator::Integrator;
use crate::dynamics::pivot::{PivotSetup, TimeStepping};
use crate::dynamics::Coupling;
use crate::geometry::Handedness;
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
}

/// `[head]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadConfig {
    /// Radius r_h (m). Default 0.025.
    pub radius: f64,
    /// Height h (m). Default 0.043.
    pub height: f64,
    /// Mass m (kg). Default 0.1.
    pub mass: f64,
    /// COM offset r_m below the COG (m). Default 0.002.
    pub com_offset: f64,
    /// Paper coupling's translational drag coefficient C_t. Default 4.
    pub c_t: f64,
    /// Paper coupling's rotational drag coefficient C_r. Default 2.3.
    pub c_r: f64,
    /// Coupled model's head-only C_t; default: the sphere of equal volume.
    pub c_t_coupled: Option<f64>,
    /// Coupled model's head-only C_r; default: the sphere of equal volume.
    pub c_r_coupled: Option<f64>,
    /// Gravity g (m/s^2). Default 9.8.
    pub gravity: f64,
    /// Moments of inertia about the body axes (kg m^2); default: a solid cylinder.
    pub inertia: Option<[f64; 3]>,
}

impl Default for HeadConfig {
    fn default() -> Self {
        let h = Head::paper();
        HeadConfig {
            radius: h.radius,
            height: h.height,
            mass: h.mass,
            com_offset: h.com_offset,
            c_t: h.c_t,
            c_r: h.c_r,
            c_t_coupled: None,
            c_r_coupled: None,
            gravity: h.gravity,
            inertia: None,
        }
    }
}

/// `[flagella]`: both flagella share the geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlagellaConfig {
    /// Helix radius R (m). Default 0.00636.
    pub helix_radius: f64,
    /// Pitch lambda (m). Default 0.0318.
    pub pitch: f64,
    /// Axial length l (m). Default 0.0954.
    pub axial_length: f64,
    /// Filament radius r0 (m). Default 0.00158.
    pub filament_radius: f64,
    /// Handedness. Default right.
    pub handedness: Handedness,
    /// Axis spacing d (m). Default 0.022.
    pub spacing: f64,
    /// Shaft from the head face to the helix (m). Default 0.005.
    pub shaft_length: f64,
    /// Initial phases (rad). Default [0, 0].
    pub phase: [f64; 2],
}

impl Default for FlagellaConfig {
    fn default() -> Self {
        let r = Robot::paper();
        FlagellaConfig {
            helix_radius: r.flagellum.helix_radius,
            pitch: r.flagellum.pitch,
            axial_length: r.flagellum.axial_length,
            filament_radius: r.flagellum.filament_radius,
            handedness: r.flagellum.handedness,
            spacing: r.spacing,
            shaft_length: r.flagellum.shaft_length,
            phase: r.initial_phase,
        }
    }
}

/// `[spin]`: constant `omega`, or a table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpinConfig {
    /// Constant rates of flagellum 1 and 2 (rad/s), positive = counter-clockwise seen from
    /// the head. Default [20.94, -20.94] (counter-rotation, 200 rpm).
    pub omega: Option<[f64; 2]>,
    /// Table times (s), strictly increasing from 0.
    pub table_time: Option<Vec<f64>>,
    /// Table rows `[omega_1, omega_2]` (rad/s).
    pub table_omega: Option<Vec<[f64; 2]>>,
    /// `"step"` (default) or `"linear"`.
    pub interpolation: SpinInterpolation,
}

impl Default for SpinConfig {
    fn default() -> Self {
        SpinConfig {
            omega: None,
            table_time: None,
            table_omega: None,
            interpolation: SpinInterpolation::Step,
        }
    }
}

impl SpinConfig {
    /// The schedule.
    pub fn schedule(&self) -> Result<SpinSchedule> {
        let schedule = match (&self.omega, &self.table_time, &self.table_omega) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(FlagellaError::invalid(
                    "spin.omega",
                    "both set",
                    "give either a constant `omega` or `table_time` with `table_omega`, not both",
                ))
            }
            (Some(w), None, None) => SpinSchedule::Constant(*w),
            (None, Some(t), Some(w)) => SpinSchedule::Table {
                times: t.clone(),
                omegas: w.clone(),
                interpolation: self.interpolation,
            },
            (None, Some(_), None) | (None, None, Some(_)) => {
                return Err(FlagellaError::invalid(
                    "spin.table_time",
                    "incomplete",
                    "a spin table needs both `table_time` and `table_omega`",
                ))
            }
            (None, None, None) => SpinSchedule::Constant([20.94, -20.94]),
        };
        schedule.validate()?;
        Ok(schedule)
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
    /// Write a ParaView frame every n-th step (0: none). Default 10.
    pub vtk_every: usize,
}

impl Default for TimeConfig {
    fn default() -> Self {
        TimeConfig {
            dt: 0.01,
            duration: 15.0,
            integrator: Integrator::Bdf2,
            output_every: 1,
            vtk_every: 10,
        }
    }
}

/// `[pivot]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PivotConfig {
    /// Pivot point, body frame (m), in the x_B z_B plane. Default the COG.
    pub point: [f64; 3],
    /// Initial pitch (rad). Default 0.
    pub initial_pitch: f64,
    /// Initial pitch rate (rad/s). Default 0.
    pub initial_rate: f64,
}

impl Default for PivotConfig {
    fn default() -> Self {
        PivotConfig {
            point: [0.0; 3],
            initial_pitch: 0.0,
            initial_rate: 0.0,
        }
    }
}

/// `[free]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct FreeConfig {
    /// Initial COG position, inertial (m).
    pub position: [f64; 3],
    /// Initial pitch about y (rad), used when `orientation` is absent.
    pub initial_pitch: f64,
    /// Initial orientation as a quaternion `[w, x, y, z]` (normalised on use).
    pub orientation: Option<[f64; 4]>,
}

/// The whole run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// Hydrodynamic model.
    pub model: ModelName,
    /// `"paper"` (default) or `"coupled"`.
    pub coupling: Coupling,
    /// `"pivot"` (default) or `"free"`.
    pub setup: SetupName,
    /// Fluid.
    pub fluid: FluidConfig,
    /// Discretisation.
    pub discretization: DiscretizationConfig,
    /// Head.
    pub head: HeadConfig,
    /// Flagella.
    pub flagella: FlagellaConfig,
    /// Spin rates.
    pub spin: SpinConfig,
    /// Time stepping.
    pub time: TimeConfig,
    /// Pivot set-up.
    pub pivot: PivotConfig,
    /// Free swimming set-up.
    pub free: FreeConfig,
}

/// The experiment set-up, validated.
#[derive(Debug, Clone, PartialEq)]
pub enum Setup {
    /// Pivot.
    Pivot(PivotSetup),
    /// Free swimming.
    Free(FreeSetup),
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
    /// Robot.
    pub robot: Robot,
    /// Spin schedule.
    pub spin: SpinSchedule,
    /// Time stepping.
    pub time: TimeStepping,
    /// ParaView cadence (steps; 0 none).
    pub vtk_every: usize,
    /// Set-up.
    pub setup: Setup,
}

impl RunConfig {
    /// Parses TOML.
    pub fn from_toml(source: &str) -> Result<Self> {
        super::from_toml_str(source)
    }

    /// The robot described by `[head]` and `[flagella]`.
    pub fn robot(&self) -> Result<Robot> {
        let h = &self.head;
        let mut head = Head::new(h.radius, h.height, h.mass, h.com_offset, h.c_t, h.c_r, h.gravity);
        if let Some(c) = h.c_t_coupled {
            head.c_t_coupled = c;
        }
        if let Some(c) = h.c_r_coupled {
            head.c_r_coupled = c;
        }
        if let Some(i) = h.inertia {
            head.inertia = i;
        }
        let f = &self.flagella;
        let robot = Robot {
            head,
            flagellum: FlagellumDesign {
                helix_radius: f.helix_radius,
                pitch: f.pitch,
                axial_length: f.axial_length,
                filament_radius: f.filament_radius,
                handedness: f.handedness,
                shaft_length: f.shaft_length,
            },
            spacing: f.spacing,
            initial_phase: f.phase,
        };
        robot.validate()?;
        Ok(robot)
    }

    /// Validates everything.
    pub fn build(&self) -> Result<RunProblem> {
        self.fluid.validate()?;
        self.discretization.validate()?;
        let robot = self.robot()?;
        // Discretise once to check the segment length against the flagellum.
        robot.flagella_at(robot.initial_phase, self.discretization.segment_length)?;
        let time = TimeStepping {
            dt: self.time.dt,
            duration: self.time.duration,
            integrator: self.time.integrator,
            output_every: self.time.output_every,
        };
        time.validate()?;
        let setup = match self.setup {
            SetupName::Pivot => {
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
                crate::error::require_finite("pivot.initial_pitch", self.pivot.initial_pitch)?;
                crate::error::require_finite("pivot.initial_rate", self.pivot.initial_rate)?;
                Setup::Pivot(PivotSetup {
                    pivot: point,
                    initial_pitch: self.pivot.initial_pitch,
                    initial_rate: self.pivot.initial_rate,
                })
            }
            SetupName::Free => {
                let p = self.free.position;
                let position = Vec3::new(p[0], p[1], p[2]);
                crate::geometry::finite_point("free.position", &position)?;
                let orientation = match self.free.orientation {
                    Some(q) => {
                        let quaternion = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
                        if !q.iter().all(|c| c.is_finite()) || quaternion.norm() == 0.0 {
                            return Err(FlagellaError::invalid(
                                "free.orientation",
                                format!("{q:?}"),
                                "must be a finite, non-zero quaternion [w, x, y, z]",
                            ));
                        }
                        UnitQuaternion::new_normalize(quaternion)
                    }
                    None => {
                        crate::error::require_finite("free.initial_pitch", self.free.initial_pitch)?;
                        UnitQuaternion::from_axis_angle(&Vec3::y_axis(), self.free.initial_pitch)
                    }
                };
                Setup::Free(FreeSetup {
                    position,
                    orientation,
                })
            }
        };
        Ok(RunProblem {
            model: self.discretization.model(self.model)?,
            coupling: self.coupling,
            viscosity: self.fluid.viscosity,
            density: self.fluid.density,
            segment_length: self.discretization.segment_length,
            robot,
            spin: self.spin.schedule()?,
            time,
            vtk_every: self.time.vtk_every,
            setup,
        })
    }
}

impl RunProblem {
    /// The pivot model of this run with the given set-up and spin schedule.
    pub fn pivot_model(&self, setup: &PivotSetup, spin: SpinSchedule) -> crate::dynamics::pivot::PivotModel {
        crate::dynamics::pivot::PivotModel {
            robot: self.robot.clone(),
            coupling: self.coupling,
            viscosity: self.viscosity,
            setup: setup.clone(),
            spin,
            time: self.time,
        }
    }

    /// The free-swimming model of this run with the given set-up and spin schedule.
    pub fn free_model(&self, setup: &FreeSetup, spin: SpinSchedule) -> crate::dynamics::free::FreeModel {
        crate::dynamics::free::FreeModel {
            robot: self.robot.clone(),
            coupling: self.coupling,
            viscosity: self.viscosity,
            setup: setup.clone(),
            spin,
            time: self.time,
        }
    }

    /// The direct (solve at every call) load provider of this run's robot and model.
    pub fn direct_loads(
        &self,
        request: crate::dynamics::loads::LoadRequest,
    ) -> crate::dynamics::loads::DirectLoads {
        crate::dynamics::loads::DirectLoads::new(
            self.robot.clone(),
            self.model,
            self.viscosity,
            self.segment_length,
            request,
        )
    }
}
