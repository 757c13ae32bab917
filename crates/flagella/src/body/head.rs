//! The rigid head: shape, mass, inertia, drag and the righting moment of its offset centre
//! of mass (docs/model.md section 3).
//!
//! Shapes, all axisymmetric about `z_B` and centred on the body-frame origin (the COG):
//!
//! * cylinder (the paper's head) of radius `r_h` and height `h`;
//! * sphere of radius `a`;
//! * prolate spheroid with semi-axis `a` along `z_B` and `b < a` across it.
//!
//! Drag (force and torque on the body for a rigid velocity `V`, angular velocity `Omega`):
//!
//! * cylinder, the paper's fitted form: `-C_t 6 pi mu r_h V`, `-C_r 8 pi mu h^3 Omega`
//!   (isotropic; `C_t = 4`, `C_r = 2.3` were fitted to drop and rotation tests of the whole
//!   robot, so they probably absorb the flagella's own drag);
//! * sphere: the exact Stokes drag `6 pi mu a`, `8 pi mu a^3` times `C_t`, `C_r` (default 1);
//! * spheroid: the exact Stokes resistance of a prolate spheroid (Chwang & Wu 1975, also
//!   Kim & Karrila 1991), anisotropic (axial and transverse), times `C_t`, `C_r` (default 1).
//!
//! The rigorous `coupled` model adds the flagella's own resistance, so it uses head-only
//! coefficients: for the cylinder by default those of the sphere of equal volume
//! (`r_eq = (3 r_h^2 h / 4)^(1/3)`: `C_t = r_eq / r_h`, `C_r = (r_eq / h)^3`); for the sphere
//! and spheroid the exact drag (factor 1).
//!
//! Or, with [`HeadHydrodynamics::Surface`] (`[head] hydrodynamics = "surface"`), no fitted
//! drag at all: the head is a regularized Stokeslet surface ([`Head::surface_body`]) in the
//! same Stokes solve as the flagella (docs/bodies.md), so the flagella feel the head, the
//! head feels the flow they drive, and its resistance is predicted.

use crate::geometry::{Body, BodyShape};
use crate::limits::{self, require_length};
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The head's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeadShape {
    /// A solid cylinder along `z_B`.
    Cylinder {
        /// Radius `r_h` (m).
        radius: f64,
        /// Height `h` (m).
        height: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius `a` (m).
        radius: f64,
    },
    /// A prolate spheroid with its long axis along `z_B`.
    Spheroid {
        /// Semi-axis along `z_B` (m).
        semi_major: f64,
        /// Semi-axis across `z_B` (m), smaller than `semi_major`.
        semi_minor: f64,
    },
}

