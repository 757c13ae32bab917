//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

mod vtk {
    //! Tests of the VTK writers: well-formed files, round-trip values, rejected inputs.

    use std::io;
    use std::path::Path;

    use flagella::io::vtk::*;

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

    /// The `connectivity` and `offsets` of the `<tag>` section (`Lines`, `Polys`) after `from`.
    fn cells_after(xml: &str, from: usize, tag: &str) -> (Vec<usize>, Vec<usize>) {
        let start = from + xml[from..].find(&format!("<{tag}>")).expect("section present");
        let parse = |name| -> Vec<usize> {
            array_after(xml, start, name)
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect()
        };
        (parse("connectivity"), parse("offsets"))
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
            assert_eq!(attr(tag, "NumberOfPolys"), set.polys.len().to_string());
            // Every piece carries every array (zeros where a piece has none).
            for name in ["velocity", "arclength", "Points", "connectivity", "offsets"] {
                let _ = array_after(&xml, *start, name);
            }
            for (section, cells) in [("Lines", &set.lines), ("Polys", &set.polys)] {
                let (conn, offsets) = cells_after(&xml, *start, section);
                let n_conn: usize = cells.iter().map(Vec::len).sum();
                assert_eq!(conn.len(), n_conn, "{section}");
                assert!(conn.iter().all(|&i| i < set.points.len()));
                assert_eq!(offsets.len(), cells.len());
                assert_eq!(offsets.last().copied().unwrap_or(0), n_conn);
                let ends: Vec<usize> = cells
                    .iter()
                    .scan(0, |end, c| {
                        *end += c.len();
                        Some(*end)
                    })
                    .collect();
                assert_eq!(offsets, ends);
            }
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
        let mut bad_polygon = PolyLineSet::new("p", vec![[0.0; 3]; 3], vec![]);
        bad_polygon.polys.push(vec![0, 1, 3]);
        let e = write_vtp(&path, &[bad_polygon]).unwrap_err();
        assert!(e.to_string().contains("polygon 0 refers to point 3"), "{e}");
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
}
