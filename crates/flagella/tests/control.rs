//! Attitude control (issue 5). Laws checked: the identified torque and thrust slopes are
//! exactly linear in the spin rate (Stokes linearity at the same phases); the linear model's
//! `A` is Hurwitz and `(A, b)` controllable; the steady-state formula `k sin(beta_ss) = G u`
//! matches the simulated plateau; the inverse problem's rates reproduce `beta_ref = 35 deg`
//! in the nonlinear RSS simulation within 0.5 deg when the motor allows them, and a
//! reference beyond the motor limit is refused with the largest reachable pitch; the CARE
//! solver agrees with the closed form and leaves a vanishing residual with a stable closed
//! loop; PID and LQR track steps and a ramp within the settling band in the stated time,
//! never exceed the motor's rate and acceleration limits, and reject a torque pulse; the
//! free swimmer (neutrally balanced) turns its axis to within 5 deg of a target and swims.

use crate::common;
use crate::common::control::limits;
use flagella::body::{Robot, SpinSchedule};
use flagella::control::lqr::{care, care_companion_closed_form, design, riccati_residual};
use flagella::control::*;
use flagella::dynamics::free::{FreeModel, FreeSetup};
use flagella::dynamics::integrator::Integrator;
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::DirectLoads;
use flagella::dynamics::pivot::{PivotModel, PivotSetup};
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RssOptions};
use flagella::FlagellaError;
use nalgebra::DMatrix;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn pivot(dt: f64, duration: f64) -> PivotModel {
    PivotModel {
        robot: Robot::paper(),
        coupling: Coupling::Paper,
        viscosity: 1.0,
        setup: PivotSetup::default(),
        spin: SpinSchedule::constant(&[0.0, 0.0]),
        time: TimeStepping {
            dt,
            duration,
            integrator: Integrator::Bdf2,
            output_every: 1,
        },
    }
}

fn loads(robot: &Robot, request: flagella::dynamics::loads::LoadRequest) -> DirectLoads {
    DirectLoads::new(
        robot.clone(),
        HydroModel::Rss(RssOptions::default()),
        1.0,
        0.005,
        request,
    )
}

fn identify(model: &PivotModel) -> Identification {
    let mut l = loads(&model.robot, model.load_request());
    Identification::identify(model, &mut l, &Actuation::paper(), &[10.0, 20.94], 32).unwrap()
}

fn options(controller: ControllerKind, reference: Reference, max: f64) -> ClosedLoopOptions {
    ClosedLoopOptions {
        actuation: Actuation::paper(),
        controller,
        reference,
        limits: limits(max),
        feedforward: true,
        sample_period: 0.01,
        sensor_noise_std: 0.0,
        rate_noise_std: 0.0,
        noise_seed: 1,
        disturbance: None,
        settle_tolerance: 0.5 * DEG,
        frame_every: 0,
    }
}

/// Mean pitch over the samples with `t > t0`.
fn mean_after(run: &ClosedLoopRun, t0: f64) -> f64 {
    let v: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time > t0 + 1e-9)
        .map(|s| s.beta)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn identified_model_is_linear_stable_and_its_steady_state_matches_the_plateau() {
    let model = pivot(0.01, 20.0);
    let id = identify(&model);
    eprintln!("{id:?}");
    // The period averages sample the same phases at every rate, so the fit is exact up to
    // rounding; the common mode has no pitching torque by the pair's mirror symmetry.
    assert!(id.linearity_deviation < 1e-9, "{}", id.linearity_deviation);
    assert!(id.common_gain.abs() < 1e-9 * id.differential_gain.abs());
    assert!(id.differential_gain > 0.0 && id.thrust_slope < 0.0);
    let ss = StateSpace::new(&model, &id);
    let eig = ss.eigenvalues();
    eprintln!("A = {} B = {:?} eig = {eig:?}", ss.a, ss.b);
    assert!(ss.is_stable() && ss.is_controllable());
    // Overdamped pair: -k/c (slow righting) and -c/I (head inertia), to O(k I / c^2).
    let (k, c, i) = (ss.stiffness, ss.damping, ss.inertia);
    assert!((eig[1].0 + k / c).abs() < 2.0 * (k / c) * (k * i / (c * c)));
    // Plateau at u = 20.94 rad/s (period 0.3 s = 30 steps) from the open loop.
    let u = 20.94;
    let beta_ss = ss.steady_state(u).unwrap();
    let run = simulate_pivot(
        &model,
        &mut loads(&model.robot, model.load_request()),
        &id,
        &options(ControllerKind::OpenLoop, Reference::constant(beta_ss), 30.0),
        &mut |_, _| {},
    )
    .unwrap();
    assert!((run.samples.last().unwrap().omega[0] - u).abs() < 1e-9);
    let period = 2.0 * std::f64::consts::PI / u;
    let plateau = mean_after(&run, 20.0 - 3.0 * period);
    eprintln!(
        "beta_ss formula {:.6} deg, linear {:.6} deg, simulated {:.6} deg",
        beta_ss / DEG,
        ss.linear_steady_state(u) / DEG,
        plateau / DEG
    );
    // Residual transient beta_ss exp(-20 k/c) ~ 1e-5 rad; the pitch ripple of the torque
    // oscillation averages out over whole periods; the mean of the ripple sampled at 30
    // points per period is exact to the BDF2 phase error O((omega dt)^2) of the ripple,
    // itself ~ amplitude/(c omega) ~ 1e-4 rad: 1e-4 rad bounds both.
    assert!((plateau - beta_ss).abs() < 1e-4, "{plateau} vs {beta_ss}");
}

