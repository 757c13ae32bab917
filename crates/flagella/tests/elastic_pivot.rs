//! Elastic flagella on the pivot (`setup = "pivot"` with `[flagellum.elastic]`,
//! docs/elastic.md "In the simulation"):
//! * the rigid limit: a very stiff elastic flagellum pitches the head as the rigid flagellum
//!   of the same configuration does (the rigid model's `coupling = "coupled"`: head-only drag,
//!   the flagellum resisting the pitch through its own drag, as the rods do);
//! * a soft flagellum: deterministic, finite, bending away from the stiff one, with the tip
//!   columns in the time series;
//! * the summary's analytic steady state: the rigid coupled model's, whatever `coupling` says.
//!
//! `cargo test --release --workspace --test integration elastic_pivot:: -- --nocapture` (about 2 s).

use flagella::config::RunConfig;
use flagella::dynamics::pivot::PivotSample;
use flagella::dynamics::simulation::SimulationRun;

/// One 1-turn helix of the paper's cross-section on the paper's head at `x_B = +11 mm`,
/// spinning at 20.94 rad/s alone, on the pivot through the COG, RSS with the edge-spin drag
/// the rods carry (the rigid model's rotlet correction), dt 1 ms.
fn config(duration: f64, elastic: &str) -> String {
    format!(
        "setup = \"pivot\"\nmodel = \"rss\"\ncoupling = \"coupled\"\n\
         [discretization]\nrotlet_correction = true\n\
         [time]\ndt = 1e-3\nduration = {duration}\nintegrator = \"bdf2\"\noutput_every = 10\nvtk_every = 0\n\
         [[flagellum]]\nposition = [0.011, 0.0, 0.0215]\nomega = 20.94\naxial_length = 0.0318\n{elastic}"
    )
}

fn samples(source: &str) -> Vec<PivotSample> {
    let problem = RunConfig::from_toml(source).unwrap().build().unwrap();
    match problem.simulation().run(&mut |_, _| {}).unwrap() {
        SimulationRun::Pivot { run, .. } => run.samples,
        _ => unreachable!("a pivot run"),
    }
}

/// The pitch of a very stiff elastic flagellum (E = 1e12 Pa) against the rigid run of the
/// same configuration over 0.3 s (one motor period: the pitch rises to 0.016 rad and swings
/// back with the one flagellum's phase-dependent torque).
///
/// Tolerance: the partitioned coupling advances the head with the rods' torque of the
/// previous step, so the elastic trajectory lags the rigid one by about one step: a pitch
/// error up to `dt max |beta'|` (first order in dt: measured 2.04e-4 rad at dt = 1 ms and
/// 1.02e-4 rad at 0.5 ms, against `dt max |beta'|` = 1.65e-4 rad), while the rigid BDF2 run
/// is converged to 2e-6 rad. On top, the rods' loads differ from the rigid RSS loads by
/// up to 0.5 % (the clamped rigid limit), which moves the pitch by 0.5 % of its range. The
/// bound `2 dt max |beta'| + 5e-3 max |beta|` is then 4.1e-4 rad.
#[test]
fn a_very_stiff_elastic_flagellum_pitches_the_head_as_the_rigid_one() {
    let rigid = samples(&config(0.3, ""));
    let stiff = samples(&config(0.3, "[flagellum.elastic]\nyoungs_modulus = 1e12\n"));
    assert_eq!(rigid.len(), stiff.len());
    let max_pitch = rigid.iter().map(|s| s.beta.abs()).fold(0.0, f64::max);
    let max_rate = rigid.iter().map(|s| s.rate.abs()).fold(0.0, f64::max);
    assert!(max_pitch > 1e-2, "the head pitches: {max_pitch}");
    let mut worst: f64 = 0.0;
    for (r, e) in rigid.iter().zip(&stiff) {
        assert!((r.time - e.time).abs() < 1e-12);
        worst = worst.max((r.beta - e.beta).abs());
    }
    let bound = 2.0 * 1e-3 * max_rate + 5e-3 * max_pitch;
    println!("max |beta_elastic - beta_rigid| = {worst:.3e} rad (bound {bound:.3e}; max pitch {max_pitch:.3e} rad, max rate {max_rate:.3e} rad/s)");
    assert!(worst < bound, "{worst} >= {bound}");
    // The pitch torque from the rods at the end (both runs see the same phase).
    let (r, e) = (rigid.last().unwrap(), stiff.last().unwrap());
    println!("final pitch {:.6e} / {:.6e} rad", r.beta, e.beta);
}

