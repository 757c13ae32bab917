//! The sweep engine (`flagella::studies::sweep`) at library level: points are the Cartesian
//! product of the axes in row-major order; plain dotted keys are set generically (unknown
//! keys refused by name) and the normalised keys set pitch, axial length, spacing and spin
//! exactly as documented (R fixed); a resumed sweep skips the points already written (counted
//! through the evaluator); a directory holding another sweep is refused; merging refuses
//! missing points; sharded runs merged are byte-identical to the single run, and 1 and 2
//! threads give byte-identical results; invalid points record their error instead of
//! stopping the sweep.

use flagella::studies::sweep::{
    apply_normalised, evaluate_all, evaluate_point, merge, point_path, read_results, run_sweep,
    run_sweep_with, EvaluationOrder, NormalisedKey, Point, PointResult, Shard, SweepOptions, SweepPlan,
};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

fn fresh_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-lib-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A cheap "loads" sweep: coarse segments, 4 phases, 2 x 3 points.
const SMALL: &str = r#"
name = "small"
quantity = "loads"
phase_samples = 4
[base]
coupling = "paper"
[base.discretization]
segment_length = 0.01
[base.spin]
omega = [20.94, -20.94]
[[axis]]
key = "omega"
values = [10.47, 20.94]
[[axis]]
key = "R_over_lambda"
start = 0.15
stop = 0.3
count = 3
spacing = "log"
"#;

fn no_progress(_: usize) {}

