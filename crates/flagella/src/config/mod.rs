//! Typed, validated TOML configuration (SI units throughout).
//!
//! Parsing rejects unknown keys and wrong types (with the line and column from the TOML
//! parser); [`validate`](ResistanceConfig::build) checks ranges and returns
//! [`crate::error::ConfigError::InvalidParameter`] naming the dotted field path, which
//! [`field_location`] maps back to a line and column of the source.

pub mod arrays;
mod body;
mod control;
mod elastic;
mod head;
mod hydro;
mod locate;
pub mod robot;
mod run;
mod run_wall;
pub use run_wall::{check_clearance, initial_pose};

pub use body::{BodyConfig, BodyShapeName, WallConfig, DEFAULT_EPSILON_OVER_CELL, DEFAULT_RESOLUTION};
pub use control::{ControlConfig, ControlProblem, ControlSection, ControllerName};
pub use elastic::{elastic_flagella, ContactConfig, ElasticConfig, FlagellumShapeName};
pub use hydro::{
    DiscretizationConfig, FilamentConfig, FluidConfig, ModelName, ResistanceConfig, ResistanceProblem,
};
pub use locate::{field_at, field_location, FieldLocation};
pub use robot::{FlagellaConfig, FlagellumConfig, HeadConfig, HeadShapeName, SpinConfig, DEFAULT_OMEGA};
pub use run::{
    FreeConfig, ModesConfig, ModesSpec, PivotConfig, RunConfig, RunProblem, Setup, SetupName, TimeConfig,
};

use crate::error::ConfigError;
use crate::Result;
use serde::de::DeserializeOwned;

/// Parses a TOML document into `T`, mapping syntax, type and unknown-key errors to
/// [`ConfigError::Parse`] with the line and column of the offending text.
pub fn from_toml_str<T: DeserializeOwned>(source: &str) -> Result<T> {
    toml::from_str(source).map_err(|e| {
        let (line, column, text) = match e.span() {
            Some(span) => {
                let start = span.start.min(source.len());
                let before = &source[..start];
                let line_start = before.rfind('\n').map_or(0, |i| i + 1);
                let line_end = source[start..].find('\n').map_or(source.len(), |i| start + i);
                let line = before.matches('\n').count() + 1;
                (
                    Some(line),
                    Some(start - line_start + 1),
                    source[line_start..line_end].trim(),
                )
            }
            None => (None, None, ""),
        };
        // The offending line names the key the user wrote.
        let message = if text.is_empty() {
            e.message().to_string()
        } else {
            format!("{} (in `{text}`)", e.message())
        };
        ConfigError::Parse {
            message,
            line,
            column,
        }
        .into()
    })
}
