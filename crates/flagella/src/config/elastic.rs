//! Configuration of elastic flagella: the `shape` and `length` keys of `[[flagellum]]` and
//! its `[flagellum.elastic]` sub-table (docs/elastic.md). Without `[flagellum.elastic]` a
//! flagellum is rigid and nothing changes.
//!
//! ```toml
//! [[flagellum]]
//! position = [0.0, 0.0, 0.0215]
//! shape = "helix"              # or "rod": straight, `length` in m (validation)
//! [flagellum.elastic]
//! youngs_modulus = 3.0e6       # Pa, > 0
//! poisson_ratio = 0.5          # in (-1, 0.5]; default 0.5
//! density = 1000.0             # kg/m^3, >= 0 (0: overdamped rod); default 0
//! tip_force = [0.0, 0.0, 0.0]  # N, lab frame, constant, on the free end; default 0
//! ```

use super::robot::FlagellumConfig;
use crate::elastic::{ElasticFlagellum, ElasticShape, RodMaterial};
use crate::error::ConfigError;
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};

/// The undeformed shape of a `[[flagellum]]`, by its config word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum FlagellumShapeName {
    /// The helix with its shaft (the geometry keys); the default.
    #[default]
    Helix,
    /// A straight rod of `length` along `direction` (elastic flagella only).
    Rod,
}

impl FlagellumShapeName {
    /// Whether this is the default (`helix`), which `config_used.toml` leaves out.
    pub fn is_helix(&self) -> bool {
        *self == FlagellumShapeName::Helix
    }
}

/// `[flagellum.elastic]`: the flagellum is a discrete elastic rod.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticConfig {
    /// Young's modulus E (Pa), > 0. Required.
    #[serde(default)]
    pub youngs_modulus: Option<f64>,
    /// Poisson ratio in (-1, 0.5] (shear modulus `E / (2 (1 + nu))`). Default 0.5.
    #[serde(default = "default_poisson_ratio")]
    pub poisson_ratio: f64,
    /// Density (kg/m^3), >= 0; 0 for an overdamped rod. Default 0.
    #[serde(default)]
    pub density: f64,
    /// Constant force on the free end, lab frame (a dead load; N). Default 0.
    #[serde(default, deserialize_with = "super::arrays::exact")]
    pub tip_force: [f64; 3],
}

fn default_poisson_ratio() -> f64 {
    0.5
}

/// Renames an error of `flagellum.elastic.<key>` to `flagellum[index].elastic.<key>`.
fn indexed(e: FlagellaError, index: usize) -> FlagellaError {
    match e {
        FlagellaError::Config(ConfigError::InvalidParameter {
            field,
            value,
            allowed,
        }) if field.starts_with("flagellum.") => FlagellaError::invalid(
            format!("flagellum[{index}].{}", &field["flagellum.".len()..]),
            value,
            allowed,
        ),
        other => other,
    }
}

impl ElasticConfig {
    /// The validated material, tip load and `shape` of flagellum `index` with filament
    /// radius `radius`.
    pub fn elastic(&self, index: usize, radius: f64, shape: ElasticShape) -> Result<ElasticFlagellum> {
        let field = |k: &str| format!("flagellum[{index}].elastic.{k}");
        let youngs_modulus = self.youngs_modulus.ok_or_else(|| {
            FlagellaError::invalid(
                field("youngs_modulus"),
                "missing",
                "is required in [flagellum.elastic]: Young's modulus > 0 Pa",
            )
        })?;
        let material = RodMaterial::new(youngs_modulus, self.poisson_ratio, self.density, radius)
            .map_err(|e| indexed(e, index))?;
        if self.density > crate::limits::MAX_DENSITY {
            return Err(FlagellaError::invalid(
                field("density"),
                self.density,
                format!("a density in [0, {:e}] kg/m^3", crate::limits::MAX_DENSITY),
            ));
        }
        for (c, f) in self.tip_force.iter().enumerate() {
            if !(f.is_finite() && f.abs() <= 1e6) {
                return Err(FlagellaError::invalid(
                    format!("{}[{c}]", field("tip_force")),
                    *f,
                    "a finite force in [-1e6, 1e6] N",
                ));
            }
        }
        Ok(ElasticFlagellum {
            material,
            tip_force: Vec3::from(self.tip_force),
            shape,
        })
    }
}

