//! Unit tests of the hierarchical-matrix and filament-block operators (`hydro::hmatrix`,
//! `hydro::coupling`), moved out of the library's sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::hydro::hmatrix::aca`
mod aca {

    use faer::Mat;
    use flagella::hydro::hmatrix::aca::*;

    /// `1 / |x - y|` between two well-separated point sets: numerically low rank.
    #[test]
    fn reproduces_a_smooth_kernel_block_to_the_tolerance() {
        let (m, n) = (90, 120);
        let x: Vec<[f64; 3]> = (0..m / 3)
            .map(|i| [0.1 * i as f64, (i as f64).sin(), 0.0])
            .collect();
        let y: Vec<[f64; 3]> = (0..n / 3)
            .map(|j| [10.0 + 0.05 * j as f64, 0.3, (j as f64).cos()])
            .collect();
        let entry = |i: usize, j: usize| {
            let (a, b) = (x[i / 3], y[j / 3]);
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            (1.0 + (i % 3) as f64 + 2.0 * (j % 3) as f64) / d
        };
        let full = Mat::from_fn(m, n, entry);
        for tolerance in [1e-4, 1e-8, 1e-12] {
            let low = aca(
                m,
                n,
                &mut |node| Mat::from_fn(3, n, |r, j| entry(3 * node + r, j)),
                &mut |node| Mat::from_fn(m, 3, |i, c| entry(i, 3 * node + c)),
                tolerance,
                60,
            )
            .unwrap();
            let error = (&full - &low.u * low.v.transpose()).norm_l2() / full.norm_l2();
            assert!(
                error < 30.0 * tolerance,
                "tolerance {tolerance:e}: error {error:e}, rank {}",
                low.rank()
            );
            assert!(low.rank() < 30, "rank {}", low.rank());
            let rank = low.rank();
            let low = low.recompressed(tolerance);
            let recompressed = (&full - &low.u * low.v.transpose()).norm_l2() / full.norm_l2();
            assert!(
                recompressed < error + 2.0 * tolerance,
                "{recompressed:e} after {error:e}"
            );
            assert!(low.rank() <= rank);
        }
        // A full-rank block is refused beyond the rank limit.
        let identity = |i: usize, j: usize| if i == j { 1.0 } else { 0.0 };
        let refused = aca(
            30,
            30,
            &mut |node| Mat::from_fn(3, 30, |r, j| identity(3 * node + r, j)),
            &mut |node| Mat::from_fn(30, 3, |i, c| identity(i, 3 * node + c)),
            1e-8,
            10,
        );
        assert!(refused.is_none());
    }
}

/// `flagella::hydro::hmatrix::cluster`
mod cluster {
    use flagella::Vec3;

    use flagella::hydro::hmatrix::cluster::*;

    #[test]
    fn clusters_are_consecutive_boxes_around_their_nodes() {
        let points: Vec<Vec3> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.05;
                Vec3::new(t.cos(), t.sin(), 0.1 * t)
            })
            .collect();
        let tree = ClusterTree::new(&points, 16);
        for (k, &i) in tree.order.iter().enumerate() {
            assert_eq!(tree.position[i], k);
        }
        for c in &tree.clusters {
            for k in c.range.clone() {
                let p = points[tree.order[k]];
                assert!((0..3).all(|a| p[a] >= c.lower[a] && p[a] <= c.upper[a]));
            }
            match c.children {
                Some((a, b)) => {
                    assert_eq!(tree.clusters[a].range.start, c.range.start);
                    assert_eq!(tree.clusters[a].range.end, tree.clusters[b].range.start);
                    assert_eq!(tree.clusters[b].range.end, c.range.end);
                }
                None => assert!(c.len() <= 16),
            }
        }
        let cut = tree.cut(100);
        let mut next = 0;
        for &c in &cut {
            assert_eq!(tree.clusters[c].range.start, next);
            assert!(tree.clusters[c].len() <= 100);
            next = tree.clusters[c].range.end;
        }
        assert_eq!(next, points.len());
        let far = Cluster {
            range: 0..0,
            lower: Vec3::new(3.0, 0.0, 0.0),
            upper: Vec3::new(4.0, 1.0, 1.0),
            children: None,
        };
        let near = Cluster {
            lower: Vec3::zeros(),
            upper: Vec3::new(1.0, 1.0, 1.0),
            ..far.clone()
        };
        assert_eq!(near.distance(&far), 2.0);
        assert_eq!(far.distance(&far), 0.0);
    }
}

/// `flagella::hydro::hmatrix`
mod hmatrix {

    use flagella::geometry::Filament;
    use flagella::hydro::hmatrix::entries::RssEntries;
    use flagella::hydro::krylov::LinearOperator;

