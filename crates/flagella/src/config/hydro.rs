//! Configuration of the hydrodynamic core: fluid, discretisation, model, filaments, and the
//! `flagella resistance` problem built from them.

use crate::error::require_finite;
use crate::geometry::{Filament, Handedness, Helix, Rod, Shape, Spheroid, SpheroidSpacing};
use crate::hydro::solver::SolverChoice;
use crate::hydro::{HydroModel, Regularization, RftCoefficients, RssOptions};
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};

/// The hydrodynamic model, by its config word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ModelName {
    /// Regularized Stokeslet Segments.
    #[default]
    #[serde(rename = "rss")]
    Rss,
    /// Resistive force theory, Gray & Hancock coefficients.
    #[serde(rename = "rft-gray-hancock")]
    RftGrayHancock,
    /// Resistive force theory, Lighthill coefficients.
    #[serde(rename = "rft-lighthill")]
    RftLighthill,
}

/// `[fluid]`: the fluid's properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FluidConfig {
    /// Dynamic viscosity mu (Pa s). Default 1.0 (glycerin at 25 C, paper Table I).
    pub viscosity: f64,
    /// Density rho (kg/m^3), used only for the Reynolds number. Default 1260.
    pub density: f64,
}

impl Default for FluidConfig {
    fn default() -> Self {
        FluidConfig {
            viscosity: 1.0,
            density: 1260.0,
        }
    }
}

impl FluidConfig {
    /// Range checks.
    pub fn validate(&self) -> Result<()> {
        let (low, high) = crate::limits::VISCOSITY;
        crate::limits::require_in("fluid.viscosity", self.viscosity, low, high, "Pa s")?;
        crate::limits::require_in(
            "fluid.density",
            self.density,
            1e-6,
            crate::limits::MAX_DENSITY,
            "kg/m^3",
        )?;
        Ok(())
    }
}

/// `[discretization]`: segment length and RSS regularization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiscretizationConfig {
    /// Contour length of a segment (m). Default 0.005 (paper Table I).
    pub segment_length: f64,
    /// Regularization as a factor of the local filament radius; default 1.031 (the paper).
    /// Give either this or `epsilon`.
    pub epsilon_factor: Option<f64>,
    /// Absolute regularization (m).
    pub epsilon: Option<f64>,
    /// Add the rotlet torque of spin about the tangent (RSS only). Default false.
    pub rotlet_correction: bool,
    /// Refuse RSS systems whose estimated 1-norm condition number exceeds this. Default 1e10.
    pub max_condition: f64,
    /// Memory the dense RSS matrix may take (GB). Default: 90 % of the machine's available
    /// memory (or the CLI's `--max-memory`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_memory_gb: Option<f64>,
    /// The RSS linear solver: `auto` (by size, the default), `dense` (LU), `iterative`
    /// (GMRES on the dense matrix) or `fast` (GMRES on a hierarchical matrix).
    pub solver: SolverChoice,
    /// Relative residual of the iterative solvers and accuracy of the fast operator's
    /// compression. Default 1e-8.
    pub tolerance: f64,
}

impl Default for DiscretizationConfig {
    fn default() -> Self {
        DiscretizationConfig {
            segment_length: 0.005,
            epsilon_factor: None,
            epsilon: None,
            rotlet_correction: false,
            max_condition: 1e10,
            max_memory_gb: None,
            solver: SolverChoice::Auto,
            tolerance: crate::hydro::system::DEFAULT_TOLERANCE,
        }
    }
}

impl DiscretizationConfig {
    /// The regularization described by this section.
    pub fn regularization(&self) -> Result<Regularization> {
        match (self.epsilon_factor, self.epsilon) {
            (Some(_), Some(_)) => Err(FlagellaError::invalid(
                "discretization.epsilon",
                "both set",
                "give either `epsilon` (absolute, m) or `epsilon_factor` (times the filament radius), not both",
            )),
            (Some(f), None) => Ok(Regularization::RadiusFactor(crate::limits::require_in(
                "discretization.epsilon_factor",
                f,
                1e-3,
                1e3,
                "(times the filament radius)",
            )?)),
            (None, Some(e)) => Ok(Regularization::Absolute(crate::limits::require_length("discretization.epsilon", e)?)),
            (None, None) => Ok(Regularization::paper()),
        }
    }

    /// Range checks.
    pub fn validate(&self) -> Result<()> {
        crate::limits::require_length("discretization.segment_length", self.segment_length)?;
        self.regularization()?;
        if let Some(gb) = self.max_memory_gb {
            crate::limits::require_in("discretization.max_memory_gb", gb, 1e-6, 1e6, "GB")?;
        }
        crate::limits::require_in(
            "discretization.tolerance",
            self.tolerance,
            1e-14,
            1e-2,
            "(relative residual)",
        )?;
        if !(self.max_condition.is_finite() && self.max_condition > 1.0) {
            return Err(FlagellaError::invalid(
                "discretization.max_condition",
                self.max_condition,
                "must be a finite number > 1",
            ));
        }
        Ok(())
    }

