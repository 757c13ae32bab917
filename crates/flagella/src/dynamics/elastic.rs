//! The robot with elastic flagella (`[flagellum.elastic]`, docs/elastic.md): every flagellum
//! a discrete elastic rod whose first edge is clamped to the head and turned by its motor,
//! all rods advanced together by one implicit step per time step
//! ([`crate::elastic::system::RodSystem`]), their drag from the run's hydrodynamic model
//! (RSS: all rods interacting, semi-implicit coupling; RFT: local, banded).
//!
//! Motor boundary condition: the first edge (the shaft's first segment, on the motor axis
//! through `position` along `direction`) keeps its nodes and its material frame turns with
//! the motor. The rigid flagellum's angular velocity relative to the head is
//! `-omega direction` (docs/model.md section 1) and the material angle turns positively
//! about the edge tangent (`= direction`), so `theta_0(t) = -int_0^t omega dt`, for a constant
//! rate or a table alike.
//!
//! Loads on the head (clamped set-up): the head holds each rod through its clamp, so it
//! feels minus the constraint force on the rod's first edge: force `-(f_c,0 + f_c,1)` and
//! torque about the COG `-(x_0 x f_c,0 + x_1 x f_c,1 + f_c,theta t_0)` (the generalized force
//! on `theta_0` is the torque about the edge tangent `t_0`: the motor's torque).

use super::clamped::{ClampedRun, ClampedSample};
use super::frame::Frame;
use super::integrator::TimeStepping;
use crate::body::{Robot, SpinSchedule};
use crate::elastic::contact::head::HeadObstacle;
use crate::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use crate::elastic::flagellum::twist_and_curvature;
use crate::elastic::frames::{parallel_transport, rotate_about, signed_angle};
use crate::elastic::statics::{tip_load, Constraints};
use crate::elastic::system::{RodSystem, SystemReport};
use crate::elastic::{ElasticFlagellum, ElasticRod, ElasticShape, RodConfiguration};
use crate::geometry::Filament;
use crate::hydro::{HydroModel, RftCoefficients};
use crate::{FlagellaError, Result, Vec3};

/// The largest angle (rad) a motor may turn in one step: Newton starts from the last
/// configuration with the clamped frame already turned, and beyond about half a radian the
/// twist of the first interior node leaves the range where the iteration converges reliably.
pub const MAX_MOTOR_TURN_PER_STEP: f64 = 0.5;

/// The robot's elastic flagella in a fluid: what a run needs to build its rods.
#[derive(Debug, Clone)]
pub struct ElasticModel {
    /// The robot (mounting, motors, head).
    pub robot: Robot,
    /// One elastic description per flagellum.
    pub elastic: Vec<ElasticFlagellum>,
    /// Hydrodynamic model of the rods' drag.
    pub model: HydroModel,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Segment length (m).
    pub segment_length: f64,
    /// Motors.
    pub spin: SpinSchedule,
    /// Time stepping (`dt` is the rods' implicit step).
    pub time: TimeStepping,
    /// Rod-rod contact, `None`: off.
    pub contact: Option<crate::elastic::contact::ContactModel>,
}

/// The rods of a run and their evolving states.
#[derive(Debug, Clone)]
pub struct ElasticRods {
    /// Stiffness and natural shape of each rod.
    pub rods: Vec<ElasticRod>,
    /// Current state of each rod (lab frame).
    pub states: Vec<RodState>,
    drags: Vec<RftDrag>,
    loads: Vec<Vec<f64>>,
    clamps: Vec<Clamp>,
}

/// The clamped first edge of a rod in the body frame: its nodes, its tangent and the first
/// reference director of the undeformed rod (the material frame at motor angle 0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Clamp {
    x0: Vec3,
    x1: Vec3,
    tangent: Vec3,
    d1: Vec3,
}

/// Where the body frame is: lab `x = rotation (x_B - origin)` (the clamped head: identity
/// about the COG; the pivot: `R_y(beta)` about the pivot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadPose {
    /// Body to lab rotation.
    pub rotation: nalgebra::UnitQuaternion<f64>,
    /// The body-frame point at the lab origin (m).
    pub origin: Vec3,
}

impl HeadPose {
    /// The body frame as the lab frame.
    pub fn identity() -> Self {
        HeadPose {
            rotation: nalgebra::UnitQuaternion::identity(),
            origin: Vec3::zeros(),
        }
    }

    /// A body-frame point in the lab.
    pub fn point(&self, x: &Vec3) -> Vec3 {
        self.rotation * (x - self.origin)
    }
}

