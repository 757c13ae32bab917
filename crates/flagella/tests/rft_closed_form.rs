//! Resistive force theory against its own closed forms: a straight rod (force `C_t L` along
//! its axis, `C_n L` across it, torque `C_n L^3 / 12` about its centre, exact for the
//! piecewise-linear integration) and a helix, whose RFT coefficients are
//! `A = (C_t cos^2 th + C_n sin^2 th) Lc`, `B = chi (C_n - C_t) sin th cos th R Lc`,
//! `D = (C_n cos^2 th + C_t sin^2 th) R^2 Lc` (`th` the pitch angle, `Lc` the contour length),
//! approached at second order as the chords refine.

use flagella::geometry::{Helix, Rod, Shape};
use flagella::hydro::{resistance_matrix, HydroModel, HydroSystem, RftCoefficients};
use flagella::Vec3;

#[test]
fn rod_is_exact() {
    let rod = Rod {
        length: 0.1,
        filament_radius: 1e-3,
        origin: Vec3::zeros(),
        axis: Vec3::z(),
    };
    let f = Shape::Rod(rod).discretize(0.01, "filament[0]").unwrap();
    for coefficients in [RftCoefficients::GrayHancock, RftCoefficients::Lighthill] {
        let (c_t, c_n) = coefficients.coefficients(1.0, 1e-3, 0.1, 0.1).unwrap();
        let system = HydroSystem::new(
            &HydroModel::Rft(coefficients),
            std::slice::from_ref(&f),
            1.0,
            faer::Par::Seq,
        )
        .unwrap();
        let k = resistance_matrix(&system, &Vec3::zeros()).unwrap().matrix;
        assert!((k[(2, 2)] / (c_t * 0.1) - 1.0).abs() < 1e-13);
        assert!((k[(0, 0)] / (c_n * 0.1) - 1.0).abs() < 1e-13);
        assert!((k[(4, 4)] / (c_n * 0.1f64.powi(3) / 12.0) - 1.0).abs() < 1e-13);
        assert!(c_n > c_t && c_n < 2.5 * c_t);
    }
}

#[test]
fn helix_converges_to_the_closed_form_at_second_order() {
    let helix = Helix::paper_table1();
    let theta = helix.pitch_angle();
    let (s, c) = theta.sin_cos();
    let lc = helix.helical_contour_length();
    let r = helix.helix_radius;
    let coefficients = RftCoefficients::GrayHancock;
    let (c_t, c_n) = coefficients
        .coefficients(
            1.0,
            helix.filament_radius,
            helix.pitch,
            helix.contour_length_per_turn(),
        )
        .unwrap();
    let a_exact = (c_t * c * c + c_n * s * s) * lc;
    let b_exact = (c_n - c_t) * s * c * r * lc;
    let d_exact = (c_n * c * c + c_t * s * s) * r * r * lc;
    let mut errors = Vec::new();
    for segment_length in [4e-3, 2e-3, 1e-3] {
        let f = Shape::Helix(helix.clone())
            .discretize(segment_length, "filament[0]")
            .unwrap();
        let system = HydroSystem::new(&HydroModel::Rft(coefficients), &[f], 1.0, faer::Par::Seq).unwrap();
        let k = resistance_matrix(&system, &Vec3::zeros()).unwrap().matrix;
        // A right-handed helix spun about +z pushes the fluid towards -z: K[2,5] = -B.
        let e = [
            k[(2, 2)] / a_exact - 1.0,
            -k[(2, 5)] / b_exact - 1.0,
            k[(5, 5)] / d_exact - 1.0,
        ];
        errors.push(e.iter().fold(0.0f64, |m, x| m.max(x.abs())));
    }
    eprintln!("RFT helix errors under halving: {errors:?}");
    // The chords cut the corners of the helix: the error is second order in the chord angle
    // (segment_length / R)^2 with a small constant.
    assert!(errors[2] < 0.2 * (1e-3f64 / r).powi(2), "{errors:?}");
    // Second order: each halving divides the error by about four.
    assert!(
        errors[0] / errors[1] > 3.0 && errors[1] / errors[2] > 3.0,
        "{errors:?}"
    );
}
