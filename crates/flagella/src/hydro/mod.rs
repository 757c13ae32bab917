//! Hydrodynamics of rigid filaments in Stokes flow: from prescribed node velocities to the
//! force densities the filaments exert on the fluid.
//!
//! * [`kernel`]: the regularized Stokeslet segment blocks `A1, A2` (Cortez 2018).
//! * [`rss`]: assembly of the dense `3N x 3N` RSS system over all filaments at once, so the
//!   long-range interaction between filaments is included (`8 pi mu U = A F`).
//! * [`rft`]: resistive force theory with Gray-Hancock or Lighthill coefficients.
//! * [`system`]: one interface over both ([`HydroModel`], [`HydroSystem`]).
//! * [`totals`]: exact integrals of linear force densities (force, torque) and the rotlet
//!   correction for spin about the tangent.
//! * [`resistance`]: the 6x6 grand resistance matrix `[F; T] = -K [U; Omega]` and its report.
//! * [`columns`]: the kernel's blocks written into matrix columns (plain or non-temporal
//!   stores).
//! * [`dense`]: allocation of the large dense matrices (pages populated in one call).
//! * [`linear`]: LU with partial pivoting and a condition estimate.
//! * [`scene`]: filaments and rigid bodies (regularized Stokeslet surfaces) in one dense
//!   solve, optionally above a no-slip plane [`wall`] (regularized image system).
//! * [`pair`]: a fast solver for two identical helices on parallel axes (block-preconditioned
//!   GMRES with one factorised, rotated self block).

pub mod columns;
pub mod congruence;
pub mod coupling;
pub mod dense;
pub mod hmatrix;
pub mod kernel;
pub mod krylov;
pub mod linear;
pub mod pair;
pub mod precondition;
pub mod resistance;
pub mod rft;
pub mod rss;
pub mod scene;
pub mod solver;
pub mod stretch;
pub mod system;
pub mod totals;
pub mod wall;

pub use faer::Par;
pub use kernel::{segment_kernel, SegmentKernel};
pub use resistance::{resistance_matrix, ResistanceMatrix, ResistanceReport};
pub use rft::RftCoefficients;
pub use system::{HydroModel, HydroSystem, Regularization, RssOptions};
