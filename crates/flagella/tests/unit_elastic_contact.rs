//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

mod contact {
    //! Tests of the contact energy: derivatives against finite differences, and equilibria of
    //! rods pressed together against the applied force.

    use flagella::elastic::contact::distance::segment_distance;
    use flagella::Vec3;
    use nalgebra::SVector;

    use flagella::elastic::contact::*;

    const RADIUS: f64 = 1e-3;

    /// A straight rod of `edges` edges of length `edge` from `start` along `direction`.
    fn rod(index: usize, start: Vec3, direction: Vec3, edges: usize, edge: f64) -> Vec<ContactSegment> {
        (0..edges)
            .map(|k| ContactSegment {
                rod: index,
                arc: (k as f64 * edge, (k + 1) as f64 * edge),
                start: start + direction * (k as f64 * edge),
                end: start + direction * ((k + 1) as f64 * edge),
                radius: RADIUS,
            })
            .collect()
    }

    fn model() -> ContactModel {
        ContactModel::new(100.0, 1e-5).unwrap()
    }

    #[test]
    fn gradient_and_hessian_match_finite_differences() {
        let model = model();
        // A skew pair with a gap of half a width, so the energy is well inside its curved part.
        let gap = 0.5 * model.width;
        let a = ContactSegment {
            rod: 0,
            arc: (0.0, 0.004),
            start: Vec3::new(-0.002, 0.0003, 0.0),
            end: Vec3::new(0.002, -0.0002, 0.0001),
            radius: RADIUS,
        };
        let base = vec![a.clone(), a.clone()];
        let (p0, p1) = (point(&a.start), point(&a.end));
        let mut b = ContactSegment {
            rod: 1,
            arc: (0.0, 0.004),
            start: Vec3::new(0.0005, -0.002, 0.0),
            end: Vec3::new(-0.0003, 0.002, 0.0004),
            radius: RADIUS,
        };
        // Move b along z until the gap is `gap`.
        let d = segment_distance(&p0, &p1, &point(&b.start), &point(&b.end), 0.0);
        let lift = Vec3::new(0.0, 0.0, 2.0 * RADIUS + gap - d);
        let normal_gap =
            |b: &ContactSegment| segment_distance(&p0, &p1, &point(&b.start), &point(&b.end), 0.0);
        for _ in 0..50 {
            let now = normal_gap(&b) - 2.0 * RADIUS;
            let step = lift.normalize() * (gap - now);
            b.start += step;
            b.end += step;
        }
        let mut segments = base;
        segments[1] = b;
        let contact = model.pair(&segments, 0, 1).unwrap();
        assert!((contact.gap - gap).abs() < 1e-12, "{}", contact.gap);
        let energy_at = |x: &SVector<f64, 12>| {
            let mut s = segments.clone();
            s[0].start = Vec3::new(x[0], x[1], x[2]);
            s[0].end = Vec3::new(x[3], x[4], x[5]);
            s[1].start = Vec3::new(x[6], x[7], x[8]);
            s[1].end = Vec3::new(x[9], x[10], x[11]);
            model.pair(&s, 0, 1).unwrap()
        };
        let x: SVector<f64, 12> = SVector::from_iterator(
            [
                &segments[0].start,
                &segments[0].end,
                &segments[1].start,
                &segments[1].end,
            ]
            .into_iter()
            .flat_map(|v| [v.x, v.y, v.z]),
        );
        let h = 1e-9;
        let g_scale = contact.gradient.amax();
        let h_scale = contact.hessian.amax();
        for k in 0..12 {
            let (mut up, mut down) = (x, x);
            up[k] += h;
            down[k] -= h;
            let (cu, cd) = (energy_at(&up), energy_at(&down));
            let fd_gradient = (cu.energy - cd.energy) / (2.0 * h);
            // Central differences: error ~ (h / w)^2 = 1e-8 of the scale.
            assert!(
                (fd_gradient - contact.gradient[k]).abs() < 1e-6 * g_scale,
                "gradient {k}: {fd_gradient} vs {}",
                contact.gradient[k]
            );
            for m in 0..12 {
                let fd_hessian = (cu.gradient[m] - cd.gradient[m]) / (2.0 * h);
                assert!(
                    (fd_hessian - contact.hessian[(m, k)]).abs() < 1e-5 * h_scale,
                    "hessian ({m}, {k}): {fd_hessian} vs {}",
                    contact.hessian[(m, k)]
                );
            }
        }
        // Action and reaction: the forces on the two edges sum to zero.
        let net: f64 = (0..3)
            .map(|c| (0..4).map(|p| contact.gradient[3 * p + c]).sum::<f64>().abs())
            .fold(0.0, f64::max);
        assert!(net < 1e-12 * g_scale, "net force {net}");
    }

    #[test]
    fn the_force_is_minus_the_energy_derivative_and_decays() {
        let model = model();
        for gap in [-3e-5, -1e-5, 0.0, 1e-5, 5e-5] {
            let e = |g: f64| model.energy_of_gap(g);
            let fd = -(e(gap + 1e-10) - e(gap - 1e-10)) / 2e-10;
            let force = model.force_of_gap(gap);
            assert!(
                (fd - force).abs() < 1e-6 * force.max(1e-12),
                "gap {gap}: {fd} vs {force}"
            );
        }
        // Deep overlap: the quadratic penalty k |g|.
        let deep = -50.0 * model.width;
        assert!((model.force_of_gap(deep) / (model.stiffness * -deep) - 1.0).abs() < 1e-3);
        // At the cutoff the force is negligible.
        assert!(model.force_of_gap(model.cutoff()) < 1e-8 * model.stiffness * model.width);
    }

