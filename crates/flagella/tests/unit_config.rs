//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::config::arrays`
mod arrays {

    #[derive(serde::Deserialize, Debug, PartialEq)]
    struct Keys {
        #[serde(deserialize_with = "flagella::config::arrays::exact")]
        point: [f64; 3],
        #[serde(default, deserialize_with = "flagella::config::arrays::exact_option")]
        rates: Option<[f64; 2]>,
        #[serde(default, deserialize_with = "flagella::config::arrays::exact_rows")]
        rows: Vec<[f64; 2]>,
    }

    #[test]
    fn other_lengths_are_refused_with_their_place() {
        let ok: Keys = toml::from_str("point = [1, 2, 3]\nrows = [[1, 2]]").unwrap();
        assert_eq!(ok.point, [1.0, 2.0, 3.0]);
        assert_eq!((ok.rates, ok.rows), (None, vec![[1.0, 2.0]]));
        for (text, found) in [
            ("point = [1, 2, 3, 4]", "found 4"),
            ("point = [1, 2, 3]\nrates = [1, 2, 3]", "found 3"),
            ("point = [1, 2, 3]\nrows = [[1, 2], [3]]", "found 1"),
        ] {
            let e = toml::from_str::<Keys>(text).unwrap_err();
            assert!(e.message().contains(found) && e.span().is_some(), "{text}: {e}");
        }
    }
}

/// `flagella::config::locate`
mod locate {

    use flagella::config::*;

    #[test]
    fn finds_nested_and_array_fields() {
        let src = "model = \"rss\"\n[fluid]\nviscosity = -1.0\n[[filament]]\nshape = \"rod\"\n[[filament]]\nshape = \"helix\"\npitch = 0.0\n";
        let loc = field_location(src, "fluid.viscosity").unwrap();
        assert_eq!((loc.line, loc.column), (3, 13));
        let loc = field_location(src, "filament[1].pitch").unwrap();
        assert_eq!(loc.line, 8);
        // An absent key points at its parent.
        let loc = field_location(src, "filament[1].helix_radius").unwrap();
        assert_eq!(loc.line, 6);
    }

    #[test]
    fn finds_the_field_at_a_place() {
        let src = "model = \"rss\"\n[fluid]\nviscosty = 1.0\n[[filament]]\nshape = \"rod\"\n[[filament]]\npitch = 0.0\n";
        assert_eq!(field_at(src, 1, 1).as_deref(), Some("model"));
        assert_eq!(field_at(src, 3, 1).as_deref(), Some("fluid.viscosty"));
        assert_eq!(field_at(src, 3, 12).as_deref(), Some("fluid.viscosty"));
        assert_eq!(field_at(src, 7, 1).as_deref(), Some("filament[1].pitch"));
        assert_eq!(field_at(src, 40, 1), None);
    }
}

/// `flagella::config::robot`
mod robot {

    use flagella::body::{Head, Motor};

    use flagella::Result;

    use flagella::body::HeadShape;
    use flagella::config::robot::*;

    fn head(text: &str) -> Result<Head> {
        toml::from_str::<HeadConfig>(text).unwrap().head()
    }

    #[test]
    fn head_keys_belong_to_their_shape() {
        let cylinder = head("").unwrap();
        assert_eq!(cylinder, Head::paper());
        let sphere = head("shape = \"sphere\"\nradius = 0.02\nmass = 0.05").unwrap();
        assert_eq!(sphere.shape, HeadShape::Sphere { radius: 0.02 });
        assert_eq!((sphere.c_t, sphere.c_r), (1.0, 1.0));
        let e = head("shape = \"sphere\"\nradius = 0.02\nheight = 0.04").unwrap_err();
        assert_eq!(e.field(), Some("head.height"));
        let e = head("shape = \"sphere\"").unwrap_err();
        assert_eq!(e.field(), Some("head.radius"));
        let e = head("shape = \"spheroid\"\nsemi_major = 0.02\nsemi_minor = 0.03").unwrap_err();
        assert_eq!(e.field(), Some("head.semi_minor"));
    }

    #[test]
    fn flagellum_tables_and_the_shorthand_exclude_each_other() {
        let table = FlagellumConfig::at([0.0, 0.0, 0.0215], 10.0);
        let r = robot(&HeadConfig::default(), None, None, std::slice::from_ref(&table)).unwrap();
        assert_eq!(r.count(), 1);
        assert_eq!(r.flagella[0].motor, Motor::Constant(10.0));
        let e = robot(
            &HeadConfig::default(),
            Some(&FlagellaConfig::default()),
            None,
            std::slice::from_ref(&table),
        )
        .unwrap_err();
        assert_eq!(e.field(), Some("flagella"));
        let mut missing = table.clone();
        missing.position = None;
        let e = robot(&HeadConfig::default(), None, None, &[missing]).unwrap_err();
        assert_eq!(e.field(), Some("flagellum[0].position"));
        let mut both = table;
        both.table_time = Some(vec![0.0]);
        let e = robot(&HeadConfig::default(), None, None, &[both]).unwrap_err();
        assert_eq!(e.field(), Some("flagellum[0].omega"));
    }
}

/// `flagella::config::control`
mod control {

    use flagella::FlagellaError;

    use flagella::config::*;

    #[test]
    fn control_section_parses_and_names_fields() {
        let c = ControlConfig::from_toml("[control]\ncontroller = \"lqr\"\nkp = -1.0\n").unwrap();
        assert_eq!(c.build().unwrap_err().field(), Some("control.kp"));
        let c =
            ControlConfig::from_toml("[time]\ndt = 0.01\n[control]\nreference = [[0.0, 0.1], [5.0, 0.05]]\n")
                .unwrap();
        let p = c.build().unwrap();
        assert_eq!(p.run.time.duration, 5.0);
        assert!(ControlConfig::from_toml("[control]\nbogus = 1\n").is_err());
        // Type errors inside and outside [control] keep their line (defect: the key was lost).
        for (text, line) in [
            ("[head]\nmass = 0.1\n[control]\nkp = \"heavy\"\n", 4),
            ("[control]\nkp = 1.0\n[head]\nmass = \"heavy\"\n", 4),
        ] {
            match ControlConfig::from_toml(text) {
                Err(FlagellaError::Config(flagella::error::ConfigError::Parse {
                    line: l, message, ..
                })) => {
                    assert_eq!(l, Some(line), "{message}");
                    assert!(message.contains("heavy"), "{message}");
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(ControlConfig::from_toml("[bogus]\n").is_err());
        // No [control]: an error naming the section (defect: a PID ran silently).
        let e = ControlConfig::from_toml("[head]\nmass = 0.1\n").unwrap_err();
        assert_eq!(e.field(), Some("control"), "{e}");
        assert!(e.to_string().contains("flagella run"), "{e}");
        assert!(ControlConfig::from_toml("[control]\n").is_ok());
        // The file written records the duration that ran (defect: 15 s recorded, 28 s run).
        let default = ControlConfig::default();
        let problem = default.build().unwrap();
        let used = ControlConfig::from_toml(&default.used_toml(&problem).unwrap()).unwrap();
        assert!(problem.run.time.duration > 15.0, "{}", problem.run.time.duration);
        assert_eq!(used.run.time.duration, problem.run.time.duration);
        assert_eq!(used.build().unwrap().run.time.duration, problem.run.time.duration);
        let text = ControlConfig::default().to_toml_string().unwrap();
        assert_eq!(
            ControlConfig::from_toml(&text).unwrap().control,
            ControlSection::default()
        );
    }
}