impl HeadShape {
    /// The config word: `cylinder`, `sphere` or `spheroid`.
    pub fn name(&self) -> &'static str {
        match self {
            HeadShape::Cylinder { .. } => "cylinder",
            HeadShape::Sphere { .. } => "sphere",
            HeadShape::Spheroid { .. } => "spheroid",
        }
    }

    /// Half the head's extent along `z_B` (m).
    pub fn half_length(&self) -> f64 {
        match *self {
            HeadShape::Cylinder { height, .. } => 0.5 * height,
            HeadShape::Sphere { radius } => radius,
            HeadShape::Spheroid { semi_major, .. } => semi_major,
        }
    }

    /// The largest distance of the surface from the `z_B` axis (m).
    pub fn lateral_radius(&self) -> f64 {
        match *self {
            HeadShape::Cylinder { radius, .. } => radius,
            HeadShape::Sphere { radius } => radius,
            HeadShape::Spheroid { semi_minor, .. } => semi_minor,
        }
    }

    /// `z_B` of the head's far face (towards the flagella tips) at distance `rho` from the
    /// axis: `h/2` on the cylinder's flat face, the surface of the sphere or spheroid; `None`
    /// beyond the round head's rim.
    pub fn face_height(&self, rho: f64) -> Option<f64> {
        match *self {
            HeadShape::Cylinder { height, .. } => Some(0.5 * height),
            HeadShape::Sphere { radius } => (rho < radius).then(|| (radius * radius - rho * rho).sqrt()),
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => (rho < semi_minor).then(|| semi_major * (1.0 - (rho / semi_minor).powi(2)).sqrt()),
        }
    }

    /// Whether the body-frame point `x` lies strictly inside the head.
    pub fn contains(&self, x: &Vec3) -> bool {
        let rho = (x.x * x.x + x.y * x.y).sqrt();
        match *self {
            HeadShape::Cylinder { radius, height } => rho < radius && x.z.abs() < 0.5 * height,
            HeadShape::Sphere { radius } => x.norm() < radius,
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => (rho / semi_minor).powi(2) + (x.z / semi_major).powi(2) < 1.0,
        }
    }

    /// Solid-body moments of inertia about the body axes through the centre (kg m^2).
    pub fn inertia(&self, mass: f64) -> [f64; 3] {
        match *self {
            HeadShape::Cylinder { radius, height } => {
                let transverse = mass * (3.0 * radius * radius + height * height) / 12.0;
                [transverse, transverse, 0.5 * mass * radius * radius]
            }
            HeadShape::Sphere { radius } => [0.4 * mass * radius * radius; 3],
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                let transverse = mass * (semi_major * semi_major + semi_minor * semi_minor) / 5.0;
                [transverse, transverse, 0.4 * mass * semi_minor * semi_minor]
            }
        }
    }

    /// Default drag factors `(C_t, C_r)` of the paper coupling: the paper's fitted 4 and 2.3
    /// for the cylinder, 1 (the exact drag) for the sphere and spheroid.
    pub fn default_factors(&self) -> (f64, f64) {
        match self {
            HeadShape::Cylinder { .. } => (4.0, 2.3),
            _ => (1.0, 1.0),
        }
    }

    /// Default head-only factors of the coupled model: the equal-volume sphere for the
    /// cylinder, 1 for the sphere and spheroid.
    pub fn default_coupled_factors(&self) -> (f64, f64) {
        match *self {
            HeadShape::Cylinder { radius, height } => Head::sphere_equivalent(radius, height),
            _ => (1.0, 1.0),
        }
    }

    /// Drag per unit factor: translational `[x, y, z]` (N s/m) and rotational `[x, y, z]`
    /// (N m s) coefficients of the body-frame diagonal drag, viscosity `mu`.
    pub fn unit_drag(&self, viscosity: f64) -> ([f64; 3], [f64; 3]) {
        let mu = viscosity;
        match *self {
            HeadShape::Cylinder { radius, height } => {
                ([6.0 * PI * mu * radius; 3], [8.0 * PI * mu * height.powi(3); 3])
            }
            HeadShape::Sphere { radius } => {
                ([6.0 * PI * mu * radius; 3], [8.0 * PI * mu * radius.powi(3); 3])
            }
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                let r = prolate_spheroid_resistance(semi_major, semi_minor, mu);
                (
                    [r.transverse, r.transverse, r.axial],
                    [r.rotation_transverse, r.rotation_transverse, r.rotation_axial],
                )
            }
        }
    }

    /// The head as a rigid body surface centred on the COG along `z_B` with `resolution`
    /// force cells per quarter circumference (cylinder) or cube-face edge, and the default
    /// quadrature and regularization of `[[body]]` tables (docs/bodies.md).
    pub fn surface_body(&self, resolution: usize) -> Body {
        let shape = match *self {
            HeadShape::Cylinder { radius, height } => BodyShape::Cylinder { radius, height },
            HeadShape::Sphere { radius } => BodyShape::Sphere { radius },
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => BodyShape::Spheroid {
                semi_major,
                semi_minor,
            },
        };
        let mut body = Body {
            shape,
            center: Vec3::zeros(),
            axis: Vec3::z(),
            resolution,
            refinement: crate::geometry::surface::DEFAULT_REFINEMENT,
            epsilon: 1.0,
        };
        body.epsilon = crate::config::DEFAULT_EPSILON_OVER_CELL * body.cell_size();
        body
    }

    /// The largest extent of the head from its centre along the unit vector `u` (body
    /// frame, m): its support function, `h/2 |u_z| + r_h |u_perp|` for the cylinder, `a` for
    /// the sphere, `sqrt(a^2 u_z^2 + b^2 |u_perp|^2)` for the spheroid.
    pub fn extent_along(&self, u: &Vec3) -> f64 {
        let along = u.z.abs();
        let across = (u.x * u.x + u.y * u.y).sqrt();
        match *self {
            HeadShape::Cylinder { radius, height } => 0.5 * height * along + radius * across,
            HeadShape::Sphere { radius } => radius,
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => ((semi_major * along).powi(2) + (semi_minor * across).powi(2)).sqrt(),
        }
    }

    /// Range checks; `field` prefixes the key names (`head`).
    pub fn validate(&self, field: &str) -> Result<()> {
        let f = |k: &str| format!("{field}.{k}");
        match *self {
            HeadShape::Cylinder { radius, height } => {
                require_length(&f("radius"), radius)?;
                require_length(&f("height"), height)?;
            }
            HeadShape::Sphere { radius } => {
                require_length(&f("radius"), radius)?;
            }
            HeadShape::Spheroid {
                semi_major,
                semi_minor,
            } => {
                require_length(&f("semi_major"), semi_major)?;
                require_length(&f("semi_minor"), semi_minor)?;
                if semi_minor >= semi_major {
                    return Err(FlagellaError::invalid(
                        f("semi_minor"),
                        semi_minor,
                        format!("must be smaller than semi_major = {semi_major} (a prolate spheroid)"),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The exact Stokes resistance of a prolate spheroid (Chwang & Wu 1975, eqs. for the
/// translating and rotating spheroid; Kim & Karrila 1991, ch. 3): force per speed along and
/// across the axis (N s/m), torque per angular speed about and across the axis (N m s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpheroidResistance {
    /// Translation along the axis.
    pub axial: f64,
    /// Translation across the axis.
    pub transverse: f64,
    /// Rotation about the axis.
    pub rotation_axial: f64,
    /// Rotation about an axis across it.
    pub rotation_transverse: f64,
}

/// [`SpheroidResistance`] of the prolate spheroid with semi-axes `a > b`, viscosity `mu`,
/// eccentricity `e = sqrt(1 - b^2/a^2)`, `L = ln((1 + e)/(1 - e))`:
/// `16 pi mu a e^3 / ((1 + e^2) L - 2 e)` (axial), `32 pi mu a e^3 / (2 e + (3 e^2 - 1) L)`
/// (transverse), `(32/3) pi mu a b^2 e^3 / (2 e - (1 - e^2) L)` (axial rotation),
/// `(32/3) pi mu a^3 e^3 (2 - e^2) / ((1 + e^2) L - 2 e)` (transverse rotation).
pub fn prolate_spheroid_resistance(a: f64, b: f64, mu: f64) -> SpheroidResistance {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let log = ((1.0 + e) / (1.0 - e)).ln();
    SpheroidResistance {
        axial: 16.0 * PI * mu * a * e.powi(3) / ((1.0 + e * e) * log - 2.0 * e),
        transverse: 32.0 * PI * mu * a * e.powi(3) / (2.0 * e + (3.0 * e * e - 1.0) * log),
        rotation_axial: 32.0 / 3.0 * PI * mu * a * b * b * e.powi(3) / (2.0 * e - (1.0 - e * e) * log),
        rotation_transverse: 32.0 / 3.0 * PI * mu * a.powi(3) * e.powi(3) * (2.0 - e * e)
            / ((1.0 + e * e) * log - 2.0 * e),
    }
}

/// How the head enters the hydrodynamics (`[head] hydrodynamics`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum HeadHydrodynamics {
    /// A separate diagonal drag with the factors `C_t`, `C_r` ([`Head::drag`]); the flagella
    /// do not feel the head (the paper's model).
    #[default]
    Drag,
    /// The head discretised as a regularized Stokeslet surface in the flagella's Stokes
    /// solve: its drag, and its interaction with the flagella, are predicted.
    Surface,
}

impl HeadHydrodynamics {
    /// Whether this is the default drag model (left out of written configs, so the sweep
    /// plan hashes and `config_used.toml` of drag-model runs are unchanged).
    pub fn is_drag(&self) -> bool {
        *self == HeadHydrodynamics::Drag
    }

    /// The config word.
    pub fn name(self) -> &'static str {
        match self {
            HeadHydrodynamics::Drag => "drag",
            HeadHydrodynamics::Surface => "surface",
        }
    }
}

/// Default force cells of the head surface per quarter circumference (cylinder) or per
/// cube-face edge (sphere, spheroid): resolutions 4 and 9 change the paper head's drag
/// factors by less than 1 % (docs/bodies.md).
pub const DEFAULT_HEAD_RESOLUTION: usize = 6;

/// Head parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Head {
    /// Shape and size.
    pub shape: HeadShape,
    /// Mass m (kg).
    pub mass: f64,
    /// Distance r_m from the COG to the centre of mass, along `-z_B` (m).
    pub com_offset: f64,
    /// Translational drag factor C_t of the paper coupling.
    pub c_t: f64,
    /// Rotational drag factor C_r of the paper coupling.
    pub c_r: f64,
    /// Head-only C_t used by the coupled model.
    pub c_t_coupled: f64,
    /// Head-only C_r used by the coupled model.
    pub c_r_coupled: f64,
    /// Gravitational acceleration g (m/s^2).
    pub gravity: f64,
    /// Moments of inertia about the body axes through the COG (kg m^2).
    pub inertia: [f64; 3],
    /// Fitted drag or a surface in the Stokes solve.
    pub hydrodynamics: HeadHydrodynamics,
    /// Force cells of the head surface per quarter circumference (cylinder) or cube-face
    /// edge (sphere, spheroid), for the surface model and `flagella flow`.
    pub resolution: usize,
}

impl Head {
    /// The paper's head (Table I): a cylinder with r_h = 25 mm, h = 43 mm, m = 0.1 kg,
    /// r_m = 2 mm, C_t = 4, C_r = 2.3, g = 9.8, solid-cylinder inertia.
    pub fn paper() -> Self {
        Head::new(25e-3, 43e-3, 0.1, 2e-3, 4.0, 2.3, 9.8)
    }

    /// A cylindrical head with solid-cylinder inertia and volume-equivalent-sphere coupled
    /// coefficients.
    pub fn new(
        radius: f64,
        height: f64,
        mass: f64,
        com_offset: f64,
        c_t: f64,
        c_r: f64,
        gravity: f64,
    ) -> Self {
        let shape = HeadShape::Cylinder { radius, height };
        Head {
            c_t,
            c_r,
            ..Head::of_shape(shape, mass, com_offset, gravity)
        }
    }

    /// A head of any shape with that shape's default factors and solid-body inertia.
    pub fn of_shape(shape: HeadShape, mass: f64, com_offset: f64, gravity: f64) -> Self {
        let (c_t, c_r) = shape.default_factors();
        let (c_t_coupled, c_r_coupled) = shape.default_coupled_factors();
        Head {
            shape,
            mass,
            com_offset,
            c_t,
            c_r,
            c_t_coupled,
            c_r_coupled,
            gravity,
            inertia: shape.inertia(mass),
            hydrodynamics: HeadHydrodynamics::Drag,
            resolution: DEFAULT_HEAD_RESOLUTION,
        }
    }

    /// `(C_t, C_r)` of the sphere with the cylinder's volume, in the paper's normalisation.
    pub fn sphere_equivalent(radius: f64, height: f64) -> (f64, f64) {
        let r_eq = (0.75 * radius * radius * height).cbrt();
        (r_eq / radius, (r_eq / height).powi(3))
    }

    /// Range checks (fields `head.*`).
    pub fn validate(&self) -> Result<()> {
        self.shape.validate("head")?;
        let within = |field: &str, v: f64, (low, high): (f64, f64), unit: &str| {
            limits::require_in(field, v, low, high, unit)
        };
        within("head.mass", self.mass, limits::MASS, "kg")?;
        limits::require_length_or_zero("head.com_offset", self.com_offset)?;
        within("head.c_t", self.c_t, limits::FACTOR, "")?;
        within("head.c_r", self.c_r, limits::FACTOR, "")?;
        within("head.c_t_coupled", self.c_t_coupled, limits::FACTOR, "")?;
        within("head.c_r_coupled", self.c_r_coupled, limits::FACTOR, "")?;
        limits::require_in("head.gravity", self.gravity, 0.0, limits::MAX_GRAVITY, "m/s^2")?;
        for (i, v) in self.inertia.iter().enumerate() {
            within(&format!("head.inertia[{i}]"), *v, limits::INERTIA, "kg m^2")?;
        }
        let (low, high) = (
            crate::geometry::surface::MIN_RESOLUTION,
            crate::geometry::surface::MAX_RESOLUTION,
        );
        if !(low..=high).contains(&self.resolution) {
            return Err(FlagellaError::invalid(
                "head.resolution",
                self.resolution,
                format!("an integer in [{low}, {high}] (force cells of the head surface)"),
            ));
        }
        let half = self.shape.half_length();
        if self.com_offset >= half {
            return Err(FlagellaError::invalid(
                "head.com_offset",
                self.com_offset,
                format!("must be smaller than half the head's length along z_B ({half})"),
            ));
        }
        Ok(())
    }

    /// Body-frame diagonal drag for the chosen coupling: translational `[x, y, z]` (N s/m)
    /// and rotational `[x, y, z]` (N m s).
    pub fn drag(&self, viscosity: f64, coupled: bool) -> (Vec3, Vec3) {
        let (c_t, c_r) = if coupled {
            (self.c_t_coupled, self.c_r_coupled)
        } else {
            (self.c_t, self.c_r)
        };
        let (translation, rotation) = self.shape.unit_drag(viscosity);
        (
            Vec3::from(translation.map(|v| c_t * v)),
            Vec3::from(rotation.map(|v| c_r * v)),
        )
    }

    /// Whether the head is a surface in the Stokes solve.
    pub fn is_surface(&self) -> bool {
        self.hydrodynamics == HeadHydrodynamics::Surface
    }

    /// The head as a rigid body surface at its [`resolution`](Self::resolution)
    /// ([`HeadShape::surface_body`]).
    pub fn surface_body(&self) -> Body {
        self.shape.surface_body(self.resolution)
    }

    /// Righting stiffness `m g r_m` (N m): the righting moment is `-m g r_m sin(beta)`.
    pub fn righting_stiffness(&self) -> f64 {
        self.mass * self.gravity * self.com_offset
    }
}
