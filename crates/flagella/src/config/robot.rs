//! Configuration of the robot: `[head]` ([`HeadConfig`]), and the flagella either as the paper's pair
//! (`[flagella]` + `[spin]`, the shorthand) or as one `[[flagellum]]` table per flagellum.
//! Without either, the robot is the paper's (Table I), counter-rotating at 20.94 rad/s.

use super::elastic::{ElasticConfig, FlagellumShapeName};
use crate::body::{Flagellum, FlagellumDesign, Head, Motor, MotorFields, Robot, SpinInterpolation};
use crate::error::ConfigError;
use crate::geometry::Handedness;
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};

pub use super::head::{HeadConfig, HeadShapeName};

/// `[flagella]`: the paper's pair, both flagella sharing the geometry (the shorthand).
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
    #[serde(deserialize_with = "super::arrays::exact")]
    pub phase: [f64; 2],
}

impl Default for FlagellaConfig {
    fn default() -> Self {
        let d = FlagellumDesign::paper();
        FlagellaConfig {
            helix_radius: d.helix_radius,
            pitch: d.pitch,
            axial_length: d.axial_length,
            filament_radius: d.filament_radius,
            handedness: d.handedness,
            spacing: 22e-3,
            shaft_length: d.shaft_length,
            phase: [0.0, 0.0],
        }
    }
}

/// The [`FlagellumDesign`] of a table holding the six geometry keys under their own names
/// (the `[flagella]` pair shorthand and a `[[flagellum]]` table).
macro_rules! design_of {
    ($table:expr) => {
        FlagellumDesign {
            helix_radius: $table.helix_radius,
            pitch: $table.pitch,
            axial_length: $table.axial_length,
            filament_radius: $table.filament_radius,
            handedness: $table.handedness,
            shaft_length: $table.shaft_length,
        }
    };
}

impl FlagellaConfig {
    /// The shared geometry.
    pub fn design(&self) -> FlagellumDesign {
        design_of!(self)
    }

    /// The pair on `head` with `motors`, checked with the shorthand's key names.
    pub fn robot(&self, head: Head, motors: [Motor; 2]) -> Result<Robot> {
        let design = self.design();
        design.validate("flagella")?;
        crate::limits::require_length("flagella.spacing", self.spacing)?;
        for (i, p) in self.phase.iter().enumerate() {
            crate::limits::require_angle(&format!("flagella.phase[{i}]"), *p)?;
        }
        let min_spacing = 2.0 * self.helix_radius + self.filament_radius;
        if self.spacing <= min_spacing {
            return Err(FlagellaError::invalid(
                "flagella.spacing",
                self.spacing,
                format!(
                    "must exceed 2 helix_radius + filament_radius = {min_spacing:.4e} m, or the two \
                     flagella overlap"
                ),
            ));
        }
        Ok(Robot::pair(head, &design, self.spacing, self.phase, motors))
    }
}

/// `[spin]`: the pair's motors, constant `omega` or a table (the shorthand).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SpinConfig {
    /// Constant rates of flagellum 1 and 2 (rad/s), positive = counter-clockwise seen from
    /// the head. Default [20.94, -20.94] (counter-rotation, 200 rpm).
    #[serde(deserialize_with = "super::arrays::exact_option")]
    pub omega: Option<[f64; 2]>,
    /// Table times (s), strictly increasing from 0.
    pub table_time: Option<Vec<f64>>,
    /// Table rows `[omega_1, omega_2]` (rad/s).
    #[serde(deserialize_with = "super::arrays::exact_rows_option")]
    pub table_omega: Option<Vec<[f64; 2]>>,
    /// `"step"` (default) or `"linear"`.
    pub interpolation: SpinInterpolation,
}

/// The paper's counter-rotation (rad/s): 200 rpm.
pub const DEFAULT_OMEGA: [f64; 2] = [20.94, -20.94];

