//! The sweep engine: a grid over config parameters, evaluated point by point, resumable and
//! shardable (docs/sweeps.md).
//!
//! * [`SweepConfig`]: the sweep file (TOML): a `name`, a [`Quantity`] to evaluate, a `[base]`
//!   [`RunConfig`] and `[[axis]]` tables, each a dotted numeric key of the run configuration
//!   (`flagella.pitch`, `spin.omega[0]`, ...) or one of the paper's normalised ratios
//!   ([`NormalisedKey`]) with explicit `values` or `start`/`stop`/`count`.
//! * [`SweepPlan`]: the validated sweep: the expanded axes, the canonical description and its
//!   hash, and the points (the Cartesian product of the axes in row-major order: the last
//!   axis varies fastest).
//! * [`run_sweep`] / [`run_sweep_with`]: the parallel driver over the points of one
//!   [`Shard`] (rayon, in a local pool; each point runs single-threaded linear algebra). Every
//!   result goes atomically to `DIR/points/point_NNNNNN.json`; points whose file exists are
//!   skipped, so an interrupted sweep resumes without recomputing them.
//! * [`merge`]: checks that every point is present and writes `results.csv` and
//!   `results.json`, byte-identical for identical inputs whatever the sharding, the thread
//!   count or the interruptions.
//!
//! Numbers in the point files and the manifest are decimal strings in Rust's shortest
//! round-trip exponent format (`{:e}`), so they are read back exactly.

use crate::config::{RunConfig, Setup, SetupName};
use crate::dynamics::loads::{DirectLoads, LoadProvider, PhaseResponse};
use crate::{FlagellaError, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Largest number of points of one sweep.
pub const MAX_POINTS: usize = 10_000_000;

/// Version of the on-disk layout (manifest and point files).
pub const FORMAT_VERSION: u32 = 1;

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
    /// key ([`NormalisedKey`]).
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

/// The paper's normalised parameters. `R` (`flagella.helix_radius`) is kept fixed; the ratios
/// set pitch, axial length and spacing after the plain keys are applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum NormalisedKey {
    /// `lambda_over_l`: pitch over axial length (`l = lambda / (lambda/l)`, or
    /// `lambda = (lambda/l) l` when `l_over_R` is an axis too).
    LambdaOverL,
    /// `R_over_lambda`: `lambda = R / (R/lambda)`.
    ROverLambda,
    /// `d_over_R`: `d = (d/R) R`.
    DOverR,
    /// `l_over_R`: `l = (l/R) R`.
    LOverR,
    /// `omega` (alias `spin.omega_magnitude`): the spin magnitude (rad/s), with the sign
    /// pattern of the base's constant `spin.omega`.
    Omega,
}

impl NormalisedKey {
    /// Recognises a normalised key.
    pub fn parse(key: &str) -> Option<Self> {
        Some(match key {
            "lambda_over_l" => NormalisedKey::LambdaOverL,
            "R_over_lambda" => NormalisedKey::ROverLambda,
            "d_over_R" => NormalisedKey::DOverR,
            "l_over_R" => NormalisedKey::LOverR,
            "omega" | "spin.omega_magnitude" => NormalisedKey::Omega,
            _ => return None,
        })
    }

    /// The canonical key.
    pub fn name(self) -> &'static str {
        match self {
            NormalisedKey::LambdaOverL => "lambda_over_l",
            NormalisedKey::ROverLambda => "R_over_lambda",
            NormalisedKey::DOverR => "d_over_R",
            NormalisedKey::LOverR => "l_over_R",
            NormalisedKey::Omega => "omega",
        }
    }
}

/// One expanded axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The key as written in the sweep file.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// One grid point: its index in row-major order and its value on every axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Index in `0..plan.len()`.
    pub index: usize,
    /// One value per axis.
    pub coordinates: Vec<f64>,
}

/// The result of one point: named outputs (units in the names) or the error that stopped it.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Point index.
    pub index: usize,
    /// Coordinates (as in [`Point`]).
    pub coordinates: Vec<f64>,
    /// Outputs in a fixed order, e.g. `("thrust_1_N", 1.2e-3)`.
    pub outputs: Vec<(String, f64)>,
    /// Why the point has no (or partial) outputs.
    pub error: Option<String>,
}

