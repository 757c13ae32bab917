//! `flagella resistance CONFIG.toml [--out DIR]`: the grand resistance matrix as JSON on
//! stdout (and in `DIR/resistance.json`).

use crate::diagnostics::{read_config, report};
use crate::output::Report;
use flagella::config::ResistanceConfig;
use flagella::io::output::OutputDir;
use std::path::Path;

/// Runs the verb.
pub fn run(path: &Path, out: Option<&Path>) -> miette::Result<Report> {
    let source = read_config(path)?;
    let config = ResistanceConfig::from_toml(&source).map_err(|e| report(e, path, &source))?;
    let problem = config.build().map_err(|e| report(e, path, &source))?;
    let resistance = problem.report().map_err(|e| report(e, path, &source))?;
    let json = resistance.json();
    if let Some(out) = out {
        write_summary(out, "resistance.json", &json)?;
    }
    let text = serde_json::to_string_pretty(&json).map_err(|e| miette::miette!("{e}"))?;
    Ok(Report::new(json, text))
}

/// Writes `json` as `DIR/name` (with the manifest of an output directory).
pub fn write_summary(out: &Path, name: &str, json: &serde_json::Value) -> miette::Result<()> {
    let dir = OutputDir::create(out).map_err(|e| miette::miette!("{e}"))?;
    flagella::io::atomic::write_json(&dir.path().join(name), json).map_err(|e| miette::miette!("{e}"))?;
    dir.commit().map_err(|e| miette::miette!("{e}"))?;
    eprintln!("wrote {}", out.join(name).display());
    Ok(())
}
