//! Columnar tables of numbers with named columns (units in the names, e.g. `time_s`,
//! `f1x_N`), the form of every time series the library returns; written as CSV with a
//! header row. Numbers use Rust's shortest round-trip exponent form (`{:e}`), so a CSV reads
//! back to the same bits; a non-finite value (never expected) is an empty cell.

use crate::Result;
use std::path::Path;

/// A table: `header[c]` names column `c`; every row has one value per column.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column names with units.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<f64>>,
    /// Columns that hold counts or codes (`phase_0turn_1swim`): written as integers (`1`, not
    /// `1e0`).
    pub integer_columns: Vec<String>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(header: Vec<String>) -> Self {
        Table {
            header,
            rows: Vec::new(),
            integer_columns: Vec::new(),
        }
    }

    /// Marks column `name` as integer-valued (a count or a code): written as an integer.
    pub fn with_integer_column(mut self, name: &str) -> Self {
        self.integer_columns.push(name.to_string());
        self
    }

    /// Appends a row (its length must equal the header's).
    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// Column `name` as a vector, if present.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[c]).collect())
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let mut out = self.header.join(",");
        out.push('\n');
        let integer: Vec<bool> = self
            .header
            .iter()
            .map(|h| self.integer_columns.contains(h))
            .collect();
        for row in &self.rows {
            let cells: Vec<String> = row
                .iter()
                .zip(&integer)
                .map(|(v, int)| {
                    if *int && v.is_finite() && v.fract() == 0.0 {
                        format!("{v:.0}")
                    } else {
                        format_cell(*v)
                    }
                })
                .collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }

    /// Writes the CSV atomically.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        super::atomic::write(path, self.to_csv().as_bytes())
    }
}

/// Round-trip formatting of one cell; non-finite values become empty cells.
pub fn format_cell(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        String::new()
    }
}

/// Serde `serialize_with` for a numeric CSV cell of a row struct: the text of
/// [`format_cell`], so rows serialised by a CSV writer read exactly like a [`Table`] (shortest
/// round trip in exponent form; an empty cell for a non-finite value).
pub fn serialize_cell<S: serde::Serializer>(
    value: &f64,
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    serializer.serialize_str(&format_cell(*value))
}

/// Serde `serialize_with` for a count (mode numbers, node counts, flagellum numbers): written
/// as an integer (`3`, never `3e0`), as a count is not a measured value.
pub fn serialize_count_cell<S: serde::Serializer>(
    value: &usize,
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    serializer.serialize_str(&value.to_string())
}

/// Column names for a 3-vector: `<prefix>x_<unit>`, `<prefix>y_<unit>`, `<prefix>z_<unit>`.
pub fn vector_columns(prefix: &str, unit: &str) -> Vec<String> {
    ["x", "y", "z"]
        .iter()
        .map(|c| format!("{prefix}{c}_{unit}"))
        .collect()
}
