//! Body-frame hydrodynamic loads of the flagella at given phases.
//!
//! In the body frame the geometry depends only on the flagella's phases, and Stokes flow is
//! linear, so one hydrodynamic solve (one factorisation for RSS) gives everything at once:
//!
//! * the force and torque (about a reference point, on the body) of flagellum `i` per unit
//!   spin rate of flagellum `j` (`force[i][j]`, N s/rad; `torque[i][j]`, N m s/rad): the loads
//!   for any rates are `F_i = sum_j omega_j force[i][j]`;
//! * optionally the flagella's 6x6 resistance matrix about the reference point, for the
//!   coupled model (`[F; T]` on the body `= -K [U; Omega]` for a rigid body motion).
//!
//! Torques are the exact integrals of the distributed forces (docs/model.md section 2), plus
//! the rotlet correction when the model applies it.
//!
//! Providers ([`LoadProvider`]): [`DirectLoads`] solves at every call (caching the last
//! phases); [`TabulatedLoads`] interpolates a spectral table along the line of the phase
//! torus that the motors follow; [`provider_for`] picks the fastest exact one.
//!
//! With the head as a surface (`[head] hydrodynamics = "surface"`) or a wall, the solve is
//! that of [`crate::hydro::scene`] ([`scene`]): the response then also holds the head's
//! loads and its share of the resistance ([`HeadLoads`]), and with a wall it depends on the
//! robot's pose ([`LoadProvider::set_pose`]).

mod direct;
pub mod scene;
mod tabulated;

pub use direct::DirectLoads;
pub use scene::{scene_response, HeadLoads};
pub use tabulated::{provider_for, PhaseLine, TabulatedLoads};

use crate::body::Robot;
use crate::geometry::Filament;
use crate::hydro::solver::HydroTiming;
use crate::hydro::{HydroModel, HydroSystem};
use crate::{Mat6, Result, Vec3};

/// What the loads are computed about and whether the resistance is wanted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadRequest {
    /// Reference point for torques and body rotations, body frame (m).
    pub reference: Vec3,
    /// Also compute the flagella's resistance matrix (coupled model).
    pub resistance: bool,
    /// Estimate the condition number (refuse ill-conditioned systems).
    pub check_condition: bool,
}

/// Loads per unit spin rate at one set of phases.
#[derive(Debug, Clone)]
pub struct PhaseResponse {
    /// `force[i][j]`: force on the body from flagellum `i` per unit `omega_j` (N s/rad).
    pub force: Vec<Vec<Vec3>>,
    /// `torque[i][j]`: torque about the reference on the body from flagellum `i` per unit
    /// `omega_j` (N m s/rad).
    pub torque: Vec<Vec<Vec3>>,
    /// The flagella's resistance about the reference (body frame), if requested.
    pub resistance: Option<Mat6>,
    /// `density[j][i]`: force density on the fluid at the nodes of flagellum `i` per unit
    /// `omega_j` (N s/(m rad)).
    pub density: Vec<Vec<Vec<Vec3>>>,
    /// The discretised flagella (body frame).
    pub filaments: Vec<Filament>,
    /// Estimated condition number of the RSS matrix.
    pub condition: Option<f64>,
    /// Time the hydrodynamic solve took (zero for interpolated responses).
    pub timing: HydroTiming,
    /// The head surface's loads and resistance (`hydrodynamics = "surface"`; `None` for the
    /// drag model).
    pub head: Option<HeadLoads>,
}

/// The loads of every flagellum for given spin rates.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    /// Force on the body from each flagellum (N), body frame.
    pub force: Vec<Vec3>,
    /// Torque on the body from each flagellum about the reference (N m), body frame.
    pub torque: Vec<Vec3>,
    /// Force and torque on the head surface from the flow the flagella drive (N, N m; zero
    /// for the drag model).
    pub head: (Vec3, Vec3),
}

impl Loads {
    /// Sum over the flagella and the head surface: (force, torque).
    pub fn total(&self) -> (Vec3, Vec3) {
        (
            self.force.iter().fold(self.head.0, |s, f| s + f),
            self.torque.iter().fold(self.head.1, |s, t| s + t),
        )
    }
}

impl PhaseResponse {
    /// Number of flagella.
    pub fn count(&self) -> usize {
        self.force.len()
    }

    /// Loads for spin rates `omega` (one per flagellum).
    pub fn loads(&self, omega: &[f64]) -> Loads {
        let n = self.count();
        let mut force = vec![Vec3::zeros(); n];
        let mut torque = vec![Vec3::zeros(); n];
        for i in 0..n {
            for (j, w) in omega.iter().enumerate() {
                force[i] += *w * self.force[i][j];
                torque[i] += *w * self.torque[i][j];
            }
        }
        let mut head = (Vec3::zeros(), Vec3::zeros());
        if let Some(h) = &self.head {
            for (j, w) in omega.iter().enumerate() {
                head.0 += *w * h.force[j];
                head.1 += *w * h.torque[j];
            }
        }
        Loads { force, torque, head }
    }

