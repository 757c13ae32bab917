//! Unit tests of `flagella::hydro::pair` (the fast two-helix solver), moved out of the
//! library's sources so that `cargo test` compiles the library once (see tests/main.rs).

/// `flagella::hydro::pair`
mod pair {
    use flagella::hydro::congruence::rotate_nodes;

    use faer::{Mat, Par};
    use flagella::geometry::Helix;
    use flagella::hydro::pair::operator::PairOperator;
    use flagella::hydro::rss::assemble_block;
    use flagella::hydro::solver::SolverChoice;
    use flagella::hydro::system::segment_epsilons;
    use flagella::hydro::Regularization;
    use flagella::Vec3;

    use faer::linalg::matmul::matmul;
    use faer::Accum;
    use flagella::hydro::pair::*;
    use flagella::hydro::rss::assemble;

    /// The paper's pair in glycerin (Table I helices 22 mm apart) and the LU factorisation
    /// of its base helix's self block.
    fn paper_pair_and_self_factor() -> (PairSolver, flagella::hydro::linear::LuFactor) {
        let solver = PairSolver::in_glycerin(&Helix::paper_table1(), 0.022).unwrap();
        let base = solver.base();
        let block = assemble_block(&base.nodes, base, solver.epsilon());
        let lu = flagella::hydro::linear::LuFactor::new(block, Par::Seq).unwrap();
        (solver, lu)
    }

    /// The pair system's residual through its exact block diagonal `P` (the blocks of
    /// `full`, factorised here): `|P^-1 (A f - u)| / |P^-1 u|` for the stacked densities `f`
    /// and drive `u` (`8 pi mu` times the node velocities), and the first block row's part of
    /// it on the same scale.
    fn preconditioned_residual(full: &Mat<f64>, f: &Mat<f64>, drive: &Mat<f64>) -> (f64, f64) {
        let n3 = full.nrows() / 2;
        let mut residual = Mat::<f64>::zeros(2 * n3, 1);
        matmul(
            residual.as_mut(),
            Accum::Replace,
            full.as_ref(),
            f.as_ref(),
            1.0,
            Par::Seq,
        );
        residual -= drive;
        let mut isolated = drive.clone();
        for j in 0..2 {
            let block = full.as_ref().submatrix(j * n3, j * n3, n3, n3).to_owned();
            let lu = flagella::hydro::linear::LuFactor::new(block, Par::Seq).unwrap();
            lu.solve_in_place(residual.as_mut().subrows_mut(j * n3, n3));
            lu.solve_in_place(isolated.as_mut().subrows_mut(j * n3, n3));
        }
        let scale = isolated.norm_l2();
        (
            residual.norm_l2() / scale,
            residual.as_ref().subrows(0, n3).norm_l2() / scale,
        )
    }

    #[test]
    fn hierarchical_pair_matches_the_self_block_solve() {
        // A long helix (about 320 nodes per flagellum, so that the hierarchical matrix has
        // compressed blocks): both methods to tight tolerances give the same loads.
        let helix = Helix {
            axial_length: 10.0 * Helix::paper_table1().axial_length,
            ..Helix::paper_table1()
        };
        let solve = |solver, tolerance| {
            let s = PairSolver::with_solver(
                &helix,
                0.022,
                Regularization::paper(),
                1.0,
                0.005,
                -Vec3::z(),
                solver,
            )
            .unwrap();
            let thrust = s.isolated_thrust().unwrap();
            (
                s.is_hierarchical(),
                thrust,
                s.pair_loads([1.0, -1.0], 4, tolerance).unwrap(),
            )
        };
        let (dense_kind, dense_thrust, dense) = solve(SolverChoice::Dense, 1e-12);
        let (fast_kind, fast_thrust, fast) = solve(SolverChoice::Fast, 1e-10);
        assert!(!dense_kind && fast_kind);
        // Compression and residual at 1e-10; the torque is a difference of larger terms:
        // 1e-8 relative leaves a factor 100 for it.
        let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-8 * scale.abs();
        assert!(
            close(fast_thrust, dense_thrust, dense_thrust),
            "{fast_thrust} {dense_thrust}"
        );
        assert!(
            close(fast.torque_y, dense.torque_y, dense.torque_y),
            "{fast:?} {dense:?}"
        );
        for j in 0..2 {
            assert!(
                close(fast.thrust[j], dense.thrust[j], dense.thrust[0]),
                "{fast:?} {dense:?}"
            );
        }
        assert!((fast.torque_amplitude - dense.torque_amplitude).abs() <= 1e-8 * dense.torque_y.abs());
        // Auto: dense below the threshold.
        assert!(!solve(SolverChoice::Auto, 1e-8).0);
    }

