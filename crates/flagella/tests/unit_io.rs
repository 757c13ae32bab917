//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::io::atomic`
mod atomic {

    use flagella::io::atomic::*;
    use std::path::{Path, PathBuf};

    #[test]
    fn writes_atomically_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("flagella-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.txt");
        write(&path, b"one").unwrap();
        write(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        let e = write(&dir.join("missing").join("b.txt"), b"x").unwrap_err();
        assert!(e.to_string().contains("missing"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn temporary_names_are_recognised_with_their_target_and_pid() {
        let tmp = temporary(Path::new("out/points/point_000004.json"));
        assert_eq!(
            tmp,
            PathBuf::from(format!(
                "out/points/.point_000004.json.tmp.{}",
                std::process::id()
            ))
        );
        let name = tmp.file_name().unwrap().to_str().unwrap();
        assert_eq!(
            temporary_target(name),
            Some(("point_000004.json", std::process::id()))
        );
        assert_eq!(temporary_target(".a.tmp.b.tmp.42"), Some(("a.tmp.b", 42)));
        for other in [
            "point_000004.json",
            "point_000004.json.tmp.42",
            ".point_000004.json",
            ".point_000004.json.tmp.",
            ".point_000004.json.tmp.+42",
            ".point_000004.json.tmp.4x",
            ".point_000004.json.tmp.99999999999",
            "..tmp.42",
        ] {
            assert_eq!(temporary_target(other), None, "{other}");
        }
    }
}

/// `flagella::io::finite`
mod finite {

    use flagella::io::finite::*;

    #[derive(serde::Serialize)]
    struct Summary {
        pitch: f64,
        thrust: Vec<f64>,
        note: Option<f64>,
    }

    #[test]
    fn names_the_first_non_finite_number() {
        let ok = Summary {
            pitch: 0.1,
            thrust: vec![1.0, -2.0],
            note: None,
        };
        check("summary", &ok).unwrap();
        let bad = Summary {
            thrust: vec![1.0, f64::NAN],
            ..ok
        };
        let e = check("summary", &bad).unwrap_err().to_string();
        assert!(e.contains("`thrust.[1]`"), "{e}");
        let json = serde_json::json!({"a": {"b": [0.0, 1.0]}});
        check("json", &json).unwrap();
        let mut t = flagella::io::Table::new(vec!["x_m".into()]);
        t.push(vec![1.0]);
        t.push(vec![f64::INFINITY]);
        assert!(check_table("timeseries", &t)
            .unwrap_err()
            .to_string()
            .contains("`x_m`, row 2"));
    }
}

/// `flagella::io::frames`
mod frames {

    use flagella::body::{HeadShape, Robot};
    use flagella::dynamics::frame::Frame;
    use flagella::Vec3;

    use flagella::io::frames::*;
    use nalgebra::UnitQuaternion;

    fn paper_frame(robot: &Robot) -> Frame {
        let filaments = robot.flagella_at(&[0.3, -0.3], 5e-3).unwrap();
        let densities = filaments
            .iter()
            .map(|f| vec![Vec3::new(1.0, 2.0, 3.0); f.nodes.len()])
            .collect();
        Frame {
            time: 0.5,
            rotation: UnitQuaternion::from_euler_angles(0.0, 0.4, 0.0),
            translation: Vec3::new(0.0, 0.0, 0.1),
            filaments,
            densities,
            point_scalars: Vec::new(),
        }
    }

    #[test]
    fn flagella_carry_their_radius_and_the_head_is_a_closed_surface() {
        let robot = Robot::paper();
        let frame = paper_frame(&robot);
        let pieces = frame_pieces(&robot, &frame);
        assert_eq!(pieces.len(), 3);
        for (j, p) in pieces[..2].iter().enumerate() {
            assert_eq!(p.name, format!("flagellum {}", j + 1));
            assert_eq!(p.lines.len(), 1);
            let (_, radius) = p.point_scalars.iter().find(|(n, _)| n == "radius_m").unwrap();
            assert_eq!(radius.len(), p.points.len());
            let r0 = robot.flagella[j].design.filament_radius;
            assert!(radius.iter().all(|r| (r - r0).abs() <= 1e-12 * r0), "{radius:?}");
            // The force on the body is minus the force density on the fluid, rotated.
            let (_, f) = &p.point_vectors[0];
            let want = frame.rotation * Vec3::new(-1.0, -2.0, -3.0);
            assert!((Vec3::from(f[0]) - want).norm() < 1e-12);
        }
        let head = &pieces[2];
        assert_eq!(head.name, "head");
        assert!(head.lines.is_empty());
        let n = HEAD_SEGMENTS;
        assert_eq!((head.points.len(), head.polys.len()), (2 * n, n + 2));
        // The cylinder sits on the body axis at the pose, of the head's size.
        let (radius, height) = match robot.head.shape {
            HeadShape::Cylinder { radius, height } => (radius, height),
            _ => unreachable!("the paper robot's head is a cylinder"),
        };
        let axis = frame.rotation * Vec3::z();
        for (i, p) in head.points.iter().enumerate() {
            let d = Vec3::from(*p) - frame.translation;
            let along = d.dot(&axis);
            assert!((along.abs() - height / 2.0).abs() < 1e-12, "point {i}");
            assert!(((d - along * axis).norm() - radius).abs() < 1e-12, "point {i}");
        }
    }

    #[test]
    fn the_default_run_writes_at_least_twelve_frames_per_spin_period() {
        let sim = flagella::config::RunConfig::default()
            .build()
            .unwrap()
            .simulation();
        let fastest = sim.spin.omega(0.0).iter().fold(0.0f64, |m, w| m.max(w.abs()));
        let period = 2.0 * std::f64::consts::PI / fastest;
        assert!(sim.frame_every > 0);
        let per_period = period / (sim.time.dt * sim.frame_every as f64);
        assert!(per_period >= 12.0, "{per_period} frames per spin period");
    }
}

/// `flagella::io::output`
mod output {

    use flagella::io::output::*;

    #[test]
    fn sha256_of_known_input() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn a_directory_holds_one_complete_run() {
        let base = crate::common::fresh_temp_dir("output");
        let dest = base.join("run");
        // First run: two files.
        let out = OutputDir::create(&dest).unwrap();
        std::fs::write(out.path().join("a.csv"), "1").unwrap();
        std::fs::create_dir(out.path().join("sub")).unwrap();
        std::fs::write(out.path().join("sub/b.vtp"), "2").unwrap();
        assert!(!dest.exists(), "nothing in place before the commit");
        let m = out.commit().unwrap();
        assert_eq!(
            m.files.iter().map(|f| f.path.as_str()).collect::<Vec<_>>(),
            ["a.csv", "sub/b.vtp"]
        );
        verify(&dest).unwrap();
        // A failed second run leaves the first untouched; a finished one replaces it whole.
        {
            let failed = OutputDir::create(&dest).unwrap();
            std::fs::write(failed.path().join("c.csv"), "3").unwrap();
        }
        assert!(dest.join("a.csv").exists() && !dest.join("c.csv").exists());
        let again = OutputDir::create(&dest).unwrap();
        std::fs::write(again.path().join("c.csv"), "3").unwrap();
        again.commit().unwrap();
        assert!(
            dest.join("c.csv").exists() && !dest.join("a.csv").exists(),
            "stale file kept"
        );
        // Tampering is detected; foreign directories are refused.
        std::fs::write(dest.join("c.csv"), "33").unwrap();
        assert!(verify(&dest).is_err());
        let foreign = base.join("foreign");
        std::fs::create_dir_all(&foreign).unwrap();
        std::fs::write(foreign.join("thesis.tex"), "x").unwrap();
        assert!(OutputDir::create(&foreign).is_err());
        // A sweep directory has a manifest of its own kind: refused too.
        std::fs::write(foreign.join("thesis.tex"), "x").unwrap();
        std::fs::remove_file(foreign.join("thesis.tex")).unwrap();
        std::fs::write(foreign.join(MANIFEST), "{\"format\": 1, \"name\": \"s\"}").unwrap();
        assert!(OutputDir::create(&foreign).is_err());
        assert_eq!(
            std::fs::read_dir(&base).unwrap().count(),
            2,
            "staging directories left behind"
        );
        std::fs::remove_dir_all(&base).unwrap();
    }
}

/// `flagella::io::table`
mod table {

    use flagella::io::table::*;

    #[test]
    fn csv_round_trips_the_numbers() {
        let mut t = Table::new(vec!["a_s".into(), "b_m".into()]);
        t.push(vec![0.1 + 0.2, -1e-300]);
        t.push(vec![f64::NAN, 3.0]);
        let csv = t.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "a_s,b_m");
        let cells: Vec<f64> = lines[1].split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cells, vec![0.1 + 0.2, -1e-300]);
        assert_eq!(lines[2], ",3e0");
        assert_eq!(t.column("b_m"), Some(vec![-1e-300, 3.0]));
    }

    #[test]
    fn counts_are_written_as_integers() {
        let mut t = Table::new(vec!["time_s".into(), "phase".into()]).with_integer_column("phase");
        t.push(vec![1.0, 1.0]);
        t.push(vec![2.5, 0.0]);
        assert_eq!(t.to_csv(), "time_s,phase\n1e0,1\n2.5e0,0\n");
        #[derive(serde::Serialize)]
        struct Row {
            #[serde(serialize_with = "serialize_count_cell")]
            mode: usize,
            #[serde(serialize_with = "serialize_cell")]
            x_m: f64,
        }
        let row = serde_json::to_value(Row { mode: 3, x_m: 2.0 }).unwrap();
        assert_eq!(row, serde_json::json!({ "mode": "3", "x_m": "2e0" }));
    }
}

/// `flagella::io::vtk::surfaces`
mod surfaces {
    use flagella::io::vtk::PolyLineSet;

