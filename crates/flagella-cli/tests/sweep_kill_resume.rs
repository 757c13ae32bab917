//! The real `flagella` binary on a small sweep (24 cheap "loads" points): a run killed with
//! SIGKILL once some point files exist, then rerun to completion, merges into a
//! `results.csv` (and `results.json`) byte-identical to an uninterrupted run's, and the rerun
//! recomputes only the points that were not finished. Also: sharded runs of the binary
//! merged with `flagella merge` equal the single run, and a different sweep file is refused
//! in a directory holding another sweep.

use crate::common::cli::{flagella_command as flagella, fresh_dir};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

const SWEEP: &str = r#"
name = "kill_resume"
quantity = "loads"
phase_samples = 8
[base.discretization]
segment_length = 0.004
[base.spin]
omega = [20.94, -20.94]
[[axis]]
key = "omega"
values = [5.0, 10.0, 15.0, 20.0]
[[axis]]
key = "d_over_R"
start = 3.0
stop = 5.0
count = 6
"#;
const POINTS: usize = 24;
/// Point files that must exist before the kill.
const KILL_AFTER: usize = 3;

fn root(name: &str) -> PathBuf {
    fresh_dir("sweep-cli", name)
}

fn run_ok(args: &[&str]) -> String {
    let out = flagella(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "flagella {args:?} failed:\n{stderr}");
    stderr
}

fn finished_points(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("points")).map_or(0, |entries| {
        entries
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().ends_with(".json"))
            .count()
    })
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn killed_sweep_resumed_merges_byte_identical_to_an_uninterrupted_one() {
    let base = root("kill");
    let sweep = base.join("sweep.toml");
    std::fs::write(&sweep, SWEEP).unwrap();

    let reference = base.join("reference");
    run_ok(&["sweep", s(&sweep), "--out", s(&reference), "--threads", "1"]);
    assert_eq!(finished_points(&reference), POINTS);
    let csv = std::fs::read(reference.join("results.csv")).unwrap();
    let json = std::fs::read(reference.join("results.json")).unwrap();
    assert_eq!(String::from_utf8_lossy(&csv).lines().count(), POINTS + 1);

    // Kill mid-run: as soon as a few point files exist. Retried (fresh directory) in the unlikely
    // case that the whole sweep finished before the kill landed.
    let mut killed_at = None;
    let mut interrupted = base.join("interrupted-0");
    for attempt in 0..3 {
        interrupted = base.join(format!("interrupted-{attempt}"));
        let mut child = flagella(&["sweep", s(&sweep), "--out", s(&interrupted), "--threads", "1"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while finished_points(&interrupted) < KILL_AFTER && start.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(2));
        }
        child.kill().unwrap(); // SIGKILL on Unix
        child.wait().unwrap();
        let n = finished_points(&interrupted);
        if (KILL_AFTER..POINTS).contains(&n) {
            killed_at = Some(n);
            break;
        }
    }
    let done = killed_at.expect("could not kill the sweep mid-run in three attempts");
    assert!(!interrupted.join("results.csv").exists());
    let e = flagella(&["merge", s(&interrupted)]).output().unwrap();
    assert!(!e.status.success());
    let message = String::from_utf8_lossy(&e.stderr);
    assert!(message.contains("points are missing"), "{message}");

    let stderr = run_ok(&["sweep", s(&sweep), "--out", s(&interrupted), "--threads", "2"]);
    let resumed = stderr
        .lines()
        .find_map(|l| {
            l.split(" already done")
                .next()
                .filter(|_| l.contains("already done"))
        })
        .and_then(|l| l.rsplit(", ").next())
        .and_then(|n| n.trim().parse::<usize>().ok())
        .unwrap_or_else(|| panic!("no resume count in:\n{stderr}"));
    assert!(
        resumed >= done,
        "resumed {resumed} < {done} finished before the kill"
    );
    eprintln!("killed with {done} of {POINTS} points written; the rerun found {resumed} done");
    run_ok(&["merge", s(&interrupted)]);
    assert_eq!(std::fs::read(interrupted.join("results.csv")).unwrap(), csv);
    assert_eq!(std::fs::read(interrupted.join("results.json")).unwrap(), json);
}

#[test]
fn sharded_binary_runs_merged_equal_the_single_run() {
    let base = root("shards");
    let sweep = base.join("sweep.toml");
    // A smaller grid: the first axis only.
    std::fs::write(&sweep, SWEEP.replace("count = 6", "count = 2")).unwrap();
    let single = base.join("single");
    run_ok(&["sweep", s(&sweep), "--out", s(&single), "--threads", "2"]);
    let sharded = base.join("sharded");
    for shard in ["1/3", "0/3", "2/3"] {
        let stderr = run_ok(&["sweep", s(&sweep), "--out", s(&sharded), "--shard", shard]);
        assert!(stderr.contains("flagella merge"), "{stderr}");
    }
    // SLURM variables stand in for --shard (a rerun: nothing left to compute).
    let out = flagella(&["sweep", s(&sweep), "--out", s(&sharded)])
        .env("SLURM_ARRAY_TASK_ID", "4")
        .env("SLURM_ARRAY_TASK_MIN", "3")
        .env("SLURM_ARRAY_TASK_MAX", "5")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && stderr.contains("in shard 1/3"),
        "{stderr}"
    );
    assert!(stderr.contains("0 computed"), "{stderr}");
    let merged = base.join("merged");
    run_ok(&["merge", s(&sharded), "--out", s(&merged)]);
    assert_eq!(
        std::fs::read(merged.join("results.csv")).unwrap(),
        std::fs::read(single.join("results.csv")).unwrap()
    );
    assert_eq!(
        std::fs::read(merged.join("results.json")).unwrap(),
        std::fs::read(single.join("results.json")).unwrap()
    );
    // --out is a directory: a merge never writes over the sweep's own files.
    let manifest = std::fs::read(sharded.join("manifest.json")).unwrap();
    for target in [sharded.join("manifest.json"), sharded.join("points")] {
        let out = flagella(&["merge", s(&sharded), "--out", s(&target)])
            .output()
            .unwrap();
        assert!(!out.status.success(), "merge into {} succeeded", target.display());
    }
    assert_eq!(std::fs::read(sharded.join("manifest.json")).unwrap(), manifest);
    run_ok(&["merge", s(&sharded)]);

    // Another sweep into the same directory is refused.
    let other = base.join("other.toml");
    std::fs::write(&other, SWEEP.replace("count = 6", "count = 3")).unwrap();
    let out = flagella(&["sweep", s(&other), "--out", s(&single)])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("different sweep"),
        "{stderr}"
    );
}
