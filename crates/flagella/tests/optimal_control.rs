//! Optimal control of the free swimmer (issue 16). Laws checked: the planning model's torus
//! mean equals the line means of the identification when the loads of each flagellum depend
//! on its own phase only (RFT), converges spectrally in the phase samples, and its power
//! matrix is symmetric (Lorentz reciprocity) and positive definite (dissipation); the plans
//! meet the motor limits, respect the rigorous lower bound on the time, and the
//! energy-optimal plan is no more costly than the time-optimal one stretched to the same
//! horizon (a feasible competitor of a driftless system); applied open loop to the full
//! simulation the plan's attitude stays within the ripple bound of phase averaging; for the
//! target and limits of `examples/control_free.toml` the time-optimal plan aligns in at
//! most 0.8x the feedback law's time and the energy-optimal one uses at most 0.8x its
//! energy, both ending within 1 deg; the largest tilt that can be held with the 2 mm offset
//! follows from the torque balance, and a target beyond it is refused with that tilt.

use crate::common;
use flagella::body::{Robot, SpinSchedule};
use flagella::control::optimal::*;
use flagella::control::*;
use flagella::dynamics::free::{FreeModel, FreeSetup};
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::DirectLoads;
use flagella::dynamics::Coupling;
use flagella::hydro::{HydroModel, RftCoefficients, RssOptions};
use flagella::{FlagellaError, Vec3};
use nalgebra::UnitQuaternion;

const DEG: f64 = std::f64::consts::PI / 180.0;
const RFT: HydroModel = HydroModel::Rft(RftCoefficients::GrayHancock);

fn free_model(com_offset: f64, duration: f64) -> FreeModel {
    let mut robot = Robot::paper();
    robot.head.com_offset = com_offset;
    FreeModel {
        robot,
        coupling: Coupling::Paper,
        viscosity: 1.0,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&[0.0; 2]),
        time: TimeStepping::bdf2(0.01, duration, 10),
    }
}

fn loads(model: &FreeModel, hydro: HydroModel) -> DirectLoads {
    DirectLoads::new(model.robot.clone(), hydro, 1.0, 0.005, model.load_request())
}

fn rss() -> HydroModel {
    HydroModel::Rss(RssOptions::default())
}

fn limits() -> MotorLimits {
    common::control::limits(30.0)
}

fn options(objective: Objective, mpc: bool) -> OptimalOptions {
    OptimalOptions {
        actuation: Actuation::paper(),
        target: [1.0, 1.0, 1.0],
        waypoints: Vec::new(),
        limits: limits(),
        objective,
        horizon: None,
        sample_period: 0.01,
        align_tolerance: 2.0 * DEG,
        mpc,
        mpc_iterations: 2,
        min_horizon: 0.3,
        mpc_horizon: None,
        sensor_noise_std: 0.0,
        noise_seed: 1,
        identify_online: true,
        identification_window: 0.5,
        planning_mismatch: false,
        plan: PlanSettings::default(),
        seed_gains: [1.0, 1.0],
        frame_every: 0,
    }
}

fn relative(a: Vec3, b: Vec3) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn planning_model_is_the_phase_mean_reciprocal_and_dissipative() {
    let model = free_model(0.0, 1.0);
    let mut l = loads(&model, RFT);
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    // RFT: flagellum i's loads depend on phi_i only, so the torus mean of the columns equals
    // the mean along the lines of pure counter- and co-rotation (8 equispaced phases each).
    let map = FreeTurnMap::identify(&model, &mut l, &Actuation::paper(), 20.94, 8).unwrap();
    let rd = pm.rotation_per_pattern(&[1.0, -1.0]);
    let rc = pm.rotation_per_pattern(&[1.0, 1.0]);
    assert!(
        relative(rd, map.differential_rotation.into()) < 1e-12,
        "{rd} {map:?}"
    );
    assert!(relative(rc, map.common_rotation.into()) < 1e-12, "{rc} {map:?}");
    // No interaction in RFT: the power matrix is diagonal; positive.
    assert!(pm.power[(0, 1)].abs() < 1e-12 * pm.power[(0, 0)]);
    assert!(pm.power[(0, 0)] > 0.0 && pm.power[(1, 1)] > 0.0);
    // Spectral convergence in the phase samples: 8 and 16 agree.
    let fine = PlanningModel::tabulate(&model, &mut l, 16).unwrap();
    let d = (&fine.velocity_per_rate - &pm.velocity_per_rate).abs().max() / pm.velocity_per_rate.abs().max();
    eprintln!("RFT planning model, 8 vs 16 phase samples: {d:.2e}");
    assert!(d < 1e-8);
    // RSS: the interacting pair. Reciprocity makes the mean power matrix symmetric and
    // dissipation positive definite.
    let mut l = loads(&model, rss());
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    eprintln!(
        "RSS power {} asymmetry {:.1e} ripple {:?}",
        pm.power, pm.power_asymmetry, pm.ripple_angle
    );
    assert!(pm.power_asymmetry < 1e-6);
    let eig = pm.power.clone().symmetric_eigen().eigenvalues;
    assert!(eig.min() > 0.0, "{eig}");
}