impl ElasticModel {
    /// Range checks: the parts, one elastic description per flagellum, a clamp on each
    /// helix's shaft, and a time step the implicit scheme can take.
    pub fn validate(&self) -> Result<()> {
        super::validate_parts(&self.time, &self.spin, &self.robot)?;
        if self.elastic.len() != self.robot.count() {
            return Err(FlagellaError::invalid(
                "flagellum.elastic",
                format!(
                    "{} of {} flagella elastic",
                    self.elastic.len(),
                    self.robot.count()
                ),
                "give [flagellum.elastic] for every flagellum or for none (mixed rigid and elastic \
                 flagella are not supported)",
            ));
        }
        for (j, (e, f)) in self.elastic.iter().zip(&self.robot.flagella).enumerate() {
            if e.shape == ElasticShape::Helix && f.design.shaft_length <= 0.0 {
                return Err(FlagellaError::invalid(
                    format!("flagellum[{j}].shaft_length"),
                    f.design.shaft_length,
                    "an elastic helix is clamped to the head by its shaft: must be > 0 m",
                ));
            }
        }
        let turn = self.spin.max_abs() * self.time.dt;
        if turn > MAX_MOTOR_TURN_PER_STEP {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.time.dt,
                format!(
                    "a step the elastic flagella's implicit scheme can take: the motors turn by at most \
                     {MAX_MOTOR_TURN_PER_STEP} rad per step, so time.dt <= {:.4e} s at the largest rate \
                     {:.4e} rad/s",
                    MAX_MOTOR_TURN_PER_STEP / self.spin.max_abs(),
                    self.spin.max_abs()
                ),
            ));
        }
        Ok(())
    }

    /// The undeformed rods at rest at `t = 0`, placed in the lab by `pose`.
    pub fn rods(&self, pose: &HeadPose) -> Result<ElasticRods> {
        let coefficients = match self.model {
            HydroModel::Rft(c) => c,
            HydroModel::Rss(_) => RftCoefficients::GrayHancock,
        };
        let mut rods = Vec::new();
        let mut states = Vec::new();
        let mut drags = Vec::new();
        let mut loads = Vec::new();
        let mut clamps = Vec::new();
        for (j, (e, f)) in self.elastic.iter().zip(&self.robot.flagella).enumerate() {
            let (rod, rest): (ElasticRod, RodConfiguration) =
                e.rod(f, self.segment_length, &format!("flagellum[{j}]"))?;
            drags.push(RftDrag {
                coefficients,
                viscosity: self.viscosity,
                wavelength: e.rft_wavelength(f),
            });
            loads.push(tip_load(rod.dof(), &e.tip_force));
            let clamp = Clamp {
                x0: rest.node(0),
                x1: rest.node(1),
                tangent: rest.frames.tangent[0],
                d1: rest.frames.d1[0],
            };
            // The same rod in the lab: the frames built by space-parallel transport from the
            // rotated first director rotate with it.
            let nodes: Vec<Vec3> = rest.nodes().iter().map(|x| pose.point(x)).collect();
            let config = RodConfiguration::from_nodes(&nodes, Some(pose.rotation * clamp.d1));
            clamps.push(clamp);
            states.push(RodState {
                velocity: vec![0.0; rod.dof()],
                config,
                time: 0.0,
            });
            rods.push(rod);
        }
        Ok(ElasticRods {
            rods,
            states,
            drags,
            loads,
            clamps,
        })
    }

    /// Runs the clamped set-up: the head fixed, the rods turned by their motors; records the
    /// loads on the head, the tips, and snapshots of the deformed rods.
    pub fn simulate_clamped(
        &self,
        frame_every: usize,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<ClampedRun> {
        self.validate()?;
        let pose = HeadPose::identity();
        let mut rods = self.rods(&pose)?;
        let steps = self.time.steps();
        let mut samples = Vec::new();
        let mut frames = Vec::new();
        let zero = vec![Vec3::zeros(); self.robot.count()];
        samples.push(self.sample(&rods, &zero, &zero));
        if frame_every > 0 {
            frames.push(self.frame(&rods, None));
        }
        for n in 1..=steps {
            let report = rods.step(self, &pose)?;
            let (force, torque) = head_loads(&rods, &report);
            if n % self.time.output_every == 0 || n == steps {
                samples.push(self.sample(&rods, &force, &torque));
            }
            if frame_every > 0 && (n % frame_every == 0 || n == steps) {
                frames.push(self.frame(&rods, Some(&report)));
            }
            progress(n, steps);
            crate::interrupt::check()?;
        }
        Ok(ClampedRun { samples, frames })
    }

    fn sample(&self, rods: &ElasticRods, force: &[Vec3], torque: &[Vec3]) -> ClampedSample {
        let time = rods.states[0].time;
        ClampedSample {
            time,
            omega: self.spin.omega(time),
            force: force.to_vec(),
            torque: torque.to_vec(),
            tips: rods.tips(),
            min_gap: rods.min_gap(),
        }
    }

    /// A snapshot of the deformed rods with their force densities on the fluid (the node
    /// forces over their lumped lengths) and the `twist` and `curvature` at the nodes.
    pub(super) fn frame(&self, rods: &ElasticRods, report: Option<&SystemReport>) -> Frame {
        let mut filaments = Vec::new();
        let mut densities = Vec::new();
        let mut point_scalars = Vec::new();
        for (r, (rod, state)) in rods.rods.iter().zip(&rods.states).enumerate() {
            let nodes = state.config.nodes();
            let radius = rod.material.radius;
            let filament = Filament::new(
                nodes.clone(),
                vec![radius; nodes.len()],
                vec![radius; nodes.len() - 1],
            );
            let density = (0..nodes.len())
                .map(|i| {
                    let lumped = 0.5
                        * (if i > 0 {
                            filament.segment_length(i - 1)
                        } else {
                            0.0
                        } + if i + 1 < nodes.len() {
                            filament.segment_length(i)
                        } else {
                            0.0
                        });
                    report.map_or(Vec3::zeros(), |rep| rep.fluid_forces[r][i] / lumped)
                })
                .collect();
            let (twist, curvature) = twist_and_curvature(rod, &state.config);
            point_scalars.push(vec![
                ("twist".to_string(), twist),
                ("curvature".to_string(), curvature),
            ]);
            filaments.push(filament);
            densities.push(density);
        }
        Frame {
            time: rods.states[0].time,
            rotation: nalgebra::UnitQuaternion::identity(),
            translation: Vec3::zeros(),
            filaments,
            densities,
            point_scalars,
        }
    }

    /// The snapshot with the rods taken back to the body frame of the head at `pose`, posed
    /// in the lab by the head's rotation and translation (as the rigid flagella's frames).
    pub(super) fn body_frame(
        &self,
        rods: &ElasticRods,
        pose: &HeadPose,
        report: Option<&SystemReport>,
    ) -> Frame {
        let mut frame = self.frame(rods, report);
        for f in &mut frame.filaments {
            for x in &mut f.nodes {
                *x = pose.rotation.inverse_transform_vector(x) + pose.origin;
            }
        }
        for d in frame.densities.iter_mut().flatten() {
            *d = pose.rotation.inverse_transform_vector(d);
        }
        frame.rotation = pose.rotation;
        frame.translation = -(pose.rotation * pose.origin);
        frame
    }
}