    /// One workspace carried from cell to cell (a longer helix, a shorter one, the longer
    /// again) gives every cell's loads bit for bit as fresh buffers do, and keeps the memory
    /// of the largest cell instead of allocating anew.
    #[test]
    fn a_reused_workspace_gives_the_loads_of_fresh_buffers() {
        let paper = Helix::paper_table1();
        let long = PairSolver::in_glycerin(
            &Helix {
                axial_length: 2.0 * paper.axial_length,
                ..paper.clone()
            },
            0.022,
        )
        .unwrap();
        let short = PairSolver::in_glycerin(&paper, 0.022).unwrap();
        let mut workspace = PairWorkspace::default();
        let mut held = Vec::new();
        for solver in [&long, &short, &long] {
            let fresh = solver.pair_loads([1.0, -1.0], 8, 1e-10).unwrap();
            let reused = solver
                .pair_loads_in([1.0, -1.0], 8, 1e-10, &mut workspace)
                .unwrap();
            assert_eq!(fresh, reused, "{} nodes", solver.nodes());
            held.push(workspace.capacity_bytes());
        }
        // Eight blocks of (3N)^2 numbers (5 phases, 2 of them with one cross block) for the
        // longer helix, kept throughout.
        let n3 = 3 * long.nodes();
        assert!(held[0] >= 8 * 8 * n3 * n3, "{held:?}");
        assert!(held.iter().all(|&h| h == held[0]), "{held:?}");
    }

    /// The half turn about the central axis: node block by node block, `C_10` at sample `m`
    /// of a counter-rotating pair is `R_pi C_01 R_pi^T` at its `half_turn_partner`, for both
    /// chiralities, to rounding (module docs of `hydro::pair`); at any other sample it is
    /// not (the test can tell).
    #[test]
    fn the_half_turn_maps_the_cross_blocks_onto_each_other() {
        use flagella::geometry::Handedness;
        for handedness in [Handedness::Right, Handedness::Left] {
            let helix = Helix {
                handedness,
                ..Helix::paper_table1()
            };
            let solver = PairSolver::in_glycerin(&helix, 0.022).unwrap();
            let n3 = 3 * solver.nodes();
            let signs = [1.0, -1.0];
            let cross = |samples: usize, m: usize, target: usize| {
                let phase = solver.sample_phases(signs, samples, m);
                let (f0, _) = solver.flagellum(0, phase[0]);
                let (f1, _) = solver.flagellum(1, phase[1]);
                if target == 0 {
                    assemble_block(&f0.nodes, &f1, solver.epsilon())
                } else {
                    assemble_block(&f1.nodes, &f0, solver.epsilon())
                }
            };
            // max |C_10 - R_pi C_01 R_pi^T| / max |C_10|, R_pi = diag(-1, -1, 1). Only
            // rounding separates the two: the nodes of the half-turned phase `s + pi` come
            // from rotations by angles up to 4 pi, a few ulp of the helix's extent apart
            // (1.5e-14 measured at sample 0); 1e-13 leaves a factor of about 7.
            let mismatch = |c10: &Mat<f64>, c01: &Mat<f64>| {
                let sign = |i: usize| if i % 3 == 2 { 1.0 } else { -1.0 };
                let mut err = 0.0f64;
                let mut scale = 0.0f64;
                for k in 0..n3 {
                    for i in 0..n3 {
                        let turned = sign(i) * sign(k) * c01[(i, k)];
                        err = err.max((c10[(i, k)] - turned).abs());
                        scale = scale.max(c10[(i, k)].abs());
                    }
                }
                err / scale
            };
            for samples in [8, 16] {
                let mut own = 0;
                for m in 0..samples {
                    let partner = half_turn_partner(samples, m);
                    own += usize::from(partner == m);
                    let c10 = cross(samples, m, 1);
                    let relative = mismatch(&c10, &cross(samples, partner, 0));
                    assert!(
                        relative <= 1e-13,
                        "{handedness:?} sample {m} of {samples} (partner {partner}): {relative:e}"
                    );
                    if partner != m {
                        let other = mismatch(&c10, &cross(samples, m, 0));
                        assert!(other > 1e-3, "sample {m} of {samples}: {other:e}");
                    }
                }
                assert_eq!(own, 2, "{samples} samples");
            }
        }
    }

