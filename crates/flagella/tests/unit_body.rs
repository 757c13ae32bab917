//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::body::flagellum`
mod flagellum {
    use flagella::body::flagellum::*;
    use flagella::body::spin::Motor;
    use flagella::geometry::Handedness;
    use flagella::Vec3;

    /// The phase law `phase(t) = phase(0) - chi int omega dt` agrees with the spin velocity:
    /// the nodes move, to first order in the time step, with `-omega direction x (x - p)`,
    /// for either handedness and a tilted axis.
    #[test]
    fn phase_law_matches_the_spin_velocity() {
        for handedness in [Handedness::Right, Handedness::Left] {
            let flagellum = Flagellum {
                design: FlagellumDesign {
                    handedness,
                    ..FlagellumDesign::paper()
                },
                position: Vec3::new(0.01, -0.004, 0.02),
                direction: Vec3::new(0.3, -0.2, 0.9).normalize(),
                phase: 0.7,
                motor: Motor::Constant(2.0),
            };
            let omega = 2.0;
            let dt = 1e-6;
            let before = flagellum.filament_at(flagellum.phase, 5e-3, "f").unwrap();
            let after = flagellum
                .filament_at(flagellum.phase_after(omega * dt), 5e-3, "f")
                .unwrap();
            for (x0, x1) in before.nodes.iter().zip(&after.nodes) {
                let finite_difference = (x1 - x0) / dt;
                let exact = flagellum.spin_velocity(x0, omega);
                // Truncation error omega^2 R dt ~ 3e-8 m/s; a wrong sign errs by 2 omega R.
                assert!(
                    (finite_difference - exact).norm() < 1e-6,
                    "{handedness:?}: {finite_difference} vs {exact}"
                );
            }
        }
    }
}

/// `flagella::body::head`
mod head {

    use flagella::Vec3;

    use flagella::body::head::*;
    use std::f64::consts::PI;

    #[test]
    fn cylinder_drag_is_the_papers_formula() {
        let head = Head::paper();
        let (t, r) = head.drag(1.0, false);
        // C_t 6 pi mu r_h and C_r 8 pi mu h^3, isotropic.
        assert_eq!(t, Vec3::repeat(4.0 * (6.0 * PI * 25e-3)));
        assert_eq!(r, Vec3::repeat(2.3 * (8.0 * PI * 43e-3f64.powi(3))));
    }

    #[test]
    fn spheroid_tends_to_the_sphere() {
        // As b -> a the prolate-spheroid resistance tends to 6 pi mu a and 8 pi mu a^3 (the
        // formulas are 0/0 at e = 0; at e = 1e-3 the relative deviation is O(e^2)).
        let a = 0.02;
        let r = prolate_spheroid_resistance(a, a * (1.0 - 0.5e-6), 1.0);
        for (value, sphere) in [
            (r.axial, 6.0 * PI * a),
            (r.transverse, 6.0 * PI * a),
            (r.rotation_axial, 8.0 * PI * a.powi(3)),
            (r.rotation_transverse, 8.0 * PI * a.powi(3)),
        ] {
            assert!((value / sphere - 1.0).abs() < 1e-4, "{value} vs {sphere}");
        }
    }

    #[test]
    fn shapes_validate_and_place_the_face() {
        let sphere = HeadShape::Sphere { radius: 0.02 };
        assert!((sphere.face_height(0.012).unwrap() - 0.016).abs() < 1e-15);
        assert_eq!(sphere.face_height(0.03), None);
        let bad = HeadShape::Spheroid {
            semi_major: 0.01,
            semi_minor: 0.02,
        };
        assert_eq!(bad.validate("head").unwrap_err().field(), Some("head.semi_minor"));
        assert!(HeadShape::Cylinder {
            radius: 0.025,
            height: 0.043
        }
        .contains(&Vec3::new(0.01, 0.0, 0.02)));
    }
}

/// `flagella::body::robot`
mod robot {

    use flagella::body::robot::*;
    use flagella::Vec3;