fn read(path: PathBuf) -> Vec<u8> {
    std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

#[test]
fn points_are_the_row_major_product_of_the_axes() {
    let plan = SweepPlan::from_toml(
        r#"
name = "order"
[[axis]]
key = "head.mass"
values = [0.1, 0.2]
[[axis]]
key = "flagella.pitch"
start = 0.02
stop = 0.04
count = 3
"#,
    )
    .unwrap();
    assert_eq!(plan.len(), 6);
    assert_eq!(plan.axis_keys(), vec!["head.mass", "flagella.pitch"]);
    let points: Vec<Point> = plan.points().collect();
    let expected = [
        (0.1, 0.02),
        (0.1, 0.03),
        (0.1, 0.04),
        (0.2, 0.02),
        (0.2, 0.03),
        (0.2, 0.04),
    ];
    for (i, (p, e)) in points.iter().zip(expected).enumerate() {
        assert_eq!(p.index, i);
        assert_eq!(p.coordinates[0], e.0);
        assert!((p.coordinates[1] - e.1).abs() < 1e-15, "{:?}", p.coordinates);
        let c = plan.config_at(p).unwrap();
        assert_eq!(c.head.mass, p.coordinates[0]);
        assert_eq!(c.flagella.as_ref().unwrap().pitch, p.coordinates[1]);
    }
    // Endpoints of generated axes are exact.
    assert_eq!(points[2].coordinates[1], 0.04);
}

#[test]
fn plain_keys_are_set_generically_and_unknown_keys_refused() {
    let plan = SweepPlan::from_toml(
        r#"
name = "plain"
[base.spin]
omega = [20.94, -20.94]
[[axis]]
key = "spin.omega[1]"
values = [-5.0]
[[axis]]
key = "time.output_every"
values = [3]
[[axis]]
key = "head.c_t_coupled"
values = [1.5]
"#,
    )
    .unwrap();
    let c = plan.config_at(&plan.point(0)).unwrap();
    assert_eq!(c.spin.as_ref().unwrap().omega, Some([20.94, -5.0]));
    assert_eq!(c.time.output_every, 3);
    assert_eq!(c.head.c_t_coupled, Some(1.5));

    let err = |toml: &str| SweepPlan::from_toml(toml).unwrap_err().to_string();
    let unknown = err("name = \"x\"\n[[axis]]\nkey = \"head.bogus\"\nvalues = [1.0]\n");
    assert!(unknown.contains("bogus"), "{unknown}");
    let unset = err("name = \"x\"\n[[axis]]\nkey = \"head.inertia[0]\"\nvalues = [1.0]\n");
    assert!(unset.contains("not set in [base]"), "{unset}");
    // The default pair's rates are written out, so one entry can be swept on its own.
    let plan =
        SweepPlan::from_toml("name = \"x\"\n[[axis]]\nkey = \"spin.omega[0]\"\nvalues = [1.0]\n").unwrap();
    let c = plan.config_at(&plan.point(0)).unwrap();
    assert_eq!(c.spin.as_ref().unwrap().omega, Some([1.0, -20.94]));
    let integer = err("name = \"x\"\n[[axis]]\nkey = \"time.output_every\"\nvalues = [2.5]\n");
    assert!(integer.contains("integer"), "{integer}");
    let text = err("name = \"x\"\n[[axis]]\nkey = \"coupling\"\nvalues = [1.0]\n");
    assert!(text.contains("not a numeric key"), "{text}");
    let clash = err(
        "name = \"x\"\n[[axis]]\nkey = \"flagella.pitch\"\nvalues = [0.03]\n[[axis]]\nkey = \"R_over_lambda\"\nvalues = [0.2]\n",
    );
    assert!(clash.contains("normalised"), "{clash}");
    let three = err(
        "name = \"x\"\n[[axis]]\nkey = \"l_over_R\"\nvalues = [10.0]\n[[axis]]\nkey = \"R_over_lambda\"\nvalues = [0.2]\n[[axis]]\nkey = \"lambda_over_l\"\nvalues = [0.3]\n",
    );
    assert!(three.contains("at most two"), "{three}");
    let unknown_field = err("name = \"x\"\nbogus = 1\n");
    assert!(unknown_field.contains("bogus"), "{unknown_field}");
}

#[test]
fn normalised_keys_set_pitch_length_spacing_and_spin_exactly() {
    let plan = SweepPlan::from_toml(
        r#"
name = "normalised"
[base.flagella]
helix_radius = 0.007
[base.spin]
omega = [-3.0, 4.0]
[[axis]]
key = "lambda_over_l"
values = [0.25, 0.5]
[[axis]]
key = "R_over_lambda"
values = [0.1, 0.3]
[[axis]]
key = "d_over_R"
values = [3.5]
[[axis]]
key = "spin.omega_magnitude"
values = [12.5]
"#,
    )
    .unwrap();
    let r = 0.007;
    for p in plan.points() {
        let c = plan.config_at(&p).unwrap();
        let (lam_l, r_lam, d_r) = (p.coordinates[0], p.coordinates[1], p.coordinates[2]);
        let lambda = r / r_lam;
        assert_eq!(c.flagella.as_ref().unwrap().helix_radius, r);
        assert_eq!(c.flagella.as_ref().unwrap().pitch, lambda);
        assert_eq!(c.flagella.as_ref().unwrap().axial_length, lambda / lam_l);
        assert_eq!(c.flagella.as_ref().unwrap().spacing, d_r * r);
        assert_eq!(c.spin.as_ref().unwrap().omega, Some([-12.5, 12.5]));
    }

    // lambda/l with l/R: l = (l/R) R, lambda = (lambda/l) l.
    let mut c = flagella::config::RunConfig::default();
    let r = flagella::body::FlagellumDesign::paper().helix_radius;
    apply_normalised(
        &mut c,
        &[(NormalisedKey::LambdaOverL, 0.4), (NormalisedKey::LOverR, 12.0)],
    )
    .unwrap();
    assert_eq!(c.flagella.as_ref().unwrap().axial_length, 12.0 * r);
    assert_eq!(c.flagella.as_ref().unwrap().pitch, 0.4 * (12.0 * r));
    // The default spin pattern is counter-rotation.
    apply_normalised(&mut c, &[(NormalisedKey::Omega, 7.0)]).unwrap();
    assert_eq!(c.spin.as_ref().unwrap().omega, Some([7.0, -7.0]));
}

#[test]
fn resume_skips_finished_points_and_refuses_another_sweep() {
    let plan = SweepPlan::from_toml(SMALL).unwrap();
    let dir = fresh_dir("resume");
    let calls = AtomicUsize::new(0);
    let counting = |plan: &SweepPlan, p: &Point| -> PointResult {
        calls.fetch_add(1, Ordering::SeqCst);
        evaluate_point(plan, p)
    };
    let options = SweepOptions {
        shard: Shard::ALL,
        threads: Some(2),
        ..SweepOptions::default()
    };
    let last = AtomicUsize::new(0);
    let progress = |n: usize| {
        last.fetch_max(n, Ordering::SeqCst);
    };
    let report = run_sweep_with(&plan, &dir, &options, &counting, &progress).unwrap();
    assert_eq!(
        (report.total, report.computed, report.skipped, report.errors),
        (6, 6, 0, 0)
    );
    assert_eq!(calls.load(Ordering::SeqCst), 6);
    assert_eq!(last.load(Ordering::SeqCst), 6);
    merge(&dir, None).unwrap();
    let first = read(dir.join("results.csv"));

    // Lose two points (and leave a stale temporary file): only those are recomputed.
    std::fs::remove_file(point_path(&dir, 1)).unwrap();
    std::fs::remove_file(point_path(&dir, 4)).unwrap();
    std::fs::write(dir.join("points/.point_000004.json.tmp.999999"), b"{ half").unwrap();
    std::fs::write(point_path(&dir, 5), b"{ truncated").unwrap();
    let report = run_sweep_with(&plan, &dir, &options, &counting, &progress).unwrap();
    assert_eq!((report.computed, report.skipped), (3, 3));
    assert_eq!(calls.load(Ordering::SeqCst), 9);
    assert!(!dir.join("points/.point_000004.json.tmp.999999").exists());
    merge(&dir, None).unwrap();
    assert_eq!(read(dir.join("results.csv")), first);

    // Nothing left to do.
    let report = run_sweep_with(&plan, &dir, &options, &counting, &progress).unwrap();
    assert_eq!(report.computed, 0);
    assert_eq!(calls.load(Ordering::SeqCst), 9);

    // Another sweep file into the same directory is refused.
    let other = SweepPlan::from_toml(&SMALL.replace("10.47", "10.5")).unwrap();
    assert_ne!(other.hash(), plan.hash());
    let e = run_sweep(&other, &dir, &options, &no_progress)
        .unwrap_err()
        .to_string();
    assert!(e.contains("different sweep"), "{e}");
}

#[test]
fn sharded_runs_merged_equal_the_single_run_and_threads_do_not_matter() {
    let plan = SweepPlan::from_toml(SMALL).unwrap();
    let single = fresh_dir("single");
    let report = run_sweep(
        &plan,
        &single,
        &SweepOptions {
            shard: Shard::ALL,
            threads: Some(1),
            ..SweepOptions::default()
        },
        &no_progress,
    )
    .unwrap();
    assert_eq!(report.errors, 0);
    merge(&single, None).unwrap();
    let csv = read(single.join("results.csv"));
    let json = read(single.join("results.json"));
    let text = String::from_utf8(csv.clone()).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("index,omega,R_over_lambda,"), "{header}");
    for column in ["thrust_1_N", "torque_y_N_m", "F_bar", "T_bar", "condition"] {
        assert!(header.split(',').any(|c| c == column), "{header}");
    }
    assert!(header.ends_with(",error"));
    assert_eq!(text.lines().count(), 7);

    let sharded = fresh_dir("sharded");
    for i in [2, 0] {
        let report = run_sweep(
            &plan,
            &sharded,
            &SweepOptions {
                shard: Shard::new(i, 3).unwrap(),
                threads: Some(1),
                ..SweepOptions::default()
            },
            &no_progress,
        )
        .unwrap();
        assert_eq!(report.in_shard, 2);
    }
    let e = merge(&sharded, None).unwrap_err().to_string();
    assert!(e.contains("2 of 6 points are missing"), "{e}");
    run_sweep(
        &plan,
        &sharded,
        &SweepOptions {
            shard: Shard::new(1, 3).unwrap(),
            threads: Some(1),
            ..SweepOptions::default()
        },
        &no_progress,
    )
    .unwrap();
    merge(&sharded, None).unwrap();
    assert_eq!(read(sharded.join("results.csv")), csv);
    assert_eq!(read(sharded.join("results.json")), json);

    // Two threads, the costliest points (here: the last ones) started first: the same files.
    let two = fresh_dir("two-threads");
    run_sweep(
        &plan,
        &two,
        &SweepOptions {
            shard: Shard::ALL,
            threads: Some(2),
            order: EvaluationOrder::CostliestFirst((0..plan.len()).map(|i| i as f64).collect()),
        },
        &no_progress,
    )
    .unwrap();
    merge(&two, None).unwrap();
    assert_eq!(read(two.join("results.csv")), csv);
    assert_eq!(read(two.join("results.json")), json);
    for i in 0..plan.len() {
        assert_eq!(
            read(point_path(&two, i)),
            read(point_path(&single, i)),
            "point {i}"
        );
    }

    // In memory: the same numbers, whatever the thread count, as the files hold.
    let one_thread = evaluate_all(&plan, Some(1), &evaluate_point, &no_progress).unwrap();
    let two_threads = evaluate_all(&plan, Some(2), &evaluate_point, &no_progress).unwrap();
    assert_eq!(one_thread, two_threads);
    let (manifest, from_files) = read_results(&single).unwrap();
    assert_eq!(manifest.points, plan.len());
    assert_eq!(from_files, one_thread);
}

