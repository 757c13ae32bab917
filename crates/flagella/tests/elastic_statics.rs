//! Statics of a clamped discrete elastic rod against beam theory: a small transverse tip
//! force `F` deflects the tip by `F L^3 / (3 EI)`; a large one by the elastica's deflection
//! (shooting on `EI theta'' = Fx sin(theta) - Fy cos(theta)`, `theta(0) = 0`, `theta'(L) = 0`,
//! integrated here independently by RK4); an axial compressive tip force buckles the rod
//! above Euler's `pi^2 EI / (4 L^2)` and not below, the buckled shape again the elastica's.

use flagella::elastic::statics::{solve_static, tip_load, Constraints, StaticOptions};
use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::Vec3;
use std::f64::consts::PI;

const LENGTH: f64 = 0.1;

fn material() -> RodMaterial {
    RodMaterial::new(1.0e6, 0.5, 0.0, 1e-3).unwrap()
}

/// A straight rod along x of length `LENGTH` from the clamp at x = 0 to the tip, with
/// `segments + 1` edges: the first edge, clamped, straddles the clamp (its midpoint, where its
/// frame lives, at x = 0: x_0 = -Delta/2, x_1 = Delta/2) and the tip is at
/// `(segments + 1/2) Delta = LENGTH`. A lateral offset `bump` of shape (x/L)^2 is an initial
/// perturbation.
fn clamped_rod(segments: usize, bump: f64) -> (ElasticRod, RodConfiguration, Constraints) {
    let delta = LENGTH / (segments as f64 + 0.5);
    let straight: Vec<Vec3> = (0..=segments + 1)
        .map(|i| Vec3::new((i as f64 - 0.5) * delta, 0.0, 0.0))
        .collect();
    let rest = RodConfiguration::from_nodes(&straight, Some(Vec3::z()));
    let rod = ElasticRod::new(material(), &rest, 0.0).unwrap();
    let mut q = rest.q.clone();
    for i in 2..=segments + 1 {
        q[4 * i + 1] = bump * (straight[i].x / LENGTH).powi(2);
    }
    let c = rest.moved_to(q);
    let constraints = Constraints::clamped_first_edge(rod.dof());
    (rod, c, constraints)
}

fn tip_under(segments: usize, force: Vec3, bump: f64) -> Vec3 {
    let (rod, mut c, constraints) = clamped_rod(segments, bump);
    let load = tip_load(rod.dof(), &force);
    solve_static(&rod, &mut c, &constraints, &load, &StaticOptions::default()).unwrap();
    c.node(segments + 1)
}

/// The planar elastica of the clamped-free rod with tip force `(fx, fy)`: tip position by
/// shooting on the clamp curvature `c = theta'(0)`, RK4 with `steps` steps; the root is the
/// first sign change of `theta'(L)` when `c` moves from `c0` in steps `dc`.
fn elastica_tip(fx: f64, fy: f64, ei: f64, c0: f64, dc: f64) -> (f64, f64) {
    let steps = 4000;
    let h = LENGTH / steps as f64;
    let integrate = |c: f64| -> (f64, f64, f64) {
        // state (theta, theta', x, y)
        let rhs = |s: [f64; 4]| {
            [
                s[1],
                (fx * s[0].sin() - fy * s[0].cos()) / ei,
                s[0].cos(),
                s[0].sin(),
            ]
        };
        let mut s = [0.0, c, 0.0, 0.0];
        for _ in 0..steps {
            let k1 = rhs(s);
            let k2 = rhs(std::array::from_fn(|i| s[i] + 0.5 * h * k1[i]));
            let k3 = rhs(std::array::from_fn(|i| s[i] + 0.5 * h * k2[i]));
            let k4 = rhs(std::array::from_fn(|i| s[i] + h * k3[i]));
            s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        (s[1], s[2], s[3])
    };
    let (mut a, mut fa) = (c0, integrate(c0).0);
    let mut b = a + dc;
    let mut fb = integrate(b).0;
    while fa * fb > 0.0 {
        (a, fa) = (b, fb);
        b += dc;
        fb = integrate(b).0;
        assert!(b.abs() < 1e4, "no root bracketed");
    }
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let fm = integrate(m).0;
        if fa * fm <= 0.0 {
            b = m;
        } else {
            (a, fa) = (m, fm);
        }
    }
    let (_, x, y) = integrate(0.5 * (a + b));
    (x, y)
}

#[test]
fn a_small_tip_force_deflects_the_tip_by_f_l3_over_3ei() {
    let ei = material().bending_stiffness();
    // Deflection 1e-3 L: geometric nonlinearity O(1e-6).
    let force = 3.0 * ei * 1e-3 * LENGTH / LENGTH.powi(3);
    let exact = force * LENGTH.powi(3) / (3.0 * ei);
    let mut errors = vec![];
    for segments in [10, 20, 40] {
        let tip = tip_under(segments, Vec3::new(0.0, -force, 0.0), 0.0);
        errors.push((-tip.y / exact - 1.0).abs());
    }
    println!("relative errors at 10, 20, 40 segments: {errors:?}");
    assert!(errors[2] < 0.01, "{errors:?}");
    // Second-order convergence in the segment length (the clamp at the first edge's
    // midpoint).
    assert!(
        errors[1] < 0.3 * errors[0] && errors[2] < 0.3 * errors[1],
        "{errors:?}"
    );
}

#[test]
fn a_large_tip_force_follows_the_elastica() {
    let ei = material().bending_stiffness();
    let force = 3.0 * ei / LENGTH.powi(2); // P L^2 / EI = 3: tip turned by about 60 degrees
    let (x, y) = elastica_tip(0.0, -force, ei, 0.0, -2.0);
    assert!(y < -0.5 * LENGTH, "a large deflection: {y}");
    let mut errors = vec![];
    for segments in [20, 40] {
        let tip = tip_under(segments, Vec3::new(0.0, -force, 0.0), 0.0);
        errors.push(((tip.x - x).powi(2) + (tip.y - y).powi(2)).sqrt() / LENGTH);
    }
    println!("tip position errors / L at 20, 40 segments: {errors:?}");
    assert!(errors[1] < 1e-3, "{errors:?}");
    assert!(errors[1] < 0.3 * errors[0], "second order: {errors:?}");
}

#[test]
fn an_axial_tip_force_buckles_the_rod_only_above_the_euler_load() {
    let ei = material().bending_stiffness();
    let critical = PI * PI * ei / (4.0 * LENGTH * LENGTH);
    let segments = 40;
    let bump = 1e-3 * LENGTH;
    let below = tip_under(segments, Vec3::new(-0.95 * critical, 0.0, 0.0), bump);
    assert!(
        below.y.abs() < 1e-9 * LENGTH,
        "straight below the Euler load: {}",
        below.y
    );
    let above = tip_under(segments, Vec3::new(-1.1 * critical, 0.0, 0.0), bump);
    let (x, y) = elastica_tip(-1.1 * critical, 0.0, ei, 1e-3, 1.0);
    println!("buckled tip ({}, {}) vs elastica ({x}, {y})", above.x, above.y);
    assert!(
        above.y > 0.2 * LENGTH,
        "buckled above the Euler load: {}",
        above.y
    );
    assert!(((above.x - x).powi(2) + (above.y - y).powi(2)).sqrt() < 2e-3 * LENGTH);
}
