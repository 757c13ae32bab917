//! `flagella figures --only NAME[,NAME...]`: each cheap figure is generated at full size by
//! the binary and its CSV checked against a law it must obey, computed independently where
//! the figure's own construction would make the check hold anyway:
//!
//! * Fig. 4: the sign patterns move as the paper says (turns about `+-y_B`, translations
//!   along `+-z_B`), counter-rotation cancels the thrust by symmetry;
//! * Fig. 5c, d: interaction escalates the counter-rotating force and reduces the co-rotating
//!   one, fading monotonically with `d/R`; the torque grows with `d/R`;
//! * Fig. 6: the analytic steady pitch obeys `m g r_m sin(beta_ss) = <tau> omega` with the
//!   period-averaged torque per unit rate `<tau>` about the head centre computed by another
//!   solver (the fast pair solver's block-preconditioned GMRES instead of the dense LU of the
//!   figures), Table I's `m g r_m`; the simulated runs reach it;
//! * Fig. RSS a.2: the forces are `2 pi / omega`-periodic and the thrusts opposite;
//! * Fig. 7: every period-averaged thrust and torque of panel a equals the pair solver's per
//!   unit rate times `omega`, and the controlled pitch reaches its reference.
//!
//! The pair solver is converged to a relative residual of [`GMRES_TOLERANCE`]; the relative
//! error of its force densities is then at most `kappa` times that, `kappa` the condition
//! number of the block-preconditioned pair operator `I + P^-1 C` (near 1 for the paper's
//! weakly interacting pair at 22 mm: the differences found are about half the tolerance), and
//! the loads are sums of the densities without cancellation, so [`AGREEMENT`] (`100` times
//! the tolerance) bounds the difference with room for `kappa` up to `100`. The dense path's
//! own rounding (`~1e-16` times the condition number of the RSS matrix) is far below. A
//! wrong reference point (the head face instead of the centre) would be off by about 1 %.
//! A resumed run keeps the finished grid points and recomputes only the missing ones. (The
//! Fig. 5 maps, the only expensive figures, are covered by
//! `crates/flagella/tests/figure_maps.rs` on a coarse grid and by the full run reported in
//! the figure report.)

use crate::common;

use common::outputs_doc::{check, csv_names, json_file_names};
use flagella::body::{FlagellumDesign, Robot};
use flagella::hydro::pair::PairSolver;
use flagella::hydro::totals::{total_force, total_torque};
use flagella::studies::figures::Selection;
use flagella::Vec3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Relative residual of the independent pair solves.
const GMRES_TOLERANCE: f64 = 1e-10;

/// Largest relative difference between the figures and the independent route.
const AGREEMENT: f64 = 1e2 * GMRES_TOLERANCE;

/// Table I: `m g r_m` (N m).
const RIGHTING_STIFFNESS: f64 = 0.1 * 9.8 * 2e-3;

/// The paper's pair counter-rotating at unit rates `(+1, -1)`, period-averaged over the 32
/// phases of the figures by the fast pair solver: the thrust (`z_B` force on the body) of
/// each flagellum (N s/rad) and the `y_B` torque about the head centre (N m s/rad).
fn pair_solver_loads() -> ([f64; 2], f64) {
    let robot = Robot::paper();
    let design = FlagellumDesign::paper();
    let spacing = robot.pair_spacing().unwrap();
    let solver = PairSolver::in_glycerin(&design.helix(Vec3::zeros(), 0.0), spacing).unwrap();
    // The pair solver's frame has its origin at the attachment midpoint on the head face;
    // the head centre (the pivot) lies half the head's height behind it. Taking the torque
    // about that point is the shift of reference `T_c = T_face + h e_z x F` by the pair's
    // lateral force.
    let face = robot.flagella[0].position.z;
    let centre = Vec3::new(0.0, 0.0, -face);
    let samples = 32;
    let (mut thrust, mut torque) = ([0.0; 2], 0.0);
    for m in 0..samples {
        let s = 2.0 * std::f64::consts::PI * m as f64 / samples as f64;
        let phase = robot.phase_after(&[s, -s]);
        let (density, filaments, _) = solver
            .solve([phase[0], phase[1]], [1.0, -1.0], GMRES_TOLERANCE)
            .unwrap();
        for j in 0..2 {
            thrust[j] -= total_force(&filaments[j], &density[j]).z / samples as f64;
            torque -= total_torque(&filaments[j], &density[j], &centre).y / samples as f64;
        }
    }
    (thrust, torque)
}

