//! The paper's robot driven from Rust: its steady pitch on the pivot, then the same robot
//! swimming freely. The README's "Use as a library" example.
//!
//!     cargo run --release -p flagella --example library_use

use flagella::body::Robot;
use flagella::dynamics::free::FreeSetup;
use flagella::dynamics::simulation::{Setup, Simulation, SimulationRun};

fn main() -> flagella::Result<()> {
    // The paper's robot (or build a `Robot` with any number of `Flagellum`s).
    let robot = Robot::paper();
    let simulation = Simulation::new(robot).with_time(5.0, 0.01);
    if let SimulationRun::Pivot { summary, .. } = simulation.run(&mut |_, _| {})? {
        println!("steady pitch {:.2} deg", summary.steady_pitch_deg);
    }
    // The same robot swimming freely.
    let free = simulation.with_setup(Setup::Free(FreeSetup::default()));
    if let SimulationRun::Free { summary, .. } = free.run(&mut |_, _| {})? {
        println!("final axis {:?}", summary.final_axis);
    }
    Ok(())
}