#[test]
fn plans_meet_the_limits_and_the_energy_plan_beats_the_stretched_time_plan() {
    let model = free_model(0.0, 1.0);
    let mut l = loads(&model, rss());
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    let target = Vec3::new(1.0, 1.0, 1.0).normalize();
    let request = PlanRequest {
        model: &pm,
        start: UnitQuaternion::identity(),
        start_rates: vec![0.0; 2],
        target,
        limits: limits(),
    };
    let (fast, t_min) = mpc::first_plan(&request, &options(Objective::Time, false)).unwrap();
    let settings = PlanSettings::default();
    assert!(fast.reaches(&settings));
    let h = fast.spacing();
    for w in fast.rates.windows(2) {
        for j in 0..2 {
            assert!(w[1][j].abs() <= 30.0 + 1e-9);
            assert!((w[1][j] - w[0][j]).abs() <= 200.0 * h * (1.0 + 1e-6));
        }
    }
    // Rigorous lower bound: the axis turns at most at max |Omega_perp| (box corners).
    let rot = pm.rotation_per_rate();
    let corner = |s: f64| {
        let w = 30.0
            * (Vec3::new(rot[(0, 0)], rot[(1, 0)], rot[(2, 0)])
                + s * Vec3::new(rot[(0, 1)], rot[(1, 1)], rot[(2, 1)]));
        w.x.hypot(w.y)
    };
    let bound = target.z.acos() / corner(1.0).max(corner(-1.0));
    eprintln!("time-optimal {t_min:.3} s, lower bound {bound:.3} s");
    assert!(t_min >= bound && t_min < 1.5 * bound);
    // Energy-optimal over 1.5 T: the time plan stretched by 1.5 (rates / 1.5) follows the
    // same path (no drift with k = 0) and costs E / 1.5: the optimum is below.
    let (slow, _) = mpc::first_plan(&request, &options(Objective::Energy, false)).unwrap();
    assert!((slow.duration - 1.5 * t_min).abs() < 1e-9 && slow.reaches(&settings));
    eprintln!(
        "energy {:.4} J vs stretched {:.4} J",
        slow.energy,
        fast.energy / 1.5
    );
    assert!(slow.energy <= fast.energy / 1.5 * (1.0 + 1e-6));
}

