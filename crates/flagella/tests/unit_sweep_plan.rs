//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::studies::sweep::axes`
mod axes {
    use flagella::studies::sweep::config::{AxisConfig, Spacing};
    use flagella::FlagellaError;

    use flagella::studies::sweep::axes::*;

    fn axis(values: Option<Vec<f64>>, range: Option<(f64, f64, usize)>, spacing: Spacing) -> AxisConfig {
        AxisConfig {
            key: "head.mass".into(),
            values,
            start: range.map(|r| r.0),
            stop: range.map(|r| r.1),
            count: range.map(|r| r.2),
            spacing,
        }
    }

    #[test]
    fn generated_axes_hit_their_endpoints_exactly() {
        let linear = |a, b, n| generate(&axis(None, Some((a, b, n)), Spacing::Linear), 0).unwrap();
        assert_eq!(linear(0.0, 1.0, 5), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(linear(2.0, -2.0, 3), [2.0, 0.0, -2.0]);
        assert_eq!(linear(0.1, 0.7, 2), [0.1, 0.7]);
        // One value: the start (the stop is not used).
        assert_eq!(linear(0.3, 0.9, 1), [0.3]);
        let log = generate(&axis(None, Some((1.0, 100.0, 3)), Spacing::Log), 0).unwrap();
        assert_eq!((log.len(), log[0], log[2]), (3, 1.0, 100.0));
        assert!((log[1] - 10.0).abs() < 1e-13, "{log:?}");
        let log = generate(&axis(None, Some((0.02, 0.2, 4)), Spacing::Log), 0).unwrap();
        assert_eq!((log[0], log[3]), (0.02, 0.2));
        for (x, e) in log
            .iter()
            .zip([0.02, 0.02 * 10f64.powf(1.0 / 3.0), 0.02 * 10f64.powf(2.0 / 3.0)])
        {
            assert!((x / e - 1.0).abs() < 1e-14, "{log:?}");
        }
        // Explicit values are kept as given, in order (the spacing does not apply to them).
        let values = generate(&axis(Some(vec![3.0, 1.0, 2.0]), None, Spacing::Log), 0).unwrap();
        assert_eq!(values, [3.0, 1.0, 2.0]);
    }

    #[test]
    fn malformed_axes_are_refused_by_field() {
        let err = |a: AxisConfig, n: usize| generate(&a, n).unwrap_err();
        let either = "give either `values = [...]` or all of `start`, `stop` and `count`";
        assert_eq!(
            err(axis(Some(vec![]), None, Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].values", "[]", "give at least one value")
        );
        let mut mixed = axis(Some(vec![1.0]), Some((0.0, 1.0, 2)), Spacing::Linear);
        assert_eq!(
            err(mixed.clone(), 3),
            FlagellaError::invalid("axis[3].values", "axis `head.mass`", either)
        );
        mixed.values = None;
        mixed.count = None;
        assert_eq!(
            err(mixed, 1),
            FlagellaError::invalid("axis[1].values", "axis `head.mass`", either)
        );
        assert_eq!(
            err(axis(None, Some((0.0, 1.0, 0)), Spacing::Linear), 2),
            FlagellaError::invalid("axis[2].count", 0, "must be at least 1")
        );
        assert_eq!(
            err(axis(None, Some((f64::NAN, 1.0, 2)), Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].start", f64::NAN, "must be a finite number")
        );
        assert_eq!(
            err(axis(None, Some((0.0, f64::INFINITY, 2)), Spacing::Linear), 0),
            FlagellaError::invalid("axis[0].stop", f64::INFINITY, "must be a finite number")
        );
        assert_eq!(
            err(axis(Some(vec![1.0, f64::NEG_INFINITY]), None, Spacing::Linear), 4),
            FlagellaError::invalid("axis[4].values[1]", f64::NEG_INFINITY, "must be a finite number")
        );
        let log = "log spacing needs start > 0 and stop > 0";
        assert_eq!(
            err(axis(None, Some((0.0, 1.0, 2)), Spacing::Log), 0),
            FlagellaError::invalid("axis[0].start", 0.0, log)
        );
        // A bad stop is reported under `start` (with the start's value).
        assert_eq!(
            err(axis(None, Some((1.0, -1.0, 2)), Spacing::Log), 0),
            FlagellaError::invalid("axis[0].start", 1.0, log)
        );
    }
}

/// `flagella::studies::sweep::config`
mod config {
    use flagella::config::RunConfig;

    use flagella::studies::sweep::config::*;

    #[test]
    fn defaults_and_names() {
        let c = SweepConfig::from_toml("name = \"a\"\n[[axis]]\nkey = \"omega\"\nvalues = [1.0]\n").unwrap();
        assert_eq!(
            c,
            SweepConfig {
                name: "a".into(),
                quantity: Quantity::Loads,
                phase_samples: 16,
                base: RunConfig::default(),
                axis: vec![AxisConfig {
                    key: "omega".into(),
                    values: Some(vec![1.0]),
                    start: None,
                    stop: None,
                    count: None,
                    spacing: Spacing::Linear,
                }],
            }
        );
        for (q, name) in [
            (Quantity::Loads, "loads"),
            (Quantity::Pivot, "pivot"),
            (Quantity::Steady, "steady"),
        ] {
            assert_eq!(q.name(), name);
            let c = SweepConfig::from_toml(&format!("name = \"a\"\nquantity = \"{name}\"\n")).unwrap();
            assert_eq!(c.quantity, q);
        }
        let c = SweepConfig::from_toml(
            "name = \"a\"\n[[axis]]\nkey = \"omega\"\nstart = 1\nstop = 10\ncount = 2\nspacing = \"log\"\n",
        )
        .unwrap();
        assert_eq!(
            (
                c.axis[0].start,
                c.axis[0].stop,
                c.axis[0].count,
                c.axis[0].spacing
            ),
            (Some(1.0), Some(10.0), Some(2), Spacing::Log)
        );
    }

    #[test]
    fn unknown_words_and_fields_are_refused() {
        let err = |toml: &str| SweepConfig::from_toml(toml).unwrap_err().to_string();
        for (toml, word) in [
            ("name = \"a\"\nquantity = \"free\"\n", "free"),
            ("name = \"a\"\n[[axis]]\nkey = \"omega\"\nstep = 1.0\n", "step"),
            (
                "name = \"a\"\n[[axis]]\nkey = \"omega\"\nvalues = [1.0]\nspacing = \"geometric\"\n",
                "geometric",
            ),
            ("name = \"a\"\n[base.head]\nmas = 1.0\n", "mas"),
            ("quantity = \"loads\"\n", "name"),
        ] {
            let e = err(toml);
            assert!(e.contains(word), "{toml:?}: {e}");
        }
    }
}

/// `flagella::studies::sweep::keys`
mod keys {
    use flagella::config::RunConfig;
    use flagella::studies::sweep::keys::*;
    use flagella::FlagellaError;

    fn key(k: &str) -> Step {
        Step::Key(k.to_string())
    }

    #[test]
    fn parse_path_splits_keys_and_indices() {
        assert_eq!(
            parse_path("flagella.pitch").unwrap(),
            vec![key("flagella"), key("pitch")]
        );
        assert_eq!(
            parse_path("spin.omega[1]").unwrap(),
            vec![key("spin"), key("omega"), Step::Index(1)]
        );
        assert_eq!(
            parse_path("flagellum[2].position[0]").unwrap(),
            vec![key("flagellum"), Step::Index(2), key("position"), Step::Index(0)]
        );
        assert_eq!(
            parse_path("a_1[0][12]").unwrap(),
            vec![key("a_1"), Step::Index(0), Step::Index(12)]
        );
        assert_eq!(parse_path("head").unwrap(), vec![key("head")]);
    }

    #[test]
    fn parse_path_refuses_malformed_keys_saying_why() {
        let bad = |k: &str, why: &str| FlagellaError::invalid("axis.key", format!("\"{k}\""), why);
        let name = "a dotted key of the run configuration, e.g. `flagella.pitch` or `spin.omega[0]`";
        let index = "array indices are non-negative integers, e.g. `spin.omega[1]`";
        let cases = [
            ("", name),
            ("flagella.", name),
            (".pitch", name),
            ("flagella..pitch", name),
            ("[0]", name),
            ("spin.[0]", name),
            ("head-mass", name),
            ("head.mass]", name),
            ("head mass", name),
            ("spin.omega[1", "unclosed `[` in an array index"),
            ("spin.omega[0][", "unclosed `[` in an array index"),
            ("spin.omega[]", index),
            ("spin.omega[-1]", index),
            ("spin.omega[x]", index),
            ("spin.omega[ 1]", index),
            // The key is split at every `.` first, also inside brackets.
            ("spin.omega[1.5]", "unclosed `[` in an array index"),
            ("spin.omega[0]x", "unexpected text after an array index"),
            ("spin.omega[0]]", "unexpected text after an array index"),
        ];
        for (k, why) in cases {
            assert_eq!(parse_path(k).unwrap_err(), bad(k, why), "{k:?}");
        }
    }

    #[test]
    fn set_plain_key_names_the_failing_part_of_the_key() {
        let base = RunConfig::default();
        let c = set_plain_key(&base, "spin.omega[1]", -3.0).unwrap();
        assert_eq!(c.spin.as_ref().unwrap().omega, Some([20.94, -3.0]));
        let cases = [
            ("spin.omega[2]", "index out of range (the array has 2 entries)"),
            // The message names the key up to the step that failed, that step included.
            ("spin.omega[0].x", "`spin.omega[0].x` is not a table"),
            ("head.mass[0]", "`head.mass[0]` is not an array"),
            ("bogus.x", "unknown section `bogus` of the run configuration"),
        ];
        for (k, why) in cases {
            assert_eq!(
                set_plain_key(&base, k, 1.0).unwrap_err(),
                FlagellaError::invalid(k, 1.0, why),
                "{k}"
            );
        }
    }

    #[test]
    fn normalised_keys_parse_their_names_and_the_omega_alias_only() {
        let all = [
            NormalisedKey::LambdaOverL,
            NormalisedKey::ROverLambda,
            NormalisedKey::DOverR,
            NormalisedKey::LOverR,
            NormalisedKey::Omega,
        ];
        let names: Vec<&str> = all.iter().map(|k| k.name()).collect();
        assert_eq!(
            names,
            ["lambda_over_l", "R_over_lambda", "d_over_R", "l_over_R", "omega"]
        );
        for k in all {
            assert_eq!(NormalisedKey::parse(k.name()), Some(k));
        }
        assert_eq!(
            NormalisedKey::parse("spin.omega_magnitude"),
            Some(NormalisedKey::Omega)
        );
        for other in [
            "r_over_lambda",
            "Omega",
            "d_over_r",
            "spin.omega",
            "lambda_over_l ",
        ] {
            assert_eq!(NormalisedKey::parse(other), None, "{other}");
        }
    }

    #[test]
    fn overwritten_lists_the_plain_keys_each_combination_sets() {
        use NormalisedKey::*;
        let cases: [(&[NormalisedKey], &[&str]); 8] = [
            (&[], &[]),
            (&[ROverLambda], &["flagella.pitch", "flagellum[*].pitch"]),
            (
                &[LambdaOverL],
                &["flagella.axial_length", "flagellum[*].axial_length"],
            ),
            (&[LOverR], &["flagella.axial_length", "flagellum[*].axial_length"]),
            (
                &[LambdaOverL, LOverR],
                &[
                    "flagella.pitch",
                    "flagellum[*].pitch",
                    "flagella.axial_length",
                    "flagellum[*].axial_length",
                ],
            ),
            (
                &[ROverLambda, LambdaOverL],
                &[
                    "flagella.pitch",
                    "flagellum[*].pitch",
                    "flagella.axial_length",
                    "flagellum[*].axial_length",
                ],
            ),
            (&[DOverR], &["flagella.spacing"]),
            (
                &[Omega, DOverR],
                &["flagella.spacing", "spin.omega", "flagellum[*].omega"],
            ),
        ];
        for (keys, expected) in cases {
            assert_eq!(overwritten(keys), expected, "{keys:?}");
        }
        assert_eq!(index_pattern("flagellum[12].pitch"), "flagellum[*].pitch");
        assert_eq!(index_pattern("flagellum[x].pitch"), "flagellum[x].pitch");
        assert_eq!(index_pattern("head.mass"), "head.mass");
    }

    #[test]
    fn apply_normalised_refuses_out_of_range_values_and_three_ratios() {
        let mut c = RunConfig::default();
        let positive = "must be a finite number > 0";
        let cases = [
            (NormalisedKey::ROverLambda, 0.0, positive),
            (NormalisedKey::LOverR, -2.0, positive),
            (NormalisedKey::DOverR, f64::NAN, positive),
            (NormalisedKey::LambdaOverL, f64::INFINITY, positive),
            (NormalisedKey::Omega, -1.0, "must be a finite number >= 0"),
        ];
        for (k, v, why) in cases {
            assert_eq!(
                apply_normalised(&mut c, &[(k, v)]).unwrap_err(),
                FlagellaError::invalid(k.name(), v, why),
                "{k:?} = {v}"
            );
        }
        assert_eq!(c, RunConfig::default(), "a refused value leaves the config alone");
        let three = [
            (NormalisedKey::LambdaOverL, 0.5),
            (NormalisedKey::ROverLambda, 0.2),
            (NormalisedKey::LOverR, 10.0),
        ];
        assert_eq!(
            apply_normalised(&mut c, &three).unwrap_err(),
            FlagellaError::invalid(
                "lambda_over_l",
                "with R_over_lambda and l_over_R",
                "at most two of lambda_over_l, R_over_lambda, l_over_R (R is fixed)",
            )
        );
        // A zero rate is allowed and keeps the sign pattern of the base (counter-rotation).
        apply_normalised(&mut c, &[(NormalisedKey::Omega, 0.0)]).unwrap();
        let omega = c.spin.as_ref().unwrap().omega.unwrap();
        assert_eq!(omega, [0.0, 0.0]);
        assert!(omega[0].is_sign_positive() && omega[1].is_sign_negative());
    }
}

/// `flagella::studies::sweep::plan`
mod plan {

    use flagella::config::RunConfig;
    use flagella::FlagellaError;

    use flagella::studies::sweep::plan::*;

    #[test]
    fn fnv1a_matches_the_reference_vectors() {
        assert_eq!(fnv1a_hex(b""), "cbf29ce484222325");
        assert_eq!(fnv1a_hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(fnv1a_hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn equivalent_axes_give_the_same_canonical_description_and_hash() {
        let explicit = SweepPlan::from_toml(
            "name = \"same\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 0.5, 0.75]\n",
        )
        .unwrap();
        let generated = SweepPlan::from_toml(
            "name = \"same\"\n[[axis]]\nkey = \"head.mass\"\nstart = 0.25\nstop = 0.75\ncount = 3\n",
        )
        .unwrap();
        assert_eq!(explicit.canonical(), generated.canonical());
        assert_eq!(explicit.hash(), generated.hash());
        assert_eq!(explicit.hash(), fnv1a_hex(explicit.canonical().as_bytes()));
        assert!(
            explicit
                .canonical()
                .starts_with("format = 1\nname = \"same\"\nquantity = \"loads\"\nphase_samples = 16\n"),
            "{}",
            explicit.canonical()
        );
        let renamed = SweepPlan::from_toml(
            "name = \"other\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.25, 0.5, 0.75]\n",
        )
        .unwrap();
        assert_ne!(renamed.hash(), explicit.hash());
    }

    #[test]
    fn names_sizes_and_duplicate_keys_are_checked() {
        let name = "letters, digits, `_`, `-` and `.` (not first) only: it names the output directory";
        for bad in ["", ".hidden", "a/b", "a b", "dé"] {
            assert_eq!(
                SweepPlan::from_toml(&format!("name = \"{bad}\"\n")).unwrap_err(),
                FlagellaError::invalid("name", format!("\"{bad}\""), name),
                "{bad:?}"
            );
        }
        let plan = SweepPlan::from_toml("name = \"run-1.v2_x\"\n").unwrap();
        assert_eq!((plan.len(), plan.is_empty()), (1, false));
        assert_eq!(
            plan.point(0),
            Point {
                index: 0,
                coordinates: vec![]
            }
        );
        assert_eq!(
            plan.config_at(&plan.point(0)).unwrap(),
            RunConfig::default().with_explicit_flagella()
        );

        let twice = "name = \"x\"\n[[axis]]\nkey = \"omega\"\nvalues = [1.0]\n\
                     [[axis]]\nkey = \"spin.omega_magnitude\"\nvalues = [2.0]\n";
        assert_eq!(
            SweepPlan::from_toml(twice).unwrap_err(),
            FlagellaError::invalid(
                "axis[1].key",
                "\"spin.omega_magnitude\"",
                "each key may be swept by one axis only"
            )
        );
        for samples in [0, 4097] {
            assert_eq!(
                SweepPlan::from_toml(&format!("name = \"x\"\nphase_samples = {samples}\n")).unwrap_err(),
                FlagellaError::invalid("phase_samples", samples, "must be in 1..=4096")
            );
        }
        // 4000 x 2600 = 10 400 000 points > MAX_POINTS.
        let big = "name = \"x\"\n[[axis]]\nkey = \"omega\"\nstart = 1.0\nstop = 2.0\ncount = 4000\n\
                   [[axis]]\nkey = \"d_over_R\"\nstart = 3.0\nstop = 4.0\ncount = 2600\n";
        assert_eq!(
            SweepPlan::from_toml(big).unwrap_err(),
            FlagellaError::invalid("axis", "grid", format!("more than {MAX_POINTS} points"))
        );
        let fits = big.replace("2600", "2500");
        assert_eq!(SweepPlan::from_toml(&fits).unwrap().len(), MAX_POINTS);
    }

    #[test]
    #[should_panic(expected = "point index 6 out of range 0..6")]
    fn points_past_the_end_panic() {
        let plan = SweepPlan::from_toml(
            "name = \"x\"\n[[axis]]\nkey = \"head.mass\"\nvalues = [0.1, 0.2]\n\
             [[axis]]\nkey = \"flagella.pitch\"\nvalues = [0.02, 0.03, 0.04]\n",
        )
        .unwrap();
        assert_eq!(plan.point(5).coordinates, [0.2, 0.04]);
        plan.point(6);
    }
}
