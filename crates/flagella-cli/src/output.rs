//! What a verb hands back to `main`, and result files through the library's atomic writers
//! ([`flagella::io::atomic`]): pretty JSON. (CSV tables are written by the library's
//! `Table::write_csv` or, for the figures, from their serialised row structs.)
//!
//! Every verb ends with a [`Report`]: its machine-readable summary (printed alone on stdout
//! with `--json`; docs/outputs.md lists its keys) and the human-readable text printed on
//! stdout otherwise (the headline numbers, or the verb's table).

use anyhow::Result;
use flagella::io::atomic;
use std::path::Path;

/// Writes pretty JSON.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    atomic::write_json(path, value)?;
    Ok(())
}

/// The result of a verb for standard output.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The summary printed by `--json` (`Null`: the verb has none, its text is printed).
    pub json: serde_json::Value,
    /// The text printed without `--json` (may be empty).
    pub text: String,
}

impl Report {
    /// A report with a JSON summary and a text.
    pub fn new(json: serde_json::Value, text: String) -> Self {
        Report { json, text }
    }

    /// A report that is text only (`flagella completions`).
    pub fn text(text: String) -> Self {
        Report {
            json: serde_json::Value::Null,
            text,
        }
    }

    /// Prints the JSON summary (with `json`) or the text on stdout.
    pub fn print(&self, json: bool) -> miette::Result<()> {
        if json && !self.json.is_null() {
            let text = serde_json::to_string_pretty(&self.json).map_err(|e| miette::miette!("{e}"))?;
            crate::stdout::print(&(text + "\n"))
        } else if self.text.is_empty() {
            Ok(())
        } else {
            let end = if self.text.ends_with('\n') { "" } else { "\n" };
            crate::stdout::print(&format!("{}{end}", self.text))
        }
    }
}
