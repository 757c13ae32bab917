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
use crate::config::RunProblem;
use crate::geometry::{Body, Filament};
use crate::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use crate::hydro::wall::Wall;
use crate::hydro::HydroModel;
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

impl FlowField {
    /// The largest speed on the grid (m/s).
    pub fn max_speed(&self) -> f64 {
        self.velocity.iter().map(|u| u.norm()).fold(0.0, f64::max)
    }

    /// The grid points' coordinates along x, y and z (m).
    pub fn axes(&self) -> [Vec<f64>; 3] {
        let FlowGrid {
            origin,
            spacing,
            dims,
        } = self.grid;
        [0, 1, 2].map(|a| (0..dims[a]).map(|i| origin[a] + spacing * i as f64).collect())
    }

    /// The field's description in `flow.json` (`time` the flow's time, s).
    pub fn summary(&self, time: f64) -> serde_json::Value {
        let o = self.grid.origin;
        serde_json::json!({
            "time_s": time,
            "grid_origin_m": [o.x, o.y, o.z],
            "grid_spacing_m": self.grid.spacing,
            "grid_dims": self.grid.dims,
            "max_speed_m_per_s": self.max_speed(),
            "head_body_cells": self.head.surface().cells.len(),
            "frame": "body frame (z_B along the head axis), robot held at rest, motors spinning",
        })
    }

    /// Writes the data files of `flagella flow` into `dir`: `flow.vti` (ParaView) and
    /// `flow.json` ([`FlowField::summary`]); returns the summary.
    pub fn write_data(&self, dir: &std::path::Path, time: f64) -> Result<serde_json::Value> {
        crate::io::image_data::write_flow(&dir.join("flow.vti"), self)?;
        let summary = self.summary(time);
        crate::io::atomic::write_json(&dir.join("flow.json"), &summary)?;
        Ok(summary)
    }
}

/// The flow of a run configuration's robot (`flagella flow`): [`robot_flow`] with its RSS
/// options, fluid and discretisation, and its `[wall]` taken into the body frame at the
/// set-up's initial pose ([`crate::config::initial_pose`]).
pub fn problem_flow(problem: &RunProblem, time: f64, points: usize) -> Result<FlowField> {
    let HydroModel::Rss(options) = &problem.model else {
        return Err(FlagellaError::invalid(
            "hydrodynamics.model",
            problem.model.name(),
            "\"rss\": the flow field is that of the regularized Stokeslets",
        ));
    };
    let pose = crate::config::initial_pose(&problem.setup);
    let wall = problem.wall.map(|w| w.transformed(&pose.inverse())).transpose()?;
    robot_flow(
        &problem.robot,
        options,
        problem.viscosity,
        problem.segment_length,
        time,
        points,
        wall,
    )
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
