//! `docs/outputs.md` against what the binary writes: each `### ` section of the doc documents
//! one output (its heading names it, e.g. ``### `run`, pivot: `timeseries.csv` ``), in a
//! table whose first cell holds the names (in backticks, several per cell allowed). A name may
//! stand for several: `{i}` is a flagellum's (or any) number, `{x,y,z}` one of the listed
//! alternatives, `*` any text. [`check`] asserts that every name an output has matches a
//! documented one in its section, and that every documented name matches one the output has,
//! so neither can drift from the other.
//!
//! Names of an output: the header of a CSV file ([`csv_names`]), the keys of a JSON document
//! flattened with `.` (`reynolds.filament`; the elements of an array of objects as `name[]`,
//! `checks[].verdict`) ([`json_names`]), or the paths of the files in a directory
//! ([`file_names`]).

#![allow(dead_code)]

use std::collections::BTreeSet;
use std::path::Path;

/// The documented names of each section, in document order.
pub fn sections() -> Vec<(String, Vec<String>)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/outputs.md");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for line in text.lines() {
        if let Some(heading) = line.strip_prefix("### ") {
            out.push((heading.trim().to_string(), Vec::new()));
        } else if line.starts_with("| `") {
            let cell = line[1..].split('|').next().unwrap_or("");
            let names = cell.split('`').skip(1).step_by(2).map(str::to_string);
            if let Some((_, list)) = out.last_mut() {
                list.extend(names);
            }
        }
    }
    out
}

/// The alternatives `{a,b,c}` of `pattern` expanded (`{i}` is kept: a number).
pub fn expand(pattern: &str) -> Vec<String> {
    let Some(open) = pattern.find('{') else {
        return vec![pattern.to_string()];
    };
    let close = open
        + pattern[open..]
            .find('}')
            .expect("unclosed { in a documented name");
    let inner = &pattern[open + 1..close];
    if !inner.contains(',') {
        // `{i}`: leave it for the matcher, expand the rest.
        return expand(&pattern[close + 1..])
            .into_iter()
            .map(|rest| format!("{}{}", &pattern[..=close], rest))
            .collect();
    }
    inner
        .split(',')
        .flat_map(|alt| expand(&format!("{}{}{}", &pattern[..open], alt, &pattern[close + 1..])))
        .collect()
}

/// Whether `name` matches the expanded `pattern` (`{i}`: one or more digits; `*`: anything).
pub fn matches(pattern: &str, name: &str) -> bool {
    if let Some(rest) = pattern.strip_prefix("{i}") {
        let digits = name.chars().take_while(char::is_ascii_digit).count();
        return (1..=digits).any(|k| matches(rest, &name[k..]));
    }
    if let Some(rest) = pattern.strip_prefix('*') {
        return (0..=name.len())
            .filter(|k| name.is_char_boundary(*k))
            .any(|k| matches(rest, &name[k..]));
    }
    match (pattern.chars().next(), name.chars().next()) {
        (None, None) => true,
        (Some(p), Some(n)) if p == n => matches(&pattern[p.len_utf8()..], &name[n.len_utf8()..]),
        _ => false,
    }
}

/// Asserts that the names of an output and the documented names of `section` agree (both
/// ways).
pub fn check(section: &str, names: &BTreeSet<String>) {
    let all = sections();
    let documented = all
        .iter()
        .find(|(h, _)| h == section)
        .map(|(_, n)| n.clone())
        .unwrap_or_else(|| {
            panic!(
                "docs/outputs.md has no section `### {section}`; sections: {:?}",
                all.iter().map(|(h, _)| h).collect::<Vec<_>>()
            )
        });
    let patterns: Vec<(String, Vec<String>)> = documented.iter().map(|d| (d.clone(), expand(d))).collect();
    let undocumented: Vec<&String> = names
        .iter()
        .filter(|n| !patterns.iter().any(|(_, ps)| ps.iter().any(|p| matches(p, n))))
        .collect();
    assert!(
        undocumented.is_empty(),
        "docs/outputs.md, `### {section}`: not documented: {undocumented:?} (add a row per name)"
    );
    let absent: Vec<&String> = patterns
        .iter()
        .filter(|(_, ps)| ps.iter().any(|p| !names.iter().any(|n| matches(p, n))))
        .map(|(d, _)| d)
        .collect();
    assert!(
        absent.is_empty(),
        "docs/outputs.md, `### {section}`: documented but not written: {absent:?} (written: {names:?})"
    );
}

/// The header of a CSV file.
pub fn csv_names(path: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(|s| s.trim_matches('"').to_string())
        .collect()
}

fn flatten(prefix: &str, value: &serde_json::Value, out: &mut BTreeSet<String>) {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match value {
        serde_json::Value::Object(map) if !map.is_empty() => {
            for (k, v) in map {
                flatten(&join(k), v, out);
            }
        }
        serde_json::Value::Array(items) if items.iter().any(|v| v.is_object()) => {
            for v in items.iter().filter(|v| v.is_object()) {
                flatten(&format!("{prefix}[]"), v, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

/// The keys of a JSON document, flattened.
pub fn json_names(value: &serde_json::Value) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    flatten("", value, &mut out);
    out
}

/// The keys of a JSON file, flattened.
pub fn json_file_names(path: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    json_names(&serde_json::from_str(&text).unwrap())
}

/// The files under `dir`, as `/`-separated relative paths.
pub fn file_names(dir: &Path) -> BTreeSet<String> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeSet<String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                let rel = path.strip_prefix(root).unwrap();
                out.insert(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    let mut out = BTreeSet::new();
    walk(dir, dir, &mut out);
    out
}
