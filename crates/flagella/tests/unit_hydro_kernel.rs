//! Unit tests of the library, moved out of its sources so that `cargo test` compiles the
//! library once (see tests/main.rs).

/// `flagella::hydro::rss`
mod rss {

    use faer::Mat;
    use flagella::geometry::Filament;
    use flagella::Vec3;

    use crate::common::hydro::{on_threads, paper_helices};
    use flagella::geometry::Helix;
    use flagella::hydro::kernel::segment_kernel;
    use flagella::hydro::rss::*;

    /// The assembly of the definition: every segment, every target, the scalar kernel.
    fn reference(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Mat<f64> {
        let offsets = node_offsets(filaments);
        let n = *offsets.last().unwrap();
        let targets: Vec<_> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
        let mut a = Mat::<f64>::zeros(3 * n, 3 * n);
        for (fi, filament) in filaments.iter().enumerate() {
            for k in 0..filament.segment_count() {
                let col = 3 * (offsets[fi] + k);
                for (m, target) in targets.iter().enumerate() {
                    let blocks =
                        segment_kernel(target, &filament.nodes[k], &filament.nodes[k + 1], epsilon[fi][k]);
                    for j in 0..3 {
                        for i in 0..3 {
                            a[(3 * m + i, col + j)] += blocks.a1[(i, j)];
                            a[(3 * m + i, col + 3 + j)] += blocks.a2[(i, j)];
                        }
                    }
                }
            }
        }
        a
    }

    fn helices(count: usize, segment: f64) -> (Vec<Filament>, Vec<Vec<f64>>) {
        let origins: Vec<Vec3> = (0..count)
            .map(|i| Vec3::new(0.02 * i as f64, 0.003 * i as f64, 0.0))
            .collect();
        paper_helices(&origins, Helix::paper_table1().axial_length, segment)
    }

    #[test]
    fn parallel_batched_assembly_equals_the_definition() {
        let (filaments, epsilon) = helices(3, 4e-3);
        let want = reference(&filaments, &epsilon);
        let got = assemble(&filaments, &epsilon);
        let scale = largest_entry(&want);
        for j in 0..want.ncols() {
            for i in 0..want.nrows() {
                let err = (got[(i, j)] - want[(i, j)]).abs();
                assert!(
                    err <= 1e-14 * scale,
                    "entry ({i}, {j}): {} vs {}",
                    got[(i, j)],
                    want[(i, j)]
                );
            }
        }
    }

    #[test]
    fn assembly_into_a_used_matrix_overwrites_every_entry() {
        let (filaments, epsilon) = helices(2, 3e-3);
        let fresh = assemble(&filaments, &epsilon);
        // A matrix of the right shape full of other numbers (NaN included), then one of
        // another shape: both end as the fresh assembly, bit for bit.
        let mut used = faer::Mat::from_fn(fresh.nrows(), fresh.ncols(), |i, j| {
            if (i + j) % 7 == 0 {
                f64::NAN
            } else {
                (i * j) as f64
            }
        });
        assemble_into(&mut used, &filaments, &epsilon);
        let mut other = faer::Mat::<f64>::ones(5, 3);
        assemble_into(&mut other, &filaments, &epsilon);
        for j in 0..fresh.ncols() {
            for i in 0..fresh.nrows() {
                assert_eq!(used[(i, j)].to_bits(), fresh[(i, j)].to_bits(), "({i}, {j})");
                assert_eq!(other[(i, j)].to_bits(), fresh[(i, j)].to_bits(), "({i}, {j})");
            }
        }
    }

    /// The largest magnitude of an entry of `m`.
    fn largest_entry(m: &Mat<f64>) -> f64 {
        m.col_iter()
            .flat_map(|c| c.iter().map(|v| v.abs()).collect::<Vec<_>>())
            .fold(0.0, f64::max)
    }

    /// Whether two matrices are equal bit for bit (shape included).
    fn bit_identical(a: &Mat<f64>, b: &Mat<f64>) -> bool {
        (a.nrows(), a.ncols()) == (b.nrows(), b.ncols())
            && (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].to_bits() == b[(i, j)].to_bits()))
    }

    #[test]
    fn streaming_and_cached_stores_write_the_same_matrix() {
        use flagella::hydro::columns::Stores;
        // 9, 2 x 19 and 3 x 40 nodes: columns of 9, 38 and 120 targets, with and without a
        // remainder after the groups of eight targets that the streaming stores interleave.
        for (count, segment) in [(1, 2e-2), (2, 9e-3), (3, 4e-3)] {
            let (filaments, epsilon) = helices(count, segment);
            let with = |stores: Stores, threads: usize| {
                // Start from garbage (NaN included): every entry must be written.
                let n: usize = filaments.iter().map(Filament::node_count).sum();
                let mut a = Mat::from_fn(3 * n, 3 * n, |i, j| if (i + j) % 5 == 0 { f64::NAN } else { 1.5 });
                on_threads(threads, || {
                    assemble_into_with(&mut a, &filaments, &epsilon, stores)
                });
                a
            };
            let cached = with(Stores::Cached, 1);
            for threads in [1, 2] {
                assert!(
                    bit_identical(&with(Stores::Streaming, threads), &cached),
                    "{count} helices, {threads} threads"
                );
            }
            // And both are the definition's matrix.
            let want = reference(&filaments, &epsilon);
            let scale = largest_entry(&want);
            for j in 0..want.ncols() {
                for i in 0..want.nrows() {
                    assert!(
                        (cached[(i, j)] - want[(i, j)]).abs() <= 1e-14 * scale,
                        "({i}, {j})"
                    );
                }
            }
        }
    }

    #[test]
    fn a_matrix_past_the_streaming_size_is_the_cached_one() {
        use flagella::hydro::columns::{Stores, STREAMING_MIN_BYTES};
        // Two helices of 385 nodes: a 43 MB matrix and 11 MB blocks, which `assemble` and
        // `assemble_block` write with streaming stores.
        let (filaments, epsilon) = helices(2, 4e-4);
        let nodes = filaments[0].node_count();
        assert!(9 * nodes * nodes * 8 >= STREAMING_MIN_BYTES, "{nodes} nodes");
        let mut cached = Mat::new();
        assemble_into_with(&mut cached, &filaments, &epsilon, Stores::Cached);
        assert!(bit_identical(&assemble(&filaments, &epsilon), &cached));
        let block = assemble_block(&filaments[1].nodes, &filaments[0], &epsilon[0]);
        let scale = largest_entry(&cached);
        for c in 0..block.ncols() {
            for r in 0..block.nrows() {
                let error = (block[(r, c)] - cached[(3 * nodes + r, c)]).abs();
                assert!(error <= 1e-14 * scale, "({r}, {c}): {error:e}");
            }
        }
    }

    #[test]
    fn assembly_is_bit_identical_on_any_number_of_threads() {
        let (filaments, epsilon) = helices(2, 3e-3);
        let on = |threads: usize| on_threads(threads, || assemble(&filaments, &epsilon));
        let (one, two, five) = (on(1), on(2), on(5));
        for j in 0..one.ncols() {
            for i in 0..one.nrows() {
                assert_eq!(one[(i, j)].to_bits(), two[(i, j)].to_bits(), "({i}, {j})");
                assert_eq!(one[(i, j)].to_bits(), five[(i, j)].to_bits(), "({i}, {j})");
            }
        }
    }
}

