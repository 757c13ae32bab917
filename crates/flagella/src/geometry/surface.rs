//! Rigid body surfaces (sphere, prolate spheroid, flat-capped cylinder) discretised for the
//! regularized Stokeslet boundary method (docs/bodies.md).
//!
//! A surface is a set of parametric patches `x(u, v)`, `(u, v) in [0, 1]^2`: the six faces
//! of the equiangular cube map (`(tan xi, tan eta, 1)` normalised, `xi, eta in [-pi/4,
//! pi/4]`) for the sphere and the spheroid (the unit sphere scaled by `b, b, a`), and for the
//! cylinder the side `(R cos theta, R sin theta, z)` and two polar caps. Each patch is cut
//! into `n_u x n_v` *force cells* (the `resolution` sets `n`); each force cell is cut again
//! into `m x m` *quadrature cells* (`m` the refinement). The force per area is constant on
//! a force cell (the nearest-neighbour discretisation of Smith 2009, Proc. R. Soc. A 465,
//! 3605, with the neighbour the parent cell), collocated at the force cell's parametric
//! centre; a quadrature cell is a point at its parametric centre with weight its area
//! `int |x_u x x_v| du dv` (3x3 Gauss-Legendre of a central-difference Jacobian; exact to
//! about 1e-9 relative).

use crate::{FlagellaError, Result, Vec3};
use nalgebra::Rotation3;
use std::f64::consts::{FRAC_PI_4, PI};

/// The shape of a rigid body, in its local frame (axis `e_z`, centred at the origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BodyShape {
    /// A sphere of `radius` (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A prolate (or oblate) spheroid with semi-axis `semi_major` along the axis and
    /// `semi_minor` across it (m).
    Spheroid {
        /// Semi-axis along the body axis (m).
        semi_major: f64,
        /// Semi-axis across the body axis (m).
        semi_minor: f64,
    },
    /// A circular cylinder with flat end caps: `radius`, total `height` along the axis (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along the axis, caps included (m).
        height: f64,
    },
}

/// Smallest force cells per cube-face edge (or per quarter circumference): below it the
/// piecewise-constant force cannot represent the surface traction to 10 %.
pub const MIN_RESOLUTION: usize = 3;
/// Largest `resolution`.
pub const MAX_RESOLUTION: usize = 40;
/// Default quadrature cells per force-cell edge.
pub const DEFAULT_REFINEMENT: usize = 4;

/// A rigid body: shape, centre, axis and discretisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Shape in the local frame.
    pub shape: BodyShape,
    /// Centre (m).
    pub center: Vec3,
    /// Unit axis (the local `e_z`).
    pub axis: Vec3,
    /// Force cells per cube-face edge (sphere, spheroid) or per quarter circumference
    /// (cylinder).
    pub resolution: usize,
    /// Quadrature cells per force-cell edge.
    pub refinement: usize,
    /// Regularization `eps` of the surface Stokeslets (m).
    pub epsilon: f64,
}

/// One force cell of a discretised surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceCell {
    /// Collocation point on the surface (m).
    pub collocation: Vec3,
    /// Area-weighted centroid of the cell's quadrature points (the torque arm) (m).
    pub centroid: Vec3,
    /// Area (m^2).
    pub area: f64,
}

/// One quadrature point of a discretised surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraturePoint {
    /// Position (m).
    pub point: Vec3,
    /// Weight: the area of the quadrature cell (m^2).
    pub weight: f64,
    /// Index of the force cell carrying its force.
    pub cell: usize,
}

/// A discretised body surface.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySurface {
    /// Force cells (the unknowns, three per cell).
    pub cells: Vec<ForceCell>,
    /// Quadrature points, grouped by force cell in cell order.
    pub quadrature: Vec<QuadraturePoint>,
}

impl BodySurface {
    /// Total area (m^2).
    pub fn area(&self) -> f64 {
        self.cells.iter().map(|c| c.area).sum()
    }
}

type PatchMap = Box<dyn Fn(f64, f64) -> Vec3>;

