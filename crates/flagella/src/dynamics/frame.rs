//! A snapshot of the robot for visualisation: the body-frame flagella with their force
//! densities and the pose that maps the body frame to the inertial one.

use crate::geometry::Filament;
use crate::Vec3;

/// A body-frame snapshot with the pose `x_I = rotation x_B + translation`.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Time (s).
    pub time: f64,
    /// Orientation of the body (body to inertial).
    pub rotation: nalgebra::UnitQuaternion<f64>,
    /// Inertial position of the body-frame origin (m).
    pub translation: Vec3,
    /// Flagella, body frame.
    pub filaments: Vec<Filament>,
    /// Force densities exerted on the fluid (N/m) at their nodes.
    pub densities: Vec<Vec<Vec3>>,
    /// Named per-node scalars of each flagellum (elastic flagella: `twist`, rad/m, and
    /// `curvature`, 1/m); empty for rigid flagella.
    pub point_scalars: Vec<Vec<(String, Vec<f64>)>>,
}
