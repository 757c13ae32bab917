//! The free-swimming head with elastic flagella (`setup = "free"` with `[flagellum.elastic]`,
//! docs/elastic.md "Free swimming"):
//! * the rigid limit: a very stiff elastic robot swims as the rigid free swimmer of the same
//!   configuration (RFT, `coupling = "coupled"`: head-only drag, the flagella resisting the
//!   motion through their own drag, as the rods do), converging at first order in dt;
//! * force balance: a stiff straight rod pulled by a tip force drags the head at the speed
//!   where the head's and the rod's drag balance the force; a robot at rest without motors
//!   and without a gravity couple stays at rest;
//! * bad input: a step beyond the coupling's limit, the overdamped integrator, rods heavier
//!   than the head.
//!
//! `cargo test --release --workspace --test integration elastic_free:: -- --nocapture` (about 1 s).

use flagella::config::RunConfig;
use flagella::dynamics::free::FreeSample;
use flagella::dynamics::simulation::SimulationRun;

fn run(source: &str) -> flagella::Result<Vec<FreeSample>> {
    let problem = RunConfig::from_toml(source)?.build()?;
    match problem.simulation().run(&mut |_, _| {})? {
        SimulationRun::Free { run, .. } => Ok(run.samples),
        _ => unreachable!("a free run"),
    }
}

const HEAD: &str = "setup = \"free\"\nmodel = \"rft-gray-hancock\"\ncoupling = \"coupled\"\n";

fn time(dt: f64, duration: f64) -> String {
    format!("[time]\ndt = {dt}\nduration = {duration}\noutput_every = 1\nvtk_every = 0\n")
}

/// A 1-turn helix of the paper's cross-section at `x_B = x` on the paper's head.
fn helix(x: f64, omega: f64, handedness: &str, phase: f64, elastic: &str) -> String {
    format!(
        "[[flagellum]]\nposition = [{x}, 0.0, 0.0215]\nomega = {omega}\nhandedness = \"{handedness}\"\n\
         phase = {phase}\naxial_length = 0.0318\n{elastic}\n"
    )
}

/// The mirror-symmetric pair: a right-handed helix at `x_B = +11 mm` turning at -20.94 rad/s
/// and its mirror image (left-handed, +20.94 rad/s, phase pi) at `-11 mm`. The axial torques
/// cancel, so the head does not spin about `z_B` and the edge-spin drag the rods carry (and
/// the rigid RFT model does not) enters only through the small wobble about `x_B`.
fn mirrored_pair(dt: f64, elastic: &str) -> String {
    format!(
        "{HEAD}{}{}{}",
        time(dt, 1.0),
        helix(0.011, -20.94, "right", 0.0, elastic),
        helix(-0.011, 20.94, "left", std::f64::consts::PI, elastic)
    )
}

/// Mean of `f` over the last motor period (0.3 s).
fn last_period(samples: &[FreeSample], f: impl Fn(&FreeSample) -> f64) -> f64 {
    let end = samples.last().unwrap().time;
    let window: Vec<f64> = samples
        .iter()
        .filter(|s| s.time > end - 0.3 + 1e-9)
        .map(f)
        .collect();
    window.iter().sum::<f64>() / window.len() as f64
}