/// `flagella::hydro::dense` and the filament blocks' assembly (`rss::assemble_block`).
mod dense {
    use crate::common::hydro::{on_threads, paper_helices};
    use flagella::hydro::dense::zeroed_matrix;
    use flagella::hydro::rss::{assemble, assemble_block, node_offsets};
    use flagella::Vec3;

    #[test]
    fn a_large_matrix_comes_zeroed_on_any_number_of_threads() {
        // 1200 x 1100 doubles, 10.6 MB: over the size whose pages are populated up front.
        for threads in [1, 2, 3] {
            let m = on_threads(threads, || zeroed_matrix(1200, 1100));
            assert_eq!((m.nrows(), m.ncols()), (1200, 1100));
            assert!(
                m.col_iter().all(|c| c.iter().all(|&v| v == 0.0)),
                "{threads} threads"
            );
        }
        let small = zeroed_matrix(7, 3);
        assert!(small.col_iter().all(|c| c.iter().all(|&v| v == 0.0)));
    }

    #[test]
    fn filament_blocks_are_the_assembled_submatrices_on_any_number_of_threads() {
        let origins = [Vec3::zeros(), Vec3::new(0.02, 0.003, 0.0)];
        let (filaments, epsilon) = paper_helices(&origins, 0.1, 2e-3);
        let whole = assemble(&filaments, &epsilon);
        let scale = whole
            .col_iter()
            .flat_map(|c| c.iter().map(|v| v.abs()).collect::<Vec<_>>())
            .fold(0.0, f64::max);
        let offsets = node_offsets(&filaments);
        for (i, target) in filaments.iter().enumerate() {
            for (j, source) in filaments.iter().enumerate() {
                let on = |threads| on_threads(threads, || assemble_block(&target.nodes, source, &epsilon[j]));
                let (one, two, five) = (on(1), on(2), on(5));
                let (rows, cols) = (3 * offsets[i], 3 * offsets[j]);
                for c in 0..one.ncols() {
                    for r in 0..one.nrows() {
                        assert_eq!(one[(r, c)].to_bits(), two[(r, c)].to_bits(), "({r}, {c})");
                        assert_eq!(one[(r, c)].to_bits(), five[(r, c)].to_bits(), "({r}, {c})");
                        let error = (one[(r, c)] - whole[(rows + r, cols + c)]).abs();
                        assert!(
                            error <= 1e-14 * scale,
                            "block ({i}, {j}), entry ({r}, {c}): {error:e}"
                        );
                    }
                }
            }
        }
    }
}

