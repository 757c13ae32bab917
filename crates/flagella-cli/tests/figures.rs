//! `flagella figures --only NAME`: each cheap figure is generated at full size by the binary
//! and its CSV checked for a physical property the paper reports. (The Fig. 5 maps, the only
//! expensive figures, are covered by the full timing run reported in the figure report.)

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn generate(name: &str) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("figures-{name}"));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_flagella"))
        .args(["figures", "--only", name, "--out"])
        .arg(&out)
        .status()
        .expect("run flagella");
    assert!(status.success(), "flagella figures --only {name} failed");
    for ext in ["png", "svg"] {
        let p = out.join(format!("{name}.{ext}"));
        assert!(
            p.metadata().map(|m| m.len() > 1000).unwrap_or(false),
            "missing {}",
            p.display()
        );
    }
    // A partial run writes its own report and summary, next to (not over) the full set's.
    assert!(
        out.join(format!("report_{name}.md")).exists() && out.join(format!("figures_{name}.json")).exists()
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
    let out = generate("fig5c_torque_vs_spacing");
    let d = read_csv(&out.join("fig5d_thrust_vs_spacing.csv"));
    let x = col(&d, "d_over_r_1");
    let counter = col(&d, "thrust_ratio_counter_over_isolated_1");
    let co = col(&d, "thrust_ratio_co_over_isolated_1");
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
    let t = col(&c, "t_bar_abs_1");
    assert!(
        t.windows(2).all(|w| w[1] > w[0]),
        "T_bar increases with d/R: {t:?}"
    );
    // The paper's (f1 - f2) d/2 overestimates, less so as d grows.
    let ratio = col(&c, "approx_over_exact_1");
    assert!(ratio.iter().all(|r| *r > 1.0) && ratio[0] > *ratio.last().unwrap());
}

#[test]
fn fig6_steady_pitch_increases_with_omega() {
    let out = generate("fig6b_steady_vs_omega");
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
    // sin(beta_ss) is linear in omega.
    for i in 0..5 {
        let k = ana[i].to_radians().sin() / w[i];
        let k0 = ana[4].to_radians().sin() / w[4];
        assert!((k / k0 - 1.0).abs() < 1e-6, "sin(beta)/omega not constant");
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
    let x = col(&d, "lambda_over_l_1");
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
        "f1_bar_x_1",
        "f1_bar_y_1",
        "f1_bar_z_1",
        "f2_bar_x_1",
        "f2_bar_y_1",
        "f2_bar_z_1",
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
    let (z1, z2) = (mean(col(&c, "f1_bar_z_1")), mean(col(&c, "f2_bar_z_1")));
    assert!(z1 < 0.0 && z2 > 0.0 && ((z1 + z2) / z1).abs() < 1e-6);
    let x1 = col(&c, "f1_bar_x_1");
    let amp = x1.iter().cloned().fold(f64::MIN, f64::max) - x1.iter().cloned().fold(f64::MAX, f64::min);
    assert!(amp > 0.1 * z1.abs(), "lateral force oscillates");
}

#[test]
fn fig7_thrust_is_linear_in_omega_and_control_reaches_reference() {
    let out = generate("fig7a_thrust_vs_omega");
    let c = read_csv(&out.join("fig7a_thrust_vs_omega.csv"));
    for (w, f) in [("omega1_rad_s", "thrust1_N"), ("omega2_rad_s", "thrust2_N")] {
        let x = col(&c, w);
        let y = col(&c, f);
        let k = x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / x.iter().map(|a| a * a).sum::<f64>();
        let res: f64 = x.iter().zip(y).map(|(a, b)| (b - k * a).powi(2)).sum();
        let tot: f64 = y.iter().map(|b| b * b).sum();
        let r2 = 1.0 - res / tot;
        assert!(r2 > 0.999999, "R^2 = {r2}");
        // Our sign convention: omega > 0 pushes towards -z_B; |K| close to the paper's 6e-4.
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
}