impl SpinConfig {
    /// The two motors, checked with the `spin.*` key names.
    pub fn motors(&self) -> Result<[Motor; 2]> {
        let motors = match (&self.omega, &self.table_time, &self.table_omega) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(FlagellaError::invalid(
                    "spin.omega",
                    "both set",
                    "give either a constant `omega` or `table_time` with `table_omega`, not both",
                ))
            }
            (Some(w), None, None) => [Motor::Constant(w[0]), Motor::Constant(w[1])],
            (None, Some(t), Some(w)) => {
                if t.len() != w.len() || t.is_empty() {
                    return Err(FlagellaError::invalid(
                        "spin.table_time",
                        format!("{} times, {} rows", t.len(), w.len()),
                        "needs one or more rows, as many times as omega rows",
                    ));
                }
                std::array::from_fn(|j| Motor::Table {
                    times: t.clone(),
                    omegas: w.iter().map(|row| row[j]).collect(),
                    interpolation: self.interpolation,
                })
            }
            (None, Some(_), None) | (None, None, Some(_)) => {
                return Err(FlagellaError::invalid(
                    "spin.table_time",
                    "incomplete",
                    "a spin table needs both `table_time` and `table_omega`",
                ))
            }
            (None, None, None) => DEFAULT_OMEGA.map(Motor::Constant),
        };
        for (j, m) in motors.iter().enumerate() {
            m.validate(&MotorFields {
                omega: format!("spin.omega[{j}]"),
                table_time: "spin.table_time".into(),
                table_omega: "spin.table_omega".into(),
            })
            .map_err(|e| match e {
                // Table rates are rows of two: name the entry `[row][flagellum]`.
                FlagellaError::Config(ConfigError::InvalidParameter {
                    field,
                    value,
                    allowed,
                }) if field.starts_with("spin.table_omega[") => {
                    FlagellaError::invalid(format!("{field}[{j}]"), value, allowed)
                }
                other => other,
            })?;
        }
        Ok(motors)
    }
}

/// One `[[flagellum]]` table: a flagellum's mounting, geometry, phase and motor. Geometry
/// keys default to the paper's Table I flagellum; `position` is required.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlagellumConfig {
    /// Where the shaft meets the head, body frame (m). Required.
    #[serde(default, deserialize_with = "super::arrays::exact_option")]
    pub position: Option<[f64; 3]>,
    /// The helix axis, head to tip, body frame (unit vector). Default `[0, 0, 1]`.
    #[serde(default = "default_direction", deserialize_with = "super::arrays::exact")]
    pub direction: [f64; 3],
    /// `"right"` (default) or `"left"`.
    #[serde(default)]
    pub handedness: Handedness,
    /// Helix radius R (m). Default 0.00636.
    #[serde(default = "default_helix_radius")]
    pub helix_radius: f64,
    /// Pitch lambda (m). Default 0.0318.
    #[serde(default = "default_pitch")]
    pub pitch: f64,
    /// Axial length l (m). Default 0.0954.
    #[serde(default = "default_axial_length")]
    pub axial_length: f64,
    /// Filament radius r0 (m). Default 0.00158.
    #[serde(default = "default_filament_radius")]
    pub filament_radius: f64,
    /// Straight shaft before the helix (m). Default 0.005.
    #[serde(default = "default_shaft_length")]
    pub shaft_length: f64,
    /// Initial phase (rad). Default 0.
    #[serde(default)]
    pub phase: f64,
    /// Constant spin rate about `direction` (rad/s), positive counter-clockwise seen from
    /// the head. Give this or `table_time` with `table_omega`; default 0 (at rest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<f64>,
    /// Table times (s), strictly increasing from 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_time: Option<Vec<f64>>,
    /// Table rates (rad/s), one per time.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_omega: Option<Vec<f64>>,
    /// `"step"` (default) or `"linear"`.
    #[serde(default)]
    pub interpolation: SpinInterpolation,
    /// `"helix"` (default) or `"rod"` (straight, elastic only; docs/elastic.md).
    #[serde(default, skip_serializing_if = "FlagellumShapeName::is_helix")]
    pub shape: FlagellumShapeName,
    /// Free length of a `"rod"` (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// `[flagellum.elastic]`: an elastic flagellum (absent: rigid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elastic: Option<ElasticConfig>,
}

fn default_direction() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}
fn default_helix_radius() -> f64 {
    FlagellumDesign::paper().helix_radius
}
fn default_pitch() -> f64 {
    FlagellumDesign::paper().pitch
}
fn default_axial_length() -> f64 {
    FlagellumDesign::paper().axial_length
}
fn default_filament_radius() -> f64 {
    FlagellumDesign::paper().filament_radius
}
fn default_shaft_length() -> f64 {
    FlagellumDesign::paper().shaft_length
}