#[test]
fn invalid_points_record_their_error() {
    let plan = SweepPlan::from_toml(
        r#"
name = "errors"
quantity = "steady"
phase_samples = 4
[base.discretization]
segment_length = 0.01
[[axis]]
key = "head.mass"
values = [0.1, -1.0]
"#,
    )
    .unwrap();
    let dir = fresh_dir("errors");
    let report = run_sweep(&plan, &dir, &SweepOptions::default(), &no_progress).unwrap();
    assert_eq!((report.computed, report.errors), (2, 1));
    let bad = flagella::studies::sweep::read_point(&dir, plan.hash(), 1).unwrap();
    assert!(
        bad.error.as_deref().unwrap().contains("head.mass"),
        "{:?}",
        bad.error
    );
    assert!(bad.outputs.is_empty());
    let good = flagella::studies::sweep::read_point(&dir, plan.hash(), 0).unwrap();
    assert!(good.error.is_none(), "{:?}", good.error);
    let pitch = good.output("steady_pitch_analytic_rad").unwrap();
    assert!(pitch.is_finite() && pitch != 0.0);
    let m = merge(&dir, None).unwrap();
    assert_eq!(m.errors, 1);
    let csv = String::from_utf8(read(dir.join("results.csv"))).unwrap();
    assert!(csv.lines().nth(2).unwrap().contains("head.mass"));
    // A first point that cannot run is refused before anything runs, naming the key.
    let first =
        SweepPlan::from_toml("name = \"x\"\n[base.discretization]\nsegment_length = nan\n").unwrap_err();
    assert_eq!(
        first.field(),
        Some("base.discretization.segment_length"),
        "{first}"
    );
}