/// A very stiff (E = 1e12 Pa, massless) elastic pair against the rigid free swimmer, 1 s (the
/// head's velocity relaxes in `m / D` of about 0.15 s), at dt 5 ms and 2.5 ms.
///
/// Tolerances from the discretisation: the partitioned coupling hands the head the rods'
/// wrench one step late, and the rods' backward Euler step moves them along the chord of
/// their turn (`omega dt / 2` behind the rigid helix's phase), both first order in dt, while
/// the rigid run is converged (its mean speed at 5 and 2.5 ms agrees to 1e-5). So every
/// difference must halve with dt (ratio 0.5 +- 0.1; 0.3 .. 0.6 for the speed, whose difference keeps a small constant
/// part): (i) the mean swimming speed over the
/// last motor period, whose first-order extrapolation to dt = 0 (`2 e(dt/2) - e(dt)`) must
/// vanish to 0.2 % (what remains is the rods' edge-spin drag on the wobble); (ii) the
/// oscillating wobble `W_x` and sway `V_y` after the transient, which a phase shift of at
/// most two steps at the motor rate bounds by `2 omega dt` times their largest value.
#[test]
fn a_very_stiff_elastic_robot_swims_free_as_the_rigid_one() {
    let steps = [5e-3, 2.5e-3];
    let runs: Vec<(Vec<FreeSample>, Vec<FreeSample>)> = steps
        .iter()
        .map(|&dt| {
            let rigid = run(&mirrored_pair(dt, "")).unwrap();
            let stiff = run(&mirrored_pair(dt, "[flagellum.elastic]\nyoungs_modulus = 1e12")).unwrap();
            assert_eq!(rigid.len(), stiff.len());
            (rigid, stiff)
        })
        .collect();
    let speed = last_period(&runs[1].0, |s| s.state.velocity.z);
    let coarse = last_period(&runs[0].0, |s| s.state.velocity.z);
    assert!(speed > 5e-3, "the robot swims: {speed}");
    assert!(
        (coarse / speed - 1.0).abs() < 1e-4,
        "rigid converged: {coarse} {speed}"
    );
    let mut errors = Vec::new();
    for (dt, (rigid, stiff)) in steps.iter().zip(&runs) {
        let error = last_period(stiff, |s| s.state.velocity.z) / speed - 1.0;
        let after: Vec<(&FreeSample, &FreeSample)> =
            rigid.iter().zip(stiff).filter(|(r, _)| r.time >= 0.5).collect();
        let largest =
            |f: &dyn Fn(&FreeSample) -> f64| after.iter().map(|(r, _)| f(r).abs()).fold(0.0, f64::max);
        let worst = |f: &dyn Fn(&FreeSample) -> f64| {
            after.iter().map(|(r, e)| (f(r) - f(e)).abs()).fold(0.0, f64::max)
        };
        let wx = |s: &FreeSample| s.state.angular_velocity.x;
        let vy = |s: &FreeSample| s.state.velocity.y;
        let bound = 2.0 * 20.94 * dt;
        let (dw, dv) = (worst(&wx) / largest(&wx), worst(&vy) / largest(&vy));
        println!(
            "dt {dt}: mean speed {:.6e} m/s (rigid {speed:.6e}, error {error:.3e}); max |dW_x| {:.3e} of {:.3e} rad/s, \
             max |dV_y| {:.3e} of {:.3e} m/s (bound 2 omega dt = {bound:.3e} of them)",
            last_period(stiff, |s| s.state.velocity.z),
            worst(&wx),
            largest(&wx),
            worst(&vy),
            largest(&vy)
        );
        assert!(dw < bound && dv < bound, "W_x {dw}, V_y {dv}, bound {bound}");
        // By symmetry: no spin about z_B, no sway along x_B.
        for (_, e) in &after {
            assert!(
                e.state.angular_velocity.z.abs() < 1e-6 * largest(&wx),
                "{:?}",
                e.state
            );
            assert!(e.state.velocity.x.abs() < 1e-6 * speed, "{:?}", e.state);
        }
        errors.push([error, dw, dv]);
    }
    let (e1, e2) = (errors[0], errors[1]);
    for k in 0..3 {
        let ratio = e2[k] / e1[k];
        println!(
            "difference {k} (speed, W_x, V_y): {:.4e} at 5 ms, {:.4e} at 2.5 ms, ratio {ratio:.3}",
            e1[k], e2[k]
        );
        // The speed's difference carries the constant remainder of the extrapolation below.
        let range = if k == 0 { 0.3..0.6 } else { 0.4..0.6 };
        assert!(range.contains(&ratio), "first order: {e1:?} {e2:?}");
    }
    println!(
        "mean speed extrapolated to dt = 0: {:.3e} of the rigid one",
        2.0 * e2[0] - e1[0]
    );
    assert!((2.0 * e2[0] - e1[0]).abs() < 2e-3, "extrapolated: {e1:?} {e2:?}");
}

