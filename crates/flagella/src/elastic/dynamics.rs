//! Implicit time stepping of a discrete elastic rod in a viscous fluid: backward Euler with
//! Newton's method on the analytical banded Hessian.
//!
//! With lumped masses `M` (nodes `rho A l_i`, edge angles `rho (pi r^4 / 2) |e_bar|`; zero for
//! an overdamped rod), the drag matrix `D` frozen at the start of the step, elastic forces
//! `-grad E` and external forces `f`, one step from `(q_n, v_n)` solves for `q = q_{n+1}`
//!
//! `M (q - q_n - dt v_n) / dt^2 + D (q - q_n) / dt + grad E(q) - f = 0`,
//!
//! `v_{n+1} = (q - q_n) / dt` (Bergou et al. 2010, section 6, with backward Euler instead of
//! their symplectic Euler so that the stiff stretching modes are damped rather than
//! resolved). The Jacobian `M / dt^2 + D / dt + H(q)` is banded (half-bandwidth 10) for a local
//! drag model; the reference frames are carried by time-parallel transport from `q_n`.
//!
//! Drag (resistive force theory, [`crate::hydro::rft`]): a node's force on the fluid is
//! `l_i [C_t t t^T + C_n (I - t t^T)] v_i` with the node tangent `t` and its lumped length
//! `l_i` (half of each adjacent edge); an edge's spin `theta_dot` is resisted by the rotlet
//! torque `4 pi mu r^2 |e| theta_dot` (docs/model.md section 2). RSS drag (all segments
//! interacting) enters through the node resistance matrix of [`super::hydro_coupling`],
//! semi-implicitly (dense Newton system) or lagged.

use super::banded::BandedMatrix;
use super::hydro_coupling::Coupling;
use super::rod::{node, ElasticRod, RodConfiguration, BANDWIDTH};
use super::statics::Constraints;
use super::system::{dense_resistance, newton_step};
use crate::geometry::Filament;
use crate::hydro::{RftCoefficients, RssOptions};
use crate::{FlagellaError, Mat3, Result};
use std::f64::consts::PI;

/// Resistive-force drag of a rod.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RftDrag {
    /// Coefficient set.
    pub coefficients: RftCoefficients,
    /// Fluid viscosity (Pa s).
    pub viscosity: f64,
    /// Axial and contour wavelengths entering the coefficients (m).
    pub wavelength: (f64, f64),
}

impl RftDrag {
    /// The drag matrix (generalized force on the fluid per generalized velocity) of the
    /// configuration `c`: 3x3 node blocks and one rotational entry per edge.
    pub fn matrix(&self, rod: &ElasticRod, c: &RodConfiguration) -> Result<BandedMatrix> {
        let nodes = c.nodes();
        let r = rod.material.radius;
        let n = nodes.len();
        let filament = Filament::new(nodes.clone(), vec![r; n], vec![r; n - 1])
            .with_rft_wavelength(self.wavelength.0, self.wavelength.1);
        let tensors = self.coefficients.drag_tensors(&filament, self.viscosity)?;
        let edges: Vec<f64> = (0..n - 1).map(|j| filament.segment_length(j)).collect();
        let mut d = BandedMatrix::zeros(rod.dof(), BANDWIDTH, BANDWIDTH);
        for (i, t) in tensors.iter().enumerate() {
            let lumped =
                0.5 * (if i > 0 { edges[i - 1] } else { 0.0 } + if i + 1 < n { edges[i] } else { 0.0 });
            add_block(&mut d, 4 * i, &(t * lumped));
        }
        for (j, e) in edges.iter().enumerate() {
            d.add(4 * j + 3, 4 * j + 3, 4.0 * PI * self.viscosity * r * r * e);
        }
        Ok(d)
    }
}

fn add_block(m: &mut BandedMatrix, at: usize, b: &Mat3) {
    for a in 0..3 {
        for c in 0..3 {
            m.add(at + a, at + c, b[(a, c)]);
        }
    }
}

/// The drag model of a [`RodStepper`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RodDrag {
    /// Resistive force theory (banded, implicit).
    Rft(RftDrag),
    /// Regularized Stokeslet segments with the given coupling; `local` is the RFT drag used
    /// implicitly by [`Coupling::Lagged`] (and for the edges' spin in both).
    Rss {
        /// RSS options.
        options: RssOptions,
        /// Coupling choice.
        coupling: Coupling,
        /// Local drag.
        local: RftDrag,
    },
}

impl RodDrag {
    pub(super) fn local(&self) -> &RftDrag {
        match self {
            RodDrag::Rft(d) => d,
            RodDrag::Rss { local, .. } => local,
        }
    }
}

