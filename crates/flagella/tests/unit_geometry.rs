//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::geometry::frame`
mod frame {
    use flagella::Vec3;

    use flagella::geometry::*;

    #[test]
    fn maps_ez_onto_axis() {
        for axis in [
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.3, -0.4, 0.5),
        ] {
            let r = axis_rotation(&axis);
            assert!((r * Vec3::z() - axis.normalize()).norm() < 1e-14);
        }
    }
}

/// `flagella::geometry::helix`
mod helix {

    use flagella::geometry::*;

    #[test]
    fn nodes_lie_on_the_helix_with_equal_contour_segments() {
        let h = Helix::paper_table1();
        let f = h.discretize(5e-3, "filament[0]").unwrap();
        let (lo, hi) = f.segment_length_range();
        assert!(hi <= 5e-3 && (hi - lo) < 1e-12);
        // chord length of a helix arc of contour length c: sqrt((2R sin(c/(2L)*2pi/2))^2 + ...)
        let turns = h.turns();
        assert!((turns - 3.0).abs() < 1e-12);
        for x in &f.nodes {
            let rho = (x.x * x.x + x.y * x.y).sqrt();
            assert!((rho - h.helix_radius).abs() < 1e-15);
        }
        // Contour length of the polyline converges to l L / lambda from below.
        assert!(f.contour_length() < h.helical_contour_length());
        assert!(f.contour_length() > 0.99 * h.helical_contour_length());
    }

    #[test]
    fn left_handed_is_the_mirror_image() {
        let right = Helix::paper_table1();
        let left = Helix {
            handedness: Handedness::Left,
            ..right.clone()
        };
        let fr = right.discretize(5e-3, "f").unwrap();
        let fl = left.discretize(5e-3, "f").unwrap();
        for (a, b) in fr.nodes.iter().zip(&fl.nodes) {
            assert_eq!(a.x, b.x);
            assert_eq!(a.y, -b.y);
            assert_eq!(a.z, b.z);
        }
    }

    #[test]
    fn rejects_bad_geometry() {
        let mut h = Helix::paper_table1();
        h.filament_radius = h.helix_radius;
        let e = h.validate("filament[0]").unwrap_err();
        assert_eq!(e.field(), Some("filament[0].filament_radius"));
        let mut h = Helix::paper_table1();
        h.pitch = f64::NAN;
        assert_eq!(h.validate("f").unwrap_err().field(), Some("f.pitch"));
        // A segment longer than the filament names the segment length and the filament's
        // length key; a number of segments beyond the budget names the segment length.
        let h = Helix::paper_table1();
        let e = h.discretize(1.0, "f").unwrap_err();
        assert_eq!(e.field(), Some("discretization.segment_length"));
        assert!(e.to_string().contains("axial_length"), "{e}");
        let e = h.discretize(1e-9, "f").unwrap_err();
        assert_eq!(e.field(), Some("discretization.segment_length"));
        assert!(e.to_string().contains("use segment_length >="), "{e}");
    }
}

/// `flagella::geometry::surface`
mod surface {
    use flagella::Vec3;

    use flagella::geometry::surface::*;
    use std::f64::consts::PI;

    fn body(shape: BodyShape, resolution: usize) -> Body {
        Body {
            shape,
            center: Vec3::new(0.1, -0.2, 0.3),
            axis: Vec3::new(1.0, 2.0, 2.0) / 3.0,
            resolution,
            refinement: 3,
            epsilon: 1e-4,
        }
    }

    #[test]
    fn areas_and_centroids_match_the_exact_surfaces() {
        let (a, b): (f64, f64) = (0.03, 0.015);
        let e = (1.0 - (b / a) * (b / a)).sqrt();
        let cases = [
            (BodyShape::Sphere { radius: a }, 4.0 * PI * a * a),
            (
                BodyShape::Spheroid {
                    semi_major: a,
                    semi_minor: b,
                },
                2.0 * PI * b * b * (1.0 + a / (b * e) * e.asin()),
            ),
            (
                BodyShape::Cylinder { radius: b, height: a },
                2.0 * PI * b * a + 2.0 * PI * b * b,
            ),
        ];
        for (shape, exact) in cases {
            let s = body(shape, 5).surface();
            assert!(
                (s.area() / exact - 1.0).abs() < 1e-8,
                "{shape:?}: {} vs {exact}",
                s.area()
            );
            let c: Vec3 = s.cells.iter().map(|c| c.area * c.centroid).sum::<Vec3>() / s.area();
            assert!(
                (c - body(shape, 5).center).norm() < 1e-9 * a,
                "{shape:?}: centroid {c:?}"
            );
            for q in &s.quadrature {
                assert!(body(shape, 5).inside_function(&q.point).abs() < 1e-12);
            }
        }
    }
}
