//! The pivot set-up (1-DOF pitch): the simulated plateau equals the analytic steady state of
//! the model (`m g r_m sin(beta) = <tau>`); the forces are periodic with the period of the
//! counter-rotating pair; thrust is linear in omega; the BDF2 integrator converges at second
//! order as dt shrinks; forward Euler diverges once `dt > 2 I / c` while BDF2 stays stable.

use flagella::body::{Robot, SpinSchedule};
use flagella::dynamics::integrator::Integrator;
use flagella::dynamics::loads::{DirectLoads, LoadProvider};
use flagella::dynamics::pivot::{PivotModel, PivotSetup, TimeStepping};
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RssOptions};
use std::f64::consts::PI;

fn pivot(omega: f64, coupling: Coupling, integrator: Integrator, dt: f64, duration: f64) -> PivotModel {
    PivotModel {
        robot: Robot::paper(),
        coupling,
        viscosity: 1.0,
        setup: PivotSetup::default(),
        spin: SpinSchedule::Constant([omega, -omega]),
        time: TimeStepping {
            dt,
            duration,
            integrator,
            output_every: 1,
        },
    }
}

fn loads(model: &PivotModel) -> DirectLoads {
    DirectLoads::new(model.robot.clone(), HydroModel::Rss(RssOptions::default()), 1.0, 0.005, model.load_request())
}

#[test]
fn plateau_equals_the_analytic_steady_state() {
    for coupling in [Coupling::Paper, Coupling::Coupled] {
        // 2 pi rad/s and 2 pi / 0.3 = 20.944 rad/s (200 rpm): periods of 100 and 30 steps.
        for omega in [2.0 * PI, 2.0 * PI / 0.3] {
            let model = pivot(omega, coupling, Integrator::Bdf2, 0.01, 20.0);
            let mut provider = loads(&model);
            let average = model.period_average(&mut provider, [omega, -omega], 64).unwrap();
            let steady = model.steady_state(&average).unwrap();
            let run = model.simulate(&mut provider, 0, &mut |_, _| {}).unwrap();
            // Mean pitch over the last three full periods of the spin (whole numbers of steps).
            let period = 2.0 * PI / omega;
            let last: Vec<f64> =
                run.samples.iter().filter(|s| s.time > 20.0 - 3.0 * period + 1e-9).map(|s| s.beta).collect();
            let mean = last.iter().sum::<f64>() / last.len() as f64;
            eprintln!(
                "{} omega {omega}: simulated {mean:.6} rad, analytic {:.6} rad, tau_c {:.3} s",
                coupling.name(),
                steady.pitch,
                steady.time_constant
            );
            // After 20 s > 8 time constants the transient is below 3e-4 of the plateau; the
            // quasi-static closure of the steady state errs by O((omega tau_c)^-2) times the
            // relative oscillation, and BDF2 by O((omega dt)^2) ~ 1e-3 of the oscillation.
            assert!((mean - steady.pitch).abs() < 1e-3 * steady.pitch.abs(), "{mean} vs {}", steady.pitch);
        }
    }
}
