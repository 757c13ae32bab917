//! The Young's-modulus study (`flagella figures --only elastic_modulus`,
//! `studies::figures::elastic_modulus`) on a tiny grid: the paper's robot with elastic
//! flagella at E = 1e8, 1e9, 1e10 Pa, 200 rpm, one motor period of 60 steps (dt 5 ms), RSS and
//! RFT; and the pivot run of one point (E = 1e9 Pa, RFT, two periods).
//!
//! `cargo test --release --workspace --test integration elastic_modulus:: -- --nocapture` (seconds).

use flagella::studies::figures::{elastic_modulus, ElasticModulusRequest, Verdict};

#[test]
fn the_stiff_end_is_the_rigid_robot_and_the_deformation_falls_as_one_over_e() {
    let request = ElasticModulusRequest {
        moduli: vec![1e8, 1e9, 1e10],
        omegas: vec![20.94],
        periods: 1.0,
        pivot_periods: 0.0,
        ..ElasticModulusRequest::default()
    };
    let study = elastic_modulus(&request).unwrap();
    assert_eq!(study.rows.len(), 6);
    assert!(study.rows.iter().all(|r| r.pivot_pitch_deg.is_nan()));
    for r in &study.rows {
        println!(
            "{} E {:.0e}: thrust {:.5e} N (ratio {:.5}), torque_y {:.4e} N m (rigid {:.4e}), pitch {:.4} deg (rigid {:.4}), tip {:.4e} m",
            r.model,
            r.youngs_modulus_pa,
            r.thrust_1_n,
            r.thrust_ratio_1,
            r.torque_y_n_m,
            r.rigid_torque_y_n_m,
            r.steady_pitch_deg,
            r.rigid_steady_pitch_deg,
            r.tip_displacement_1_m
        );
        assert_eq!(r.converged, 1);
    }
    for (model, omega) in study.keys() {
        let rows = study.series(model, omega);
        let stiff = rows.last().unwrap();
        // The stiff end: E = 1e10 Pa moves the tip by 0.4 % of the helix radius (2.7e-5 m), so
        // the thrust is the rigid one up to that and the rods' drag lumped at the nodes (0.1 %,
        // the clamped rigid limit of docs/elastic.md): within 1 %.
        assert!(
            (stiff.thrust_ratio_1 - 1.0).abs() < 1e-2,
            "{model}: {}",
            stiff.thrust_ratio_1
        );
        assert!(
            (stiff.steady_pitch_deg - stiff.rigid_steady_pitch_deg).abs()
                < 2e-2 * stiff.rigid_steady_pitch_deg.abs(),
            "{model}: {} vs {}",
            stiff.steady_pitch_deg,
            stiff.rigid_steady_pitch_deg
        );
        // Linear elasticity: the deformation falls with E, as 1/E between 1e9 and 1e10 Pa
        // (within 20 %: measured 10.0 with RFT; between 1e8 and 1e9 the tip turns by 0.2 rad
        // and the ratio is 5.4, the nonlinear regime).
        let tips: Vec<f64> = rows.iter().map(|r| r.tip_displacement_1_m).collect();
        assert!(tips[0] > tips[1] && tips[1] > tips[2], "{model}: {tips:?}");
        assert!((tips[1] / tips[2] / 10.0 - 1.0).abs() < 0.2, "{model}: {tips:?}");
        // The thrust's departure from the rigid one shrinks as the rod stiffens.
        let departure: Vec<f64> = rows.iter().map(|r| (r.thrust_ratio_1 - 1.0).abs()).collect();
        assert!(departure[0] > departure[2], "{model}: {departure:?}");
    }
    for c in study.checks() {
        println!("{}: {} -> {:?}", c.claim, c.ours, c.verdict);
        assert_eq!(c.verdict, Verdict::Agrees, "{}: {}", c.claim, c.ours);
    }
    // Deterministic: the same study twice.
    // (Debug forms: the pivot columns are NaN here, and NaN != NaN.)
    let again = elastic_modulus(&request).unwrap();
    assert_eq!(format!("{:?}", again.rows), format!("{:?}", study.rows));
}

#[test]
fn on_the_pivot_the_stiff_robot_holds_the_clamped_heads_torque_balance() {
    // RFT only, one modulus (the linear regime), 200 rpm: the pivot run of two periods from
    // the torque-balance pitch of the clamped run.
    let request = ElasticModulusRequest {
        moduli: vec![1e9],
        omegas: vec![20.94],
        periods: 1.0,
        models: vec!["rft-gray-hancock"],
        pivot_periods: 2.0,
        ..ElasticModulusRequest::default()
    };
    let study = elastic_modulus(&request).unwrap();
    let [r] = study.rows.as_slice() else {
        panic!("one row: {:?}", study.rows)
    };
    println!(
        "balance {:.5} deg (rigid {:.5}), pivot {:.5} deg, drift {:.3e} deg",
        r.steady_pitch_deg, r.rigid_steady_pitch_deg, r.pivot_pitch_deg, r.pivot_pitch_drift_deg
    );
    // At a steady pitch the head is at rest and the rods see what they see on the clamped
    // head, so the pivot run holds the torque-balance pitch: within 1 % (measured 0.17 %, the
    // period mean of a pitch that oscillates with the motors, the rods' torque lagged by one
    // step) and with a drift below 0.01 deg a period (measured -1.7e-3 deg).
    let balance = r.steady_pitch_deg;
    assert!(
        (r.pivot_pitch_deg - balance).abs() < 1e-2 * balance.abs(),
        "{} vs {balance}",
        r.pivot_pitch_deg
    );
    assert!(
        r.pivot_pitch_drift_deg.abs() < 1e-2,
        "{}",
        r.pivot_pitch_drift_deg
    );
}