fn assert_close(ours: f64, independent: f64, what: &str) {
    let rel = (ours - independent).abs() / independent.abs();
    assert!(
        rel <= AGREEMENT,
        "{what}: {ours:e} vs {independent:e} (relative {rel:.1e} > {AGREEMENT:.0e})"
    );
}

fn run(out: &Path, names: &str) {
    let status = Command::new(env!("CARGO_BIN_EXE_flagella"))
        .args(["figures", "--only", names, "--out"])
        .arg(out)
        .status()
        .expect("run flagella");
    assert!(status.success(), "flagella figures --only {names} failed");
}

/// Runs `flagella figures --only names` into a fresh directory; checks every figure's plots
/// and the partial run's own report and summary.
fn generate(names: &str) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("figures-{}", names.replace(',', "+")));
    let _ = std::fs::remove_dir_all(&out);
    run(&out, names);
    for name in names.split(',') {
        for ext in ["png", "svg"] {
            let p = out.join(format!("{name}.{ext}"));
            assert!(
                p.metadata().map(|m| m.len() > 1000).unwrap_or(false),
                "missing {}",
                p.display()
            );
        }
    }
    // A partial run writes its own report and summary, next to (not over) the full set's.
    let label = Selection::parse(names).unwrap().label();
    assert!(
        out.join(format!("report_{label}.md")).exists() && out.join(format!("figures_{label}.json")).exists(),
        "report_{label}.md"
    );
    // Every column of every CSV and every summary key are documented in docs/outputs.md.
    for entry in std::fs::read_dir(&out).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            let file = path.file_name().unwrap().to_string_lossy().into_owned();
            check(&format!("`figures`: `{file}`"), &csv_names(&path));
        }
    }
    check(
        "`figures`: `figures.json`",
        &json_file_names(&out.join(format!("figures_{label}.json"))),
    );
    out
}

/// Columns of a CSV by header name.
fn read_csv(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let mut cols: HashMap<String, Vec<f64>> = header.iter().map(|h| (h.clone(), Vec::new())).collect();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            cols.get_mut(h)
                .expect("column")
                .push(v.parse().unwrap_or(f64::NAN));
        }
    }
    cols
}

fn col<'a>(c: &'a HashMap<String, Vec<f64>>, name: &str) -> &'a [f64] {
    c.get(name)
        .unwrap_or_else(|| panic!("column {name} missing; have {:?}", c.keys()))
}

#[test]
fn fig4_mode_signs() {
    let out = generate("fig4_modes");
    let c = read_csv(&out.join("fig4_modes.csv"));
    let wy = col(&c, "angular_velocity_y_rad_s");
    let vz = col(&c, "velocity_z_m_s");
    let fz = col(&c, "force_z_N");
    let motion = col(&c, "motion_1left_2right_3up_4down");
    assert_eq!(motion, &[1.0, 2.0, 3.0, 4.0], "left, right, up, down");
    assert!(wy[0] > 0.0 && wy[1] < 0.0, "turns: {wy:?}");
    assert!(vz[2] > 0.0 && vz[3] < 0.0, "translations: {vz:?}");
    // Both negative rates push up, both positive down (right-handed helices).
    assert!(fz[2] > 0.0 && fz[3] < 0.0);
    // Counter-rotation: the thrusts cancel (up to the interaction's asymmetry, none by symmetry).
    assert!(fz[0].abs() < 1e-6 * fz[2].abs().max(1e-12) + 1e-9);
    assert!(out.join("fig4_modes_field.csv").exists());
}

