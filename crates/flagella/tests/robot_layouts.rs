//! Robots with any number of flagella. The law checked: symmetry. A layout with `N`-fold
//! rotational symmetry about `z_B` (flagellum `j` at azimuth `2 pi j / N`, its helix turned
//! with it: phase `chi 2 pi j / N`), all co-rotating, is mapped onto itself by the rotation
//! `R_z(2 pi / N)`; Stokes flow is covariant, so the total force and torque are invariant
//! vectors, hence along `z_B`: no lateral force and no turning torque, at every phase, to
//! rounding (1e-10 of the axial force). A single flagellum on the axis is not symmetric at
//! one phase, but its loads at phase `alpha` are those at 0 turned by `alpha`, so their
//! average over equispaced phases has no lateral part either. And the paper's pair written
//! as two `[[flagellum]]` tables is the same robot as the `[flagella]` shorthand: the same
//! summary to the last bits (1e-12).

use flagella::body::{Flagellum, FlagellumDesign, Head, Motor, Robot};
use flagella::config::RunConfig;
use flagella::dynamics::free::FreeSetup;
use flagella::dynamics::loads::{phase_response, LoadRequest};
use flagella::dynamics::simulation::{Setup, Simulation, SimulationRun};
use flagella::hydro::{HydroModel, RssOptions};
use flagella::Vec3;
use std::f64::consts::PI;

/// `n` paper flagella on a circle of radius `ring` about `z_B`, C_n-symmetric, all at `omega`.
fn ring_robot(n: usize, ring: f64, omega: f64) -> Robot {
    let head = Head::paper();
    let design = FlagellumDesign::paper();
    let chi = design.handedness.chirality();
    let flagella = (0..n)
        .map(|j| {
            let azimuth = 2.0 * PI * j as f64 / n as f64;
            Flagellum {
                design: design.clone(),
                position: Vec3::new(
                    ring * azimuth.cos(),
                    ring * azimuth.sin(),
                    head.shape.half_length(),
                ),
                direction: Vec3::z(),
                phase: 0.3 + chi * azimuth,
                motor: Motor::Constant(omega),
            }
        })
        .collect();
    Robot { head, flagella }
}

/// Total force and torque about the COG on the body at `phase`, spinning at `omega`.
fn totals(robot: &Robot, phase: &[f64], omega: &[f64]) -> (Vec3, Vec3) {
    let request = LoadRequest {
        reference: Vec3::zeros(),
        resistance: false,
        check_condition: true,
    };
    let r = phase_response(
        robot,
        &HydroModel::Rss(RssOptions::default()),
        1.0,
        0.005,
        phase,
        &request,
    )
    .unwrap();
    r.loads(omega).total()
}

#[test]
fn symmetric_rings_have_no_lateral_force_or_turning_torque() {
    for (n, ring) in [(3, 0.012), (4, 0.0156), (6, 0.017)] {
        let robot = ring_robot(n, ring, 20.0);
        robot.validate().unwrap();
        let omega = vec![20.0; n];
        for turned in [0.0, 0.9, 2.2] {
            let phase = robot.phase_after(&vec![turned; n]);
            let (f, t) = totals(&robot, &phase, &omega);
            let lateral = f.xy().norm() / f.z.abs();
            let turning = t.xy().norm() / (f.z.abs() * ring);
            eprintln!("N = {n}, turned {turned}: F = {f:?}, lateral {lateral:.1e}, turning {turning:.1e}");
            assert!(f.z.abs() > 1e-3, "no thrust");
            assert!(
                lateral < 1e-10 && turning < 1e-10,
                "N = {n}: {lateral:e} {turning:e}"
            );
        }
    }
}

#[test]
fn a_single_flagellum_on_the_axis_averages_to_no_lateral_force() {
    let robot = ring_robot(1, 0.0, 20.0);
    let samples = 8;
    let (mut f_sum, mut t_sum) = (Vec3::zeros(), Vec3::zeros());
    let mut lateral_max: f64 = 0.0;
    for m in 0..samples {
        let phase = robot.phase_after(&[2.0 * PI * m as f64 / samples as f64]);
        let (f, t) = totals(&robot, &phase, &[20.0]);
        lateral_max = lateral_max.max(f.xy().norm());
        f_sum += f;
        t_sum += t;
    }
    let (f, t) = (f_sum / samples as f64, t_sum / samples as f64);
    eprintln!("single flagellum: mean F = {f:?}, instantaneous lateral up to {lateral_max:.3e} N");
    // The instantaneous lateral force is not zero (a helix is not axisymmetric)...
    assert!(lateral_max > 1e-6 * f.z.abs());
    // ...its average over equispaced phases is.
    assert!(f.xy().norm() < 1e-10 * f.z.abs() && t.xy().norm() < 1e-10 * f.z.abs() * 0.1);
}

