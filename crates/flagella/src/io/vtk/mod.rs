//! VTK XML writers for ParaView: polyline and polygon data sets (`.vtp`), closed surfaces
//! of the head (`surfaces.rs`) and time collections (`.pvd`).
//!
//! # Format
//!
//! A `.vtp` file is a `VTKFile type="PolyData" version="1.0" byte_order="LittleEndian"`
//! document holding one `<Piece>` per [`PolyLineSet`] (ParaView appends the pieces into
//! one data set). Each piece has
//!
//! * `<Points>`: one `Float64` `DataArray` with three components per point;
//! * `<Lines>`: the `Int64` arrays `connectivity` (the point indices of all polylines, one
//!   after the other) and `offsets` (the *end* position of each polyline in
//!   `connectivity`, as VTK's XML format defines it);
//! * `<Polys>`: the same two arrays for the polygons (surfaces, drawn filled);
//! * `<PointData>`: the point vectors (`NumberOfComponents="3"`) and point scalars, the
//!   first of each being flagged as the active `Vectors` / `Scalars`.
//!
//! All arrays are written as `ascii`, one point (or one value) per line, with every `f64`
//! in Rust's shortest round-trip scientific form (`{:e}`), so a value read back is the value
//! written. Non-finite numbers (NaN, ±inf), which VTK's ascii parser rejects, are written as
//! `0`. Every piece carries the same point-data arrays, as VTK's reader expects: an array
//! present in only some pieces is written as zeros in the others. The piece's name is kept
//! in an XML comment before it (VTK has no name attribute for pieces).
//!
//! A `.pvd` file (`VTKFile type="Collection"`) lists the frames of an animation: one
//! `<DataSet timestep=".." group="" part="0" file=".."/>` per frame, the file names relative
//! to the `.pvd` file. ParaView opens it as one time-dependent data set.
//!
//! # Why hand-written
//!
//! The format needed here is a small, fixed subset of VTK XML, and the `vtkio` crate cannot
//! write `.pvd` collections; writing the XML directly keeps the library free of further
//! dependencies and makes the output easy to check in tests.
//!
//! Each file is written atomically with respect to readers: to `<path>.tmp` first, then
//! renamed over `path`, so a viewer watching the output never sees a half-written file.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// A set of polylines and polygons sharing one point list, with optional per-point data;
/// written as one `<Piece>` of a `.vtp` file by [`write_vtp`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PolyLineSet {
    /// Name of the set (e.g. `"head"`, `"flagellum 2"`), written as a comment.
    pub name: String,
    /// Point coordinates.
    pub points: Vec<[f64; 3]>,
    /// Polylines, each a list of indices into `points` (empty lists are left out).
    pub lines: Vec<Vec<usize>>,
    /// Polygons, each a list of indices into `points` (counter-clockwise seen from the side
    /// their normal points to; lists of fewer than 3 points are left out).
    pub polys: Vec<Vec<usize>>,
    /// Named per-point vectors, each with one entry per point (e.g. velocity, force density).
    pub point_vectors: Vec<(String, Vec<[f64; 3]>)>,
    /// Named per-point scalars, each with one entry per point (e.g. arc length).
    pub point_scalars: Vec<(String, Vec<f64>)>,
}

impl PolyLineSet {
    /// A set named `name` with the given points and polylines and no point data.
    pub fn new(name: impl Into<String>, points: Vec<[f64; 3]>, lines: Vec<Vec<usize>>) -> Self {
        Self {
            name: name.into(),
            points,
            lines,
            polys: Vec::new(),
            point_vectors: Vec::new(),
            point_scalars: Vec::new(),
        }
    }

    /// A single open polyline through all `points` in order.
    pub fn polyline(name: impl Into<String>, points: Vec<[f64; 3]>) -> Self {
        let line = (0..points.len()).collect();
        Self::new(name, points, vec![line])
    }

