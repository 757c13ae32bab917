//! `flagella modes [CONFIG] [--json] [--out DIR]`: the locomotion modes of the spin-sign patterns (paper
//! Fig. 4 for two flagella; every pattern, or the `[modes]` list, for N).

use crate::diagnostics::load_config;
use crate::output::Report;
use flagella::config::RunConfig;
use std::path::Path;

/// Runs the verb.
pub fn run(path: Option<&Path>, out: Option<&Path>) -> miette::Result<Report> {
    let (_, (problem, spec)) = load_config(path, RunConfig::from_toml, |c: &RunConfig| {
        let problem = c.build()?;
        let spec = c.modes_spec(&problem.robot)?;
        Ok((problem, spec))
    })?;
    let report = problem
        .simulation()
        .modes(spec.omega, &spec.patterns, spec.samples)
        .map_err(|e| miette::miette!("{e}"))?;
    let results = &report.modes;
    let json = report.json();
    if let Some(out) = out {
        crate::commands::resistance::write_summary(out, "modes.json", &json)?;
    }
    {
        let mut text = String::new();
        use std::fmt::Write as _;
        let _ = writeln!(
            text,
            "Locomotion modes, |omega| = {} rad/s, model {}, coupling {} (body frame, on the body, period-averaged)",
            spec.omega,
            problem.model.name(),
            problem.coupling.name()
        );
        let _ = writeln!(
            text,
            "{:<5} {:<18} | {:>11} {:>11} {:>11} | {:>11} {:>11} {:>11} | {:>11} {:>11} {:>11} | motion",
            "mode",
            "signs",
            "Fx (N)",
            "Fy (N)",
            "Fz (N)",
            "Tx (N m)",
            "Ty (N m)",
            "Tz (N m)",
            "Vz (m/s)",
            "Wx (rad/s)",
            "Wy (rad/s)"
        );
        for m in results {
            let signs: String = m
                .omega
                .iter()
                .map(|w| {
                    if *w > 0.0 {
                        '+'
                    } else if *w < 0.0 {
                        '-'
                    } else {
                        '0'
                    }
                })
                .collect();
            let _ = writeln!(
                text,
                "{:<5} {:<18} | {:>11.3e} {:>11.3e} {:>11.3e} | {:>11.3e} {:>11.3e} {:>11.3e} | {:>11.3e} {:>11.3e} {:>11.3e} | {:?}",
                m.mode,
                signs,
                m.force[0],
                m.force[1],
                m.force[2],
                m.torque[0],
                m.torque[1],
                m.torque[2],
                m.velocity[2],
                m.angular_velocity[0],
                m.angular_velocity[1],
                m.motion
            );
        }
        Ok(Report::new(json, text))
    }
}