impl Body {
    /// Range checks; `field` (e.g. `body[0]`) prefixes the messages.
    pub fn validate(&self, field: &str) -> Result<()> {
        let length = |key: &str, v: f64| crate::limits::require_length(&format!("{field}.{key}"), v);
        match self.shape {
            BodyShape::Sphere { radius } => {
                length("radius", radius)?;
            }
            BodyShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                length("semi_major", semi_major)?;
                length("semi_minor", semi_minor)?;
                let ratio = semi_major / semi_minor;
                if !(0.1..=10.0).contains(&ratio) {
                    return Err(FlagellaError::invalid(
                        format!("{field}.semi_major"),
                        format!("semi_major / semi_minor = {ratio:.3}"),
                        "an aspect ratio in [0.1, 10] (the cube-map mesh degrades beyond)",
                    ));
                }
            }
            BodyShape::Cylinder { radius, height } => {
                length("radius", radius)?;
                length("height", height)?;
                let ratio = height / radius;
                if !(0.1..=20.0).contains(&ratio) {
                    return Err(FlagellaError::invalid(
                        format!("{field}.height"),
                        format!("height / radius = {ratio:.3}"),
                        "a ratio in [0.1, 20]",
                    ));
                }
            }
        }
        crate::limits::require_point(&format!("{field}.center"), &self.center)?;
        if !(self.axis.iter().all(|a| a.is_finite()) && (self.axis.norm() - 1.0).abs() < 1e-9) {
            return Err(FlagellaError::invalid(
                format!("{field}.axis"),
                format!("{:?}", self.axis.as_slice()),
                "a finite non-zero vector (normalised on input)",
            ));
        }
        if !(MIN_RESOLUTION..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(FlagellaError::invalid(
                format!("{field}.resolution"),
                self.resolution as f64,
                format!(
                    "an integer in [{MIN_RESOLUTION}, {MAX_RESOLUTION}] (force cells per cube-face edge or \
                     quarter circumference); below {MIN_RESOLUTION} the surface force is not resolved"
                ),
            ));
        }
        if !(self.epsilon.is_finite() && self.epsilon > 0.0 && self.epsilon < 0.5 * self.length_scale()) {
            return Err(FlagellaError::invalid(
                format!("{field}.epsilon"),
                self.epsilon,
                "a regularization in (0, half the body size) (m)",
            ));
        }
        if !(1..=12).contains(&self.refinement) {
            return Err(FlagellaError::invalid(
                format!("{field}.quadrature_refinement"),
                self.refinement as f64,
                "an integer in [1, 12] (quadrature cells per force-cell edge)",
            ));
        }
        Ok(())
    }

    /// The radius of the smallest ball about the centre holding the body (m).
    pub fn bounding_radius(&self) -> f64 {
        match self.shape {
            BodyShape::Sphere { radius } => radius,
            BodyShape::Spheroid {
                semi_major,
                semi_minor,
            } => semi_major.max(semi_minor),
            BodyShape::Cylinder { radius, height } => radius.hypot(0.5 * height),
        }
    }

    /// The typical edge of a force cell: a quarter circumference over `resolution` (m).
    pub fn cell_size(&self) -> f64 {
        let around = match self.shape {
            BodyShape::Sphere { radius } => radius,
            BodyShape::Spheroid { semi_minor, .. } => semi_minor,
            BodyShape::Cylinder { radius, .. } => radius,
        };
        0.5 * PI * around / self.resolution as f64
    }

    /// A length of the body: the sphere radius, the semi-major axis, or the cylinder radius
    /// (m).
    pub fn length_scale(&self) -> f64 {
        match self.shape {
            BodyShape::Sphere { radius } => radius,
            BodyShape::Spheroid { semi_major, .. } => semi_major,
            BodyShape::Cylinder { radius, .. } => radius,
        }
    }

    fn rotation(&self) -> Rotation3<f64> {
        super::axis_rotation(&self.axis)
    }

    /// The implicit inside function in the local frame: negative inside, zero on the
    /// surface, positive outside (dimensionless, of order distance / size).
    pub fn inside_function(&self, point: &Vec3) -> f64 {
        let p = self.rotation().inverse() * (point - self.center);
        match self.shape {
            BodyShape::Sphere { radius } => p.norm() / radius - 1.0,
            BodyShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                ((p.x / semi_minor).powi(2) + (p.y / semi_minor).powi(2) + (p.z / semi_major).powi(2)).sqrt()
                    - 1.0
            }
            BodyShape::Cylinder { radius, height } => {
                (p.x.hypot(p.y) / radius - 1.0).max(p.z.abs() / (0.5 * height) - 1.0)
            }
        }
    }

    /// Whether `point` lies inside the body, beyond a relative `margin` of its size.
    pub fn contains(&self, point: &Vec3, margin: f64) -> bool {
        self.inside_function(point) < -margin
    }

    /// The parametric patches in the local frame and their force cells per edge.
    fn patches(&self) -> Vec<(PatchMap, usize, usize)> {
        let n = self.resolution;
        match self.shape {
            BodyShape::Sphere { radius } => cube_faces(Vec3::new(radius, radius, radius), n),
            BodyShape::Spheroid {
                semi_major,
                semi_minor,
            } => cube_faces(Vec3::new(semi_minor, semi_minor, semi_major), n),
            BodyShape::Cylinder { radius, height } => {
                let around = 4 * n;
                let cell = 2.0 * PI * radius / around as f64;
                let along = ((height / cell).round() as usize).max(1);
                let rings = ((radius / cell).round() as usize).max(1);
                let side: PatchMap = Box::new(move |u, v| {
                    let t = 2.0 * PI * u;
                    Vec3::new(radius * t.cos(), radius * t.sin(), height * (v - 0.5))
                });
                let cap = |sign: f64| -> PatchMap {
                    Box::new(move |u, v| {
                        // u around, v radially; the bottom cap reversed so both face outward.
                        let t = 2.0 * PI * u * sign;
                        Vec3::new(radius * v * t.cos(), radius * v * t.sin(), 0.5 * sign * height)
                    })
                };
                vec![
                    (side, around, along),
                    (cap(1.0), around, rings),
                    (cap(-1.0), around, rings),
                ]
            }
        }
    }

    /// The discretised surface in the global frame.
    pub fn surface(&self) -> BodySurface {
        let rotation = self.rotation();
        let m = self.refinement;
        let mut cells = Vec::new();
        let mut quadrature = Vec::new();
        for (map, nu, nv) in self.patches() {
            for i in 0..nu {
                for j in 0..nv {
                    let cell = cells.len();
                    let (du, dv) = (1.0 / nu as f64, 1.0 / nv as f64);
                    let center = map((i as f64 + 0.5) * du, (j as f64 + 0.5) * dv);
                    let (mut area, mut moment) = (0.0, Vec3::zeros());
                    for a in 0..m {
                        for b in 0..m {
                            let (u0, v0) = (
                                (i as f64 + a as f64 / m as f64) * du,
                                (j as f64 + b as f64 / m as f64) * dv,
                            );
                            let (hu, hv) = (du / m as f64, dv / m as f64);
                            let weight = cell_area(&map, u0, v0, hu, hv);
                            let local = map(u0 + 0.5 * hu, v0 + 0.5 * hv);
                            area += weight;
                            moment += weight * local;
                            quadrature.push(QuadraturePoint {
                                point: self.center + rotation * local,
                                weight,
                                cell,
                            });
                        }
                    }
                    cells.push(ForceCell {
                        collocation: self.center + rotation * center,
                        centroid: self.center + rotation * (moment / area),
                        area,
                    });
                }
            }
        }
        BodySurface { cells, quadrature }
    }
}

