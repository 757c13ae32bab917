//! The fast paths equal the direct dense solve: the pair solver (self block a rotated
//! constant, factorised once; cross blocks per phase; GMRES on the Schur complement of the
//! block-preconditioned pair) gives the same force densities as assembling and
//! LU-factorising the whole system, to 1e-8 relative (the Krylov tolerance is 1e-12; the rotation of the self block is exact up to
//! rounding).

use flagella::body::FlagellumDesign;
use flagella::geometry::Shape;
use flagella::hydro::pair::PairSolver;
use flagella::hydro::{totals, HydroModel, HydroSystem, RssOptions};
use flagella::Vec3;

const TOL: f64 = 1e-12;

fn max_relative(a: &[Vec3], b: &[Vec3]) -> f64 {
    let scale = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    a.iter().zip(b).map(|(x, y)| (x - y).norm()).fold(0.0, f64::max) / scale
}

#[test]
fn pair_solver_equals_the_direct_solve() {
    let design = FlagellumDesign::paper();
    let spacing = 0.022;
    let solver = PairSolver::in_glycerin(&design.helix(Vec3::zeros(), 0.0), spacing).unwrap();
    for (phase, omega) in [
        ([0.3, -1.1], [1.0, -1.0]),
        ([2.0, 2.5], [1.0, 1.0]),
        ([-0.7, 4.0], [0.4, -1.3]),
    ] {
        let (density, filaments, iterations) = solver.solve(phase, omega, TOL).unwrap();
        // Direct: assemble both flagella at these phases and solve densely.
        let direct_filaments: Vec<_> = (0..2)
            .map(|j| {
                let x = if j == 0 { 0.5 * spacing } else { -0.5 * spacing };
                Shape::Helix(design.helix(Vec3::new(x, 0.0, 0.0), phase[j]))
                    .discretize(0.005, "f")
                    .unwrap()
            })
            .collect();
        for j in 0..2 {
            let err = filaments[j]
                .nodes
                .iter()
                .zip(&direct_filaments[j].nodes)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            assert!(err < 1e-15, "geometry differs by {err:e}");
        }
        let model = HydroModel::Rss(RssOptions::default());
        let system = HydroSystem::new(&model, &direct_filaments, 1.0, faer::Par::Seq).unwrap();
        let velocities: Vec<Vec<Vec3>> = (0..2)
            .map(|j| {
                let spin = -omega[j] * Vec3::z();
                let axis = Vec3::new(if j == 0 { 0.5 } else { -0.5 } * spacing, 0.0, 0.0);
                direct_filaments[j]
                    .nodes
                    .iter()
                    .map(|x| spin.cross(&(x - axis)))
                    .collect()
            })
            .collect();
        let direct = system.force_densities(&velocities).unwrap();
        for j in 0..2 {
            let err = max_relative(&density[j], &direct[j]);
            assert!(
                err < 1e-8,
                "phase {phase:?}: flagellum {j} differs by {err:.2e} ({iterations} iterations)"
            );
            let f_fast = totals::total_force(&filaments[j], &density[j]);
            let f_direct = totals::total_force(&direct_filaments[j], &direct[j]);
            assert!((f_fast - f_direct).norm() < 1e-8 * f_direct.norm());
        }
        eprintln!("phase {phase:?}: {iterations} GMRES iterations");
    }
    // The isolated flagellum's thrust equals the single-helix direct solve.
    let f = Shape::Helix(design.helix(Vec3::zeros(), 0.0))
        .discretize(0.005, "f")
        .unwrap();
    let system = HydroSystem::new(
        &HydroModel::Rss(RssOptions::default()),
        std::slice::from_ref(&f),
        1.0,
        faer::Par::Seq,
    )
    .unwrap();
    let spin = -Vec3::z();
    let d = system
        .force_densities(&[f.nodes.iter().map(|x| spin.cross(x)).collect()])
        .unwrap();
    let direct = -totals::total_force(&f, &d[0]).z;
    assert!((solver.isolated_thrust().unwrap() - direct).abs() < 1e-12 * direct.abs());
}

