//! Running the CLI binary from the integration tests. (All tests are one binary, tests/main.rs.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh (emptied) directory `<prefix>-<name>` under the tests' temporary directory.
pub fn fresh_dir(prefix: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{prefix}-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `flagella` binary with `args`, without the SLURM array variables (so that a test run
/// inside a SLURM job never shards).
pub fn flagella_command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flagella"));
    c.args(args);
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_CPUS_PER_TASK",
    ] {
        c.env_remove(v);
    }
    c
}
