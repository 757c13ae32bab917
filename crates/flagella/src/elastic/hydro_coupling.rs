//! Hydrodynamic drag of elastic rods from any hydrodynamic model (RSS or RFT): the node
//! resistance matrix and the coupling choices of the implicit step.
//!
//! The rods' node velocities `v` determine the force densities `f` on the fluid (linear
//! along each segment, [`crate::hydro::HydroSystem`]), and the generalized force on node `i`
//! work-conjugate to its velocity is `F_i = sum_k L_k (f_i / 3 + f_j / 6)` over the segments
//! `k = (i, j)` at the node (the hat-function weights of linear densities). Solving the
//! model for the `3N` unit node velocities gives the resistance matrix `R` with `F = R v`
//! (one factorisation, `3N` right-hand sides), the long-range interaction between all
//! segments of all rods included.
//!
//! Couplings of the time step ([`Coupling`]):
//! * `SemiImplicit`: `R` frozen over the step and included in the Newton system
//!   (`M/dt^2 + R/dt + H`, a dense solve): stable at any step where Newton converges.
//! * `Lagged`: the local RFT drag `D` implicit (banded) and the non-local remainder
//!   `(R - D) v_n` lagged as an external force. For a mode whose RSS drag is `(1 + a)` times
//!   its RFT drag the scheme's amplification has roots `z = 1, -a` as `sigma dt -> 0`: stable
//!   while RSS and RFT drag of every mode differ by less than a factor two.

use crate::geometry::Filament;
use crate::hydro::{HydroModel, HydroSystem, Par};
use crate::{Result, Vec3};
use faer::Mat;

/// How RSS forces enter the implicit step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// Resistance frozen over the step, inside the Newton system.
    SemiImplicit,
    /// Local RFT drag implicit, the RSS remainder lagged by one step.
    Lagged,
}

/// The `3N x 3N` node resistance matrix of a set of filaments (`N` nodes in all, filament by
/// filament): generalized forces on the fluid `F = R v`.
pub fn node_resistance(model: &HydroModel, filaments: &[Filament], viscosity: f64) -> Result<Mat<f64>> {
    let system = HydroSystem::new(model, filaments, viscosity, Par::Seq)?;
    let counts: Vec<usize> = filaments.iter().map(|f| f.node_count()).collect();
    let total: usize = counts.iter().sum();
    let mut sets = Vec::with_capacity(3 * total);
    for (a, &na) in counts.iter().enumerate() {
        for i in 0..na {
            for c in 0..3 {
                let mut v: Vec<Vec<Vec3>> = counts.iter().map(|&n| vec![Vec3::zeros(); n]).collect();
                v[a][i][c] = 1.0;
                sets.push(v);
            }
        }
    }
    let densities = system.force_densities_multi(&sets)?;
    let mut r = Mat::<f64>::zeros(3 * total, 3 * total);
    for (col, dens) in densities.iter().enumerate() {
        let mut row0 = 0;
        for (fil, d) in filaments.iter().zip(dens) {
            for k in 0..fil.segment_count() {
                let l = fil.segment_length(k);
                let fi = l * (d[k] / 3.0 + d[k + 1] / 6.0);
                let fj = l * (d[k] / 6.0 + d[k + 1] / 3.0);
                for c in 0..3 {
                    r[(row0 + 3 * k + c, col)] += fi[c];
                    r[(row0 + 3 * (k + 1) + c, col)] += fj[c];
                }
            }
            row0 += 3 * fil.node_count();
        }
    }
    Ok(r)
}
