//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::elastic::banded`
mod banded {

    use flagella::elastic::banded::*;

    /// A banded system that needs pivoting (zero diagonal) against the dense reference
    /// residual.
    #[test]
    fn banded_lu_solves_a_system_that_needs_pivoting() {
        let (n, kl, ku) = (37, 4, 3);
        let mut a = BandedMatrix::zeros(n, kl, ku);
        let mut seed = 1u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for i in 0..n {
            for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                if i != j {
                    a.add(i, j, rnd());
                }
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).sin()).collect();
        let mut b = a.mul_vec(&x);
        a.clone().solve(&mut b).unwrap();
        let err = x.iter().zip(&b).map(|(u, v)| (u - v).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10, "error {err}");
        // A fixed degree of freedom becomes an identity row and column.
        let mut f = a.clone();
        f.fix(5);
        assert_eq!(f.get(5, 5), 1.0);
        assert_eq!(f.get(5, 6), 0.0);
        assert_eq!(f.get(7, 5), 0.0);
        // A singular matrix is reported, not divided by.
        assert!(BandedMatrix::zeros(4, 1, 1).solve(&mut [1.0; 4]).is_err());
    }
}

/// `flagella::elastic::frames`
mod frames {
    use approx::assert_relative_eq;
    use flagella::elastic::frames::*;
    use flagella::Vec3;

    #[test]
    fn transport_is_the_minimal_rotation() {
        let t1 = Vec3::new(1.0, 0.2, -0.3).normalize();
        let t2 = Vec3::new(0.4, 1.0, 0.5).normalize();
        let u = any_perpendicular(&t1);
        let v = parallel_transport(&u, &t1, &t2);
        // Unit length, perpendicular to t2, and t1 itself goes onto t2.
        assert_relative_eq!(v.norm(), 1.0, epsilon = 1e-14);
        assert!(v.dot(&t2).abs() < 1e-14);
        assert_relative_eq!(parallel_transport(&t1, &t1, &t2), t2, epsilon = 1e-14);
        // The component along the binormal is untouched.
        let b = t1.cross(&t2).normalize();
        assert_relative_eq!(v.dot(&b), u.dot(&b), epsilon = 1e-14);
        // Rotating by the signed angle between u and v about t2 after the transport is
        // the identity.
        assert!(signed_angle(&v, &v, &t2).abs() < 1e-14);
        let w = rotate_about(&v, &t2, 0.7);
        assert_relative_eq!(signed_angle(&v, &w, &t2), 0.7, epsilon = 1e-13);
    }
}

/// `flagella::elastic::contact::broad_phase`
mod broad_phase {

    use flagella::elastic::contact::broad_phase::*;
    use flagella::elastic::contact::{surface_gap, ContactSegment};
    use flagella::Vec3;

    #[test]
    fn the_tree_finds_exactly_the_pairs_within_reach() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let segments: Vec<ContactSegment> = (0..400)
            .map(|i| {
                let start = Vec3::new(uniform(), uniform(), uniform());
                let end = start + 0.05 * Vec3::new(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5);
                ContactSegment {
                    rod: i % 3,
                    arc: (i as f64, i as f64 + 0.05),
                    start,
                    end,
                    radius: 0.004,
                }
            })
            .collect();
        let reach = 0.01;
        let got = candidate_pairs(&segments, reach);
        let near = |a: &ContactSegment, b: &ContactSegment| surface_gap(a, b) <= reach;
        // Every pair within reach is a candidate (the boxes may add a few more).
        for i in 0..segments.len() {
            for j in i + 1..segments.len() {
                let (a, b) = (&segments[i], &segments[j]);
                if near(a, b) && may_touch(a, b) {
                    assert!(got.binary_search(&(i, j)).is_ok(), "pair ({i}, {j}) missed");
                }
            }
        }
        assert!(got.windows(2).all(|w| w[0] < w[1]));
        assert!(
            !got.is_empty() && got.len() < segments.len() * 10,
            "{}",
            got.len()
        );
    }

    #[test]
    fn neighbours_along_one_rod_are_excluded() {
        let edge = |k: usize| ContactSegment {
            rod: 0,
            arc: (0.001 * k as f64, 0.001 * (k + 1) as f64),
            start: Vec3::new(0.001 * k as f64, 0.0, 0.0),
            end: Vec3::new(0.001 * (k + 1) as f64, 0.0, 0.0),
            radius: 0.001,
        };
        // pi (r_a + r_b) = 6.3 mm of contour: edges 0 and 7 (6 mm apart) are excluded,
        // edges 0 and 8 (7 mm) may touch.
        assert!(!may_touch(&edge(0), &edge(7)));
        assert!(may_touch(&edge(0), &edge(8)));
        assert!(candidate_pairs(&(0..5).map(edge).collect::<Vec<_>>(), 0.001).is_empty());
    }
}