    /// Force densities on the fluid for spin rates `omega`, per flagellum (N/m).
    pub fn densities(&self, omega: &[f64]) -> Vec<Vec<Vec3>> {
        (0..self.count())
            .map(|i| {
                (0..self.density[0][i].len())
                    .map(|k| {
                        omega
                            .iter()
                            .enumerate()
                            .fold(Vec3::zeros(), |s, (j, w)| s + *w * self.density[j][i][k])
                    })
                    .collect()
            })
            .collect()
    }
}

/// Computes the loads of `robot`'s flagella at `phase` with `model`.
pub fn phase_response(
    robot: &Robot,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    phase: &[f64],
    request: &LoadRequest,
) -> Result<PhaseResponse> {
    phase_response_from(robot, model, viscosity, segment_length, phase, request, None)
}

/// [`phase_response`] with the iterative solvers started from `initial` (warm start).
pub fn phase_response_from(
    robot: &Robot,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    phase: &[f64],
    request: &LoadRequest,
    initial: Option<&PhaseResponse>,
) -> Result<PhaseResponse> {
    let filaments = robot.flagella_at(phase, segment_length)?;
    let model = match *model {
        HydroModel::Rss(mut options) => {
            options.check_condition = request.check_condition;
            HydroModel::Rss(options)
        }
        other => other,
    };
    let system = HydroSystem::new(&model, &filaments, viscosity, faer::Par::Seq)?;
    response_from_system(robot, &system, request, initial)
}

/// Computes the loads from a prepared hydrodynamic system of the robot's flagella;
/// `initial` (a nearby response, e.g. the previous time step's) starts the iterative solvers.
pub fn response_from_system(
    robot: &Robot,
    system: &HydroSystem,
    request: &LoadRequest,
    initial: Option<&PhaseResponse>,
) -> Result<PhaseResponse> {
    let filaments = system.filaments().to_vec();
    let n = filaments.len();
    let spin_of = |i: usize, j: usize| {
        if i == j {
            robot.flagella[i].spin_axis()
        } else {
            Vec3::zeros()
        }
    };
    // Unit spin of flagellum j, the others at rest.
    let mut sets: Vec<Vec<Vec<Vec3>>> = (0..n)
        .map(|j| {
            filaments
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    let spin = spin_of(i, j);
                    let axis_point = robot.flagella[i].position;
                    f.nodes.iter().map(|x| spin.cross(&(x - axis_point))).collect()
                })
                .collect()
        })
        .collect();
    let motions: Vec<(Vec3, Vec3)> = if request.resistance {
        crate::hydro::resistance::unit_motions().to_vec()
    } else {
        Vec::new()
    };
    for (u, w) in &motions {
        sets.push(system.rigid_velocities(u, w, &request.reference));
    }
    let mut densities = system.force_densities_from(&sets, initial.map(|r| r.density.as_slice()))?;
    let mut force = vec![vec![Vec3::zeros(); n]; n];
    let mut torque = vec![vec![Vec3::zeros(); n]; n];
    for j in 0..n {
        for i in 0..n {
            let (f, t) = system.filament_totals(i, &densities[j][i], &request.reference, &spin_of(i, j));
            force[i][j] = -f;
            torque[i][j] = -t;
        }
    }
    let resistance = if request.resistance {
        let mut k = Mat6::zeros();
        for (col, (_, w)) in motions.iter().enumerate() {
            let (f_sum, t_sum) = system.totals(&densities[n + col], &request.reference, w);
            for r in 0..3 {
                k[(r, col)] = f_sum[r];
                k[(r + 3, col)] = t_sum[r];
            }
        }
        Some(k)
    } else {
        None
    };
    densities.truncate(n);
    Ok(PhaseResponse {
        force,
        torque,
        resistance,
        density: densities,
        filaments,
        condition: system.condition_estimate(),
        timing: system.timing(),
        head: None,
    })
}

/// A source of phase responses: the direct solve, or a faster equivalent (tabulated).
pub trait LoadProvider {
    /// The response at `phase` (one phase per flagellum).
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse>;

    /// Time spent in hydrodynamic solves so far.
    fn hydro_timing(&self) -> HydroTiming {
        HydroTiming::default()
    }

    /// Sets the robot's pose (body to inertial frame) for the responses that follow: only
    /// a wall (fixed in the inertial frame) makes the body-frame loads depend on it.
    fn set_pose(&mut self, _pose: &nalgebra::Isometry3<f64>) {}
}