#[test]
fn tabulated_loads_equal_the_direct_solve() {
    use flagella::body::Robot;
    use flagella::dynamics::loads::{DirectLoads, LoadProvider, LoadRequest};
    use flagella::dynamics::loads::{PhaseLine, TabulatedLoads};
    let robot = Robot::paper();
    let request = LoadRequest {
        reference: Vec3::zeros(),
        resistance: true,
        check_condition: true,
    };
    let model = HydroModel::Rss(RssOptions::default());
    let direct = || DirectLoads::new(robot.clone(), model, 1.0, 0.005, request);
    let phases = robot.initial_phases();
    for (signs, label) in [([1.0, -1.0], "counter"), ([1.0, 1.0], "co")] {
        let line = PhaseLine::new(&phases, &signs, &[1.0, 1.0]).unwrap();
        let mut table = TabulatedLoads::new(direct(), line.clone(), 64).unwrap();
        let mut reference = direct();
        let mut worst: f64 = 0.0;
        for s in [0.123, 1.7, 2.9, 4.44, 6.1] {
            let phase = line.phase_at(s);
            let fast = table.response(&phase).unwrap();
            let slow = reference.response(&phase).unwrap();
            let scale_f = slow.force.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
            let scale_t = slow.torque.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
            for i in 0..2 {
                for j in 0..2 {
                    worst = worst.max((fast.force[i][j] - slow.force[i][j]).norm() / scale_f);
                    worst = worst.max((fast.torque[i][j] - slow.torque[i][j]).norm() / scale_t);
                }
            }
            let (kf, ks) = (fast.resistance.unwrap(), slow.resistance.unwrap());
            worst = worst.max((kf - ks).abs().max() / ks.abs().max());
        }
        eprintln!("{label}-rotating line: largest relative difference {worst:.2e}");
        assert!(worst < 1e-8, "{label}: tabulated loads differ by {worst:.2e}");
        assert_eq!(table.fallbacks(), 0);
    }
}

#[test]
fn counter_rotating_pair_symmetry_halves_the_phase_solves() {
    // T_y(s) = T_y(-s - pi) and F_1(s) = -F_2(-s - pi) (half turn about the central axis
    // with both spins reversed): the averaged loads with the symmetry equal those solved at
    // every sample.
    let design = FlagellumDesign::paper();
    let solver = PairSolver::in_glycerin(&design.helix(Vec3::zeros(), 0.0), 0.022).unwrap();
    let s: f64 = 0.7;
    let torque_at = |s: f64| {
        let phase = [-s, s];
        let (density, filaments, _) = solver.solve(phase, [1.0, -1.0], 1e-13).unwrap();
        let t: f64 = (0..2)
            .map(|j| -totals::total_torque(&filaments[j], &density[j], &Vec3::zeros()).y)
            .sum();
        let f: Vec<f64> = (0..2)
            .map(|j| -totals::total_force(&filaments[j], &density[j]).z)
            .collect();
        (t, f)
    };
    let (t1, f1) = torque_at(s);
    let (t2, f2) = torque_at(-s - std::f64::consts::PI);
    assert!((t1 - t2).abs() < 1e-10 * t1.abs(), "{t1} vs {t2}");
    assert!((f1[0] + f2[1]).abs() < 1e-10 * f1[0].abs() && (f1[1] + f2[0]).abs() < 1e-10 * f1[1].abs());
    // Averages with the symmetry (5 solves of 8) equal a full 8-sample average by hand.
    let loads = solver.pair_loads([1.0, -1.0], 8, 1e-13).unwrap();
    let full: f64 = (0..8)
        .map(|m| torque_at(2.0 * std::f64::consts::PI * m as f64 / 8.0).0)
        .sum::<f64>()
        / 8.0;
    assert!((loads.torque_y - full).abs() < 1e-10 * full.abs());
}
