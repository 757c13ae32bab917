//! Property: no input makes configuration parsing or validation panic, and every
//! invalid-parameter error names a key the user wrote. Random keys of the run, control and
//! resistance configurations get random values (any float, including NaN, infinities,
//! subnormals and 1e±300; integers; strings; arrays of any length; tables); each document
//! is parsed and validated in full. The error's field must end in a key that appears in the
//! document, or be a required key reported as missing.

use flagella::config::{ControlConfig, ResistanceConfig, RunConfig};
use flagella::error::ConfigError;
use flagella::FlagellaError;
use proptest::prelude::*;

/// Keys of every section, with the table they live in ("" for the top level).
const RUN_KEYS: &[(&str, &str)] = &[
    ("", "model"),
    ("", "coupling"),
    ("", "setup"),
    ("fluid", "viscosity"),
    ("fluid", "density"),
    ("discretization", "segment_length"),
    ("discretization", "epsilon_factor"),
    ("discretization", "epsilon"),
    ("discretization", "max_condition"),
    ("discretization", "max_memory_gb"),
    ("head", "shape"),
    ("head", "radius"),
    ("head", "height"),
    ("head", "mass"),
    ("head", "com_offset"),
    ("head", "c_t"),
    ("head", "c_r"),
    ("head", "c_r_coupled"),
    ("head", "gravity"),
    ("head", "inertia"),
    ("flagella", "helix_radius"),
    ("flagella", "pitch"),
    ("flagella", "axial_length"),
    ("flagella", "filament_radius"),
    ("flagella", "spacing"),
    ("flagella", "shaft_length"),
    ("flagella", "phase"),
    ("flagella", "handedness"),
    ("spin", "omega"),
    ("spin", "table_time"),
    ("spin", "table_omega"),
    ("time", "dt"),
    ("time", "duration"),
    ("time", "output_every"),
    ("time", "vtk_every"),
    ("time", "integrator"),
    ("pivot", "point"),
    ("pivot", "initial_pitch"),
    ("pivot", "initial_rate"),
    ("free", "position"),
    ("free", "orientation"),
    ("modes", "omega"),
    ("modes", "samples"),
    ("modes", "patterns"),
    ("control", "kp"),
    ("control", "lqr_q"),
    ("control", "lqr_r"),
    ("control", "sample_period"),
    ("control", "identification_samples"),
    ("control", "identification_omegas"),
    ("control", "max_spin_rate"),
    ("control", "reference"),
    ("control", "disturbance"),
    ("control", "target_direction"),
    ("control", "pattern"),
];

fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(1e300),
        Just(-1e300),
        Just(1e-300),
        Just(0.0),
        -10.0..10.0f64,
    ]
}

fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => float().prop_map(toml_float),
        2 => prop::collection::vec(float(), 2..4)
            .prop_map(|v| format!("[{}]", v.into_iter().map(toml_float).collect::<Vec<_>>().join(", "))),
        1 => any::<i64>().prop_map(|i| i.to_string()),
        1 => "[a-z]{0,8}".prop_map(|s| format!("\"{s}\"")),
        1 => prop::collection::vec(float(), 0..6)
            .prop_map(|v| format!("[{}]", v.into_iter().map(toml_float).collect::<Vec<_>>().join(", "))),
        1 => prop::collection::vec(prop::collection::vec(float(), 0..4), 0..3).prop_map(|rows| {
            let rows: Vec<String> = rows
                .into_iter()
                .map(|r| format!("[{}]", r.into_iter().map(toml_float).collect::<Vec<_>>().join(", ")))
                .collect();
            format!("[{}]", rows.join(", "))
        }),
        1 => Just("{ x = 1 }".to_string()),
        1 => Just("true".to_string()),
    ]
}

