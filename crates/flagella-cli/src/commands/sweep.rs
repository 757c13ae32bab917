//! `flagella sweep SWEEP.toml [--out DIR] [--shard I/K] [--threads N] [--json]`: evaluate a grid over
//! config parameters (docs/sweeps.md), one atomically written file per point, resuming an
//! interrupted sweep; and `flagella merge DIR [--out DIR]`: the points into `results.csv`
//! and `results.json`.

use crate::diagnostics::{read_config, report};
use crate::output::Report;
use crate::progress::bar;
use flagella::studies::sweep::{self, Shard, SweepOptions, SweepPlan};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Runs `flagella sweep`. The shard defaults from the SLURM array variables and `threads`
/// (`--threads`, else `SLURM_CPUS_PER_TASK`, resolved by `main`); an unsharded sweep is merged
/// when it completes.
pub fn run(
    path: &Path,
    out: Option<&Path>,
    shard: Option<&str>,
    threads: Option<usize>,
) -> miette::Result<Report> {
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
    let mut summary = json!({
        "name": plan.config.name,
        "quantity": plan.config.quantity.name(),
        "points": plan.len(),
        "shard": shard.to_string(),
        "points_in_shard": in_shard,
        "computed": done.computed,
        "resumed": done.skipped,
        "errors": done.errors,
        "out": out.display().to_string(),
    });
    let text;
    if shard.count == 1 {
        let merged = sweep::merge(&out, None).map_err(|e| miette::miette!("{e}"))?;
        eprintln!("wrote {} and {}", merged.csv.display(), merged.json.display());
        plots(&out)?;
        summary["results_csv"] = json!(merged.csv.display().to_string());
        summary["results_json"] = json!(merged.json.display().to_string());
        text = format!(
            "sweep `{}`: {} points, {} with errors; results in {}",
            plan.config.name,
            plan.len(),
            done.errors,
            merged.csv.display()
        );
    } else {
        eprintln!(
            "shard {shard} done; when all {} shards are, run `flagella merge {}`",
            shard.count,
            out.display()
        );
        text = String::new();
    }
    Ok(Report::new(summary, text))
}

/// Draws the plots of the merged sweep in `dir` (`dir/plots`).
fn plots(dir: &Path) -> miette::Result<()> {
    let plots = crate::commands::sweep_plots::write(dir).map_err(|e| miette::miette!("{e:#}"))?;
    if plots > 0 {
        eprintln!("wrote {plots} plots into {}", dir.join("plots").display());
    }
    Ok(())
}

/// Runs `flagella merge`: `out` is a directory (default `dir`), like every verb's `--out`.
pub fn merge(dir: &Path, out: Option<&Path>) -> miette::Result<Report> {
    let merged = sweep::merge(dir, out).map_err(|e| miette::miette!("{e}"))?;
    plots(out.unwrap_or(dir))?;
    let text = format!(
        "merged {} points ({} with errors): wrote {} and {}",
        merged.points,
        merged.errors,
        merged.csv.display(),
        merged.json.display()
    );
    let summary = json!({
        "points": merged.points,
        "errors": merged.errors,
        "results_csv": merged.csv.display().to_string(),
        "results_json": merged.json.display().to_string(),
    });
    Ok(Report::new(summary, text))
}
