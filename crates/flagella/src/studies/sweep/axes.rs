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
pub(crate) fn generate(axis: &AxisConfig, n: usize) -> Result<Vec<f64>> {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(values: Option<Vec<f64>>, range: Option<(f64, f64, usize)>, spacing: Spacing) -> AxisConfig {
        AxisConfig {
            key: "head.mass".into(),
            values,
            start: range.map(|r| r.0),
            stop: range.map(|r| r.1),
            count: range.map(|r| r.2),
            spacing,
        }
    }

    #[test]
    fn generated_axes_hit_their_endpoints_exactly() {
        let linear = |a, b, n| generate(&axis(None, Some((a, b, n)), Spacing::Linear), 0).unwrap();
        assert_eq!(linear(0.0, 1.0, 5), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(linear(2.0, -2.0, 3), [2.0, 0.0, -2.0]);
        assert_eq!(linear(0.1, 0.7, 2), [0.1, 0.7]);
        // One value: the start (the stop is not used).
        assert_eq!(linear(0.3, 0.9, 1), [0.3]);
        let log = generate(&axis(None, Some((1.0, 100.0, 3)), Spacing::Log), 0).unwrap();
        assert_eq!((log.len(), log[0], log[2]), (3, 1.0, 100.0));
        assert!((log[1] - 10.0).abs() < 1e-13, "{log:?}");
        let log = generate(&axis(None, Some((0.02, 0.2, 4)), Spacing::Log), 0).unwrap();
        assert_eq!((log[0], log[3]), (0.02, 0.2));
        for (x, e) in log
            .iter()
            .zip([0.02, 0.02 * 10f64.powf(1.0 / 3.0), 0.02 * 10f64.powf(2.0 / 3.0)])
        {
            assert!((x / e - 1.0).abs() < 1e-14, "{log:?}");
        }
        // Explicit values are kept as given, in order (the spacing does not apply to them).
        let values = generate(&axis(Some(vec![3.0, 1.0, 2.0]), None, Spacing::Log), 0).unwrap();
        assert_eq!(values, [3.0, 1.0, 2.0]);
    }

    #[test]
    fn malformed_axes_are_refused_by_field() {
        let err = |a: AxisConfig, n: usize| generate(&a, n).unwrap_err();
        let either = "give either `values = [...]` or all of `start`, `stop` and `count`";
        assert_eq!(
            err(axis(Some(vec![]), None, Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].values", "[]", "give at least one value")
        );
        let mut mixed = axis(Some(vec![1.0]), Some((0.0, 1.0, 2)), Spacing::Linear);
        assert_eq!(
            err(mixed.clone(), 3),
            FlagellaError::invalid("axis[3].values", "axis `head.mass`", either)
        );
        mixed.values = None;
        mixed.count = None;
        assert_eq!(
            err(mixed, 1),
            FlagellaError::invalid("axis[1].values", "axis `head.mass`", either)
        );
        assert_eq!(
            err(axis(None, Some((0.0, 1.0, 0)), Spacing::Linear), 2),
            FlagellaError::invalid("axis[2].count", 0, "must be at least 1")
        );
        assert_eq!(
            err(axis(None, Some((f64::NAN, 1.0, 2)), Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].start", f64::NAN, "must be a finite number")
        );
        assert_eq!(
            err(axis(None, Some((0.0, f64::INFINITY, 2)), Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].stop", f64::INFINITY, "must be a finite number")
        );
        assert_eq!(
            err(axis(Some(vec![1.0, f64::NEG_INFINITY]), None, Spacing::Linear), 4),
            FlagellaError::invalid("axis[4].values[1]", f64::NEG_INFINITY, "must be a finite number")
        );
        let log = "log spacing needs start > 0 and stop > 0";
        assert_eq!(
            err(axis(None, Some((0.0, 1.0, 2)), Spacing::Log), 0),
            FlagellaError::invalid("axis[0].start", 0.0, log)
        );
        // A bad stop is reported under `start` (with the start's value).
        assert_eq!(
            err(axis(None, Some((1.0, -1.0, 2)), Spacing::Log), 0),
            FlagellaError::invalid("axis[0].start", 1.0, log)
        );
    }
}
