//! Filaments and rigid bodies in one Stokes solve, optionally above a no-slip plane wall
//! (docs/bodies.md).
//!
//! The filaments are Regularized Stokeslet Segments (as in [`crate::hydro::rss`]); every
//! rigid body is a surface of force cells carrying a constant force per area, integrated on a
//! finer quadrature mesh (the nearest-neighbour regularized Stokeslet method of Smith 2009,
//! [`crate::geometry::surface`]); a wall adds the regularized image system of Ainley et al.
//! 2008 ([`crate::hydro::wall`]) to every kernel. All unknowns share one dense matrix
//! ([`assemble`]), factorised once (LU with partial pivoting); each rigid motion is then two
//! triangular solves. The grand resistance matrix of the whole set, moving as one rigid body,
//! follows from the six unit motions, as in [`crate::hydro::resistance`].

pub mod assemble;

use super::linear::LuFactor;
use super::resistance::{unit_motions, ResistanceMatrix};
use super::solver::{self, HydroTiming};
use super::system::{segment_epsilons, RssOptions};
use super::totals;
use super::wall::{stokeslet, Wall};
use crate::error::SolveError;
use crate::geometry::{Body, BodySurface, Filament};
use crate::hydro::kernel::batch::{self, BlockEntries, Targets};
use crate::{FlagellaError, Result, Vec3};
use faer::{Mat, Par};
use std::f64::consts::PI;
use std::ops::Range;
use std::time::Instant;

/// Quadrature refinement of the near-field rule over the standard one.
pub const NEAR_REFINEMENT: usize = 4;
/// Targets closer than this many force-cell sizes to a cell's collocation point integrate
/// that cell with the near-field rule.
pub const NEAR_CELLS: f64 = 2.0;

/// A discretised body surface with the quadrature range of each force cell, and the same
/// cells on a [`NEAR_REFINEMENT`] times finer quadrature mesh for nearby targets.
#[derive(Debug, Clone)]
pub struct SurfaceData {
    /// The surface.
    pub surface: BodySurface,
    /// Quadrature points of each force cell.
    pub cell_quadrature: Vec<Range<usize>>,
    /// The surface on the near-field quadrature mesh (the same force cells).
    pub near: BodySurface,
    /// Near-field quadrature points of each force cell.
    pub near_quadrature: Vec<Range<usize>>,
    /// Distance below which a target uses the near rule (m).
    pub near_distance: f64,
}

/// The quadrature points of each cell, in order.
fn cell_ranges(surface: &BodySurface) -> Vec<Range<usize>> {
    let mut ranges = vec![0..0; surface.cells.len()];
    let mut start = 0;
    for (i, q) in surface.quadrature.iter().enumerate() {
        if i + 1 == surface.quadrature.len() || surface.quadrature[i + 1].cell != q.cell {
            ranges[q.cell] = start..i + 1;
            start = i + 1;
        }
    }
    ranges
}

impl SurfaceData {
    fn new(body: &Body) -> Self {
        let surface = body.surface();
        let near = Body {
            refinement: NEAR_REFINEMENT * body.refinement,
            ..body.clone()
        }
        .surface();
        SurfaceData {
            cell_quadrature: cell_ranges(&surface),
            near_quadrature: cell_ranges(&near),
            surface,
            near,
            near_distance: NEAR_CELLS * body.cell_size(),
        }
    }

    /// The quadrature points integrating cell `cell` as seen from `target`.
    pub fn rule(&self, cell: usize, target: &Vec3) -> &[crate::geometry::surface::QuadraturePoint] {
        if (target - self.surface.cells[cell].collocation).norm() < self.near_distance {
            &self.near.quadrature[self.near_quadrature[cell].clone()]
        } else {
            &self.surface.quadrature[self.cell_quadrature[cell].clone()]
        }
    }
}

