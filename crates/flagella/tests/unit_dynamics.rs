//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::dynamics::integrator`
mod integrator {

    use flagella::dynamics::integrator::*;

    /// Constant coefficients with no stiffness: `I v' = tau - c v`, exact
    /// `v = (tau / c) (1 - exp(-c t / I))`.
    fn relaxation(integrator: Integrator, dt: f64, steps: usize) -> Vec<f64> {
        let c = PitchCoefficients {
            inertia: 6.75e-3,
            damping: 1.0,
            stiffness: 0.0,
            torque: 2.0,
        };
        let mut previous = None;
        let mut state = PitchState { beta: 0.0, rate: 0.0 };
        let mut rates = vec![0.0];
        for _ in 0..steps {
            let next = step(integrator, dt, previous, state, &c, &c);
            previous = Some(state);
            state = next;
            rates.push(state.rate);
        }
        rates
    }

    #[test]
    fn explicit_euler_rings_with_the_predicted_factor() {
        // The departure from the steady rate tau / c is multiplied by 1 - dt c / I per step.
        let dt = 0.01;
        let rates = relaxation(Integrator::ExplicitEuler, dt, 6);
        let factor = 1.0 - dt * 1.0 / 6.75e-3;
        for n in 1..6 {
            let ratio = (rates[n + 1] - 2.0) / (rates[n] - 2.0);
            assert!((ratio - factor).abs() < 1e-12, "step {n}: {ratio} vs {factor}");
        }
        assert!(factor < 0.0, "rings only beyond dt = I / c");
    }

    #[test]
    fn implicit_schemes_stay_bounded_and_converge() {
        // Implicit Euler relaxes monotonically; BDF2's roots are complex for dt c / I > 1/2
        // (|xi| = sqrt(1 / (3 + 2 dt c / I)) = 0.41 here), a small damped overshoot.
        let euler = relaxation(Integrator::ImplicitEuler, 0.01, 20);
        assert!(euler.windows(2).all(|w| w[1] >= w[0] && w[1] <= 2.0), "{euler:?}");
        let bdf2 = relaxation(Integrator::Bdf2, 0.01, 20);
        let overshoot = bdf2.iter().fold(0.0f64, |m, v| m.max(v - 2.0)) / 2.0;
        assert!(overshoot > 0.0 && overshoot < 0.03, "overshoot {overshoot}");
        assert!((bdf2[20] - 2.0).abs() < 1e-6);
        // BDF2 is second order: halving dt divides the error at t = 0.02 s by about 4.
        let exact = 2.0 * (1.0 - (-0.02f64 / 6.75e-3).exp());
        let error = |dt: f64| {
            (relaxation(Integrator::Bdf2, dt, (0.02 / dt).round() as usize)
                .last()
                .unwrap()
                - exact)
                .abs()
        };
        let order = (error(0.0005) / error(0.00025)).log2();
        assert!((order - 2.0).abs() < 0.2, "order {order}");
    }
}

/// `flagella::dynamics::modes`
mod modes {

    use flagella::Vec3;

    use flagella::dynamics::modes::*;

    #[test]
    fn patterns_and_classification() {
        assert_eq!(all_patterns(2).unwrap()[0], vec![1.0, -1.0]);
        let p = all_patterns(3).unwrap();
        assert_eq!(p.len(), 8);
        assert_eq!(p[5], vec![-1.0, 1.0, -1.0]);
        assert!(all_patterns(MAX_ALL_PATTERNS + 1).is_err());
        let v = Vec3::new(0.0, 0.0, 1e-3);
        assert_eq!(classify(&v, &Vec3::zeros(), 0.1), Motion::Up);
        assert_eq!(classify(&-v, &Vec3::new(0.0, 0.001, 0.0), 0.1), Motion::Down);
        assert_eq!(classify(&v, &Vec3::new(0.0, -0.1, 0.0), 0.1), Motion::RightTurn);
        assert_eq!(classify(&v, &Vec3::new(0.1, 1e-9, 0.0), 0.1), Motion::TurnAboutX);
        assert_eq!(classify(&Vec3::zeros(), &Vec3::zeros(), 0.1), Motion::AtRest);
    }
}

/// `flagella::dynamics::pivot_stepper`
mod pivot_stepper {

    use flagella::body::Robot;
    use flagella::dynamics::pivot_stepper::*;
    use flagella::dynamics::simulation::Simulation;

