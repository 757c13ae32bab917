//! Rod-head contact in the implicit elastic step (`RodSystem` with a `HeadObstacle`): a
//! straight rod (`E = 1 MPa`, `r = 1 mm`, `L = 20 mm`, 10 segments) pressed onto the paper's
//! cylindrical head (radius 25 mm, height 43 mm) by a load `F` spread evenly over its nodes,
//! once onto the flat bottom face and once onto the curved side, the head offset from the lab
//! origin.
//!
//! At rest every node carries its share `F / (N + 1)` (the rod's other forces are internal and
//! the nodes are equally loaded), so each node's gap is the root of the penalty's force law
//! `f(g) = F / (N + 1)`, the head's reaction is `-F` in total, and its torque about the lab
//! origin is that of the load at the rod's centroid. Without contact the rod passes into the
//! head.

use flagella::body::head::HeadShape;
use flagella::elastic::contact::head::HeadObstacle;
use flagella::elastic::contact::ContactModel;
use flagella::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use flagella::elastic::statics::Constraints;
use flagella::elastic::system::{RodSystem, SystemReport};
use flagella::elastic::{ElasticRod, RodMaterial};
use flagella::hydro::RftCoefficients;
use flagella::Vec3;
use nalgebra::UnitQuaternion;

use crate::common::elastic::straight_rod;

const LENGTH: f64 = 0.02;
const RADIUS: f64 = 1e-3;
const SEGMENTS: usize = 10;
const YOUNG: f64 = 1.0e6;
const HEAD_RADIUS: f64 = 0.025;
const HEAD_HEIGHT: f64 = 0.043;

fn head() -> HeadObstacle {
    HeadObstacle {
        shape: HeadShape::Cylinder {
            radius: HEAD_RADIUS,
            height: HEAD_HEIGHT,
        },
        rotation: UnitQuaternion::identity(),
        // The body-frame point at the lab origin: the head sits off the origin.
        origin: Vec3::new(0.003, -0.002, 0.001),
    }
}

/// A straight rod through the lab point `centre` along `axis`, its reference director
/// `director`.
fn rod(centre: Vec3, axis: Vec3, director: Vec3) -> (ElasticRod, RodState) {
    let material = RodMaterial::new(YOUNG, 0.5, 1000.0, RADIUS).unwrap();
    straight_rod(centre, axis, LENGTH, SEGMENTS, director, material)
}

/// Presses the rod through `centre` along `axis` onto the head with the total load `force`,
/// its nodes free only along the load (component `free`); returns the rod, its final state
/// and the last step's report.
fn press(
    centre_body: Vec3,
    axis: Vec3,
    director: Vec3,
    force: Vec3,
    free: usize,
    contact: bool,
) -> (ElasticRod, RodState, SystemReport) {
    let head = head();
    let centre = centre_body - head.origin;
    let (rod, state) = rod(centre, axis, director);
    let mut load = vec![0.0; rod.dof()];
    for i in 0..=SEGMENTS {
        for c in 0..3 {
            load[4 * i + c] = force[c] / (SEGMENTS + 1) as f64;
        }
    }
    let drag = RodDrag::Rft(RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity: 1.0,
        wavelength: (LENGTH, LENGTH),
    });
    let constraints = Constraints {
        fixed: (0..rod.dof()).map(|k| k % 4 < 3 && k % 4 != free).collect(),
    };
    let stepper = RodStepper::new(&rod, constraints, load, drag, 0.01).unwrap();
    // k = E r (the default), w = r / 100 (the default): F / (N + 1) = 0.1 k w below, the
    // exponential tail of the force law.
    let model = ContactModel::new(YOUNG * RADIUS, 1e-2 * RADIUS).unwrap();
    let system = RodSystem {
        steppers: vec![stepper],
        rss: None,
        contact: contact.then_some(model),
        head: contact.then_some(head),
    };
    let mut states = vec![state];
    let mut report = None;
    for _ in 0..300 {
        report = Some(system.step(&mut states, &[vec![]]).unwrap());
    }
    let state = states.pop().unwrap();
    (rod, state, report.unwrap())
}

fn check_pressed(
    rod: &ElasticRod,
    state: &RodState,
    report: &SystemReport,
    force: Vec3,
    gap_of: impl Fn(&Vec3) -> f64,
) {
    let model = ContactModel::new(YOUNG * RADIUS, 1e-2 * RADIUS).unwrap();
    let share = force.norm() / (SEGMENTS + 1) as f64;
    let expected = model.gap_of_force(share, RADIUS);
    for (i, x) in state.config.nodes().iter().enumerate() {
        let gap = gap_of(x) - rod.material.radius;
        // The Newton tolerance (1e-10 of the edge) over the penalty's stiffness at the gap.
        assert!(
            (gap - expected).abs() < 1e-6 * model.width,
            "node {i}: gap {gap:e}, force law root {expected:e}"
        );
    }
    let (on_head, torque) = report.head_contact[0];
    let centroid = state.config.nodes().iter().sum::<Vec3>() / (SEGMENTS + 1) as f64;
    println!(
        "head reaction {on_head:?} N for the load {force:?} N; node gap {expected:.6e} m ({:.3} w)",
        expected / model.width
    );
    assert!(
        (on_head - force).norm() < 1e-8 * force.norm(),
        "{on_head:?} vs {force:?}"
    );
    let expected_torque = centroid.cross(&force);
    assert!((torque - expected_torque).norm() < 1e-8 * force.norm() * centroid.norm());
    assert_eq!(
        report
            .min_head_gap
            .map(|g| (g - expected).abs() < 1e-6 * model.width),
        Some(true)
    );
}

#[test]
fn a_rod_pressed_onto_the_heads_face_stops_there_carrying_the_load() {
    let force = Vec3::new(0.0, 0.0, -1.1e-2);
    // Parallel to the bottom face (z_B = h/2, fluid below it at larger z_B), just touching.
    let centre = Vec3::new(0.004, 0.002, 0.5 * HEAD_HEIGHT + RADIUS);
    let (rod, state, report) = press(centre, Vec3::x(), Vec3::y(), force, 2, true);
    let origin = head().origin;
    check_pressed(&rod, &state, &report, force, |x| {
        x.z + origin.z - 0.5 * HEAD_HEIGHT
    });
    // Without contact the same load drives the rod into the head.
    let (_, state, _) = press(centre, Vec3::x(), Vec3::y(), force, 2, false);
    let deepest = state
        .config
        .nodes()
        .iter()
        .map(|x| x.z + origin.z)
        .fold(f64::INFINITY, f64::min);
    assert!(deepest < 0.5 * HEAD_HEIGHT - RADIUS, "{deepest}");
}

#[test]
fn a_rod_pressed_onto_the_heads_side_stops_there_carrying_the_load() {
    let force = Vec3::new(-1.1e-2, 0.0, 0.0);
    // Along the axis, beside the side at y_B = 0 (the height 43 mm holds its 20 mm).
    let centre = Vec3::new(HEAD_RADIUS + RADIUS, 0.0, 0.0);
    let (rod, state, report) = press(centre, Vec3::z(), Vec3::x(), force, 0, true);
    let origin = head().origin;
    check_pressed(&rod, &state, &report, force, |x| {
        (x + origin).xy().norm() - HEAD_RADIUS
    });
}
