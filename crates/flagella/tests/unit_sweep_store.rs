//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::studies::sweep::merge`
mod merge {

    use flagella::studies::sweep::evaluate::PointResult;

    use flagella::studies::sweep::merge::*;
    use flagella::studies::sweep::plan::SweepPlan;
    use flagella::studies::sweep::store::{point_path, prepare_directory, write_point};

    #[test]
    fn csv_fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("thrust_1_N"), "thrust_1_N");
        assert_eq!(csv_field(""), "");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(csv_field("cr\r"), "\"cr\r\"");
        assert_eq!(csv_field("it's; fine"), "it's; fine");
    }

    #[test]
    fn merge_writes_sorted_rows_and_a_summary_with_fixed_bytes() {
        let dir = crate::common::fresh_temp_dir("sweep-merge");
        let plan = SweepPlan::from_toml(
            "name = \"golden\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 1.0, 3.0]\n",
        )
        .unwrap();
        prepare_directory(&dir, &plan).unwrap();
        let result = |index: usize, outputs: &[(&str, f64)], error: Option<&str>| PointResult {
            index,
            coordinates: plan.point(index).coordinates,
            outputs: outputs.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            error: error.map(str::to_string),
        };
        // Written out of order; an output first seen at point 2 comes last.
        write_point(
            &dir,
            &plan,
            &result(2, &[("b", 0.5), ("a_N", -2.0), ("late", 7.0)], None),
        )
        .unwrap();
        write_point(&dir, &plan, &result(1, &[], Some("bad, \"very\" bad"))).unwrap();
        let e = merge(&dir, None).unwrap_err().to_string();
        assert!(
            e.ends_with(
                "1 of 3 points are missing, unreadable or corrupt (checksum) (first: 0); run the missing shards \
                 (`flagella sweep` resumes) before merging"
            ),
            "{e}"
        );
        write_point(&dir, &plan, &result(0, &[("a_N", 1.0), ("b", f64::NAN)], None)).unwrap();

        let report = merge(&dir, None).unwrap();
        assert_eq!(
            report,
            MergeReport {
                points: 3,
                errors: 1,
                csv: dir.join("results.csv"),
                json: dir.join("results.json"),
            }
        );
        let csv = std::fs::read_to_string(&report.csv).unwrap();
        assert_eq!(
            csv,
            "index,head.mass,a_N,b,late,error\n\
             0,2.5e-1,1e0,NaN,,\n\
             1,1e0,,,,\"bad, \"\"very\"\" bad\"\n\
             2,3e0,-2e0,5e-1,7e0,\n"
        );
        let json = std::fs::read_to_string(&report.json).unwrap();
        let expected = r#"{
  "format": 1,
  "name": "golden",
  "quantity": "loads",
  "hash": "HASH",
  "points": 3,
  "errors": 1,
  "axes": [
    {
      "key": "head.mass",
      "values": [
        0.25,
        1.0,
        3.0
      ]
    }
  ],
  "columns": [
    "index",
    "head.mass",
    "a_N",
    "b",
    "late",
    "error"
  ],
  "failed": [
    {
      "index": 1,
      "error": "bad, \"very\" bad"
    }
  ]
}
"#
        .replace("HASH", plan.hash());
        assert_eq!(json, expected);

        // Elsewhere: the directory is created, same bytes; never into the points.
        let out = dir.join("elsewhere/deeper");
        let moved = merge(&dir, Some(&out)).unwrap();
        assert_eq!(moved.json, out.join("results.json"));
        assert_eq!(std::fs::read_to_string(out.join("results.csv")).unwrap(), csv);
        let e = merge(&dir, Some(&dir.join("points"))).unwrap_err().to_string();
        assert!(e.contains("points directory"), "{e}");
        assert_eq!(std::fs::read_to_string(&moved.json).unwrap(), json);

        // read_results: in index order, as written.
        let (manifest, results) = read_results(&dir).unwrap();
        assert_eq!(manifest.points, 3);
        let indices: Vec<usize> = results.iter().map(|r| r.index).collect();
        assert_eq!(indices, [0, 1, 2]);
        assert_eq!(
            results[2],
            result(2, &[("b", 0.5), ("a_N", -2.0), ("late", 7.0)], None)
        );
        std::fs::remove_file(point_path(&dir, 2)).unwrap();
        std::fs::write(point_path(&dir, 0), "{").unwrap();
        let e = read_results(&dir).unwrap_err().to_string();
        assert!(
            e.contains("2 of 3 points are missing, unreadable or corrupt (checksum) (first: 0, 2);"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

/// `flagella::studies::sweep::shard`
mod shard {
    use flagella::studies::sweep::shard::*;
    use flagella::FlagellaError;

    fn vars(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let pairs: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |name| pairs.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
    }

    const ID: &str = "SLURM_ARRAY_TASK_ID";
    const COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
    const MIN: &str = "SLURM_ARRAY_TASK_MIN";
    const MAX: &str = "SLURM_ARRAY_TASK_MAX";

    #[test]
    fn parse_accepts_i_over_k_with_spaces_and_refuses_the_rest() {
        assert_eq!(Shard::parse("0/1").unwrap(), Shard::ALL);
        assert_eq!(Shard::parse(" 2 / 5 ").unwrap(), Shard { index: 2, count: 5 });
        assert_eq!(Shard::parse("7/8").unwrap(), Shard { index: 7, count: 8 });
        let syntax = |text: &str| {
            FlagellaError::invalid(
                "shard",
                format!("\"{text}\""),
                "I/K with 0 <= I < K (0-based), e.g. 3/8",
            )
        };
        for text in ["", "3", "3/", "/8", "a/8", "3/b", "-1/8", "1/2/3", "3.0/8", "3 8"] {
            assert_eq!(Shard::parse(text).unwrap_err(), syntax(text), "{text:?}");
        }
        // Well-formed but out of range: the range message, with the numbers as read.
        let range = |text: &str| FlagellaError::invalid("shard", text, "I/K with 0 <= I < K (0-based)");
        assert_eq!(Shard::parse("8/8").unwrap_err(), range("8/8"));
        assert_eq!(Shard::parse("0/0").unwrap_err(), range("0/0"));
        assert_eq!(Shard::parse(" 09 / 4").unwrap_err(), range("9/4"));
    }

    #[test]
    fn shards_partition_the_points_and_display_as_i_over_k() {
        let shards: Vec<Shard> = (0..3).map(|i| Shard::new(i, 3).unwrap()).collect();
        for index in 0..10 {
            let owners: Vec<usize> = shards
                .iter()
                .filter(|s| s.contains(index))
                .map(|s| s.index)
                .collect();
            assert_eq!(owners, vec![index % 3]);
        }
        assert!((0..10).all(|i| Shard::ALL.contains(i)));
        assert_eq!(Shard::default(), Shard::ALL);
        assert_eq!(shards[2].to_string(), "2/3");
        assert_eq!(Shard::parse(&shards[1].to_string()).unwrap(), shards[1]);
    }

    #[test]
    fn slurm_id_with_count() {
        assert_eq!(Shard::from_vars(&vars(&[])).unwrap(), None);
        // Empty or blank variables count as unset.
        assert_eq!(Shard::from_vars(&vars(&[(ID, " "), (COUNT, "4")])).unwrap(), None);
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "0"), (COUNT, "1")])).unwrap(),
            Some(Shard::ALL)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, " 3 "), (COUNT, "4\n")])).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "4"), (COUNT, "4")])).unwrap_err(),
            FlagellaError::invalid("shard", "4/4", "I/K with 0 <= I < K (0-based)")
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (COUNT, "")])).unwrap_err(),
            FlagellaError::invalid(
                ID,
                2,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "x"), (COUNT, "4")])).unwrap_err(),
            FlagellaError::invalid(ID, "\"x\"", "a non-negative integer")
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "1"), (COUNT, "-4")])).unwrap_err(),
            FlagellaError::invalid(COUNT, "\"-4\"", "a non-negative integer")
        );
    }

    #[test]
    fn slurm_id_with_min_and_max() {
        // K = MAX - MIN + 1, I = ID - MIN; a consistent COUNT is accepted.
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "10"), (MIN, "10"), (MAX, "13")])).unwrap(),
            Some(Shard { index: 0, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "13"), (MIN, "10"), (MAX, "13"), (COUNT, "4")])).unwrap(),
            Some(Shard { index: 3, count: 4 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "7"), (MIN, "7"), (MAX, "7")])).unwrap(),
            Some(Shard::ALL)
        );
        // A COUNT that disagrees: the array has gaps (e.g. --array=1,3,5).
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "3"), (MIN, "1"), (MAX, "5"), (COUNT, "3")])).unwrap_err(),
            FlagellaError::invalid(
                COUNT,
                3,
                "the array 1..=5 is not contiguous: give --shard I/K explicitly \
                 (shards need ids 0..K or MIN..=MAX without gaps)",
            )
        );
        let outside = |id: usize, min: usize, max: usize| {
            FlagellaError::invalid(
                ID,
                id,
                format!("must lie in SLURM_ARRAY_TASK_MIN..=MAX = {min}..={max}"),
            )
        };
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "9"), (MIN, "10"), (MAX, "13")])).unwrap_err(),
            outside(9, 10, 13)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "14"), (MIN, "10"), (MAX, "13")])).unwrap_err(),
            outside(14, 10, 13)
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "5"), (MIN, "6"), (MAX, "4")])).unwrap_err(),
            outside(5, 6, 4)
        );
        // MIN or MAX alone is ignored: COUNT decides.
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MIN, "1"), (COUNT, "3")])).unwrap(),
            Some(Shard { index: 2, count: 3 })
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MAX, "9")])).unwrap_err(),
            FlagellaError::invalid(
                ID,
                2,
                "set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MIN/MAX: give --shard I/K",
            )
        );
        assert_eq!(
            Shard::from_vars(&vars(&[(ID, "2"), (MIN, "0"), (MAX, "z")])).unwrap_err(),
            FlagellaError::invalid(MAX, "\"z\"", "a non-negative integer")
        );
    }
}