/// `flagella::elastic::contact::distance`
mod distance {
    use flagella::elastic::contact::distance::*;

    /// The distance by brute force over a fine grid of both parameters, refined around
    /// the best grid point (independent of the case split).
    fn brute_force(p0: &Point<f64>, p1: &Point<f64>, q0: &Point<f64>, q1: &Point<f64>) -> f64 {
        let at = |s: f64, t: f64| {
            let d: Vec<f64> = (0..3)
                .map(|k| p0[k] + s * (p1[k] - p0[k]) - q0[k] - t * (q1[k] - q0[k]))
                .collect();
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        };
        let (mut best, mut centre, mut width) = (f64::INFINITY, (0.5, 0.5), 1.0);
        for _ in 0..12 {
            let n = 40;
            let mut next = centre;
            for i in 0..=n {
                for j in 0..=n {
                    let s = (centre.0 + width * (i as f64 / n as f64 - 0.5)).clamp(0.0, 1.0);
                    let t = (centre.1 + width * (j as f64 / n as f64 - 0.5)).clamp(0.0, 1.0);
                    let d = at(s, t);
                    if d < best {
                        best = d;
                        next = (s, t);
                    }
                }
            }
            centre = next;
            width *= 0.2;
        }
        best
    }

    #[test]
    fn the_case_split_finds_the_brute_force_minimum() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..300 {
            let mut point = || [uniform(), uniform(), uniform()];
            let (p0, p1, q0) = (point(), point(), point());
            // Every tenth pair parallel (q1 - q0 along p1 - p0).
            let q1 = if case % 10 == 0 {
                [
                    q0[0] + 0.7 * (p1[0] - p0[0]),
                    q0[1] + 0.7 * (p1[1] - p0[1]),
                    q0[2] + 0.7 * (p1[2] - p0[2]),
                ]
            } else {
                point()
            };
            let got = segment_distance(&p0, &p1, &q0, &q1, 0.0);
            let want = brute_force(&p0, &p1, &q0, &q1);
            assert!((got - want).abs() < 1e-9, "case {case}: {got} vs {want}");
        }
    }

    #[test]
    fn crossing_and_end_to_end_distances_are_exact() {
        // Perpendicular edges 0.3 apart: the distance is the offset.
        let d: f64 = segment_distance(
            &[-1.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0],
            &[0.0, -1.0, 0.3],
            &[0.0, 1.0, 0.3],
            0.0,
        );
        assert!((d - 0.3).abs() < 1e-15);
        // Collinear, end to end with a gap of 0.25.
        let d: f64 = segment_distance(
            &[0.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0],
            &[1.25, 0.0, 0.0],
            &[2.0, 0.0, 0.0],
            0.0,
        );
        assert!((d - 0.25).abs() < 1e-15);
    }
}

/// `flagella::elastic::contact::head`
mod head {
    use flagella::body::head::HeadShape;
    use flagella::elastic::contact::ContactModel;
    use flagella::Vec3;
    use nalgebra::UnitQuaternion;

    use approx::assert_relative_eq;
    use flagella::elastic::contact::head::*;