    /// The model named `name` with these options.
    pub fn model(&self, name: ModelName) -> Result<HydroModel> {
        Ok(match name {
            ModelName::Rss => HydroModel::Rss(RssOptions {
                regularization: self.regularization()?,
                rotlet_correction: self.rotlet_correction,
                check_condition: true,
                max_condition: self.max_condition,
                max_memory: self.max_memory_gb.map(|gb| gb * 1e9),
                solver: self.solver,
                tolerance: self.tolerance,
            }),
            ModelName::RftGrayHancock => HydroModel::Rft(RftCoefficients::GrayHancock),
            ModelName::RftLighthill => HydroModel::Rft(RftCoefficients::Lighthill),
        })
    }
}

/// The kind of a filament.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShapeName {
    /// A helix.
    Helix,
    /// A straight rod.
    Rod,
    /// A prolate spheroid.
    Spheroid,
}

/// One `[[filament]]` entry; `shape` selects the kind and which keys apply. The table is
/// flat (rather than an internally tagged enum) so that the TOML parser can point at a
/// mistyped value itself; the keys that do not belong to the shape are rejected by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilamentConfig {
    /// `"helix"`, `"rod"` or `"spheroid"`.
    pub shape: ShapeName,
    /// Helix radius R (m). Helix only.
    pub helix_radius: Option<f64>,
    /// Pitch lambda (m). Helix only.
    pub pitch: Option<f64>,
    /// Axial length l (m). Helix only.
    pub axial_length: Option<f64>,
    /// Cross-section radius r0 (m). Helix and rod.
    pub filament_radius: Option<f64>,
    /// `"right"` (default) or `"left"`. Helix only.
    pub handedness: Option<Handedness>,
    /// Straight shaft before the helix (m). Helix only; default 0.
    pub shaft_length: Option<f64>,
    /// Rod length (m). Rod only.
    pub length: Option<f64>,
    /// Semi-major axis a (m). Spheroid only.
    pub semi_major: Option<f64>,
    /// Semi-minor axis b (m). Spheroid only.
    pub semi_minor: Option<f64>,
    /// `"cosine"` (default) or `"uniform"` node spacing. Spheroid only.
    pub spacing: Option<SpheroidSpacing>,
    /// A helix starts at `origin` on its axis; a rod or spheroid is centred on it (m).
    #[serde(default, deserialize_with = "super::arrays::exact")]
    pub origin: [f64; 3],
    /// Axis direction. Default `[0, 0, 1]`.
    #[serde(default = "default_axis", deserialize_with = "super::arrays::exact")]
    pub axis: [f64; 3],
    /// Phase about the axis (rad); irrelevant for the axisymmetric rod and spheroid.
    #[serde(default)]
    pub phase: f64,
}

fn default_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