    #[test]
    fn stepping_the_motors_own_rates_reproduces_the_simulation() {
        let simulation = Simulation::new(Robot::paper()).with_time(0.2, 0.01);
        let model = simulation.pivot_model(&Default::default());
        let mut loads = simulation.direct_loads(model.load_request());
        let run = model.simulate(&mut loads, 0, &mut |_, _| {}).unwrap();
        let omega = simulation.spin.omega(0.0);
        let loads = simulation.direct_loads(model.load_request());
        let mut stepper = PivotStepper::new(model, loads, &omega).unwrap();
        for expected in &run.samples[1..] {
            let s = stepper.step(&omega, 0.0).unwrap();
            assert!((s.time - expected.time).abs() < 1e-12);
            assert!(
                (s.beta - expected.beta).abs() <= 1e-9 * expected.beta.abs() + 1e-15,
                "{s:?}"
            );
            assert!((s.torque_y - expected.torque_y).abs() <= 1e-9 * expected.torque_y.abs());
        }
        assert_eq!(stepper.steps(), 20);
    }

    #[test]
    fn bad_rates_name_the_field_and_leave_the_state() {
        let simulation = Simulation::new(Robot::paper()).with_time(0.2, 0.01);
        let model = simulation.pivot_model(&Default::default());
        let loads = simulation.direct_loads(model.load_request());
        let mut stepper = PivotStepper::new(model, loads, &[0.0, 0.0]).unwrap();
        assert_eq!(stepper.step(&[1.0], 0.0).unwrap_err().field(), Some("omega"));
        assert_eq!(
            stepper.step(&[f64::NAN, 0.0], 0.0).unwrap_err().field(),
            Some("omega[0]")
        );
        assert_eq!(
            stepper.step(&[0.0, 0.0], f64::INFINITY).unwrap_err().field(),
            Some("torque")
        );
        assert_eq!(stepper.steps(), 0);
        // At rest with no torque the robot stays at its initial pitch.
        assert_eq!(stepper.step(&[0.0, 0.0], 0.0).unwrap().beta, 0.0);
    }
}

/// `flagella::dynamics::resources`
mod resources {
    use flagella::body::Robot;
    use flagella::dynamics::integrator::TimeStepping;

    use flagella::dynamics::resources::*;

    #[test]
    fn a_million_steps_with_frames_every_ten_are_refused_by_name() {
        let robot = Robot::paper();
        let time = |duration: f64, output_every: usize| TimeStepping::bdf2(0.01, duration, output_every);
        let default = ResourceEstimate::new(&robot, 5e-3, &time(15.0, 1), 10).unwrap();
        default.check().unwrap();
        assert_eq!(
            (default.steps, default.samples, default.frames),
            (1500, 1502, 152)
        );
        let long = ResourceEstimate::new(&robot, 5e-3, &time(1e4, 1), 10).unwrap();
        let e = long.check().unwrap_err();
        assert_eq!(e.field(), Some("time.vtk_every"), "{e}");
        assert!(e.to_string().contains("vtk_every >= 101"), "{e}");
        let no_frames = ResourceEstimate::new(&robot, 5e-3, &time(1e4, 1), 0).unwrap();
        no_frames.check().unwrap();
    }
}

/// `flagella::dynamics::loads::tabulated`
mod tabulated {

    use flagella::dynamics::loads::*;
    use std::f64::consts::PI;

    #[test]
    fn phase_lines_follow_the_motors() {
        // Counter-rotation of two right-handed flagella: phi = (s, -s) from the start.
        let line = PhaseLine::new(&[0.2, -0.4], &[1.0, -1.0], &[1.0, 1.0]).unwrap();
        assert_eq!(line.slope, vec![1.0, -1.0]);
        let p = line.phase_at(1.3);
        assert!((p[0] - 1.5).abs() < 1e-15 && (p[1] + 1.7).abs() < 1e-15);
        assert!((line.parameter(&p).unwrap() - 1.3).abs() < 1e-15);
        // Modulo 2 pi on the line; off the line: none.
        assert!(line.parameter(&[p[0], p[1] + 2.0 * PI]).is_some());
        assert!(line.parameter(&[p[0], p[1] + 0.1]).is_none());
        // A left-handed flagellum's phase moves the other way; a motor at rest not at all.
        let line = PhaseLine::new(&[0.0; 3], &[-1.0, 1.0, 0.0], &[1.0, -1.0, 1.0]).unwrap();
        assert_eq!(line.slope, vec![1.0, 1.0, 0.0]);
        assert!(PhaseLine::new(&[0.0; 2], &[0.0, 0.0], &[1.0, 1.0]).is_none());
    }
}