/// `flagella::studies::sweep::store`
mod store {

    use flagella::studies::sweep::evaluate::PointResult;
    use flagella::studies::sweep::plan::SweepPlan;

    use flagella::FlagellaError;

    use flagella::studies::sweep::store::*;
    use std::path::{Path, PathBuf};

    fn fresh(name: &str) -> PathBuf {
        crate::common::fresh_temp_dir(&format!("sweep-store-{name}"))
    }

    fn plan(values: &str) -> SweepPlan {
        SweepPlan::from_toml(&format!(
            "name = \"golden\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [{values}]\n"
        ))
        .unwrap()
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn numbers_are_written_in_shortest_exponent_form_and_read_back_exactly() {
        let cases = [
            (0.0, "0e0"),
            (-0.0, "-0e0"),
            (1.0, "1e0"),
            (0.25, "2.5e-1"),
            (1234.5, "1.2345e3"),
            (-1.5e-300, "-1.5e-300"),
            (0.1, "1e-1"),
            (1.0 / 3.0, "3.333333333333333e-1"),
            (f64::MAX, "1.7976931348623157e308"),
            (5e-324, "5e-324"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ];
        for (v, text) in cases {
            assert_eq!(format_number(v), text);
            let back = parse_number(text).unwrap();
            assert!(
                back.to_bits() == v.to_bits() || (v.is_nan() && back.is_nan()),
                "{text}"
            );
        }
        assert_eq!(parse_number("1e"), None);
        assert_eq!(parse_number(""), None);
    }

    #[test]
    fn point_files_have_a_fixed_layout_and_round_trip() {
        let dir = fresh("point");
        let plan = plan("0.25, 1.0");
        prepare_directory(&dir, &plan).unwrap();
        let result = PointResult {
            index: 1,
            coordinates: vec![1.0],
            outputs: vec![("thrust_1_N".into(), 1.5e-3), ("condition".into(), f64::INFINITY)],
            error: Some("partial".into()),
        };
        write_point(&dir, &plan, &result).unwrap();
        assert_eq!(point_path(&dir, 1), dir.join("points").join("point_000001.json"));
        let text = std::fs::read_to_string(point_path(&dir, 1)).unwrap();
        let expected = r#"{
  "format": 1,
  "hash": "HASH",
  "index": 1,
  "coordinates": [
    [
      "head.mass",
      "1e0"
    ]
  ],
  "outputs": [
    [
      "thrust_1_N",
      "1.5e-3"
    ],
    [
      "condition",
      "inf"
    ]
  ],
  "error": "partial",
  "checksum": "CHECKSUM"
}
"#
        .replace("HASH", plan.hash());
        // The checksum is the SHA-256 of the same text without its line (computed
        // independently: Python's hashlib gives 92d31e7d... for the plan hash 462d914234486d50).
        let body = expected.replace(",\n  \"checksum\": \"CHECKSUM\"", "");
        let expected = expected.replace("CHECKSUM", &flagella::io::output::sha256_hex(body.as_bytes()));
        assert_eq!(plan.hash(), "462d914234486d50");
        assert!(expected.contains("92d31e7da450a250845404e82b5e7bc1bc82748ccd594496da3612ae48201482"));
        assert_eq!(text, expected);
        assert_eq!(names(&dir.join("points")), ["point_000001.json"]);
        assert_eq!(read_point(&dir, plan.hash(), 1), Some(result));

        // Missing, another sweep's, misplaced, truncated or unparseable files are not results.
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        assert_eq!(read_point(&dir, "0123456789abcdef", 1), None);
        std::fs::copy(point_path(&dir, 1), point_path(&dir, 0)).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        std::fs::write(point_path(&dir, 0), &text[..text.len() / 2]).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 0), None);
        // The checksum covers every field: a moved file, a changed digit or a file without
        // its checksum is not a finished point (resume recomputes it, merge refuses).
        let moved = text.replace("\"index\": 1", "\"index\": 0");
        assert!(read_point_text(&dir, plan.hash(), &moved).is_none());
        let digit = text.replace("\"1.5e-3\"", "\"1.6e-3\"");
        std::fs::write(point_path(&dir, 1), &digit).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 1), None);
        std::fs::write(point_path(&dir, 1), &body).unwrap();
        assert_eq!(read_point(&dir, plan.hash(), 1), None);
        std::fs::write(point_path(&dir, 1), &text).unwrap();
        assert!(read_point(&dir, plan.hash(), 1).is_some());
        let version = text
            .replace("\"index\": 1", "\"index\": 0")
            .replace("\"format\": 1", "\"format\": 2");
        assert!(read_point_text(&dir, plan.hash(), &version).is_none());
        let extra = text
            .replace("\"index\": 1", "\"index\": 0")
            .replace("\"error\"", "\"extra\": 1,\n  \"error\"");
        assert!(read_point_text(&dir, plan.hash(), &extra).is_none());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// `text` as the file of point 0, read back.
    fn read_point_text(dir: &Path, hash: &str, text: &str) -> Option<PointResult> {
        std::fs::write(point_path(dir, 0), text).unwrap();
        read_point(dir, hash, 0)
    }

    #[test]
    fn the_manifest_has_a_fixed_layout_and_guards_the_directory() {
        let dir = fresh("manifest");
        let plan = plan("0.25, 1.0");
        prepare_directory(&dir, &plan).unwrap();
        assert_eq!(names(&dir), ["manifest.json", "points"]);
        let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
        let expected = r#"{
  "format": 1,
  "name": "golden",
  "quantity": "loads",
  "hash": "HASH",
  "points": 2,
  "axes": [
    {
      "key": "head.mass",
      "values": [
        "2.5e-1",
        "1e0"
      ]
    }
  ],
  "canonical": CANONICAL
}
"#
        .replace("HASH", plan.hash())
        .replace("CANONICAL", &serde_json::to_string(plan.canonical()).unwrap());
        assert_eq!(text, expected);
        let manifest = Manifest::read(&dir).unwrap();
        assert_eq!(manifest, Manifest::of(&plan));
        assert_eq!(manifest.point(0), [0.25]);
        assert_eq!(manifest.point(1), [1.0]);

        // The same sweep again: accepted, the manifest untouched.
        prepare_directory(&dir, &plan).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("manifest.json")).unwrap(), text);
        // Another sweep: refused, naming both hashes.
        let other =
            SweepPlan::from_toml("name = \"other\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 1.0]\n")
                .unwrap();
        assert_eq!(
            prepare_directory(&dir, &other).unwrap_err(),
            FlagellaError::io_message(
                &dir,
                format!(
                    "holds a different sweep (`golden`, hash {}) than this sweep file (`other`, hash {}): \
                     refusing to resume; use another output directory or delete this one",
                    plan.hash(),
                    other.hash()
                )
            )
        );
        std::fs::write(dir.join("manifest.json"), "{}").unwrap();
        let e = prepare_directory(&dir, &plan).unwrap_err().to_string();
        assert!(e.contains("not a sweep manifest"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