impl PointResult {
    /// The value of output `name`.
    pub fn output(&self, name: &str) -> Option<f64> {
        self.outputs.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

/// What a plain (non-normalised) key addresses.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn parse_path(key: &str) -> Result<Vec<Step>> {
    let bad = |why: &str| FlagellaError::invalid("axis.key", format!("\"{key}\""), why.to_string());
    let mut steps = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(open) => (&part[..open], &part[open..]),
            None => (part, ""),
        };
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(bad(
                "a dotted key of the run configuration, e.g. `flagella.pitch` or `spin.omega[0]`",
            ));
        }
        steps.push(Step::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| bad("unclosed `[` in an array index"))?;
            let index = rest[1..close]
                .parse::<usize>()
                .map_err(|_| bad("array indices are non-negative integers, e.g. `spin.omega[1]`"))?;
            steps.push(Step::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(bad("unexpected text after an array index"));
            }
        }
    }
    Ok(steps)
}

fn set_number(slot: &mut toml::Value, x: f64, key: &str) -> Result<()> {
    match slot {
        toml::Value::Integer(_) => {
            if x.fract() != 0.0 || x.abs() > 9.0e15 {
                return Err(FlagellaError::invalid(key, x, "this key takes an integer"));
            }
            *slot = toml::Value::Integer(x as i64);
        }
        toml::Value::Float(_) => *slot = toml::Value::Float(x),
        _ => {
            return Err(FlagellaError::invalid(
                key,
                x,
                "not a numeric key of the run configuration (sweep axes set numbers only)",
            ))
        }
    }
    Ok(())
}

/// Sets the number `x` at the dotted `key` of `config` (generic: through the TOML value
/// tree, so every numeric key works and unknown keys are rejected by name).
pub fn set_plain_key(config: &RunConfig, key: &str, x: f64) -> Result<RunConfig> {
    let steps = parse_path(key)?;
    let mut root = toml::Value::try_from(config.with_explicit_flagella())
        .map_err(|e| FlagellaError::parse(format!("cannot serialise the base configuration: {e}")))?;
    let mut node = &mut root;
    for (n, step) in steps.iter().enumerate() {
        let last = n + 1 == steps.len();
        let prefix = || {
            let mut s = String::new();
            for st in &steps[..=n] {
                match st {
                    Step::Key(k) if s.is_empty() => s.push_str(k),
                    Step::Key(k) => {
                        s.push('.');
                        s.push_str(k);
                    }
                    Step::Index(i) => s.push_str(&format!("[{i}]")),
                }
            }
            s
        };
        match step {
            Step::Key(k) => {
                let table = node.as_table_mut().ok_or_else(|| {
                    FlagellaError::invalid(key, x, format!("`{}` is not a table", prefix()))
                })?;
                if last {
                    match table.get_mut(k.as_str()) {
                        Some(slot) => set_number(slot, x, key)?,
                        None => {
                            // An optional key unset in the base: insert it; deserialisation
                            // below rejects it if it is not a field.
                            table.insert(k.clone(), toml::Value::Float(x));
                        }
                    }
                    break;
                }
                if !table.contains_key(k.as_str()) {
                    let unset = matches!(steps.get(n + 1), Some(Step::Index(_)));
                    if unset {
                        return Err(FlagellaError::invalid(
                            key,
                            x,
                            format!(
                                "`{}` is not set in [base]: give the whole array there, then sweep one entry",
                                prefix()
                            ),
                        ));
                    }
                    return Err(FlagellaError::invalid(
                        key,
                        x,
                        format!("unknown section `{}` of the run configuration", prefix()),
                    ));
                }
                node = table.get_mut(k.as_str()).expect("checked above");
            }
            Step::Index(i) => {
                let array = node.as_array_mut().ok_or_else(|| {
                    FlagellaError::invalid(key, x, format!("`{}` is not an array", prefix()))
                })?;
                let len = array.len();
                let slot = array.get_mut(*i).ok_or_else(|| {
                    FlagellaError::invalid(
                        key,
                        x,
                        format!("index out of range (the array has {len} entries)"),
                    )
                })?;
                if last {
                    set_number(slot, x, key)?;
                    break;
                }
                node = slot;
            }
        }
    }
    root.try_into::<RunConfig>()
        .map_err(|e| FlagellaError::invalid(key, x, format!("cannot set this key: {}", e.to_string().trim())))
}

