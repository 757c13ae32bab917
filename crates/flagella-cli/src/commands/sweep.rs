//! `flagella sweep SWEEP.toml [--out DIR] [--shard I/K] [--threads N]`: evaluate a grid over
//! config parameters (docs/sweeps.md), one atomically written file per point, resuming an
//! interrupted sweep; and `flagella merge DIR [--out FILE]`: the points into `results.csv`
//! and `results.json`.

use crate::diagnostics::{read_config, report};
use crate::progress::bar;
use flagella::studies::sweep::{self, Shard, SweepOptions, SweepPlan};
use std::path::{Path, PathBuf};

/// Runs `flagella sweep`. The shard defaults from the SLURM array variables and the threads
/// from `SLURM_CPUS_PER_TASK`; an unsharded sweep is merged when it completes.
pub fn run(
    path: &Path,
    out: Option<&Path>,
    shard: Option<&str>,
    threads: Option<usize>,
) -> miette::Result<()> {
    let source = read_config(path)?;
    let plan = SweepPlan::from_toml(&source).map_err(|e| report(e, path, &source))?;
    let out: PathBuf = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| Path::new("out/sweep").join(&plan.config.name));
    let shard = match shard {
        Some(s) => Shard::parse(s).map_err(|e| miette::miette!("--shard: {e}"))?,
        None => Shard::from_env()
            .map_err(|e| miette::miette!("{e}"))?
            .unwrap_or(Shard::ALL),
    };
    let threads = match threads {
        Some(0) => return Err(miette::miette!("--threads must be at least 1")),
        Some(n) => Some(n),
        None => sweep::threads_from_env().map_err(|e| miette::miette!("{e}"))?,
    };
    let in_shard = (0..plan.len()).filter(|i| shard.contains(*i)).count();
    eprintln!(
        "sweep `{}`: {} points ({} in shard {shard}), quantity {}, into {}",
        plan.config.name,
        plan.len(),
        in_shard,
        plan.config.quantity.name(),
        out.display()
    );
    let progress = bar(in_shard as u64, "sweep");
    let options = SweepOptions {
        shard,
        threads,
        ..SweepOptions::default()
    };
    let result = sweep::run_sweep(&plan, &out, &options, &|n| progress.set_position(n as u64));
    progress.finish_and_clear();
    let done = result.map_err(|e| miette::miette!("{e}"))?;
    eprintln!(
        "{} computed, {} already done (resumed), {} with errors",
        done.computed, done.skipped, done.errors
    );
    if shard.count == 1 {
        let merged = sweep::merge(&out, None).map_err(|e| miette::miette!("{e}"))?;
        eprintln!("wrote {} and {}", merged.csv.display(), merged.json.display());
    } else {
        eprintln!(
            "shard {shard} done; when all {} shards are, run `flagella merge {}`",
            shard.count,
            out.display()
        );
    }
    Ok(())
}

/// Runs `flagella merge`.
pub fn merge(dir: &Path, out: Option<&Path>) -> miette::Result<()> {
    let merged = sweep::merge(dir, out).map_err(|e| miette::miette!("{e}"))?;
    eprintln!(
        "merged {} points ({} with errors): wrote {} and {}",
        merged.points,
        merged.errors,
        merged.csv.display(),
        merged.json.display()
    );
    Ok(())
}
