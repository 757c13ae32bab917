//! Elastic flagella through the configuration and the one simulation API
//! (`[flagellum.elastic]`, `Simulation::run`, docs/elastic.md):
//! * bad input names the key and the allowed range (modulus, Poisson ratio, density, shape
//!   and length, mixed rigid/elastic robots, a time step the scheme cannot take);
//! * the rigid limit: a very stiff elastic helix on the clamped head gives the rigid RSS
//!   thrust and torque of the same configuration without `[flagellum.elastic]` within 0.5 %;
//! * a cantilever rod under `tip_force` deflects `F L^3 / (3 E I)` and loads the head with
//!   the tip force and its moment;
//! * runs are deterministic, and the outputs carry the tips and the ParaView arrays.

use flagella::config::RunConfig;
use flagella::dynamics::simulation::SimulationRun;
use flagella::FlagellaError;
use std::f64::consts::PI;

/// One flagellum on the paper's head (top face at z = 21.5 mm), `extra` keys appended to its
/// table and `elastic` as its `[flagellum.elastic]` (none when empty).
fn config(head: &str, table: &str, elastic: &str) -> String {
    let elastic = if elastic.is_empty() {
        String::new()
    } else {
        format!("[flagellum.elastic]\n{elastic}\n")
    };
    format!("{head}\n[[flagellum]]\nposition = [0.0, 0.0, 0.0215]\n{table}\n{elastic}")
}

const CLAMPED: &str =
    "setup = \"clamped\"\nmodel = \"rss\"\n[time]\ndt = 1e-3\nduration = 0.06\nvtk_every = 0";

fn run(source: &str) -> flagella::Result<SimulationRun> {
    let problem = RunConfig::from_toml(source)?.build()?;
    problem.simulation().run(&mut |_, _| {})
}

fn error(source: &str) -> FlagellaError {
    run(source)
        .map(|_| ())
        .expect_err("the configuration should be refused")
}

fn expect(source: &str, field: &str, words: &str) {
    let e = error(source);
    assert_eq!(e.field(), Some(field), "{e}");
    assert!(e.to_string().contains(words), "{field}: `{words}` not in: {e}");
}

#[test]
fn bad_elastic_input_names_the_key_and_the_range() {
    let c = |elastic: &str| config(CLAMPED, "omega = 20.94", elastic);
    expect(
        &c("youngs_modulus = 0.0"),
        "flagellum[0].elastic.youngs_modulus",
        "> 0 Pa",
    );
    expect(
        &c("youngs_modulus = -3e6"),
        "flagellum[0].elastic.youngs_modulus",
        "> 0 Pa",
    );
    expect(
        &c("poisson_ratio = 0.5"),
        "flagellum[0].elastic.youngs_modulus",
        "required",
    );
    expect(
        &c("youngs_modulus = 3e6\npoisson_ratio = 0.6"),
        "flagellum[0].elastic.poisson_ratio",
        "(-1, 0.5]",
    );
    expect(
        &c("youngs_modulus = 3e6\npoisson_ratio = -1.0"),
        "flagellum[0].elastic.poisson_ratio",
        "(-1, 0.5]",
    );
    expect(
        &c("youngs_modulus = 3e6\ndensity = -1.0"),
        "flagellum[0].elastic.density",
        ">= 0 kg/m^3",
    );
    expect(
        &c("youngs_modulus = 3e6\ntip_force = [0.0, nan, 0.0]"),
        "flagellum[0].elastic.tip_force[1]",
        "finite",
    );
    // A step in which the motor turns more than half a radian.
    let fast = config(
        &CLAMPED.replace("dt = 1e-3", "dt = 0.05"),
        "omega = 20.94",
        "youngs_modulus = 3e6",
    );
    expect(&fast, "time.dt", "time.dt <= 2.3878e-2 s");
    // Shapes: (flagellum keys, elastic keys, the key the error names, what it says).
    for (flagellum, elastic, key, message) in [
        ("shape = \"rod\"", "", "flagellum[0].length", "required"),
        (
            "shape = \"rod\"\nlength = 0.1",
            "",
            "flagellum[0].shape",
            "[flagellum.elastic]",
        ),
        (
            "length = 0.1",
            "youngs_modulus = 3e6",
            "flagellum[0].length",
            "shape = \"rod\"",
        ),
        (
            "shaft_length = 0.0",
            "youngs_modulus = 3e6",
            "flagellum[0].shaft_length",
            "> 0 m",
        ),
    ] {
        expect(&config(CLAMPED, flagellum, elastic), key, message);
    }
    // Mixed rigid and elastic flagella.
    let mixed = format!(
        "{}\n[[flagellum]]\nposition = [0.0, 0.0, -0.0215]\ndirection = [0.0, 0.0, -1.0]\n",
        config(CLAMPED, "", "youngs_modulus = 3e6")
    );
    expect(&mixed, "flagellum[1].elastic", "every flagellum");
    // Unknown keys are parse errors with the line.
    let e = error(&c("youngs_modulus = 3e6\nyoung = 1.0"));
    assert!(e.to_string().contains("young"), "{e}");
}