#[test]
fn open_loop_plan_predicts_the_full_simulation_within_the_ripple_bound() {
    // RFT plant and planning model: phase averaging is the only approximation. The bound:
    // the ripple antiderivatives (one per motor), the head's inertial lag |Omega| J/c and
    // one step of the first-order integrator |Omega| dt.
    let model = free_model(0.0, 19.0);
    let mut l = loads(&model, RFT);
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    let time_optimal = options(Objective::Time, false);
    let run = simulate_optimal(&model, &mut l, &pm, &time_optimal, &mut |_, _| {}).unwrap();
    let omega_max = run
        .plan
        .rates
        .iter()
        .map(|w| pm.body_velocity(w, &UnitQuaternion::identity()).1.norm())
        .fold(0.0, f64::max);
    let bound = pm.ripple_angle.iter().sum::<f64>() + omega_max * (pm.inertial_time + model.time.dt);
    let worst = run
        .run
        .samples
        .iter()
        .zip(&run.predicted_axis)
        .map(|(s, p)| p.dot(&s.state.axis()).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    eprintln!(
        "plan {:.2} s: largest plan-vs-simulation deviation {:.3} deg, bound {:.3} deg; final {:.3} deg",
        run.plan.duration,
        worst / DEG,
        bound / DEG,
        run.run.final_angle / DEG
    );
    assert!(worst <= bound);
    assert!(run.run.final_angle < 1.0 * DEG);
}

#[test]
fn optimal_plans_beat_the_feedback_law_on_the_example() {
    // examples/control_free.toml: neutrally balanced, target (1, 1, 1), 30 rad/s, 200 rad/s^2.
    let model = free_model(0.0, 20.0);
    let mut l = loads(&model, rss());
    let map = FreeTurnMap::identify(&model, &mut l, &Actuation::paper(), 20.94, 32).unwrap();
    let feedback = common::control::feedback_towards_example_target(limits());
    let fb = simulate_free(&model, &mut l, &map, &feedback, &mut |_, _| {}).unwrap();
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    let time_optimal = options(Objective::Time, false);
    let fast = simulate_optimal(&model, &mut l, &pm, &time_optimal, &mut |_, _| {}).unwrap();
    let energy_optimal = options(Objective::Energy, false);
    let slow = simulate_optimal(&model, &mut l, &pm, &energy_optimal, &mut |_, _| {}).unwrap();
    let t_fb = fb.aligned_at.unwrap();
    let e_fb = fb.energy_to_align.unwrap();
    eprintln!(
        "feedback: aligned {t_fb:.2} s, energy to align {e_fb:.4} J (run {:.4} J); time-optimal: {:?} s, {:.3} deg; energy-optimal: {:.4} J, {:.3} deg",
        fb.energy,
        fast.run.aligned_at,
        fast.run.final_angle / DEG,
        slow.run.energy,
        slow.run.final_angle / DEG
    );
    assert!(fast.run.aligned_at.unwrap() <= 0.8 * t_fb);
    // The whole energy-optimal run against the feedback law's turn alone (its swimming
    // afterwards left out).
    assert!(slow.run.energy <= 0.8 * e_fb);
    assert!(fast.run.final_angle < 1.0 * DEG && slow.run.final_angle < 1.0 * DEG);
    for r in [&fast.run, &slow.run] {
        assert!(r.peak_spin_rate <= 30.0 + 1e-9 && r.peak_spin_acceleration <= 200.0 * (1.0 + 1e-9));
    }
}

#[test]
fn the_largest_held_tilt_follows_from_the_torque_balance() {
    // Paper coupling: Omega = 0 iff the mean spin torque cancels the couple,
    // W_rot omega = -k z_B x up_B. Independent check: along the box boundary (one motor at
    // the limit) the torques with no z_B part; the largest of them is k sin(theta_max).
    let model = free_model(2e-3, 1.0);
    let mut l = loads(&model, rss());
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    let balance = largest_hold_tilt(&pm, &limits()).unwrap();
    let t = |j: usize| {
        Vec3::new(
            pm.wrench_per_rate[(3, j)],
            pm.wrench_per_rate[(4, j)],
            pm.wrench_per_rate[(5, j)],
        )
    };
    let mut best: f64 = 0.0;
    for (fixed, free) in [(0usize, 1usize), (1, 0)] {
        for sign in [-1.0, 1.0] {
            // T_z = 0 on the edge omega_fixed = +-30 fixes omega_free.
            let w_free = -sign * 30.0 * t(fixed).z / t(free).z;
            if w_free.abs() <= 30.0 {
                best = best.max((sign * 30.0 * t(fixed) + w_free * t(free)).norm());
            }
        }
    }
    let k = model.robot.head.righting_stiffness();
    let expected = (best / k).min(1.0).asin();
    eprintln!(
        "largest held tilt {:.3} deg (torque balance {:.3} deg)",
        balance.largest_tilt / DEG,
        expected / DEG
    );
    assert!((balance.largest_tilt - expected).abs() < 1e-9);
    assert!(balance.largest_tilt > 15.0 * DEG && balance.largest_tilt < 25.0 * DEG);
    // A target beyond it is refused with the largest tilt.
    let mut far = options(Objective::Time, false);
    far.target = [1.0, 1.0, 1.0];
    match simulate_optimal(&model, &mut l, &pm, &far, &mut |_, _| {}) {
        Err(FlagellaError::Control(flagella::error::ControlError::Unreachable { achievable, message })) => {
            assert!(message.contains("largest tilt"), "{message}");
            assert_eq!(achievable, Some(balance.largest_tilt));
        }
        other => panic!("{:?}", other.map(|r| r.run.final_angle)),
    }
    // So is a waypoint beyond it, naming its place in the list.
    far.waypoints = vec![[0.0, 0.1, 1.0], [1.0, 1.0, 1.0]];
    match simulate_optimal(&model, &mut l, &pm, &far, &mut |_, _| {}) {
        Err(FlagellaError::Control(flagella::error::ControlError::Unreachable { message, .. })) => {
            assert!(message.starts_with("control.waypoints[1]"), "{message}");
        }
        other => panic!("{:?}", other.map(|r| r.run.final_angle)),
    }
}

#[test]
fn optimal_controller_config() {
    use flagella::config::ControlConfig;
    let c = ControlConfig::from_toml("[control]\ncontroller = \"optimal\"\n").unwrap();
    assert_eq!(c.build().unwrap_err().field(), Some("control.controller"));
    let c = ControlConfig::from_toml(
        "setup = \"free\"\n[control]\ncontroller = \"optimal\"\nobjective = \"energy\"\nhorizon = 12.0\n",
    )
    .unwrap();
    let p = c.build().unwrap();
    let o = p.optimal.unwrap();
    assert_eq!(o.objective, Objective::Energy);
    assert_eq!(o.horizon, Some(12.0));
    let c =
        ControlConfig::from_toml("setup = \"free\"\n[control]\ncontroller = \"optimal\"\nhorizon = -1.0\n")
            .unwrap();
    assert_eq!(c.build().unwrap_err().field(), Some("control.horizon"));
    assert!(ControlConfig::from_toml("setup = \"free\"\n[control]\nobjective = \"fast\"\n").is_err());
    // Waypoints: directions [x, y, z]; a zero one, a short row or another controller is
    // refused naming the key.
    let free = |keys: &str| ControlConfig::from_toml(&format!("setup = \"free\"\n[control]\n{keys}\n"));
    let p = free("controller = \"optimal\"\nwaypoints = [[0.1, 0.0, 1.0], [0.0, 0.1, 1.0]]")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(p.optimal.unwrap().waypoints.len(), 2);
    let e = free("controller = \"optimal\"\nwaypoints = [[0.1, 0.0, 1.0], [0.0, 0.0, 0.0]]")
        .unwrap()
        .build()
        .unwrap_err();
    assert_eq!(e.field(), Some("control.waypoints[1]"), "{e}");
    let e = free("waypoints = [[0.1, 0.0, 1.0]]")
        .unwrap()
        .build()
        .unwrap_err();
    assert_eq!(e.field(), Some("control.waypoints"), "{e}");
    let e = free("controller = \"optimal\"\nwaypoints = [[0.1, 1.0]]").unwrap_err();
    assert!(e.to_string().contains("waypoints"), "{e}");
    // The examples of docs/optimal_control.md build: RFT planning, and four waypoints.
    for (name, waypoints) in [("control_optimal_rft.toml", 0), ("control_waypoints.toml", 4)] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name);
        let text = std::fs::read_to_string(&path).unwrap();
        let o = ControlConfig::from_toml(&text)
            .unwrap()
            .build()
            .unwrap()
            .optimal
            .unwrap();
        assert_eq!(o.waypoints.len(), waypoints, "{name}");
    }
}

