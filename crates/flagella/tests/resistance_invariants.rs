//! Invariants of the grand resistance matrix `K` of a helix (Purcell 1997):
//! reciprocity (the exact `K` is symmetric; the RSS one is symmetric up to its discretisation
//! error, which falls under refinement), objectivity (a rigid rotation `Q` of the whole set
//! gives `diag(Q,Q) K diag(Q,Q)^T` to rounding), mirror symmetry (a left-handed helix is the
//! mirror image of a right-handed one: `K_left = P K_right P`, `P = diag(1,-1,1,-1,1,-1)`,
//! so the thrust coupling flips sign) and the change of reference point
//! (`K(c') = S^T K(c) S` with the rigid-motion transfer `S`).

use flagella::geometry::{Filament, Handedness, Helix, Shape};
use flagella::hydro::{
    resistance_matrix, HydroModel, HydroSystem, Regularization, RftCoefficients, RssOptions,
};
use flagella::{Mat3, Mat6, Vec3};
use nalgebra::{Rotation3, Unit};

fn rss(factor: f64) -> HydroModel {
    HydroModel::Rss(RssOptions {
        regularization: Regularization::RadiusFactor(factor),
        ..RssOptions::default()
    })
}

fn helix_filament(handedness: Handedness, segment_length: f64) -> Filament {
    let helix = Helix {
        handedness,
        ..Helix::paper_table1()
    };
    Shape::Helix(helix)
        .discretize(segment_length, "filament[0]")
        .unwrap()
}

fn k_of(model: &HydroModel, filaments: &[Filament], about: &Vec3) -> Mat6 {
    let system = HydroSystem::new(model, filaments, 1.0, faer::Par::Seq).unwrap();
    resistance_matrix(&system, about).unwrap().matrix
}

fn rel(a: &Mat6, b: &Mat6) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn asymmetry_is_small_and_falls_under_refinement() {
    let mut previous = f64::INFINITY;
    let about = Vec3::new(0.0, 0.0, 0.0);
    for segment_length in [10e-3, 5e-3, 2.5e-3] {
        let f = helix_filament(Handedness::Right, segment_length);
        let system = HydroSystem::new(&rss(1.031), &[f], 1.0, faer::Par::Seq).unwrap();
        let asym = resistance_matrix(&system, &about)
            .unwrap()
            .relative_asymmetry(0.0954);
        eprintln!("segment {segment_length}: relative asymmetry {asym:.3e}");
        assert!(asym < 0.05, "asymmetry {asym:.3e}");
        assert!(
            asym < previous,
            "asymmetry {asym:.3e} did not fall below {previous:.3e}"
        );
        previous = asym;
    }
}

fn block_rotate(k: &Mat6, q: &Mat3) -> Mat6 {
    let mut big = Mat6::zeros();
    big.fixed_view_mut::<3, 3>(0, 0).copy_from(q);
    big.fixed_view_mut::<3, 3>(3, 3).copy_from(q);
    big * k * big.transpose()
}

#[test]
fn rigid_rotation_of_the_whole_set_rotates_k() {
    // Two interacting helices, as on the robot, plus an off-origin reference point.
    let h1 = Helix {
        origin: Vec3::new(0.011, 0.0, 0.0),
        ..Helix::paper_table1()
    };
    let h2 = Helix {
        origin: Vec3::new(-0.011, 0.0, 0.0),
        phase: 0.7,
        ..Helix::paper_table1()
    };
    let filaments = vec![
        Shape::Helix(h1).discretize(5e-3, "filament[0]").unwrap(),
        Shape::Helix(h2).discretize(5e-3, "filament[1]").unwrap(),
    ];
    let about = Vec3::new(0.001, -0.002, -0.02);
    let rotation = Rotation3::from_axis_angle(&Unit::new_normalize(Vec3::new(0.3, -1.0, 0.4)), 1.234);
    let pivot = Vec3::new(0.05, 0.02, -0.01);
    let rotated: Vec<Filament> = filaments
        .iter()
        .map(|f| f.transformed(&rotation, &pivot, &Vec3::zeros()))
        .collect();
    let rotated_about = rotation * (about - pivot) + pivot;
    for model in [rss(1.031), HydroModel::Rft(RftCoefficients::Lighthill)] {
        let k = k_of(&model, &filaments, &about);
        let k_rot = k_of(&model, &rotated, &rotated_about);
        let want = block_rotate(&k, rotation.matrix());
        let err = rel(&k_rot, &want);
        assert!(err < 1e-10, "{}: rotated K differs by {err:.3e}", model.name());
    }
}

#[test]
fn left_handed_helix_is_the_mirror_image() {
    let p = Mat6::from_diagonal(&nalgebra::Vector6::new(1.0, -1.0, 1.0, -1.0, 1.0, -1.0));
    for model in [
        rss(1.031),
        rss(1.6487),
        HydroModel::Rft(RftCoefficients::GrayHancock),
    ] {
        let right = k_of(&model, &[helix_filament(Handedness::Right, 5e-3)], &Vec3::zeros());
        let left = k_of(&model, &[helix_filament(Handedness::Left, 5e-3)], &Vec3::zeros());
        let err = rel(&left, &(p * right * p));
        assert!(err < 1e-10, "{}: mirror relation off by {err:.3e}", model.name());
        // The axial thrust coupling B_zz = K[2,5] flips sign and is not negligible.
        assert!(right[(2, 5)] * left[(2, 5)] < 0.0);
        assert!(right[(2, 5)].abs() > 1e-3 * (right[(2, 2)] * right[(5, 5)]).sqrt());
    }
}

#[test]
fn change_of_reference_point_follows_the_transfer_law() {
    let f = helix_filament(Handedness::Right, 5e-3);
    let c = Vec3::zeros();
    let c2 = Vec3::new(0.01, -0.02, 0.03);
    let model = rss(1.031);
    let k = k_of(&model, std::slice::from_ref(&f), &c);
    let k2 = k_of(&model, &[f], &c2);
    // A motion (U', W) about c2 is the motion (U' + W x (c - c2), W) about c; the torque about
    // c2 is T(c) + (c - c2) x F.
    let r = c - c2;
    let skew = r.cross_matrix();
    let mut s = Mat6::identity();
    s.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew));
    let mut t = Mat6::identity();
    t.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew);
    let want = t * k * s;
    let err = rel(&k2, &want);
    assert!(err < 1e-10, "transfer law off by {err:.3e}");
}
