//! VTK XML writers for ParaView: polyline data sets (`.vtp`) and time collections (`.pvd`).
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

/// A set of polylines sharing one point list, with optional per-point data; written as one
/// `<Piece>` of a `.vtp` file by [`write_vtp`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PolyLineSet {
    /// Name of the set (e.g. `"head"`, `"flagellum 2"`), written as a comment.
    pub name: String,
    /// Point coordinates.
    pub points: Vec<[f64; 3]>,
    /// Polylines, each a list of indices into `points` (empty lists are left out).
    pub lines: Vec<Vec<usize>>,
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
    fn validate(&self) -> io::Result<()> {
        let n = self.points.len();
        for (l, line) in self.lines.iter().enumerate() {
            if let Some(&bad) = line.iter().find(|&&i| i >= n) {
                return Err(invalid(format!(
                    "piece {:?}: line {l} refers to point {bad} but there are {n} points",
                    self.name
                )));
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
/// `InvalidInput` if a line refers to a missing point, if a point-data array does not have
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
    let n = p.points.len();
    let _ = writeln!(xml, "    <!-- {} -->", comment_text(&p.name));
    let _ = writeln!(
        xml,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
        lines.len()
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

    // Lines: one polyline per text line in `connectivity`.
    xml.push_str("      <Lines>\n");
    open_array(xml, "Int64", Some("connectivity"), 1);
    for line in &lines {
        xml.push_str("          ");
        for (k, i) in line.iter().enumerate() {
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
    for line in &lines {
        end += line.len();
        let _ = writeln!(xml, "          {end}");
    }
    close_array(xml);
    xml.push_str("      </Lines>\n");
    xml.push_str("    </Piece>\n");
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

/// The lateral surface of a cylinder (the robot head) as polylines, named `"head"`: the two
/// end circles (closed polylines) and `segments` straight generators joining them.
///
/// `center` is the middle of the cylinder, `axis` its direction (normalised here; a zero or
/// non-finite axis is replaced by `z`), `height` its length along the axis. `segments` is
/// also the number of points per circle; it is raised to at least 3. Points `0..segments`
/// are the circle at `center - height/2 * axis`, points `segments..2 * segments` the other.
pub fn cylinder_surface(
    center: [f64; 3],
    axis: [f64; 3],
    radius: f64,
    height: f64,
    segments: usize,
) -> PolyLineSet {
    let n = segments.max(3);
    let norm = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let a = if norm.is_finite() && norm > 0.0 {
        [axis[0] / norm, axis[1] / norm, axis[2] / norm]
    } else {
        [0.0, 0.0, 1.0]
    };
    // A unit vector u perpendicular to a (from the coordinate axis least aligned with a),
    // and v = a x u.
    let e = if a[0].abs() <= a[1].abs() && a[0].abs() <= a[2].abs() {
        [1.0, 0.0, 0.0]
    } else if a[1].abs() <= a[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let d = e[0] * a[0] + e[1] * a[1] + e[2] * a[2];
    let u = [e[0] - d * a[0], e[1] - d * a[1], e[2] - d * a[2]];
    let un = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    let u = [u[0] / un, u[1] / un, u[2] / un];
    let v = [
        a[1] * u[2] - a[2] * u[1],
        a[2] * u[0] - a[0] * u[2],
        a[0] * u[1] - a[1] * u[0],
    ];

    let mut points = Vec::with_capacity(2 * n);
    for side in [-0.5, 0.5] {
        let c = [
            center[0] + side * height * a[0],
            center[1] + side * height * a[1],
            center[2] + side * height * a[2],
        ];
        for k in 0..n {
            let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let (s, co) = phi.sin_cos();
            points.push([
                c[0] + radius * (co * u[0] + s * v[0]),
                c[1] + radius * (co * u[1] + s * v[1]),
                c[2] + radius * (co * u[2] + s * v[2]),
            ]);
        }
    }
    let mut lines = Vec::with_capacity(n + 2);
    lines.push((0..n).chain(std::iter::once(0)).collect());
    lines.push((n..2 * n).chain(std::iter::once(n)).collect());
    lines.extend((0..n).map(|k| vec![k, n + k]));
    PolyLineSet::new("head", points, lines)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `path`'s directory holds a temporary file of an atomic write.
    fn tmp_path_exists(path: &Path) -> bool {
        std::fs::read_dir(path.parent().unwrap())
            .map(|d| {
                d.flatten()
                    .any(|e| e.file_name().to_string_lossy().contains(".tmp."))
            })
            .unwrap_or(false)
    }

    /// A fresh directory for one test; `FLAGELLA_VTK_DIR` (if set) keeps the files, e.g.
    /// to open them in ParaView.
    use std::path::PathBuf;

    struct TempDir(PathBuf, bool);

    impl TempDir {
        fn new(name: &str) -> Self {
            let (base, keep) = match std::env::var_os("FLAGELLA_VTK_DIR") {
                Some(d) => (PathBuf::from(d), true),
                None => (std::env::temp_dir(), false),
            };
            let p = base.join(format!("flagella-vtk-{}-{name}", std::process::id()));
            let _ = std::fs::remove_dir_all(&p);
            std::fs::create_dir_all(&p).unwrap();
            Self(p, keep)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            if !self.1 {
                let _ = std::fs::remove_dir_all(&self.0);
            }
        }
    }

    /// The text between `<tag ...>` and `</tag>` of the first array named `name` after `from`.
    fn array_after<'a>(xml: &'a str, from: usize, name: &str) -> &'a str {
        let key = format!("Name=\"{name}\"");
        let start = from + xml[from..].find(&key).expect("array present");
        let open_end = start + xml[start..].find('>').unwrap() + 1;
        let close = open_end + xml[open_end..].find("</DataArray>").unwrap();
        &xml[open_end..close]
    }

    fn attr(tag: &str, name: &str) -> String {
        let key = format!("{name}=\"");
        let s = tag.find(&key).expect("attribute present") + key.len();
        let e = s + tag[s..].find('"').unwrap();
        tag[s..e].to_string()
    }

    fn helix() -> PolyLineSet {
        let points: Vec<[f64; 3]> = (0..20)
            .map(|i| {
                let t = i as f64 * 0.3;
                [t.cos() * 0.1, t.sin() * 0.1, 0.1 + 0.2 * t]
            })
            .collect();
        let mut set = PolyLineSet::polyline("flagellum 1", points.clone());
        set.point_vectors.push((
            "velocity".into(),
            points.iter().map(|p| [p[1], -p[0], 1e-7]).collect(),
        ));
        set.point_scalars.push((
            "arclength".into(),
            (0..20).map(|i| i as f64 * 0.1 + 0.2).collect(),
        ));
        set
    }

    #[test]
    fn two_piece_file_is_well_formed() {
        let dir = TempDir::new("two");
        let path = dir.0.join("frame_0000.vtp");
        let head = cylinder_surface([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.05, 0.1, 16);
        let pieces = [head.clone(), helix()];
        write_vtp(&path, &pieces).unwrap();
        assert!(!tmp_path_exists(&path), "temporary file left behind");
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">"));
        assert!(xml.trim_end().ends_with("</VTKFile>"));
        assert!(xml.contains("<!-- head -->") && xml.contains("<!-- flagellum 1 -->"));

        let piece_starts: Vec<usize> = xml.match_indices("<Piece ").map(|(i, _)| i).collect();
        assert_eq!(piece_starts.len(), 2);
        assert_eq!(xml.matches("</Piece>").count(), 2);
        for (start, set) in piece_starts.iter().zip(&pieces) {
            let tag = &xml[*start..*start + xml[*start..].find('>').unwrap()];
            assert_eq!(attr(tag, "NumberOfPoints"), set.points.len().to_string());
            assert_eq!(attr(tag, "NumberOfLines"), set.lines.len().to_string());
            // Every piece carries every array (zeros where a piece has none).
            for name in ["velocity", "arclength", "Points", "connectivity", "offsets"] {
                let _ = array_after(&xml, *start, name);
            }
            let conn = array_after(&xml, *start, "connectivity");
            let n_conn: usize = set.lines.iter().map(Vec::len).sum();
            assert_eq!(conn.split_whitespace().count(), n_conn);
            assert!(conn
                .split_whitespace()
                .all(|t| t.parse::<usize>().unwrap() < set.points.len()));
            let offsets: Vec<usize> = array_after(&xml, *start, "offsets")
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            assert_eq!(offsets.len(), set.lines.len());
            assert_eq!(*offsets.last().unwrap(), n_conn);
            let pts = array_after(&xml, *start, "Points");
            assert_eq!(pts.split_whitespace().count(), 3 * set.points.len());
            let vel = array_after(&xml, *start, "velocity");
            assert_eq!(vel.split_whitespace().count(), 3 * set.points.len());
            let arc = array_after(&xml, *start, "arclength");
            assert_eq!(arc.split_whitespace().count(), set.points.len());
        }
        assert_eq!(xml.matches("NumberOfComponents=\"3\"").count(), 4);
        assert_eq!(
            xml.matches("<PointData Vectors=\"velocity\" Scalars=\"arclength\">")
                .count(),
            2
        );

        // Full precision: the helix coordinates read back bit for bit.
        let pts = array_after(&xml, piece_starts[1], "Points");
        let back: Vec<f64> = pts.split_whitespace().map(|t| t.parse().unwrap()).collect();
        let orig: Vec<f64> = pieces[1].points.iter().flatten().copied().collect();
        assert_eq!(back, orig);
    }

    #[test]
    fn non_finite_values_are_written_as_zero() {
        let dir = TempDir::new("nan");
        let path = dir.0.join("nan.vtp");
        let mut set = PolyLineSet::polyline("bad", vec![[f64::NAN, 1.0, 2.0], [0.0, f64::INFINITY, 1.5]]);
        set.point_vectors.push((
            "force".into(),
            vec![[f64::NEG_INFINITY, 0.0, 0.0], [1.0, 2.0, f64::NAN]],
        ));
        set.point_scalars.push(("s".into(), vec![f64::NAN, 0.25]));
        write_vtp(&path, &[set]).unwrap();
        let xml = std::fs::read_to_string(&path).unwrap();
        let lower = xml.to_lowercase();
        assert!(!lower.contains("nan") && !lower.contains("inf"), "{xml}");
        let pts = array_after(&xml, 0, "Points");
        let v: Vec<f64> = pts.split_whitespace().map(|t| t.parse().unwrap()).collect();
        assert_eq!(v, vec![0.0, 1.0, 2.0, 0.0, 0.0, 1.5]);
    }

    #[test]
    fn invalid_inputs_are_rejected() {
        let dir = TempDir::new("invalid");
        let path = dir.0.join("bad.vtp");
        let bad_index = PolyLineSet::new("x", vec![[0.0; 3]], vec![vec![0, 1]]);
        let e = write_vtp(&path, &[bad_index]).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        let mut bad_len = PolyLineSet::polyline("y", vec![[0.0; 3], [1.0; 3]]);
        bad_len.point_scalars.push(("s".into(), vec![1.0]));
        assert_eq!(
            write_vtp(&path, &[bad_len]).unwrap_err().kind(),
            io::ErrorKind::InvalidInput
        );
        let mut dup = PolyLineSet::polyline("z", vec![[0.0; 3]]);
        dup.point_scalars.push(("s".into(), vec![1.0]));
        dup.point_scalars.push(("s".into(), vec![2.0]));
        assert_eq!(
            write_vtp(&path, &[dup]).unwrap_err().kind(),
            io::ErrorKind::InvalidInput
        );
        assert!(!path.exists() && !tmp_path_exists(&path));
        // A missing directory is an I/O error, and leaves nothing behind.
        let missing = dir.0.join("no/such/dir/f.vtp");
        assert!(write_vtp(&missing, &[]).is_err());
    }

    #[test]
    fn empty_sets_and_special_names() {
        let dir = TempDir::new("empty");
        let path = dir.0.join("empty.vtp");
        let mut odd = PolyLineSet::new("a--b<&>-", vec![[1.0, 2.0, 3.0]], vec![vec![], vec![0]]);
        odd.point_scalars.push(("p<\"q\">".into(), vec![1.0]));
        write_vtp(&path, &[PolyLineSet::default(), odd]).unwrap();
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.contains("NumberOfPoints=\"0\""));
        assert!(xml.contains("<!-- a- -b<&>-  -->"), "{xml}");
        assert!(xml.contains("Name=\"p&lt;&quot;q&quot;&gt;\""));
        // The empty line is dropped: one line left in the second piece.
        assert_eq!(xml.matches("NumberOfLines=\"1\"").count(), 1);
        // No pieces at all: one empty piece, which VTK reads as an empty data set.
        write_vtp(&dir.0.join("none.vtp"), &[]).unwrap();
        let none = std::fs::read_to_string(dir.0.join("none.vtp")).unwrap();
        assert_eq!(none.matches("<Piece NumberOfPoints=\"0\"").count(), 1);
    }

    #[test]
    fn pvd_collection_lists_frames() {
        let dir = TempDir::new("pvd");
        let mut pvd = PvdCollection::new();
        assert!(pvd.is_empty());
        for k in 0..3 {
            pvd.push(0.1 * k as f64, format!("frames/frame_{k:04}.vtp"));
        }
        pvd.push(f64::NAN, "a&b.vtp");
        assert_eq!(pvd.len(), 4);
        let path = dir.0.join("run.pvd");
        pvd.write(&path).unwrap();
        assert!(!tmp_path_exists(&path));
        let xml = std::fs::read_to_string(&path).unwrap();
        assert!(xml.contains("<VTKFile type=\"Collection\""));
        assert!(xml.contains("<Collection>") && xml.contains("</Collection>"));
        let sets: Vec<&str> = xml.lines().filter(|l| l.contains("<DataSet ")).collect();
        assert_eq!(sets.len(), 4);
        for (k, line) in sets.iter().take(3).enumerate() {
            assert_eq!(attr(line, "file"), format!("frames/frame_{k:04}.vtp"));
            assert_eq!(attr(line, "timestep").parse::<f64>().unwrap(), 0.1 * k as f64);
            assert_eq!(attr(line, "group"), "");
            assert_eq!(attr(line, "part"), "0");
            assert!(line.trim_end().ends_with("/>"));
        }
        assert_eq!(attr(sets[3], "timestep"), "0");
        assert_eq!(attr(sets[3], "file"), "a&amp;b.vtp");
        assert!(!xml.to_lowercase().contains("nan"));
        // Rewriting replaces the file.
        pvd.push(1.0, "last.vtp");
        pvd.write(&path).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path)
                .unwrap()
                .matches("<DataSet ")
                .count(),
            5
        );
    }

    #[test]
    fn cylinder_geometry() {
        let (c, r, h, n) = ([1.0, -2.0, 0.5], 0.3, 2.0, 12);
        let axis = [1.0, 1.0, 0.0];
        let cyl = cylinder_surface(c, axis, r, h, n);
        assert_eq!(cyl.name, "head");
        assert_eq!(cyl.points.len(), 2 * n);
        assert_eq!(cyl.lines.len(), n + 2);
        assert_eq!(cyl.lines[0].len(), n + 1);
        assert_eq!(cyl.lines[0].first(), cyl.lines[0].last());
        assert!(cyl.lines[2..].iter().all(|l| l.len() == 2));
        let a = [
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
            0.0,
        ];
        for (i, p) in cyl.points.iter().enumerate() {
            let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            let along = d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
            let expected = if i < n { -h / 2.0 } else { h / 2.0 };
            assert!((along - expected).abs() < 1e-12);
            let perp = [d[0] - along * a[0], d[1] - along * a[1], d[2] - along * a[2]];
            let dist = (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]).sqrt();
            assert!((dist - r).abs() < 1e-12);
        }
        // Degenerate inputs still give a valid set.
        let d = cylinder_surface([0.0; 3], [0.0; 3], 1.0, 1.0, 0);
        assert_eq!(d.points.len(), 6);
        assert!(d.validate().is_ok());
        let dir = TempDir::new("cyl");
        write_vtp(&dir.0.join("head.vtp"), &[cyl]).unwrap();
    }
}
