//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::hydro::congruence`
mod congruence {
    use flagella::geometry::Filament;
    use flagella::{Mat3, Vec3};

    use crate::common::hydro::paper_helices;
    use flagella::hydro::congruence::*;
    use flagella::hydro::rss::assemble_block;

    fn moved(f: &Filament, q: &Mat3, t: Vec3) -> Filament {
        let mut g = f.clone();
        for x in g.nodes.iter_mut() {
            *x = q * *x + t;
        }
        g
    }

    /// `Q_blk a Q_blk^T` equals `b` to `1e-12` of its largest entry (rounding of the
    /// kernel's sums).
    fn assert_rotated_block(a: &faer::Mat<f64>, q: &Mat3, b: &faer::Mat<f64>) {
        let mut rotated = a.clone();
        rotate_nodes(rotated.as_mut(), q);
        let mut rotated = rotated.transpose().to_owned();
        rotate_nodes(rotated.as_mut(), q);
        let error = (rotated.transpose() - b).norm_max() / b.norm_max();
        assert!(error < 1e-12, "{error:e}");
    }

    #[test]
    fn translated_and_rotated_copies_are_detected_and_a_perturbed_copy_is_not() {
        let (filaments, epsilon) = paper_helices(&[Vec3::zeros()], 0.05, 4e-3);
        let (f, e) = (&filaments[0], &epsilon[0]);
        let q = *nalgebra::Rotation3::from_axis_angle(
            &nalgebra::Unit::new_normalize(Vec3::new(1.0, 2.0, -0.5)),
            0.7,
        )
        .matrix();
        let shifted = moved(f, &Mat3::identity(), Vec3::new(0.02, -0.01, 0.003));
        let turned = moved(f, &q, Vec3::new(-0.01, 0.0, 0.04));
        let found = congruence(f, e, &shifted, e).unwrap();
        assert!((found - Mat3::identity()).norm() < 1e-12);
        let found = congruence(f, e, &turned, e).unwrap();
        assert!((found - q).norm() < 1e-12, "{found} vs {q}");
        let mut perturbed = turned.clone();
        perturbed.nodes[3].x += 1e-9;
        assert!(congruence(f, e, &perturbed, e).is_none());
        let other_eps: Vec<f64> = e.iter().map(|x| 1.01 * x).collect();
        assert!(congruence(f, e, &turned, &other_eps).is_none());
        // A mirror image is not a rigid motion.
        let mirror = moved(f, &Mat3::from_diagonal(&Vec3::new(-1.0, 1.0, 1.0)), Vec3::zeros());
        assert!(congruence(f, e, &mirror, e).is_none());
        let all = [f.clone(), perturbed, turned];
        let eps = vec![e.clone(); 3];
        let found = classes(&all, &eps);
        assert_eq!((found[0].0, found[1].0, found[2].0), (0, 1, 0));
        // The rotated self block is the moved filament's own self block.
        let a = assemble_block(&f.nodes, f, e);
        let b = assemble_block(&all[2].nodes, &all[2], e);
        assert_rotated_block(&a, &q, &b);
    }

    /// Translated copies on a `columns x rows` grid, `spacing` apart.
    fn grid(columns: usize, rows: usize, spacing: f64) -> (Vec<Filament>, Vec<Vec<f64>>) {
        let origins: Vec<Vec3> = (0..rows)
            .flat_map(|r| (0..columns).map(move |c| Vec3::new(spacing * c as f64, spacing * r as f64, 0.0)))
            .collect();
        paper_helices(&origins, 0.05, 4e-3)
    }