#[test]
#[ignore = "issue 16 Must show, passes: 1600 RSS steps and 1600 re-plans take ~40 s idle (7 min on a loaded machine), beyond the CI budget; run with --ignored (docs/optimal_control.md section 4)"]
fn mpc_on_the_rft_model_aligns_the_rss_plant_by_identifying_the_rate_map_online() {
    // Model mismatch: plans on RFT (no interaction: the pair tilts about y_B), the plant is
    // RSS (the interacting pair tilts about (-0.89, 0.45, 0) at twice the rate), with
    // sensor noise. The online estimate of the rate map must approach the RSS planning
    // model's (an independent tabulation of the plant's loads), and the loop must align.
    let model = free_model(0.0, 16.0);
    let mut plant = loads(&model, rss());
    let mut rft = loads(&model, RFT);
    let pm_rft = PlanningModel::tabulate(&model, &mut rft, 8).unwrap();
    let pm_rss = PlanningModel::tabulate(&model, &mut plant, 8).unwrap();
    let mut o = options(Objective::Time, true);
    o.sensor_noise_std = 0.002;
    o.planning_mismatch = true;
    let run = simulate_optimal(&model, &mut plant, &pm_rft, &o, &mut |_, _| {}).unwrap();
    let identified = run.identified_rotation.clone().unwrap();
    let truth = pm_rss.rotation_per_rate();
    let prior = pm_rft.rotation_per_rate();
    let err = |b: &nalgebra::DMatrix<f64>| {
        let d = b * nalgebra::DVector::from_vec(vec![1.0, -1.0])
            - &truth * nalgebra::DVector::from_vec(vec![1.0, -1.0]);
        d.norm() / (&truth * nalgebra::DVector::from_vec(vec![1.0, -1.0])).norm()
    };
    let trace: Vec<String> = run
        .run
        .samples
        .iter()
        .filter(|s| (s.time + 1e-9).fract() < 0.05)
        .map(|s| format!("{:.0}:{:.2}", s.time, s.angle_to_target / DEG))
        .collect();
    eprintln!("angle to target by second (deg): {}", trace.join(" "));
    eprintln!(
        "RFT plans on the RSS plant, online identification: aligned {:?} s, final {:.3} deg, {} replans ({} nominal); tilt map error {:.3} (prior {:.3})\nidentified {identified}\nRSS {truth}",
        run.run.aligned_at,
        run.run.final_angle / DEG,
        run.replans,
        run.nominal_replans,
        err(&identified),
        err(&prior)
    );
    assert!(run.run.aligned_at.is_some() && run.run.final_angle < 2.0 * DEG);
    assert!(err(&identified) < 0.1 && err(&prior) > 0.5);
}

