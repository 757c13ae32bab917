//! The validated sweep, [`SweepPlan`]: the checks of the name, the keys and the conflicts
//! between axes, the expanded axes, the canonical description and its hash, and the points
//! (the Cartesian product of the axes in row-major order: the last axis varies fastest)
//! with their run configurations.

use super::axes::{generate, Axis};
use super::config::{Quantity, SweepConfig};
use super::keys::{apply_normalised, overwritten, parse_path, set_plain_key, NormalisedKey};
use super::store::FORMAT_VERSION;
use crate::config::{RunConfig, SetupName};
use crate::{FlagellaError, Result};
use serde::Serialize;

/// Largest number of points of one sweep.
pub const MAX_POINTS: usize = 10_000_000;

/// One grid point: its index in row-major order and its value on every axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Index in `0..plan.len()`.
    pub index: usize,
    /// One value per axis.
    pub coordinates: Vec<f64>,
}

/// The canonical description hashed into the manifest.
#[derive(Serialize)]
struct Canonical<'a> {
    format: u32,
    name: &'a str,
    quantity: Quantity,
    phase_samples: usize,
    base: &'a RunConfig,
    axis: &'a [Axis],
}

/// 64-bit FNV-1a of `bytes`, as 16 hex digits.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The sweep file.
    pub config: SweepConfig,
    /// The expanded axes, outermost first.
    pub axes: Vec<Axis>,
    canonical: String,
    hash: String,
    len: usize,
}

impl SweepPlan {
    /// Parses and validates a sweep file.
    pub fn from_toml(source: &str) -> Result<Self> {
        SweepPlan::new(SweepConfig::from_toml(source)?)
    }

    /// Validates a sweep: the name, the axes (every value of every axis is applied to the
    /// base, so unknown keys and non-numeric keys are found before anything runs), conflicts
    /// between axes, and the size. Range errors of the resulting run configurations are not
    /// fatal: they are recorded in the point's result.
    pub fn new(config: SweepConfig) -> Result<Self> {
        if config.name.is_empty()
            || !config
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
            || config.name.starts_with('.')
        {
            return Err(FlagellaError::invalid(
                "name",
                format!("\"{}\"", config.name),
                "letters, digits, `_`, `-` and `.` (not first) only: it names the output directory",
            ));
        }
        if config.phase_samples == 0 || config.phase_samples > 4096 {
            return Err(FlagellaError::invalid(
                "phase_samples",
                config.phase_samples,
                "must be in 1..=4096",
            ));
        }
        if config.base.setup != SetupName::Pivot {
            return Err(FlagellaError::invalid(
                "base.setup",
                config.base.setup.name(),
                "sweeps evaluate the pivot set-up (loads about the pivot, steady pitch)",
            ));
        }
        // A non-finite number in the base is never meaningful, even where an axis overrides it.
        if let Ok(base) = toml::Value::try_from(&config.base) {
            if let Some(path) = first_non_finite(&base, "base") {
                return Err(FlagellaError::invalid(
                    path,
                    "a non-finite number",
                    "must be a finite number",
                ));
            }
        }
        let mut axes = Vec::with_capacity(config.axis.len());
        let mut normalised = Vec::new();
        let mut seen: Vec<String> = Vec::new();
        for (n, a) in config.axis.iter().enumerate() {
            let values = generate(a, n)?;
            let canonical_key = match NormalisedKey::parse(&a.key) {
                Some(k) => {
                    normalised.push(k);
                    k.name().to_string()
                }
                None => {
                    parse_path(&a.key).map_err(|_| {
                        FlagellaError::invalid(
                            format!("axis[{n}].key"),
                            format!("\"{}\"", a.key),
                            "a dotted numeric key of the run configuration (e.g. `flagella.pitch`, \
                             `spin.omega[0]`) or one of lambda_over_l, R_over_lambda, d_over_R, l_over_R, omega",
                        )
                    })?;
                    a.key.clone()
                }
            };
            if seen.contains(&canonical_key) {
                return Err(FlagellaError::invalid(
                    format!("axis[{n}].key"),
                    format!("\"{}\"", a.key),
                    "each key may be swept by one axis only",
                ));
            }
            seen.push(canonical_key);
            axes.push(Axis {
                key: a.key.clone(),
                values,
            });
        }
        let clobbered = overwritten(&normalised);
        for (n, a) in axes.iter().enumerate() {
            if NormalisedKey::parse(&a.key).is_some() {
                continue;
            }
            let pattern = super::keys::index_pattern(&a.key);
            if let Some(c) = clobbered
                .iter()
                .find(|c| pattern == **c || pattern.starts_with(&format!("{c}[")))
            {
                return Err(FlagellaError::invalid(
                    format!("axis[{n}].key"),
                    format!("\"{}\"", a.key),
                    format!("`{c}` is set by the normalised axes; sweep one or the other"),
                ));
            }
        }
        {
            let mut with_ratios = normalised.clone();
            with_ratios.sort();
            let ratios = [
                NormalisedKey::LambdaOverL,
                NormalisedKey::ROverLambda,
                NormalisedKey::LOverR,
            ];
            if ratios.iter().all(|k| with_ratios.contains(k)) {
                return Err(FlagellaError::invalid(
                    "axis",
                    "lambda_over_l, R_over_lambda and l_over_R",
                    "at most two of lambda_over_l, R_over_lambda, l_over_R (R is fixed)",
                ));
            }
        }
        // Each value of each axis on its own, then the first point as a whole.
        for (n, a) in axes.iter().enumerate() {
            for v in &a.values {
                let r = match NormalisedKey::parse(&a.key) {
                    Some(k) => {
                        let mut c = config.base.clone();
                        apply_normalised(&mut c, &[(k, *v)])
                    }
                    None => set_plain_key(&config.base, &a.key, *v).map(|_| ()),
                };
                r.map_err(|e| match e {
                    FlagellaError::Config(crate::error::ConfigError::InvalidParameter {
                        value,
                        allowed,
                        ..
                    }) => FlagellaError::invalid(
                        format!("axis[{n}].key"),
                        format!("`{}` = {value}", a.key),
                        allowed,
                    ),
                    other => other,
                })?;
            }
        }
        let mut len: usize = 1;
        for a in &axes {
            len = len
                .checked_mul(a.values.len())
                .filter(|l| *l <= MAX_POINTS)
                .ok_or_else(|| {
                    FlagellaError::invalid("axis", "grid", format!("more than {MAX_POINTS} points"))
                })?;
        }
        let canonical = toml::to_string(&Canonical {
            format: FORMAT_VERSION,
            name: &config.name,
            quantity: config.quantity,
            phase_samples: config.phase_samples,
            base: &config.base,
            axis: &axes,
        })
        .map_err(|e| FlagellaError::parse(format!("cannot serialise the sweep: {e}")))?;
        let hash = fnv1a_hex(canonical.as_bytes());
        let plan = SweepPlan {
            config,
            axes,
            canonical,
            hash,
            len,
        };
        // The first point must be a valid run: a base that no point could run (a NaN segment
        // length, ...) is refused now, naming its key, rather than failing at every point.
        plan.config_at(&plan.point(0))?.build().map_err(|e| match e {
            FlagellaError::Config(crate::error::ConfigError::InvalidParameter {
                field,
                value,
                allowed,
            }) => {
                let key = plan.key_that_set(&field);
                FlagellaError::invalid(key, value, format!("{allowed} (at the sweep's first point)"))
            }
            other => other,
        })?;
        Ok(plan)
    }