    #[test]
    fn translated_copies_side_by_side_are_congruent_by_the_identity() {
        // Two parallel helices side by side, diagonally: two singular values of the joint
        // covariance nearly coincide, where the SVD alone missed the translation.
        let (f, e) = grid(2, 2, 0.02);
        let join = |i: usize, j: usize| {
            let nodes: Vec<Vec3> = f[i].nodes.iter().chain(&f[j].nodes).copied().collect();
            let eps: Vec<f64> = e[i].iter().chain(&e[j]).copied().collect();
            (nodes, eps)
        };
        let ((a, ea), (b, eb)) = (join(0, 3), join(1, 2));
        assert!(congruent_nodes(&a, &ea, &b, &eb).is_none(), "different offsets");
        let ((a, ea), (b, eb)) = (join(0, 3), join(0, 3));
        assert_eq!(congruent_nodes(&a, &ea, &b, &eb), Some(Mat3::identity()));
        let (g, _) = grid(3, 3, 0.02);
        let shift = g[4].nodes[0] - f[0].nodes[0];
        let moved: Vec<Vec3> = a.iter().map(|x| x + shift).collect();
        assert_eq!(congruent_nodes(&a, &ea, &moved, &ea), Some(Mat3::identity()));
    }

    #[test]
    fn the_pairs_of_a_grid_of_copies_fall_into_one_class_per_relative_position() {
        let (columns, rows) = (3, 2);
        let (filaments, epsilon) = grid(columns, rows, 0.02);
        let n = filaments.len();
        let found = pair_classes(&filaments, &epsilon);
        // (2 columns - 1)(2 rows - 1) relative positions, the self pairs' among them.
        assert_eq!(found.representatives.len(), (2 * columns - 1) * (2 * rows - 1));
        let offset = |i: usize, j: usize| {
            (
                (j % columns) as i64 - (i % columns) as i64,
                (j / columns) as i64 - (i / columns) as i64,
            )
        };
        for (p, &(class, rotation)) in found.of_pair.iter().enumerate() {
            let (i, j) = (p / n, p % n);
            let (i0, j0) = found.representatives[class];
            assert_eq!(offset(i, j), offset(i0, j0), "pair ({i}, {j})");
            assert!(rotation.is_none(), "a translation needs no rotation");
        }
        // A node moved by 1 nm makes its filament's pairs its own.
        let mut moved = filaments.clone();
        moved[5].nodes[7].x += 1e-9;
        let found = pair_classes(&moved, &epsilon);
        assert_eq!(found.of_pair[5 * n + 5].0, found.representatives.len() - 1);
        assert!((0..n).all(|j| found.representatives.contains(&(5, j))));
    }

    #[test]
    fn rotated_copies_around_an_axis_share_their_pair_blocks_rotated() {
        // Three copies turned by 120 degrees about the z axis, 20 mm from it: the cyclic
        // symmetry leaves the self pairs, the pairs (i, i + 1) and the pairs (i, i + 2).
        let (one, e) = paper_helices(&[Vec3::new(0.02, 0.0, 0.0)], 0.05, 4e-3);
        let turn = |k: usize| {
            *nalgebra::Rotation3::from_axis_angle(
                &Vec3::z_axis(),
                2.0 * std::f64::consts::PI * k as f64 / 3.0,
            )
            .matrix()
        };
        let filaments: Vec<Filament> = (0..3).map(|k| moved(&one[0], &turn(k), Vec3::zeros())).collect();
        let epsilon = vec![e[0].clone(); 3];
        let found = pair_classes(&filaments, &epsilon);
        assert_eq!(found.representatives, vec![(0, 0), (0, 1), (0, 2)]);
        let (class, rotation) = found.of_pair[3 + 2];
        assert_eq!(class, 1, "(1, 2) is (0, 1) turned");
        let q = rotation.expect("a turned pair");
        assert!((q - turn(1)).norm() < 1e-12, "{q} vs {}", turn(1));
        // A_12 = Q_blk A_01 Q_blk^T.
        let a = assemble_block(&filaments[0].nodes, &filaments[1], &epsilon[1]);
        let b = assemble_block(&filaments[1].nodes, &filaments[2], &epsilon[2]);
        assert_rotated_block(&a, &q, &b);
    }
}

/// `flagella::hydro::krylov`
mod krylov {
    use flagella::error::SolveError;

    use crate::common::hydro::on_threads;
    use faer::{Mat, MatMut};
    use flagella::hydro::krylov::*;

