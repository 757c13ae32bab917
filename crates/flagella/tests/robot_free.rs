//! The free swimmer (6 DOF, unit quaternion): co-rotating flagella in the symmetric
//! arrangement (phases 0 and pi: a half turn about z_B maps the robot onto itself) give a
//! force- and torque-free swimmer that translates along its axis and rolls about it, with the
//! axis fixed and the quaternion unit; counter-rotation tumbles it (no righting moment) or
//! tilts it to a steady angle (with one).

use flagella::body::{Robot, SpinSchedule};
use flagella::dynamics::free::{FreeModel, FreeSetup};
use flagella::dynamics::integrator::Integrator;
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::{provider_for, DirectLoads};
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RssOptions};
use flagella::Vec3;
use std::f64::consts::PI;

fn free(omega: [f64; 2], coupling: Coupling, duration: f64) -> FreeModel {
    let mut robot = Robot::paper();
    robot.flagella[0].phase = 0.0;
    robot.flagella[1].phase = PI;
    FreeModel {
        robot,
        coupling,
        viscosity: 1.0,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&omega),
        time: TimeStepping::bdf2(0.01, duration, 1),
    }
}

fn direct(model: &FreeModel) -> DirectLoads {
    DirectLoads::new(
        model.robot.clone(),
        HydroModel::Rss(RssOptions::default()),
        1.0,
        0.005,
        model.load_request(),
    )
}

/// A run with an RSS solve at every step.
fn run(model: &FreeModel) -> Vec<flagella::dynamics::free::FreeSample> {
    model
        .simulate(&mut direct(model), 0, &mut |_, _| {})
        .unwrap()
        .samples
}

/// A long run on the simulator's own provider for constant rates: the body-frame loads depend
/// on the phases alone, tabulated along the phase line (64 samples; equal to the direct solves
/// to 1e-9, `robot_pivot::simulated_loads_equal_direct_solves_at_the_phases_they_pass_through`).
fn run_tabulated(model: &FreeModel) -> Vec<flagella::dynamics::free::FreeSample> {
    let mut table = provider_for(direct(model), &model.spin, 64).unwrap();
    model.simulate(table.as_mut(), 0, &mut |_, _| {}).unwrap().samples
}

#[test]
fn co_rotating_swimmer_translates_along_its_axis() {
    for coupling in [Coupling::Paper, Coupling::Coupled] {
        let samples = run(&free([-20.94, -20.94], coupling, 2.0));
        let last = samples.last().unwrap();
        for s in &samples {
            assert!((s.state.orientation.quaternion().norm() - 1.0).abs() < 1e-12);
            assert!(
                (s.state.axis() - Vec3::z()).norm() < 1e-9,
                "axis drifted: {:?}",
                s.state.axis()
            );
        }
        let displacement = last.state.position;
        eprintln!(
            "{}: displacement after 2 s {displacement:?}, roll rate {:.4} rad/s",
            coupling.name(),
            last.state.angular_velocity.z
        );
        // Both negative: up (+z_B = +z_I here), with no sideways drift.
        assert!(displacement.z > 0.0);
        assert!(displacement.xy().norm() < 1e-9 * displacement.z);
        // The motors' reaction rolls the body about its axis.
        assert!(last.state.angular_velocity.z.abs() > 0.0);
    }
}

#[test]
fn counter_rotation_tumbles_the_free_swimmer() {
    let mut model = free([20.94, -20.94], Coupling::Paper, 20.0);
    model.robot.head.com_offset = 0.0; // no righting moment: nothing stops the tumble
    let samples = run_tabulated(&model);
    let turned = samples
        .last()
        .unwrap()
        .state
        .axis()
        .dot(&Vec3::z())
        .clamp(-1.0, 1.0)
        .acos();
    eprintln!("axis turned by {:.1} deg in 20 s", turned.to_degrees());
    // The overdamped tumble rate of the paper robot is about 0.1 rad/s (mode 1).
    assert!(turned > 90f64.to_radians());
    for s in &samples {
        assert!((s.state.orientation.quaternion().norm() - 1.0).abs() < 1e-12);
    }
    // With the righting moment the tilt stays bounded instead (the yaw about z_I is free, so
    // the axis may precess at that tilt).
    let mut righted = free([20.94, -20.94], Coupling::Paper, 30.0);
    righted.time.integrator = Integrator::Overdamped;
    let samples = run_tabulated(&righted);
    let tilt = |s: &flagella::dynamics::free::FreeSample| s.state.tilt();
    let end = tilt(samples.last().unwrap());
    let before = tilt(&samples[samples.len() - 101]);
    eprintln!(
        "with righting: tilt {:.2} deg (1 s earlier {:.2} deg)",
        end.to_degrees(),
        before.to_degrees()
    );
    let max_tilt = samples.iter().map(tilt).fold(0.0, f64::max);
    assert!(
        end > 1f64.to_radians() && max_tilt < 30f64.to_radians(),
        "max tilt {max_tilt}"
    );
}

#[test]
fn the_free_summary_names_the_stepper_that_ran_and_has_no_pivot_pitch() {
    use flagella::dynamics::simulation::{Setup, Simulation, SimulationRun};
    let simulation = Simulation::new(Robot::paper())
        .with_setup(Setup::Free(FreeSetup::default()))
        .with_time(0.05, 0.01);
    let SimulationRun::Free { summary, .. } = simulation.run(&mut |_, _| {}).unwrap() else {
        panic!("a free run");
    };
    let json = serde_json::to_value(&summary).unwrap();
    assert_eq!(json["integrator"], "semi_implicit_euler");
    assert!(json.get("steady_pitch_rad").is_none(), "{json}");
    assert!(json["final_tilt_rad"].is_number());
}
