//! The rigid limit of an elastic flagellum driven by its motor: the first edge (a shaft on
//! the helix axis) is clamped to a fixed head and its material frame turned at the motor rate
//! `omega` (`theta_0 = omega t`); a very stiff rod then spins rigidly, and the force and
//! torque it exerts on the fluid (RSS, semi-implicit coupling) equal the rigid RSS thrust and
//! axial torque of the same helix spun at `omega` (`HydroSystem`) within 0.5 %.

use flagella::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use flagella::elastic::hydro_coupling::Coupling;
use flagella::elastic::statics::Constraints;
use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::geometry::Filament;
use flagella::hydro::{HydroModel, HydroSystem, Par, RftCoefficients, RssOptions};
use flagella::Vec3;
use std::f64::consts::PI;

#[test]
fn a_very_stiff_elastic_helix_gives_the_rigid_rss_thrust_and_torque() {
    let (radius, pitch, turns, r0, mu, omega) = (6.36e-3, 31.8e-3, 2.0, 1.58e-3, 1.0, 20.94);
    let per_turn = ((2.0 * PI * radius).powi(2) + pitch * pitch).sqrt();
    let segments = (per_turn * turns / 5e-3).round() as usize;
    let t_max = 2.0 * PI * turns;
    // Shaft edge on the axis (x_0, x_1), then the helix from (R, 0, 5 mm).
    let mut nodes = vec![Vec3::new(0.0, 0.0, -5e-3), Vec3::zeros()];
    nodes.extend((0..=segments).map(|i| {
        let t = t_max * i as f64 / segments as f64;
        Vec3::new(radius * t.cos(), radius * t.sin(), 5e-3 + pitch * t / (2.0 * PI))
    }));
    let rest = RodConfiguration::from_nodes(&nodes, None);
    let material = RodMaterial::new(1.0e12, 0.5, 0.0, r0).unwrap();
    let rod = ElasticRod::new(material, &rest, 0.0).unwrap();
    let local = RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity: mu,
        wavelength: (pitch, per_turn),
    };
    let model = RodDrag::Rss {
        options: RssOptions::default(),
        coupling: Coupling::SemiImplicit,
        local,
    };
    let dt = 1e-3;
    let stepper = RodStepper::new(
        &rod,
        Constraints::clamped_first_edge(rod.dof()),
        vec![0.0; rod.dof()],
        model,
        dt,
    )
    .unwrap();
    let mut state = RodState {
        config: rest.clone(),
        velocity: vec![0.0; rod.dof()],
        time: 0.0,
    };
    let mut report = None;
    for _ in 0..60 {
        let theta0 = omega * (state.time + dt);
        report = Some(stepper.step(&mut state, &[(3, theta0)]).unwrap());
    }
    let forces = report.unwrap().fluid_forces;
    let force: Vec3 = forces.iter().sum();
    let torque: Vec3 = state
        .config
        .nodes()
        .iter()
        .zip(&forces)
        .map(|(x, f)| x.cross(f))
        .sum();

    // The rigid reference: the undeformed helix spun about z (thrust and axial torque do not
    // depend on the phase).
    let filament = Filament::new(nodes.clone(), vec![r0; nodes.len()], vec![r0; nodes.len() - 1]);
    let system =
        HydroSystem::new(&HydroModel::Rss(RssOptions::default()), &[filament], mu, Par::Seq).unwrap();
    let w = Vec3::new(0.0, 0.0, omega);
    let velocities = system.rigid_velocities(&Vec3::zeros(), &w, &Vec3::zeros());
    let densities = system.force_densities(&velocities).unwrap();
    let (rigid_force, rigid_torque) = system.totals(&densities, &Vec3::zeros(), &w);
    println!("thrust: elastic {:.6e} N, rigid {:.6e} N", force.z, rigid_force.z);
    println!(
        "axial torque: elastic {:.6e} N m, rigid {:.6e} N m",
        torque.z, rigid_torque.z
    );
    assert!(rigid_force.z.abs() > 1e-6, "the rigid helix pushes");
    assert!((force.z / rigid_force.z - 1.0).abs() < 5e-3);
    assert!((torque.z / rigid_torque.z - 1.0).abs() < 5e-3);
}
