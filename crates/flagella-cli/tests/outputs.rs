//! Every verb of the binary on a tiny configuration: each file it writes, each CSV column and
//! each summary key is documented in `docs/outputs.md`, and everything documented there is
//! written (see `common/outputs_doc.rs` for the format). Also the user-facing surface that
//! every verb shares: `--json` prints one JSON document and nothing else on stdout (equal to
//! the summary file where there is one), `--out DIR` is a directory for every verb (`merge`
//! too), `--threads N` is accepted everywhere, and `completions SHELL` prints a script.
//! (The figures' files and columns are checked where they are generated, `tests/figures.rs`.)

use crate::common;

use common::cli::{flagella_command, fresh_dir};
use common::outputs_doc::{check, csv_names, expand, file_names, json_file_names, json_names, matches};
use std::path::{Path, PathBuf};
use std::process::Output;

fn root(name: &str) -> PathBuf {
    fresh_dir("outputs", name)
}

/// Runs the binary (no SLURM variables), asserting success; returns its output.
fn flagella(args: &[&str]) -> Output {
    let out = flagella_command(args).output().unwrap();
    assert!(
        out.status.success(),
        "flagella {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs a verb with `--json`: stdout is exactly one JSON document.
fn json_of(args: &[&str]) -> serde_json::Value {
    let mut all = args.to_vec();
    all.push("--json");
    let out = flagella(&all);
    let text = String::from_utf8(out.stdout).unwrap();
    serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("flagella {all:?}: stdout is not one JSON document ({e}):\n{text}"))
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

const TINY: &str = "[discretization]\nsegment_length = 0.01\n";

/// A run verb (`run`, `control`) into `dir/out`: its files, time series and summary checked
/// against the sections `<label>: ...`; `--json` prints the summary file.
fn check_run(verb: &str, label: &str, config: &str, dir: &Path) {
    let out = dir.join("out");
    let summary = json_of(&[verb, config, "--out", out.to_str().unwrap(), "--threads", "1"]);
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary, file, "{label}: --json prints summary.json");
    check(&format!("{label}: files"), &file_names(&out));
    check(
        &format!("{label}: `timeseries.csv`"),
        &csv_names(&out.join("timeseries.csv")),
    );
    check(&format!("{label}: `summary.json`"), &json_names(&summary));
    check(
        "every output directory: `manifest.json`",
        &json_file_names(&out.join("manifest.json")),
    );
}

#[test]
fn documented_name_patterns_expand_and_match() {
    assert_eq!(expand("f{i}{x,y}_N"), vec!["f{i}x_N", "f{i}y_N"]);
    assert!(matches("f{i}x_N", "f12x_N"));
    assert!(!matches("f{i}x_N", "fx_N"));
    assert!(matches("points/*.json", "points/000001.json"));
    assert!(!matches("time_s", "time_s2"));
}

#[test]
fn run_outputs_are_documented() {
    let dir = root("run");
    let time = "[time]\nduration = 0.04\ndt = 0.01\nvtk_every = 2\n";
    let pivot = write(&dir, "pivot.toml", &format!("{TINY}{time}"));
    check_run("run", "`run`, pivot", &pivot, &root("run-pivot"));
    let free = write(&dir, "free.toml", &format!("setup = \"free\"\n{TINY}{time}"));
    check_run("run", "`run`, free", &free, &root("run-free"));
    let clamped = write(
        &dir,
        "clamped.toml",
        &format!("setup = \"clamped\"\n{TINY}{time}"),
    );
    check_run("run", "`run`, clamped", &clamped, &root("run-clamped"));
}

#[test]
fn control_outputs_are_documented() {
    let dir = root("control");
    let pivot = write(
        &dir,
        "pid.toml",
        &format!(
            "{TINY}[time]\nduration = 0.2\ndt = 0.01\n[control]\ncontroller = \"pid\"\nreference = [[0.0, 0.05], [0.2, 0.05]]\n\
             identification_samples = 8\ndisturbance = [0.1, 0.15, 1e-5]\n"
        ),
    );
    check_run("control", "`control`, pivot", &pivot, &root("control-pivot"));
    let free = write(
        &dir,
        "free.toml",
        &format!(
            "setup = \"free\"\n{TINY}[time]\nduration = 0.1\ndt = 0.01\n[control]\ntarget_direction = [1.0, 0.0, 1.0]\n\
             identification_samples = 8\n"
        ),
    );
    check_run("control", "`control`, free", &free, &root("control-free"));
}

#[test]
fn modes_resistance_and_flow_outputs_are_documented() {
    let dir = root("small-verbs");
    let config = write(&dir, "robot.toml", TINY);
    let out = dir.join("modes");
    let modes = json_of(&["modes", &config, "--out", out.to_str().unwrap()]);
    assert_eq!(
        modes,
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(out.join("modes.json")).unwrap())
            .unwrap()
    );
    check("`modes`: `modes.json`", &json_names(&modes));
    // Without --json: a table, and the mode numbers are integers.
    let table = String::from_utf8(flagella(&["modes", &config]).stdout).unwrap();
    assert!(table.lines().any(|l| l.starts_with("1 ")), "{table}");
    assert!(modes["modes"][0]["mode"].is_u64(), "{modes}");

    let resistance_config =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table1_flagellum.toml");
    let out = dir.join("resistance");
    let k = json_of(&[
        "resistance",
        resistance_config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    check("`resistance`: `resistance.json`", &json_names(&k));
    check("`resistance`: files", &file_names(&out));

    let out = dir.join("flow");
    let flow = json_of(&["flow", &config, "--out", out.to_str().unwrap(), "--points", "6"]);
    check("`flow`: `flow.json`", &json_names(&flow));
    check("`flow`: files", &file_names(&out));
}

#[test]
fn sweep_and_merge_outputs_are_documented() {
    let dir = root("sweep");
    let base = "phase_samples = 4\n[base.discretization]\nsegment_length = 0.01\n[base.spin]\nomega = [20.94, -20.94]\n";
    let axes = "[[axis]]\nkey = \"omega\"\nvalues = [10.0, 20.0]\n[[axis]]\nkey = \"d_over_R\"\nvalues = [3.0, 4.0, 5.0]\n";
    for quantity in ["loads", "steady", "pivot"] {
        let extra = if quantity == "pivot" {
            "[base.time]\nduration = 0.03\ndt = 0.01\n"
        } else {
            ""
        };
        let file = write(
            &dir,
            &format!("{quantity}.toml"),
            &format!("name = \"{quantity}\"\nquantity = \"{quantity}\"\n{base}{extra}{axes}"),
        );
        let out = dir.join(quantity);
        let summary = json_of(&["sweep", &file, "--out", out.to_str().unwrap(), "--threads", "2"]);
        check("`sweep`: stdout (`--json`)", &json_names(&summary));
        check(
            &format!("`sweep`, quantity {quantity}: `results.csv`"),
            &csv_names(&out.join("results.csv")),
        );
        if quantity == "loads" {
            check("`sweep`: files", &file_names(&out));
            check(
                "`sweep`: `results.json`",
                &json_file_names(&out.join("results.json")),
            );
            check(
                "`sweep`: `manifest.json`",
                &json_file_names(&out.join("manifest.json")),
            );
            // merge --out is a directory, like every verb's --out.
            let merged = dir.join("merged");
            let report = json_of(&["merge", out.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
            check("`merge`: stdout (`--json`)", &json_names(&report));
            assert!(merged.is_dir());
            assert_eq!(
                std::fs::read(merged.join("results.csv")).unwrap(),
                std::fs::read(out.join("results.csv")).unwrap()
            );
            assert!(merged.join("plots").is_dir());
        }
    }
}

/// The header a row struct of a figure's CSV serialises to.
fn header_of<T: serde::Serialize>(row: T) -> std::collections::BTreeSet<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(row).unwrap();
    let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
    text.lines()
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect()
}

#[test]
fn elastic_modulus_columns_are_documented() {
    // The study takes half a minute at its default size (`tests/elastic_modulus.rs` runs a
    // tiny grid): its columns from the rows the verb writes.
    use flagella::studies::figures::elastic_modulus::ElasticModulusRow;
    check(
        "`figures`: `elastic_modulus.csv`",
        &header_of(ElasticModulusRow {
            model: "rss".into(),
            omega_rad_s: 1.0,
            youngs_modulus_pa: 1.0,
            converged: 1,
            thrust_1_n: 1.0,
            thrust_2_n: 1.0,
            rigid_thrust_1_n: 1.0,
            thrust_ratio_1: 1.0,
            torque_y_n_m: 1.0,
            rigid_torque_y_n_m: 1.0,
            steady_pitch_deg: 1.0,
            rigid_steady_pitch_deg: 1.0,
            tip_displacement_1_m: 1.0,
            tip_displacement_2_m: 1.0,
            pivot_pitch_deg: 1.0,
            pivot_pitch_drift_deg: 1.0,
        }),
    );
}

#[test]
fn attitude_map_columns_are_the_contract_and_documented() {
    // The map takes a minute or two at its default size (`tests/attitude_map.rs` of the
    // library runs a tiny grid): its columns from the rows the verb writes, in the order the
    // issue names them.
    use flagella::studies::figures::attitude_map::AttitudeMapRow;
    let row = AttitudeMapRow {
        omega1_rad_s: 1.0,
        omega2_rad_s: -1.0,
        rigid_mode: 1,
        pitch_flexible_deg: 1.0,
        pitch_rigid_deg: 1.0,
        pitch_rate_deg_s: 0.0,
        settled: 1,
        thrust_flexible_n: 0.0,
        thrust_rigid_n: 0.0,
        min_gap_m: 1e-3,
        tip_separation_m: 1e-2,
        bundled: 0,
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(&row).unwrap();
    let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "omega1_rad_s,omega2_rad_s,rigid_mode,pitch_flexible_deg,pitch_rigid_deg,pitch_rate_deg_s,settled,\
         thrust_flexible_N,thrust_rigid_N,min_gap_m,tip_separation_m,bundled"
    );
    check("`figures`: `attitude_map.csv`", &header_of(row));
}

#[test]
fn fig5_map_columns_are_documented() {
    // The maps take minutes at full size (`tests/figures.rs` covers the cheap figures through
    // the binary): their columns from the rows the verb writes.
    use flagella::studies::figures::fig5_maps::{Fig5aRow, Fig5bRow};
    check(
        "`figures`: `fig5a_thrust_map.csv`",
        &header_of(Fig5aRow {
            lambda_over_l_dimensionless: 1.0,
            r_over_lambda_dimensionless: 1.0,
            l_over_r_dimensionless: 1.0,
            f_bar_signed_dimensionless: 1.0,
            f_bar_abs_dimensionless: 1.0,
            nodes_per_flagellum: 1,
        }),
    );
    check(
        "`figures`: `fig5b_torque_map.csv`",
        &header_of(Fig5bRow {
            lambda_over_l_dimensionless: 1.0,
            r_over_lambda_dimensionless: 1.0,
            l_over_r_dimensionless: 1.0,
            t_bar_signed_dimensionless: 1.0,
            t_bar_abs_dimensionless: 1.0,
            t_bar_oscillation_amplitude_dimensionless: 1.0,
            nodes_per_flagellum: 1,
        }),
    );
}

#[test]
fn completions_are_printed_for_the_shells() {
    for shell in ["bash", "zsh", "fish"] {
        let out = flagella(&["completions", shell]);
        let text = String::from_utf8(out.stdout).unwrap();
        for verb in ["run", "control", "figures", "sweep", "merge", "completions"] {
            assert!(text.contains(verb), "{shell}: no `{verb}` in the script");
        }
    }
}