/// The elastic description of `[[flagellum]]` table `index`, `None` for a rigid one; the
/// `shape` and `length` keys are checked against `[flagellum.elastic]`.
pub fn elastic_flagellum(table: &FlagellumConfig, index: usize) -> Result<Option<ElasticFlagellum>> {
    let field = |k: &str| format!("flagellum[{index}].{k}");
    let shape = match (table.shape, table.length) {
        (FlagellumShapeName::Helix, None) => ElasticShape::Helix,
        (FlagellumShapeName::Helix, Some(_)) => {
            return Err(FlagellaError::invalid(
                field("length"),
                "given",
                "is a key of shape = \"rod\" (a helix is set by axial_length)",
            ))
        }
        (FlagellumShapeName::Rod, Some(length)) => ElasticShape::Rod {
            length: crate::limits::require_length(&field("length"), length)?,
        },
        (FlagellumShapeName::Rod, None) => {
            return Err(FlagellaError::invalid(
                field("length"),
                "missing",
                "is required for shape = \"rod\": the rod's free length (m)",
            ))
        }
    };
    match &table.elastic {
        Some(e) => {
            if let ElasticShape::Rod { length } = shape {
                if 2.0 * table.filament_radius >= length {
                    return Err(FlagellaError::invalid(
                        field("filament_radius"),
                        table.filament_radius,
                        format!(
                            "must be less than half the rod's length ({}) for a slender rod",
                            length / 2.0
                        ),
                    ));
                }
            }
            e.elastic(index, table.filament_radius, shape).map(Some)
        }
        None if shape != ElasticShape::Helix => Err(FlagellaError::invalid(
            field("shape"),
            "rod",
            "shape = \"rod\" is an elastic flagellum: add [flagellum.elastic]",
        )),
        None => Ok(None),
    }
}

/// The elastic flagella of `tables`: one description per table when any has
/// `[flagellum.elastic]` (then every table must), else empty (rigid flagella).
pub fn elastic_flagella(tables: &[FlagellumConfig]) -> Result<Vec<ElasticFlagellum>> {
    let all = tables
        .iter()
        .enumerate()
        .map(|(i, t)| elastic_flagellum(t, i))
        .collect::<Result<Vec<_>>>()?;
    if all.iter().all(Option::is_none) {
        return Ok(Vec::new());
    }
    if let Some(i) = all.iter().position(Option::is_none) {
        return Err(FlagellaError::invalid(
            format!("flagellum[{i}].elastic"),
            "missing",
            "every flagellum needs [flagellum.elastic] when one has it (mixed rigid and elastic \
             flagella are not supported)",
        ));
    }
    Ok(all.into_iter().flatten().collect())
}

/// The `[contact]` table: rod-rod and rod-head contact of elastic flagella (docs/elastic.md, "Contact"),
/// the penalty `E(g) = k/2 (w ln(1 + exp(-g/w)))^2` of
/// [`crate::elastic::contact::ContactModel`].
///
/// ```toml
/// [contact]
/// enabled = true       # default false: the rods pass through each other and the head
/// stiffness = 4.7e3    # N/m, > 0; default E r (smallest modulus and radius of the rods)
/// width = 1.58e-5      # m, in (0, r]; default r / 100
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ContactConfig {
    /// Whether the rods touch (default false).
    pub enabled: bool,
    /// `k` (N/m); default `E r`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// `w` (m); default `r / 100`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
}

/// The default width `w` of the penalty in units of the rod radius.
pub const DEFAULT_CONTACT_WIDTH: f64 = 0.01;

impl ContactConfig {
    /// The contact model of `elastic` flagella, `None` when disabled. Defaults from the
    /// smallest Young's modulus `E` and radius `r` of the rods: `k = E r` (a load `F` per
    /// contact overlaps the rods by `F / (E r)`, a fraction `F / (E r^2)` of the radius: small
    /// while the load is small against the force `E r^2` that would flatten the section) and
    /// `w = r / 100`.
    pub fn model(
        &self,
        elastic: &[ElasticFlagellum],
    ) -> Result<Option<crate::elastic::contact::ContactModel>> {
        if !self.enabled {
            return Ok(None);
        }
        if elastic.is_empty() {
            return Err(FlagellaError::invalid(
                "contact.enabled",
                "true",
                "contact acts between elastic flagella: give [flagellum.elastic] or set enabled = false",
            ));
        }
        let modulus = elastic
            .iter()
            .map(|e| e.material.youngs_modulus)
            .fold(f64::INFINITY, f64::min);
        let radius = elastic
            .iter()
            .map(|e| e.material.radius)
            .fold(f64::INFINITY, f64::min);
        let stiffness = self.stiffness.unwrap_or(modulus * radius);
        let width = self.width.unwrap_or(DEFAULT_CONTACT_WIDTH * radius);
        if !(width.is_finite() && width > 0.0 && width <= radius) {
            return Err(FlagellaError::invalid(
                "contact.width",
                width,
                format!("in (0, {radius:.4e}] m (0 < w <= the smallest filament_radius)"),
            ));
        }
        crate::elastic::contact::ContactModel::new(stiffness, width).map(Some)
    }
}
