//! The iterative solver's preconditioner by overlapping stretches of a filament: the
//! stretches of a uniformly discretised helix are congruent (a screw motion maps one onto
//! the next) and share one factorisation, a perturbed stretch does not; the
//! stretch-preconditioned GMRES gives the dense LU's totals to its tolerance, and the same
//! bits on one and two threads.
//!
//! Tolerances: the stretch blocks are the self block's own entries, so a shared block equals
//! its rotated representative to rounding (1e-12 relative). GMRES stops at relative residual
//! `tol`; the force and torque inherit at most `kappa tol` with `kappa` the condition of the
//! preconditioned operator (a few units): `100 tol`, which a wrong block or rotation misses
//! by orders of magnitude (it leaves GMRES unconverged or far off).

use flagella::geometry::Filament;
use flagella::hydro::rss::assemble_block;
use flagella::hydro::solver::{SolverChoice, SolverKind};
use flagella::hydro::stretch::{stretch_classes, stretches};
use flagella::hydro::{HydroModel, HydroSystem, Par, Regularization, RssOptions};
use flagella::{Mat3, Vec3};

const RADIUS: f64 = 6.36e-3;
const PITCH: f64 = 31.8e-3;
const TURNS: f64 = 3.0;
const FILAMENT_RADIUS: f64 = 1.58e-3;

/// Parameter step between nodes of a `nodes`-node helix.
fn step(nodes: usize) -> f64 {
    2.0 * std::f64::consts::PI * TURNS / (nodes - 1) as f64
}

/// A right-handed helix about the `z` axis through `(x, 0, 0)`, nodes equally spaced.
fn helix(nodes: usize, x: f64) -> Filament {
    let points = (0..nodes)
        .map(|k| {
            let t = step(nodes) * k as f64;
            Vec3::new(
                RADIUS * t.cos() + x,
                RADIUS * t.sin(),
                PITCH * t / (2.0 * std::f64::consts::PI),
            )
        })
        .collect();
    Filament::new(
        points,
        vec![FILAMENT_RADIUS; nodes],
        vec![FILAMENT_RADIUS; nodes - 1],
    )
}

/// Rows and columns `3 r` of `a` for the node range `r`.
fn node_block(a: &faer::Mat<f64>, r: &std::ops::Range<usize>) -> faer::Mat<f64> {
    a.as_ref()
        .submatrix(3 * r.start, 3 * r.start, 3 * r.len(), 3 * r.len())
        .to_owned()
}

#[test]
fn the_stretches_of_a_helix_share_a_factor_and_a_perturbed_stretch_does_not() {
    let f = helix(60, 0.0);
    let eps = vec![1e-3; 59];
    let pieces = stretches(60, 16, 3);
    let kept: Vec<_> = pieces.iter().map(|s| s.kept.clone()).collect();
    assert_eq!(kept, vec![0..15, 15..30, 30..45, 45..60]);
    assert_eq!(
        (pieces[1].block.clone(), pieces[3].block.clone()),
        (12..33, 42..60)
    );
    let found = stretch_classes(&f, &eps, &pieces);
    // The end stretches are their own classes (cut by the filament's ends), the interior
    // ones congruent.
    let representatives: Vec<usize> = found.iter().map(|c| c.0).collect();
    assert_eq!(representatives, vec![0, 1, 1, 3]);
    let q = found[2].1.expect("a rotation");
    // The screw motion of 15 nodes: a turn by 15 parameter steps about the axis.
    let turn = *nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), 15.0 * step(60)).matrix();
    assert!((q - turn).norm() < 1e-12, "{q} vs {turn}");
    // The shared block is the rotated representative's block.
    let a = assemble_block(&f.nodes, &f, &eps);
    let (b1, b2) = (node_block(&a, &pieces[1].block), node_block(&a, &pieces[2].block));
    let n = pieces[1].block.len();
    let mut error: f64 = 0.0;
    for i in 0..n {
        for j in 0..n {
            let m1 = Mat3::from_fn(|r, c| b1[(3 * i + r, 3 * j + c)]);
            let m2 = Mat3::from_fn(|r, c| b2[(3 * i + r, 3 * j + c)]);
            error = error.max((q * m1 * q.transpose() - m2).norm());
        }
    }
    let scale = b2.norm_max();
    assert!(error < 1e-12 * scale, "{:e}", error / scale);
    // A node of the third stretch moved by 1 nm: no longer congruent.
    let mut perturbed = f.clone();
    perturbed.nodes[38].x += 1e-9;
    let representatives: Vec<usize> = stretch_classes(&perturbed, &eps, &pieces)
        .iter()
        .map(|c| c.0)
        .collect();
    assert_eq!(representatives, vec![0, 1, 2, 3]);
    // A different regularization of one segment inside the third stretch's support, too.
    let mut other = eps.clone();
    other[27] *= 1.01;
    let representatives: Vec<usize> = stretch_classes(&f, &other, &pieces).iter().map(|c| c.0).collect();
    assert_eq!(representatives, vec![0, 1, 2, 3]);
}

/// Two helices 22 mm apart, `nodes` nodes each, solved by `solver`; the force and torque of
/// the first (spinning at +1 rad/s, the second at -1 rad/s) and the system.
fn spinning_pair(nodes: usize, solver: SolverChoice) -> ((Vec3, Vec3), HydroSystem) {
    let centers = [-0.011, 0.011];
    let filaments: Vec<Filament> = centers.iter().map(|&x| helix(nodes, x)).collect();
    let model = HydroModel::Rss(RssOptions {
        regularization: Regularization::paper(),
        solver,
        ..RssOptions::default()
    });
    let system = HydroSystem::new(&model, &filaments, 1.0, Par::Seq).unwrap();
    let velocities: Vec<Vec<Vec3>> = filaments
        .iter()
        .zip(centers.iter().zip([1.0, -1.0]))
        .map(|(f, (&x, spin))| {
            let axis = Vec3::new(x, 0.0, 0.0);
            f.nodes
                .iter()
                .map(|p| Vec3::new(0.0, 0.0, spin).cross(&(p - axis)))
                .collect()
        })
        .collect();
    let density = system.force_densities(&velocities).unwrap();
    let about = Vec3::new(centers[0], 0.0, 0.0);
    let totals = system.filament_totals(0, &density[0], &about, &Vec3::zeros());
    (totals, system)
}

#[test]
fn the_stretch_preconditioned_solve_gives_the_dense_totals_on_any_thread_count() {
    // 300 nodes a helix, segments 0.31 epsilon long: three stretches of 100 nodes each,
    // the first, the interior and the last one a class, shared by both helices.
    let nodes = 300;
    let (dense, _) = spinning_pair(nodes, SolverChoice::Dense);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| spinning_pair(nodes, SolverChoice::Iterative))
    };
    let ((force, torque), system) = on(1);
    assert_eq!(system.solver(), Some(SolverKind::Iterative));
    assert_eq!(system.preconditioner_blocks(), Some((6, 3)));
    let tolerance = 100.0 * flagella::hydro::system::DEFAULT_TOLERANCE;
    let (df, dt) = (
        (force - dense.0).norm() / dense.0.norm(),
        (torque - dense.1).norm() / dense.1.norm(),
    );
    assert!(df < tolerance && dt < tolerance, "force {df:e}, torque {dt:e}");
    let ((force2, torque2), _) = on(2);
    for (a, b) in force
        .iter()
        .chain(torque.iter())
        .zip(force2.iter().chain(torque2.iter()))
    {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}