#[test]
fn inverse_problem_for_35_deg_is_refused_at_30_rad_s_and_reproduced_at_150_rad_s() {
    let model = pivot(0.01, 20.0);
    let id = identify(&model);
    let k = model.robot.head.righting_stiffness();
    let d = model.robot.pair_spacing();
    let beta_ref = 35.0 * DEG;
    let err = inverse::solve(&id, k, d, beta_ref, &limits(30.0)).unwrap_err();
    let largest = inverse::max_reachable_pitch(&id, k, &limits(30.0));
    eprintln!("{err}");
    match &err {
        FlagellaError::Control(flagella::error::ControlError::Unreachable { message, achievable }) => {
            // The error carries the largest reachable pitch itself.
            assert_eq!(*achievable, Some(largest));
            assert!(
                message.contains(&format!("{:.3} deg", largest / DEG)),
                "{message}"
            );
            assert!(message.contains("control.max_spin_rate"));
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // The thrust limit binds when f_max / |K| < omega_max.
    let thrust_limited = MotorLimits {
        f_max: Some(0.01),
        ..limits(150.0)
    };
    assert!(inverse::solve(&id, k, d, beta_ref, &thrust_limited).is_err());
    let solution = inverse::solve(&id, k, d, beta_ref, &limits(150.0)).unwrap();
    eprintln!("{solution:#?}");
    assert!((id.differential_gain * solution.omega[0] - k * beta_ref.sin()).abs() < 1e-15);
    // Open loop at the computed rates in the nonlinear RSS simulation.
    let run = simulate_pivot(
        &model,
        &mut loads(&model.robot, model.load_request()),
        &id,
        &options(ControllerKind::OpenLoop, Reference::constant(beta_ref), 150.0),
        &mut |_, _| {},
    )
    .unwrap();
    let w = solution.omega[0];
    let period = 2.0 * std::f64::consts::PI / w;
    let plateau = mean_after(&run, 20.0 - 5.0 * period);
    eprintln!(
        "35 deg: u = {w:.3} rad/s, simulated plateau {:.4} deg",
        plateau / DEG
    );
    // The 0.5 deg; the residual transient 35 deg exp(-(20 - 0.6) k cos(35)/c) is
    // 0.04 deg (0.6 s spin-up at 200 rad/s^2).
    assert!((plateau - beta_ref).abs() < 0.5 * DEG);
    assert!(run.metrics.limits_respected);
}

#[test]
fn riccati_solver_agrees_with_the_closed_form_and_stabilises() {
    let model = pivot(0.01, 1.0);
    // Model numbers of the paper robot (no hydrodynamics needed for the solver check).
    let (i, c, k, g) = (3.1033e-5, 4.596e-3, 1.96e-3, 9.862e-6);
    let a = nalgebra::Matrix2::new(0.0, 1.0, -k / i, -c / i);
    let b = g / i;
    let (q1, q2, r) = (1.0 / (0.5 * DEG).powi(2), 10.0, 1.0 / 900.0);
    let closed = care_companion_closed_form(k / i, c / i, b, q1, q2, r);
    let ad = DMatrix::from_row_slice(2, 2, a.as_slice()).transpose();
    let bd = DMatrix::from_column_slice(2, 1, &[0.0, b]);
    let gd = &bd * bd.transpose() / r;
    let qd = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![q1, q2]));
    let p = care(&ad, &gd, &qd).unwrap();
    let res = riccati_residual(&ad, &gd, &qd, &p).norm() / qd.norm();
    let rel = (0..2)
        .flat_map(|r| (0..2).map(move |s| (r, s)))
        .map(|(r, s)| ((p[(r, s)] - closed[(r, s)]) / closed.norm()).abs())
        .fold(0.0, f64::max);
    eprintln!("P = {p} closed form = {closed} residual {res:e} rel {rel:e}");
    // Both are computed to rounding (the sign iteration converges quadratically).
    assert!(rel < 1e-9 && res < 1e-9);
    // With the integral state (no closed form): residual and closed-loop eigenvalues.
    let id = Identification {
        pattern: vec![1.0, -1.0],
        omegas: vec![10.0, 20.94],
        differential_gain: g,
        common_gain: 0.0,
        thrust_slope: -5.93e-4,
        paper_torque_gain: Some(1.3e-5),
        torque_oscillation_per_rate: 0.0,
        linearity_deviation: 0.0,
        damping: c,
    };
    let ss = StateSpace::new(&model, &id);
    let lqr = design(
        &ss,
        &LqrWeights {
            q_pitch: q1,
            q_rate: q2,
            q_integral: q1,
            r,
        },
    )
    .unwrap();
    eprintln!("K = {} eig {:?}", lqr.gain, lqr.closed_loop_eigenvalues);
    assert!(lqr.relative_residual < 1e-9);
    assert!(lqr.closed_loop_eigenvalues.iter().all(|e| e.0 < 0.0));
}