#[test]
fn the_reachability_map_reaches_the_cap_and_refuses_beyond_it() {
    // RFT for speed: theta_max from the torque balance (9.55 deg with RFT); inside, a
    // time-optimal time at least the rigorous bound theta / max |Omega_perp|; outside, none.
    use flagella::studies::figures::{reachable_directions, FigureContext};
    let ctx = FigureContext {
        model: RFT,
        ..FigureContext::default()
    };
    let map = reachable_directions(&ctx, &[0.0, 6.0, 30.0], &[0.0, 90.0]).unwrap();
    let tilt = map.balance.largest_tilt;
    eprintln!("RFT map: theta_max {:.3} deg, times {:?}", tilt / DEG, map.time);
    assert!(tilt > 6.0 * DEG && tilt < 30.0 * DEG);
    assert_eq!(map.time[0], vec![Some(0.0), Some(0.0)]);
    assert!(map.time[2].iter().all(Option::is_none));
    for t in &map.time[1] {
        let t = t.expect("6 deg is inside the cap");
        // The axis turns at most at 30 rad/s times the pair's tilt rate plus the couple's.
        assert!(t > 6.0 * DEG / (30.0 * 2.4e-3 * 2.0) && t < 60.0, "{t}");
    }
    assert_eq!(map.failed, 0);
    assert!(map
        .checks()
        .iter()
        .all(|c| c.verdict == flagella::studies::figures::Verdict::Agrees));
}

#[test]
fn waypoints_are_reached_in_turn_each_leg_planned_from_where_the_last_ended() {
    // RFT plant and planning model, open loop: three directions 5-10 deg apart, each leg
    // planned from the state where the axis came within the tolerance of the previous one.
    // Each leg takes at least the rigorous bound (angle less the tolerance over the fastest
    // turn rate), the legs follow each other, and the last ends on its waypoint.
    let model = free_model(0.0, 6.0);
    let mut l = loads(&model, RFT);
    let pm = PlanningModel::tabulate(&model, &mut l, 8).unwrap();
    // RFT tilts about y_B only (rolling is slow), so the legs stay in the x-z plane.
    let towards_x = |deg: f64| [(deg * DEG).sin(), 0.0, (deg * DEG).cos()];
    let mut o = options(Objective::Time, false);
    o.waypoints = vec![towards_x(5.0), towards_x(10.0), [0.0, 0.0, 1.0]];
    let run = simulate_optimal(&model, &mut l, &pm, &o, &mut |_, _| {}).unwrap();
    let legs = &run.waypoints;
    eprintln!("waypoints: {legs:?}, final {:.3} deg", run.run.final_angle / DEG);
    let rot = pm.rotation_per_rate();
    let tilt = 30.0 * (rot[(0, 0)].hypot(rot[(1, 0)]) + rot[(0, 1)].hypot(rot[(1, 1)]));
    let mut from = Vec3::z();
    let mut last = 0.0;
    for (i, leg) in legs.iter().enumerate() {
        let to = Vec3::from(leg.direction);
        let reached = leg
            .reached_at_s
            .unwrap_or_else(|| panic!("waypoint {i} not reached"));
        let started = leg.started_at_s.unwrap();
        assert!(started >= last && reached > started, "{leg:?}");
        // Within the tolerance already at the start: none needed.
        let needed = (from.angle(&to) - o.align_tolerance).max(0.0) / tilt;
        assert!(
            reached - started >= needed - 0.02,
            "leg {i}: {leg:?}, bound {needed}"
        );
        from = to;
        last = reached;
    }
    assert_eq!(run.run.aligned_at.map(|t| t <= last + 1e-9), Some(true));
    assert!(run.run.final_angle < 1.0 * DEG);
    assert!(run
        .waypoint_index
        .windows(2)
        .all(|w| w[1] == w[0] || w[1] == w[0] + 1));
    assert_eq!(run.waypoint_index.last(), Some(&2));
}