/// `flagella::hydro::totals`
mod totals {
    use flagella::geometry::Filament;
    use flagella::hydro::totals::*;
    use flagella::Vec3;
    use std::f64::consts::PI;

    /// A straight rod of length 2 along x from (-1, 0, 0) with a density varying linearly
    /// from `a` at one end to `b` at the other: force `(a + b)`, and about the origin the
    /// torque `int x e_x x f(x) dx`, exact for linear densities at any node count.
    #[test]
    fn totals_are_exact_for_linear_densities() {
        let n = 7;
        let nodes: Vec<Vec3> = (0..=n)
            .map(|i| Vec3::new(-1.0 + 2.0 * i as f64 / n as f64, 0.0, 0.0))
            .collect();
        let rod = Filament::new(nodes.clone(), vec![0.01; n + 1], vec![0.01; n]);
        let (a, b) = (Vec3::new(0.0, 1.0, 2.0), Vec3::new(0.0, 3.0, -1.0));
        let density: Vec<Vec3> = nodes.iter().map(|x| a + (b - a) * (x.x + 1.0) / 2.0).collect();
        let force = total_force(&rod, &density);
        assert!((force - (a + b)).norm() < 1e-14);
        // int_{-1}^{1} x (a + (b - a)(x + 1)/2) dx = (b - a) / 3, so T = e_x x (b - a) / 3.
        let torque = total_torque(&rod, &density, &Vec3::zeros());
        let expected = Vec3::x().cross(&((b - a) / 3.0));
        assert!((torque - expected).norm() < 1e-14, "{torque} vs {expected}");
        // About another point the torque shifts by (origin - point) x F.
        let c = Vec3::new(0.3, -0.2, 0.5);
        let shifted = total_torque(&rod, &density, &c);
        assert!((shifted - (torque - c.cross(&force))).norm() < 1e-14);
    }