#[test]
fn fig5cd_interaction_ratios_and_torque_trend() {
    let out = generate("fig5c_torque_vs_spacing,fig5d_thrust_vs_spacing");
    let d = read_csv(&out.join("fig5d_thrust_vs_spacing.csv"));
    let x = col(&d, "d_over_r_dimensionless");
    let counter = col(&d, "thrust_ratio_counter_over_isolated_dimensionless");
    let co = col(&d, "thrust_ratio_co_over_isolated_dimensionless");
    assert!(x[0] < 2.5 && *x.last().unwrap() >= 19.9);
    // Interaction escalates the counter-rotating thrust and reduces the co-rotating one.
    assert!(counter.iter().all(|r| *r > 1.0), "{counter:?}");
    assert!(co.iter().all(|r| *r < 1.0), "{co:?}");
    // ... and fades with distance: |ratio - 1| decreases monotonically.
    for r in [counter, co] {
        assert!(
            r.windows(2).all(|w| (w[1] - 1.0).abs() < (w[0] - 1.0).abs()),
            "{r:?}"
        );
    }
    assert!(counter[0] > 1.5 && co[0] < 0.8, "strong interaction at small d/R");
    let c = read_csv(&out.join("fig5c_torque_vs_spacing.csv"));
    let t = col(&c, "t_bar_abs_dimensionless");
    assert!(
        t.windows(2).all(|w| w[1] > w[0]),
        "T_bar increases with d/R: {t:?}"
    );
    // The paper's (f1 - f2) d/2 overestimates, less so as d grows.
    let ratio = col(&c, "approx_over_exact_dimensionless");
    assert!(ratio.iter().all(|r| *r > 1.0) && ratio[0] > *ratio.last().unwrap());
}

#[test]
fn fig6_steady_pitch_balances_an_independently_solved_torque() {
    let out =
        generate("fig6a_pitch_vs_time,fig6b_steady_vs_omega,fig6c_steady_vs_radius,fig6d_steady_vs_pitch");
    let c = read_csv(&out.join("fig6b_steady_vs_omega.csv"));
    let w = col(&c, "omega_rad_s");
    let sim = col(&c, "steady_pitch_simulated_deg");
    let ana = col(&c, "steady_pitch_analytic_deg");
    assert_eq!(w.len(), 5);
    assert!((w[0] - std::f64::consts::TAU).abs() < 1e-9 && (w[4] - 20.94).abs() < 1e-9);
    assert!(sim.windows(2).all(|p| p[1] > p[0]), "{sim:?}");
    assert!(ana.windows(2).all(|p| p[1] > p[0]), "{ana:?}");
    for (s, a) in sim.iter().zip(ana) {
        assert!(
            (s - a).abs() < 0.05 * a.abs() + 0.05,
            "plateau {s} vs analytic {a}"
        );
    }
    // The analytic steady state against m g r_m sin(beta) = <tau> omega, <tau> by the pair solver.
    let (_, tau) = pair_solver_loads();
    let torque = col(&c, "mean_torque_y_N_m");
    for i in 0..5 {
        assert_close(torque[i], tau * w[i], "<tau> about the head centre");
        let beta = (tau * w[i] / RIGHTING_STIFFNESS).asin().to_degrees();
        assert_close(ana[i], beta, "analytic steady pitch");
    }
    // Panel a rises to the plateau; panels c, d exist and are finite.
    let a = read_csv(&out.join("fig6a_pitch_vs_time.csv"));
    let time = col(&a, "time_s");
    assert!(*time.last().unwrap() >= 15.0);
    let p = col(&a, "pitch_deg_omega_20.94_rad_s");
    assert!(p[0].abs() < 1e-12 && (p.last().unwrap() - ana[4]).abs() < 0.05 * ana[4]);
    for name in ["fig6c_steady_vs_radius.csv", "fig6d_steady_vs_pitch.csv"] {
        let c = read_csv(&out.join(name));
        assert!(col(&c, "steady_pitch_deg")
            .iter()
            .all(|v| v.is_finite() && *v > 0.0));
    }
    // Fewer turns (larger lambda/l at fixed lambda) give less torque: a falling trend (not
    // strictly monotonic: a non-integer number of turns changes the end's orientation).
    let d = read_csv(&out.join("fig6d_steady_vs_pitch.csv"));
    let x = col(&d, "lambda_over_l_dimensionless");
    let b = col(&d, "steady_pitch_deg");
    let (mx, mb) = (
        x.iter().sum::<f64>() / x.len() as f64,
        b.iter().sum::<f64>() / b.len() as f64,
    );
    let slope: f64 = x.iter().zip(b).map(|(x, b)| (x - mx) * (b - mb)).sum();
    assert!(slope < 0.0 && b[0] > 1.4 * b[b.len() - 1], "{b:?}");
}