/// Steps 0 -> 5 deg, 5 -> 2 deg, a ramp 2 -> 6 deg over 6 s, a hold with a torque pulse;
/// all within the 8.68 deg reachable at 30 rad/s.
fn schedule() -> Reference {
    Reference {
        points: vec![
            (0.0, 5.0 * DEG),
            (8.0, 5.0 * DEG),
            (8.0, 2.0 * DEG),
            (14.0, 2.0 * DEG),
            (20.0, 6.0 * DEG),
            (28.0, 6.0 * DEG),
        ],
        interpolation: ReferenceInterpolation::Linear,
    }
}

fn closed_loop(controller: ControllerKind, noise: bool) -> ClosedLoopRun {
    let model = pivot(0.01, 28.0);
    let id = identify(&model);
    let mut o = options(controller, schedule(), 30.0);
    o.disturbance = Some(Disturbance {
        start: 22.0,
        end: 23.0,
        torque: 4e-5,
    });
    if noise {
        o.sample_period = 0.02;
        o.sensor_noise_std = 0.02 * DEG;
        o.rate_noise_std = 0.01;
    }
    let run = simulate_pivot(
        &model,
        &mut loads(&model.robot, model.load_request()),
        &id,
        &o,
        &mut |_, _| {},
    )
    .unwrap();
    for s in &run.metrics.segments {
        eprintln!(
            "{} [{:>4.1}, {:>4.1}) {} target {:.2} deg: settle {:?} s, overshoot {:?} %, steady {:.4} deg, max err {:.3} deg, peak {:.2}",
            controller.name(),
            s.start,
            s.end,
            s.kind,
            s.target / DEG,
            s.settling_time,
            s.overshoot_percent,
            s.steady_error / DEG,
            s.max_tracking_error / DEG,
            s.peak_spin_rate
        );
    }
    eprintln!("{:?}", run.metrics);
    run
}

fn max_error_between(run: &ClosedLoopRun, t0: f64, t1: f64) -> f64 {
    run.samples
        .iter()
        .filter(|s| s.time >= t0 && s.time <= t1)
        .fold(0.0, |m, s| m.max((s.beta - s.reference).abs()))
}