/// Applies the normalised keys (after the plain ones), `R` fixed; see [`NormalisedKey`].
pub fn apply_normalised(config: &mut RunConfig, values: &[(NormalisedKey, f64)]) -> Result<()> {
    let get = |k: NormalisedKey| values.iter().find(|(n, _)| *n == k).map(|(_, v)| *v);
    for (k, v) in values {
        let ok = match k {
            NormalisedKey::Omega => v.is_finite() && *v >= 0.0,
            _ => v.is_finite() && *v > 0.0,
        };
        if !ok {
            return Err(FlagellaError::invalid(
                k.name(),
                v,
                if *k == NormalisedKey::Omega {
                    "must be a finite number >= 0"
                } else {
                    "must be a finite number > 0"
                },
            ));
        }
    }
    let (lam_l, r_lam, l_r) = (
        get(NormalisedKey::LambdaOverL),
        get(NormalisedKey::ROverLambda),
        get(NormalisedKey::LOverR),
    );
    if lam_l.is_some() && r_lam.is_some() && l_r.is_some() {
        return Err(FlagellaError::invalid(
            "lambda_over_l",
            "with R_over_lambda and l_over_R",
            "at most two of lambda_over_l, R_over_lambda, l_over_R (R is fixed)",
        ));
    }
    *config = config.with_explicit_flagella();
    // The shape ratios apply to every flagellum, each keeping its own R.
    let set_shape = |r: f64, pitch: &mut f64, axial_length: &mut f64| {
        if let Some(q) = r_lam {
            *pitch = r / q;
        }
        if let Some(q) = l_r {
            *axial_length = q * r;
        }
        if let Some(q) = lam_l {
            if l_r.is_some() {
                *pitch = q * *axial_length;
            } else {
                *axial_length = *pitch / q;
            }
        }
    };
    let signed = |base: f64, w: f64| {
        if base < 0.0 {
            -w
        } else if base > 0.0 {
            w
        } else {
            0.0
        }
    };
    if let Some(pair) = config.flagella.as_mut() {
        let r = pair.helix_radius;
        set_shape(r, &mut pair.pitch, &mut pair.axial_length);
        if let Some(q) = get(NormalisedKey::DOverR) {
            pair.spacing = q * r;
        }
    } else if get(NormalisedKey::DOverR).is_some() {
        return Err(FlagellaError::invalid(
            "d_over_R",
            "with [[flagellum]]",
            "the `d_over_R` axis sets the spacing of the [flagella] pair: use plain `flagellum[i].position` \
             axes for other layouts",
        ));
    }
    for f in config.flagellum.iter_mut() {
        set_shape(f.helix_radius, &mut f.pitch, &mut f.axial_length);
    }
    if let Some(w) = get(NormalisedKey::Omega) {
        let table = |what: &str| {
            FlagellaError::invalid(
                "omega",
                w,
                format!("the `omega` axis needs constant rates: remove the spin table from [base] ({what})"),
            )
        };
        if let Some(spin) = config.spin.as_mut() {
            if spin.table_time.is_some() || spin.table_omega.is_some() {
                return Err(table("spin"));
            }
            let base = spin.omega.unwrap_or(crate::config::DEFAULT_OMEGA);
            let signed_pair = |b: f64| if b < 0.0 { -w } else { w };
            spin.omega = Some([signed_pair(base[0]), signed_pair(base[1])]);
        }
        for (i, f) in config.flagellum.iter_mut().enumerate() {
            if f.table_time.is_some() || f.table_omega.is_some() {
                return Err(table(&format!("flagellum[{i}]")));
            }
            f.omega = Some(signed(f.omega.unwrap_or(0.0), w));
        }
    }
    Ok(())
}

/// Plain keys that the given normalised keys overwrite.
fn overwritten(normalised: &[NormalisedKey]) -> Vec<&'static str> {
    let has = |k| normalised.contains(&k);
    let mut out = Vec::new();
    if has(NormalisedKey::ROverLambda) || (has(NormalisedKey::LambdaOverL) && has(NormalisedKey::LOverR)) {
        out.push("flagella.pitch");
    }
    if has(NormalisedKey::LOverR) || (has(NormalisedKey::LambdaOverL) && !has(NormalisedKey::LOverR)) {
        out.push("flagella.axial_length");
    }
    if has(NormalisedKey::DOverR) {
        out.push("flagella.spacing");
    }
    if has(NormalisedKey::Omega) {
        out.push("spin.omega");
    }
    out
}

fn generate(axis: &AxisConfig, n: usize) -> Result<Vec<f64>> {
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
                "free",
                "sweeps evaluate the pivot set-up (loads about the pivot, steady pitch)",
            ));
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
            if let Some(c) = clobbered
                .iter()
                .find(|c| a.key == **c || a.key.starts_with(&format!("{c}[")))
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
        plan.config_at(&plan.point(0))?;
        Ok(plan)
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

/// A load provider that remembers the first condition estimate.
struct Recording {
    inner: DirectLoads,
    condition: Option<f64>,
}

impl LoadProvider for Recording {
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse> {
        let r = self.inner.response(phase)?;
        if self.condition.is_none() {
            self.condition = r.condition;
        }
        Ok(r)
    }
}