#[test]
fn one_reversed_flagellum_of_three_turns_the_robot() {
    let mut robot = ring_robot(3, 0.012, 20.0);
    robot.flagella[2].motor = Motor::Constant(-20.0);
    let (f, t) = totals(&robot, &robot.initial_phases(), &[20.0, 20.0, -20.0]);
    eprintln!("three flagella, one reversed: F = {f:?}, T = {t:?}");
    // The reversed flagellum pushes the other way, off the axis: a turning torque.
    assert!(t.xy().norm() > 1e-3 * f.z.abs() * 0.012, "{t:?}");
}

#[test]
fn four_co_rotating_flagella_swim_straight() {
    let robot = ring_robot(4, 0.0156, -20.94);
    let mut simulation = Simulation::new(robot).with_setup(Setup::Free(FreeSetup::default()));
    simulation.time.duration = 3.0;
    let SimulationRun::Free { run, summary } = simulation.run(&mut |_, _| {}).unwrap() else {
        panic!("a free run");
    };
    eprintln!(
        "four flagella: along {:.4e} m, drift {:.3e} m, axis deviation {:.3e} rad",
        summary.distance_along_initial_axis_m, summary.lateral_drift_m, summary.max_axis_deviation_rad
    );
    // Rates < 0 with right-handed helices: swims along +z_B.
    assert!(summary.distance_along_initial_axis_m > 1e-3);
    assert!(summary.lateral_drift_m < 1e-9 * summary.distance_along_initial_axis_m);
    assert!(summary.max_axis_deviation_rad < 1e-9);
    assert_eq!(run.samples[0].force.len(), 4);
}

#[test]
fn paper_pair_as_flagellum_tables_equals_the_shorthand() {
    let common = "[time]\nduration = 1.0\n";
    let tables = format!(
        "{common}
[[flagellum]]
position = [0.011, 0.0, 0.0215]
omega = 20.94
[[flagellum]]
position = [-0.011, 0.0, 0.0215]
omega = -20.94
"
    );
    for setup in ["pivot", "free"] {
        let run = |text: &str| {
            let config = RunConfig::from_toml(&format!("setup = \"{setup}\"\n{text}")).unwrap();
            config
                .build()
                .unwrap()
                .simulation()
                .run(&mut |_, _| {})
                .unwrap()
                .summary_json()
        };
        let shorthand = run(common);
        let explicit = run(&tables);
        let worst = worst_difference(&shorthand, &explicit);
        eprintln!("{setup}: largest relative difference {worst:e}");
        assert!(worst <= 1e-12, "{setup}: summaries differ by {worst:e}");
    }
}

/// Largest relative difference between the numbers of two JSON values of the same shape
/// (wall-clock timings, `timing_s`, excepted).
fn worst_difference(a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if x == y {
                0.0
            } else {
                (x - y).abs() / x.abs().max(y.abs())
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len());
            x.iter()
                .zip(y)
                .map(|(p, q)| worst_difference(p, q))
                .fold(0.0, f64::max)
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "keys differ");
            x.iter()
                .filter(|(k, _)| k.as_str() != "timing_s")
                .map(|(k, v)| worst_difference(v, &y[k]))
                .fold(0.0, f64::max)
        }
        (x, y) => {
            assert_eq!(x, y);
            0.0
        }
    }
}

#[test]
fn sweeps_address_flagellum_tables_by_index() {
    use flagella::studies::sweep::SweepPlan;
    // Two flagellum tables and an axis on the pitch of the second.
    let tables = r#"
[[base.flagellum]]
position = [0.011, 0.0, 0.0215]
omega = 20.94
[[base.flagellum]]
position = [-0.011, 0.0, 0.0215]
omega = -20.94
[[axis]]
key = "flagellum[1].pitch"
values = [0.03, 0.035]
"#;
    let plan = SweepPlan::from_toml(&format!(
        "name = \"tables\"\nquantity = \"loads\"\nphase_samples = 8\n[base.time]\nduration = 1.0\n{tables}[[axis]]\nkey = \"R_over_lambda\"\nvalues = [0.2]\n"
    ));
    // The normalised axis sets the pitch of every flagellum: a clash with the plain key.
    let err = plan.unwrap_err().to_string();
    assert!(
        err.contains("normalised") || err.contains("flagellum[1].pitch"),
        "{err}"
    );
    let plan = SweepPlan::from_toml(&format!(
        "name = \"tables\"\n{tables}[[axis]]\nkey = \"omega\"\nvalues = [10.0]\n"
    ))
    .unwrap();
    let c = plan.config_at(&plan.point(1)).unwrap();
    assert_eq!(c.flagellum[1].pitch, 0.035);
    assert_eq!(c.flagellum[0].pitch, FlagellumDesign::paper().pitch);
    assert_eq!(
        (c.flagellum[0].omega, c.flagellum[1].omega),
        (Some(10.0), Some(-10.0))
    );
    let missing = SweepPlan::from_toml(
        "name = \"x\"\n[[base.flagellum]]\nposition = [0.0, 0.0, 0.0215]\n[[axis]]\nkey = \"flagellum[3].pitch\"\nvalues = [0.03]\n",
    )
    .unwrap_err()
    .to_string();
    assert!(missing.contains("out of range"), "{missing}");
}