#[test]
fn closed_loop_pid_and_lqr_track_steps_and_ramp_and_reject_a_pulse() {
    let open = closed_loop(ControllerKind::OpenLoop, false);
    let pid = closed_loop(
        ControllerKind::Pid(PidGains {
            kp: 2000.0,
            ki: 850.0,
            kd: 0.0,
        }),
        true,
    );
    let lqr = closed_loop(
        ControllerKind::Lqr(LqrWeights {
            q_pitch: 1.0 / (0.5 * DEG).powi(2),
            q_rate: 0.0,
            q_integral: 1.0 / (0.5 * DEG).powi(2),
            r: 1.0 / 900.0,
        }),
        false,
    );
    let open_pulse = max_error_between(&open, 22.0, 28.0);
    for (name, run) in [("pid", &pid), ("lqr", &lqr)] {
        let m = &run.metrics;
        // Saturation never exceeded: applied |omega| <= 30 rad/s, |omega'| <= 200 rad/s^2.
        assert!(m.limits_respected && m.peak_spin_rate <= 30.0 + 1e-12, "{name}");
        assert!(m.peak_spin_acceleration <= 200.0 * (1.0 + 1e-9), "{name}");
        for s in &m.segments {
            match s.kind.as_str() {
                // Band 0.5 deg. The 3 deg and 5 deg steps are torque-limited: at 30 rad/s the
                // excess torque over the righting moment moves the overdamped head at
                // (G u_max - k sin beta)/c >= 1.6 deg/s, so a 5 deg step cannot settle much
                // before ~2 s (measured 1.8 s); 2.5 s is that bound with the last 0.5 deg
                // approached exponentially. Overshoot below 15 % of the step.
                "step" => {
                    let ts = s.settling_time.unwrap_or(f64::INFINITY);
                    assert!(ts <= 2.5, "{name}: {s:?}");
                    assert!(s.overshoot_percent.unwrap() < 15.0, "{name}: {s:?}");
                    assert!(s.steady_error.abs() < 0.1 * DEG, "{name}: {s:?}");
                }
                // The ramp (0.67 deg/s) is tracked inside the band throughout.
                "ramp" => assert!(s.max_tracking_error < 0.5 * DEG, "{name}: {s:?}"),
                _ => {}
            }
        }
        // The 4e-5 N m pulse (22-23 s) displaces the open loop by tau_d/(k cos) = 1.2 deg at
        // most (0.66 deg in its 1 s); feedback halves that and is back in the band 1.5 s
        // after the pulse.
        let pulse = max_error_between(run, 22.0, 28.0);
        eprintln!(
            "{name}: pulse max error {:.3} deg (open loop {:.3})",
            pulse / DEG,
            open_pulse / DEG
        );
        assert!(pulse < 0.6 * open_pulse && pulse < 0.5 * DEG, "{name}");
        assert!(max_error_between(run, 24.5, 28.0) < 0.5 * DEG, "{name}");
    }
    // The open loop is the slow reference: its 5 deg step takes longer than 5 s.
    assert!(open.metrics.segments[0].settling_time.unwrap() > 5.0);
}

#[test]
fn free_swimmer_turns_to_the_target_and_swims_along_it() {
    // Neutrally balanced (com_offset = 0): with the default 2 mm offset the righting couple
    // m g r_m = 1.96e-3 N m exceeds the largest turning torque at 30 rad/s (6.7e-4 N m) at
    // tilts beyond ~20 deg, so a 55 deg target could not be held.
    let mut robot = Robot::paper();
    robot.head.com_offset = 0.0;
    let model = FreeModel {
        robot: robot.clone(),
        coupling: Coupling::Paper,
        viscosity: 1.0,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&[0.0; 2]),
        time: TimeStepping::bdf2(0.01, 20.0, 10),
    };
    let mut l = loads(&robot, model.load_request());
    let map = FreeTurnMap::identify(&model, &mut l, &Actuation::paper(), 20.94, 32).unwrap();
    eprintln!("{map:?}");
    let options = common::control::feedback_towards_example_target(limits(30.0));
    let run = simulate_free(&model, &mut l, &map, &options, &mut |_, _| {}).unwrap();
    for s in run.samples.iter().step_by(10) {
        eprintln!(
            "t {:5.1} angle {:6.2} deg psi {:6.2} deg phase {} omega {:?}",
            s.time,
            s.angle_to_target / DEG,
            s.roll_error / DEG,
            s.phase,
            s.omega
        );
    }
    eprintln!(
        "aligned at {:?}, final angle {:.3} deg, swim distance {:.4} m, direction error {:?} deg",
        run.aligned_at,
        run.final_angle / DEG,
        run.swim_distance,
        run.swim_direction_error.map(|e| e / DEG)
    );
    assert!(run.final_angle < 5.0 * DEG);
    assert!(run.aligned_at.is_some() && run.swim_distance > 0.0);
    assert!(run.peak_spin_rate <= 30.0 + 1e-12 && run.peak_spin_acceleration <= 200.0 * (1.0 + 1e-9));
}