/// Evaluates `quantity` for one run configuration (single-threaded). The outputs start with
/// the point's geometry (of flagellum 1: `helix_radius_m`, `pitch_m`, `axial_length_m`; the
/// pair's `spacing_m` when the robot is a pair) and rates (`omega_{i}_rad_s`, `i = 1..N`),
/// then:
///
/// * loads: `thrust_{i}_N`, `torque_y_N_m`, `torque_amplitude_N_m`, `damping_N_m_s`, `F_bar`
///   (of flagellum 1), `T_bar`, `condition`;
/// * steady: `torque_y_N_m`, `steady_torque_N_m`, `steady_pitch_analytic_rad`,
///   `time_constant_s`;
/// * pivot: `steady_pitch_rad`, `steady_pitch_analytic_rad` (NaN if the robot tumbles),
///   `rise_time_s` (NaN if never reached), `pitch_oscillation_amplitude_rad`.
///
/// Rates are the constant `spin.omega` (a table's final rates).
pub fn evaluate_config(
    config: &RunConfig,
    quantity: Quantity,
    phase_samples: usize,
) -> Result<Vec<(String, f64)>> {
    let problem = config.build()?;
    let setup = match &problem.setup {
        Setup::Pivot(s) => s.clone(),
        Setup::Free(_) | Setup::Clamped => {
            return Err(FlagellaError::invalid(
                "setup",
                config.setup.name(),
                "sweeps evaluate the pivot set-up",
            ))
        }
    };
    let model = problem.pivot_model(&setup, problem.spin.clone());
    let mut loads = Recording {
        inner: problem.direct_loads(model.load_request()),
        condition: None,
    };
    let omega = problem.spin.omega(problem.time.duration);
    let f = &problem.robot.flagella[0].design;
    let mut out: Vec<(String, f64)> = Vec::new();
    let mut put = |name: &str, v: f64| out.push((name.to_string(), v));
    put("helix_radius_m", f.helix_radius);
    put("pitch_m", f.pitch);
    put("axial_length_m", f.axial_length);
    if let Some(d) = problem.robot.pair_spacing() {
        put("spacing_m", d);
    }
    for (i, w) in omega.iter().enumerate() {
        put(&format!("omega_{}_rad_s", i + 1), *w);
    }
    let w = omega.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    match quantity {
        Quantity::Loads => {
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let l = f.contour_length_per_turn();
            let mu = problem.viscosity;
            let r = f.helix_radius;
            for (i, t) in avg.thrust.iter().enumerate() {
                put(&format!("thrust_{}_N", i + 1), *t);
            }
            put("torque_y_N_m", avg.torque_y);
            put("torque_amplitude_N_m", avg.torque_amplitude);
            put("damping_N_m_s", avg.damping);
            put("F_bar", avg.thrust[0] / (mu * w * r * l));
            put("T_bar", avg.torque_y / (mu * w * r * r * l));
            put("condition", loads.condition.unwrap_or(f64::NAN));
        }
        Quantity::Steady => {
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let s = model.steady_state(&avg)?;
            put("torque_y_N_m", avg.torque_y);
            put("steady_torque_N_m", s.torque);
            put("steady_pitch_analytic_rad", s.pitch);
            put("time_constant_s", s.time_constant);
        }
        Quantity::Pivot => {
            let run = model.simulate(&mut loads, 0, &mut |_, _| {})?;
            let samples = &run.samples;
            let end = samples.last().map_or(0.0, |s| s.time);
            let window = if w > 0.0 {
                (2.0 * std::f64::consts::PI / w).min(0.5 * end)
            } else {
                0.1 * end
            };
            let last: Vec<f64> = samples
                .iter()
                .filter(|s| s.time > end - window + 1e-12)
                .map(|s| s.beta)
                .collect();
            let steady = last.iter().sum::<f64>() / last.len().max(1) as f64;
            let amplitude = 0.5
                * (last.iter().cloned().fold(f64::MIN, f64::max)
                    - last.iter().cloned().fold(f64::MAX, f64::min));
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let analytic = model.steady_state(&avg).map_or(f64::NAN, |s| s.pitch);
            let start = samples[0].beta;
            let rise = samples
                .iter()
                .find(|s| (s.beta - start).abs() >= (1.0 - (-1.0f64).exp()) * (steady - start).abs())
                .map_or(f64::NAN, |s| s.time);
            put("steady_pitch_rad", steady);
            put("steady_pitch_analytic_rad", analytic);
            put("rise_time_s", rise);
            put("pitch_oscillation_amplitude_rad", amplitude);
        }
    }
    Ok(out)
}