    /// Checks indices and point-data lengths.
    pub fn validate(&self) -> io::Result<()> {
        let n = self.points.len();
        for (kind, cells) in [("line", &self.lines), ("polygon", &self.polys)] {
            for (l, cell) in cells.iter().enumerate() {
                if let Some(&bad) = cell.iter().find(|&&i| i >= n) {
                    return Err(invalid(format!(
                        "piece {:?}: {kind} {l} refers to point {bad} but there are {n} points",
                        self.name
                    )));
                }
            }
        }
        for (name, v) in &self.point_vectors {
            if v.len() != n {
                return Err(invalid(format!(
                    "piece {:?}: point vectors {name:?} have {} entries for {n} points",
                    self.name,
                    v.len()
                )));
            }
        }
        for (name, v) in &self.point_scalars {
            if v.len() != n {
                return Err(invalid(format!(
                    "piece {:?}: point scalars {name:?} have {} entries for {n} points",
                    self.name,
                    v.len()
                )));
            }
        }
        Ok(())
    }
}

/// Writes `pieces` to the `.vtp` file `path` (atomically, via `<path>.tmp`). An empty
/// slice gives a file with one empty piece (VTK rejects a file without pieces).
///
/// # Errors
///
/// `InvalidInput` if a line or polygon refers to a missing point, if a point-data array does not have
/// one entry per point, or if a name is used twice within a piece's vectors or scalars;
/// otherwise any I/O error of writing or renaming the file.
pub fn write_vtp(path: &Path, pieces: &[PolyLineSet]) -> io::Result<()> {
    for p in pieces {
        p.validate()?;
        for names in [
            p.point_vectors.iter().map(|(n, _)| n).collect::<Vec<_>>(),
            p.point_scalars.iter().map(|(n, _)| n).collect(),
        ] {
            if let Some(dup) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)) {
                return Err(invalid(format!(
                    "piece {:?}: point-data name {:?} is used twice",
                    p.name, dup.1
                )));
            }
        }
    }
    // The union of array names over all pieces, in order of first appearance.
    let mut vector_names: Vec<&str> = Vec::new();
    let mut scalar_names: Vec<&str> = Vec::new();
    for p in pieces {
        for (n, _) in &p.point_vectors {
            if !vector_names.contains(&n.as_str()) {
                vector_names.push(n);
            }
        }
        for (n, _) in &p.point_scalars {
            if !scalar_names.contains(&n.as_str()) {
                scalar_names.push(n);
            }
        }
    }

    let mut xml = String::new();
    xml.push_str("<?xml version=\"1.0\"?>\n");
    xml.push_str("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n");
    xml.push_str("  <PolyData>\n");
    if pieces.is_empty() {
        // VTK's reader rejects a PolyData without pieces; write one empty piece.
        write_piece(&mut xml, &PolyLineSet::default(), &[], &[]);
    }
    for p in pieces {
        write_piece(&mut xml, p, &vector_names, &scalar_names);
    }
    xml.push_str("  </PolyData>\n");
    xml.push_str("</VTKFile>\n");
    write_atomically(path, xml.as_bytes())
}

fn write_piece(xml: &mut String, p: &PolyLineSet, vector_names: &[&str], scalar_names: &[&str]) {
    let lines: Vec<&Vec<usize>> = p.lines.iter().filter(|l| !l.is_empty()).collect();
    let polys: Vec<&Vec<usize>> = p.polys.iter().filter(|l| l.len() >= 3).collect();
    let n = p.points.len();
    let _ = writeln!(xml, "    <!-- {} -->", comment_text(&p.name));
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"{}\">",
        lines.len(),
        polys.len()
    );

    // Point data.
    xml.push_str("      <PointData");
    if let Some(v) = vector_names.first() {
        let _ = write!(xml, " Vectors=\"{}\"", escape_attr(v));
    }
    if let Some(s) = scalar_names.first() {
        let _ = write!(xml, " Scalars=\"{}\"", escape_attr(s));
    }
    xml.push_str(">\n");
    for name in vector_names {
        open_array(xml, "Float64", Some(name), 3);
        match p.point_vectors.iter().find(|(n, _)| n == name) {
            Some((_, values)) => values.iter().for_each(|v| push_vec3(xml, v)),
            None => (0..n).for_each(|_| xml.push_str("          0 0 0\n")),
        }
        close_array(xml);
    }
    for name in scalar_names {
        open_array(xml, "Float64", Some(name), 1);
        match p.point_scalars.iter().find(|(n, _)| n == name) {
            Some((_, values)) => values.iter().for_each(|v| {
                let _ = writeln!(xml, "          {}", num(*v));
            }),
            None => (0..n).for_each(|_| xml.push_str("          0\n")),
        }
        close_array(xml);
    }
    xml.push_str("      </PointData>\n");

    // Points.
    xml.push_str("      <Points>\n");
    open_array(xml, "Float64", Some("Points"), 3);
    p.points.iter().for_each(|v| push_vec3(xml, v));
    close_array(xml);
    xml.push_str("      </Points>\n");

    // Lines, then polygons: one cell per text line in `connectivity`.
    write_cells(xml, "Lines", &lines);
    write_cells(xml, "Polys", &polys);
    xml.push_str("    </Piece>\n");
}

