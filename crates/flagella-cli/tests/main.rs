//! The CLI's integration tests, one test binary: each module is one file of this directory,
//! running the real `flagella` binary; run one with
//! `cargo test --release --workspace --test cli NAME::`. `every_test_file_is_a_module` keeps
//! a new file (here or in the library's tests) from being silently left out.

mod common;

mod bad_configs;
mod figures;
mod outputs;
mod provenance;
mod repo_paths;
mod sweep_kill_resume;

/// Every `*.rs` file directly in the tests directory of the library and of the CLI is one of
/// the modules of that directory's `main.rs` (`autotests = false` in both Cargo.toml files, so
/// an undeclared file would silently not run).
#[test]
fn every_test_file_is_a_module() {
    let crates = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut missing = Vec::new();
    for tests in [crates.join("flagella/tests"), crates.join("flagella-cli/tests")] {
        let declared = std::fs::read_to_string(tests.join("main.rs")).unwrap();
        for entry in std::fs::read_dir(&tests).unwrap() {
            let name = entry.unwrap().file_name().to_string_lossy().into_owned();
            if let Some(module) = name.strip_suffix(".rs") {
                if module != "main" && !declared.contains(&format!("\nmod {module};\n")) {
                    missing.push(tests.join(&name).display().to_string());
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "test files not declared in their tests/main.rs: {missing:?}"
    );
}
