//! Benchmarks of the fast paths against the direct per-step solve, in the same run.
//!
//! * `pivot_run`: one parameter point of the pitch studies (paper robot, pivot, 5 s at
//!   dt = 10 ms, counter-rotating 20.94 rad/s): tabulated phase loads (table build
//!   included) vs assembling and factorising the RSS system at every step.
//! * `design_point`: one point of the design-space maps (counter-rotating pair, 4 phases,
//!   538 nodes per flagellum): the pair solver (self block factorised once, block
//!   Gauss-Seidel) vs a dense LU of the whole pair at every phase.
//!
//! Run: `cargo bench --workspace --bench studies`.

use criterion::{criterion_group, criterion_main, Criterion};
use faer::Par;
use flagella::body::{FlagellumDesign, Robot, SpinSchedule};
use flagella::dynamics::integrator::TimeStepping;
use flagella::dynamics::loads::{LoadProvider, LoadSolver};
use flagella::dynamics::loads::{PhaseLine, TabulatedLoads};
use flagella::dynamics::pivot::{PivotModel, PivotSetup};
use flagella::dynamics::Coupling;
use flagella::geometry::{Handedness, Shape};
use flagella::hydro::{totals, HydroModel, HydroSystem, Regularization, RssOptions};
use flagella::studies::design::design_point;
use flagella::Vec3;
use std::hint::black_box;
use std::time::Duration;

fn pivot_model() -> PivotModel {
    PivotModel {
        robot: Robot::paper(),
        coupling: Coupling::Paper,
        viscosity: 1.0,
        setup: PivotSetup::default(),
        spin: SpinSchedule::constant(&[20.94, -20.94]),
        time: TimeStepping::bdf2(0.01, 5.0, 1),
    }
}

fn pivot_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("pivot_run");
    group.sample_size(10).measurement_time(Duration::from_secs(5));
    let model = pivot_model();
    let direct = || LoadSolver::paper().direct_loads(model.robot.clone(), model.load_request());
    let samples =
        |loads: &mut dyn LoadProvider| model.simulate(loads, 0, &mut |_, _| {}).unwrap().samples.len();
    group.bench_function("direct_per_step", |b| {
        b.iter(|| black_box(samples(&mut direct())))
    });
    group.bench_function("tabulated_phase_line", |b| {
        b.iter(|| {
            let mut loads = TabulatedLoads::new(
                direct(),
                PhaseLine::new(&model.robot.initial_phases(), &[1.0, -1.0], &[1.0, 1.0]).unwrap(),
                64,
            )
            .unwrap();
            black_box(samples(&mut loads))
        })
    });
    group.finish();
}

fn map_design() -> FlagellumDesign {
    let r = 6.4e-3;
    FlagellumDesign {
        helix_radius: r,
        pitch: r / 0.05,
        axial_length: r / 0.05 / 0.05,
        filament_radius: 1.58e-3,
        handedness: Handedness::Right,
        shaft_length: 0.0,
    }
}

/// The same period-averaged pair torque by a dense LU of the whole system at every phase.
fn dense_pair_torque(design: &FlagellumDesign, spacing: f64, phases: usize) -> f64 {
    let model = HydroModel::Rss(RssOptions {
        regularization: Regularization::paper(),
        check_condition: false,
        ..RssOptions::default()
    });
    let mut torque = 0.0;
    for m in 0..phases {
        let s = 2.0 * std::f64::consts::PI * m as f64 / phases as f64;
        let phase = [-s, s];
        let filaments: Vec<_> = (0..2)
            .map(|j| {
                let x = if j == 0 { 0.5 } else { -0.5 } * spacing;
                Shape::Helix(design.helix(Vec3::new(x, 0.0, 0.0), phase[j]))
                    .discretize(0.005, "f")
                    .unwrap()
            })
            .collect();
        let system = HydroSystem::new(&model, &filaments, 1.0, Par::Seq).unwrap();
        let velocities: Vec<Vec<Vec3>> = (0..2)
            .map(|j| {
                let spin = -(if j == 0 { 1.0 } else { -1.0 }) * Vec3::z();
                let axis = Vec3::new(if j == 0 { 0.5 } else { -0.5 } * spacing, 0.0, 0.0);
                filaments[j]
                    .nodes
                    .iter()
                    .map(|x| spin.cross(&(x - axis)))
                    .collect()
            })
            .collect();
        let density = system.force_densities(&velocities).unwrap();
        for j in 0..2 {
            torque -= totals::total_torque(&filaments[j], &density[j], &Vec3::zeros()).y;
        }
    }
    torque / phases as f64
}

fn design(c: &mut Criterion) {
    let mut group = c.benchmark_group("design_point");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    let d = map_design();
    let spacing = 3.0 * d.helix_radius;
    let model = HydroModel::Rss(RssOptions::default());
    group.bench_function("dense_lu_per_phase", |b| {
        b.iter(|| black_box(dense_pair_torque(&d, spacing, 4)))
    });
    group.bench_function("pair_solver", |b| {
        b.iter(|| {
            black_box(
                design_point(&d, spacing, &model, 1.0, 0.005, [1.0, -1.0], 4)
                    .unwrap()
                    .pair
                    .torque_y,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, pivot_run, design);
criterion_main!(benches);
