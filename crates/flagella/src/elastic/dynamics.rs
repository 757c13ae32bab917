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
use super::hydro_coupling::{node_resistance, Coupling};
use super::rod::{node, ElasticRod, RodConfiguration, BANDWIDTH};
use super::statics::Constraints;
use crate::geometry::Filament;
use crate::hydro::linear::LuFactor;
use crate::hydro::{HydroModel, Par, RftCoefficients, RssOptions};
use crate::{FlagellaError, Mat3, Result};
use faer::Mat;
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
    fn local(&self) -> &RftDrag {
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
    rod: &'a ElasticRod,
    constraints: Constraints,
    load: Vec<f64>,
    drag: RodDrag,
    dt: f64,
    mass: Vec<f64>,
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

    /// Advances `state` by one step; the constrained unknowns keep their values except those
    /// listed in `prescribed` as `(index, value at the end of the step)`.
    pub fn step(&self, state: &mut RodState, prescribed: &[(usize, f64)]) -> Result<StepReport> {
        let dof = self.rod.dof();
        let dt = self.dt;
        let q_n = state.config.q.clone();
        let local = self.drag.local().matrix(self.rod, &state.config)?;
        // The non-local resistance (RSS) embedded in the unknowns, and the lagged force.
        let mut dense: Option<Mat<f64>> = None;
        let mut lagged = vec![0.0; dof];
        if let RodDrag::Rss {
            options,
            coupling,
            local: rft,
        } = &self.drag
        {
            let nodes = state.config.nodes();
            let r = self.rod.material.radius;
            let filament = Filament::new(nodes.clone(), vec![r; nodes.len()], vec![r; nodes.len() - 1]);
            let rn = node_resistance(&HydroModel::Rss(*options), &[filament], rft.viscosity)?;
            let mut full = Mat::<f64>::zeros(dof, dof);
            let pos = |a: usize| 4 * (a / 3) + a % 3;
            for a in 0..rn.nrows() {
                for b in 0..rn.ncols() {
                    full[(pos(a), pos(b))] = rn[(a, b)];
                }
            }
            for j in 0..self.rod.rest_length.len() {
                full[(4 * j + 3, 4 * j + 3)] = local.get(4 * j + 3, 4 * j + 3);
            }
            match coupling {
                Coupling::SemiImplicit => dense = Some(full),
                Coupling::Lagged => {
                    for a in 0..dof {
                        let mut s = 0.0;
                        for b in 0..dof {
                            s += (full[(a, b)] - local.get(a, b)) * state.velocity[b];
                        }
                        lagged[a] = s;
                    }
                }
            }
        }
        let edge = self.rod.rest_length.iter().cloned().fold(f64::INFINITY, f64::min);
        let mut q = q_n.clone();
        for &(k, v) in prescribed {
            q[k] = v;
        }
        for iteration in 1..=self.max_iterations {
            let c = state.config.moved_to(q.clone());
            let (_, g, h) = self.rod.energy_gradient_hessian(&c);
            let dq: Vec<f64> = (0..dof).map(|k| q[k] - q_n[k]).collect();
            let d_dq = match &dense {
                Some(m) => (0..dof)
                    .map(|a| (0..dof).map(|b| m[(a, b)] * dq[b]).sum())
                    .collect(),
                None => local.mul_vec(&dq),
            };
            let mut rhs: Vec<f64> = (0..dof)
                .map(|k| {
                    if self.constraints.fixed[k] {
                        0.0
                    } else {
                        -(self.mass[k] * (dq[k] - dt * state.velocity[k]) / (dt * dt)
                            + d_dq[k] / dt
                            + lagged[k]
                            + g[k]
                            - self.load[k])
                    }
                })
                .collect();
            let mut jac = h;
            for k in 0..dof {
                jac.add(k, k, self.mass[k] / (dt * dt));
            }
            if let Some(m) = &dense {
                let mut a = Mat::<f64>::zeros(dof, dof);
                for i in 0..dof {
                    for j in 0..dof {
                        a[(i, j)] = jac.get(i, j) + m[(i, j)] / dt;
                    }
                }
                for k in 0..dof {
                    if self.constraints.fixed[k] {
                        for j in 0..dof {
                            a[(k, j)] = 0.0;
                            a[(j, k)] = 0.0;
                        }
                        a[(k, k)] = 1.0;
                    }
                }
                let lu = LuFactor::new(a, Par::Seq).map_err(|_| self.failure(state.time))?;
                rhs = lu.solve_vec(&rhs);
            } else {
                for k in 0..dof {
                    let lo = k.saturating_sub(BANDWIDTH);
                    let hi = (k + BANDWIDTH).min(dof - 1);
                    for l in lo..=hi {
                        let v = local.get(k, l);
                        if v != 0.0 {
                            jac.add(k, l, v / dt);
                        }
                    }
                }
                for k in 0..dof {
                    if self.constraints.fixed[k] {
                        jac.fix(k);
                    }
                }
                jac.solve(&mut rhs).map_err(|_| self.failure(state.time))?;
            }
            let mut step_x = 0.0f64;
            let mut step_t = 0.0f64;
            for k in 0..dof {
                q[k] += rhs[k];
                if k % 4 == 3 {
                    step_t = step_t.max(rhs[k].abs());
                } else {
                    step_x = step_x.max(rhs[k].abs());
                }
            }
            if !q.iter().all(|v| v.is_finite()) {
                return Err(self.failure(state.time));
            }
            if step_x < self.tolerance * edge && step_t < self.tolerance {
                let config = state.config.moved_to(q);
                state.velocity = (0..dof).map(|k| (config.q[k] - q_n[k]) / dt).collect();
                state.config = config;
                state.time += dt;
                let v = &state.velocity;
                let drag_v: Vec<f64> = match &dense {
                    Some(m) => (0..dof)
                        .map(|a| (0..dof).map(|b| m[(a, b)] * v[b]).sum())
                        .collect(),
                    None => local.mul_vec(v),
                };
                let fluid_forces = (0..=self.rod.rest_length.len())
                    .map(|i| crate::Vec3::from_fn(|c, _| drag_v[4 * i + c] + lagged[4 * i + c]))
                    .collect();
                return Ok(StepReport {
                    iterations: iteration,
                    fluid_forces,
                });
            }
        }
        Err(self.failure(state.time))
    }

    fn failure(&self, time: f64) -> FlagellaError {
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
