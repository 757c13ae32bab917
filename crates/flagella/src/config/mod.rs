//! Typed, validated TOML configuration (SI units throughout).
//!
//! Parsing rejects unknown keys and wrong types (with the line and column from the TOML
//! parser); [`validate`](ResistanceConfig::build) checks ranges and returns
//! [`FlagellaError::InvalidParameter`] naming the dotted field path, which
//! [`field_location`] maps back to a line and column of the source.

mod control;
mod hydro;
mod locate;
mod robot;
mod run;

pub use control::{ControlConfig, ControlProblem, ControlSection, ControllerName};
pub use hydro::{
    DiscretizationConfig, FilamentConfig, FluidConfig, ModelName, ResistanceConfig, ResistanceProblem,
};
pub use locate::{field_location, FieldLocation};
pub use robot::{FlagellaConfig, FlagellumConfig, HeadConfig, HeadShapeName, SpinConfig, DEFAULT_OMEGA};
pub use run::{
    FreeConfig, ModesConfig, ModesSpec, PivotConfig, RunConfig, RunProblem, Setup, SetupName, TimeConfig,
};

use crate::{FlagellaError, Result};
use serde::de::DeserializeOwned;

/// Parses a TOML document into `T`, mapping syntax, type and unknown-key errors to
/// [`FlagellaError::Parse`] (the message carries line and column).
pub fn from_toml_str<T: DeserializeOwned>(source: &str) -> Result<T> {
    toml::from_str(source).map_err(|e| FlagellaError::Parse {
        message: e.to_string(),
    })
}