    /// Newton on the offset `s` of `moving` along `normal`, pressed against `fixed` by a force
    /// `force` (N) along `-normal`: the equilibrium offset, the total contact force along
    /// `normal` there and the number of active pairs.
    fn press(
        model: &ContactModel,
        fixed: &[ContactSegment],
        moving: &[ContactSegment],
        normal: Vec3,
        force: f64,
    ) -> (f64, f64, usize) {
        let at = |s: f64| {
            let mut segments = fixed.to_vec();
            segments.extend(moving.iter().map(|m| ContactSegment {
                start: m.start + normal * s,
                end: m.end + normal * s,
                ..m.clone()
            }));
            segments
        };
        let first_moving = fixed.len();
        let loads = |s: f64| {
            let (mut push, mut stiffness, mut active) = (0.0, 0.0, 0);
            for c in model.contacts(&at(s)) {
                // Which of the pair's four end points move with `s`.
                let (a_moves, b_moves) = (c.segments.0 >= first_moving, c.segments.1 >= first_moving);
                let moves = [a_moves, a_moves, b_moves, b_moves];
                let mut dn = SVector::<f64, 12>::zeros();
                for (p, &m) in moves.iter().enumerate() {
                    if m {
                        for k in 0..3 {
                            dn[3 * p + k] = normal[k];
                        }
                    }
                }
                push -= c.gradient.dot(&dn);
                stiffness += (dn.transpose() * c.hessian * dn)[(0, 0)];
                active += 1;
            }
            (push, stiffness, active)
        };
        // Start with a gap of one width, where the pairs already interact.
        let mut s = 0.0;
        for _ in 0..200 {
            let (push, stiffness, _) = loads(s);
            let residual = force - push;
            if residual.abs() < 1e-12 * force {
                break;
            }
            // Newton on push(s) = force, with the step limited to a width.
            let step = (-residual / stiffness).clamp(-model.width, model.width);
            s += step;
        }
        let (push, _, active) = loads(s);
        (s, push, active)
    }

    #[test]
    fn crossed_rods_pressed_together_stop_at_contact_with_the_applied_force() {
        let model = model();
        let edge = 2e-3;
        let fixed = rod(0, Vec3::new(-5.0 * edge, -0.5 * edge, 0.0), Vec3::x(), 10, edge);
        // Perpendicular, crossing the middle of an edge, one width above contact.
        let z0 = 2.0 * RADIUS + model.width;
        let moving = rod(1, Vec3::new(0.5 * edge, -5.0 * edge, z0), Vec3::y(), 10, edge);
        let force = 1e-3;
        let (s, push, active) = press(&model, &fixed, &moving, Vec3::z(), force);
        let gap = z0 + s - 2.0 * RADIUS;
        assert!(
            (push - force).abs() < 1e-10 * force,
            "contact force {push} vs applied {force}"
        );
        assert_eq!(active, 1, "only the crossing pair is within the cutoff");
        // The gap solves force_of_gap(g) = F (bisection, independent of Newton).
        let expected = model.gap_of_force(force, 1e-3);
        assert!((gap - expected).abs() < 1e-12, "gap {gap} vs {expected}");
        // Within the stated tolerance of contact: |g| <= F / k + w.
        assert!(gap.abs() <= force / model.stiffness + model.width, "gap {gap}");
    }

    #[test]
    fn parallel_rods_pressed_together_share_the_force_and_do_not_pass_through() {
        let model = model();
        let edge = 1e-3;
        let fixed = rod(0, Vec3::zeros(), Vec3::x(), 20, edge);
        let z0 = 2.0 * RADIUS + model.width;
        let moving = rod(1, Vec3::new(0.3 * edge, 0.0, z0), Vec3::x(), 20, edge);
        for force in [1e-4, 1e-3, 1e-2] {
            let (s, push, active) = press(&model, &fixed, &moving, Vec3::z(), force);
            let gap = z0 + s - 2.0 * RADIUS;
            assert!(
                (push - force).abs() < 1e-10 * force,
                "contact force {push} vs {force}"
            );
            assert!(
                active > 20,
                "the contact is spread over the length: {active} pairs"
            );
            // Spread over `active` pairs a light load leaves the open-gap tail of the energy,
            // f = k w exp(-2 g / w) per pair: g <= w/2 ln(1 + active k w / F) (+ w of slack);
            // a heavy one the quadratic penalty, g >= -F / k (- w).
            let k_w = model.stiffness * model.width;
            let open = 0.5 * model.width * (1.0 + active as f64 * k_w / force).ln() + model.width;
            assert!(
                gap <= open && gap >= -force / model.stiffness - model.width,
                "F = {force}: gap {gap}"
            );
            assert!(
                gap.abs() < 0.05 * RADIUS,
                "F = {force}: gap {gap} beyond 5 % of the radius"
            );
            let segments: Vec<ContactSegment> = fixed
                .iter()
                .cloned()
                .chain(moving.iter().map(|m| ContactSegment {
                    start: m.start + Vec3::z() * s,
                    end: m.end + Vec3::z() * s,
                    ..m.clone()
                }))
                .collect();
            let min_gap = min_gap_between_rods(&segments).unwrap();
            assert!((min_gap - gap).abs() < 1e-12, "{min_gap} vs {gap}");
        }
    }

    #[test]
    fn bad_parameters_name_the_key() {
        let e = ContactModel::new(-1.0, 1e-5).unwrap_err();
        assert_eq!(e.field(), Some("contact.stiffness"));
        let e = ContactModel::new(1.0, f64::NAN).unwrap_err();
        assert_eq!(e.field(), Some("contact.width"));
    }
}
