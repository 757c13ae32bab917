//! Configuration of the hydrodynamic core: fluid, discretisation, model, filaments, and the
//! `flagella resistance` problem built from them.

use crate::error::{require_finite, require_positive};
use crate::geometry::{Filament, Handedness, Helix, Rod, Shape, Spheroid, SpheroidSpacing};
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
        require_positive("fluid.viscosity", self.viscosity)?;
        require_positive("fluid.density", self.density)?;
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
}

impl Default for DiscretizationConfig {
    fn default() -> Self {
        DiscretizationConfig {
            segment_length: 0.005,
            epsilon_factor: None,
            epsilon: None,
            rotlet_correction: false,
            max_condition: 1e10,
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
            (Some(f), None) => Ok(Regularization::RadiusFactor(require_positive("discretization.epsilon_factor", f)?)),
            (None, Some(e)) => Ok(Regularization::Absolute(require_positive("discretization.epsilon", e)?)),
            (None, None) => Ok(Regularization::paper()),
        }
    }

    /// Range checks.
    pub fn validate(&self) -> Result<()> {
        require_positive("discretization.segment_length", self.segment_length)?;
        self.regularization()?;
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
            }),
            ModelName::RftGrayHancock => HydroModel::Rft(RftCoefficients::GrayHancock),
            ModelName::RftLighthill => HydroModel::Rft(RftCoefficients::Lighthill),
        })
    }
}

/// One `[[filament]]` entry; `shape` selects the kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase", deny_unknown_fields)]
pub enum FilamentConfig {
    /// `shape = "helix"`.
    Helix {
        /// Helix radius R (m).
        helix_radius: f64,
        /// Pitch lambda (m).
        pitch: f64,
        /// Axial length l (m).
        axial_length: f64,
        /// Cross-section radius r0 (m).
        filament_radius: f64,
        /// `"right"` (default) or `"left"`.
        #[serde(default)]
        handedness: Handedness,
        /// Start of the axis (m). Default origin.
        #[serde(default)]
        origin: [f64; 3],
        /// Axis direction. Default `[0, 0, 1]`.
        #[serde(default = "default_axis")]
        axis: [f64; 3],
        /// Phase about the axis (rad). Default 0.
        #[serde(default)]
        phase: f64,
        /// Straight shaft before the helix (m). Default 0 (none).
        #[serde(default)]
        shaft_length: f64,
    },
    /// `shape = "rod"`, centred on `origin`.
    Rod {
        /// Length (m).
        length: f64,
        /// Cross-section radius (m).
        filament_radius: f64,
        /// Centre (m).
        #[serde(default)]
        origin: [f64; 3],
        /// Direction. Default `[0, 0, 1]`.
        #[serde(default = "default_axis")]
        axis: [f64; 3],
        /// Ignored for a rod (axisymmetric); accepted for uniformity.
        #[serde(default)]
        phase: f64,
    },
    /// `shape = "spheroid"`, centred on `origin`.
    Spheroid {
        /// Semi-major axis a (m).
        semi_major: f64,
        /// Semi-minor axis b (m).
        semi_minor: f64,
        /// Centre (m).
        #[serde(default)]
        origin: [f64; 3],
        /// Major-axis direction. Default `[0, 0, 1]`.
        #[serde(default = "default_axis")]
        axis: [f64; 3],
        /// Ignored (axisymmetric).
        #[serde(default)]
        phase: f64,
        /// `"cosine"` (default) or `"uniform"` node spacing.
        #[serde(default)]
        spacing: SpheroidSpacing,
    },
}

fn default_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

impl FilamentConfig {
    /// The geometric shape.
    pub fn shape(&self) -> Shape {
        let v = |a: &[f64; 3]| Vec3::new(a[0], a[1], a[2]);
        match self {
            FilamentConfig::Helix {
                helix_radius,
                pitch,
                axial_length,
                filament_radius,
                handedness,
                origin,
                axis,
                phase,
                shaft_length,
            } => Shape::Helix(Helix {
                helix_radius: *helix_radius,
                pitch: *pitch,
                axial_length: *axial_length,
                filament_radius: *filament_radius,
                handedness: *handedness,
                origin: v(origin),
                axis: v(axis),
                phase: *phase,
                shaft_length: *shaft_length,
            }),
            FilamentConfig::Rod {
                length,
                filament_radius,
                origin,
                axis,
                ..
            } => Shape::Rod(Rod {
                length: *length,
                filament_radius: *filament_radius,
                origin: v(origin),
                axis: v(axis),
            }),
            FilamentConfig::Spheroid {
                semi_major,
                semi_minor,
                origin,
                axis,
                spacing,
                ..
            } => Shape::Spheroid(Spheroid {
                semi_major: *semi_major,
                semi_minor: *semi_minor,
                origin: v(origin),
                axis: v(axis),
                spacing: *spacing,
            }),
        }
    }

    fn validate(&self, field: &str) -> Result<()> {
        if let FilamentConfig::Rod { phase, .. } | FilamentConfig::Spheroid { phase, .. } = self {
            require_finite(&format!("{field}.phase"), *phase)?;
        }
        self.shape().validate(field)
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
    #[serde(default)]
    pub reference_point: [f64; 3],
    /// Fluid.
    #[serde(default)]
    pub fluid: FluidConfig,
    /// Discretisation.
    #[serde(default)]
    pub discretization: DiscretizationConfig,
    /// The rigid set of filaments (at least one).
    #[serde(default)]
    pub filament: Vec<FilamentConfig>,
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
        if !p.iter().all(|c| c.is_finite()) {
            return Err(FlagellaError::invalid(
                "reference_point",
                format!("{p:?}"),
                "must have finite components",
            ));
        }
        if self.filament.is_empty() {
            return Err(FlagellaError::invalid(
                "filament",
                "none",
                "give at least one [[filament]]",
            ));
        }
        let mut filaments = Vec::with_capacity(self.filament.len());
        for (i, f) in self.filament.iter().enumerate() {
            let field = format!("filament[{i}]");
            f.validate(&field)?;
            filaments.push(f.shape().discretize(self.discretization.segment_length, &field)?);
        }
        Ok(ResistanceProblem {
            model: self.discretization.model(self.model)?,
            viscosity: self.fluid.viscosity,
            filaments,
            reference_point: Vec3::new(p[0], p[1], p[2]),
        })
    }
}