/// The default evaluator: [`SweepPlan::config_at`] then [`evaluate_config`]; any error
/// (invalid configuration, ill-conditioned system, unreachable steady state) is recorded in
/// the result.
pub fn evaluate_point(plan: &SweepPlan, point: &Point) -> PointResult {
    let result = plan
        .config_at(point)
        .and_then(|c| evaluate_config(&c, plan.config.quantity, plan.config.phase_samples));
    let (outputs, error) = match result {
        Ok(o) => (o, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    };
    PointResult {
        index: point.index,
        coordinates: point.coordinates.clone(),
        outputs,
        error,
    }
}

/// Formats a number exactly (shortest round trip, exponent form; `NaN`, `inf`, `-inf`).
pub fn format_number(v: f64) -> String {
    format!("{v:e}")
}

fn parse_number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok()
}

/// A subset of the points: those with `index % count == index_of_shard`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Shard::ALL
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// Every point.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// A checked shard.
    pub fn new(index: usize, count: usize) -> Result<Self> {
        if count == 0 || index >= count {
            return Err(FlagellaError::invalid(
                "shard",
                format!("{index}/{count}"),
                "I/K with 0 <= I < K (0-based)",
            ));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/K`.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || {
            FlagellaError::invalid(
                "shard",
                format!("\"{text}\""),
                "I/K with 0 <= I < K (0-based), e.g. 3/8",
            )
        };
        let (i, k) = text.trim().split_once('/').ok_or_else(bad)?;
        let i = i.trim().parse::<usize>().map_err(|_| bad())?;
        let k = k.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(i, k)
    }

    /// From SLURM array variables read by `get`: `SLURM_ARRAY_TASK_ID` with
    /// `SLURM_ARRAY_TASK_COUNT`, or with `SLURM_ARRAY_TASK_MIN`/`_MAX` (K = MAX - MIN + 1,
    /// I = ID - MIN). `None` outside a job array.
    pub fn from_vars(get: &dyn Fn(&str) -> Option<String>) -> Result<Option<Self>> {
        let num =
            |name: &str| -> Result<Option<usize>> {
                match get(name) {
                    None => Ok(None),
                    Some(s) if s.trim().is_empty() => Ok(None),
                    Some(s) => s.trim().parse::<usize>().map(Some).map_err(|_| {
                        FlagellaError::invalid(name, format!("\"{s}\""), "a non-negative integer")
                    }),
                }
            };
        let Some(id) = num("SLURM_ARRAY_TASK_ID")? else {
            return Ok(None);
        };
        let min = num("SLURM_ARRAY_TASK_MIN")?;
        let max = num("SLURM_ARRAY_TASK_MAX")?;
        if let (Some(min), Some(max)) = (min, max) {
            if max < min || id < min || id > max {
                return Err(FlagellaError::invalid(
                    "SLURM_ARRAY_TASK_ID",
                    id,
                    format!("must lie in SLURM_ARRAY_TASK_MIN..=MAX = {min}..={max}"),
                ));
            }
            let count = max - min + 1;
            if let Some(c) = num("SLURM_ARRAY_TASK_COUNT")? {
                if c != count {
                    return Err(FlagellaError::invalid(
                        "SLURM_ARRAY_TASK_COUNT",
                        c,
                        format!(
                            "the array {min}..={max} is not contiguous: give --shard I/K explicitly \
                             (shards need ids 0..K or MIN..=MAX without gaps)"
                        ),
                    ));
                }
            }
            return Shard::new(id - min, count).map(Some);
        }
        match num("SLURM_ARRAY_TASK_COUNT")? {
            Some(count) => Shard::new(id, count).map(Some),
            None => Err(FlagellaError::invalid(
                "SLURM_ARRAY_TASK_ID",
                id,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )),
        }
    }

    /// [`from_vars`](Self::from_vars) on the process environment.
    pub fn from_env() -> Result<Option<Self>> {
        Shard::from_vars(&|name| std::env::var(name).ok())
    }

    /// Whether point `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.count == self.index
    }
}

/// Threads from `SLURM_CPUS_PER_TASK`, if set.
pub fn threads_from_env() -> Result<Option<usize>> {
    match std::env::var("SLURM_CPUS_PER_TASK") {
        Ok(s) if !s.trim().is_empty() => match s.trim().parse::<usize>() {
            Ok(n) if n > 0 => Ok(Some(n)),
            _ => Err(FlagellaError::invalid(
                "SLURM_CPUS_PER_TASK",
                format!("\"{s}\""),
                "a positive integer",
            )),
        },
        _ => Ok(None),
    }
}

/// Driver options.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SweepOptions {
    /// Which points to run.
    pub shard: Shard,
    /// Worker threads (a local pool); `None`: rayon's default (the number of CPUs).
    pub threads: Option<usize>,
}

/// What a driver call did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepReport {
    /// Points of the whole sweep.
    pub total: usize,
    /// Points of this shard.
    pub in_shard: usize,
    /// Points of this shard found finished and skipped.
    pub skipped: usize,
    /// Points computed by this call.
    pub computed: usize,
    /// Points of this shard whose result carries an error.
    pub errors: usize,
}

