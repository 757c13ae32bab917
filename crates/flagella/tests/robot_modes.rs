//! The four locomotion modes of the paper's Fig. 4 follow from the signs of the spins: with
//! `omega > 0` counter-clockwise seen from the head, a right-handed flagellum pushes the body
//! towards `-z_B`; so (1) `omega_1 > 0 > omega_2` turns left (positive pitch rate),
//! (2) the reverse turns right, (3) both negative translate up (`+z_B`), (4) both positive
//! translate down. Checked for RSS and RFT, both couplings.

use flagella::body::{Robot, SpinSchedule};
use flagella::dynamics::free::{FreeModel, FreeSetup};
use flagella::dynamics::integrator::Integrator;
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::DirectLoads;
use flagella::dynamics::modes::{four_modes, Motion};
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RftCoefficients, RssOptions};

fn free_model(coupling: Coupling) -> FreeModel {
    FreeModel {
        robot: Robot::paper(),
        coupling,
        viscosity: 1.0,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&[20.94, -20.94]),
        time: TimeStepping {
            dt: 0.01,
            duration: 1.0,
            integrator: Integrator::Overdamped,
            output_every: 1,
        },
    }
}

#[test]
fn four_modes_match_the_paper() {
    for model in [
        HydroModel::Rss(RssOptions::default()),
        HydroModel::Rft(RftCoefficients::Lighthill),
    ] {
        for coupling in [Coupling::Paper, Coupling::Coupled] {
            let free = free_model(coupling);
            let mut loads = DirectLoads::new(free.robot.clone(), model, 1.0, 0.005, free.load_request());
            let modes = four_modes(&free, &mut loads, 20.94, 16).unwrap();
            let motions: Vec<Motion> = modes.iter().map(|m| m.motion).collect();
            for m in &modes {
                eprintln!("{} {}: {m:?}", model.name(), coupling.name());
            }
            assert_eq!(
                motions,
                vec![Motion::LeftTurn, Motion::RightTurn, Motion::Up, Motion::Down]
            );
            // Turning modes: torque about y with opposite signs, little net thrust.
            assert!(modes[0].torque[1] > 0.0 && modes[1].torque[1] < 0.0);
            assert!(modes[0].force[2].abs() < 0.2 * modes[2].force[2].abs());
            // Translating modes: thrust of opposite signs, up for both negative.
            assert!(modes[2].force[2] > 0.0 && modes[3].force[2] < 0.0);
        }
    }
}

#[test]
fn components_zero_by_symmetry_are_reported_as_zero() {
    // The paper pair in the x-z plane: counter-rotation has no axial force, co-rotation no
    // lateral force; the raw averages hold round-off (about 1e-20 N) there.
    let simulation = flagella::dynamics::simulation::Simulation::new(Robot::paper());
    let report = simulation
        .modes(20.94, &[vec![1.0, -1.0], vec![-1.0, -1.0]], 32)
        .unwrap();
    let (counter, co) = (&report.modes[0], &report.modes[1]);
    assert_eq!(counter.force[2], 0.0, "{:?}", counter.force);
    assert_eq!(counter.torque[2], 0.0, "{:?}", counter.torque);
    assert_eq!(co.force[0], 0.0, "{:?}", co.force);
    assert_eq!(co.force[1], 0.0, "{:?}", co.force);
    assert_eq!(co.angular_velocity[0], 0.0, "{:?}", co.angular_velocity);
    // The physical components stay.
    assert!(counter.force[1].abs() > 1e-3 && counter.torque[0].abs() > 1e-4);
    assert!(co.force[2].abs() > 1e-3 && co.velocity[2].abs() > 1e-3);
    // Cleaning is below 1e-12 of each quantity's largest component only.
    let mut raw = report.modes.clone();
    flagella::dynamics::modes::clean_round_off(&mut raw);
    assert_eq!(raw, report.modes);
}