#[test]
fn fig_rss_forces_are_periodic_and_opposite() {
    let out = generate("fig_rss_a2_forces");
    let c = read_csv(&out.join("fig_rss_a2_forces.csv"));
    let t = col(&c, "time_s");
    let period = 2.0 * std::f64::consts::PI; // omega = 1 rad/s
    let dt = t[1] - t[0];
    let shift = (period / dt).round() as usize;
    assert!(t.len() > 2 * shift && (t[shift] - period).abs() < 1e-9);
    for name in [
        "f1_bar_x_dimensionless",
        "f1_bar_y_dimensionless",
        "f1_bar_z_dimensionless",
        "f2_bar_x_dimensionless",
        "f2_bar_y_dimensionless",
        "f2_bar_z_dimensionless",
    ] {
        let v = col(&c, name);
        let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for k in 0..v.len() - shift {
            assert!(
                (v[k + shift] - v[k]).abs() <= 1e-9 * scale,
                "{name} not 2 pi/omega periodic"
            );
        }
    }
    // Counter-rotation: opposite thrusts on average; the lateral forces oscillate.
    let mean = |v: &[f64]| v[..shift].iter().sum::<f64>() / shift as f64;
    let (z1, z2) = (
        mean(col(&c, "f1_bar_z_dimensionless")),
        mean(col(&c, "f2_bar_z_dimensionless")),
    );
    assert!(z1 < 0.0 && z2 > 0.0 && ((z1 + z2) / z1).abs() < 1e-6);
    let x1 = col(&c, "f1_bar_x_dimensionless");
    let amp = x1.iter().cloned().fold(f64::MIN, f64::max) - x1.iter().cloned().fold(f64::MAX, f64::min);
    assert!(amp > 0.1 * z1.abs(), "lateral force oscillates");
}

