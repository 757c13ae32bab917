//! `flagella figures [--only NAME[,NAME...] | --all] [--out DIR]`: regenerates the paper's figures,
//! each as `<name>.csv` (units in the column names), `<name>.png` and `<name>.svg`, plus
//! `report.md` (our numbers beside the paper's claims, with computed verdicts) and
//! `figures.json` (timings, key numbers, checks). The data, checks and report come from
//! `flagella::studies::figures`; this verb selects, reports progress, times, and writes.
//!
//! `--only` takes a comma-separated list of figure names
//! ([`figure_names`](flagella::studies::figures::figure_names): the twelve figures,
//! `fig5cd_inset_force_ratio`, `reachable_directions`, `elastic_modulus` and
//! `elastic_modulus_deformation`, `head_wall_drag`, `attitude_map`: the studies beyond the
//! paper, which the default set (the paper's figures) leaves out and `--all` adds); only those figures'
//! files are written, and a partial run writes `report_<names>.md` and
//! `figures_<names>.json`, the names in output order joined by `+`, beside (not over) the
//! full set's. The parameter grids run on the sweep engine
//! with their point files under `DIR/grids/<group>/<grid>/`, so an interrupted run resumes
//! without recomputing the finished points (delete `DIR/grids` after changing the code).

mod attitude;
mod elastic;
mod fig4;
mod fig5;
mod fig6;
mod fig7;
mod fig_rss;
mod head;
mod reachable;

use crate::output::{write_json, Report};
use crate::progress::bar;
use anyhow::{Context, Result};
use flagella::studies::figures::report::{self, regularization_words, ReportMeta};
use flagella::studies::figures::{produce, FigureContext, GridRunner, GroupData, Selection};
use serde::Serialize;
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// Runs the verb.
pub fn run(only: Option<&str>, all: bool, out: &Path) -> miette::Result<Report> {
    let selection = match only {
        Some(list) => Some(Selection::parse(list).map_err(|e| miette::miette!("--only: {e}"))?),
        None => None,
    };
    std::fs::create_dir_all(out)
        .map_err(|e| miette::miette!("cannot create output directory {}: {e}", out.display()))?;
    let summary = run_all(selection.as_ref(), all, out).map_err(|e| miette::miette!("{e:#}"))?;
    eprintln!("wrote {}", out.display());
    let checks = summary["checks"].as_array().map_or(0, Vec::len);
    let text = format!(
        "figures: {} checks of the paper's claims in {}; {:.1} s",
        checks,
        out.join(summary["report"].as_str().unwrap_or("report.md"))
            .display(),
        summary["total_seconds"].as_f64().unwrap_or(0.0)
    );
    Ok(Report::new(summary, text))
}

