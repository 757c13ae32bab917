//! The clearance checks of a run with a wall or a head surface (`[wall]`,
//! `[head] hydrodynamics = "surface"`): at the set-up's initial pose, the flagella and the
//! head must lie in the fluid, clear of the wall (docs/bodies.md section 8).

use super::run::Setup;
use crate::body::Robot;
use crate::hydro::scene::Scene;
use crate::hydro::wall::Wall;
use crate::hydro::RssOptions;
use crate::{FlagellaError, Result, Vec3};
use nalgebra::{Isometry3, UnitQuaternion};

/// The robot's initial pose (body to inertial frame) in `setup`: the pivot's
/// `x_I = R_y(beta_0) (x_B - p)`, the free swimmer's `x_I = R(q_0) x_B + x_0`, the clamped
/// robot's identity.
pub fn initial_pose(setup: &Setup) -> Isometry3<f64> {
    match setup {
        Setup::Pivot(p) => {
            let rotation = UnitQuaternion::from_axis_angle(&Vec3::y_axis(), p.initial_pitch);
            Isometry3::from_parts((-(rotation * p.pivot)).into(), rotation)
        }
        Setup::Free(f) => Isometry3::from_parts(f.position.into(), f.orientation),
        Setup::Clamped => Isometry3::identity(),
    }
}

/// Refuses a robot that overlaps `wall` at its initial pose (`wall.point`), and a head
/// surface too close to the wall for its resolution (`head.resolution`).
pub fn check_clearance(robot: &Robot, setup: &Setup, wall: Option<&Wall>, segment_length: f64) -> Result<()> {
    let body_wall = match wall {
        Some(w) => Some(w.transformed(&initial_pose(setup).inverse())?),
        None => None,
    };
    if let Some(w) = &body_wall {
        // The head's lowest point along the normal: the centre's height less the head's
        // extent along the normal (its support function).
        let lowest = w.height(&Vec3::zeros()) - robot.head.shape.extent_along(&w.normal);
        if lowest <= 0.0 {
            return Err(FlagellaError::invalid(
                "wall.point",
                format!("{:?}", wall.map_or([0.0; 3], |w| w.point.into()).as_slice()),
                format!(
                    "the head overlaps the wall at the {} set-up's initial pose (it reaches {:.3e} m \
                     through it): move the wall or the robot into the fluid side of the normal",
                    setup.name(),
                    -lowest
                ),
            ));
        }
    }
    let filaments = robot.flagella_at(&robot.initial_phases(), segment_length)?;
    let bodies: Vec<_> = robot
        .head
        .is_surface()
        .then(|| robot.head.surface_body())
        .into_iter()
        .collect();
    Scene::new(&filaments, &bodies, body_wall, &RssOptions::default())
        .map(|_| ())
        .map_err(|e| {
            let e = crate::dynamics::loads::scene::run_config_field(e);
            match e {
                FlagellaError::Config(crate::error::ConfigError::InvalidParameter {
                    field,
                    value,
                    allowed,
                }) if field == "wall.point" => FlagellaError::invalid(
                    field,
                    format!("{:?}", wall.map_or([0.0; 3], |w| w.point.into()).as_slice()),
                    format!(
                        "at the {} set-up's initial pose: {allowed} (value in the body frame: {value})",
                        setup.name()
                    ),
                ),
                other => other,
            }
        })
}
