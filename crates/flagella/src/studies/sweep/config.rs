//! The sweep file: [`SweepConfig`] (TOML) with the [`Quantity`] evaluated at every point, the
//! `[base]` run configuration and the `[[axis]]` tables ([`AxisConfig`], with their
//! [`Spacing`]), and its parsing.

use crate::config::RunConfig;
use crate::Result;
use serde::{Deserialize, Serialize};

/// What is evaluated at every point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Quantity {
    /// Period-averaged loads of the two flagella at the configured (constant) rates; no time
    /// stepping.
    #[default]
    Loads,
    /// Simulate the pivot model and report the steady pitch (plus the analytic one).
    Pivot,
    /// The analytic steady state only.
    Steady,
}

impl Quantity {
    /// The config word.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Loads => "loads",
            Quantity::Pivot => "pivot",
            Quantity::Steady => "steady",
        }
    }
}

/// Spacing of a `start`/`stop`/`count` axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Spacing {
    /// Equal steps.
    #[default]
    Linear,
    /// Equal ratios (`start`, `stop` > 0).
    Log,
}

/// One `[[axis]]` table: a key and either `values` or `start`, `stop`, `count`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisConfig {
    /// Dotted numeric key of [`RunConfig`] (`head.mass`, `spin.omega[0]`) or a normalised
    /// key ([`NormalisedKey`](super::NormalisedKey)).
    pub key: String,
    /// Explicit values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// First value of a generated axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// Last value of a generated axis (included).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    /// Number of values of a generated axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// `"linear"` (default) or `"log"`.
    #[serde(default)]
    pub spacing: Spacing,
}

fn default_phase_samples() -> usize {
    16
}

/// The sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Name (letters, digits, `_`, `-`, `.`): the default output directory `out/sweep/<name>`.
    pub name: String,
    /// What each point evaluates. Default `"loads"`.
    #[serde(default)]
    pub quantity: Quantity,
    /// Phases per period for the period averages. Default 16.
    #[serde(default = "default_phase_samples")]
    pub phase_samples: usize,
    /// The run configuration every point starts from.
    #[serde(default)]
    pub base: RunConfig,
    /// The axes, outermost first.
    #[serde(default)]
    pub axis: Vec<AxisConfig>,
}

impl SweepConfig {
    /// Parses TOML (unknown keys are rejected, also inside `[base]`).
    pub fn from_toml(source: &str) -> Result<Self> {
        crate::config::from_toml_str(source)
    }
}