/// A straight rod on the head's axis (`shape = "rod"`, L = 50 mm, E = 1e9 Pa, massless, no
/// motor) pulled along `z_B` by `tip_force = F`: the robot is force-free but for `F`, so after
/// the transient it drifts at `V = F / (D_z + C_t L_c)`, the head's drag `D_z` (head-only
/// factor) and the rod's RFT drag `C_t L_c` (tangential coefficient of Gray & Hancock with the
/// rod's length as wavelength, over its whole centre line `L_c = L n / (n - 1/2)` with `n`
/// edges: the free length plus the half edge behind the clamp). The lagged scheme's fixed
/// point is that balance exactly; the transient decays by `(m/dt - R)/(m/dt + D)` = 0.89 a
/// step here, below 1e-10 after 250 steps; the rod's axial stretch `F / (E A)` = 1.3e-7
/// lengthens its drag by at most that, so the tolerance is 1e-7 (measured -1.6e-8).
/// The rod's pull on the head is `D_z V`, and nothing turns (the wrench is on the axis).
#[test]
fn a_pulled_stiff_rod_drags_the_free_head_at_the_force_balance_speed() {
    let (force, length, radius, mu) = (1e-3, 0.05, 1.58e-3, 1.0);
    let source = format!(
        "{HEAD}[head]\ncom_offset = 0.0\n[discretization]\nsegment_length = 0.01\n{}\
         [[flagellum]]\nposition = [0.0, 0.0, 0.0215]\nshape = \"rod\"\nlength = {length}\nomega = 0.0\n\
         [flagellum.elastic]\nyoungs_modulus = 1e9\ntip_force = [0.0, 0.0, {force}]\n",
        time(0.02, 5.0)
    );
    let problem = RunConfig::from_toml(&source).unwrap().build().unwrap();
    let (d_t, _) = problem.robot.head.drag(mu, true);
    let samples = run(&source).unwrap();
    let last = samples.last().unwrap();
    // The rod's edges: the free length plus half an edge behind the clamp, in 0.01 m edges.
    let n = ((length + 0.005) / 0.01_f64).ceil();
    let centre_line = length * n / (n - 0.5);
    let c_t = 2.0 * std::f64::consts::PI * mu / ((2.0 * length / radius).ln() - 0.5);
    let expected = force / (d_t.z + c_t * centre_line);
    let v = last.state.velocity;
    println!(
        "V_z {:.10e} m/s, expected {expected:.10e} (D_z {:.4e}, C_t L_c {:.4e} N s/m); pull on the head {:.6e} N \
         against D_z V {:.6e} N; |W| {:.2e} rad/s",
        v.z,
        d_t.z,
        c_t * centre_line,
        last.force[0].z,
        d_t.z * v.z,
        last.state.angular_velocity.norm()
    );
    assert!((v.z / expected - 1.0).abs() < 1e-7, "{} {expected}", v.z);
    assert!((last.force[0].z / (d_t.z * v.z) - 1.0).abs() < 1e-8);
    for s in &samples {
        let (w, v) = (s.state.angular_velocity, s.state.velocity);
        assert!(
            w.norm() < 1e-12 && v.xy().norm() < 1e-12 * expected,
            "{:?}",
            s.state
        );
    }
    assert!(
        (last.state.position.z - last.time * expected).abs() < 0.2 * expected,
        "{:?}",
        last.state
    );
}