/// The manifest of an output directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// [`FORMAT_VERSION`].
    pub format: u32,
    /// Sweep name.
    pub name: String,
    /// Quantity.
    pub quantity: Quantity,
    /// Hash of `canonical`.
    pub hash: String,
    /// Number of points.
    pub points: usize,
    /// Axis keys with their values (exact decimal strings).
    pub axes: Vec<ManifestAxis>,
    /// The canonical description.
    pub canonical: String,
}

/// An axis in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestAxis {
    /// Key.
    pub key: String,
    /// Values, exact decimal strings ([`format_number`]).
    pub values: Vec<String>,
}

impl Manifest {
    /// The manifest of a plan.
    pub fn of(plan: &SweepPlan) -> Self {
        Manifest {
            format: FORMAT_VERSION,
            name: plan.config.name.clone(),
            quantity: plan.config.quantity,
            hash: plan.hash.clone(),
            points: plan.len,
            axes: plan
                .axes
                .iter()
                .map(|a| ManifestAxis {
                    key: a.key.clone(),
                    values: a.values.iter().map(|v| format_number(*v)).collect(),
                })
                .collect(),
            canonical: plan.canonical.clone(),
        }
    }

    /// Reads `DIR/manifest.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| io_error(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| FlagellaError::io_message(&path, format!("not a sweep manifest: {e}")))
    }

    fn point(&self, index: usize) -> Vec<f64> {
        let mut rest = index;
        let mut coordinates = vec![0.0; self.axes.len()];
        for (a, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            coordinates[a] = parse_number(&axis.values[rest % n]).unwrap_or(f64::NAN);
            rest /= n;
        }
        coordinates
    }
}

/// On-disk form of a point result.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    format: u32,
    hash: String,
    index: usize,
    coordinates: Vec<(String, String)>,
    outputs: Vec<(String, String)>,
    error: Option<String>,
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> FlagellaError {
    FlagellaError::io_message(path, e.to_string())
}

/// The file of point `index`: `DIR/points/point_NNNNNN.json`.
pub fn point_path(dir: &Path, index: usize) -> PathBuf {
    dir.join("points").join(format!("point_{index:06}.json"))
}

