//! Benchmarks of elastic flagella (criterion): one backward-Euler step of a paper-scale
//! elastic helix (R 6.36 mm, pitch 31.8 mm, 3 turns, r 1.58 mm, E 3 MPa, 5 mm segments,
//! 33 nodes) with RFT drag (banded) and with RSS drag (semi-implicit: RSS solve for the node
//! resistance plus dense Newton), beside the rigid RSS solve of the same helix (one
//! factorisation, one right-hand side), the per-step cost of a rigid flagellum.
//!
//! `robot_step`: one step of the two-flagella robot with elastic flagella beside the rigid
//! robot's step.
//!
//! Run: `cargo bench --workspace --bench elastic`.

use criterion::{criterion_group, criterion_main, Criterion};
use flagella::config::RunConfig;
use flagella::dynamics::clamped::ClampedModel;
use flagella::dynamics::elastic::{ElasticModel, HeadPose};
use flagella::dynamics::loads::LoadProvider;
use flagella::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use flagella::elastic::hydro_coupling::Coupling;
use flagella::elastic::statics::Constraints;
use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::geometry::Filament;
use flagella::hydro::{HydroModel, HydroSystem, Par, RftCoefficients, RssOptions};
use flagella::Vec3;
use std::f64::consts::PI;
use std::hint::black_box;

const RADIUS: f64 = 6.36e-3;
const PITCH: f64 = 31.8e-3;
const TURNS: f64 = 3.0;
const R0: f64 = 1.58e-3;

fn helix() -> Vec<Vec3> {
    let per_turn = ((2.0 * PI * RADIUS).powi(2) + PITCH * PITCH).sqrt();
    let segments = (per_turn * TURNS / 5e-3).round() as usize;
    let t_max = 2.0 * PI * TURNS;
    (0..=segments)
        .map(|i| {
            let t = t_max * i as f64 / segments as f64;
            Vec3::new(RADIUS * t.cos(), RADIUS * t.sin(), PITCH * t / (2.0 * PI))
        })
        .collect()
}

fn elastic_step(c: &mut Criterion) {
    let nodes = helix();
    let rest = RodConfiguration::from_nodes(&nodes, None);
    let rod = ElasticRod::new(RodMaterial::new(3.0e6, 0.5, 0.0, R0).unwrap(), &rest, 0.0).unwrap();
    let per_turn = ((2.0 * PI * RADIUS).powi(2) + PITCH * PITCH).sqrt();
    let local = RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity: 1.0,
        wavelength: (PITCH, per_turn),
    };
    let omega = 20.94;
    let mut group = c.benchmark_group("elastic_step");
    for (name, model) in [
        ("rft", RodDrag::Rft(local)),
        (
            "rss_semi_implicit",
            RodDrag::Rss {
                options: RssOptions::default(),
                coupling: Coupling::SemiImplicit,
                local,
            },
        ),
    ] {
        let stepper = RodStepper::new(
            &rod,
            Constraints::clamped_first_edge(rod.dof()),
            vec![0.0; rod.dof()],
            model,
            1e-3,
        )
        .unwrap();
        let mut state = RodState {
            config: rest.clone(),
            velocity: vec![0.0; rod.dof()],
            time: 0.0,
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let theta0 = omega * (state.time + 1e-3);
                black_box(stepper.step(&mut state, &[(3, theta0)]).unwrap());
            })
        });
    }
    let filament = Filament::new(nodes.clone(), vec![R0; nodes.len()], vec![R0; nodes.len() - 1]);
    group.bench_function("rigid_rss_solve", |b| {
        b.iter(|| {
            let system = HydroSystem::new(
                &HydroModel::Rss(RssOptions::default()),
                std::slice::from_ref(&filament),
                1.0,
                Par::Seq,
            )
            .unwrap();
            let v = system.rigid_velocities(&Vec3::zeros(), &Vec3::new(0.0, 0.0, omega), &Vec3::zeros());
            black_box(system.force_densities(&v).unwrap());
        })
    });
    group.finish();
}

/// One time step of the paper's two-flagella robot with elastic flagella
/// (`examples/elastic_clamped.toml`: 5 mm segments, E 3 MPa, dt 1 ms), all rods in one step
/// (RSS: both rods interacting, semi-implicit; RFT: banded), beside the rigid robot's step
/// (one load response of the direct provider at a new phase).
fn robot_step(c: &mut Criterion) {
    let source = include_str!("../../../examples/elastic_clamped.toml");
    let simulation = RunConfig::from_toml(source)
        .unwrap()
        .build()
        .unwrap()
        .simulation();
    let mut group = c.benchmark_group("robot_step");
    for (name, model) in [
        ("elastic_rss", simulation.model),
        ("elastic_rft", HydroModel::Rft(RftCoefficients::GrayHancock)),
    ] {
        let elastic = ElasticModel {
            model,
            ..simulation.elastic_model()
        };
        let pose = HeadPose::identity();
        let mut rods = elastic.rods(&pose).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| black_box(rods.step(&elastic, &pose).unwrap()))
        });
    }
    let rigid = ClampedModel {
        robot: simulation.robot.clone(),
        spin: simulation.spin.clone(),
        time: simulation.time,
    };
    let mut loads = simulation.direct_loads(rigid.load_request());
    let mut t = 0.0;
    group.bench_function("rigid_rss", |b| {
        b.iter(|| {
            t += 1e-3;
            let phases = simulation.robot.phase_after(&simulation.spin.turned(t));
            black_box(loads.response(&phases).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, elastic_step, robot_step);
criterion_main!(benches);