/// Thrust and axial torque of a 2-turn helix at 20.94 rad/s, elastic (E = 1e12 Pa) against
/// the rigid run of the same configuration (with the rotlet correction, the rods' edge-spin
/// drag), both at t = 0.06 s, at dt = 1 ms (60 steps) and 0.5 ms (120 steps).
///
/// Backward Euler moves the rod by the chord of each step, so its node velocities point
/// `omega dt / 2` behind the rigid helix's tangential ones: the loads' lateral parts, which
/// turn with the helix, lag by that angle (0.0105 rad at 1 ms) while the axial thrust and
/// torque do not. So the whole vectors converge at first order in dt (halving dt halves
/// their difference), within 0.5 % at 0.5 ms, and thrust and axial torque agree within 0.5 %
/// at both steps.
#[test]
fn a_very_stiff_elastic_helix_on_the_clamped_head_gives_the_rigid_rss_loads() {
    let table = "axial_length = 0.0636\nomega = 20.94";
    // The rods carry the drag of each edge's spin about its tangent, which the rigid RSS
    // model adds as its rotlet correction.
    let head = format!("{CLAMPED}\n[discretization]\nrotlet_correction = true");
    let last = |r: &SimulationRun| match r {
        SimulationRun::Clamped { run, .. } => run.samples.last().unwrap().clone(),
        _ => unreachable!(),
    };
    let rigid = last(&run(&config(&head, table, "")).unwrap());
    assert!(rigid.force[0].z.abs() > 1e-3, "the helix pushes");
    // (relative whole-force, whole-torque differences) at `dt`.
    let differences = |dt: f64| {
        let head = head.replace("dt = 1e-3", &format!("dt = {dt:e}"));
        let elastic = last(&run(&config(&head, table, "youngs_modulus = 1e12")).unwrap());
        assert!(
            (rigid.time - elastic.time).abs() < 1e-12,
            "{} vs {}",
            rigid.time,
            elastic.time
        );
        println!(
            "dt {dt:e}: force rigid {:?}, elastic {:?}",
            rigid.force[0], elastic.force[0]
        );
        println!(
            "dt {dt:e}: torque rigid {:?}, elastic {:?}",
            rigid.torque[0], elastic.torque[0]
        );
        assert!((elastic.force[0].z / rigid.force[0].z - 1.0).abs() < 5e-3);
        assert!((elastic.torque[0].z / rigid.torque[0].z - 1.0).abs() < 5e-3);
        (
            (elastic.force[0] - rigid.force[0]).norm() / rigid.force[0].norm(),
            (elastic.torque[0] - rigid.torque[0]).norm() / rigid.torque[0].norm(),
        )
    };
    let (force_1ms, torque_1ms) = differences(1e-3);
    let (force_half, torque_half) = differences(5e-4);
    println!("whole-vector differences: force {force_1ms:.3e} -> {force_half:.3e}, torque {torque_1ms:.3e} -> {torque_half:.3e}");
    assert!(
        force_half < 5e-3 && torque_half < 5e-3,
        "{force_half:e} {torque_half:e}"
    );
    // First order: the ratio is 1/2 up to the dt-independent discretisation difference and
    // the O(dt^2) terms.
    for ratio in [force_half / force_1ms, torque_half / torque_1ms] {
        assert!((0.4..0.65).contains(&ratio), "ratio {ratio}");
    }
}