/// The geometry of a scene: filaments with their segment regularizations, bodies with
/// their surfaces, and the wall.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Filaments.
    pub filaments: Vec<Filament>,
    /// Regularization of every segment (m).
    pub epsilon: Vec<Vec<f64>>,
    /// Rigid bodies.
    pub bodies: Vec<Body>,
    /// Their discretised surfaces.
    pub surfaces: Vec<SurfaceData>,
    /// Regularization of each body's surface Stokeslets (m).
    pub body_epsilon: Vec<f64>,
    /// The wall, if any.
    pub wall: Option<Wall>,
}

/// Smallest gap between a body and another body or the wall, in force-cell sizes: below it
/// the piecewise-constant surface force cannot resolve the lubrication layer.
pub const MIN_GAP_OVER_CELL: f64 = 0.5;

impl Scene {
    /// Validates and discretises a scene: bodies may not overlap each other or a filament,
    /// and nothing may cross the wall.
    pub fn new(
        filaments: &[Filament],
        bodies: &[Body],
        wall: Option<Wall>,
        options: &RssOptions,
    ) -> Result<Self> {
        let epsilon = segment_epsilons(filaments, &options.regularization)?;
        for (i, b) in bodies.iter().enumerate() {
            b.validate(&format!("body[{i}]"))?;
        }
        let surfaces: Vec<SurfaceData> = bodies.iter().map(SurfaceData::new).collect();
        check_geometry(filaments, bodies, &surfaces, wall.as_ref())?;
        Ok(Scene {
            filaments: filaments.to_vec(),
            epsilon,
            body_epsilon: bodies.iter().map(|b| b.epsilon).collect(),
            bodies: bodies.to_vec(),
            surfaces,
            wall,
        })
    }

    /// Filament nodes.
    pub fn filament_nodes(&self) -> usize {
        self.filaments.iter().map(|f| f.node_count()).sum()
    }

    /// Force cells of all bodies.
    pub fn body_cells(&self) -> usize {
        self.surfaces.iter().map(|s| s.surface.cells.len()).sum()
    }
}