impl FlagellumConfig {
    /// A table with the paper's geometry at `position`, pointing along `+z_B`, spinning at
    /// `omega`.
    pub fn at(position: [f64; 3], omega: f64) -> Self {
        FlagellumConfig {
            position: Some(position),
            direction: default_direction(),
            handedness: Handedness::Right,
            helix_radius: default_helix_radius(),
            pitch: default_pitch(),
            axial_length: default_axial_length(),
            filament_radius: default_filament_radius(),
            shaft_length: default_shaft_length(),
            phase: 0.0,
            omega: Some(omega),
            table_time: None,
            table_omega: None,
            interpolation: SpinInterpolation::Step,
            shape: FlagellumShapeName::Helix,
            length: None,
            elastic: None,
        }
    }

    /// The geometry.
    pub fn design(&self) -> FlagellumDesign {
        design_of!(self)
    }

    /// The motor, checked (`flagellum[index].*`).
    pub fn motor(&self, index: usize) -> Result<Motor> {
        let field = |k: &str| format!("flagellum[{index}].{k}");
        let motor = match (self.omega, &self.table_time, &self.table_omega) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(FlagellaError::invalid(
                    field("omega"),
                    "with a table",
                    "give either a constant `omega` or `table_time` with `table_omega`, not both",
                ))
            }
            (Some(w), None, None) => Motor::Constant(w),
            (None, Some(t), Some(w)) => Motor::Table {
                times: t.clone(),
                omegas: w.clone(),
                interpolation: self.interpolation,
            },
            (None, Some(_), None) | (None, None, Some(_)) => {
                return Err(FlagellaError::invalid(
                    field("table_time"),
                    "incomplete",
                    "a spin table needs both `table_time` and `table_omega`",
                ))
            }
            (None, None, None) => Motor::Constant(0.0),
        };
        motor.validate(&MotorFields::flagellum(index))?;
        Ok(motor)
    }

    /// The flagellum (`flagellum[index].*` in errors).
    pub fn flagellum(&self, index: usize) -> Result<Flagellum> {
        let field = format!("flagellum[{index}]");
        let position = self.position.ok_or_else(|| {
            FlagellaError::invalid(
                format!("{field}.position"),
                "missing",
                "is required: where the shaft meets the head, body frame (m)",
            )
        })?;
        let design = self.design();
        design.validate(&field)?;
        let position = Vec3::from(position);
        crate::geometry::finite_point(&format!("{field}.position"), &position)?;
        let direction =
            crate::geometry::unit_axis(&format!("{field}.direction"), &Vec3::from(self.direction))?;
        crate::limits::require_angle(&format!("{field}.phase"), self.phase)?;
        Ok(Flagellum {
            design,
            position,
            direction,
            phase: self.phase,
            motor: self.motor(index)?,
        })
    }
}

/// The robot of a run configuration: the `[[flagellum]]` tables, or the `[flagella]` +
/// `[spin]` pair (defaults: the paper's robot), on `[head]`.
pub fn robot(
    head: &HeadConfig,
    pair: Option<&FlagellaConfig>,
    spin: Option<&SpinConfig>,
    tables: &[FlagellumConfig],
) -> Result<Robot> {
    let head = head.head()?;
    let robot = if tables.is_empty() {
        let motors = spin.cloned().unwrap_or_default().motors()?;
        pair.cloned().unwrap_or_default().robot(head, motors)?
    } else {
        if pair.is_some() || spin.is_some() {
            let which = if pair.is_some() { "flagella" } else { "spin" };
            return Err(FlagellaError::invalid(
                which,
                "given with [[flagellum]]",
                "[[flagellum]] tables describe every flagellum and its motor: leave out the [flagella] \
                 and [spin] shorthand",
            ));
        }
        if tables.len() > crate::body::robot::MAX_FLAGELLA {
            return Err(FlagellaError::invalid(
                "flagellum",
                format!("{} tables", tables.len()),
                format!("at most {} flagella", crate::body::robot::MAX_FLAGELLA),
            ));
        }
        let flagella = tables
            .iter()
            .enumerate()
            .map(|(i, t)| t.flagellum(i))
            .collect::<Result<Vec<_>>>()?;
        Robot { head, flagella }
    };
    robot.validate()?;
    Ok(robot)
}