/// A straight cantilever (L = 0.1 m, r = 1 mm, E = 1 MPa, 5 mm segments) with a transverse
/// tip force F = 1e-6 N on the clamped head, RFT drag, backward Euler with dt = 100 s
/// (`sigma dt` about 4.5 for the first mode) until it rests: the tip deflects
/// `F L^3 / (3 E I)` within 1 % (discretisation error 6e-4, geometric nonlinearity
/// `(delta/L)^2` about 2e-5), and the head carries the tip force and its moment.
#[test]
fn a_cantilever_under_its_tip_force_deflects_f_l3_over_3ei() {
    let head = "setup = \"clamped\"\nmodel = \"rft-gray-hancock\"\n[time]\ndt = 100.0\nduration = 3000.0\nvtk_every = 0";
    let table = "shape = \"rod\"\nlength = 0.1\nfilament_radius = 0.001";
    let force = 1e-6;
    let source = config(
        head,
        table,
        &format!("youngs_modulus = 1e6\ndensity = 1000.0\ntip_force = [{force}, 0.0, 0.0]"),
    );
    let SimulationRun::Clamped { run, summary } = run(&source).unwrap() else {
        unreachable!()
    };
    let ei = 1e6 * PI * 1e-12 / 4.0;
    let expected = force * 0.1f64.powi(3) / (3.0 * ei);
    let tip = summary.rods.final_tip_position.unwrap()[0];
    println!("tip deflection {:.6e} m, F L^3/(3 EI) = {expected:.6e} m", tip[0]);
    assert!((tip[0] / expected - 1.0).abs() < 1e-2);
    assert!((tip[2] - (0.0215 + 0.1)).abs() < 1e-2 * 0.1);
    let last = run.samples.last().unwrap();
    assert!(
        (last.force[0].x / force - 1.0).abs() < 1e-6,
        "{:?}",
        last.force[0]
    );
    let moment = last.tips[0].cross(&flagella::Vec3::new(force, 0.0, 0.0));
    assert!(
        (last.torque[0] - moment).norm() < 1e-6 * moment.norm(),
        "{:?}",
        last.torque[0]
    );
}

/// Two elastic helices (RSS, all rods interacting): the same run twice gives the same
/// numbers bit for bit, in the time series (with its tip columns) and the ParaView frames
/// (deformed rods with `twist` and `curvature`).
#[test]
fn elastic_runs_are_deterministic_and_write_tips_and_rod_arrays() {
    let head = "setup = \"clamped\"\nmodel = \"rss\"\n[time]\ndt = 1e-3\nduration = 0.01\nvtk_every = 5";
    let pair = |x: f64, w: f64| {
        format!(
            "[[flagellum]]\nposition = [{x}, 0.0, 0.0215]\naxial_length = 0.0318\nomega = {w}\n\
             [flagellum.elastic]\nyoungs_modulus = 3e6\ndensity = 1000.0\n"
        )
    };
    let source = format!("{head}\n{}{}", pair(0.011, 20.94), pair(-0.011, -20.94));
    let a = run(&source).unwrap();
    let b = run(&source).unwrap();
    let (ta, tb) = (a.timeseries(), b.timeseries());
    assert_eq!(ta.header, tb.header);
    assert_eq!(ta.rows, tb.rows);
    for column in [
        "tip1_x_m", "tip1_y_m", "tip1_z_m", "tip2_x_m", "tip2_y_m", "tip2_z_m",
    ] {
        assert!(
            ta.header.iter().any(|h| h == column),
            "{column} in {:?}",
            ta.header
        );
    }
    assert_eq!(a.summary_json(), b.summary_json());
    let tips = a.summary_json()["final_tip_position_m"].clone();
    assert_eq!(tips.as_array().map(Vec::len), Some(2), "{tips}");
    let frames = a.frames();
    assert_eq!(frames.len(), 3);
    let last = frames.last().unwrap();
    for scalars in &last.point_scalars {
        let names: Vec<&str> = scalars.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["twist", "curvature"]);
        // The helix's curvature R / (R^2 + (p / 2 pi)^2) = 96 1/m at the interior nodes.
        let curvature = &scalars[1].1;
        let mid = curvature[curvature.len() / 2];
        assert!((mid - 96.0).abs() < 5.0, "{mid}");
    }
    for (fa, fb) in frames.iter().zip(b.frames()) {
        assert_eq!(fa.filaments, fb.filaments);
        assert_eq!(fa.point_scalars, fb.point_scalars);
    }
    // The rigid robot's outputs have no tip columns.
    let rigid = run(&source.replace(
        "[flagellum.elastic]\nyoungs_modulus = 3e6\ndensity = 1000.0\n",
        "",
    ))
    .unwrap();
    assert!(!rigid.timeseries().header.iter().any(|h| h.starts_with("tip")));
    assert!(rigid.summary_json().get("final_tip_position_m").is_none());
}