/// The overlap and wall checks of [`Scene::new`].
fn check_geometry(
    filaments: &[Filament],
    bodies: &[Body],
    surfaces: &[SurfaceData],
    wall: Option<&Wall>,
) -> Result<()> {
    for (i, (bi, si)) in bodies.iter().zip(surfaces).enumerate() {
        for (j, bj) in bodies.iter().enumerate().filter(|&(j, _)| j != i) {
            let gap = si
                .surface
                .quadrature
                .iter()
                .map(|q| bj.inside_function(&q.point))
                .fold(f64::INFINITY, f64::min);
            if gap <= 0.0 {
                return Err(FlagellaError::invalid(
                    format!("body[{}].center", i.max(j)),
                    format!("{:?}", bodies[i.max(j)].center.as_slice()),
                    format!("bodies {} and {} overlap: move them apart", i.min(j), i.max(j)),
                ));
            }
            let distance = gap * bj.length_scale();
            let cell = bi.cell_size().max(bj.cell_size());
            if distance < MIN_GAP_OVER_CELL * cell {
                return Err(FlagellaError::invalid(
                    format!("body[{i}].resolution"),
                    bi.resolution as f64,
                    format!(
                        "the gap between bodies {i} and {j} (about {distance:.3e} m) is below half a force cell \
                         ({cell:.3e} m): raise the resolution of both or widen the gap"
                    ),
                ));
            }
        }
        for (fi, f) in filaments.iter().enumerate() {
            if let Some(k) = f.nodes.iter().position(|x| bi.contains(x, 0.0)) {
                return Err(FlagellaError::invalid(
                    format!("body[{i}].center"),
                    format!("{:?}", bi.center.as_slice()),
                    format!("filament {fi} (node {k}) lies inside body {i}: move the body or the filament"),
                ));
            }
        }
        if let Some(wall) = wall {
            let lowest = si
                .surface
                .quadrature
                .iter()
                .map(|q| wall.height(&q.point))
                .fold(f64::INFINITY, f64::min);
            if lowest <= 0.0 {
                return Err(FlagellaError::invalid(
                    format!("body[{i}].center"),
                    format!("{:?}", bi.center.as_slice()),
                    format!(
                        "body {i} crosses the wall (reaches {lowest:.3e} m below it): move it into the fluid"
                    ),
                ));
            }
            if lowest < MIN_GAP_OVER_CELL * bi.cell_size() {
                return Err(FlagellaError::invalid(
                    format!("body[{i}].resolution"),
                    bi.resolution as f64,
                    format!(
                        "the gap to the wall ({lowest:.3e} m) is below half a force cell ({:.3e} m): raise the \
                         resolution or widen the gap",
                        bi.cell_size()
                    ),
                ));
            }
        }
    }
    if let Some(wall) = wall {
        for (fi, f) in filaments.iter().enumerate() {
            for (k, (x, r)) in f.nodes.iter().zip(&f.node_radius).enumerate() {
                if wall.height(x) <= *r {
                    return Err(FlagellaError::invalid(
                        "wall.point",
                        format!("{:?}", wall.point.as_slice()),
                        format!(
                            "filament {fi} crosses the wall (node {k} at {:.3e} m from it, radius {r:.3e} m): \
                             move the wall or the robot",
                            wall.height(x)
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Forces of one solve: force densities at the filament nodes (N/m) and the force of every
/// force cell of every body (N), all exerted on the fluid.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneForces {
    /// Per filament, per node (N/m).
    pub filament_densities: Vec<Vec<Vec3>>,
    /// Per body, per force cell (N).
    pub body_forces: Vec<Vec<Vec3>>,
}

/// Velocities prescribed at the filament nodes and at the body collocation points (m/s).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneVelocities {
    /// Per filament, per node.
    pub filaments: Vec<Vec<Vec3>>,
    /// Per body, per force cell.
    pub bodies: Vec<Vec<Vec3>>,
}

/// A scene prepared for solves: the dense matrix factorised.
pub struct SceneSystem {
    scene: Scene,
    viscosity: f64,
    rotlet_correction: bool,
    lu: LuFactor,
    condition: Option<f64>,
    timing: HydroTiming,
}

impl SceneSystem {
    /// Assembles and factorises the scene's matrix. Only the dense solver serves scenes
    /// (`options.solver` must be `auto` or `dense`).
    pub fn new(scene: Scene, options: &RssOptions, viscosity: f64, par: Par) -> Result<Self> {
        crate::error::require_positive("fluid.viscosity", viscosity)?;
        use super::solver::SolverChoice;
        if !matches!(options.solver, SolverChoice::Auto | SolverChoice::Dense) {
            return Err(FlagellaError::invalid(
                "discretization.solver",
                "iterative or fast",
                "\"auto\" or \"dense\": bodies and walls are solved with the dense solver only",
            ));
        }
        let unknowns = 3 * (scene.filament_nodes() + scene.body_cells());
        let bytes = 16.0 * (unknowns as f64).powi(2);
        let limit = options.max_memory.unwrap_or_else(crate::limits::memory_limit);
        crate::limits::require_memory(
            &format!("the dense matrix of {unknowns} unknowns (filaments and bodies)"),
            bytes,
            limit,
            "body.resolution",
            "use a lower body resolution or longer filament segments",
        )?;
        let mut timing = HydroTiming::default();
        let start = Instant::now();
        let a = assemble::assemble(&scene);
        timing.assemble = solver::seconds_since(start);
        let start = Instant::now();
        let lu = LuFactor::new(a, par)?;
        let condition = if options.check_condition {
            let c = lu.condition_estimate();
            if c.is_nan() || c > options.max_condition {
                return Err(SolveError::IllConditioned {
                    condition: c,
                    limit: options.max_condition,
                    ratio: scene
                        .filaments
                        .iter()
                        .zip(&scene.epsilon)
                        .flat_map(|(f, e)| (0..f.segment_count()).map(move |k| f.segment_length(k) / e[k]))
                        .fold(f64::INFINITY, f64::min),
                    min_ratio: 0.5,
                }
                .into());
            }
            Some(c)
        } else {
            None
        };
        timing.factor = solver::seconds_since(start);
        timing.total = timing.assemble + timing.factor;
        Ok(SceneSystem {
            scene,
            viscosity,
            rotlet_correction: options.rotlet_correction,
            lu,
            condition,
            timing,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Estimated 1-norm condition number (None if not checked).
    pub fn condition_estimate(&self) -> Option<f64> {
        self.condition
    }

    /// Unknowns of the linear system.
    pub fn unknowns(&self) -> usize {
        self.lu.dim()
    }

    /// Time spent assembling and factorising.
    pub fn timing(&self) -> HydroTiming {
        self.timing
    }

    /// Velocities of a rigid motion `U + Omega x (x - about)` of every filament and body.
    pub fn rigid_velocities(
        &self,
        velocity: &Vec3,
        angular_velocity: &Vec3,
        about: &Vec3,
    ) -> SceneVelocities {
        let u = |x: &Vec3| velocity + angular_velocity.cross(&(x - about));
        SceneVelocities {
            filaments: self
                .scene
                .filaments
                .iter()
                .map(|f| f.nodes.iter().map(u).collect())
                .collect(),
            bodies: self
                .scene
                .surfaces
                .iter()
                .map(|s| s.surface.cells.iter().map(|c| u(&c.collocation)).collect())
                .collect(),
        }
    }

    /// The forces on the fluid for each set of prescribed velocities (one factorisation).
    pub fn solve(&self, velocities: &[SceneVelocities]) -> Result<Vec<SceneForces>> {
        let n = self.unknowns();
        let scale = 8.0 * PI * self.viscosity;
        let mut rhs = Mat::<f64>::zeros(n, velocities.len());
        for (col, set) in velocities.iter().enumerate() {
            let all = set.filaments.iter().flatten().chain(set.bodies.iter().flatten());
            for (m, u) in all.enumerate().take(n / 3) {
                for c in 0..3 {
                    rhs[(3 * m + c, col)] = scale * u[c];
                }
            }
        }
        self.lu.solve_in_place(rhs.as_mut());
        let at =
            |col: usize, m: usize| Vec3::new(rhs[(3 * m, col)], rhs[(3 * m + 1, col)], rhs[(3 * m + 2, col)]);
        Ok((0..velocities.len())
            .map(|col| {
                let mut m = 0;
                let filament_densities = self
                    .scene
                    .filaments
                    .iter()
                    .map(|f| {
                        (0..f.node_count())
                            .map(|_| {
                                m += 1;
                                at(col, m - 1)
                            })
                            .collect()
                    })
                    .collect();
                let body_forces = self
                    .scene
                    .surfaces
                    .iter()
                    .map(|s| {
                        s.surface
                            .cells
                            .iter()
                            .map(|c| {
                                m += 1;
                                at(col, m - 1) * c.area.sqrt()
                            })
                            .collect()
                    })
                    .collect();
                SceneForces {
                    filament_densities,
                    body_forces,
                }
            })
            .collect())
    }

    /// Force and torque about `about` on the fluid from body `index`.
    pub fn body_totals(&self, index: usize, forces: &SceneForces, about: &Vec3) -> (Vec3, Vec3) {
        let cells = &self.scene.surfaces[index].surface.cells;
        let mut force = Vec3::zeros();
        let mut torque = Vec3::zeros();
        for (cell, f) in cells.iter().zip(&forces.body_forces[index]) {
            force += f;
            torque += (cell.centroid - about).cross(f);
        }
        (force, torque)
    }

    /// Force and torque about `about` on the fluid from filament `index`, with the rotlet
    /// torque of `angular_velocity` when the correction is on.
    pub fn filament_totals(
        &self,
        index: usize,
        forces: &SceneForces,
        about: &Vec3,
        angular_velocity: &Vec3,
    ) -> (Vec3, Vec3) {
        let f = &self.scene.filaments[index];
        let density = &forces.filament_densities[index];
        let force = totals::total_force(f, density);
        let mut torque = totals::total_torque(f, density, about);
        if self.rotlet_correction {
            torque += totals::rotlet_torque(f, angular_velocity, self.viscosity);
        }
        (force, torque)
    }

    /// Total force and torque on the fluid from everything.
    pub fn totals(&self, forces: &SceneForces, about: &Vec3, angular_velocity: &Vec3) -> (Vec3, Vec3) {
        let mut sum = (Vec3::zeros(), Vec3::zeros());
        for i in 0..self.scene.filaments.len() {
            let (f, t) = self.filament_totals(i, forces, about, angular_velocity);
            sum = (sum.0 + f, sum.1 + t);
        }
        for i in 0..self.scene.bodies.len() {
            let (f, t) = self.body_totals(i, forces, about);
            sum = (sum.0 + f, sum.1 + t);
        }
        sum
    }

    /// The 6x6 resistance matrix of the whole scene moving as one rigid body about
    /// `reference_point`.
    pub fn resistance_matrix(&self, reference_point: &Vec3) -> Result<ResistanceMatrix> {
        let motions = unit_motions();
        let sets: Vec<_> = motions
            .iter()
            .map(|(u, w)| self.rigid_velocities(u, w, reference_point))
            .collect();
        let forces = self.solve(&sets)?;
        Ok(crate::hydro::resistance::from_unit_motion_totals(
            reference_point,
            forces
                .iter()
                .zip(&motions)
                .map(|(set, (_, w))| self.totals(set, reference_point, w)),
        ))
    }

    /// The fluid velocity (m/s) at `points` driven by `forces`: every segment, surface
    /// quadrature point and wall image. Points inside a body or a filament see the
    /// regularized, not the physical, field.
    pub fn velocity(&self, forces: &SceneForces, points: &[Vec3]) -> Vec<Vec3> {
        let scene = &self.scene;
        let targets = Targets::new(points);
        let mut u = vec![Vec3::zeros(); points.len()];
        let mut entries = BlockEntries::default();
        for (fi, f) in scene.filaments.iter().enumerate() {
            let density = &forces.filament_densities[fi];
            for k in 0..f.segment_count() {
                let (a, b) = (&f.nodes[k], &f.nodes[k + 1]);
                let eps = scene.epsilon[fi][k];
                batch::segment_blocks(&targets, a, b, eps, &mut entries);
                for (m, um) in u.iter_mut().enumerate() {
                    for i in 0..3 {
                        for j in 0..3 {
                            let e = batch::entry(i, j);
                            um[i] += entries.a1[e][m] * density[k][j] + entries.a2[e][m] * density[k + 1][j];
                        }
                    }
                    if let Some(wall) = &scene.wall {
                        let (i1, i2) = assemble::segment_image(wall, &points[m], a, b, eps);
                        *um += i1 * density[k] + i2 * density[k + 1];
                    }
                }
            }
        }
        for (bi, s) in scene.surfaces.iter().enumerate() {
            let eps = scene.body_epsilon[bi];
            for (index, (cell, force)) in s.surface.cells.iter().zip(&forces.body_forces[bi]).enumerate() {
                let density = force / cell.area;
                for (m, um) in u.iter_mut().enumerate() {
                    let x = &points[m];
                    for q in s.rule(index, x) {
                        let mut k = stokeslet(&(x - q.point), eps);
                        if let Some(wall) = &scene.wall {
                            k += wall.image_kernel(x, &q.point, eps);
                        }
                        *um += k * (density * q.weight);
                    }
                }
            }
        }
        let scale = 1.0 / (8.0 * PI * self.viscosity);
        u.iter().map(|v| v * scale).collect()
    }
}