#[test]
fn shards_parse_and_default_from_slurm_variables() {
    assert_eq!(Shard::parse("3/8").unwrap(), Shard { index: 3, count: 8 });
    assert!(Shard::parse("8/8").is_err());
    assert!(Shard::parse("1").is_err());
    let vars = |pairs: &'static [(&'static str, &'static str)]| {
        move |name: &str| pairs.iter().find(|(k, _)| *k == name).map(|(_, v)| v.to_string())
    };
    assert_eq!(Shard::from_vars(&vars(&[])).unwrap(), None);
    assert_eq!(
        Shard::from_vars(&vars(&[
            ("SLURM_ARRAY_TASK_ID", "2"),
            ("SLURM_ARRAY_TASK_COUNT", "4")
        ]))
        .unwrap(),
        Some(Shard { index: 2, count: 4 })
    );
    assert_eq!(
        Shard::from_vars(&vars(&[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "3"),
            ("SLURM_ARRAY_TASK_MAX", "6")
        ]))
        .unwrap(),
        Some(Shard { index: 2, count: 4 })
    );
    assert!(Shard::from_vars(&vars(&[("SLURM_ARRAY_TASK_ID", "5")])).is_err());
    assert!(Shard::from_vars(&vars(&[
        ("SLURM_ARRAY_TASK_ID", "4"),
        ("SLURM_ARRAY_TASK_COUNT", "4")
    ]))
    .is_err());
}
