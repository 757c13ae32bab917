//! Frame kinematics of a discrete rod: parallel transport, signed angles, rotations.
//!
//! Parallel transport `P(t1 -> t2)` is the minimal rotation taking the unit vector `t1` onto
//! `t2`: about the axis `b = t1 x t2 / |t1 x t2|` by the angle between them (Bergou et al.
//! 2008, section 4.2). It maps a vector `u` perpendicular to `t1` onto one perpendicular to
//! `t2` without twist about the tangent. The reference frame of every edge is carried in
//! *time* by this transport from one state to the next ("time-parallel transport", Bergou et
//! al. 2010, section 5), and the reference twist measures, in *space*, the angle between the
//! transported reference director of edge `i-1` and that of edge `i`.

use crate::Vec3;

/// Parallel transport of `u` from the unit tangent `t1` to the unit tangent `t2`.
pub fn parallel_transport(u: &Vec3, t1: &Vec3, t2: &Vec3) -> Vec3 {
    let b = t1.cross(t2);
    let s = b.norm();
    if s < 1e-15 {
        // Tangents (anti)parallel to round-off: for equal tangents nothing moves. Opposite
        // tangents never occur between neighbouring edges or successive states of a rod.
        return *u;
    }
    let b = b / s;
    // Orthonormal frames (t1, b, n1) and (t2, b, n2) with n = b x t; u is expressed in the
    // first and re-assembled in the second.
    let n1 = b.cross(t1);
    let n2 = b.cross(t2);
    u.dot(t1) * t2 + u.dot(&n1) * n2 + u.dot(&b) * b
}

/// Rotation of `v` about the unit axis `axis` by `angle` (Rodrigues' formula).
pub fn rotate_about(v: &Vec3, axis: &Vec3, angle: f64) -> Vec3 {
    let (s, c) = angle.sin_cos();
    v * c + axis.cross(v) * s + axis * (axis.dot(v) * (1.0 - c))
}

/// Signed angle from `u` to `v` about the unit axis `n` (both roughly perpendicular to `n`).
pub fn signed_angle(u: &Vec3, v: &Vec3, n: &Vec3) -> f64 {
    let w = u.cross(v);
    w.dot(n).atan2(u.dot(v))
}

/// A unit vector perpendicular to the unit vector `t`.
pub fn any_perpendicular(t: &Vec3) -> Vec3 {
    let trial = if t.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let p = trial - t * t.dot(&trial);
    p.normalize()
}
