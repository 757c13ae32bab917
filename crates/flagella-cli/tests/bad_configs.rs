//! Bad inputs through the binary: every configuration of a corpus of malformed inputs (the
//! thirteen defects of the reliability issue reproduced, plus extreme values for every key of
//! the paper robot's configuration) ends within seconds in a clear error, exit status 2, that
//! names a key present in the input, and never in a panic, a signal or a hang. The larger
//! campaign (~2,400 runs through every verb) is `tools/bad_config_campaign.py`.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What one bad input must produce.
struct Case {
    verb: &'static str,
    text: String,
    /// A key that the error must name (checked as a word of the message).
    key: &'static str,
}

fn case(verb: &'static str, text: &str, key: &'static str) -> Case {
    Case {
        verb,
        text: text.to_string(),
        key,
    }
}

/// The defects of the reliability issue, each as an input.
fn defects() -> Vec<Case> {
    vec![
        // 1. Unbounded problem size.
        case("run", "[discretization]\nsegment_length = 1e-300\n", "segment_length"),
        case("run", "[flagella]\npitch = 1e300\n", "pitch"),
        case("run", "[flagella]\nhelix_radius = 1e300\n", "helix_radius"),
        case("run", "[flagella]\naxial_length = 1e300\n", "axial_length"),
        case("run", "[flagella]\nshaft_length = 1e300\n", "shaft_length"),
        case("resistance", "[[filament]]\nshape = \"rod\"\nlength = 1e300\nfilament_radius = 0.001\n", "length"),
        case(
            "resistance",
            "[[filament]]\nshape = \"spheroid\"\nsemi_major = 1e300\nsemi_minor = 0.001\n",
            "semi_major",
        ),
        // 2. The dense matrix beyond the memory (72 GB), and a singular ratio.
        case("run", "[discretization]\nsegment_length = 1e-5\n", "segment_length"),
        case("run", "[discretization]\nsegment_length = 2e-5\n", "segment_length"),
        // 3., 4. Control loops that could not end.
        case("control", "[time]\nduration = 1.0\n[control]\nsample_period = 1e-300\nreference = [[0.0, 0.05]]\nmax_spin_rate = 1e-300\n", "max_spin_rate"),
        case("control", "[control]\nidentification_samples = 1000000000\n", "identification_samples"),
        // 5. Outputs that cannot fit.
        case("run", "[time]\nduration = 1e4\n", "vtk_every"),
        // 6. Arrays longer than allowed.
        case("modes", "[spin]\nomega = [20.94, -20.94, 5.0]\n", "omega"),
        case("run", "[pivot]\npoint = [0.0, 0.0, 0.0, 4.0]\n", "point"),
        case("resistance", "reference_point = [0.0, 0.0, 0.0, 1.0]\n[[filament]]\nshape = \"rod\"\nlength = 0.1\nfilament_radius = 0.001\n", "reference_point"),
        // 7. Parse and type errors in [control] keep their key.
        case("control", "[control]\nkp = \"heavy\"\n", "kp"),
        // 8. Errors name what the user wrote.
        case("run", "[head]\nheight = 1e300\n", "height"),
        case("run", "[pivot]\npoint = [1e300, 0.0, 0.0]\n", "point"),
        // 9. Non-finite results are errors, not nulls.
        case("resistance", "reference_point = [1e300, 0.0, 0.0]\n[[filament]]\nshape = \"rod\"\nlength = 0.1\nfilament_radius = 0.001\n", "reference_point"),
        case("run", "[fluid]\nviscosity = 1e300\n", "viscosity"),
        case("run", "[fluid]\nviscosity = 1e-300\n", "viscosity"),
        case("control", "[control]\ncontroller = \"lqr\"\nlqr_q = [1e300, 0.0, 0.0]\n", "lqr_q"),
    ]
}

/// Extreme values for every numeric key of the paper robot's configuration.
fn extremes() -> Vec<Case> {
    let keys: [(&str, &'static str); 18] = [
        ("fluid", "viscosity"),
        ("fluid", "density"),
        ("discretization", "segment_length"),
        ("discretization", "epsilon_factor"),
        ("head", "radius"),
        ("head", "height"),
        ("head", "mass"),
        ("head", "com_offset"),
        ("head", "c_t"),
        ("head", "gravity"),
        ("flagella", "helix_radius"),
        ("flagella", "pitch"),
        ("flagella", "filament_radius"),
        ("flagella", "spacing"),
        ("time", "dt"),
        ("time", "duration"),
        ("pivot", "initial_pitch"),
        ("pivot", "initial_rate"),
    ];
    let mut out = Vec::new();
    for (table, key) in keys {
        for value in [
            "1e300",
            "-1e300",
            "1e-300",
            "nan",
            "-inf",
            "\"heavy\"",
            "[1.0, 2.0]",
        ] {
            // Small values can be legal (an initial pitch of 1e-300 rad): skip those.
            if value == "1e-300" && matches!(key, "initial_pitch" | "initial_rate" | "com_offset" | "gravity")
            {
                continue;
            }
            out.push(Case {
                verb: "run",
                text: format!("[time]\nduration = 0.2\n[{table}]\n{key} = {value}\n")
                    .replace("[time]\nduration = 0.2\n[time]\n", "[time]\n"),
                key,
            });
        }
    }
    out
}

/// Runs `flagella VERB FILE` with a time limit; (status code, stderr).
fn run(verb: &str, file: &Path, out: &Path, limit: Duration) -> (Option<i32>, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_flagella"));
    cmd.arg(verb)
        .arg(file)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if matches!(verb, "run" | "control") {
        cmd.arg("--out").arg(out);
    }
    let mut child = cmd.spawn().expect("run flagella");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut stderr = String::new();
            child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
            return (status.code(), stderr);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("`flagella {verb} {}` did not finish in {limit:?}", file.display());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn every_bad_input_ends_in_an_error_naming_its_key() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad-configs");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let cases: Vec<Case> = defects().into_iter().chain(extremes()).collect();
    assert!(cases.len() > 120, "{} cases", cases.len());
    for (i, c) in cases.iter().enumerate() {
        let file = dir.join(format!("case_{i:03}.toml"));
        std::fs::write(&file, &c.text).unwrap();
        let out = dir.join(format!("out_{i:03}"));
        let (code, stderr) = run(c.verb, &file, &out, Duration::from_secs(20));
        assert!(
            !stderr.contains("panicked"),
            "panic on case {i}:\n{}\n{stderr}",
            c.text
        );
        assert_eq!(
            code,
            Some(2),
            "case {i} ({} {}) did not fail cleanly:\n{stderr}",
            c.verb,
            c.text
        );
        let words: Vec<&str> = stderr
            .split(|ch: char| !(ch.is_alphanumeric() || ch == '_'))
            .collect();
        assert!(
            words.contains(&c.key),
            "case {i}: the error does not name `{}`:\n{}\n{stderr}",
            c.key,
            c.text
        );
        assert!(!out.exists(), "case {i}: a failed run left an output directory");
    }
}
