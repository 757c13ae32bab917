//! Rigid-body dynamics of the robot driven by the hydrodynamic loads of its flagella
//! (docs/model.md sections 3, 4).
//!
//! * [`loads`]: the body-frame loads at given flagellar phases: the force and torque of each
//!   flagellum per unit spin rate of each flagellum (linearity of Stokes flow), and, for the
//!   rigorous `coupled` model, the flagella's resistance to the body's own motion; the load
//!   providers (direct, phase-tabulated).
//! * [`pivot`]: the 1-DOF pitch about `y_B` through a pivot (the paper's steering joint);
//!   [`pivot_stepper`]: the same advanced step by step by a caller choosing the rates.
//! * [`free`]: the 6-DOF free swimmer with a unit quaternion.
//! * [`integrator`]: the time-stepping schemes (BDF2, explicit Euler, overdamped limit).
//! * [`modes`]: the locomotion modes of the sign combinations of the spins.
//! * [`clamped`]: the head held fixed (thrust measurements).
//! * [`elastic`]: elastic flagella (discrete elastic rods) clamped to the head and turned
//!   by their motors; [`elastic_pivot`]: the same on the pivot; [`elastic_free`]: on the
//!   free-swimming head.
//! * [`simulation`]: robot + fluid + discretisation + set-up -> a run ([`simulation::Simulation`]).
//! * [`summary`]: steady state, rise time, oscillation, drift of a run.
//! * [`resources`]: the cost of a run, estimated and bounded before it starts.
//!
//! Fluid inertia is neglected (Stokes flow); the head's own inertia is kept.

pub mod clamped;
pub mod elastic;
pub mod elastic_free;
pub mod elastic_pivot;
pub mod frame;
pub mod free;
pub mod integrator;
pub mod loads;
pub mod modes;
pub mod pivot;
pub mod pivot_stepper;
pub mod resources;
pub mod simulation;
pub mod summary;

use crate::body::{Robot, SpinSchedule};
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

/// The checks every set-up makes of its parts: the time stepping, the motors, the robot,
/// and one motor per flagellum.
pub(crate) fn validate_parts(
    time: &integrator::TimeStepping,
    spin: &SpinSchedule,
    robot: &Robot,
) -> Result<()> {
    time.validate()?;
    spin.validate()?;
    robot.validate()?;
    if spin.len() != robot.count() {
        return Err(FlagellaError::invalid(
            "flagellum",
            format!("{} motors for {} flagella", spin.len(), robot.count()),
            "one motor per flagellum",
        ));
    }
    Ok(())
}

/// How the flagella's hydrodynamics enter the body's equations (docs/model.md section 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// The paper: hydrodynamics sees only the spin velocities; the flagellar forces and their
    /// exact torque drive the head's equations with the fitted head drag `C_t`, `C_r`.
    #[default]
    Paper,
    /// The rigorous mobility problem: node velocities are spin plus the body's rigid motion;
    /// the flagella resist the body's motion through their resistance matrix; the head uses
    /// head-only drag coefficients.
    Coupled,
}

impl Coupling {
    /// The config word.
    pub fn name(self) -> &'static str {
        match self {
            Coupling::Paper => "paper",
            Coupling::Coupled => "coupled",
        }
    }
}

/// Reynolds numbers of a run: `rho omega R r0 / mu` (the paper's) and `rho omega R^2 / mu`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReynoldsNumbers {
    /// `rho omega R r0 / mu`.
    pub filament: f64,
    /// `rho omega R^2 / mu`.
    pub helix: f64,
}

impl ReynoldsNumbers {
    /// From density, the largest spin rate, helix radius, filament radius and viscosity.
    pub fn new(density: f64, omega: f64, helix_radius: f64, filament_radius: f64, viscosity: f64) -> Self {
        ReynoldsNumbers {
            filament: density * omega.abs() * helix_radius * filament_radius / viscosity,
            helix: density * omega.abs() * helix_radius * helix_radius / viscosity,
        }
    }
}
