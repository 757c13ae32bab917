//! Equilibria of a discrete elastic rod: Newton's method on the total potential energy.
//!
//! The equilibrium under external generalized forces `f` (a dead load) is a stationary point
//! of `Pi(q) = E(q) - f . q` with the constrained unknowns held fixed. Each iteration solves
//! `(H + lambda D) dq = -(grad E - f)` with the analytical banded Hessian `H`
//! ([`super::banded`]) and `D = diag |H|`: `lambda = 0` is Newton's step (quadratic
//! convergence), a positive `lambda` (Levenberg-Marquardt) is taken only when the Newton step
//! does not lower `Pi`. The descent test matters at a bifurcation: a column loaded above its
//! buckling load has the straight state as an unstable equilibrium, which a plain Newton
//! iteration would happily converge to; the energy test rejects those steps and the
//! iteration goes to the stable buckled branch.
//!
//! The reference frames are carried by time-parallel transport from each accepted iterate
//! to the next.

use super::rod::{ElasticRod, RodConfiguration};
use crate::error::SolveError;
use crate::{Result, Vec3};

/// Which unknowns are held fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraints {
    /// `fixed[k]` holds unknown `k` at its current value.
    pub fixed: Vec<bool>,
}

impl Constraints {
    /// Nothing fixed.
    pub fn free(dof: usize) -> Self {
        Constraints {
            fixed: vec![false; dof],
        }
    }

    /// The first edge clamped: nodes `x_0`, `x_1` and the angle `theta_0` fixed.
    pub fn clamped_first_edge(dof: usize) -> Self {
        let mut c = Constraints::free(dof);
        c.fixed[..7].iter_mut().for_each(|f| *f = true);
        c
    }
}

/// Generalized external forces: a force `F` on the last node.
pub fn tip_load(dof: usize, tip_force: &Vec3) -> Vec<f64> {
    let mut f = vec![0.0; dof];
    f[dof - 3..].copy_from_slice(tip_force.as_slice());
    f
}

/// Controls of the static solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticOptions {
    /// Converged when a full Newton step moves no node by more than `tolerance` times the
    /// shortest rest edge and turns no frame by more than `tolerance` rad.
    pub tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            tolerance: 1e-10,
            max_iterations: 500,
        }
    }
}

/// What a static solve did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticReport {
    /// Iterations taken.
    pub iterations: usize,
    /// Elastic energy at equilibrium (J).
    pub energy: f64,
    /// Largest residual force component on a free node (N).
    pub residual: f64,
}

/// Moves `c` to the equilibrium of `rod` under the generalized forces `load`.
pub fn solve_static(
    rod: &ElasticRod,
    c: &mut RodConfiguration,
    constraints: &Constraints,
    load: &[f64],
    options: &StaticOptions,
) -> Result<StaticReport> {
    let dof = rod.dof();
    let edge = rod.rest_length.iter().cloned().fold(f64::INFINITY, f64::min);
    let potential = |c: &RodConfiguration, e: f64| e - load.iter().zip(&c.q).map(|(f, q)| f * q).sum::<f64>();
    let mut lambda = 0.0f64;
    let (mut e, mut g, mut h) = rod.energy_gradient_hessian(c);
    let mut pi = potential(c, e);
    for iteration in 1..=options.max_iterations {
        let mut rhs: Vec<f64> = (0..dof)
            .map(|k| if constraints.fixed[k] { 0.0 } else { load[k] - g[k] })
            .collect();
        let mut a = h.clone();
        if lambda > 0.0 {
            for k in 0..dof {
                let d = h.get(k, k).abs().max(1e-300);
                a.add(k, k, lambda * d);
            }
        }
        for k in 0..dof {
            if constraints.fixed[k] {
                a.fix(k);
            }
        }
        a.solve(&mut rhs)?;
        let mut q = c.q.clone();
        q.iter_mut().zip(&rhs).for_each(|(q, d)| *q += d);
        let trial = c.moved_to(q);
        let (te, tg, th) = rod.energy_gradient_hessian(&trial);
        let tpi = potential(&trial, te);
        let slack = 1e-13 * (e.abs() + (pi - e).abs() + f64::MIN_POSITIVE);
        if tpi.is_finite() && tpi <= pi + slack {
            let step_x = (0..dof)
                .filter(|k| k % 4 != 3 || *k >= dof - 3)
                .map(|k| rhs[k].abs())
                .fold(0.0, f64::max);
            let step_t = (0..dof)
                .filter(|k| k % 4 == 3 && *k < dof - 3)
                .map(|k| rhs[k].abs())
                .fold(0.0, f64::max);
            *c = trial;
            (e, g, h, pi) = (te, tg, th, tpi);
            if lambda == 0.0 && step_x < options.tolerance * edge && step_t < options.tolerance {
                let residual = (0..dof)
                    .filter(|&k| !constraints.fixed[k] && (k % 4 != 3 || k >= dof - 3))
                    .map(|k| (load[k] - g[k]).abs())
                    .fold(0.0, f64::max);
                return Ok(StaticReport {
                    iterations: iteration,
                    energy: e,
                    residual,
                });
            }
            lambda = if lambda < 1e-6 { 0.0 } else { lambda / 10.0 };
        } else {
            lambda = if lambda == 0.0 { 1e-4 } else { lambda * 10.0 };
            if lambda > 1e12 {
                break;
            }
        }
    }
    Err(SolveError::NotConverged {
        method: "elastic rod statics (Newton)".into(),
        iterations: options.max_iterations,
        residual: f64::NAN,
        tolerance: options.tolerance,
    }
    .into())
}