    use faer::Mat;

    use crate::common::hydro::{assert_product_on_one_and_two_threads, paper_helices};
    use flagella::hydro::hmatrix::*;
    use flagella::hydro::krylov::DenseOperator;
    use flagella::hydro::rss::assemble;
    use flagella::Vec3;

    fn helices(count: usize, segment: f64) -> (Vec<Filament>, Vec<Vec<f64>>) {
        let origins: Vec<Vec3> = (0..count)
            .map(|i| Vec3::new(0.02 * (i % 2) as f64, 0.02 * (i / 2) as f64, 0.0))
            .collect();
        paper_helices(&origins, 0.3, segment)
    }

    /// Two test columns `x` and the dense matrix's product `A x`.
    fn dense_product(filaments: &[Filament], epsilon: &[Vec<f64>]) -> (Mat<f64>, Mat<f64>) {
        let dense = DenseOperator::new(assemble(filaments, epsilon));
        let n = dense.dim();
        let x = Mat::from_fn(n, 2, |i, j| ((i * (j + 3)) as f64 * 0.123).sin());
        let mut want = Mat::<f64>::zeros(n, 2);
        dense.apply(x.as_ref(), want.as_mut());
        (x, want)
    }

    #[test]
    fn the_product_matches_the_dense_matrix_to_the_tolerance_on_any_thread_count() {
        let (filaments, epsilon) = helices(3, 4e-3);
        let (x, want) = dense_product(&filaments, &epsilon);
        for tolerance in [1e-6, 1e-10] {
            let h = HMatrix::new(HMatrixPlan::new(&filaments), &filaments, &epsilon, tolerance).unwrap();
            assert!(
                h.stats().low_rank_blocks > 0 && h.stats().compression < 1.0,
                "{:?}",
                h.stats()
            );
            assert_product_on_one_and_two_threads(&h, x.as_ref(), want.as_ref(), tolerance);
        }
    }