    /// A non-symmetric, non-normal test matrix with a known spread of eigenvalues.
    fn test_matrix(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            if i == j {
                2.0 + (i as f64 / n as f64)
            } else {
                0.3 / (1.0 + (i as f64 - 1.7 * j as f64).abs())
            }
        })
    }

    struct Diagonal(Vec<f64>);

    impl Preconditioner for Diagonal {
        fn apply_inverse(&self, mut x: MatMut<'_, f64>) {
            for j in 0..x.ncols() {
                for i in 0..x.nrows() {
                    x[(i, j)] /= self.0[i];
                }
            }
        }
    }

    #[test]
    fn solves_several_right_hand_sides_to_the_tolerance() {
        let n = 300;
        let a = test_matrix(n);
        let exact = Mat::from_fn(n, 3, |i, j| ((i * (j + 2)) as f64 * 0.37).sin());
        let b = &a * &exact;
        let diagonal = Diagonal((0..n).map(|i| a[(i, i)]).collect());
        let operator = DenseOperator::new(a);
        for restart in [5, 60] {
            let options = GmresOptions {
                tolerance: 1e-12,
                restart,
                max_iterations: 500,
            };
            let mut x = Mat::<f64>::zeros(n, 3);
            let stats = gmres(&operator, &diagonal, b.as_ref(), x.as_mut(), &options).unwrap();
            assert!(stats.residual <= 1e-12, "{stats:?}");
            let err = (0..3)
                .map(|j| (x.col(j) - exact.col(j)).norm_l2() / exact.col(j).norm_l2())
                .fold(0.0, f64::max);
            assert!(err < 1e-10, "restart {restart}: error {err:e}");
        }
    }

    #[test]
    fn a_warm_start_at_the_solution_needs_no_iteration_and_zero_rhs_gives_zero() {
        let n = 50;
        let a = test_matrix(n);
        let exact = Mat::from_fn(n, 2, |i, j| if j == 0 { (i as f64).cos() } else { 0.0 });
        let b = &a * &exact;
        let operator = DenseOperator::new(a);
        let mut x = exact.clone();
        x[(3, 1)] = 5.0;
        let stats = gmres(
            &operator,
            &Identity,
            b.as_ref(),
            x.as_mut(),
            &GmresOptions::default(),
        )
        .unwrap();
        assert_eq!(stats.iterations, 0);
        assert_eq!(x[(3, 1)], 0.0);
    }

    #[test]
    fn an_unreachable_tolerance_is_a_not_converged_error() {
        let n = 80;
        let operator = DenseOperator::new(test_matrix(n));
        let b = Mat::from_fn(n, 1, |i, _| 1.0 + i as f64);
        let mut x = Mat::<f64>::zeros(n, 1);
        let options = GmresOptions {
            tolerance: 1e-30,
            restart: 10,
            max_iterations: 40,
        };
        let err = gmres(&operator, &Identity, b.as_ref(), x.as_mut(), &options).unwrap_err();
        assert!(matches!(
            err,
            flagella::FlagellaError::Solve(SolveError::NotConverged { iterations: 40, .. })
        ));
    }

    #[test]
    fn the_parallel_dense_product_is_bit_identical_on_any_thread_count() {
        let n = 700;
        let operator = DenseOperator::new(test_matrix(n));
        let x = Mat::from_fn(n, 2, |i, j| ((i + 7 * j) as f64).sin());
        let on = |threads: usize| {
            let mut y = Mat::<f64>::zeros(n, 2);
            on_threads(threads, || operator.apply(x.as_ref(), y.as_mut()));
            y
        };
        let (one, three) = (on(1), on(3));
        for j in 0..2 {
            for i in 0..n {
                assert_eq!(one[(i, j)].to_bits(), three[(i, j)].to_bits());
            }
        }
    }
}

/// `flagella::hydro::precondition`
mod precondition {

    use flagella::hydro::krylov::Preconditioner;

    use faer::{Mat, Par};

    use flagella::hydro::precondition::*;