    fn cylinder(rotation: UnitQuaternion<f64>, origin: Vec3) -> HeadObstacle {
        HeadObstacle {
            shape: HeadShape::Cylinder {
                radius: 0.025,
                height: 0.043,
            },
            rotation,
            origin,
        }
    }

    #[test]
    fn the_cylinder_distance_is_exact_at_face_side_and_rim() {
        let head = cylinder(UnitQuaternion::identity(), Vec3::zeros());
        let d = |p: [f64; 3]| head.signed_distance(p);
        // Below the bottom face, beside the side, beyond the rim, inside near the side.
        assert_relative_eq!(d([0.01, 0.0, 0.0215 + 0.002]), 0.002, max_relative = 1e-12);
        assert_relative_eq!(d([0.0, 0.03, 0.01]), 0.005, max_relative = 1e-12);
        assert_relative_eq!(d([0.028, 0.0, -0.0255]), 5e-3, max_relative = 1e-12);
        assert_relative_eq!(d([0.024, 0.0, 0.0]), -1e-3, max_relative = 1e-9);
        // Sphere and spheroid vanish on their surfaces; the spheroid's is the distance to
        // first order.
        let sphere = HeadObstacle {
            shape: HeadShape::Sphere { radius: 0.02 },
            ..head
        };
        assert_relative_eq!(
            sphere.signed_distance([0.0, 0.0, 0.021]),
            1e-3,
            max_relative = 1e-12
        );
        let spheroid = HeadObstacle {
            shape: HeadShape::Spheroid {
                semi_major: 0.03,
                semi_minor: 0.02,
            },
            ..head
        };
        assert!(spheroid.signed_distance([0.0f64, 0.02, 0.0]).abs() < 1e-15);
        let h = 1e-5;
        assert_relative_eq!(
            spheroid.signed_distance([0.0, 0.0, 0.03 + h]),
            h,
            max_relative = 1e-3
        );
        assert_relative_eq!(
            spheroid.signed_distance([0.02 + h, 0.0, 0.0]),
            h,
            max_relative = 1e-3
        );
    }

    #[test]
    fn the_node_gradient_and_hessian_match_finite_differences_of_the_energy_in_a_turned_head() {
        let rotation = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.1);
        let head = cylinder(rotation, Vec3::new(0.01, -0.02, 0.005));
        let model = ContactModel::new(50.0, 1e-5).unwrap();
        let radius = 3e-4;
        // A point just off the bottom face near the rim, in the lab.
        let body = Vec3::new(0.02, 0.004, 0.0215 + radius + 2e-6);
        let x = rotation * (body - head.origin);
        let c = head.node(&model, &x, radius).expect("within reach");
        assert_relative_eq!(c.gap, 2e-6, max_relative = 1e-6);
        let energy = |p: &Vec3| head.node(&model, p, radius).map_or(0.0, |c| c.energy);
        let h = 1e-8;
        for k in 0..3 {
            let e = Vec3::ith(k, h);
            let fd = (energy(&(x + e)) - energy(&(x - e))) / (2.0 * h);
            assert_relative_eq!(c.gradient[k], fd, max_relative = 1e-5, epsilon = 1e-12);
            let grad = |p: &Vec3| head.node(&model, p, radius).map_or(Vec3::zeros(), |c| c.gradient);
            let fd_col = (grad(&(x + e)) - grad(&(x - e))) / (2.0 * h);
            for l in 0..3 {
                assert_relative_eq!(c.hessian[(l, k)], fd_col[l], max_relative = 1e-4, epsilon = 1e-6);
            }
        }
        // The force pushes the node out along the face normal, z_B in the lab.
        let normal = rotation * Vec3::z();
        assert_relative_eq!((-c.gradient).normalize().dot(&normal), 1.0, max_relative = 1e-9);
        assert_relative_eq!(c.gradient.norm(), model.force_of_gap(c.gap), max_relative = 1e-9);
        // Out of reach: nothing.
        assert!(head.node(&model, &(x + 0.01 * normal), radius).is_none());
    }
}
