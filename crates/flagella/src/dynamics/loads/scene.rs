//! The body-frame loads with the head as a surface and/or a no-slip plane wall in the
//! flagella's Stokes solve (docs/bodies.md sections 5 and 8).
//!
//! One [`SceneSystem`] holds the flagella at the requested phases, the head surface when
//! `[head] hydrodynamics = "surface"` ([`crate::body::Head::surface_body`]) and the wall,
//! given in the body frame at the robot's current pose. Its velocities are prescribed:
//!
//! * unit spin of flagellum `j`: `e_j x (x - a_j)` on its nodes, every other node and the
//!   head at rest (the loads are linear in the rates, as in [`super::response_from_system`]);
//! * the six unit rigid motions `U + Omega x (x - c)` of the whole robot about the
//!   reference `c`, when a resistance is needed.
//!
//! The load on each part is minus its total on the fluid. The grand resistance of the whole
//! robot splits by where the forces act: the flagella's share is the coupled model's
//! `resistance`, the head's share ([`HeadLoads::resistance`]) replaces the fitted drag
//! `C_t`, `C_r` of the drag model. The head also feels the flow the spinning flagella drive
//! ([`HeadLoads::force`], [`HeadLoads::torque`]).

use super::{LoadRequest, PhaseResponse};
use crate::body::Robot;
use crate::error::ConfigError;
use crate::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use crate::hydro::wall::Wall;
use crate::hydro::{HydroModel, RssOptions};
use crate::{FlagellaError, Mat6, Result, Vec3};

/// The head surface's loads at one set of phases.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadLoads {
    /// `force[j]`: force on the head from the fluid per unit `omega_j` (N s/rad), body frame.
    pub force: Vec<Vec3>,
    /// `torque[j]`: torque on the head about the reference per unit `omega_j` (N m s/rad).
    pub torque: Vec<Vec3>,
    /// The head's share of the robot's resistance about the reference (body frame): `[F; T]`
    /// on the head `= -K_head [U; Omega]` for a rigid motion of the whole robot.
    pub resistance: Mat6,
}

/// The RSS options of a scene solve: the model must be RSS.
pub fn scene_options(model: &HydroModel) -> Result<RssOptions> {
    match *model {
        HydroModel::Rss(options) => Ok(options),
        _ => Err(FlagellaError::invalid(
            "model",
            model.name(),
            "\"rss\": the head surface (head.hydrodynamics = \"surface\") and the wall need the RSS model",
        )),
    }
}

/// An error of the scene's geometry checks renamed to the run config's keys: the head is
/// body 0 (`body[0].resolution` is `head.resolution`; a head reaching through the wall is
/// `wall.point`).
pub(crate) fn run_config_field(e: FlagellaError) -> FlagellaError {
    match e {
        FlagellaError::Config(ConfigError::InvalidParameter {
            field,
            value,
            allowed,
        }) if field.starts_with("body[0]") => {
            let key = field.trim_start_matches("body[0]").trim_start_matches('.');
            let field = if allowed.contains("wall") && key == "center" {
                "wall.point".to_string()
            } else if key == "center" {
                "head".to_string()
            } else {
                format!("head.{key}")
            };
            FlagellaError::invalid(field, value, allowed)
        }
        other => other,
    }
}

/// The loads of `robot` at `phase` with the head surface (if the head is one) and `wall`
/// (body frame) in the solve (see the module doc).
pub fn scene_response(
    robot: &Robot,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    phase: &[f64],
    request: &LoadRequest,
    wall: Option<Wall>,
) -> Result<PhaseResponse> {
    let mut options = scene_options(model)?;
    options.check_condition = request.check_condition;
    let filaments = robot.flagella_at(phase, segment_length)?;
    let surface = robot.head.is_surface();
    let bodies: Vec<_> = surface.then(|| robot.head.surface_body()).into_iter().collect();
    let scene = Scene::new(&filaments, &bodies, wall, &options).map_err(run_config_field)?;
    let system = SceneSystem::new(scene, &options, viscosity, faer::Par::Seq).map_err(run_config_field)?;
    let n = filaments.len();
    let spin_of = |i: usize, j: usize| {
        if i == j {
            robot.flagella[i].spin_axis()
        } else {
            Vec3::zeros()
        }
    };
    let at_rest = system.rigid_velocities(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros());
    let mut sets: Vec<SceneVelocities> = (0..n)
        .map(|j| SceneVelocities {
            filaments: filaments
                .iter()
                .enumerate()
                .map(|(i, f)| {
                    let spin = spin_of(i, j);
                    let axis_point = robot.flagella[i].position;
                    f.nodes.iter().map(|x| spin.cross(&(x - axis_point))).collect()
                })
                .collect(),
            bodies: at_rest.bodies.clone(),
        })
        .collect();
    let motions = if request.resistance || surface {
        crate::hydro::resistance::unit_motions().to_vec()
    } else {
        Vec::new()
    };
    for (u, w) in &motions {
        sets.push(system.rigid_velocities(u, w, &request.reference));
    }
    let forces = system.solve(&sets)?;
    let c = request.reference;
    let mut force = vec![vec![Vec3::zeros(); n]; n];
    let mut torque = vec![vec![Vec3::zeros(); n]; n];
    for j in 0..n {
        for i in 0..n {
            let (f, t) = system.filament_totals(i, &forces[j], &c, &spin_of(i, j));
            force[i][j] = -f;
            torque[i][j] = -t;
        }
    }
    // Columns of the flagella's and the head's shares of the resistance.
    let mut flagella_k = Mat6::zeros();
    let mut head_k = Mat6::zeros();
    for (col, (_, w)) in motions.iter().enumerate() {
        let set = &forces[n + col];
        let mut sum = (Vec3::zeros(), Vec3::zeros());
        for i in 0..n {
            let (f, t) = system.filament_totals(i, set, &c, w);
            sum = (sum.0 + f, sum.1 + t);
        }
        let head = if surface {
            system.body_totals(0, set, &c)
        } else {
            (Vec3::zeros(), Vec3::zeros())
        };
        for r in 0..3 {
            flagella_k[(r, col)] = sum.0[r];
            flagella_k[(r + 3, col)] = sum.1[r];
            head_k[(r, col)] = head.0[r];
            head_k[(r + 3, col)] = head.1[r];
        }
    }
    let head = surface.then(|| {
        let totals: Vec<_> = (0..n).map(|j| system.body_totals(0, &forces[j], &c)).collect();
        HeadLoads {
            force: totals.iter().map(|(f, _)| -f).collect(),
            torque: totals.iter().map(|(_, t)| -t).collect(),
            resistance: head_k,
        }
    });
    Ok(PhaseResponse {
        force,
        torque,
        resistance: request.resistance.then_some(flagella_k),
        density: forces.into_iter().take(n).map(|f| f.filament_densities).collect(),
        filaments,
        condition: system.condition_estimate(),
        timing: system.timing(),
        head,
    })
}