/// A document setting the chosen keys (one table each, in the order given); `keys` limits
/// the choice to the first `keys` entries of [`RUN_KEYS`] (the run keys come first).
fn document(entries: &[(usize, String)], keys: usize) -> String {
    let mut top = String::new();
    let mut tables: Vec<(&str, String)> = Vec::new();
    for (k, v) in entries {
        let (table, key) = RUN_KEYS[*k % keys];
        if table.is_empty() {
            top.push_str(&format!("{key} = {v}\n"));
        } else {
            match tables.iter_mut().find(|(t, _)| *t == table) {
                Some((_, body)) if !body.contains(&format!("\n{key} =")) => {
                    body.push_str(&format!("{key} = {v}\n"))
                }
                Some(_) => {}
                None => tables.push((table, format!("\n{key} = {v}\n"))),
            }
        }
    }
    for (t, body) in tables {
        top.push_str(&format!("[{t}]{body}"));
    }
    top
}

/// The keys and table names written in `source`.
fn written_keys(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            if let Some(table) = l.strip_prefix('[') {
                Some(table.trim_matches(|c| c == '[' || c == ']').to_string())
            } else {
                l.split_once('=').map(|(k, _)| k.trim().to_string())
            }
        })
        .collect()
}

/// The error names a key of `source`: its field ends in one (or is a required key reported
/// missing), or, for a conflict between two keys, its message names one as a word.
fn names_a_written_key(e: &FlagellaError, source: &str) -> bool {
    let written = written_keys(source);
    let message = e.to_string();
    let mentions = written.iter().any(|k| {
        message
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|w| w == k.rsplit('.').next().unwrap_or(k))
    });
    match e {
        FlagellaError::Config(ConfigError::InvalidParameter { field, value, .. }) => {
            let last = field.rsplit('.').next().unwrap_or(field);
            let last = last.split('[').next().unwrap_or(last);
            value == "missing" || written.iter().any(|k| k.ends_with(last)) || mentions
        }
        _ => true,
    }
}

proptest! {
    // A fixed seed: the same cases on every run (CI is deterministic); FUZZ_CASES runs more.
    #![proptest_config(ProptestConfig {
        cases: std::env::var("FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(600),
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_215),
        failure_persistence: None,
        .. ProptestConfig::default()
    })]

    #[test]
    fn validation_never_panics_and_names_what_was_written(
        entries in prop::collection::vec((0usize..1000, value()), 1..4),
        with_control in any::<bool>(),
    ) {
        let run_keys = RUN_KEYS.iter().position(|(t, _)| *t == "control").unwrap_or(RUN_KEYS.len());
        let mut source = document(&entries, if with_control { RUN_KEYS.len() } else { run_keys });
        if with_control && !source.contains("[control]") {
            // A control configuration has its section (without it, the one error is that).
            source.push_str("\n[control]\n");
        }
        let outcome = std::panic::catch_unwind(|| {
            if with_control {
                ControlConfig::from_toml(&source).and_then(|c| c.build().map(|_| ()))
            } else {
                RunConfig::from_toml(&source).and_then(|c| c.build().map(|_| ()))
            }
        });
        prop_assert!(outcome.is_ok(), "panicked on:\n{source}");
        for result in [outcome.unwrap()] {
            if let Err(e) = result {
                prop_assert!(names_a_written_key(&e, &source), "{e}\n--- for ---\n{source}");
            }
        }
    }

    #[test]
    fn resistance_validation_never_panics(
        key in prop::sample::select(vec!["helix_radius", "pitch", "axial_length", "filament_radius",
            "shaft_length", "length", "semi_major", "semi_minor", "origin", "axis", "phase"]),
        v in value(),
    ) {
        // The helix's own keys, but the one under test, which gets the random value.
        let mut source = String::from("reference_point = [0.0, 0.0, 0.0]\n[[filament]]\nshape = \"helix\"\n");
        for (k, default) in [("helix_radius", "0.00636"), ("pitch", "0.0318"), ("axial_length", "0.0954"),
            ("filament_radius", "0.00158")] {
            if k != key {
                source.push_str(&format!("{k} = {default}\n"));
            }
        }
        source.push_str(&format!("{key} = {v}\n"));
        let outcome = std::panic::catch_unwind(|| ResistanceConfig::from_toml(&source).and_then(|c| c.build().map(|_| ())));
        prop_assert!(outcome.is_ok(), "panicked on:\n{source}");
        if let Err(e) = outcome.unwrap() {
            prop_assert!(names_a_written_key(&e, &source), "{e}\n--- for ---\n{source}");
        }
    }
}