#[test]
fn fig7_thrust_equals_the_pair_solver_control_reaches_reference_and_runs_resume() {
    let out = generate("fig7a_thrust_vs_omega,fig7b_controlled_pitch");
    let c = read_csv(&out.join("fig7a_thrust_vs_omega.csv"));
    let (thrust, tau) = pair_solver_loads();
    let w = col(&c, "omega1_rad_s");
    assert_eq!(w.len(), 11);
    for (j, name) in ["thrust1_N", "thrust2_N"].iter().enumerate() {
        for (f, w) in col(&c, name).iter().zip(w) {
            assert_close(*f, thrust[j] * w, name);
        }
    }
    for (t, w) in col(&c, "mean_torque_y_N_m").iter().zip(w) {
        assert_close(*t, tau * w, "mean_torque_y_N_m");
    }
    // The slopes through the origin: our sign convention (omega > 0 pushes towards -z_B), |K|
    // close to the paper's 6e-4.
    for (wname, fname) in [("omega1_rad_s", "thrust1_N"), ("omega2_rad_s", "thrust2_N")] {
        let (x, y) = (col(&c, wname), col(&c, fname));
        let k = x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / x.iter().map(|a| a * a).sum::<f64>();
        assert!(k < 0.0 && (k.abs() - 6e-4).abs() < 0.1 * 6e-4, "K = {k}");
    }
    let b = read_csv(&out.join("fig7b_controlled_pitch.csv"));
    let p = col(&b, "pitch_controlled_deg");
    assert!(
        (p.last().unwrap() - 35.0).abs() < 0.5,
        "controlled pitch ends at {}",
        p.last().unwrap()
    );
    let q = col(&b, "pitch_at_paper_201_6_rpm_deg");
    assert!(
        *q.last().unwrap() < 15.0,
        "the paper's 201.6 rpm gives far less than 35 deg"
    );

    // Resuming: as if killed before point 4 of the grid was written, a rerun computes that
    // point only (the others' files are untouched) and writes the same CSV.
    let points = out.join("grids").join("fig7").join("omega").join("points");
    let csv = std::fs::read(out.join("fig7a_thrust_vs_omega.csv")).unwrap();
    let time = |i: usize| {
        std::fs::metadata(points.join(format!("point_{i:06}.json")))
            .and_then(|m| m.modified())
            .unwrap()
    };
    let before: Vec<_> = (0..11).map(time).collect();
    std::fs::remove_file(points.join("point_000004.json")).unwrap();
    run(&out, "fig7a_thrust_vs_omega");
    for i in (0..11).filter(|i| *i != 4) {
        assert_eq!(time(i), before[i], "point {i} was recomputed");
    }
    assert!(points.join("point_000004.json").exists());
    assert_eq!(std::fs::read(out.join("fig7a_thrust_vs_omega.csv")).unwrap(), csv);
}

#[test]
fn a_list_selects_figures_the_inset_alone_and_unknown_names_are_refused() {
    let out = generate("fig5cd_inset_force_ratio");
    assert!(
        !out.join("fig5c_torque_vs_spacing.csv").exists(),
        "only the inset"
    );
    let bad = Command::new(env!("CARGO_BIN_EXE_flagella"))
        .args(["figures", "--only", "fig4_modes,fig8", "--out"])
        .arg(Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures-bad"))
        .output()
        .expect("run flagella");
    let text = String::from_utf8_lossy(&bad.stderr);
    assert!(!bad.status.success());
    assert!(
        text.contains("`fig8`")
            && text.contains("fig7b_controlled_pitch")
            && text.contains("fig5cd_inset_force_ratio"),
        "{text}"
    );
}

#[test]
fn the_default_set_is_the_papers_figures_and_all_adds_the_studies_beyond_it() {
    let paper = Selection::paper();
    let all = Selection::all();
    let studies = [
        "reachable_directions",
        "elastic_modulus",
        "elastic_modulus_deformation",
        "head_wall_drag",
        "attitude_map",
    ];
    for study in studies {
        assert!(!paper.contains(study) && all.contains(study), "{study}");
    }
    // Every other figure is the paper's, in the same order in both sets.
    let rest: Vec<&str> = all
        .names()
        .iter()
        .copied()
        .filter(|n| !studies.contains(n))
        .collect();
    assert_eq!(paper.names(), rest.as_slice());
    assert!(
        paper.contains("fig4_modes")
            && paper.contains("fig5a_thrust_map")
            && paper.contains("fig7b_controlled_pitch")
    );
    let both = Command::new(env!("CARGO_BIN_EXE_flagella"))
        .args(["figures", "--all", "--only", "fig4_modes", "--out"])
        .arg(Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures-all-and-only"))
        .output()
        .expect("run flagella");
    assert!(!both.status.success());
    let text = String::from_utf8_lossy(&both.stderr);
    assert!(text.contains("--all") && text.contains("--only"), "{text}");
}
