//! The pivot set-up (1-DOF pitch): the simulated plateau equals the analytic steady state of
//! the model (`m g r_m sin(beta) = <tau>`); the forces are periodic with the period of the
//! counter-rotating pair; the simulated loads equal direct solves at the phases the run passes
//! through; the BDF2 integrator converges at second order as dt shrinks; forward Euler rings
//! inside its limit and diverges once `dt > 2 I / c` while BDF2 stays stable; the coupled RSS
//! pair started at the plain torque balance relaxes to the mobility-weighted one.

use flagella::body::{Robot, SpinSchedule};
use flagella::dynamics::integrator::Integrator;
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::{provider_for, DirectLoads, LoadSolver};
use flagella::dynamics::pivot::{PivotModel, PivotSetup};
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RssOptions};
use std::f64::consts::PI;

fn pivot(omega: f64, coupling: Coupling, integrator: Integrator, dt: f64, duration: f64) -> PivotModel {
    PivotModel {
        robot: Robot::paper(),
        coupling,
        viscosity: 1.0,
        setup: PivotSetup::default(),
        spin: SpinSchedule::constant(&[omega, -omega]),
        time: TimeStepping {
            dt,
            duration,
            integrator,
            output_every: 1,
        },
    }
}

/// The load solve of these tests: `model` in glycerin (1 Pa s) at 5 mm segments.
fn solver(model: HydroModel) -> LoadSolver {
    LoadSolver {
        model,
        ..LoadSolver::paper()
    }
}

fn loads(model: &PivotModel) -> DirectLoads {
    LoadSolver::paper().direct_loads(model.robot.clone(), model.load_request())
}

#[test]
fn plateau_equals_the_analytic_steady_state() {
    for coupling in [Coupling::Paper, Coupling::Coupled] {
        // 2 pi rad/s and 2 pi / 0.3 = 20.944 rad/s (200 rpm): periods of 100 and 30 steps.
        for omega in [2.0 * PI, 2.0 * PI / 0.3] {
            let model = pivot(omega, coupling, Integrator::Bdf2, 0.01, 20.0);
            // The run's own provider (the phase table, equal to the direct solves to 1e-9:
            // `simulated_loads_equal_direct_solves_at_the_phases_they_pass_through`).
            let mut provider = provider_for(loads(&model), &model.spin, 64).unwrap();
            let average = model
                .period_average(provider.as_mut(), &[omega, -omega], 64)
                .unwrap();
            let steady = model.steady_state(&average).unwrap();
            let run = model.simulate(provider.as_mut(), 0, &mut |_, _| {}).unwrap();
            // Mean pitch over the last three full periods of the spin (whole numbers of steps).
            let period = 2.0 * PI / omega;
            let last: Vec<f64> = run
                .samples
                .iter()
                .filter(|s| s.time > 20.0 - 3.0 * period + 1e-9)
                .map(|s| s.beta)
                .collect();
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
            assert!(
                (mean - steady.pitch).abs() < 1e-3 * steady.pitch.abs(),
                "{mean} vs {}",
                steady.pitch
            );
        }
    }
}

#[test]
fn forces_are_periodic_with_the_spin_period() {
    // Counter-rotating at +-omega the configuration repeats after 2 pi / omega: the forces
    // must repeat to rounding, and oscillate (the interaction), as in the paper's Fig. RSS a.2.
    let omega = 2.0 * PI / 0.3;
    let model = pivot(omega, Coupling::Paper, Integrator::Bdf2, 0.01, 0.6);
    let mut provider = loads(&model);
    let run = model.simulate(&mut provider, 0, &mut |_, _| {}).unwrap();
    let n = 30; // steps per period
    let force = |i: usize| run.samples[i].force[0];
    let scale = force(0).norm();
    for i in 0..=30 {
        let diff = (force(i + n) - force(i)).norm();
        assert!(diff < 1e-9 * scale, "step {i}: {diff:e}");
    }
    let fz: Vec<f64> = (0..n).map(|i| force(i).z).collect();
    let amplitude =
        0.5 * (fz.iter().cloned().fold(f64::MIN, f64::max) - fz.iter().cloned().fold(f64::MAX, f64::min));
    let mean = fz.iter().sum::<f64>() / n as f64;
    eprintln!("flagellum 1 thrust: mean {mean:.5e} N, oscillation amplitude {amplitude:.3e} N");
    assert!(amplitude > 1e-3 * mean.abs(), "no oscillation");
}

