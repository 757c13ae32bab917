//! `flagella modes [CONFIG] [--json]`: the four locomotion modes (paper Fig. 4).

use super::run::load;
use flagella::dynamics::free::FreeSetup;
use flagella::dynamics::modes::four_modes;
use std::path::Path;

/// Runs the verb.
pub fn run(path: Option<&Path>, json: bool) -> miette::Result<()> {
    let (_, problem) = load(path)?;
    let omega = problem.spin.max_abs();
    let model = problem.free_model(&FreeSetup::default(), problem.spin.clone());
    let mut loads = problem.direct_loads(model.load_request());
    let modes = four_modes(&model, &mut loads, omega, 32).map_err(|e| miette::miette!("{e}"))?;
    if json {
        let value = serde_json::json!({
            "model": problem.model.name(),
            "coupling": problem.coupling.name(),
            "omega_rad_s": omega,
            "frame": "body frame, about the head centre; force/torque on the body, period-averaged; motion = overdamped free rigid motion",
            "modes": modes,
        });
        println!("{}", serde_json::to_string_pretty(&value).expect("finite JSON"));
    } else {
        println!(
            "Four locomotion modes, |omega| = {omega} rad/s, model {}, coupling {} (body frame, on the body, period-averaged)",
            problem.model.name(),
            problem.coupling.name()
        );
        println!(
            "{:<5} {:>9} {:>9} | {:>11} {:>11} {:>11} | {:>11} {:>11} {:>11} | {:>11} {:>11} | motion",
            "mode",
            "omega1",
            "omega2",
            "Fx (N)",
            "Fy (N)",
            "Fz (N)",
            "Tx (N m)",
            "Ty (N m)",
            "Tz (N m)",
            "Vz (m/s)",
            "Wy (rad/s)"
        );
        for m in &modes {
            println!(
                "{:<5} {:>9.3} {:>9.3} | {:>11.3e} {:>11.3e} {:>11.3e} | {:>11.3e} {:>11.3e} {:>11.3e} | {:>11.3e} {:>11.3e} | {:?}",
                m.mode,
                m.omega[0],
                m.omega[1],
                m.force[0],
                m.force[1],
                m.force[2],
                m.torque[0],
                m.torque[1],
                m.torque[2],
                m.velocity[2],
                m.angular_velocity[1],
                m.motion
            );
        }
    }
    Ok(())
}
