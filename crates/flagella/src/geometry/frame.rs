//! The rotation that carries a shape's local `z` axis onto its configured axis.

use crate::Vec3;
use nalgebra::{Rotation3, Unit};

/// Minimal rotation taking `e_z` onto the unit vector `axis`; a half turn about `e_x` when
/// `axis` is (numerically) `-e_z`, so that the result is always well defined.
pub fn axis_rotation(axis: &Vec3) -> Rotation3<f64> {
    let ez = Vec3::z();
    let a = axis.normalize();
    let cos = ez.dot(&a);
    if cos < -1.0 + 1e-14 {
        Rotation3::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI)
    } else if cos > 1.0 - 1e-15 {
        Rotation3::identity()
    } else {
        let rot_axis = Unit::new_normalize(ez.cross(&a));
        Rotation3::from_axis_angle(&rot_axis, cos.clamp(-1.0, 1.0).acos())
    }
}