    #[test]
    fn rotlet_torque_of_a_rod_spinning_about_its_axis() {
        // 4 pi mu r^2 L Omega for a rod of constant radius spinning about its own axis.
        let nodes: Vec<Vec3> = (0..=4).map(|i| Vec3::new(0.0, 0.0, 0.25 * i as f64)).collect();
        let rod = Filament::new(nodes, vec![0.02; 5], vec![0.02; 4]);
        let t = rotlet_torque(&rod, &Vec3::new(0.0, 0.0, 3.0), 2.0);
        let expected = 4.0 * PI * 2.0 * 0.02f64.powi(2) * 1.0 * 3.0;
        assert!((t.z - expected).abs() < 1e-15 * expected && t.xy().norm() == 0.0);
        // Spin across the axis has no tangential part: no rotlet torque.
        assert_eq!(rotlet_torque(&rod, &Vec3::new(1.0, 0.0, 0.0), 2.0), Vec3::zeros());
    }
}

/// `flagella::hydro::wall`
mod wall {

    use flagella::Vec3;

    use flagella::hydro::wall::*;

    fn tilted() -> Wall {
        Wall::new(Vec3::new(0.01, -0.02, 0.03), Vec3::new(0.3, -0.5, 0.8), "wall").unwrap()
    }

    #[test]
    fn the_regularized_blakelet_vanishes_on_the_wall() {
        let wall = tilted();
        let source = wall.point + 0.7 * wall.normal + Vec3::new(0.2, 0.1, 0.0);
        for epsilon in [1e-3, 0.05, 0.3] {
            for k in 0..20 {
                let t = k as f64;
                let mut p = wall.point + Vec3::new(0.5 * t.sin(), 0.3 * t.cos(), 0.1 * t - 1.0);
                p -= wall.height(&p) * wall.normal;
                let total = stokeslet(&(p - source), epsilon) + wall.image_kernel(&p, &source, epsilon);
                let scale = stokeslet(&(p - source), epsilon).norm();
                assert!(total.norm() < 1e-13 * scale, "eps {epsilon}: {total}");
            }
        }
    }

    #[test]
    fn a_force_at_the_wall_is_screened_far_away() {
        // Near the wall a force drives a flow decaying like h x3 / |x|^3 (Blake 1971), not
        // the free 1/|x|: at a target 1000 h away the total is about 1e-3 of the free term.
        let wall = Wall::new(Vec3::zeros(), Vec3::z(), "wall").unwrap();
        let source = Vec3::new(0.0, 0.0, 1e-3);
        let target = Vec3::new(0.3, 0.0, 1.0);
        let free = stokeslet(&(target - source), 1e-4);
        let total = free + wall.image_kernel(&target, &source, 1e-4);
        assert!(
            total.norm() < 1e-2 * free.norm(),
            "{} vs {}",
            total.norm(),
            free.norm()
        );
        assert!(
            total.norm() > 1e-4 * free.norm(),
            "{} vs {}",
            total.norm(),
            free.norm()
        );
    }
}

/// `flagella::hydro::kernel::batch`
mod batch {
    use flagella::hydro::kernel::batch::*;
    use flagella::hydro::kernel::{segment_kernel, SegmentKernel};
    use flagella::Vec3;
    use pulp::Simd;

    /// Targets at every distance tier around a segment, on and off its line.
    fn targets() -> Vec<Vec3> {
        let mut out = Vec::new();
        for (i, d) in [
            0.0, 0.3, 1.0, 2.7, 4.9, 5.1, 8.0, 11.9, 12.1, 30.0, 39.9, 40.1, 100.0, 1e3, 1e5,
        ]
        .iter()
        .cycle()
        .take(40)
        .enumerate()
        {
            let angle = 0.7 * i as f64;
            out.push(Vec3::new(d * angle.cos(), d * angle.sin(), 0.3 * d - 0.2) * 1e-2);
            out.push(Vec3::new(0.0, 0.0, 1e-2 * (1.0 + d)));
        }
        out
    }