    use flagella::io::vtk::*;

    fn sub(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
        [p[0] - q[0], p[1] - q[1], p[2] - q[2]]
    }

    fn cross(p: [f64; 3], q: [f64; 3]) -> [f64; 3] {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    }

    fn dot(p: [f64; 3], q: [f64; 3]) -> f64 {
        p[0] * q[0] + p[1] * q[1] + p[2] * q[2]
    }

    /// The enclosed volume by the divergence theorem (exact for the polyhedron), and
    /// whether every polygon's normal points away from `center`.
    fn volume_and_outward(set: &PolyLineSet, center: [f64; 3]) -> (f64, bool) {
        let mut volume = 0.0;
        let mut outward = true;
        for poly in &set.polys {
            let p0 = set.points[poly[0]];
            let mut normal = [0.0; 3];
            for w in 1..poly.len() - 1 {
                let (p1, p2) = (set.points[poly[w]], set.points[poly[w + 1]]);
                volume += dot(sub(p0, center), cross(sub(p1, center), sub(p2, center))) / 6.0;
                let c = cross(sub(p1, p0), sub(p2, p0));
                normal = [normal[0] + c[0], normal[1] + c[1], normal[2] + c[2]];
            }
            let centroid = poly.iter().fold([0.0; 3], |acc, &i| {
                let p = set.points[i];
                [acc[0] + p[0], acc[1] + p[1], acc[2] + p[2]]
            });
            let centroid = centroid.map(|c| c / poly.len() as f64);
            outward &= dot(normal, sub(centroid, center)) > 0.0;
        }
        (volume, outward)
    }