    #[test]
    fn segment_distance_cases() {
        let o = Vec3::zeros();
        let x = Vec3::x();
        // Crossing skew segments one unit apart.
        let d = segment_distance(&(-x), &x, &Vec3::new(0.0, -1.0, 1.0), &Vec3::new(0.0, 1.0, 1.0));
        assert!((d - 1.0).abs() < 1e-15);
        // Collinear, separated by a gap of 1.
        let d = segment_distance(&o, &x, &(2.0 * x), &(3.0 * x));
        assert!((d - 1.0).abs() < 1e-15);
        // Parallel, offset.
        let d = segment_distance(&o, &x, &Vec3::new(0.5, 2.0, 0.0), &Vec3::new(1.5, 2.0, 0.0));
        assert!((d - 2.0).abs() < 1e-15);
    }

    #[test]
    fn paper_robot_has_the_papers_layout() {
        let r = Robot::paper();
        r.validate().unwrap();
        assert_eq!(r.count(), 2);
        assert_eq!(r.flagella[0].position, Vec3::new(0.011, 0.0, 0.0215));
        assert_eq!(r.flagella[1].position, Vec3::new(-0.011, 0.0, 0.0215));
        assert!((r.pair_spacing().unwrap() - 0.022).abs() < 1e-15);
    }

    #[test]
    fn overlapping_or_inward_flagella_are_rejected() {
        let mut r = Robot::paper();
        r.flagella[1].position.x = 0.0;
        assert_eq!(r.validate().unwrap_err().field(), Some("flagellum[1].position"));
        let mut r = Robot::paper();
        r.flagella[0].direction = -Vec3::z();
        assert_eq!(r.validate().unwrap_err().field(), Some("flagellum[0].position"));
        // Tilted axes crossing each other.
        let mut r = Robot::paper();
        r.flagella[0].direction = Vec3::new(-0.3, 0.0, 1.0).normalize();
        r.flagella[1].direction = Vec3::new(0.3, 0.0, 1.0).normalize();
        assert_eq!(r.validate().unwrap_err().field(), Some("flagellum[1].position"));
    }
}

/// `flagella::body::spin`
mod spin {

    use flagella::body::spin::*;

    #[test]
    fn turned_angle_integrates_the_rate() {
        let s = SpinSchedule::table(
            vec![0.0, 1.0, 3.0],
            &[vec![2.0, -1.0], vec![4.0, 0.0], vec![0.0, 1.0]],
            SpinInterpolation::Linear,
        );
        // Trapezoid pieces: [0,1]: (2+4)/2 = 3; [1,3]: (4+0)/2*2 = 4; beyond: 0 * 1.
        assert!((s.turned(4.0)[0] - 7.0).abs() < 1e-12);
        assert!((s.turned(0.5)[0] - 0.5 * (2.0 + 3.0) / 2.0).abs() < 1e-12);
        let step = SpinSchedule::table(
            vec![0.0, 1.0],
            &[vec![2.0, -1.0], vec![4.0, 0.0]],
            SpinInterpolation::Step,
        );
        assert_eq!(step.omega(0.999), vec![2.0, -1.0]);
        assert_eq!(step.omega(1.0), vec![4.0, 0.0]);
        assert!((step.turned(2.0)[0] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn unsorted_table_is_rejected() {
        let s = SpinSchedule::table(
            vec![0.0, 2.0, 1.0],
            &[vec![1.0, 1.0], vec![1.0, 1.0], vec![1.0, 1.0]],
            SpinInterpolation::Step,
        );
        assert_eq!(s.validate().unwrap_err().field(), Some("flagellum[0].table_time"));
    }

    #[test]
    fn sign_patterns() {
        assert_eq!(
            SpinSchedule::constant(&[3.0, -3.0, 0.0, 3.0]).sign_pattern(),
            Some(vec![1.0, -1.0, 0.0, 1.0])
        );
        assert_eq!(SpinSchedule::constant(&[3.0, 2.0]).sign_pattern(), None);
        assert_eq!(SpinSchedule::constant(&[0.0, 0.0]).sign_pattern(), None);
        let t = SpinSchedule::table(
            vec![0.0, 1.0],
            &[vec![1.0, -1.0], vec![2.0, -2.0]],
            SpinInterpolation::Linear,
        );
        assert_eq!(t.sign_pattern(), Some(vec![1.0, -1.0]));
    }
}
