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

    #[test]
    fn the_product_matches_the_dense_matrix_to_the_tolerance_on_any_thread_count() {
        let (filaments, epsilon) = helices(3, 4e-3);
        let dense = DenseOperator::new(assemble(&filaments, &epsilon));
        let n = dense.dim();
        let x = Mat::from_fn(n, 2, |i, j| ((i * (j + 3)) as f64 * 0.123).sin());
        let mut want = Mat::<f64>::zeros(n, 2);
        dense.apply(x.as_ref(), want.as_mut());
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
}
