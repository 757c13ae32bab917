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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_names() {
        let c = SweepConfig::from_toml("name = \"a\"\n[[axis]]\nkey = \"omega\"\nvalues = [1.0]\n").unwrap();
        assert_eq!(
            c,
            SweepConfig {
                name: "a".into(),
                quantity: Quantity::Loads,
                phase_samples: 16,
                base: RunConfig::default(),
                axis: vec![AxisConfig {
                    key: "omega".into(),
                    values: Some(vec![1.0]),
                    start: None,
                    stop: None,
                    count: None,
                    spacing: Spacing::Linear,
                }],
            }
        );
        for (q, name) in [
            (Quantity::Loads, "loads"),
            (Quantity::Pivot, "pivot"),
            (Quantity::Steady, "steady"),
        ] {
            assert_eq!(q.name(), name);
            let c = SweepConfig::from_toml(&format!("name = \"a\"\nquantity = \"{name}\"\n")).unwrap();
            assert_eq!(c.quantity, q);
        }
        let c = SweepConfig::from_toml(
            "name = \"a\"\n[[axis]]\nkey = \"omega\"\nstart = 1\nstop = 10\ncount = 2\nspacing = \"log\"\n",
        )
        .unwrap();
        assert_eq!(
            (
                c.axis[0].start,
                c.axis[0].stop,
                c.axis[0].count,
                c.axis[0].spacing
            ),
            (Some(1.0), Some(10.0), Some(2), Spacing::Log)
        );
    }

    #[test]
    fn unknown_words_and_fields_are_refused() {
        let err = |toml: &str| SweepConfig::from_toml(toml).unwrap_err().to_string();
        for (toml, word) in [
            ("name = \"a\"\nquantity = \"free\"\n", "free"),
            ("name = \"a\"\n[[axis]]\nkey = \"omega\"\nstep = 1.0\n", "step"),
            (
                "name = \"a\"\n[[axis]]\nkey = \"omega\"\nvalues = [1.0]\nspacing = \"geometric\"\n",
                "geometric",
            ),
            ("name = \"a\"\n[base.head]\nmas = 1.0\n", "mas"),
            ("quantity = \"loads\"\n", "name"),
        ] {
            let e = err(toml);
            assert!(e.contains(word), "{toml:?}: {e}");
        }
    }
}