    /// Lane `lane` of the batched blocks `out` equals the scalar kernel's `reference` to
    /// 1e-14 of its largest entry (rounding of the same formulas in another order).
    fn assert_lane_is_scalar(
        out: &BlockEntries,
        lane: usize,
        reference: &SegmentKernel,
        what: &dyn Fn() -> String,
    ) {
        let scale = reference.a1.abs().max().max(reference.a2.abs().max());
        for i in 0..3 {
            for j in 0..3 {
                let (a1, a2) = (out.a1[entry(i, j)][lane], out.a2[entry(i, j)][lane]);
                assert!(
                    (a1 - reference.a1[(i, j)]).abs() <= 1e-14 * scale
                        && (a2 - reference.a2[(i, j)]).abs() <= 1e-14 * scale,
                    "{}, entry ({i}, {j}): {a1} {a2} vs {} {}",
                    what(),
                    reference.a1[(i, j)],
                    reference.a2[(i, j)]
                );
            }
        }
    }

    fn check<S: Simd>(simd: S, name: &str) {
        let (start, end, eps) = (Vec3::new(0.001, -0.002, 0.0), Vec3::new(0.0, 0.0, 0.01), 1.6e-3);
        let all = targets();
        // Every batch length, so that every partial tail of every vector width is covered.
        for count in 1..=all.len() {
            let points = &all[..count];
            let t = Targets::new(points);
            let mut out = BlockEntries::default();
            segment_blocks_with(simd, &t, &start, &end, eps, &mut out);
            for (m, p) in points.iter().enumerate() {
                let reference = segment_kernel(p, &start, &end, eps);
                assert_lane_is_scalar(&out, m, &reference, &|| format!("{name}: target {m}"));
            }
        }
    }

    /// One target, segments of every length and distance tier, every batch length.
    fn check_rows<S: Simd>(simd: S, name: &str) {
        let target = Vec3::new(0.002, -0.001, 0.004);
        let all: Vec<(Vec3, Vec3, f64)> = targets()
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let direction = Vec3::new((k as f64).cos(), (k as f64).sin(), 0.5).normalize();
                let length = 1e-3 * (1.0 + (k % 5) as f64);
                (
                    p + target,
                    p + target + length * direction,
                    1e-3 * (1.0 + (k % 3) as f64),
                )
            })
            .collect();
        for count in 1..=all.len() {
            let segments = Segments::new(all[..count].iter().copied());
            let mut out = BlockEntries::default();
            target_blocks_with(simd, &target, &segments, &mut out);
            for (k, (start, end, eps)) in all[..count].iter().enumerate() {
                let reference = segment_kernel(&target, start, end, *eps);
                assert_lane_is_scalar(&out, k, &reference, &|| format!("{name}: segment {k} of {count}"));
            }
        }
    }

    #[test]
    fn the_batch_over_segments_equals_the_scalar_kernel_on_every_dispatch_level() {
        check_rows(pulp::Scalar::new(), "scalar");
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(v3) = pulp::x86::V3::try_new() {
                check_rows(v3, "AVX2");
            }
            if let Some(v4) = pulp::x86::V4::try_new() {
                check_rows(v4, "AVX-512");
            }
        }
    }

    /// Batches whose lanes all lie in one distance tier (the kernel then evaluates that rule
    /// alone, without selects): near (closed form), 6-, 4- and 3-point Gauss, in segment
    /// lengths from the midpoint, 37 targets (whole vectors and a partial tail).
    fn check_uniform_tiers<S: Simd>(simd: S, name: &str) {
        let (start, end, eps) = (Vec3::new(0.0, 0.0, -0.005), Vec3::new(0.0, 0.0, 0.005), 1.6e-3);
        let length = (end - start).norm();
        for distance in [0.2, 3.0, 8.0, 25.0, 100.0] {
            let points: Vec<Vec3> = (0..37)
                .map(|i| {
                    let angle = 0.37 * i as f64;
                    let direction = Vec3::new(angle.cos(), angle.sin(), (1.3 * angle).sin()).normalize();
                    direction * distance * length
                })
                .collect();
            let mut out = BlockEntries::default();
            segment_blocks_with(simd, &Targets::new(&points), &start, &end, eps, &mut out);
            for (m, p) in points.iter().enumerate() {
                let reference = segment_kernel(p, &start, &end, eps);
                assert_lane_is_scalar(&out, m, &reference, &|| {
                    format!("{name}: {distance} segment lengths, target {m}")
                });
            }
        }
    }

    #[test]
    fn batches_in_one_distance_tier_equal_the_scalar_kernel_on_every_dispatch_level() {
        check_uniform_tiers(pulp::Scalar::new(), "scalar");
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(v3) = pulp::x86::V3::try_new() {
                check_uniform_tiers(v3, "AVX2");
            }
            if let Some(v4) = pulp::x86::V4::try_new() {
                check_uniform_tiers(v4, "AVX-512");
            }
        }
    }

    #[test]
    fn every_dispatch_level_equals_the_scalar_kernel() {
        check(pulp::Scalar::new(), "scalar");
        #[cfg(target_arch = "x86_64")]
        {
            if let Some(v3) = pulp::x86::V3::try_new() {
                check(v3, "AVX2");
            }
            if let Some(v4) = pulp::x86::V4::try_new() {
                check(v4, "AVX-512");
            }
        }
        let (start, end) = (Vec3::zeros(), Vec3::z());
        let mut out = BlockEntries::default();
        segment_blocks(&Targets::new(&targets()), &start, &end, 0.1, &mut out);
        assert_eq!(out.a1[0].len(), targets().len());
    }
}