/// The state of a rod in time.
#[derive(Debug, Clone, PartialEq)]
pub struct RodState {
    /// Configuration.
    pub config: RodConfiguration,
    /// Generalized velocity `dq/dt`.
    pub velocity: Vec<f64>,
    /// Time (s).
    pub time: f64,
}

/// What one step did.
#[derive(Debug, Clone, PartialEq)]
pub struct StepReport {
    /// Newton iterations.
    pub iterations: usize,
    /// Force exerted on the fluid at each node over the step (N): the drag of the step's
    /// velocity `(q_{n+1} - q_n) / dt` (plus the lagged remainder).
    pub fluid_forces: Vec<crate::Vec3>,
}

/// Backward-Euler stepper of one rod with RFT or RSS drag.
#[derive(Debug, Clone)]
pub struct RodStepper<'a> {
    pub(super) rod: &'a ElasticRod,
    pub(super) constraints: Constraints,
    pub(super) load: Vec<f64>,
    pub(super) drag: RodDrag,
    pub(super) dt: f64,
    pub(super) mass: Vec<f64>,
    /// Newton tolerance on the step (relative to the shortest edge; rad for angles).
    pub tolerance: f64,
    /// Newton iteration limit per step.
    pub max_iterations: usize,
}

impl<'a> RodStepper<'a> {
    /// A stepper with time step `dt` (key `time.dt`), constant generalized load `load`.
    pub fn new(
        rod: &'a ElasticRod,
        constraints: Constraints,
        load: Vec<f64>,
        drag: RodDrag,
        dt: f64,
    ) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(FlagellaError::invalid("time.dt", dt, "a finite time step > 0 s"));
        }
        let m = &rod.material;
        let line_density = m.density * PI * m.radius.powi(2);
        let spin_inertia = m.density * PI * m.radius.powi(4) / 2.0;
        let n = rod.rest_length.len();
        let mut mass = vec![0.0; rod.dof()];
        for j in 0..n {
            let half = 0.5 * rod.rest_length[j] * line_density;
            for k in 0..3 {
                mass[4 * j + k] += half;
                mass[4 * j + 4 + k] += half;
            }
            mass[4 * j + 3] = spin_inertia * rod.rest_length[j];
        }
        Ok(RodStepper {
            rod,
            constraints,
            load,
            drag,
            dt,
            mass,
            tolerance: 1e-10,
            max_iterations: 30,
        })
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The lumped masses `M` (kg at node components, kg m^2 at edge angles): the kinetic
    /// energy is `v . M v / 2`.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// Advances `state` by one step; the constrained unknowns keep their values except those
    /// listed in `prescribed` as `(index, value at the end of the step)`.
    pub fn step(&self, state: &mut RodState, prescribed: &[(usize, f64)]) -> Result<StepReport> {
        let dof = self.rod.dof();
        let mut lagged = vec![0.0; dof];
        let rss = match &self.drag {
            RodDrag::Rft(_) => None,
            RodDrag::Rss {
                options,
                coupling: Coupling::SemiImplicit,
                ..
            } => Some(*options),
            RodDrag::Rss {
                options,
                coupling: Coupling::Lagged,
                local,
            } => {
                // The RSS remainder `(R - D) v_n` of the last step as a force.
                let d = local.matrix(self.rod, &state.config)?;
                let full = dense_resistance(
                    &[self],
                    std::slice::from_ref(state),
                    std::slice::from_ref(&d),
                    options,
                )?;
                for (a, l) in lagged.iter_mut().enumerate() {
                    *l = (0..dof)
                        .map(|b| (full[(a, b)] - d.get(a, b)) * state.velocity[b])
                        .sum();
                }
                None
            }
        };
        let report = newton_step(
            &[self],
            std::slice::from_mut(state),
            &[prescribed.to_vec()],
            rss.as_ref(),
            None,
            None,
            &[lagged],
        )?;
        Ok(StepReport {
            iterations: report.iterations,
            fluid_forces: report.fluid_forces.into_iter().next().unwrap_or_default(),
        })
    }

    pub(super) fn failure(&self, time: f64) -> FlagellaError {
        FlagellaError::invalid(
            "time.dt",
            self.dt,
            format!(
                "a step the elastic rod's implicit (backward Euler + Newton) scheme can take: \
                 Newton did not converge at t = {time:.4e} s; reduce time.dt"
            ),
        )
    }
}

/// Position of node `i` of `state`.
pub fn node_position(state: &RodState, i: usize) -> crate::Vec3 {
    node(&state.config.q, i)
}
