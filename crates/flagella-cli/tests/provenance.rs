//! Every output records what produced it: `flagella --version` prints the version and the
//! git commit the binary was built from, and the manifest of an output directory carries
//! both, so that a result can be traced to the code.

use std::process::Command;

fn flagella() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flagella"))
}

#[test]
fn version_and_commit_are_printed_and_written_into_the_manifest() {
    let out = flagella().arg("--version").output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let expected = format!("flagella {} (commit {})", flagella::VERSION, flagella::GIT_COMMIT);
    assert_eq!(text.trim(), expected);
    // Built from this checkout: the commit is the one git reports (when git is available).
    if let Ok(git) = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
    {
        if git.status.success() {
            let head = String::from_utf8(git.stdout).unwrap();
            assert_eq!(flagella::GIT_COMMIT, head.trim());
        }
    }

    let dir = std::env::temp_dir().join(format!("flagella-provenance-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let config = dir.with_extension("toml");
    std::fs::write(
        &config,
        "[discretization]\nsegment_length = 0.01\n[time]\nduration = 0.05\ndt = 0.01\nvtk_every = 0\n",
    )
    .unwrap();
    let status = flagella()
        .args(["run", config.to_str().unwrap(), "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["version"], flagella::VERSION);
    assert_eq!(manifest["commit"], flagella::GIT_COMMIT);
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_file(&config).unwrap();
}