/// `flagella::hydro::resistance`
mod resistance {

    use flagella::hydro::system::HydroModel;

    use flagella::Vec3;

    use flagella::geometry::{Helix, Shape};
    use flagella::hydro::resistance::*;

    #[test]
    fn the_report_gives_the_thrust_coefficient_with_the_documented_sign() {
        // B = -K[2][5]: a right-handed helix spun about +z pushes the fluid towards -z, so the
        // thrust on the body is along +z and B > 0 (docs/hydrodynamics.md, section 1.5).
        let helix = Shape::Helix(Helix::paper_table1())
            .discretize(0.005, "helix")
            .unwrap();
        let model = HydroModel::Rss(Default::default());
        let c = Vec3::new(0.0, 0.0, 0.5 * Helix::paper_table1().axial_length);
        let report = ResistanceReport::compute(&model, std::slice::from_ref(&helix), 1.0, &c).unwrap();
        assert_eq!(report.axial.thrust, -report.resistance[2][5]);
        assert!(report.axial.thrust > 0.0, "{}", report.axial.thrust);
        assert_eq!(report.axial.drag, report.resistance[2][2]);
        assert_eq!(report.axial.torque, report.resistance[5][5]);
        let json = report.json();
        assert_eq!(json["axial"]["thrust_B_N_s"].as_f64(), Some(report.axial.thrust));
    }
}

/// `flagella::hydro::linear`
mod linear {
    use flagella::error::SolveError;
    use flagella::FlagellaError;

    use faer::{Mat, Par};
    use flagella::hydro::linear::*;