    /// Every edge of a closed surface is shared by exactly two polygons, in opposite
    /// directions.
    fn is_closed(set: &PolyLineSet) -> bool {
        let mut edges = std::collections::HashMap::new();
        for poly in &set.polys {
            for w in 0..poly.len() {
                let (i, j) = (poly[w], poly[(w + 1) % poly.len()]);
                *edges.entry((i, j)).or_insert(0) += 1;
            }
        }
        edges
            .iter()
            .all(|(&(i, j), &c)| c == 1 && edges.get(&(j, i)) == Some(&1))
    }

    #[test]
    fn the_cylinder_is_closed_outward_and_of_the_right_volume() {
        let (c, r, h, n) = ([1.0, -2.0, 0.5], 0.3, 2.0, 64);
        let cyl = cylinder_surface(c, [1.0, 1.0, 0.0], r, h, n);
        assert_eq!(cyl.name, "head");
        assert!(cyl.lines.is_empty());
        assert_eq!((cyl.points.len(), cyl.polys.len()), (2 * n, n + 2));
        assert!(is_closed(&cyl));
        let (volume, outward) = volume_and_outward(&cyl, c);
        assert!(outward);
        // The inscribed 64-gon prism: (n/2) r^2 sin(2 pi/n) h.
        let exact = 0.5 * n as f64 * r * r * (2.0 * std::f64::consts::PI / n as f64).sin() * h;
        assert!((volume / exact - 1.0).abs() < 1e-12, "{volume} {exact}");
        let a = std::f64::consts::FRAC_1_SQRT_2;
        for (i, p) in cyl.points.iter().enumerate() {
            let d = sub(*p, c);
            let along = d[0] * a + d[1] * a;
            assert!((along - if i < n { -h / 2.0 } else { h / 2.0 }).abs() < 1e-12);
            let across = (dot(d, d) - along * along).sqrt();
            assert!((across - r).abs() < 1e-12);
        }
        let degenerate = cylinder_surface([0.0; 3], [0.0; 3], 1.0, 1.0, 0);
        assert_eq!(degenerate.points.len(), 6);
        assert!(degenerate.validate().is_ok() && is_closed(&degenerate));
    }

    #[test]
    fn the_spheroid_is_closed_outward_and_converges_to_its_volume() {
        let (c, axial, lateral) = ([0.1, 0.2, -0.3], 0.04, 0.025);
        let coarse = spheroid_surface(c, [0.0, 0.0, 2.0], axial, lateral, 6, 12);
        assert_eq!(coarse.points.len(), 2 + 6 * 12);
        assert_eq!(coarse.polys.len(), 7 * 12);
        assert!(is_closed(&coarse) && coarse.validate().is_ok());
        assert_eq!(coarse.points[0], [c[0], c[1], c[2] + axial]);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * axial * lateral * lateral;
        let error = |rings, segments| {
            let s = spheroid_surface(c, [0.0, 1.0, 1.0], axial, lateral, rings, segments);
            let (volume, outward) = volume_and_outward(&s, c);
            assert!(outward);
            (volume / exact - 1.0).abs()
        };
        // An inscribed mesh: below the volume, the error falling as h^2 when refined.
        let (e1, e2) = (error(15, 32), error(31, 64));
        assert!(e1 < 0.02 && e2 < e1 / 3.0, "{e1} {e2}");
    }
}
