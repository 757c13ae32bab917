//! Error rendering: library errors that name a config field are shown with the file, line
//! and a pointer at the offending value (miette).

use flagella::config::field_location;
use flagella::error::ConfigError;
use flagella::FlagellaError;
use miette::{miette, LabeledSpan, NamedSource, Report};
use std::path::Path;

/// Reads a config file, with a clear error if it cannot be read.
pub fn read_config(path: &Path) -> miette::Result<String> {
    std::fs::read_to_string(path).map_err(|e| miette!("cannot read config file {}: {e}", path.display()))
}

/// Byte offset of the 1-based `line` and `column` in `source`.
fn offset_of(source: &str, line: usize, column: usize) -> usize {
    let start: usize = source
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + column.saturating_sub(1)).min(source.len())
}

/// Turns a library error into a report that points into `source` where possible: the value
/// of the field an invalid-parameter error names, or the place a parse error was found.
pub fn report(error: FlagellaError, path: &Path, source: &str) -> Report {
    let named = NamedSource::new(path.display().to_string(), source.to_string());
    match &error {
        FlagellaError::Config(ConfigError::InvalidParameter { field, .. }) => {
            if let Some(loc) = field_location(source, field) {
                let label = LabeledSpan::at(loc.offset..loc.offset + loc.length.max(1), format!("`{field}`"));
                return miette!(
                    labels = vec![label],
                    "{error} (line {}, column {})",
                    loc.line,
                    loc.column
                )
                .with_source_code(named);
            }
            miette!("{error}")
        }
        FlagellaError::Config(ConfigError::Parse {
            line: Some(line),
            column: Some(column),
            ..
        }) => {
            let at = offset_of(source, *line, *column);
            let label = LabeledSpan::at(at..(at + 1).min(source.len()).max(at), "here");
            miette!(labels = vec![label], "{error}").with_source_code(named)
        }
        _ => miette!("{error}"),
    }
}

/// Reads and validates a configuration of type `C` from `path` (errors pointing into the
/// file), or takes `C::default()` when no path is given.
pub fn load_config<C: Default, P>(
    path: Option<&Path>,
    parse: impl Fn(&str) -> Result<C, FlagellaError>,
    build: impl Fn(&C) -> Result<P, FlagellaError>,
) -> miette::Result<(C, P)> {
    match path {
        Some(p) => {
            let source = read_config(p)?;
            let config = parse(&source).map_err(|e| report(e, p, &source))?;
            let problem = build(&config).map_err(|e| report(e, p, &source))?;
            Ok((config, problem))
        }
        None => {
            let config = C::default();
            let problem = build(&config).map_err(|e| miette!("{e}"))?;
            Ok((config, problem))
        }
    }
}
