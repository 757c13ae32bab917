//! The flexible robot's attitude map (`flagella figures --only attitude_map`,
//! `studies::figures::attitude_map`) on a tiny grid: the four full-speed cells (+-20.94 rad/s
//! each motor), 0.61 s each (two windows of one motor period), coarse 15 mm rods.
//!
//! `cargo test --release --workspace --test integration attitude_map:: -- --nocapture` (about
//! 2 s).

use flagella::config::RunConfig;
use flagella::studies::figures::attitude_map::{rigid_mode, YOUNGS_MODULUS};
use flagella::studies::figures::{attitude_map, AttitudeMapRequest, GridRunner, Verdict};
use std::path::{Path, PathBuf};

fn tiny() -> AttitudeMapRequest {
    AttitudeMapRequest {
        grid: 2,
        duration: 0.61,
        segment_length: 0.015,
        phase_samples: 8,
        ..AttitudeMapRequest::default()
    }
}

#[test]
fn the_map_mirrors_under_the_motor_swap_and_does_not_depend_on_the_threads() {
    let request = tiny();
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("attitude-map-grids");
    let _ = std::fs::remove_dir_all(&root);
    let runner = GridRunner {
        root: Some(&root),
        threads: Some(2),
        progress: &|_, _, _| {},
    };
    let map = attitude_map(&request, &runner).unwrap();
    // The cells, omega1 outer: (-,-) mode 3, (-,+) mode 2, (+,-) mode 1, (+,+) mode 4.
    let w = request.omega_max;
    let cells: Vec<(f64, f64, u8)> = map
        .rows
        .iter()
        .map(|r| (r.omega1_rad_s, r.omega2_rad_s, r.rigid_mode))
        .collect();
    assert_eq!(cells, [(-w, -w, 3), (-w, w, 2), (w, -w, 1), (w, w, 4)]);
    for r in &map.rows {
        println!("{r:?}");
        assert!(
            r.min_gap_m > 0.0 && r.tip_separation_m > 0.0 && r.bundled == 0,
            "{r:?}"
        );
    }
    let [m3, m2, m1, m4] = [&map.rows[0], &map.rows[1], &map.rows[2], &map.rows[3]];
    // The half-turn about z_B swaps the motors (phases 0 and pi): mode 2 is mode 1 mirrored,
    // to rounding, in the flexible runs and in the rigid average alike.
    assert!(m1.pitch_flexible_deg > 0.5, "{m1:?}");
    let mirror = |a: f64, b: f64| (a + b).abs() <= 1e-9 * a.abs();
    assert!(
        mirror(m1.pitch_flexible_deg, m2.pitch_flexible_deg),
        "{m1:?} {m2:?}"
    );
    assert!(mirror(m1.pitch_rigid_deg, m2.pitch_rigid_deg), "{m1:?} {m2:?}");
    assert!(mirror(m1.pitch_rate_deg_s, m2.pitch_rate_deg_s), "{m1:?} {m2:?}");
    assert!(
        (m1.min_gap_m - m2.min_gap_m).abs() <= 1e-12 * m1.min_gap_m,
        "{m1:?} {m2:?}"
    );
    // Equal speeds are their own mirror: no pitch, however the rods bend.
    for m in [m3, m4] {
        assert!(
            m.pitch_flexible_deg.abs() < 1e-9 && m.pitch_rigid_deg.abs() < 1e-9,
            "{m:?}"
        );
    }
    // The rigid modes 3 and 4: opposite thrusts, up (+z_B) for both motors negative.
    assert!(m3.thrust_rigid_n > 0.0 && m4.thrust_rigid_n < 0.0);
    assert!(m3.thrust_flexible_n > 0.0 && m4.thrust_flexible_n < 0.0);
    // The symmetry check agrees; the turning modes keep their sign (0.61 s is a third of the
    // way to the plateau: the pitch is not yet half the rigid one, "partly").
    let checks = map.checks();
    for c in &checks {
        println!("{}: {} -> {:?}", c.claim, c.ours, c.verdict);
    }
    assert_eq!(checks[0].verdict, Verdict::Agrees, "{}", checks[0].ours);
    assert_ne!(checks[1].verdict, Verdict::Disagrees, "{}", checks[1].ours);
    // One thread, in memory: the same numbers bit for bit.
    let one = GridRunner {
        threads: Some(1),
        ..GridRunner::IN_MEMORY
    };
    let again = attitude_map(&request, &one).unwrap();
    assert_eq!(format!("{:?}", again.rows), format!("{:?}", map.rows));
    // A second run on the same directory reads the point files back (resumable).
    let resumed = attitude_map(&request, &runner).unwrap();
    assert_eq!(format!("{:?}", resumed.rows), format!("{:?}", map.rows));
    assert!(root.join("attitude").join("map").is_dir());
}

#[test]
fn the_map_runs_the_flexible_robot_example_and_refuses_bad_requests() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/flexible_robot.toml");
    let example = RunConfig::from_toml(&std::fs::read_to_string(example).unwrap()).unwrap();
    let base = RunConfig::from_toml(&AttitudeMapRequest::default().source()).unwrap();
    assert_eq!(example.flagellum.len(), base.flagellum.len());
    for (e, b) in example.flagellum.iter().zip(&base.flagellum) {
        assert_eq!((e.position, e.elastic.clone()), (b.position, b.elastic.clone()));
        assert_eq!(e.elastic.as_ref().unwrap().youngs_modulus, Some(YOUNGS_MODULUS));
    }
    assert_eq!((example.contact, example.setup), (base.contact, base.setup));
    assert_eq!(example.pivot, base.pivot);
    assert_eq!([rigid_mode(1.0, 0.0), rigid_mode(-1.0, -2.0)], [0, 3]);
    let bad = |request: AttitudeMapRequest, key: &str| {
        let e = attitude_map(&request, &GridRunner::IN_MEMORY)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{e}");
    };
    bad(AttitudeMapRequest { grid: 1, ..tiny() }, "attitude_map.grid");
    bad(
        AttitudeMapRequest {
            duration: 0.5,
            ..tiny()
        },
        "attitude_map.duration",
    );
    bad(
        AttitudeMapRequest {
            omega_max: f64::NAN,
            ..tiny()
        },
        "attitude_map.omega_max",
    );
}