    /// The key of the sweep file that set the run-configuration `field`: an axis of that key,
    /// a normalised axis that sets it (`axis[n]`, e.g. `R_over_lambda` sets the pitch), or
    /// the base (`base.<field>`).
    fn key_that_set(&self, field: &str) -> String {
        if self.axes.iter().any(|a| a.key == field) {
            return field.to_string();
        }
        let pattern = super::keys::index_pattern(field);
        for (n, a) in self.axes.iter().enumerate() {
            if let Some(k) = NormalisedKey::parse(&a.key) {
                if overwritten(&[k])
                    .iter()
                    .any(|c| pattern == *c || pattern.starts_with(&format!("{c}[")))
                {
                    return format!("axis[{n}]");
                }
            }
        }
        format!("base.{field}")
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the grid is empty (never: a sweep without axes has the base as its one point).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The canonical description (TOML, defaults expanded, axes as explicit values).
    pub fn canonical(&self) -> &str {
        &self.canonical
    }

    /// FNV-1a hash of [`canonical`](Self::canonical).
    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// The axis keys as written.
    pub fn axis_keys(&self) -> Vec<&str> {
        self.axes.iter().map(|a| a.key.as_str()).collect()
    }

    /// Point `index` (row-major: the last axis varies fastest).
    pub fn point(&self, index: usize) -> Point {
        assert!(
            index < self.len,
            "point index {index} out of range 0..{}",
            self.len
        );
        let mut rest = index;
        let mut coordinates = vec![0.0; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            coordinates[a] = axis.values[rest % n];
            rest /= n;
        }
        Point { index, coordinates }
    }

    /// All points in index order.
    pub fn points(&self) -> impl Iterator<Item = Point> + '_ {
        (0..self.len).map(|i| self.point(i))
    }

    /// The run configuration of a point: plain keys in axis order, then the normalised keys.
    pub fn config_at(&self, point: &Point) -> Result<RunConfig> {
        let mut config = self.config.base.clone();
        let mut normalised = Vec::new();
        for (axis, x) in self.axes.iter().zip(&point.coordinates) {
            match NormalisedKey::parse(&axis.key) {
                Some(k) => normalised.push((k, *x)),
                None => config = set_plain_key(&config, &axis.key, *x)?,
            }
        }
        apply_normalised(&mut config, &normalised)?;
        Ok(config)
    }
}

/// The dotted path of the first non-finite float in `value` (below `path`).
fn first_non_finite(value: &toml::Value, path: &str) -> Option<String> {
    match value {
        toml::Value::Float(f) if !f.is_finite() => Some(path.to_string()),
        toml::Value::Table(t) => t
            .iter()
            .find_map(|(k, v)| first_non_finite(v, &format!("{path}.{k}"))),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, v)| first_non_finite(v, &format!("{path}[{i}]"))),
        _ => None,
    }
}