/// A `<Lines>` or `<Polys>` section: the cells' point indices and their end offsets.
fn write_cells(xml: &mut String, tag: &str, cells: &[&Vec<usize>]) {
    let _ = writeln!(xml, "      <{tag}>");
    open_array(xml, "Int64", Some("connectivity"), 1);
    for cell in cells {
        xml.push_str("          ");
        for (k, i) in cell.iter().enumerate() {
            if k > 0 {
                xml.push(' ');
            }
            let _ = write!(xml, "{i}");
        }
        xml.push('\n');
    }
    close_array(xml);
    open_array(xml, "Int64", Some("offsets"), 1);
    let mut end = 0usize;
    for cell in cells {
        end += cell.len();
        let _ = writeln!(xml, "          {end}");
    }
    close_array(xml);
    let _ = writeln!(xml, "      </{tag}>");
}

fn open_array(xml: &mut String, ty: &str, name: Option<&str>, components: usize) {
    let _ = write!(xml, "        <DataArray type=\"{ty}\"");
    if let Some(name) = name {
        let _ = write!(xml, " Name=\"{}\"", escape_attr(name));
    }
    if components != 1 {
        let _ = write!(xml, " NumberOfComponents=\"{components}\"");
    }
    xml.push_str(" format=\"ascii\">\n");
}

fn close_array(xml: &mut String) {
    xml.push_str("        </DataArray>\n");
}

fn push_vec3(xml: &mut String, v: &[f64; 3]) {
    let _ = writeln!(xml, "          {} {} {}", num(v[0]), num(v[1]), num(v[2]));
}

/// `v` in shortest round-trip scientific notation; non-finite values as `0`.
fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        "0".to_string()
    }
}

/// Escapes the XML special characters of an attribute value.
fn escape_attr(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Text safe inside an XML comment (no `--`, no trailing `-`).
fn comment_text(s: &str) -> String {
    let mut out: String = s.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    while out.contains("--") {
        out = out.replace("--", "- -");
    }
    if out.ends_with('-') {
        out.push(' ');
    }
    out
}

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

/// `<path>.tmp`, beside `path`.
/// Writes `bytes` atomically ([`super::atomic::write_bytes`]).
fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    super::atomic::write_bytes(path, bytes)
}

/// A ParaView `.pvd` collection: the frames of a time series, each a file with its time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PvdCollection {
    /// `(time, file name relative to the .pvd file)`, in insertion order.
    entries: Vec<(f64, String)>,
}

impl PvdCollection {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the frame `file` (a path relative to the `.pvd` file) at time `time`.
    pub fn push(&mut self, time: f64, file: impl Into<String>) {
        self.entries.push((time, file.into()));
    }

    /// The frames added so far, as `(time, file)`.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// `true` if no frame was added.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Writes the collection to `path` (atomically, via `<path>.tmp`). A non-finite time is
    /// written as `0`.
    ///
    /// # Errors
    ///
    /// Any I/O error of writing or renaming the file.
    pub fn write(&self, path: &Path) -> io::Result<()> {
        let mut xml = String::new();
        xml.push_str("<?xml version=\"1.0\"?>\n");
        xml.push_str("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
        xml.push_str("  <Collection>\n");
        for (time, file) in &self.entries {
            let _ = writeln!(
                xml,
                "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
                num(*time),
                escape_attr(file)
            );
        }
        xml.push_str("  </Collection>\n");
        xml.push_str("</VTKFile>\n");
        write_atomically(path, xml.as_bytes())
    }
}

mod surfaces;
pub use surfaces::{cylinder_surface, spheroid_surface};
