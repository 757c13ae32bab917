//! Contact between the rods and the rigid head: the penalty of [`super::ContactModel`] on the
//! surface gap of every free rod node to the head,
//!
//! `g_i = d(X_i) - r`, `E_h = sum_i E(g_i)`, `X_i = R^T x_i + o`,
//!
//! with `x_i` the node in the lab, `X_i` the same point in the body frame (the head's pose
//! `x = R (X - o)`, [`crate::dynamics::elastic::HeadPose`]), `r` the rod radius and `d` the
//! signed distance to the head's surface (negative inside):
//!
//! * cylinder (radius `r_h`, height `h`, centred on the body origin, axis `z_B`): with
//!   `a = rho - r_h`, `b = |Z| - h/2` (`rho` the distance from the axis), `d = sqrt(a^2 + b^2)`
//!   beyond the rim (`a, b > 0`), else `max(a, b)`: exact;
//! * sphere of radius `a`: `d = |X| - a`, exact;
//! * prolate spheroid (`c` along `z_B`, `b` across): the first-order distance
//!   `d = (q - 1) / |grad q|`, `q = rho^2 / b^2 + Z^2 / c^2`: exact on the surface, with the
//!   surface normal as gradient there, and off it by `O(d^2 kappa)` (`kappa` the surface's
//!   curvature), which at the contact's range (gaps of a few smoothing widths) is a
//!   relative error below `1e-4` for the rods and heads of interest.
//!
//! The node's gradient and its 3 x 3 Hessian come from second-order dual numbers, so the
//! Newton step sees the exact derivatives of this energy; each term touches the three
//! coordinates of one node, so it adds to the rod's banded system without coupling rods.
//! The nodes that the clamp prescribes (the first edge, which starts inside the head) are
//! left out. The head feels the reaction `+dE/dx_i` at each node, a force along the surface
//! normal through the node, so its torque about the lab origin is `x_i x dE/dx_i`.
//!
//! Nodes rather than edges: a node-based gap lets the middle of an edge cut a convex
//! corner of the head by at most `l^2 / (8 R_c)` (edge length `l`, corner radius `R_c`);
//! for the flat faces and the side of the paper's head (the parts the flagella bend onto)
//! the node gap is the edge's.

use super::ContactModel;
use crate::body::head::HeadShape;
use crate::Vec3;
use nalgebra::{Matrix3, SVector, UnitQuaternion};
use num_dual::{hessian, Dual2SVec64, DualNum};

/// The head as an obstacle for the rods, at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadObstacle {
    /// Shape and size (body frame, centred on the body origin, axis `z_B`).
    pub shape: HeadShape,
    /// Body to lab rotation `R`.
    pub rotation: UnitQuaternion<f64>,
    /// The body-frame point at the lab origin, `o` (m).
    pub origin: Vec3,
}

/// The penalty of one rod node against the head.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeContact {
    /// Surface gap `g` (m).
    pub gap: f64,
    /// `E(g)` (J).
    pub energy: f64,
    /// `dE/dx` (N), lab frame.
    pub gradient: Vec3,
    /// `d2E/dx2` (N/m), lab frame.
    pub hessian: Matrix3<f64>,
}

/// `|v|` of a dual number (the branch of its value).
fn abs<T: DualNum<Primitive = f64> + Copy>(v: T) -> T {
    if v.re() < 0.0 {
        -v
    } else {
        v
    }
}

/// The larger of two dual numbers (by value).
fn max<T: DualNum<Primitive = f64> + Copy>(a: T, b: T) -> T {
    if a.re() >= b.re() {
        a
    } else {
        b
    }
}

impl HeadObstacle {
    /// The signed distance `d` (m) of the body-frame point `p` to the head's surface.
    pub fn signed_distance<T: DualNum<Primitive = f64> + Copy>(&self, p: [T; 3]) -> T {
        let [x, y, z] = p;
        match self.shape {
            HeadShape::Cylinder { radius, height } => {
                // A floor far below any length of the problem keeps d(rho) smooth on the axis.
                let floor = 1e-12 * radius;
                let rho = (x * x + y * y + floor * floor).sqrt();
                let a = rho - radius;
                let b = abs(z) - 0.5 * height;
                if a.re() > 0.0 && b.re() > 0.0 {
                    (a * a + b * b).sqrt()
                } else {
                    max(a, b)
                }
            }
            HeadShape::Sphere { radius } => (x * x + y * y + z * z).sqrt() - radius,
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                let (b2, c2) = (semi_minor * semi_minor, semi_major * semi_major);
                let q = (x * x + y * y) / b2 + z * z / c2;
                let grad = ((x * x + y * y) / (b2 * b2) + z * z / (c2 * c2)).sqrt() * 2.0;
                (q - 1.0) / grad
            }
        }
    }

    /// The penalty of a node of radius `radius` at lab point `x`, or `None` beyond the
    /// model's cutoff.
    pub fn node(&self, model: &ContactModel, x: &Vec3, radius: f64) -> Option<NodeContact> {
        let body = self.rotation.inverse_transform_vector(x) + self.origin;
        let gap = self.signed_distance([body.x, body.y, body.z]) - radius;
        if gap > model.cutoff() {
            return None;
        }
        let r = self.rotation.to_rotation_matrix().into_inner();
        let energy_of = |v: SVector<Dual2SVec64<3>, 3>| {
            // X = R^T x + o, row by row with the constant entries of R.
            let local =
                [0, 1, 2].map(|k| v[0] * r[(0, k)] + v[1] * r[(1, k)] + v[2] * r[(2, k)] + self.origin[k]);
            model.energy_of_gap(self.signed_distance(local) - radius)
        };
        let (energy, gradient, hessian) = hessian(energy_of, &SVector::<f64, 3>::new(x.x, x.y, x.z));
        Some(NodeContact {
            gap,
            energy,
            gradient,
            hessian,
        })
    }
}
