//! Maps a dotted field path such as `filament[1].helix_radius` to its place in the TOML
//! source, so range errors found after parsing can point at the offending line, and a place
//! back to the field ([`field_at`], for parse errors).

use toml::de::{DeTable, DeValue};

/// A position in the source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FieldLocation {
    /// Byte offset of the value's start.
    pub offset: usize,
    /// Length of the value in bytes.
    pub length: usize,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

/// Finds the value of `field` (dotted path with `[i]` array indices) in `source`; if the
/// field is absent (a default was used), finds its closest present parent.
pub fn field_location(source: &str, field: &str) -> Option<FieldLocation> {
    let root = DeTable::parse(source).ok()?;
    let mut span: Option<std::ops::Range<usize>> = None;
    let mut table: Option<&DeTable> = Some(root.get_ref());
    let mut value: Option<&DeValue> = None;
    for part in field.split('.') {
        let (key, index) = match part.find('[') {
            Some(open) => (
                &part[..open],
                part[open + 1..part.len() - 1].parse::<usize>().ok(),
            ),
            None => (part, None),
        };
        let current = match (table, value) {
            (Some(t), _) => t,
            (None, Some(DeValue::Table(t))) => t,
            _ => break,
        };
        let Some(entry) = current
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == key)
            .map(|(_, v)| v)
        else {
            break;
        };
        span = Some(entry.span());
        let mut v = entry.get_ref();
        if let Some(i) = index {
            match v {
                DeValue::Array(items) if i < items.len() => {
                    span = Some(items[i].span());
                    v = items[i].get_ref();
                }
                _ => break,
            }
        }
        table = None;
        value = Some(v);
    }
    let range = span?;
    let before = &source[..range.start.min(source.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(before.len(), |p| before.len() - p - 1) + 1;
    Some(FieldLocation {
        offset: range.start,
        length: range.end.saturating_sub(range.start),
        line,
        column,
    })
}

/// The dotted path (with `[i]` indices into arrays of tables) of the deepest key or value of
/// `source` that covers the 1-based `line` and `column`: the key a parse error at that place
/// is about.
pub fn field_at(source: &str, line: usize, column: usize) -> Option<String> {
    let start: usize = source
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let offset = (start + column.saturating_sub(1)).min(source.len());
    let root = DeTable::parse(source).ok()?;
    deepest(root.get_ref(), offset)
}

/// The path under `table` of the deepest entry covering `offset`.
fn deepest(table: &DeTable, offset: usize) -> Option<String> {
    let covers = |span: std::ops::Range<usize>| span.start <= offset && offset < span.end.max(span.start + 1);
    for (key, value) in table.iter() {
        let name: &str = key.get_ref().as_ref();
        match value.get_ref() {
            DeValue::Table(t) => {
                if let Some(rest) = deepest(t, offset) {
                    return Some(format!("{name}.{rest}"));
                }
            }
            DeValue::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    if let DeValue::Table(t) = item.get_ref() {
                        if let Some(rest) = deepest(t, offset) {
                            return Some(format!("{name}[{i}].{rest}"));
                        }
                        if covers(item.span()) {
                            return Some(format!("{name}[{i}]"));
                        }
                    }
                }
            }
            _ => {}
        }
        if covers(key.span()) || covers(value.span()) {
            return Some(name.to_string());
        }
    }
    None
}