    /// The period average of the counter-rotating pair through the symmetries (5 of 8 phases
    /// solved, 2 of them with the half-turned `C_01` as `C_10`) equals the average of all 8
    /// phases each solved with both cross blocks assembled, both to 1e-12: the torque, a
    /// difference of larger terms about 1000 times as sensitive to the residual, to 1e-8.
    #[test]
    fn the_half_turned_cross_blocks_give_the_directly_solved_loads() {
        use flagella::hydro::totals;
        let solver = PairSolver::in_glycerin(&Helix::paper_table1(), 0.022).unwrap();
        let (signs, samples, tolerance) = ([1.0, -1.0], 8, 1e-12);
        let loads = solver.pair_loads(signs, samples, tolerance).unwrap();
        let mut torque = 0.0;
        let mut thrust = [0.0; 2];
        for m in 0..samples {
            let phase = solver.sample_phases(signs, samples, m);
            let (density, filaments, _) = solver.solve(phase, signs, tolerance).unwrap();
            for j in 0..2 {
                thrust[j] -= totals::total_force(&filaments[j], &density[j]).z / samples as f64;
                torque -= totals::total_torque(&filaments[j], &density[j], &Vec3::zeros()).y / samples as f64;
            }
        }
        assert!(
            (loads.torque_y - torque).abs() <= 1e-8 * torque.abs(),
            "{loads:?} against {torque:e}"
        );
        for j in 0..2 {
            assert!(
                (loads.thrust[j] - thrust[j]).abs() <= 1e-10 * thrust[j].abs(),
                "{loads:?} against {thrust:?}"
            );
        }
    }

    #[test]
    fn counter_rotation_solves_five_of_eight_phases() {
        let solver = PairSolver::in_glycerin(&Helix::paper_table1(), 0.022).unwrap();
        let counter = solver.pair_loads([1.0, -1.0], 8, 1e-10).unwrap();
        let co = solver.pair_loads([1.0, 1.0], 8, 1e-10).unwrap();
        assert_eq!((counter.solves, co.solves), (5, 8));
        assert_eq!(solver.pair_loads([1.0, -1.0], 16, 1e-10).unwrap().solves, 9);
    }

    /// The Schur-complement GMRES converges the whole block-preconditioned system
    /// `P^-1 (A f - 8 pi mu u)` to the tolerance relative to `|P^-1 8 pi mu u|` (the first
    /// block row holds exactly after the elimination), and stops there.
    #[test]
    fn the_schur_solve_meets_the_whole_systems_tolerance() {
        let solver = PairSolver::in_glycerin(&Helix::paper_table1(), 0.022).unwrap();
        let (phase, omega) = ([0.4, -0.9], [1.0, -1.0]);
        let n3 = 3 * solver.nodes();
        let mut previous_iterations = usize::MAX;
        for tolerance in [1e-4, 1e-7, 1e-10] {
            let (density, filaments, iterations) = solver.solve(phase, omega, tolerance).unwrap();
            let eps = segment_epsilons(&filaments, &Regularization::paper()).unwrap();
            let full = assemble(&filaments, &eps);
            let f = Mat::from_fn(2 * n3, 1, |i, _| density[i / n3][(i % n3) / 3][i % 3]);
            let mut drive = Mat::<f64>::zeros(2 * n3, 1);
            for j in 0..2 {
                let axis = solver.flagellum(j, phase[j]).1;
                let spin = omega[j] * -Vec3::z();
                for (k, x) in filaments[j].nodes.iter().enumerate() {
                    let u = 8.0 * std::f64::consts::PI * spin.cross(&(x - axis));
                    for c in 0..3 {
                        drive[(j * n3 + 3 * k + c, 0)] = u[c];
                    }
                }
            }
            let (relative, first_row) = preconditioned_residual(&full, &f, &drive);
            assert!(relative <= tolerance, "{relative:e} above {tolerance:e}");
            // Met, not overshot by orders: one GMRES iteration gains about a decade here.
            assert!(relative > 1e-3 * tolerance, "{relative:e} at {tolerance:e}");
            assert!(first_row <= 1e-12, "first block row {first_row:e}");
            assert!(
                iterations > 0 && (previous_iterations == usize::MAX || iterations > previous_iterations)
            );
            previous_iterations = iterations;
        }
    }