/// The paper's head with two soft helices (E = 3 MPa, density 1000 kg/m^3), motors off and no
/// gravity couple (`com_offset = 0`): nothing drives the robot, so it stays exactly at rest.
#[test]
fn a_robot_at_rest_without_motors_or_gravity_couple_stays_at_rest() {
    let elastic = "[flagellum.elastic]\nyoungs_modulus = 3e6\ndensity = 1000.0";
    let source = format!(
        "{HEAD}[head]\ncom_offset = 0.0\n{}{}{}",
        time(5e-3, 0.1),
        helix(0.011, 0.0, "right", 0.0, elastic),
        helix(-0.011, 0.0, "right", std::f64::consts::PI, elastic)
    );
    let samples = run(&source).unwrap();
    let worst = samples
        .iter()
        .flat_map(|s| {
            let st = s.state;
            st.position
                .iter()
                .chain(st.velocity.iter())
                .chain(st.angular_velocity.iter())
                .copied()
                .collect::<Vec<_>>()
        })
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let tip_motion = (samples.last().unwrap().tips[0] - samples[0].tips[0]).norm();
    println!("largest |x|, |V|, |W| over the run: {worst:.3e}; tip moved {tip_motion:.3e} m");
    assert!(worst < 1e-15, "{worst}");
    assert!(tip_motion < 1e-15, "{tip_motion}");
    assert_eq!(
        samples.last().unwrap().state.orientation,
        samples[0].state.orientation
    );
}

#[test]
fn the_free_coupling_refuses_long_steps_the_overdamped_head_and_heavy_rods() {
    let elastic = "[flagellum.elastic]\nyoungs_modulus = 3e6\ndensity = 1000.0";
    let source = |dt: f64, extra: &str, density: &str| {
        format!(
            "{HEAD}{}{extra}{}",
            time(dt, 0.1),
            helix(0.011, -20.94, "right", 0.0, &elastic.replace("1000.0", density))
        )
    };
    let expect = |source: &str, field: &str, words: &str| {
        let e = run(source).map(|_| ()).expect_err("refused");
        println!("{e}");
        assert_eq!(e.field(), Some(field), "{e}");
        assert!(e.to_string().contains(words), "{words} not in {e}");
    };
    // The paper's head with one 3-turn helix: 1 / lambda_max of a few ms; 0.02 s is within
    // the motor's 0.5 rad per step.
    let long = source(0.02, "", "1000.0").replace("axial_length = 0.0318", "axial_length = 0.0954");
    expect(&long, "time.dt", "time.dt <= 1 / lambda_max((M - M_rods)^-1 R)");
    expect(
        &source(1e-3, "integrator = \"overdamped\"\n", "1000.0"),
        "time.integrator",
        "inertia",
    );
    // 1e6 kg/m^3: the helix weighs 0.47 kg against the head's 0.1 kg.
    expect(
        &source(1e-3, "", "1e6"),
        "flagellum.elastic.density",
        "heavier than the head",
    );
    assert!(run(&source(1e-3, "", "1000.0")).is_ok());
}

/// `examples/elastic_free.toml` (the paper's robot with 3 MPa flagella swimming free) runs,
/// shortened to 0.05 s: it swims along its axis, the tips and gap are in the outputs.
#[test]
fn the_elastic_free_example_runs_shortened() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/elastic_free.toml");
    let source = std::fs::read_to_string(path)
        .unwrap()
        .replace("duration = 3.0", "duration = 0.05")
        .replace("vtk_every = 40", "vtk_every = 0");
    let problem = RunConfig::from_toml(&source).unwrap().build().unwrap();
    let result = problem.simulation().run(&mut |_, _| {}).unwrap();
    let header = result.timeseries().header;
    for column in ["tip1_x_m", "tip2_z_m", "min_gap_m", "velocity_body_z_m_s"] {
        assert!(header.iter().any(|h| h == column), "{column} in {header:?}");
    }
    let summary = result.summary_json();
    assert_eq!(
        summary["final_tip_position_m"].as_array().map(Vec::len),
        Some(2),
        "{summary}"
    );
    assert!(
        summary["distance_along_initial_axis_m"].as_f64().unwrap() > 0.0,
        "{summary}"
    );
}
