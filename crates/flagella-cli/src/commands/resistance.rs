//! `flagella resistance CONFIG.toml`: the grand resistance matrix as JSON on stdout.

use crate::diagnostics::{read_config, report};
use flagella::config::ResistanceConfig;
use std::path::Path;

/// Runs the verb.
pub fn run(path: &Path) -> miette::Result<()> {
    let source = read_config(path)?;
    let config = ResistanceConfig::from_toml(&source).map_err(|e| report(e, path, &source))?;
    let problem = config.build().map_err(|e| report(e, path, &source))?;
    let resistance = problem.report().map_err(|e| report(e, path, &source))?;
    let text = serde_json::to_string_pretty(&resistance.json()).map_err(|e| miette::miette!("{e}"))?;
    crate::stdout::print(&(text + "\n"))
}