fn run_all(only: Option<&Selection>, all: bool, out: &Path) -> Result<serde_json::Value> {
    let ctx = FigureContext::default();
    let selection = match (only, all) {
        (Some(s), _) => s.clone(),
        (None, true) => Selection::all(),
        (None, false) => Selection::paper(),
    };
    let selection_name = match (only, all) {
        (Some(_), _) => "only",
        (None, true) => "all",
        (None, false) => "paper",
    };
    let groups = selection.groups();
    // The bar follows the points of the grid being computed (the maps take minutes), and
    // otherwise the figure groups.
    let progress = bar(groups.len() as u64, "figures");
    let grids = out.join("grids");
    let grid_progress = |grid: &str, n: usize, total: usize| {
        let message = format!("figures: {grid} points");
        progress.restart(total as u64, &message);
        progress.set_position(n as u64);
    };
    let runner = GridRunner {
        root: Some(&grids),
        threads: None,
        progress: &grid_progress,
    };
    let start = Instant::now();
    let mut timings = serde_json::Map::new();
    let mut keys = serde_json::Map::new();
    let mut checks = Vec::new();
    let mut sections = Vec::new();
    for (k, (group, figures)) in groups.iter().enumerate() {
        progress.restart(groups.len() as u64, &format!("figures: group {}", group.name));
        progress.set_position(k as u64);
        let t0 = Instant::now();
        let data = produce(group, figures, &ctx, &runner)
            .map_err(anyhow::Error::msg)
            .with_context(|| format!("figure group {}", group.name))?;
        write(&data, figures, out).with_context(|| format!("writing figure group {}", group.name))?;
        let seconds = t0.elapsed().as_secs_f64();
        let mine = data.checks(figures);
        sections.push(data.section(figures, &ctx, &mine));
        checks.extend(mine);
        timings.insert(
            group.name.to_string(),
            json!({ "seconds": seconds, "figures": figures }),
        );
        keys.insert(group.name.to_string(), data.key(figures));
    }
    progress.finish_and_clear();
    let total_seconds = start.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    // A partial run (`--only`) writes its own report and summary, leaving the full set's intact.
    let suffix = only.map_or(String::new(), |s| format!("_{}", s.label()));
    let json_name = format!("figures{suffix}.json");
    let report_name = format!("report{suffix}.md");
    let summary = json!({
        "only": only.map(|s| s.names().to_vec()),
        "selection": selection_name,
        "figures": selection.names(),
        "report": report_name,
        "total_seconds": total_seconds,
        "threads": threads,
        "timings_s": timings,
        "key_numbers": keys,
        "checks": checks,
        "settings": {
            "model": ctx.model.name(),
            "regularization": regularization_words(&ctx.model),
            "viscosity_Pa_s": ctx.viscosity,
            "segment_length_m": ctx.segment_length,
            "phase_samples": ctx.phase_samples,
            "coupling": ctx.coupling.name(),
        },
    });
    write_json(&out.join(&json_name), &summary)?;
    let meta = ReportMeta {
        options: match (only, all) {
            (Some(s), _) => format!(" --only {}", s.names().join(",")),
            (None, true) => " --all".to_string(),
            (None, false) => String::new(),
        },
        seconds: total_seconds,
        threads,
        json_name,
    };
    let text = report::render(&ctx, &meta, &checks, &sections);
    flagella::io::atomic::write(&out.join(&report_name), text.as_bytes())
        .context("cannot write the report")?;
    Ok(summary)
}

/// Writes the CSVs and plots of the selected `figures` of a group.
fn write(data: &GroupData, figures: &[&str], out: &Path) -> Result<()> {
    match data {
        GroupData::Fig4(f) => fig4::write(f, out),
        GroupData::Fig5Maps(m) => fig5::write_maps(m, figures, out),
        GroupData::Fig5Spacing(f) => fig5::write_spacing(f, figures, out),
        GroupData::Fig6(f) => fig6::write(f, figures, out),
        GroupData::Rss(f) => fig_rss::write(f, out),
        GroupData::Fig7(f) => fig7::write(f, figures, out),
        GroupData::Reachable(f) => reachable::write(f, out),
        GroupData::Elastic(f) => elastic::write(f, figures, out),
        GroupData::HeadWall(f) => head::write(f, out),
        GroupData::Attitude(f) => attitude::write(f, out),
    }
}

/// Writes `rows` as CSV (the header from the row struct's field names) through the library's
/// atomic writer.
pub(crate) fn write_rows<T: Serialize>(path: &Path, rows: &[T]) -> Result<()> {
    anyhow::ensure!(!rows.is_empty(), "no rows for {}", path.display());
    let mut writer = csv::WriterBuilder::new()
        .has_headers(true)
        .from_writer(Vec::new());
    for row in rows {
        writer.serialize(row)?;
    }
    finish(path, writer)
}

/// Writes `header`, then `rows` serialised as sequences of cells (for columns that depend on
/// the data).
pub(crate) fn write_rows_with_header<T: Serialize>(path: &Path, header: &[String], rows: &[T]) -> Result<()> {
    anyhow::ensure!(!rows.is_empty(), "no rows for {}", path.display());
    let mut writer = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    writer.write_record(header)?;
    for row in rows {
        writer.serialize(row)?;
    }
    finish(path, writer)
}

fn finish(path: &Path, writer: csv::Writer<Vec<u8>>) -> Result<()> {
    let bytes = writer
        .into_inner()
        .map_err(|e| anyhow::anyhow!("cannot serialise {}: {e}", path.display()))?;
    flagella::io::atomic::write(path, &bytes)?;
    Ok(())
}
