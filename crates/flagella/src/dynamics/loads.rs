//! Body-frame hydrodynamic loads of the two flagella at given phases.
//!
//! In the body frame the geometry depends only on the two phases, and Stokes flow is
//! linear, so one RSS factorisation gives everything at once:
//!
//! * the force and torque (about a reference point, on the body) of flagellum `i` per unit
//!   spin rate of flagellum `j` (`force[i][j]`, N s/rad; `torque[i][j]`, N m s/rad): the loads
//!   for any rates are `F_i = sum_j omega_j force[i][j]`;
//! * optionally the flagella's 6x6 resistance matrix about the reference point, for the
//!   coupled model (`[F; T]` on the body `= -K [U; Omega]` for a rigid body motion).
//!
//! Torques are the exact integrals of the distributed forces (MODEL.md section 2), plus the
//! rotlet correction when the model applies it.

use crate::body::Robot;
use crate::geometry::Filament;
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

/// Loads per unit spin rate at one pair of phases.
#[derive(Debug, Clone)]
pub struct PhaseResponse {
    /// `force[i][j]`: force on the body from flagellum `i` per unit `omega_j` (N s/rad).
    pub force: [[Vec3; 2]; 2],
    /// `torque[i][j]`: torque about the reference on the body from flagellum `i` per unit
    /// `omega_j` (N m s/rad).
    pub torque: [[Vec3; 2]; 2],
    /// The flagella's resistance about the reference (body frame), if requested.
    pub resistance: Option<Mat6>,
    /// `density[j][i]`: force density on the fluid at the nodes of flagellum `i` per unit
    /// `omega_j` (N s/(m rad)).
    pub density: [Vec<Vec<Vec3>>; 2],
    /// The discretised flagella (body frame).
    pub filaments: Vec<Filament>,
    /// Estimated condition number of the RSS matrix.
    pub condition: Option<f64>,
}

/// The loads of both flagella for given spin rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// Force on the body from each flagellum (N), body frame.
    pub force: [Vec3; 2],
    /// Torque on the body from each flagellum about the reference (N m), body frame.
    pub torque: [Vec3; 2],
}

impl Loads {
    /// Sum over both flagella: (force, torque).
    pub fn total(&self) -> (Vec3, Vec3) {
        (self.force[0] + self.force[1], self.torque[0] + self.torque[1])
    }
}

impl PhaseResponse {
    /// Loads for spin rates `omega`.
    pub fn loads(&self, omega: [f64; 2]) -> Loads {
        let mut force = [Vec3::zeros(); 2];
        let mut torque = [Vec3::zeros(); 2];
        for i in 0..2 {
            for j in 0..2 {
                force[i] += omega[j] * self.force[i][j];
                torque[i] += omega[j] * self.torque[i][j];
            }
        }
        Loads { force, torque }
    }

    /// Force densities on the fluid for spin rates `omega`, per flagellum (N/m).
    pub fn densities(&self, omega: [f64; 2]) -> Vec<Vec<Vec3>> {
        (0..2)
            .map(|i| {
                (0..self.density[0][i].len())
                    .map(|k| omega[0] * self.density[0][i][k] + omega[1] * self.density[1][i][k])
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
    phase: [f64; 2],
    request: &LoadRequest,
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
    response_from_system(robot, &system, request)
}

/// Computes the loads from a prepared hydrodynamic system of the two flagella.
pub fn response_from_system(
    robot: &Robot,
    system: &HydroSystem,
    request: &LoadRequest,
) -> Result<PhaseResponse> {
    let filaments = system.filaments().to_vec();
    // Unit spin of flagellum j, the other at rest.
    let mut sets: Vec<Vec<Vec<Vec3>>> = (0..2)
        .map(|j| {
            filaments
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    let spin = if i == j {
                        Robot::spin_vector(1.0)
                    } else {
                        Vec3::zeros()
                    };
                    let axis_point = robot.attachment(i);
                    f.nodes.iter().map(|x| spin.cross(&(x - axis_point))).collect()
                })
                .collect()
        })
        .collect();
    let motions: Vec<(Vec3, Vec3)> = if request.resistance {
        (0..6)
            .map(|m| {
                let mut e = [0.0; 6];
                e[m] = 1.0;
                (Vec3::new(e[0], e[1], e[2]), Vec3::new(e[3], e[4], e[5]))
            })
            .collect()
    } else {
        Vec::new()
    };
    for (u, w) in &motions {
        sets.push(system.rigid_velocities(u, w, &request.reference));
    }
    let mut densities = system.force_densities_multi(&sets);
    let mut force = [[Vec3::zeros(); 2]; 2];
    let mut torque = [[Vec3::zeros(); 2]; 2];
    for j in 0..2 {
        for i in 0..2 {
            let spin = if i == j {
                Robot::spin_vector(1.0)
            } else {
                Vec3::zeros()
            };
            let (f, t) = system.filament_totals(i, &densities[j][i], &request.reference, &spin);
            force[i][j] = -f;
            torque[i][j] = -t;
        }
    }
    let resistance = if request.resistance {
        let mut k = Mat6::zeros();
        for (col, (_, w)) in motions.iter().enumerate() {
            let set = &densities[2 + col];
            let mut f_sum = Vec3::zeros();
            let mut t_sum = Vec3::zeros();
            for (i, density) in set.iter().enumerate() {
                let (f, t) = system.filament_totals(i, density, &request.reference, w);
                f_sum += f;
                t_sum += t;
            }
            for r in 0..3 {
                k[(r, col)] = f_sum[r];
                k[(r + 3, col)] = t_sum[r];
            }
        }
        Some(k)
    } else {
        None
    };
    densities.truncate(2);
    let second = densities.pop().unwrap_or_default();
    let first = densities.pop().unwrap_or_default();
    Ok(PhaseResponse {
        force,
        torque,
        resistance,
        density: [first, second],
        filaments,
        condition: system.condition_estimate(),
    })
}

/// A source of phase responses: the direct solve, or a faster equivalent (tabulated).
pub trait LoadProvider {
    /// The response at `phase`.
    fn response(&mut self, phase: [f64; 2]) -> Result<PhaseResponse>;
}

/// The direct path: discretise, assemble and factorise at every call.
#[derive(Debug, Clone)]
pub struct DirectLoads {
    /// The robot.
    pub robot: Robot,
    /// The hydrodynamic model.
    pub model: HydroModel,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Segment length (m).
    pub segment_length: f64,
    /// Reference point and options.
    pub request: LoadRequest,
    checked: bool,
}

impl DirectLoads {
    /// A direct provider; the condition number is checked on the first call only (the
    /// geometry only rotates, so it does not change).
    pub fn new(
        robot: Robot,
        model: HydroModel,
        viscosity: f64,
        segment_length: f64,
        request: LoadRequest,
    ) -> Self {
        DirectLoads {
            robot,
            model,
            viscosity,
            segment_length,
            request,
            checked: !request.check_condition,
        }
    }
}

impl LoadProvider for DirectLoads {
    fn response(&mut self, phase: [f64; 2]) -> Result<PhaseResponse> {
        let request = LoadRequest {
            check_condition: !self.checked,
            ..self.request
        };
        let r = phase_response(
            &self.robot,
            &self.model,
            self.viscosity,
            self.segment_length,
            phase,
            &request,
        )?;
        self.checked = true;
        Ok(r)
    }
}
