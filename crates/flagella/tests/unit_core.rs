//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::error`
mod error {

    use flagella::error::*;

    #[test]
    fn errors_carry_their_data_and_source() {
        let e = FlagellaError::invalid("head.mass", 0.0, "must be > 0");
        assert_eq!(e.field(), Some("head.mass"));
        assert_eq!(e.to_string(), "invalid value for `head.mass`: 0 (must be > 0)");
        let e: FlagellaError = ConfigError::Parse {
            message: "unknown field `x`".into(),
            line: Some(3),
            column: Some(1),
        }
        .into();
        assert_eq!(
            e.to_string(),
            "configuration error at line 3, column 1: unknown field `x`"
        );
        let io = FlagellaError::io(
            std::path::Path::new("/no/such"),
            std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        );
        assert!(std::error::Error::source(&io).is_some() || matches!(io, FlagellaError::Io(_)));
        let FlagellaError::Io(inner) = &io else { panic!() };
        assert!(std::error::Error::source(inner).is_some());
        let d: FlagellaError = SolveError::Diverged {
            what: "pitch (explicit-euler)".into(),
            time: 1.5,
            dt: 0.015,
            limit: Some(0.0135),
        }
        .into();
        assert!(d.to_string().contains("diverged at t = 1.5000 s"), "{d}");
        assert!(d.to_string().contains("dt < 1.3500e-2 s"), "{d}");
    }
}

/// `flagella::interrupt`
mod interrupt {
    use flagella::FlagellaError;

    use flagella::interrupt::*;

    #[test]
    fn only_the_current_token_interrupts_and_it_is_restored() {
        assert!(check().is_ok());
        let outer = Interrupt::new();
        let inner = Interrupt::new();
        within(&outer, || {
            assert!(check().is_ok());
            within(&inner, || {
                inner.request();
                assert_eq!(check(), Err(FlagellaError::Interrupted));
            });
            // Back to the outer token, which was not requested.
            assert!(check().is_ok());
            let handed = current();
            std::thread::spawn(move || {
                // A new thread has no token until it is handed one.
                assert!(current().is_none());
                within_option(handed.as_ref(), || assert!(check().is_ok()));
            })
            .join()
            .unwrap();
        });
        assert!(current().is_none());
    }
}

/// `flagella::limits`
mod limits {

    use flagella::limits::*;

    #[test]
    fn ranges_name_the_field_and_the_range() {
        assert_eq!(require_length("flagella.pitch", 0.03).unwrap(), 0.03);
        for bad in [1e300, 1e-300, -1.0, f64::NAN, f64::INFINITY] {
            let e = require_length("flagella.pitch", bad).unwrap_err();
            assert_eq!(e.field(), Some("flagella.pitch"));
            assert!(e.to_string().contains("[1e-9, 1e3] m"), "{e}");
        }
        assert_eq!(require_length_or_zero("x", 0.0).unwrap(), 0.0);
        assert!(require_point("p", &flagella::Vec3::new(0.0, 1e7, 0.0)).is_err());
        assert!(require_spin_rate("w", -2e6).is_err());
    }
}

/// `flagella::control::optimal::qp`
mod qp {

    use flagella::control::optimal::qp::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn box_and_row_constrained_least_squares() {
        // min (x0 - 2)^2 + (x1 - 2)^2, x <= 1.5 componentwise, x0 + x1 <= 2: x = (1, 1).
        let qp = QuadraticProgram {
            hessian: upper_csc(&(DMatrix::identity(2, 2) * 2.0)),
            gradient: DVector::from_vec(vec![-4.0, -4.0]),
            lower: vec![-10.0; 2],
            upper: vec![1.5; 2],
            rows: vec![Row {
                terms: vec![(0, 1.0), (1, 1.0)],
                bound: 2.0,
            }],
            equalities: vec![],
        };
        let x = qp.solve().unwrap();
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6, "{x}");
        // Only the box active: x = (1.5, 1.5) without the row.
        let x = QuadraticProgram {
            rows: vec![],
            ..qp.clone()
        }
        .solve()
        .unwrap();
        assert!((x[0] - 1.5).abs() < 1e-6 && (x[1] - 1.5).abs() < 1e-6, "{x}");
        // An equality x0 - x1 = 1 with the row: x = (1.5, 0.5) (the row binds at x0 + x1 = 2).
        let x = QuadraticProgram {
            equalities: vec![Row {
                terms: vec![(0, 1.0), (1, -1.0)],
                bound: 1.0,
            }],
            ..qp
        }
        .solve()
        .unwrap();
        assert!((x[0] - 1.5).abs() < 1e-6 && (x[1] - 0.5).abs() < 1e-6, "{x}");
    }
}

/// `flagella::studies::design`
mod design {
    use flagella::body::FlagellumDesign;

    use flagella::hydro::HydroModel;

    use flagella::studies::design::*;

    #[test]
    fn rft_pair_has_no_interaction() {
        let design = FlagellumDesign::paper();
        let model = HydroModel::Rft(flagella::hydro::RftCoefficients::Lighthill);
        let point = design_point(&design, 0.022, &model, 1.0, 0.005, [1.0, -1.0], 8).unwrap();
        // Each flagellum alone: thrusts equal and opposite to the isolated one's sign pattern.
        assert!((point.pair.thrust[0] - point.isolated_thrust).abs() < 1e-12 * point.isolated_thrust.abs());
        assert!((point.pair.thrust[1] + point.isolated_thrust).abs() < 1e-12 * point.isolated_thrust.abs());
        assert!(point.pair.torque_y > 0.0);
    }
}
