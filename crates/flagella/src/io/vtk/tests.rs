//! Tests of the VTK writers: well-formed files, round-trip values, rejected inputs.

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
    assert!(xml.starts_with(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">"
    ));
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