#[test]
fn simulated_loads_equal_direct_solves_at_the_phases_they_pass_through() {
    // The run (tabulated loads, phases integrated from the rates) against independent direct
    // solves at the phases the flagella must have reached, phi_j(t) = phi_j(0) - omega_j t
    // (right-handed), scaled by the rates: this fails if the phase law, the table or the
    // linear scaling in the rates is wrong.
    use flagella::dynamics::loads::phase_response;
    let omega = 2.0 * PI / 0.3;
    let model = pivot(omega, Coupling::Paper, Integrator::Bdf2, 0.01, 0.6);
    let mut table = provider_for(loads(&model), &model.spin, 64).unwrap();
    let run = model.simulate(table.as_mut(), 0, &mut |_, _| {}).unwrap();
    let request = model.load_request();
    let rss = HydroModel::Rss(RssOptions::default());
    let mut worst: f64 = 0.0;
    for sample in run.samples.iter().step_by(7) {
        let t = sample.time;
        let phase = [-omega * t, omega * t];
        let unit = phase_response(&model.robot, &solver(rss), &phase, &request).unwrap();
        for i in 0..2 {
            let expected = omega * unit.force[i][0] - omega * unit.force[i][1];
            worst = worst.max((sample.force[i] - expected).norm() / expected.norm());
        }
    }
    eprintln!("largest relative difference from the direct solves: {worst:.2e}");
    assert!(worst < 1e-9, "{worst:e}");
    // A right-handed flagellum spun with omega > 0 is pushed towards -z_B (paper Fig. 4).
    assert!(run.samples[10].force[0].z < 0.0 && run.samples[10].force[1].z > 0.0);
}

#[test]
fn second_order_convergence_in_dt() {
    let omega = 2.0 * PI / 0.3;
    let at_end = |dt: f64| {
        let model = pivot(omega, Coupling::Paper, Integrator::Bdf2, dt, 0.6);
        let mut provider = loads(&model);
        model
            .simulate(&mut provider, 0, &mut |_, _| {})
            .unwrap()
            .samples
            .last()
            .unwrap()
            .beta
    };
    let reference = at_end(0.3 / 256.0);
    let errors: Vec<f64> = [0.3 / 16.0, 0.3 / 32.0, 0.3 / 64.0]
        .iter()
        .map(|&dt| (at_end(dt) - reference).abs())
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    eprintln!("BDF2 errors {errors:?}, observed orders {orders:?}");
    assert!(orders.iter().all(|&p| p > 1.7 && p < 2.5), "orders {orders:?}");
}

#[test]
fn explicit_euler_diverges_beyond_its_limit_and_bdf2_does_not() {
    let base = pivot(
        2.0 * PI / 0.3,
        Coupling::Paper,
        Integrator::ExplicitEuler,
        0.01,
        3.0,
    );
    let inertia = base.inertia();
    let damping = base.head_damping();
    let limit = 2.0 * inertia / damping;
    eprintln!(
        "paper robot: I/c = {:.2} ms, explicit Euler limit dt < {:.2} ms",
        1e3 * inertia / damping,
        1e3 * limit
    );
    // At the paper's dt = 10 ms the paper robot is inside the limit but rings: the error of
    // the fast rate mode is amplified by 1 - dt c / I ~ -0.48 per step, so the rate
    // overshoots and its increments alternate in sign, while BDF2 (L-stable) relaxes
    // monotonically.
    let mut provider = loads(&base);
    let euler = base.simulate(&mut provider, 0, &mut |_, _| {}).unwrap();
    let mut smooth = base.clone();
    smooth.time.integrator = Integrator::Bdf2;
    let bdf2 = smooth.simulate(&mut provider, 0, &mut |_, _| {}).unwrap();
    let amplification = 1.0 - base.time.dt * damping / inertia;
    // The explicit rate's departure from the (accurate) BDF2 rate, step by step.
    let departure: Vec<f64> = (1..8)
        .map(|n| euler.samples[n].rate - bdf2.samples[n].rate)
        .collect();
    let ratios: Vec<f64> = departure.windows(2).map(|d| d[1] / d[0]).collect();
    eprintln!("amplification {amplification:.3}; departure ratios {ratios:.3?}");
    assert!(amplification < -0.3 && amplification > -1.0);
    // Alternating in sign step after step: ringing (the clean ratio 1 - dt c / I with
    // constant loads is checked in the integrator's unit tests).
    assert!(
        ratios[..4].iter().all(|r| *r < 0.0),
        "explicit Euler does not ring: {ratios:?}"
    );
    // From rest the first explicit step overshoots the quasi-steady rate tau(0) / c by
    // exactly the factor dt c / I; the first implicit step stays below it.
    let quasi_steady = euler.samples[0].torque_y / damping;
    let overshoot = euler.samples[1].rate / quasi_steady;
    eprintln!(
        "first step: explicit {:.4e}, BDF2 {:.4e}, quasi-steady {quasi_steady:.4e} rad/s",
        euler.samples[1].rate, bdf2.samples[1].rate
    );
    assert!((overshoot - (1.0 - amplification)).abs() < 1e-9, "{overshoot}");
    assert!(bdf2.samples[1].rate < quasi_steady);
    // ...and breaks when the parameters move: a 50 % larger fitted C_r at the paper's dt, or
    // a 15 ms step with the paper's robot.
    let mut stiffer = base.clone();
    stiffer.robot.head.c_r = 3.5;
    let mut longer = base.clone();
    longer.time.dt = 0.015;
    for model in [stiffer, longer] {
        let mut provider = loads(&model);
        let err = model.simulate(&mut provider, 0, &mut |_, _| {}).unwrap_err();
        assert!(err.to_string().contains("diverged"), "{err}");
        let mut stable = model.clone();
        stable.time.integrator = Integrator::Bdf2;
        let run = stable.simulate(&mut provider, 0, &mut |_, _| {}).unwrap();
        assert!(run
            .samples
            .iter()
            .all(|s| s.beta.is_finite() && s.beta.abs() < 0.2));
    }
}