impl ElasticRods {
    /// The RFT resistance and the lumped mass of the rods as they are to rigid motions of
    /// the head: `R_ab = u_a^T D u_b` and `M_ab = u_a^T M u_b`, `D` the rods' RFT drag
    /// matrices, `M` their lumped masses and `u_a` the node velocities `fields[a](x)` of
    /// motion `a` at every node `x` (lab frame; edge angles at rest).
    pub(super) fn rigid_motion_matrices(
        &self,
        fields: &[&dyn Fn(&Vec3) -> Vec3],
        dt: f64,
    ) -> Result<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>)> {
        let k = fields.len();
        let (mut resistance, mut mass) = (nalgebra::DMatrix::zeros(k, k), nalgebra::DMatrix::zeros(k, k));
        for ((rod, state), drag) in self.rods.iter().zip(&self.states).zip(&self.drags) {
            let d = drag.matrix(rod, &state.config)?;
            let lumped = RodStepper::new(
                rod,
                Constraints::clamped_first_edge(rod.dof()),
                vec![0.0; rod.dof()],
                RodDrag::Rft(*drag),
                dt,
            )?;
            let u: Vec<Vec<f64>> = fields
                .iter()
                .map(|field| {
                    let mut u = vec![0.0; rod.dof()];
                    for i in 0..=rod.rest_length.len() {
                        let v = field(&state.config.node(i));
                        u[4 * i..4 * i + 3].copy_from_slice(v.as_slice());
                    }
                    u
                })
                .collect();
            let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
            for (b, ub) in u.iter().enumerate() {
                let dub = d.mul_vec(ub);
                let mub: Vec<f64> = ub.iter().zip(lumped.mass()).map(|(v, m)| v * m).collect();
                for (a, ua) in u.iter().enumerate() {
                    resistance[(a, b)] += dot(ua, &dub);
                    mass[(a, b)] += dot(ua, &mub);
                }
            }
        }
        Ok((resistance, mass))
    }

    /// The tip (last node) of every rod, lab frame (m).
    pub fn tips(&self) -> Vec<Vec3> {
        self.states
            .iter()
            .map(|s| s.config.node(s.config.edge_count()))
            .collect()
    }

    /// The smallest surface gap between two different rods (m; negative: overlap), `None`
    /// for a single rod.
    pub fn min_gap(&self) -> Option<f64> {
        let rods: Vec<&ElasticRod> = self.rods.iter().collect();
        let q: Vec<&[f64]> = self.states.iter().map(|s| s.config.q.as_slice()).collect();
        crate::elastic::contact::assembly::min_gap_between(&rods, &q)
    }

    /// The clamped unknowns of rod `r` at the end of a step to the head `pose` with its motor
    /// turned by `turned`: the first edge's nodes carried by the head, and the material angle
    /// that puts `m1` on the body-frame director turned by `-turned` about the edge (the
    /// rigid spin `-omega direction`), carried by the head.
    fn clamp_targets(&self, r: usize, pose: &HeadPose, turned: f64) -> Vec<(usize, f64)> {
        let c = &self.clamps[r];
        let config = &self.states[r].config;
        let (x0, x1) = (pose.point(&c.x0), pose.point(&c.x1));
        let t_new = (x1 - x0).normalize();
        let t_old = config.frames.tangent[0];
        let (m1_old, _) = config.frames.material(0, config.theta(0));
        let carried = parallel_transport(&m1_old, &t_old, &t_new);
        let wanted = pose.rotation * rotate_about(&c.d1, &c.tangent, -turned);
        let theta = config.theta(0) + signed_angle(&carried, &wanted, &t_new);
        vec![
            (0, x0.x),
            (1, x0.y),
            (2, x0.z),
            (3, theta),
            (4, x1.x),
            (5, x1.y),
            (6, x1.z),
        ]
    }

    /// One implicit step of all rods with the first edges clamped to the head at `pose`
    /// (its place at the end of the step) and turned by the motors.
    pub fn step(&mut self, model: &ElasticModel, pose: &HeadPose) -> Result<SystemReport> {
        let dt = model.time.dt;
        let steppers = self
            .rods
            .iter()
            .zip(&self.drags)
            .zip(&self.loads)
            .map(|((rod, drag), load)| {
                RodStepper::new(
                    rod,
                    Constraints::clamped_first_edge(rod.dof()),
                    load.clone(),
                    RodDrag::Rft(*drag),
                    dt,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let rss = match model.model {
            HydroModel::Rss(options) => Some(options),
            HydroModel::Rft(_) => None,
        };
        let t = self.states[0].time + dt;
        let turned = model.spin.turned(t);
        let prescribed: Vec<Vec<(usize, f64)>> = turned
            .iter()
            .enumerate()
            .map(|(r, a)| self.clamp_targets(r, pose, *a))
            .collect();
        // With contact on, the rods touch the head too, at its pose at the end of the step.
        let head = model.contact.map(|_| HeadObstacle {
            shape: model.robot.head.shape,
            rotation: pose.rotation,
            origin: pose.origin,
        });
        RodSystem {
            steppers,
            rss,
            contact: model.contact,
            head,
        }
        .step(&mut self.states, &prescribed)
    }
}

/// Force and torque about the body origin (the COG) on the head from each rod: minus the
/// constraint force on its clamped first edge, plus the reaction to the rod's contact with
/// the head ([`SystemReport::head_contact`]).
pub fn head_loads(rods: &ElasticRods, report: &SystemReport) -> (Vec<Vec3>, Vec<Vec3>) {
    let mut force = Vec::new();
    let mut torque = Vec::new();
    for (state, fc) in rods.states.iter().zip(&report.constraint_forces) {
        let f0 = Vec3::new(fc[0], fc[1], fc[2]);
        let f1 = Vec3::new(fc[4], fc[5], fc[6]);
        let (x0, x1) = (state.config.node(0), state.config.node(1));
        let t0 = state.config.frames.tangent[0];
        force.push(-(f0 + f1));
        torque.push(-(x0.cross(&f0) + x1.cross(&f1) + fc[3] * t0));
    }
    for ((f, t), (contact_force, contact_torque)) in
        force.iter_mut().zip(&mut torque).zip(&report.head_contact)
    {
        *f += contact_force;
        *t += contact_torque;
    }
    (force, torque)
}