    #[test]
    fn dense_blocks_are_the_submatrices_of_the_assembled_matrix() {
        let (filaments, epsilon) = helices(2, 6e-3);
        let a = assemble(&filaments, &epsilon);
        let plan = HMatrixPlan::new(&filaments);
        let entries = RssEntries::new(&filaments, &epsilon);
        let tree = plan.tree();
        let leaves = tree.leaves();
        for &t in leaves.iter().take(4) {
            for &s in leaves.iter().rev().take(3) {
                let block = dense_block(&entries, tree, t, s);
                for (bi, p) in tree.clusters[t].range.clone().enumerate() {
                    for (bj, q) in tree.clusters[s].range.clone().enumerate() {
                        for (i, j) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
                            let want = a[(3 * tree.order[p] + i, 3 * tree.order[q] + j)];
                            let got = block[(3 * bi + i, 3 * bj + j)];
                            assert!(
                                (got - want).abs() <= 1e-14 * want.abs().max(1e-3),
                                "{got} vs {want}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_pair_block_is_the_dense_cross_block_to_the_tolerance() {
        // Long enough for clusters of the pair's leaves (64 nodes) to be well separated.
        let (filaments, epsilon) = paper_helices(&[Vec3::zeros(), Vec3::new(0.02, 0.0, 0.0)], 1.0, 5e-3);
        let a = assemble(&filaments, &epsilon);
        let nodes: Vec<Vec3> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
        let n0 = filaments[0].node_count();
        let (rows, cols) = (n0..nodes.len(), 0..n0);
        let cross = a.as_ref().submatrix(3 * n0, 0, 3 * rows.len(), 3 * n0).to_owned();
        let x = Mat::from_fn(3 * n0, 3, |i, j| ((i * (j + 2)) as f64 * 0.071).cos());
        let want = &cross * &x;
        let entries = RssEntries::new(&filaments, &epsilon);
        for tolerance in [1e-6, 1e-10] {
            let h = HMatrix::from_entries(
                HMatrixPlan::between(&nodes, rows.clone(), cols.clone(), cluster::PAIR_LEAF_NODES),
                &entries,
                tolerance,
            )
            .unwrap();
            assert_eq!(h.shape(), (3 * rows.len(), 3 * n0));
            assert!(h.stats().low_rank_blocks > 0, "{:?}", h.stats());
            let mut got = Mat::<f64>::zeros(3 * rows.len(), 3);
            h.product(x.as_ref(), got.as_mut());
            for j in 0..3 {
                let error = (got.col(j) - want.col(j)).norm_l2() / want.col(j).norm_l2();
                assert!(error < 10.0 * tolerance, "tolerance {tolerance:e}: {error:e}");
            }
        }
    }

    #[test]
    fn the_matrix_by_congruent_pairs_is_the_dense_matrix_on_any_thread_count() {
        use flagella::hydro::congruence::pair_classes;
        use flagella::hydro::hmatrix::pairs::{plans, PairHMatrix};
        // Four translated copies in a row (7 distinct pair blocks of 16), and three copies
        // turned by 120 degrees about the z axis (3 of 9), whose shared blocks are applied
        // rotated.
        let origins: Vec<Vec3> = (0..4).map(|i| Vec3::new(0.02 * i as f64, 0.0, 0.0)).collect();
        let (row, epsilon) = paper_helices(&origins, 0.3, 6e-3);
        let turned: Vec<Filament> = (0..3)
            .map(|k| {
                let q = nalgebra::Rotation3::from_axis_angle(
                    &Vec3::z_axis(),
                    2.0 * std::f64::consts::PI * k as f64 / 3.0,
                );
                let mut f = row[1].clone();
                for x in f.nodes.iter_mut() {
                    *x = q * *x;
                }
                f
            })
            .collect();
        for (filaments, distinct) in [(row, 7), (turned, 3)] {
            let count = filaments.len();
            let epsilon = vec![epsilon[0].clone(); count];
            let pairs = pair_classes(&filaments, &epsilon);
            assert_eq!(
                pairs.representatives.len(),
                distinct,
                "{:?}",
                pairs.representatives
            );
            let rotated = pairs.of_pair.iter().filter(|p| p.1.is_some()).count();
            assert_eq!(rotated, if count == 3 { 6 } else { 0 });
            let (x, want) = dense_product(&filaments, &epsilon);
            for tolerance in [1e-6, 1e-10] {
                let h = PairHMatrix::new(&filaments, &epsilon, &pairs, plans(&filaments, &pairs), tolerance)
                    .unwrap();
                assert_eq!(h.distinct_blocks(), (distinct, count * count));
                assert_eq!(h.stats().pair_blocks, pairs.representatives.len());
                assert_product_on_one_and_two_threads(&h, x.as_ref(), want.as_ref(), tolerance);
            }
        }
    }
}

/// `flagella::hydro::coupling`
mod coupling {

    use flagella::hydro::krylov::LinearOperator;
    use flagella::hydro::rss::{self};

    use flagella::Vec3;

    use faer::Mat;

    use crate::common::hydro::{assert_product_on_one_and_two_threads, paper_helices};
    use flagella::hydro::congruence::classes;
    use flagella::hydro::coupling::*;
    use flagella::hydro::krylov::DenseOperator;

    #[test]
    fn the_block_product_matches_the_assembled_matrix_on_any_thread_count() {
        // Blocks of about 100 nodes: smaller ones are cheaper dense than at rank 1e-6.
        let origins = [Vec3::zeros(), Vec3::new(0.3, 0.0, 0.0), Vec3::new(0.3, 0.01, 0.0)];
        let (filaments, epsilon) = paper_helices(&origins, 0.03, 5e-4);
        let dense = DenseOperator::new(rss::assemble(&filaments, &epsilon));
        let n = dense.dim();
        let x = Mat::from_fn(n, 2, |i, j| ((i * (j + 3)) as f64 * 0.123).sin());
        let mut want = Mat::<f64>::zeros(n, 2);
        dense.apply(x.as_ref(), want.as_mut());
        let tolerance = 1e-6;
        let found = classes(&filaments, &epsilon);
        assert_eq!((found[1].0, found[2].0), (0, 0));
        let blocks = FilamentBlocks::new(&filaments, &epsilon, found, tolerance);
        // The first is far from the others (its blocks with them compressed), the third
        // overlaps the second (dense).
        assert_eq!(blocks.compressed_cross_blocks(), (4, 6));
        assert_product_on_one_and_two_threads(&blocks, x.as_ref(), want.as_ref(), tolerance);
    }

    /// `I + C D^-1` with the self blocks moved into their factors: the operator is `A D^-1`
    /// (checked against the dense matrix times the dense blocks' inverse), its solve gives
    /// the dense LU's solution to `cond(A) tol`, zero right-hand sides give zero, and a
    /// guess that meets the tolerance comes back unchanged, with no iteration.
    #[test]
    fn the_exactly_preconditioned_system_is_a_times_the_block_inverse() {
        use flagella::geometry::{Helix, Shape};
        use flagella::hydro::krylov::{GmresOptions, Preconditioner};
        use flagella::hydro::linear::LuFactor;
        use flagella::hydro::precondition::BlockJacobi;
        use flagella::hydro::Par;
        // Two translated copies and one turned about its axis (congruent by a rotation),
        // near enough to couple strongly.
        let filaments: Vec<_> = [(0.0, 0.0), (0.012, 0.0), (0.006, 1.3)]
            .iter()
            .map(|&(x, phase)| {
                let helix = Helix {
                    origin: Vec3::new(x, 0.0, 0.0),
                    axial_length: 0.03,
                    phase,
                    ..flagella::geometry::Helix::paper_table1()
                };
                Shape::Helix(helix).discretize(1e-3, "flagellum").unwrap()
            })
            .collect();
        let epsilon: Vec<Vec<f64>> = filaments
            .iter()
            .map(|f| f.segment_radius.iter().map(|r| 1.031 * r).collect())
            .collect();
        let found = classes(&filaments, &epsilon);
        assert_eq!(found[1].0, 0);
        assert!(
            found[2].0 == 0 && found[2].1.is_some(),
            "the third is the first turned"
        );
        let a = rss::assemble(&filaments, &epsilon);
        let n = a.nrows();
        let offsets = rss::node_offsets(&filaments);
        let ranges: Vec<_> = (0..3).map(|i| 3 * offsets[i]..3 * offsets[i + 1]).collect();
        // D from the dense matrix's own diagonal blocks (no sharing between congruent ones).
        let dense_blocks = BlockJacobi::from_dense(&a, &ranges).unwrap();
        let mut coupling = FilamentBlocks::new(&filaments, &epsilon, found.clone(), 1e-13);
        let taken = coupling.take_self_blocks();
        assert!(taken[0].is_some() && taken[1].is_none() && taken[2].is_none());
        let shared = BlockJacobi::shared(
            ranges.clone(),
            vec![taken[0].clone().unwrap()],
            found.iter().map(|&(_, q)| (0, q)).collect(),
            Par::Seq,
        )
        .unwrap();
        let system = ExactlyPreconditioned::new(coupling, shared);

        // The operator: A D^-1 v.
        let v = Mat::from_fn(n, 2, |i, j| ((i * (j + 2)) as f64 * 0.377).cos());
        let mut inverse = v.clone();
        dense_blocks.apply_inverse(inverse.as_mut());
        let want = &a * &inverse;
        let mut found_product = Mat::<f64>::zeros(n, 2);
        system.apply(v.as_ref(), found_product.as_mut());
        let error = (&found_product - &want).norm_l2() / want.norm_l2();
        assert!(
            error < 1e-11,
            "|(I + C D^-1) v - A D^-1 v| / |A D^-1 v| = {error:e}"
        );

        // The solve against the dense LU, one zero column among the right-hand sides.
        let lu = LuFactor::new(a.clone(), Par::Seq).unwrap();
        let condition = lu.condition_estimate();
        let b = Mat::from_fn(n, 3, |i, j| {
            if j == 1 {
                0.0
            } else {
                ((i + 7 * j) as f64 * 0.191).sin()
            }
        });
        let mut exact = b.clone();
        lu.solve_in_place(exact.as_mut());
        let options = GmresOptions {
            tolerance: 1e-10,
            ..GmresOptions::default()
        };
        // |x - x*| / |x*| <= cond(A) |b - A x| / |b| (cond estimated within a factor 3).
        let bound = 3.0 * condition * options.tolerance;
        let check = |x: &Mat<f64>, what: &str| {
            for col in [0, 2] {
                let error = (x.col(col) - exact.col(col)).norm_l2() / exact.col(col).norm_l2();
                assert!(error <= bound, "{what}, column {col}: {error:e} > {bound:e}");
            }
            assert!(
                x.col(1).iter().all(|&v| v == 0.0),
                "{what}: a zero right-hand side"
            );
        };
        let mut cold = Mat::<f64>::zeros(n, 3);
        let stats = system.solve(b.as_ref(), cold.as_mut(), &options).unwrap();
        assert!(
            stats.iterations > 2 && stats.residual <= options.tolerance,
            "{stats:?}"
        );
        check(&cold, "from zero");

        // From a perturbed guess (nonzero for the zero right-hand side too): a correction to
        // the same tolerance.
        let mut warm = Mat::from_fn(n, 3, |i, j| {
            exact[(i, j)] * (1.0 + 1e-3 * ((i + j) as f64).sin()) + if j == 1 { 1e-3 } else { 0.0 }
        });
        let stats = system.solve(b.as_ref(), warm.as_mut(), &options).unwrap();
        assert!(
            stats.iterations > 0 && stats.residual <= options.tolerance,
            "{stats:?}"
        );
        check(&warm, "from a perturbed guess");

        // From the solution: returned as it is.
        let mut again = cold.clone();
        let stats = system.solve(b.as_ref(), again.as_mut(), &options).unwrap();
        assert_eq!(stats.iterations, 0);
        assert!(again == cold, "a converged guess is returned unchanged");
    }
}