    /// The lockstep solve of several phases (GMRES from zero, `f_0` from the product that the
    /// last residual computed): every phase, one of them with its `C_10` the half-turned
    /// `C_01`, meets its whole block-preconditioned system's tolerance, not overshot by
    /// orders, and the first block row holds to rounding (a stale or misplaced `K_01 f_1`
    /// would break it by the size of the coupling).
    #[test]
    fn the_lockstep_solve_from_zero_meets_every_phases_tolerance() {
        let (solver, lu) = paper_pair_and_self_factor();
        let (signs, samples) = ([1.0, -1.0], 8);
        // Sample 2 is its own half-turn partner (module docs of `pair`); 0 and 5 are not.
        assert_eq!(half_turn_partner(samples, 2), 2);
        let chosen = [0, 2, 5];
        let n3 = 3 * solver.nodes();
        let mut filaments = Vec::new();
        let mut axes = Vec::new();
        let mut blocks = Vec::new();
        for &m in &chosen {
            let phase = solver.sample_phases(signs, samples, m);
            let (f0, a0) = solver.flagellum(0, phase[0]);
            let (f1, a1) = solver.flagellum(1, phase[1]);
            blocks.push((
                assemble_block(&f0.nodes, &f1, solver.epsilon()),
                assemble_block(&f1.nodes, &f0, solver.epsilon()),
            ));
            filaments.push([f0, f1]);
            axes.push([a0, a1]);
        }
        let operators: Vec<PairOperator> = chosen
            .iter()
            .zip(&blocks)
            .map(|(&m, (c01, c10))| {
                let phase = solver.sample_phases(signs, samples, m);
                PairOperator {
                    n3,
                    rotation: [phase_rotation(1.0, phase[0]), phase_rotation(1.0, phase[1])],
                    c01: c01.as_ref(),
                    c10: if m == 2 {
                        operator::CrossBlock::HalfTurnOf(c01.as_ref())
                    } else {
                        operator::CrossBlock::Assembled(c10.as_ref())
                    },
                }
            })
            .collect();
        // 8 pi mu u_j of each flagellum spinning at signs[j] about -e_z.
        let drive = |p: usize| -> Vec<Mat<f64>> {
            (0..2)
                .map(|j| {
                    let spin = signs[j] * -Vec3::z();
                    Mat::from_fn(n3, 1, |row, _| {
                        let x = filaments[p][j].nodes[row / 3] - axes[p][j];
                        8.0 * std::f64::consts::PI * spin.cross(&x)[row % 3]
                    })
                })
                .collect()
        };
        let rhs: Vec<[Mat<f64>; 2]> = (0..chosen.len())
            .map(|p| {
                let mut u = drive(p);
                let u1 = u.pop().unwrap();
                [u.pop().unwrap(), u1]
            })
            .collect();
        let tolerance = 1e-8;
        let (densities, iterations) = operator::solve_phases(&lu, &operators, &rhs, tolerance).unwrap();
        assert!(iterations > 0);
        for (p, density) in densities.iter().enumerate() {
            let eps = segment_epsilons(&filaments[p], &Regularization::paper()).unwrap();
            let full = assemble(&filaments[p], &eps);
            let f = Mat::from_fn(2 * n3, 1, |i, _| density[i / n3][(i % n3, 0)]);
            let drive = Mat::from_fn(2 * n3, 1, |i, _| rhs[p][i / n3][(i % n3, 0)]);
            let (relative, first_row) = preconditioned_residual(&full, &f, &drive);
            assert!(
                relative <= tolerance,
                "phase {p}: {relative:e} above {tolerance:e}"
            );
            assert!(
                relative > 1e-3 * tolerance,
                "phase {p}: {relative:e} at {tolerance:e}"
            );
            assert!(first_row <= 1e-12, "phase {p}: first block row {first_row:e}");
        }
    }