#[test]
fn interaction_raises_counter_rotating_thrust_and_lowers_co_rotating() {
    use flagella::geometry::Shape;
    use flagella::hydro::{HydroSystem, Regularization};
    // The isolated flagellum: one helix (with its shaft) spinning alone; its axial force is
    // constant in time because its configuration only rotates about the axis.
    let robot = Robot::paper();
    let helix = Shape::Helix(robot.flagella[0].helix_at(0.0))
        .discretize(0.005, "f")
        .unwrap();
    let model = HydroModel::Rss(RssOptions {
        regularization: Regularization::paper(),
        ..RssOptions::default()
    });
    let system = HydroSystem::new(&model, std::slice::from_ref(&helix), 1.0, faer::Par::Seq).unwrap();
    let spin = robot.flagella[0].spin_axis();
    let axis = robot.flagella[0].position;
    let velocities = vec![helix
        .nodes
        .iter()
        .map(|x| spin.cross(&(x - axis)))
        .collect::<Vec<_>>()];
    let density = system.force_densities(&velocities).unwrap();
    let isolated = -system.filament_totals(0, &density[0], &axis, &spin).0.z;
    for spacing in [0.016, 0.022, 0.044, 0.088] {
        let mut m = pivot(1.0, Coupling::Paper, Integrator::Bdf2, 0.01, 1.0);
        m.robot.flagella[0].position.x = 0.5 * spacing;
        m.robot.flagella[1].position.x = -0.5 * spacing;
        let mut provider = loads(&m);
        let counter = m.period_average(&mut provider, &[1.0, -1.0], 32).unwrap().thrust[0];
        let co = m.period_average(&mut provider, &[1.0, 1.0], 32).unwrap().thrust[0];
        eprintln!(
            "d = {spacing}: counter/isolated = {:.4}, co/isolated = {:.4}",
            counter / isolated,
            co / isolated
        );
        assert!(
            counter / isolated > 1.0,
            "counter-rotating thrust not raised at d = {spacing}"
        );
        assert!(
            co / isolated < 1.0,
            "co-rotating thrust not lowered at d = {spacing}"
        );
    }
}

#[test]
fn overdamped_limit_reaches_the_same_plateau() {
    // The head's inertia time (6.75 ms) is far below the relaxation time (2.4 s): dropping
    // inertia changes the plateau only through the tiny inertial filtering of the
    // oscillating torque.
    let omega = 2.0 * PI / 0.3;
    let model = pivot(omega, Coupling::Paper, Integrator::Overdamped, 0.01, 20.0);
    let mut provider = provider_for(loads(&model), &model.spin, 64).unwrap();
    let steady = model
        .steady_state(
            &model
                .period_average(provider.as_mut(), &[omega, -omega], 64)
                .unwrap(),
        )
        .unwrap();
    let run = model.simulate(provider.as_mut(), 0, &mut |_, _| {}).unwrap();
    let last: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time > 20.0 - 0.9 + 1e-9)
        .map(|s| s.beta)
        .collect();
    let mean = last.iter().sum::<f64>() / last.len() as f64;
    assert!(
        (mean - steady.pitch).abs() < 1e-3 * steady.pitch,
        "{mean} vs {}",
        steady.pitch
    );
}

#[test]
fn coupled_resistance_equals_the_resistance_matrix_of_the_flagella() {
    // Two code paths: the loads' resistance (used by the coupled model) and the grand
    // resistance matrix of the same two flagella about the same point.
    use flagella::dynamics::loads::{phase_response, LoadRequest};
    use flagella::hydro::{resistance_matrix, HydroSystem};
    let robot = Robot::paper();
    let model = HydroModel::Rss(RssOptions::default());
    let reference = flagella::Vec3::new(0.0, 0.0, -0.01);
    let request = LoadRequest {
        reference,
        resistance: true,
        check_condition: true,
    };
    let response = phase_response(&robot, &solver(model), &[0.4, -0.4], &request).unwrap();
    let system = HydroSystem::new(&model, &response.filaments, 1.0, faer::Par::Seq).unwrap();
    let k = resistance_matrix(&system, &reference).unwrap().matrix;
    let err = (response.resistance.unwrap() - k).norm() / k.norm();
    assert!(err < 1e-12, "resistance paths differ by {err:e}");
}

