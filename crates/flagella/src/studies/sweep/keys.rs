//! Axis keys: the dotted numeric keys of the run configuration (`flagella.pitch`,
//! `spin.omega[0]`), parsed and set generically through the TOML value tree, and the paper's
//! normalised ratios ([`NormalisedKey`]), applied after the plain keys with `R` fixed, with
//! the plain keys they overwrite.

use crate::config::RunConfig;
use crate::{FlagellaError, Result};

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

/// What a plain (non-normalised) key addresses.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// A table key (`head.mass`).
    Key(String),
    /// An array index (`[2]`).
    Index(usize),
}

/// Splits a dotted key (`spin.omega[0]`) into its table keys and array indices; refuses empty
/// or non-identifier names, unclosed `[`, non-integer indices and text after an index.
pub fn parse_path(key: &str) -> Result<Vec<Step>> {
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
/// `flagellum[*]` stands for any index of the `[[flagellum]]` tables (see
/// [`index_pattern`]).
pub fn overwritten(normalised: &[NormalisedKey]) -> Vec<&'static str> {
    let has = |k| normalised.contains(&k);
    let mut out = Vec::new();
    if has(NormalisedKey::ROverLambda) || (has(NormalisedKey::LambdaOverL) && has(NormalisedKey::LOverR)) {
        out.extend(["flagella.pitch", "flagellum[*].pitch"]);
    }
    if has(NormalisedKey::LOverR) || (has(NormalisedKey::LambdaOverL) && !has(NormalisedKey::LOverR)) {
        out.extend(["flagella.axial_length", "flagellum[*].axial_length"]);
    }
    if has(NormalisedKey::DOverR) {
        out.push("flagella.spacing");
    }
    if has(NormalisedKey::Omega) {
        out.extend(["spin.omega", "flagellum[*].omega"]);
    }
    out
}

/// `key` with the index of a `[[flagellum]]` table replaced by `*`
/// (`flagellum[3].pitch` -> `flagellum[*].pitch`), to compare with [`overwritten`].
pub fn index_pattern(key: &str) -> String {
    match key
        .strip_prefix("flagellum[")
        .and_then(|rest| rest.split_once(']'))
    {
        Some((index, rest)) if index.chars().all(|c| c.is_ascii_digit()) => format!("flagellum[*]{rest}"),
        _ => key.to_string(),
    }
}