impl FilamentConfig {
    /// The geometric shape; `field` (e.g. `filament[0]`) prefixes error messages.
    pub fn shape(&self, field: &str) -> Result<Shape> {
        let v = |a: &[f64; 3]| Vec3::new(a[0], a[1], a[2]);
        let name = match self.shape {
            ShapeName::Helix => "helix",
            ShapeName::Rod => "rod",
            ShapeName::Spheroid => "spheroid",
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
        let reject = |key: &str, present: bool| {
            if present {
                Err(FlagellaError::invalid(
                    format!("{field}.{key}"),
                    "given",
                    format!("is not a key of shape = \"{name}\""),
                ))
            } else {
                Ok(())
            }
        };
        require_finite(&format!("{field}.phase"), self.phase)?;
        // Which shapes each optional key belongs to; any other shape rejects it by name.
        use ShapeName::{Helix as H, Rod as R, Spheroid as S};
        let keys: [(&str, bool, &[ShapeName]); 10] = [
            ("helix_radius", self.helix_radius.is_some(), &[H]),
            ("pitch", self.pitch.is_some(), &[H]),
            ("axial_length", self.axial_length.is_some(), &[H]),
            ("handedness", self.handedness.is_some(), &[H]),
            ("shaft_length", self.shaft_length.is_some(), &[H]),
            ("filament_radius", self.filament_radius.is_some(), &[H, R]),
            ("length", self.length.is_some(), &[R]),
            ("semi_major", self.semi_major.is_some(), &[S]),
            ("semi_minor", self.semi_minor.is_some(), &[S]),
            ("spacing", self.spacing.is_some(), &[S]),
        ];
        for (key, present, shapes) in keys {
            reject(key, present && !shapes.contains(&self.shape))?;
        }
        match self.shape {
            ShapeName::Helix => Ok(Shape::Helix(Helix {
                helix_radius: require("helix_radius", self.helix_radius)?,
                pitch: require("pitch", self.pitch)?,
                axial_length: require("axial_length", self.axial_length)?,
                filament_radius: require("filament_radius", self.filament_radius)?,
                handedness: self.handedness.unwrap_or_default(),
                origin: v(&self.origin),
                axis: v(&self.axis),
                phase: self.phase,
                shaft_length: self.shaft_length.unwrap_or(0.0),
            })),
            ShapeName::Rod => Ok(Shape::Rod(Rod {
                length: require("length", self.length)?,
                filament_radius: require("filament_radius", self.filament_radius)?,
                origin: v(&self.origin),
                axis: v(&self.axis),
            })),
            ShapeName::Spheroid => Ok(Shape::Spheroid(Spheroid {
                semi_major: require("semi_major", self.semi_major)?,
                semi_minor: require("semi_minor", self.semi_minor)?,
                origin: v(&self.origin),
                axis: v(&self.axis),
                spacing: self.spacing.unwrap_or_default(),
            })),
        }
    }
}

/// The input of `flagella resistance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResistanceConfig {
    /// `"rss"` (default), `"rft-gray-hancock"` or `"rft-lighthill"`.
    #[serde(default)]
    pub model: ModelName,
    /// Point about which torques and rotations are taken (m). Default the origin.
    #[serde(default, deserialize_with = "super::arrays::exact")]
    pub reference_point: [f64; 3],
    /// Fluid.
    #[serde(default)]
    pub fluid: FluidConfig,
    /// Discretisation.
    #[serde(default)]
    pub discretization: DiscretizationConfig,
    /// The rigid set of filaments (at least one filament or body).
    #[serde(default)]
    pub filament: Vec<FilamentConfig>,
    /// Rigid bodies in the same solve (regularized Stokeslet surfaces).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub body: Vec<super::BodyConfig>,
    /// A no-slip plane wall.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall: Option<super::WallConfig>,
}

/// A validated, discretised resistance problem.
#[derive(Debug, Clone)]
pub struct ResistanceProblem {
    /// The model.
    pub model: HydroModel,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Discretised filaments.
    pub filaments: Vec<Filament>,
    /// Rigid bodies.
    pub bodies: Vec<crate::geometry::Body>,
    /// The wall, if any.
    pub wall: Option<crate::hydro::wall::Wall>,
    /// Reference point (m).
    pub reference_point: Vec3,
}

impl ResistanceConfig {
    /// Parses a TOML document.
    pub fn from_toml(source: &str) -> Result<Self> {
        super::from_toml_str(source)
    }

    /// Validates every field and discretises the filaments.
    pub fn build(&self) -> Result<ResistanceProblem> {
        self.fluid.validate()?;
        self.discretization.validate()?;
        let p = self.reference_point;
        crate::limits::require_point("reference_point", &Vec3::from(p))?;
        if self.filament.is_empty() && self.body.is_empty() {
            return Err(FlagellaError::invalid(
                "filament",
                "none",
                "give at least one [[filament]] or [[body]]",
            ));
        }
        let mut filaments = Vec::with_capacity(self.filament.len());
        for (i, f) in self.filament.iter().enumerate() {
            let field = format!("filament[{i}]");
            let shape = f.shape(&field)?;
            shape.validate(&field)?;
            filaments.push(shape.discretize(self.discretization.segment_length, &field)?);
        }
        let bodies = self
            .body
            .iter()
            .enumerate()
            .map(|(i, b)| b.body(&format!("body[{i}]")))
            .collect::<Result<Vec<_>>>()?;
        let wall = self.wall.as_ref().map(|w| w.wall()).transpose()?;
        if (!bodies.is_empty() || wall.is_some()) && self.model != ModelName::Rss {
            return Err(FlagellaError::invalid(
                "model",
                "rft",
                "\"rss\": bodies and walls need the regularized Stokeslet model",
            ));
        }
        Ok(ResistanceProblem {
            model: self.discretization.model(self.model)?,
            viscosity: self.fluid.viscosity,
            filaments,
            bodies,
            wall,
            reference_point: Vec3::new(p[0], p[1], p[2]),
        })
    }
}

impl ResistanceProblem {
    /// The resistance report of this problem ([`crate::hydro::ResistanceReport`]).
    pub fn report(&self) -> Result<crate::hydro::ResistanceReport> {
        crate::hydro::ResistanceReport::compute_scene(
            &self.model,
            &self.filaments,
            &self.bodies,
            self.wall,
            self.viscosity,
            &self.reference_point,
        )
    }
}