    #[test]
    fn inverts_a_block_diagonal_matrix_exactly_in_any_order() {
        let n = 9;
        let ranges = [0..4, 4..5, 5..9];
        let block_of = |i: usize| ranges.iter().position(|r| r.contains(&i)).unwrap();
        let a = Mat::from_fn(n, n, |i, j| {
            if block_of(i) != block_of(j) {
                0.0
            } else if i == j {
                3.0 + i as f64
            } else {
                1.0 / (1.0 + i as f64 + 2.0 * j as f64)
            }
        });
        let x = Mat::from_fn(n, 2, |i, j| (i as f64 + 0.5 * j as f64).sin());
        let ax = &a * &x;
        let mut y = ax.clone();
        BlockJacobi::from_dense(&a, &ranges)
            .unwrap()
            .apply_inverse(y.as_mut());
        assert!((&y - &x).norm_max() < 1e-14);
        // The same operator on reversed unknowns.
        let reversed: Vec<usize> = (0..n).rev().collect();
        let b = Mat::from_fn(n, n, |i, j| a[(reversed[i], reversed[j])]);
        let mut y = ax.clone();
        BlockJacobi::from_dense(&b, &ranges)
            .unwrap()
            .with_permutation(reversed)
            .apply_inverse(y.as_mut());
        assert!((&y - &x).norm_max() < 1e-14);
    }

    #[test]
    fn a_shared_factor_solves_congruent_blocks_as_their_own_factors_do() {
        use crate::common::hydro::paper_helices;
        use flagella::hydro::congruence::classes;
        use flagella::hydro::rss::assemble;
        use flagella::Vec3;
        let (mut filaments, epsilon) = paper_helices(&[Vec3::zeros(), Vec3::zeros()], 0.04, 4e-3);
        let q = *nalgebra::Rotation3::from_axis_angle(&Vec3::y_axis(), 2.1).matrix();
        for x in filaments[1].nodes.iter_mut() {
            *x = q * *x + Vec3::new(0.02, 0.01, 0.0);
        }
        let found = classes(&filaments, &epsilon);
        assert_eq!(found[1].0, 0);
        let a = assemble(&filaments, &epsilon);
        let n = a.nrows();
        let ranges = vec![0..n / 2, n / 2..n];
        let separate = BlockJacobi::from_dense(&a, &ranges).unwrap();
        let own = a.as_ref().submatrix(0, 0, n / 2, n / 2).to_owned();
        let shared = BlockJacobi::shared(ranges, vec![own], found.clone(), Par::Seq).unwrap();
        assert_eq!((shared.blocks(), shared.factorisations()), (2, 1));
        let b = Mat::from_fn(n, 2, |i, j| ((i * (j + 1)) as f64 * 0.31).cos());
        let (mut x1, mut x2) = (b.clone(), b.clone());
        separate.apply_inverse(x1.as_mut());
        shared.apply_inverse(x2.as_mut());
        let error = (&x1 - &x2).norm_max() / x1.norm_max();
        assert!(error < 1e-12, "{error:e}");
    }
}

/// `flagella::hydro::solver`
mod solver {

    use flagella::hydro::solver::*;

    #[test]
    fn auto_picks_by_size_and_explicit_choices_are_kept() {
        let auto = |nodes, ratio, fits| SolverChoice::Auto.resolve(nodes, ratio, fits);
        assert_eq!(auto(64, 3.0, true), SolverKind::Dense);
        assert_eq!(auto(AUTO_DENSE_MAX_NODES, 3.0, true), SolverKind::Dense);
        assert_eq!(auto(256, 3.0, true), SolverKind::Iterative);
        assert_eq!(auto(AUTO_DENSE_MAX_NODES + 1, 3.0, true), SolverKind::Iterative);
        assert_eq!(auto(AUTO_ITERATIVE_MAX_NODES + 1, 3.0, true), SolverKind::Fast);
        assert_eq!(auto(AUTO_DENSE_MAX_NODES + 1, 3.0, false), SolverKind::Fast);
        assert_eq!(
            auto(AUTO_ITERATIVE_MAX_NODES + 1, 0.5, true),
            SolverKind::Iterative
        );
        assert_eq!(auto(AUTO_ITERATIVE_MAX_NODES + 1, 0.5, false), SolverKind::Fast);
        assert_eq!(
            SolverChoice::Dense.resolve(1_000_000, 3.0, false),
            SolverKind::Dense
        );
        assert_eq!(SolverChoice::Fast.resolve(10, 0.1, true), SolverKind::Fast);
        assert_eq!(
            SolverChoice::Iterative.resolve(10, 3.0, true),
            SolverKind::Iterative
        );
    }
}
