//! # flagella
//!
//! A simulator for bacteria-inspired multi-flagellated robots swimming in viscous (Stokes)
//! flow. The crate mirrors the physics, from the bottom up:
//!
//! * [`geometry`]: helical, straight and spheroidal filament centre-lines and their
//!   discretisation by contour length (docs/model.md section 1).
//! * [`hydro`]: the hydrodynamic models that map rigid filament motion to force densities:
//!   Regularized Stokeslet Segments (Cortez 2018, docs/model.md section 2) with the long-range
//!   interaction between all filaments, and Resistive Force Theory (Gray & Hancock 1955,
//!   Lighthill 1976) beside it; the 6x6 grand resistance matrix of any rigid set of filaments.
//! * [`config`]: typed, validated TOML inputs (units in SI throughout).
//!
//! Fluid inertia is neglected everywhere (Stokes flow); each run reports its Reynolds number.
//!
//! Conventions (fixed once, used everywhere): SI units; the force density `f` returned by
//! a hydrodynamic model is the force per unit length exerted **by the filament on the
//! fluid**; the force on the body is its negative.

pub mod body;
pub mod config;
pub mod control;
pub mod dynamics;
pub mod error;
pub mod geometry;
pub mod hydro;
pub mod io;
pub mod studies;

pub use error::{FlagellaError, Result};

/// Three-vector of `f64` (positions, velocities, forces) used throughout.
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3x3 matrix of `f64`.
pub type Mat3 = nalgebra::Matrix3<f64>;
/// 6x6 matrix of `f64` (grand resistance matrices).
pub type Mat6 = nalgebra::Matrix6<f64>;