/// The six equiangular cube-map faces of the ellipsoid with semi-axes `scale`.
fn cube_faces(scale: Vec3, n: usize) -> Vec<(PatchMap, usize, usize)> {
    // Each face: (normal axis, first tangent axis, second tangent axis, sign); tangent
    // orders chosen so that every face is right-handed (outward normal).
    const FACES: [(usize, usize, usize, f64); 6] = [
        (2, 0, 1, 1.0),
        (2, 1, 0, -1.0),
        (0, 1, 2, 1.0),
        (0, 2, 1, -1.0),
        (1, 2, 0, 1.0),
        (1, 0, 2, -1.0),
    ];
    FACES
        .iter()
        .map(|&(normal, t1, t2, sign)| {
            let map: PatchMap = Box::new(move |u, v| {
                let (xi, eta) = ((2.0 * u - 1.0) * FRAC_PI_4, (2.0 * v - 1.0) * FRAC_PI_4);
                let mut p = Vec3::zeros();
                p[normal] = sign;
                p[t1] = xi.tan();
                p[t2] = eta.tan();
                p.normalize().component_mul(&scale)
            });
            (map, n, n)
        })
        .collect()
}

/// `int |x_u x x_v| du dv` over `[u0, u0 + hu] x [v0, v0 + hv]`: 3x3 Gauss-Legendre of a
/// central-difference Jacobian.
fn cell_area(map: &PatchMap, u0: f64, v0: f64, hu: f64, hv: f64) -> f64 {
    const X: f64 = 0.774_596_669_241_483_4;
    const NODES: [(f64, f64); 3] = [
        (0.5 - 0.5 * X, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.5 + 0.5 * X, 5.0 / 18.0),
    ];
    let h = 1e-6;
    let mut area = 0.0;
    for (a, wa) in NODES {
        for (b, wb) in NODES {
            let (u, v) = (u0 + a * hu, v0 + b * hv);
            let xu = (map(u + h * hu, v) - map(u - h * hu, v)) / (2.0 * h);
            let xv = (map(u, v + h * hv) - map(u, v - h * hv)) / (2.0 * h);
            area += wa * wb * xu.cross(&xv).norm();
        }
    }
    area
}
