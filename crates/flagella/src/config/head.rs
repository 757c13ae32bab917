//! Configuration of the head, `[head]`: its shape (cylinder, sphere, spheroid), mass and
//! inertia, its drag model (the paper's fitted factors, or `hydrodynamics = "surface"`: the
//! head in the flagella's Stokes solve, docs/bodies.md).

use crate::body::head::HeadHydrodynamics;
use crate::body::{Head, HeadShape};
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

/// The head's shape, by its config word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum HeadShapeName {
    /// A cylinder (`radius`, `height`); the paper's head.
    #[default]
    Cylinder,
    /// A sphere (`radius`).
    Sphere,
    /// A prolate spheroid along `z_B` (`semi_major`, `semi_minor`).
    Spheroid,
}

/// `[head]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadConfig {
    /// `"cylinder"` (default), `"sphere"` or `"spheroid"`.
    pub shape: HeadShapeName,
    /// Radius (m): cylinder (default 0.025) and sphere (required).
    pub radius: Option<f64>,
    /// Height (m): cylinder only (default 0.043).
    pub height: Option<f64>,
    /// Semi-axis along `z_B` (m): spheroid only (required).
    pub semi_major: Option<f64>,
    /// Semi-axis across `z_B` (m): spheroid only (required).
    pub semi_minor: Option<f64>,
    /// Mass m (kg). Default 0.1.
    pub mass: f64,
    /// COM offset r_m below the COG (m). Default 0.002.
    pub com_offset: f64,
    /// Paper coupling's translational drag factor C_t. Default 4 (cylinder), 1 (sphere,
    /// spheroid: the exact drag).
    pub c_t: Option<f64>,
    /// Paper coupling's rotational drag factor C_r. Default 2.3 (cylinder), 1 otherwise.
    pub c_r: Option<f64>,
    /// Coupled model's head-only C_t; default: the sphere of equal volume (cylinder), 1.
    pub c_t_coupled: Option<f64>,
    /// Coupled model's head-only C_r; default: the sphere of equal volume (cylinder), 1.
    pub c_r_coupled: Option<f64>,
    /// Gravity g (m/s^2). Default 9.8.
    pub gravity: f64,
    /// Moments of inertia about the body axes (kg m^2); default: the solid shape.
    #[serde(deserialize_with = "super::arrays::exact_option")]
    pub inertia: Option<[f64; 3]>,
    /// `"drag"` (default: fitted `C_t`, `C_r`) or `"surface"` (in the Stokes solve, docs/bodies.md).
    #[serde(skip_serializing_if = "HeadHydrodynamics::is_drag")]
    pub hydrodynamics: HeadHydrodynamics,
    /// Head-surface force cells per quarter circumference (cylinder) or cube-face edge, in
    /// [3, 40]; default 6 (`hydrodynamics = "surface"`, `flagella flow`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolution: Option<usize>,
}

impl Default for HeadConfig {
    fn default() -> Self {
        let h = Head::paper();
        HeadConfig {
            shape: HeadShapeName::Cylinder,
            radius: None,
            height: None,
            semi_major: None,
            semi_minor: None,
            mass: h.mass,
            com_offset: h.com_offset,
            c_t: None,
            c_r: None,
            c_t_coupled: None,
            c_r_coupled: None,
            gravity: h.gravity,
            inertia: None,
            hydrodynamics: HeadHydrodynamics::Drag,
            resolution: None,
        }
    }
}

/// Rejects `key` if `present`, naming the shape.
fn reject(field: &str, key: &str, present: bool, what: &str) -> Result<()> {
    if present {
        Err(FlagellaError::invalid(
            format!("{field}.{key}"),
            "given",
            format!("is not a key of {what}"),
        ))
    } else {
        Ok(())
    }
}

/// Requires `value`, naming the shape.
fn require(field: &str, key: &str, value: Option<f64>, what: &str) -> Result<f64> {
    value.ok_or_else(|| {
        FlagellaError::invalid(
            format!("{field}.{key}"),
            "missing",
            format!("is required for {what}"),
        )
    })
}

impl HeadConfig {
    /// The head.
    pub fn head(&self) -> Result<Head> {
        let what = format!("shape = \"{}\"", self.shape_name());
        let shape = match self.shape {
            HeadShapeName::Cylinder => {
                reject("head", "semi_major", self.semi_major.is_some(), &what)?;
                reject("head", "semi_minor", self.semi_minor.is_some(), &what)?;
                let paper = Head::paper();
                let (radius, height) = match paper.shape {
                    HeadShape::Cylinder { radius, height } => (radius, height),
                    _ => unreachable!("the paper's head is a cylinder"),
                };
                HeadShape::Cylinder {
                    radius: self.radius.unwrap_or(radius),
                    height: self.height.unwrap_or(height),
                }
            }
            HeadShapeName::Sphere => {
                reject("head", "height", self.height.is_some(), &what)?;
                reject("head", "semi_major", self.semi_major.is_some(), &what)?;
                reject("head", "semi_minor", self.semi_minor.is_some(), &what)?;
                HeadShape::Sphere {
                    radius: require("head", "radius", self.radius, &what)?,
                }
            }
            HeadShapeName::Spheroid => {
                reject("head", "radius", self.radius.is_some(), &what)?;
                reject("head", "height", self.height.is_some(), &what)?;
                HeadShape::Spheroid {
                    semi_major: require("head", "semi_major", self.semi_major, &what)?,
                    semi_minor: require("head", "semi_minor", self.semi_minor, &what)?,
                }
            }
        };
        shape.validate("head")?;
        let mut head = match shape {
            HeadShape::Cylinder { radius, height } => {
                let (c_t, c_r) = shape.default_factors();
                Head::new(
                    radius,
                    height,
                    self.mass,
                    self.com_offset,
                    self.c_t.unwrap_or(c_t),
                    self.c_r.unwrap_or(c_r),
                    self.gravity,
                )
            }
            _ => {
                let mut head = Head::of_shape(shape, self.mass, self.com_offset, self.gravity);
                head.c_t = self.c_t.unwrap_or(head.c_t);
                head.c_r = self.c_r.unwrap_or(head.c_r);
                head
            }
        };
        if let Some(c) = self.c_t_coupled {
            head.c_t_coupled = c;
        }
        if let Some(c) = self.c_r_coupled {
            head.c_r_coupled = c;
        }
        if let Some(i) = self.inertia {
            head.inertia = i;
        }
        if self.hydrodynamics == HeadHydrodynamics::Surface {
            let what = "hydrodynamics = \"surface\" (the surface model predicts the head's drag)";
            let fitted = [self.c_t, self.c_r, self.c_t_coupled, self.c_r_coupled];
            for (key, value) in ["c_t", "c_r", "c_t_coupled", "c_r_coupled"]
                .into_iter()
                .zip(fitted)
            {
                reject("head", key, value.is_some(), what)?;
            }
        }
        head.hydrodynamics = self.hydrodynamics;
        if let Some(n) = self.resolution {
            head.resolution = n;
        }
        head.validate()?;
        Ok(head)
    }

    fn shape_name(&self) -> &'static str {
        match self.shape {
            HeadShapeName::Cylinder => "cylinder",
            HeadShapeName::Sphere => "sphere",
            HeadShapeName::Spheroid => "spheroid",
        }
    }
}
