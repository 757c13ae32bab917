//! The flow field around a held robot (docs/bodies.md section 6).
//!
//! At time `t` every flagellum is at the phase its motor has turned to,
//! `phi_i(t) = phi_i(0) + int_0^t omega_i dt`, and spins at `omega_i(t)` about its own axis;
//! the head is a
//! regularized Stokeslet surface ([`crate::hydro::scene`]) held at rest with the robot
//! (the quasi-steady flow of the motors alone; the robot's own motion is not included).
//! The solve gives the forces on the fluid, and the velocity at any point is the sum of
//! every segment's and surface cell's regularized Stokeslets:
//!
//! ```text
//! 8 pi mu u(x) = sum_k (A1 f_k + A2 f_{k+1}) + sum_q S_eps(x - X_q) f_q w_q
//! ```
//!
//! Points inside the head, and beyond the wall (`[wall]`, given here in the body frame),
//! are set to zero (the fluid there is not physical).

use crate::body::head::HeadShape;
use crate::body::Robot;
use crate::geometry::{Body, Filament};
use crate::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use crate::hydro::wall::Wall;
use crate::hydro::RssOptions;
use crate::{FlagellaError, Result, Vec3};

/// A uniform grid: `dims[0] x dims[1] x dims[2]` points from `origin` with `spacing`, x
/// fastest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowGrid {
    /// First point (m).
    pub origin: Vec3,
    /// Distance between neighbours (m).
    pub spacing: f64,
    /// Points along x, y, z.
    pub dims: [usize; 3],
}

impl FlowGrid {
    /// The points, x fastest, then y, then z.
    pub fn points(&self) -> Vec<Vec3> {
        let [nx, ny, nz] = self.dims;
        let mut out = Vec::with_capacity(nx * ny * nz);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    out.push(self.origin + self.spacing * Vec3::new(i as f64, j as f64, k as f64));
                }
            }
        }
        out
    }
}

/// A velocity field on a grid with the geometry that drives it.
#[derive(Debug, Clone)]
pub struct FlowField {
    /// The grid.
    pub grid: FlowGrid,
    /// Velocity at every grid point (m/s), in [`FlowGrid::points`] order.
    pub velocity: Vec<Vec3>,
    /// The flagella at time `t` (body frame).
    pub filaments: Vec<Filament>,
    /// The head surface.
    pub head: Body,
}

/// The head as a body surface at resolution `resolution` ([`HeadShape::surface_body`]).
pub fn head_body(shape: &HeadShape, resolution: usize) -> Body {
    shape.surface_body(resolution)
}

/// Largest number of grid points along one axis.
pub const MAX_POINTS_PER_AXIS: usize = 200;

/// The flow around `robot` held at rest at time `time` (s), on a grid of about `points`
/// points along the robot's length, covering the robot with a margin of one head size; the
/// head a surface at its `resolution`, `wall` (body frame) a no-slip plane.
pub fn robot_flow(
    robot: &Robot,
    options: &RssOptions,
    viscosity: f64,
    segment_length: f64,
    time: f64,
    points: usize,
    wall: Option<Wall>,
) -> Result<FlowField> {
    crate::limits::require_in("flow.time", time, 0.0, 1e9, "s")?;
    if !(4..=MAX_POINTS_PER_AXIS).contains(&points) {
        return Err(FlagellaError::invalid(
            "flow.points",
            points as f64,
            format!("an integer in [4, {MAX_POINTS_PER_AXIS}] (grid points along the robot)"),
        ));
    }
    let turned: Vec<f64> = robot.flagella.iter().map(|f| f.motor.turned(time)).collect();
    let filaments = robot.flagella_at(&robot.phase_after(&turned), segment_length)?;
    let head = robot.head.surface_body();
    let scene = Scene::new(&filaments, std::slice::from_ref(&head), wall, options)
        .map_err(crate::dynamics::loads::scene::run_config_field)?;
    let system = SceneSystem::new(scene, options, viscosity, faer::Par::Seq)?;
    let spin = SceneVelocities {
        filaments: robot
            .flagella
            .iter()
            .zip(&filaments)
            .map(|(f, nodes)| {
                let w = f.motor.omega(time) * f.direction.normalize();
                nodes.nodes.iter().map(|x| w.cross(&(x - f.position))).collect()
            })
            .collect(),
        bodies: vec![vec![Vec3::zeros(); system.scene().body_cells()]],
    };
    let forces = system
        .solve(&[spin])?
        .pop()
        .ok_or_else(|| FlagellaError::non_finite("the flow solve"))?;
    // The box around everything, with a margin of one head size.
    let margin = head.bounding_radius();
    let mut low = Vec3::repeat(-head.bounding_radius());
    let mut high = Vec3::repeat(head.bounding_radius());
    for x in filaments.iter().flat_map(|f| f.nodes.iter()) {
        low = low.inf(x);
        high = high.sup(x);
    }
    low -= Vec3::repeat(margin);
    high += Vec3::repeat(margin);
    let extent = high - low;
    let spacing = extent.max() / (points - 1) as f64;
    let dims = [0, 1, 2].map(|i| ((extent[i] / spacing).round() as usize + 1).min(MAX_POINTS_PER_AXIS));
    let grid = FlowGrid {
        origin: low,
        spacing,
        dims,
    };
    let grid_points = grid.points();
    let mut velocity = system.velocity(&forces, &grid_points);
    for (u, x) in velocity.iter_mut().zip(&grid_points) {
        if head.contains(x, 0.0) || wall.is_some_and(|w| w.height(x) <= 0.0) {
            *u = Vec3::zeros();
        }
    }
    if velocity.iter().any(|u| !u.iter().all(|c| c.is_finite())) {
        return Err(FlagellaError::non_finite("the flow field"));
    }
    Ok(FlowField {
        grid,
        velocity,
        filaments,
        head,
    })
}
