//! Elastic flagella: discrete elastic rods (Bergou et al. 2008 "Discrete elastic rods";
//! Bergou et al. 2010 "Discrete viscous threads").
//!
//! * [`rod`]: material, natural shape, configuration `q = (x_0, theta_0, ..., x_n)`,
//!   reference frames by time-parallel transport, the total energy with its analytical
//!   gradient and banded Hessian.
//! * [`stretch`], [`bend`], [`twist`]: the three local energies with their closed-form
//!   derivatives (Jawed, Novelia & O'Reilly 2018, "A primer on the kinematics of discrete
//!   elastic rods").
//! * [`frames`]: parallel transport, signed angles.
//! * [`banded`]: the banded LU that solves the Newton systems.
//! * [`statics`]: equilibria under dead loads (Newton with an energy descent test).
//! * [`dynamics`]: implicit (backward Euler + Newton) time steps in a viscous fluid (RFT or
//!   RSS drag), with the motor's prescribed frame angle at the clamped first edge.
//! * [`contact`]: rod-rod contact, a smooth penalty on the surface gap of edge pairs with
//!   its exact gradient and Hessian, and an R*-tree broad phase.
//! * [`hydro_coupling`]: the node resistance matrix of any hydrodynamic model and the
//!   coupling choices (semi-implicit, lagged).
//! * [`system`]: one implicit step of several rods together (all flagella of a robot).
//! * [`flagellum`]: an elastic flagellum of the robot: material, load and rest shape.

pub mod banded;
pub mod bend;
pub mod contact;
pub mod dynamics;
pub mod flagellum;
pub mod frames;
pub mod hydro_coupling;
pub mod rod;
pub mod statics;
pub mod stretch;
pub mod system;
pub mod twist;

pub use banded::BandedMatrix;
pub use flagellum::{ElasticFlagellum, ElasticShape};
pub use rod::{ElasticRod, ReferenceFrames, RodConfiguration, RodMaterial};