/// Writes `bytes` to `path` atomically: a temporary file next to it, fsync, rename, then
/// fsync of the directory (best effort).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!("{name}.tmp.{}", std::process::id()));
    {
        let mut file = std::fs::File::create(&tmp).map_err(|e| io_error(&tmp, e))?;
        file.write_all(bytes).map_err(|e| io_error(&tmp, e))?;
        file.sync_all().map_err(|e| io_error(&tmp, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| io_error(path, e))?;
    if let Some(parent) = path.parent() {
        if let Ok(d) = std::fs::File::open(parent) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Reads the result of point `index` if its file exists, parses and belongs to the sweep
/// with `hash`.
pub fn read_point(dir: &Path, hash: &str, index: usize) -> Option<PointResult> {
    let text = std::fs::read_to_string(point_path(dir, index)).ok()?;
    let file: PointFile = serde_json::from_str(&text).ok()?;
    if file.format != FORMAT_VERSION || file.hash != hash || file.index != index {
        return None;
    }
    let mut outputs = Vec::with_capacity(file.outputs.len());
    for (name, v) in file.outputs {
        outputs.push((name, parse_number(&v)?));
    }
    let mut coordinates = Vec::with_capacity(file.coordinates.len());
    for (_, v) in file.coordinates {
        coordinates.push(parse_number(&v)?);
    }
    Some(PointResult {
        index,
        coordinates,
        outputs,
        error: file.error,
    })
}

/// Writes the result of a point atomically.
pub fn write_point(dir: &Path, plan: &SweepPlan, result: &PointResult) -> Result<()> {
    let file = PointFile {
        format: FORMAT_VERSION,
        hash: plan.hash.clone(),
        index: result.index,
        coordinates: plan
            .axes
            .iter()
            .zip(&result.coordinates)
            .map(|(a, v)| (a.key.clone(), format_number(*v)))
            .collect(),
        outputs: result
            .outputs
            .iter()
            .map(|(n, v)| (n.clone(), format_number(*v)))
            .collect(),
        error: result.error.clone(),
    };
    let text = serde_json::to_string_pretty(&file).map_err(|e| FlagellaError::parse(e.to_string()))? + "\n";
    write_atomic(&point_path(dir, result.index), text.as_bytes())
}

/// Creates `DIR`, `DIR/points` and `DIR/manifest.json`, or checks that an existing manifest
/// describes the same sweep (same hash).
pub fn prepare_directory(dir: &Path, plan: &SweepPlan) -> Result<()> {
    let points = dir.join("points");
    std::fs::create_dir_all(&points).map_err(|e| io_error(&points, e))?;
    let path = dir.join("manifest.json");
    if path.exists() {
        let existing = Manifest::read(dir)?;
        if existing.hash != plan.hash {
            return Err(FlagellaError::io_message(
                dir,
                format!(
                    "holds a different sweep (`{}`, hash {}) than this sweep file (`{}`, hash {}): \
                     refusing to resume; use another output directory or delete this one",
                    existing.name, existing.hash, plan.config.name, plan.hash
                ),
            ));
        }
        return Ok(());
    }
    let text = serde_json::to_string_pretty(&Manifest::of(plan))
        .map_err(|e| FlagellaError::parse(e.to_string()))?
        + "\n";
    write_atomic(&path, text.as_bytes())
}

/// Runs the points of `options.shard` with [`evaluate_point`]; see [`run_sweep_with`].
pub fn run_sweep(
    plan: &SweepPlan,
    dir: &Path,
    options: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepReport> {
    run_sweep_with(plan, dir, options, &evaluate_point, progress)
}

/// The parallel driver. Prepares `dir` ([`prepare_directory`]), skips the points of the
/// shard whose result file is valid, evaluates the others with `evaluate` in a local rayon
/// pool of `options.threads` threads (the global pool is never used) and writes every
/// result atomically as soon as it is known. `progress(n)` is called with the number of the
/// shard's points finished so far (skipped ones included; first with the skipped count). A
/// panicking evaluation is recorded as the point's error; an I/O error stops the sweep.
pub fn run_sweep_with(
    plan: &SweepPlan,
    dir: &Path,
    options: &SweepOptions,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepReport> {
    let shard = Shard::new(options.shard.index, options.shard.count)?;
    prepare_directory(dir, plan)?;
    let mine: Vec<usize> = (0..plan.len).filter(|i| shard.contains(*i)).collect();
    let mut todo = Vec::new();
    let mut errors = 0;
    for &i in &mine {
        match read_point(dir, &plan.hash, i) {
            Some(r) => errors += usize::from(r.error.is_some()),
            None => todo.push(i),
        }
    }
    // Stale temporary files of this shard's points (a killed writer) are removed.
    if let Ok(entries) = std::fs::read_dir(dir.join("points")) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if let Some(rest) = name.strip_prefix("point_") {
                if let Some((index, tail)) = rest.split_once(".json.tmp") {
                    let pid_mine = tail.trim_start_matches('.') == std::process::id().to_string();
                    if let Ok(i) = index.parse::<usize>() {
                        if shard.contains(i) && !pid_mine {
                            let _ = std::fs::remove_file(entry.path());
                        }
                    }
                }
            }
        }
    }
    let skipped = mine.len() - todo.len();
    let finished = AtomicUsize::new(skipped);
    let failed = AtomicUsize::new(0);
    progress(skipped);
    let pool = local_pool(options.threads)?;
    pool.install(|| {
        todo.par_iter().with_max_len(1).try_for_each(|&i| -> Result<()> {
            let point = plan.point(i);
            let result = guarded(plan, &point, evaluate);
            if result.error.is_some() {
                failed.fetch_add(1, Ordering::Relaxed);
            }
            write_point(dir, plan, &result)?;
            progress(finished.fetch_add(1, Ordering::SeqCst) + 1);
            Ok(())
        })
    })?;
    Ok(SweepReport {
        total: plan.len,
        in_shard: mine.len(),
        skipped,
        computed: todo.len(),
        errors: errors + failed.load(Ordering::Relaxed),
    })
}

/// Reads the manifest and every point result of `dir`, in index order; refuses (saying how
/// many and which) if any point is missing or unreadable.
pub fn read_results(dir: &Path) -> Result<(Manifest, Vec<PointResult>)> {
    let manifest = Manifest::read(dir)?;
    let mut results = Vec::with_capacity(manifest.points);
    let mut missing = Vec::new();
    for i in 0..manifest.points {
        match read_point(dir, &manifest.hash, i) {
            Some(r) => results.push(r),
            None => missing.push(i),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
        return Err(FlagellaError::io_message(
            dir,
            format!(
                "{} of {} points are missing or unreadable (first: {}{}); run the missing shards \
                 (`flagella sweep` resumes) before merging",
                missing.len(),
                manifest.points,
                shown.join(", "),
                if missing.len() > 10 { ", ..." } else { "" }
            ),
        ));
    }
    Ok((manifest, results))
}

/// Evaluates every point in memory (no files), in a local pool of `threads` threads (`None`:
/// rayon's default); results in index order. For callers that want the numbers directly
/// (figures); `progress(n)` as in [`run_sweep_with`].
pub fn evaluate_all(
    plan: &SweepPlan,
    threads: Option<usize>,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PointResult>> {
    let pool = local_pool(threads)?;
    let finished = AtomicUsize::new(0);
    Ok(pool.install(|| {
        (0..plan.len)
            .into_par_iter()
            .with_max_len(1)
            .map(|i| {
                let r = guarded(plan, &plan.point(i), evaluate);
                progress(finished.fetch_add(1, Ordering::SeqCst) + 1);
                r
            })
            .collect()
    }))
}

fn local_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(FlagellaError::invalid("threads", 0, "must be at least 1"));
        }
        builder = builder.num_threads(n);
    }
    builder
        .build()
        .map_err(|e| FlagellaError::io_message(Path::new("thread pool"), e.to_string()))
}

/// Runs `evaluate`, turning a panic into the point's error.
fn guarded(
    plan: &SweepPlan,
    point: &Point,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
) -> PointResult {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| evaluate(plan, point))).unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        PointResult {
            index: point.index,
            coordinates: point.coordinates.clone(),
            outputs: Vec::new(),
            error: Some(format!("evaluation panicked: {message}")),
        }
    })
}