/// A soft flagellum (E = 3 MPa, the silicone-rubber value) on the pivot for 0.1 s: the same
/// run twice is bit for bit equal, every number is finite, the tip bends away from the stiff
/// flagellum's tip (by more than 0.1 mm: measured 4.9 mm, the soft helix winds up under its
/// drag within milliseconds) but stays within the helix's diameter of it (no runaway), and the
/// time series carries the tip columns.
#[test]
fn a_soft_elastic_flagellum_on_the_pivot_is_deterministic_finite_and_bends() {
    let source = config(
        0.1,
        "[flagellum.elastic]\nyoungs_modulus = 3e6\ndensity = 1000.0\n",
    );
    let a = samples(&source);
    let b = samples(&source);
    assert_eq!(a, b, "deterministic");
    for s in &a {
        let numbers = [s.beta, s.rate, s.torque_y]
            .into_iter()
            .chain(s.tips.iter().flat_map(|t| t.iter().copied()))
            .chain(s.force.iter().flat_map(|f| f.iter().copied()));
        for v in numbers {
            assert!(v.is_finite(), "t = {}: {v}", s.time);
        }
    }
    let stiff = samples(&config(0.1, "[flagellum.elastic]\nyoungs_modulus = 1e12\n"));
    let bend = (a.last().unwrap().tips[0] - stiff.last().unwrap().tips[0]).norm();
    println!("soft tip - stiff tip at 0.1 s: {bend:.4e} m");
    assert!(bend > 1e-4 && bend < 2.0 * 6.36e-3, "{bend}");
    let problem = RunConfig::from_toml(&source).unwrap().build().unwrap();
    let run = problem.simulation().run(&mut |_, _| {}).unwrap();
    let header = run.timeseries().header;
    for column in ["tip1_x_m", "tip1_y_m", "tip1_z_m"] {
        assert!(header.iter().any(|h| h == column), "{column} in {header:?}");
    }
}

/// The summary's analytic steady state of an elastic pivot run is that of the rigid flagella
/// in the elastic pivot's own model, the coupled one (head-only drag, the flagella resisting
/// the pitch with their own drag), whatever `coupling` says: the elastic pivot always runs
/// that model, and its steady state is the coupled model's mobility-weighted balance
/// `<tau / c> / <1 / c>`, not the paper coupling's `<tau>` (docs/elastic.md "Young's
/// modulus study": the stiff RSS pair settles there).
#[test]
fn the_elastic_pivots_analytic_steady_state_is_the_coupled_rigid_ones() {
    let summary = |source: &str| {
        let problem = RunConfig::from_toml(source).unwrap().build().unwrap();
        let json = problem.simulation().run(&mut |_, _| {}).unwrap().summary_json();
        let value = |key: &str| json[key].as_f64().unwrap_or_else(|| panic!("{key} in {json}"));
        (
            value("steady_pitch_analytic_rad"),
            value("time_constant_analytic_s"),
        )
    };
    let paper = |source: String| source.replace("coupling = \"coupled\"\n", "");
    let elastic = "[flagellum.elastic]\nyoungs_modulus = 1e12\n";
    let coupled = summary(&config(0.005, ""));
    let rigid_paper = summary(&paper(config(0.005, "")));
    let stiff = summary(&paper(config(0.005, elastic)));
    println!("analytic pitch, time constant: coupled {coupled:?}, paper {rigid_paper:?}, elastic {stiff:?}");
    // The two couplings' steady states differ (the test can tell them apart) ...
    assert!(
        (rigid_paper.0 / coupled.0 - 1.0).abs() > 1e-3,
        "{rigid_paper:?} vs {coupled:?}"
    );
    assert!(
        (rigid_paper.1 / coupled.1 - 1.0).abs() > 0.1,
        "{rigid_paper:?} vs {coupled:?}"
    );
    // ... and the elastic run's is the coupled one (the same period averages of the same rigid
    // loads: to rounding).
    assert!(
        (stiff.0 / coupled.0 - 1.0).abs() < 1e-12,
        "{stiff:?} vs {coupled:?}"
    );
    assert!(
        (stiff.1 / coupled.1 - 1.0).abs() < 1e-12,
        "{stiff:?} vs {coupled:?}"
    );
}