    /// The phases solved in lockstep each converge to their own tolerance: a system whose
    /// Schur right-hand side is mostly coupling (its second flagellum's drive 1000 times
    /// weaker) solved beside the opposite one gives what it gives alone, to rounding, at a
    /// loose 1e-6 where a stopping rule shared by the batch would move it by far more.
    #[test]
    fn a_phase_solved_in_a_batch_equals_it_solved_alone() {
        let (solver, lu) = paper_pair_and_self_factor();
        let phase = [0.4, -0.9];
        let (f0, _) = solver.flagellum(0, phase[0]);
        let (f1, _) = solver.flagellum(1, phase[1]);
        let c01 = assemble_block(&f0.nodes, &f1, solver.epsilon());
        let c10 = assemble_block(&f1.nodes, &f0, solver.epsilon());
        let n3 = 3 * solver.nodes();
        let operator = || operator::PairOperator {
            n3,
            rotation: [phase_rotation(1.0, phase[0]), phase_rotation(1.0, phase[1])],
            c01: c01.as_ref(),
            c10: operator::CrossBlock::Assembled(c10.as_ref()),
        };
        let drive = |scale: f64, seed: usize| {
            Mat::from_fn(n3, 1, |i, _| scale * (((i * 37 + seed) % 11) as f64 - 5.0))
        };
        // Mostly coupling on the Schur side (`|b| / |b_1 - K_10 b_0|` large) beside the
        // opposite (the ratio near 1): a rule shared by the batch would tighten the first.
        let even = [drive(1.0, 0), drive(1e-3, 3)];
        let lopsided = [drive(1e-3, 5), drive(1.0, 7)];
        let tolerance = 1e-6;
        let (alone, _) =
            operator::solve_phases(&lu, &[operator()], std::slice::from_ref(&even), tolerance).unwrap();
        let (together, _) = operator::solve_phases(
            &lu,
            &[operator(), operator()],
            &[even.clone(), lopsided],
            tolerance,
        )
        .unwrap();
        for j in 0..2 {
            let difference = (&alone[0][j] - &together[0][j]).norm_l2() / alone[0][j].norm_l2();
            assert!(difference <= 1e-13, "flagellum {j}: {difference:e}");
        }
    }

    #[test]
    fn operator_matches_the_assembled_matrix() {
        let helix = Helix {
            shaft_length: 5e-3,
            ..Helix::paper_table1()
        };
        let solver = PairSolver::in_glycerin(&helix, 0.022).unwrap();
        let phase = [0.4, -0.9];
        let (f0, _) = solver.flagellum(0, phase[0]);
        let (f1, _) = solver.flagellum(1, phase[1]);
        let eps = segment_epsilons(&[f0.clone(), f1.clone()], &Regularization::paper()).unwrap();
        let full = assemble(&[f0.clone(), f1.clone()], &eps);
        let n = solver.nodes();
        let c01 = assemble_block(&f0.nodes, &f1, solver.epsilon());
        let c10 = assemble_block(&f1.nodes, &f0, solver.epsilon());
        let operator = PairOperator {
            n3: 3 * n,
            rotation: [phase_rotation(1.0, phase[0]), phase_rotation(1.0, phase[1])],
            c01: c01.as_ref(),
            c10: operator::CrossBlock::Assembled(c10.as_ref()),
        };
        // The rotated self block equals the directly assembled diagonal block.
        let x = Mat::from_fn(3 * n, 1, |i, _| ((i * 37 % 11) as f64 - 5.0) / 7.0);
        for (j, f) in [&f0, &f1].into_iter().enumerate() {
            let mut local = x.clone();
            rotate_nodes(local.as_mut(), &operator.rotation[j].transpose());
            let mut y = Mat::<f64>::zeros(3 * n, 1);
            let self_block = assemble_block(&solver.base().nodes, solver.base(), solver.epsilon());
            matmul(
                y.as_mut(),
                Accum::Replace,
                self_block.as_ref(),
                local.as_ref(),
                1.0,
                Par::Seq,
            );
            rotate_nodes(y.as_mut(), &operator.rotation[j]);
            let direct = assemble_block(&f.nodes, f, &eps[j]);
            let mut want = Mat::<f64>::zeros(3 * n, 1);
            matmul(
                want.as_mut(),
                Accum::Replace,
                direct.as_ref(),
                x.as_ref(),
                1.0,
                Par::Seq,
            );
            let err = (0..3 * n)
                .map(|i| (y[(i, 0)] - want[(i, 0)]).abs())
                .fold(0.0, f64::max);
            let scale = (0..3 * n).map(|i| want[(i, 0)].abs()).fold(0.0, f64::max);
            assert!(
                err < 1e-12 * scale,
                "rotated self block differs by {:e}",
                err / scale
            );
        }
        // The cross blocks are the off-diagonal blocks of the full matrix.
        for i in 0..3 * n {
            for k in 0..3 * n {
                assert_eq!(c01[(i, k)], full[(i, 3 * n + k)], "c01 ({i}, {k}) of {n}");
                assert_eq!(c10[(i, k)], full[(3 * n + i, k)], "c10 ({i}, {k}) of {n}");
            }
        }
    }
}