    #[test]
    fn solves_a_nonsymmetric_system_and_estimates_condition() {
        let n = 40;
        let a = Mat::from_fn(n, n, |i, j| {
            if i == j {
                4.0
            } else {
                1.0 / (1.0 + i as f64 + 2.0 * j as f64)
            }
        });
        let b: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let lu = LuFactor::new(a.clone(), Par::Seq).unwrap();
        let x = lu.solve_vec(&b);
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum();
            assert!((ax - b[i]).abs() < 1e-13);
        }
        // The product through the factors, `P^-1 L U x`, is `A x` (pivoting rows: the
        // matrix below has its largest entries off the diagonal).
        let pivoting = Mat::from_fn(n, n, |i, j| {
            ((3 * i + 5 * j) % 11) as f64 - 4.0 + 0.01 * (i * j) as f64
        });
        let x = Mat::from_fn(n, 2, |i, j| ((i + 3 * j) as f64 * 0.7).sin());
        let want = &pivoting * &x;
        let factors = LuFactor::new(pivoting.clone(), Par::Seq).unwrap();
        let mut product = x.clone();
        factors.apply_in_place(product.as_mut());
        let error = (&product - &want).norm_l2() / want.norm_l2();
        assert!(error < 1e-13, "|P^-1 L U x - A x| / |A x| = {error:e}");
        // A diagonal matrix has an exactly known condition number.
        let d = Mat::from_fn(n, n, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 });
        let c = LuFactor::new(d, Par::Seq).unwrap().condition_estimate();
        assert!((c - n as f64).abs() < 1e-9 * n as f64, "{c}");
    }

    /// faer's LU on two threads (its parallel row swaps from `128 x 128` trailing entries,
    /// its matrix products split over output tiles from `4096` multiply-adds) gives the
    /// factors of the sequential LU bit for bit: `Par::rayon` may serve the factorisations
    /// without making results depend on the thread count. `n = 1000`: the recursive LU splits
    /// down to 16 columns, so every level of it runs in parallel. The solves are sequential
    /// either way (with faer's parallel solves the single-column solve differs in the last
    /// bits: its matrix-vector product splits the inner sum over the threads).
    #[test]
    fn parallel_lu_is_bit_identical_to_sequential() {
        let n = 1000;
        // Uniform pseudo-random entries in [-1, 1] (a 64-bit LCG): nonsymmetric, pivoting on
        // every column, condition about n.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut entries = (0..n * n).map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        });
        let mut a = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            for i in 0..n {
                a[(i, j)] = entries.next().unwrap();
            }
        }
        let b = Mat::from_fn(n, 3, |i, j| ((i * (j + 2)) as f64 * 0.013).cos());
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let solve = |par: Par| {
            pool.install(|| {
                let lu = LuFactor::new(a.clone(), par).unwrap();
                let mut x = b.clone();
                lu.solve_in_place(x.as_mut());
                let mut xt = b.clone();
                lu.solve_transpose_in_place(xt.as_mut());
                let single = lu.solve_vec(&(0..n).map(|i| b[(i, 0)]).collect::<Vec<_>>());
                (x, xt, single, lu.condition_estimate())
            })
        };
        let (x1, xt1, s1, c1) = solve(Par::Seq);
        let (x2, xt2, s2, c2) = solve(Par::rayon(2));
        let bits = |m: &Mat<f64>| -> Vec<u64> {
            (0..m.ncols())
                .flat_map(|j| (0..m.nrows()).map(move |i| (i, j)))
                .map(|(i, j)| m[(i, j)].to_bits())
                .collect()
        };
        assert!(bits(&x1) == bits(&x2), "A x = b differs on two threads");
        assert!(bits(&xt1) == bits(&xt2), "A^T x = b differs on two threads");
        assert!(
            s1.iter().zip(&s2).all(|(p, q)| p.to_bits() == q.to_bits()),
            "one column differs"
        );
        assert_eq!(c1.to_bits(), c2.to_bits());
        // And it solved the system: backward stable, the residual of order `n eps |A| |x|`
        // (`|x|` about 17 here; measured 7e-12 of `|b|`).
        let residual = (&(&a * &x1) - &b).norm_max() / b.norm_max();
        assert!(residual < 100.0 * n as f64 * f64::EPSILON, "{residual:e}");
    }

    #[test]
    fn singular_matrix_is_an_error() {
        let a = Mat::<f64>::zeros(3, 3);
        assert!(matches!(
            LuFactor::new(a, Par::Seq),
            Err(FlagellaError::Solve(SolveError::Singular { .. }))
        ));
    }
}