#[test]
fn from_the_plain_torque_balance_the_rss_pair_relaxes_to_the_mobility_weighted_one() {
    // The elastic pivot's rigid counterpart (coupled model, RSS with the rotlet correction)
    // as the Young's-modulus study runs it: the counter-rotating pair at 200 rpm, BDF2, dt 5
    // ms (60 steps a period), started at rest at the plain torque balance asin(<tau> / k).
    // Six periods later its period mean sits 2 % above that balance (the study's offset) for
    // two reasons, each checked: the steady state is the mobility-weighted balance
    // `<tau / c> / <1 / c>` (with RSS the pair's resistance to pitching varies with the
    // phase; `k <sin beta> = <tau> - <c beta'>`), and the start (at rest, where the periodic
    // pitch is below its mean) leaves a slow offset decaying as exp(-t / tau_c), tau_c 1.74 s
    // (six periods keep 36 % of it).
    let omega = 2.0 * PI / 0.3;
    let mut model = pivot(omega, Coupling::Coupled, Integrator::Bdf2, 5e-3, 1.8);
    let rss = HydroModel::Rss(RssOptions {
        rotlet_correction: true,
        ..RssOptions::default()
    });
    let direct = solver(rss).direct_loads(model.robot.clone(), model.load_request());
    let mut provider = provider_for(direct, &model.spin, 64).unwrap();
    let average = model
        .period_average(provider.as_mut(), &[omega, -omega], 64)
        .unwrap();
    let steady = model.steady_state(&average).unwrap();
    let plain = (average.torque_y / model.robot.head.righting_stiffness()).asin();
    model.setup.initial_pitch = plain;
    let run = model.simulate(provider.as_mut(), 0, &mut |_, _| {}).unwrap();
    let n = 60;
    let means: Vec<f64> = (0..6)
        .map(|k| {
            run.samples[1 + k * n..=(k + 1) * n]
                .iter()
                .map(|s| s.beta)
                .sum::<f64>()
                / n as f64
        })
        .collect();
    let [.., m4, m5, m6] = means[..] else {
        unreachable!()
    };
    // Aitken's extrapolation of a geometric approach, and its ratio.
    let limit = m6 - (m6 - m5).powi(2) / ((m6 - m5) - (m5 - m4));
    let ratio = (m6 - m5) / (m5 - m4);
    let q = (-0.3 / steady.time_constant).exp();
    // The start offset of the slow mode (its period-1 mean is (tau_c / P)(1 - q) of it) against
    // the start's distance from the periodic orbit at phase 0 (the end is at phase 0 too).
    let measured = (means[0] - limit) / (steady.time_constant / 0.3 * (1.0 - q));
    let end = run.samples.last().unwrap().beta;
    let predicted = plain - (end - m6 + limit);
    eprintln!(
        "period means {:?} deg; plain balance {:.4} deg, mobility-weighted {:.4} deg, \
         extrapolated {:.4} deg; ratio {ratio:.4} vs exp(-P / tau_c) {q:.4}; start offset {:.4} \
         deg, predicted {:.4} deg",
        means.iter().map(|m| m.to_degrees()).collect::<Vec<_>>(),
        plain.to_degrees(),
        steady.pitch.to_degrees(),
        limit.to_degrees(),
        measured.to_degrees(),
        predicted.to_degrees()
    );
    // The study's offset: 2 % above the plain balance after six periods (measured 2.1 %).
    assert!(
        (m6 / plain - 1.02).abs() < 5e-3,
        "{} vs {}",
        m6.to_degrees(),
        plain.to_degrees()
    );
    // The slow mode is the linearised relaxation (measured: the ratio 7e-4 from q).
    assert!((ratio - q).abs() < 5e-3, "{ratio} vs {q}");
    // Its limit is the mobility-weighted balance (1e-3 as the plateau test; measured 2.3e-4),
    // which is itself 0.9 % above the plain one.
    assert!(
        (limit - steady.pitch).abs() < 1e-3 * steady.pitch,
        "{limit} vs {}",
        steady.pitch
    );
    assert!(steady.pitch / plain - 1.0 > 5e-3, "{} vs {plain}", steady.pitch);
    // The start offset: the orbit's phase-0 value from the last period, without the head's
    // inertial response to the start at rest (about 4 %) and the slow mode's decay within a
    // period: within 10 % (measured 2 %).
    assert!(
        (measured / predicted - 1.0).abs() < 0.1,
        "{measured} vs {predicted}"
    );
}
