//! `[[body]]` (rigid body surfaces in the Stokes solve) and `[wall]` (a no-slip plane wall)
//! tables of resistance configs (docs/bodies.md).

use crate::geometry::surface::{Body, BodyShape, DEFAULT_REFINEMENT};
use crate::hydro::wall::Wall;
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};

/// The shape of a `[[body]]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyShapeName {
    /// A sphere (`radius`).
    Sphere,
    /// A spheroid (`semi_major` along the axis, `semi_minor` across).
    Spheroid,
    /// A flat-capped circular cylinder (`radius`, `height`).
    Cylinder,
}

/// Default force cells per cube-face edge: 216 cells on a sphere, drag within 0.3 % and
/// rotation within 0.5 % of the exact values (docs/bodies.md).
pub const DEFAULT_RESOLUTION: usize = 6;

/// Default regularization of the surface Stokeslets as a fraction of the force-cell size
/// (small: the method's error is then set by the quadrature, docs/bodies.md).
pub const DEFAULT_EPSILON_OVER_CELL: f64 = 0.005;

/// One `[[body]]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// `"sphere"`, `"spheroid"` or `"cylinder"`.
    pub shape: BodyShapeName,
    /// Radius (m). Sphere and cylinder.
    pub radius: Option<f64>,
    /// Length along the axis, caps included (m). Cylinder only.
    pub height: Option<f64>,
    /// Semi-axis along the axis (m). Spheroid only.
    pub semi_major: Option<f64>,
    /// Semi-axis across the axis (m). Spheroid only.
    pub semi_minor: Option<f64>,
    /// Centre (m). Default the origin.
    #[serde(default, deserialize_with = "super::arrays::exact")]
    pub center: [f64; 3],
    /// Axis. Default `[0, 0, 1]`.
    #[serde(default = "default_axis", deserialize_with = "super::arrays::exact")]
    pub axis: [f64; 3],
    /// Force cells per cube-face edge (sphere, spheroid) or per quarter circumference
    /// (cylinder). Default 6.
    #[serde(default = "default_resolution")]
    pub resolution: usize,
    /// Quadrature cells per force-cell edge. Default 4.
    #[serde(default = "default_refinement")]
    pub quadrature_refinement: usize,
    /// Regularization of the surface Stokeslets (m). Default 0.005 force-cell sizes.
    pub epsilon: Option<f64>,
}

fn default_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

fn default_resolution() -> usize {
    DEFAULT_RESOLUTION
}

fn default_refinement() -> usize {
    DEFAULT_REFINEMENT
}

impl BodyConfig {
    /// A sphere of `radius` at `center` with the default discretisation.
    pub fn sphere(radius: f64, center: [f64; 3]) -> Self {
        BodyConfig {
            shape: BodyShapeName::Sphere,
            radius: Some(radius),
            height: None,
            semi_major: None,
            semi_minor: None,
            center,
            axis: default_axis(),
            resolution: DEFAULT_RESOLUTION,
            quadrature_refinement: DEFAULT_REFINEMENT,
            epsilon: None,
        }
    }

    /// The validated body; `field` (e.g. `body[0]`) prefixes errors.
    pub fn body(&self, field: &str) -> Result<Body> {
        let name = match self.shape {
            BodyShapeName::Sphere => "sphere",
            BodyShapeName::Spheroid => "spheroid",
            BodyShapeName::Cylinder => "cylinder",
        };
        let require = |key: &str, value: Option<f64>| {
            value.ok_or_else(|| {
                FlagellaError::invalid(
                    format!("{field}.{key}"),
                    "missing",
                    format!("is required for shape = \"{name}\""),
                )
            })
        };
        use BodyShapeName::{Cylinder as C, Sphere as S, Spheroid as P};
        let keys: [(&str, bool, &[BodyShapeName]); 4] = [
            ("radius", self.radius.is_some(), &[S, C]),
            ("height", self.height.is_some(), &[C]),
            ("semi_major", self.semi_major.is_some(), &[P]),
            ("semi_minor", self.semi_minor.is_some(), &[P]),
        ];
        for (key, present, shapes) in keys {
            if present && !shapes.contains(&self.shape) {
                return Err(FlagellaError::invalid(
                    format!("{field}.{key}"),
                    "given",
                    format!("is not a key of shape = \"{name}\""),
                ));
            }
        }
        let shape = match self.shape {
            BodyShapeName::Sphere => BodyShape::Sphere {
                radius: require("radius", self.radius)?,
            },
            BodyShapeName::Spheroid => BodyShape::Spheroid {
                semi_major: require("semi_major", self.semi_major)?,
                semi_minor: require("semi_minor", self.semi_minor)?,
            },
            BodyShapeName::Cylinder => BodyShape::Cylinder {
                radius: require("radius", self.radius)?,
                height: require("height", self.height)?,
            },
        };
        let axis = Vec3::from(self.axis);
        let length = axis.norm();
        if !(length.is_finite() && length > 0.0) {
            return Err(FlagellaError::invalid(
                format!("{field}.axis"),
                format!("{:?}", self.axis),
                "a finite non-zero vector",
            ));
        }
        let mut body = Body {
            shape,
            center: Vec3::from(self.center),
            axis: axis / length,
            resolution: self.resolution,
            refinement: self.quadrature_refinement,
            epsilon: 1.0,
        };
        // Lengths first, so that the default epsilon is computed from valid sizes.
        body.epsilon = f64::MIN_POSITIVE;
        body.validate(field)?;
        body.epsilon = match self.epsilon {
            Some(e) => e,
            None => DEFAULT_EPSILON_OVER_CELL * body.cell_size(),
        };
        body.validate(field)?;
        Ok(body)
    }
}

/// The `[wall]` table: a no-slip plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallConfig {
    /// A point of the wall (m).
    #[serde(deserialize_with = "super::arrays::exact")]
    pub point: [f64; 3],
    /// Normal pointing into the fluid.
    #[serde(deserialize_with = "super::arrays::exact")]
    pub normal: [f64; 3],
}

impl WallConfig {
    /// The validated wall.
    pub fn wall(&self) -> Result<Wall> {
        Wall::new(Vec3::from(self.point), Vec3::from(self.normal), "wall")
    }
}
