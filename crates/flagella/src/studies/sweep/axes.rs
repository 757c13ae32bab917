//! Expanding an `[[axis]]` table into its values: explicit `values` as given, or `count`
//! values from `start` to `stop` (both hit exactly) with linear or logarithmic spacing.

use super::config::{AxisConfig, Spacing};
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

/// One expanded axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The key as written in the sweep file.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// The values of `axis`, the `n`-th `[[axis]]` table (named in the errors); every value finite.
pub fn generate(axis: &AxisConfig, n: usize) -> Result<Vec<f64>> {
    let field = |f: &str| format!("axis[{n}].{f}");
    let values = match (&axis.values, axis.start, axis.stop, axis.count) {
        (Some(v), None, None, None) => {
            if v.is_empty() {
                return Err(FlagellaError::invalid(
                    field("values"),
                    "[]",
                    "give at least one value",
                ));
            }
            v.clone()
        }
        (None, Some(a), Some(b), Some(count)) => {
            crate::error::require_finite(&field("start"), a)?;
            crate::error::require_finite(&field("stop"), b)?;
            if count == 0 {
                return Err(FlagellaError::invalid(field("count"), 0, "must be at least 1"));
            }
            let last = (count - 1).max(1) as f64;
            match axis.spacing {
                Spacing::Linear => (0..count)
                    .map(|i| {
                        if i == 0 {
                            a
                        } else if i + 1 == count {
                            b
                        } else {
                            a + (b - a) * (i as f64 / last)
                        }
                    })
                    .collect(),
                Spacing::Log => {
                    if a <= 0.0 || b <= 0.0 {
                        return Err(FlagellaError::invalid(
                            field("start"),
                            a,
                            "log spacing needs start > 0 and stop > 0",
                        ));
                    }
                    let (la, lb) = (a.ln(), b.ln());
                    (0..count)
                        .map(|i| {
                            if i == 0 {
                                a
                            } else if i + 1 == count {
                                b
                            } else {
                                (la + (lb - la) * (i as f64 / last)).exp()
                            }
                        })
                        .collect()
                }
            }
        }
        _ => {
            return Err(FlagellaError::invalid(
                field("values"),
                format!("axis `{}`", axis.key),
                "give either `values = [...]` or all of `start`, `stop` and `count`",
            ))
        }
    };
    for (i, v) in values.iter().enumerate() {
        crate::error::require_finite(&format!("axis[{n}].values[{i}]"), *v)?;
    }
    Ok(values)
}
