//! A prolate spheroid's centre-line carrying regularized Stokeslet segments with
//! `eps = sqrt(e) r(s)` (the local radius times sqrt(e)) reproduces the exact resistance of
//! the spheroid (Chwang & Wu 1975) up to slender-body error `O((b/a)^2 ln(a/b))` plus the
//! discretisation error: translation within 0.5 %, transverse rotation within 1.5 %, for
//! aspect ratios 20, 50 and 100. With the rotlet correction the axial rotation torque matches
//! too (its slender-body error is `O((b/a)^2)`). Cosine node spacing resolves the tips; with
//! uniform spacing the error decays only like `1/n` and is shown to fall under refinement.

use crate::common;

use flagella::geometry::{Shape, Spheroid, SpheroidSpacing};
use flagella::hydro::{resistance_matrix, HydroModel, HydroSystem, Regularization, RssOptions};
use flagella::{Mat6, Vec3};

fn spheroid_resistance(aspect: f64, segment_length: f64, spacing: SpheroidSpacing) -> Mat6 {
    let a = 1.0;
    let shape = Shape::Spheroid(Spheroid {
        semi_major: a,
        semi_minor: a / aspect,
        origin: Vec3::zeros(),
        axis: Vec3::new(0.0, 0.0, 1.0),
        spacing,
    });
    let filament = shape.discretize(segment_length, "filament[0]").unwrap();
    let model = HydroModel::Rss(RssOptions {
        regularization: Regularization::slender_body(),
        rotlet_correction: true,
        ..RssOptions::default()
    });
    let system = HydroSystem::new(&model, &[filament], 1.0, faer::Par::Seq).unwrap();
    resistance_matrix(&system, &Vec3::zeros()).unwrap().matrix
}

/// Relative errors (axial translation, transverse translation, transverse rotation, axial
/// rotation) against Chwang & Wu.
fn errors(k: &Mat6, aspect: f64) -> [f64; 4] {
    let (axial, transverse, rot_transverse, rot_axial) = common::chwang_wu(1.0, 1.0 / aspect, 1.0);
    [
        k[(2, 2)] / axial - 1.0,
        0.5 * (k[(0, 0)] + k[(1, 1)]) / transverse - 1.0,
        0.5 * (k[(3, 3)] + k[(4, 4)]) / rot_transverse - 1.0,
        k[(5, 5)] / rot_axial - 1.0,
    ]
}

#[test]
fn translation_and_rotation_match_chwang_wu() {
    for aspect in [20.0, 50.0, 100.0] {
        // About 2 aspect cosine-spaced segments: segment length / eps ~ 1 everywhere.
        for refinement in [1.0, 2.0] {
            let segment_length = std::f64::consts::PI / (2.0 * aspect * refinement);
            let k = spheroid_resistance(aspect, segment_length, SpheroidSpacing::Cosine);
            let e = errors(&k, aspect);
            eprintln!(
                "aspect {aspect} refinement {refinement}: errors {:+.3e} {:+.3e} {:+.3e} {:+.3e}",
                e[0], e[1], e[2], e[3]
            );
            assert!(
                e[0].abs() < 0.005,
                "aspect {aspect}: axial translation off by {:.3e}",
                e[0]
            );
            assert!(
                e[1].abs() < 0.005,
                "aspect {aspect}: transverse translation off by {:.3e}",
                e[1]
            );
            assert!(
                e[2].abs() < 0.015,
                "aspect {aspect}: transverse rotation off by {:.3e}",
                e[2]
            );
            assert!(
                e[3].abs() < 0.015,
                "aspect {aspect}: axial rotation off by {:.3e}",
                e[3]
            );
        }
    }
}

#[test]
fn uniform_spacing_converges_under_refinement() {
    let aspect = 50.0;
    let mut previous = f64::INFINITY;
    for segments in [30.0, 60.0, 120.0] {
        let k = spheroid_resistance(aspect, 2.0 / segments, SpheroidSpacing::Uniform);
        let e = errors(&k, aspect);
        let worst = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(
            worst < previous,
            "error {worst:.3e} did not fall below {previous:.3e}"
        );
        previous = worst;
    }
}

#[test]
fn the_resistance_is_symmetric_and_decoupled_for_a_spheroid() {
    let k = spheroid_resistance(20.0, std::f64::consts::PI / 40.0, SpheroidSpacing::Cosine);
    // A body with three mirror planes has no translation-rotation coupling.
    for i in 0..3 {
        for j in 3..6 {
            assert!(
                k[(i, j)].abs() < 1e-10 * k[(0, 0)],
                "coupling K[{i},{j}] = {:e}",
                k[(i, j)]
            );
        }
    }
    assert!((k[(0, 0)] - k[(1, 1)]).abs() < 1e-10 * k[(0, 0)]);
}