/// What [`merge`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Points merged.
    pub points: usize,
    /// Points with an error.
    pub errors: usize,
    /// The CSV file.
    pub csv: PathBuf,
    /// The JSON summary.
    pub json: PathBuf,
}

#[derive(Serialize)]
struct Summary<'a> {
    format: u32,
    name: &'a str,
    quantity: Quantity,
    hash: &'a str,
    points: usize,
    errors: usize,
    axes: Vec<SummaryAxis<'a>>,
    columns: &'a [String],
    failed: Vec<Failed<'a>>,
}

#[derive(Serialize)]
struct SummaryAxis<'a> {
    key: &'a str,
    values: Vec<f64>,
}

#[derive(Serialize)]
struct Failed<'a> {
    index: usize,
    error: &'a str,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Merges the point files of `dir` into `results.csv` (or `csv`) and `results.json` (next to
/// the CSV, same stem). Refuses if any point is missing, saying how many. Rows are sorted by
/// index; columns are `index`, the axis keys, the outputs (first appearance in index order)
/// and `error`; numbers use [`format_number`]. Identical point files give identical bytes.
pub fn merge(dir: &Path, csv: Option<&Path>) -> Result<MergeReport> {
    let (manifest, results) = read_results(dir)?;
    let mut outputs: Vec<String> = Vec::new();
    for r in &results {
        for (n, _) in &r.outputs {
            if !outputs.contains(n) {
                outputs.push(n.clone());
            }
        }
    }
    let mut columns = vec!["index".to_string()];
    columns.extend(manifest.axes.iter().map(|a| a.key.clone()));
    columns.extend(outputs.iter().cloned());
    columns.push("error".to_string());
    let mut text = String::new();
    text.push_str(&columns.iter().map(|c| csv_field(c)).collect::<Vec<_>>().join(","));
    text.push('\n');
    let mut errors = 0;
    for r in &results {
        let mut row = vec![r.index.to_string()];
        row.extend(manifest.point(r.index).iter().map(|v| format_number(*v)));
        for n in &outputs {
            row.push(r.output(n).map(format_number).unwrap_or_default());
        }
        row.push(csv_field(r.error.as_deref().unwrap_or("")));
        errors += usize::from(r.error.is_some());
        text.push_str(&row.join(","));
        text.push('\n');
    }
    let csv_path = csv
        .map(Path::to_path_buf)
        .unwrap_or_else(|| dir.join("results.csv"));
    let json_path = csv_path.with_extension("json");
    let summary = Summary {
        format: FORMAT_VERSION,
        name: &manifest.name,
        quantity: manifest.quantity,
        hash: &manifest.hash,
        points: manifest.points,
        errors,
        axes: manifest
            .axes
            .iter()
            .map(|a| SummaryAxis {
                key: &a.key,
                values: a
                    .values
                    .iter()
                    .map(|v| parse_number(v).unwrap_or(f64::NAN))
                    .collect(),
            })
            .collect(),
        columns: &columns,
        failed: results
            .iter()
            .filter_map(|r| {
                r.error.as_deref().map(|e| Failed {
                    index: r.index,
                    error: e,
                })
            })
            .collect(),
    };
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| FlagellaError::parse(e.to_string()))? + "\n";
    if let Some(parent) = csv_path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|e| io_error(parent, e))?;
        }
    }
    write_atomic(&csv_path, text.as_bytes())?;
    write_atomic(&json_path, json.as_bytes())?;
    Ok(MergeReport {
        points: manifest.points,
        errors,
        csv: csv_path,
        json: json_path,
    })
}
