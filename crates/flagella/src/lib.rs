//! # flagella
//!
//! A simulator for bacteria-inspired multi-flagellated robots swimming in viscous (Stokes)
//! flow: a rigid head carrying any number of rigid helical flagella, each with its own
//! mounting, geometry and motor. The crate mirrors the physics, from the bottom up:
//!
//! * [`geometry`]: helical, straight and spheroidal filament centre-lines and their
//!   discretisation by contour length (docs/model.md section 1).
//! * [`hydro`]: the hydrodynamic models that map rigid filament motion to force densities:
//!   Regularized Stokeslet Segments (Cortez 2018, docs/model.md section 2) with the long-range
//!   interaction between all filaments, and Resistive Force Theory (Gray & Hancock 1955,
//!   Lighthill 1976) beside it; the 6x6 grand resistance matrix of any rigid set of
//!   filaments; a fast solver for a pair of identical helices.
//! * [`body`]: the robot: head (cylinder, sphere, prolate spheroid), flagella, motors.
//! * [`dynamics`]: the flagella's loads at given phases, the pivot (1 DOF), free (6 DOF) and
//!   clamped set-ups with their time steppers, the locomotion modes, and
//!   [`dynamics::simulation::Simulation`], which builds and runs any of them.
//! * [`control`]: the paper's linear model and inverse problem, PID and LQR on the pivot,
//!   free-swimming steering.
//! * [`studies`]: parameter sweeps and the paper's figures.
//! * [`config`]: typed, validated TOML inputs (units in SI throughout); [`io`]: atomic
//!   writes, tables (CSV), VTK for ParaView; [`error`]: the errors of every layer;
//!   [`interrupt`]: cooperative interruption of long computations (Ctrl-C).
//!
//! Fluid inertia is neglected everywhere (Stokes flow); each run reports its Reynolds number.
//!
//! Conventions (fixed once, used everywhere): SI units; the force density `f` returned by
//! a hydrodynamic model is the force per unit length exerted **by the filament on the
//! fluid**; the force on the body is its negative.
//!
//! ## The paper's robot in a few lines
//!
//! Build the robot of the seed paper (Hao, Lim & Jawed), print the grand resistance matrix
//! of its two flagella at their initial phases, and run one second of pivot dynamics:
//!
//! ```
//! use flagella::body::Robot;
//! use flagella::dynamics::simulation::{Simulation, SimulationRun};
//! use flagella::hydro::{resistance_matrix, HydroModel, HydroSystem, Par, RssOptions};
//! use flagella::Vec3;
//!
//! # fn main() -> flagella::Result<()> {
//! let robot = Robot::paper();
//! let filaments = robot.flagella_at(&robot.initial_phases(), 5e-3)?;
//! let model = HydroModel::Rss(RssOptions::default());
//! let system = HydroSystem::new(&model, &filaments, 1.0, Par::Seq)?;
//! let k = resistance_matrix(&system, &Vec3::zeros())?;
//! println!("K about the head centre (SI): {}", k.matrix);
//! assert!(k.matrix[(2, 2)] > 0.0); // axial drag
//!
//! // One second on the pivot, counter-rotating at 20.94 rad/s (the paper's 200 rpm).
//! let run = Simulation::new(robot).with_time(1.0, 0.01).run(&mut |_, _| {})?;
//! let SimulationRun::Pivot { run, summary } = run else { unreachable!() };
//! let pitch = run.samples.last().unwrap().beta;
//! println!("pitch after 1 s: {:.3} deg (steady state {:.3} deg)",
//!     pitch.to_degrees(), summary.steady_pitch_analytic_rad.unwrap().to_degrees());
//! assert!(pitch > 0.0);
//! # Ok(())
//! # }
//! ```

/// The library's version (Cargo.toml).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The git commit the library was built from (12 hex digits; "unknown" outside a git
/// checkout).
pub const GIT_COMMIT: &str = env!("FLAGELLA_GIT_COMMIT");

pub mod body;
pub mod config;
pub mod control;
pub mod dynamics;
pub mod elastic;
pub mod error;
pub mod geometry;
pub mod hydro;
pub mod interrupt;
pub mod io;
pub mod limits;
pub mod studies;

pub use error::{FlagellaError, Result};

/// Three-vector of `f64` (positions, velocities, forces) used throughout.
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3x3 matrix of `f64`.
pub type Mat3 = nalgebra::Matrix3<f64>;
/// 6x6 matrix of `f64` (grand resistance matrices).
pub type Mat6 = nalgebra::Matrix6<f64>;
