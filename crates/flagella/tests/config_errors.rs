//! Bad input is rejected with an error naming the field and the allowed range, never a
//! panic or a NaN: resistance configs (lengths, radii, eps, segment length, shape, model, NaN,
//! unknown keys) and run configs (overlapping flagella, mass and drag, dt, spin tables).

use flagella::config::{field_location, ResistanceConfig, RunConfig};
use flagella::error::{ConfigError, SolveError};
use flagella::FlagellaError;

const HELIX: &str = r#"
model = "rss"
[fluid]
viscosity = 1.0
[discretization]
segment_length = 0.005
epsilon_factor = 1.031
[[filament]]
shape = "helix"
helix_radius = 0.00636
pitch = 0.0318
axial_length = 0.0954
filament_radius = 0.00158
"#;

fn resistance_error(source: &str) -> FlagellaError {
    match ResistanceConfig::from_toml(source) {
        Err(e) => e,
        Ok(c) => c.build().map(|_| ()).expect_err("config should be rejected"),
    }
}

fn expect_field(source: &str, field: &str) {
    let e = resistance_error(source);
    assert_eq!(e.field(), Some(field), "{e}");
    let message = e.to_string();
    assert!(
        message.contains("must")
            || message.contains("give")
            || message.contains("required")
            || message.contains("not a key"),
        "no rule in: {message}"
    );
    // The field can be located in the source for the line-pointing diagnostic.
    assert!(field_location(source, field).is_some(), "{field} not located");
}

#[test]
fn resistance_config_range_errors_name_the_field() {
    // (line of the valid config, its bad replacement, the field the error must name)
    let cases = [
        (
            "helix_radius = 0.00636",
            "helix_radius = -0.00636",
            "filament[0].helix_radius",
        ),
        ("pitch = 0.0318", "pitch = 0.0", "filament[0].pitch"),
        (
            "axial_length = 0.0954",
            "axial_length = -1.0",
            "filament[0].axial_length",
        ),
        (
            "filament_radius = 0.00158",
            "filament_radius = 0.007",
            "filament[0].filament_radius",
        ),
        (
            "epsilon_factor = 1.031",
            "epsilon_factor = 0.0",
            "discretization.epsilon_factor",
        ),
        (
            "epsilon_factor = 1.031",
            "epsilon = -0.001",
            "discretization.epsilon",
        ),
        (
            "segment_length = 0.005",
            "segment_length = 0.5",
            "discretization.segment_length",
        ),
        (
            "segment_length = 0.005",
            "segment_length = 0.0",
            "discretization.segment_length",
        ),
        ("pitch = 0.0318", "pitch = nan", "filament[0].pitch"),
        ("viscosity = 1.0", "viscosity = inf", "fluid.viscosity"),
    ];
    for (valid, bad, field) in cases {
        expect_field(&HELIX.replace(valid, bad), field);
    }
}

#[test]
fn parse_errors_carry_line_and_column() {
    for (bad, needle) in [
        (HELIX.replace("shape = \"helix\"", "shape = \"cone\""), "cone"),
        (HELIX.replace("model = \"rss\"", "model = \"bem\""), "bem"),
        (
            HELIX.replace("[fluid]", "[fluid]\ntemperature = 3"),
            "temperature",
        ),
        (HELIX.replace("pitch = 0.0318", "pitch = \"big\""), "pitch"),
    ] {
        match ResistanceConfig::from_toml(&bad) {
            Err(FlagellaError::Config(ConfigError::Parse {
                message,
                line,
                column,
            })) => {
                // The parser locates the offending key or value.
                assert!(line.is_some() && column.is_some(), "{message}");
                assert!(message.contains(needle), "{message}");
            }
            other => panic!("expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn shape_keys_are_checked() {
    expect_field(
        &HELIX.replace("pitch = 0.0318", "pitch = 0.0318\nlength = 0.1"),
        "filament[0].length",
    );
    expect_field(&HELIX.replace("pitch = 0.0318\n", ""), "filament[0].pitch");
}

#[test]
fn ill_conditioned_refinement_is_refused() {
    let source = HELIX.replace("segment_length = 0.005", "segment_length = 0.0002");
    let problem = ResistanceConfig::from_toml(&source).unwrap().build().unwrap();
    let e = flagella::hydro::HydroSystem::new(&problem.model, &problem.filaments, 1.0, faer::Par::Seq)
        .err()
        .expect("refused");
    assert!(
        matches!(e, FlagellaError::Solve(SolveError::IllConditioned { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("segment_length/epsilon"), "{e}");
}

fn run_error(source: &str) -> FlagellaError {
    match RunConfig::from_toml(source) {
        Err(e) => e,
        Ok(c) => c.build().map(|_| ()).expect_err("config should be rejected"),
    }
}

#[test]
fn run_config_errors_name_the_field() {
    let cases = [
        ("[flagella]\nspacing = 0.012", "flagella.spacing"),
        ("[head]\nmass = 0.0", "head.mass"),
        ("[head]\nc_t = -4.0", "head.c_t"),
        ("[head]\nc_r = 0.0", "head.c_r"),
        ("[time]\ndt = 0.0", "time.dt"),
        ("[time]\ndt = -0.01", "time.dt"),
        (
            "[spin]\ntable_time = [0.0, 2.0, 1.0]\ntable_omega = [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]",
            "spin.table_time",
        ),
        ("[spin]\nomega = [nan, 1.0]", "spin.omega[0]"),
        ("[pivot]\npoint = [0.0, 0.01, 0.0]", "pivot.point"),
        ("[flagella]\nfilament_radius = 0.01", "flagella.filament_radius"),
    ];
    for (source, field) in cases {
        let e = run_error(source);
        assert_eq!(e.field(), Some(field), "{source}: {e}");
    }
    assert!(matches!(
        run_error("[head]\nwings = 2"),
        FlagellaError::Config(ConfigError::Parse { .. })
    ));
    assert!(matches!(
        run_error("coupling = \"loose\""),
        FlagellaError::Config(ConfigError::Parse { .. })
    ));
}

#[test]
fn the_default_run_config_is_valid_and_the_example_matches_it() {
    let default = RunConfig::default().build().unwrap();
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/paper_robot.toml"
    ))
    .unwrap();
    let parsed = RunConfig::from_toml(&example).unwrap().build().unwrap();
    assert_eq!(format!("{:?}", default.robot), format!("{:?}", parsed.robot));
    assert_eq!(default.spin, parsed.spin);
    assert_eq!(default.time, parsed.time);
}
