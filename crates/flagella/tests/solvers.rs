//! The iterative (GMRES on the dense matrix) and fast (GMRES on a hierarchical matrix)
//! solvers give the dense LU's resistance matrix to their tolerance, the same bits on one
//! and two threads, and no iteration when started from the answer.
//!
//! Tolerances: GMRES stops at relative residual `tol`; the error of the force densities is
//! at most `kappa tol`, with `kappa` the condition number of the preconditioned operator
//! (`I + P^-1 C`, close to 1 for well-separated filaments: a few units here), and the
//! hierarchical matrix adds its compression error `tol` relative to each block. The 6x6
//! totals are integrals of the densities, so they inherit the same relative error: we allow
//! `100 tol`, which a wrong operator (an entry, a block, a permutation) misses by orders of
//! magnitude.

use flagella::geometry::{Filament, Helix, Shape};
use flagella::hydro::resistance::ResistanceReport;
use flagella::hydro::solver::{SolverChoice, SolverKind};
use flagella::hydro::{resistance_matrix, HydroModel, HydroSystem, Par, RssOptions};
use flagella::{Mat6, Vec3};

/// Three Table I helices, not parallel, `segment` long segments.
fn helices(segment: f64) -> Vec<Filament> {
    (0..3)
        .map(|i| {
            let angle = 0.4 * i as f64;
            Shape::Helix(Helix {
                origin: Vec3::new(0.025 * i as f64, 0.004 * i as f64, 0.0),
                axis: Vec3::new(angle.sin() * 0.2, 0.0, 1.0).normalize(),
                phase: 0.9 * i as f64,
                shaft_length: 0.0,
                ..Helix::paper_table1()
            })
            .discretize(segment, "flagellum")
            .unwrap()
        })
        .collect()
}

fn resistance(filaments: &[Filament], solver: SolverChoice, tolerance: f64) -> (Mat6, HydroSystem) {
    let model = HydroModel::Rss(RssOptions {
        solver,
        tolerance,
        ..RssOptions::default()
    });
    let system = HydroSystem::new(&model, filaments, 1.0, Par::Seq).unwrap();
    let k = resistance_matrix(&system, &Vec3::new(0.02, 0.0, 0.05))
        .unwrap()
        .matrix;
    (k, system)
}

fn relative(a: &Mat6, b: &Mat6) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn iterative_and_fast_solvers_reproduce_the_dense_resistance() {
    let filaments = helices(1.5e-3);
    let nodes: usize = filaments.iter().map(Filament::node_count).sum();
    assert!(
        nodes > 300,
        "{nodes} nodes: big enough for the hierarchical blocks"
    );
    let (dense, system) = resistance(&filaments, SolverChoice::Dense, 1e-8);
    assert_eq!(system.solver(), Some(SolverKind::Dense));
    for tolerance in [1e-6, 1e-10] {
        for choice in [SolverChoice::Iterative, SolverChoice::Fast] {
            let (k, system) = resistance(&filaments, choice, tolerance);
            let error = relative(&k, &dense);
            eprintln!(
                "{choice:?} at {tolerance:e}: {error:e} ({} iterations)",
                system.iterations()
            );
            assert!(
                error <= 100.0 * tolerance,
                "{choice:?} at {tolerance:e}: {error:e}"
            );
            assert!(system.iterations() > 0);
            let t = system.timing();
            assert!(t.total >= t.assemble + t.factor && t.solve > 0.0, "{t:?}");
        }
    }
    let (_, fast) = resistance(&filaments, SolverChoice::Fast, 1e-8);
    let stats = fast
        .compression()
        .expect("the fast solver reports its compression");
    assert!(stats.low_rank_blocks > 0 && stats.compression < 1.0, "{stats:?}");
}

#[test]
fn iterative_and_fast_solvers_are_bit_identical_on_one_and_two_threads() {
    let filaments = helices(2e-3);
    for choice in [SolverChoice::Iterative, SolverChoice::Fast] {
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| resistance(&filaments, choice, 1e-8).0)
        };
        let (one, two) = (on(1), on(2));
        for (a, b) in one.iter().zip(two.iter()) {
            assert_eq!(a.to_bits(), b.to_bits(), "{choice:?}");
        }
    }
}

#[test]
fn a_warm_start_at_the_solution_needs_no_iteration() {
    let filaments = helices(2e-3);
    let model = HydroModel::Rss(RssOptions {
        solver: SolverChoice::Iterative,
        tolerance: 1e-8,
        ..RssOptions::default()
    });
    let system = HydroSystem::new(&model, &filaments, 1.0, Par::Seq).unwrap();
    // One block per filament (three congruent helices: one factorisation), so the exact
    // block form (`coupling::ExactlyPreconditioned`), whose warm start is a correction to the
    // guess.
    assert_eq!(system.preconditioner_blocks(), Some((3, 1)));
    let velocities = vec![system.rigid_velocities(&Vec3::z(), &Vec3::x(), &Vec3::zeros())];
    let cold = system.force_densities_multi(&velocities).unwrap();
    let after_cold = system.iterations();
    assert!(after_cold > 0);
    let warm = system.force_densities_from(&velocities, Some(&cold)).unwrap();
    assert_eq!(
        system.iterations(),
        after_cold,
        "no further iteration from the solution"
    );
    assert_eq!(warm, cold);
}

#[test]
fn the_fast_solver_shares_the_blocks_of_congruent_pairs_and_keeps_the_dense_resistance() {
    // Four translated copies in a row: 7 distinct pair blocks of 16, so the fast solver
    // takes the matrix by congruent pairs (`hmatrix::pairs`).
    let filaments: Vec<Filament> = (0..4)
        .map(|i| {
            Shape::Helix(Helix {
                origin: Vec3::new(0.02 * i as f64, 0.0, 0.0),
                ..Helix::paper_table1()
            })
            .discretize(2e-3, "flagellum")
            .unwrap()
        })
        .collect();
    let (dense, _) = resistance(&filaments, SolverChoice::Dense, 1e-8);
    for tolerance in [1e-6, 1e-10] {
        let (k, system) = resistance(&filaments, SolverChoice::Fast, tolerance);
        let stats = system
            .compression()
            .expect("the fast solver reports its compression");
        assert_eq!(stats.pair_blocks, 7, "{stats:?}");
        let error = relative(&k, &dense);
        assert!(error <= 100.0 * tolerance, "at {tolerance:e}: {error:e}");
    }
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| resistance(&filaments, SolverChoice::Fast, 1e-8).0)
    };
    let (one, two) = (on(1), on(2));
    for (a, b) in one.iter().zip(two.iter()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    // The resistance report says what the fast solver stored.
    let model = HydroModel::Rss(RssOptions {
        solver: SolverChoice::Fast,
        ..RssOptions::default()
    });
    let report = ResistanceReport::compute(&model, &filaments, 1.0, &Vec3::zeros()).unwrap();
    let stored = report.hierarchical_matrix.expect("the fast solver's matrix");
    assert_eq!(stored.pair_blocks, 7);
    assert!(stored.bytes > 0.0 && stored.compression > 0.0, "{stored:?}");
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["hierarchical_matrix"]["pair_blocks"], 7);
    let dense = ResistanceReport::compute(
        &HydroModel::Rss(RssOptions::default()),
        &filaments[..1],
        1.0,
        &Vec3::zeros(),
    );
    assert!(dense.unwrap().hierarchical_matrix.is_none());
}
