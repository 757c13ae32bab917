//! The Young's-modulus study (`flagella figures --only elastic_modulus`,
//! `studies::figures::elastic_modulus`) on a tiny grid: the paper's robot with elastic
//! flagella at E = 1e8, 1e9, 1e10 Pa, 200 rpm, one motor period of 60 steps (dt 5 ms), RSS and RFT.
//!
//! `cargo test --release --workspace --test integration elastic_modulus:: -- --nocapture` (seconds).

use flagella::studies::figures::{elastic_modulus, ElasticModulusRequest, Verdict};

#[test]
fn the_stiff_end_is_the_rigid_robot_and_the_deformation_falls_as_one_over_e() {
    let request = ElasticModulusRequest {
        moduli: vec![1e8, 1e9, 1e10],
        omegas: vec![20.94],
        periods: 1.0,
        ..ElasticModulusRequest::default()
    };
    let study = elastic_modulus(&request).unwrap();
    assert_eq!(study.rows.len(), 6);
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
    assert_eq!(elastic_modulus(&request).unwrap().rows, study.rows);
}
