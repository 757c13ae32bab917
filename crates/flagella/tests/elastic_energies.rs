//! Discrete elastic rod energies (Bergou et al. 2008, 2010): the analytical gradient and
//! Hessian are the derivatives of the energy (central finite differences, with the reference
//! frames carried by time-parallel transport as in a time step), and the energies of two
//! exact states: a uniformly twisted straight rod stores `GJ theta^2 / (2 L)`, a uniformly
//! bent arc the discrete `EI kappa_d^2 / (2 l)` per node, converging to `EI kappa^2 L / 2`.

use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::Vec3;
use std::f64::consts::PI;

/// A helical rest shape (a few edges, curved and twisted by its geometry).
fn helix_nodes(n: usize) -> Vec<Vec3> {
    (0..=n)
        .map(|i| {
            let t = 0.45 * i as f64;
            Vec3::new(0.8 * t.cos(), 0.8 * t.sin(), 0.25 * t)
        })
        .collect()
}

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

/// A deformed configuration of the rod: every unknown moved, frames transported.
fn deformed(rest: &RodConfiguration, amplitude: f64) -> RodConfiguration {
    let mut seed = 7u64;
    let q: Vec<f64> = rest.q.iter().map(|v| v + amplitude * lcg(&mut seed)).collect();
    rest.moved_to(q)
}

/// Stiffnesses of the same order (radius comparable to the edges) so that stretching,
/// bending and twisting all weigh in the check.
fn test_rod() -> (ElasticRod, RodConfiguration) {
    let rest = RodConfiguration::from_nodes(&helix_nodes(6), None);
    let material = RodMaterial::new(1.0, 0.3, 0.0, 0.6).unwrap();
    (ElasticRod::new(material, &rest, 0.4).unwrap(), rest)
}

#[test]
fn gradient_is_the_derivative_of_the_energy() {
    let (rod, rest) = test_rod();
    let c = deformed(&rest, 0.2);
    let (e0, grad, _) = rod.energy_gradient_hessian(&c);
    assert!(e0 > 1e-3, "the deformed state stores energy");
    let h = 1e-6;
    let scale = grad.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for k in 0..c.q.len() {
        let mut qp = c.q.clone();
        let mut qm = c.q.clone();
        qp[k] += h;
        qm[k] -= h;
        let fd = (rod.energy(&c.moved_to(qp)) - rod.energy(&c.moved_to(qm))) / (2.0 * h);
        assert!(
            (fd - grad[k]).abs() < 1e-7 * scale,
            "dof {k}: fd {fd} vs analytic {}",
            grad[k]
        );
    }
}

#[test]
fn hessian_is_the_second_derivative_of_the_energy() {
    let (rod, rest) = test_rod();
    let c = deformed(&rest, 0.2);
    let (_, _, hess) = rod.energy_gradient_hessian(&c);
    let n = c.q.len();
    let mut scale = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            scale = scale.max(hess.get(i, j).abs());
        }
    }
    // Second differences of the energy itself (the frames carried from `c`), step h:
    // truncation O(h^2), round-off O(eps E / h^2).
    let h = 1e-4;
    let energy = |di: usize, si: f64, dj: usize, sj: f64| {
        let mut q = c.q.clone();
        q[di] += si * h;
        q[dj] += sj * h;
        rod.energy(&c.moved_to(q))
    };
    for i in 0..n {
        for j in 0..=i {
            let fd = (energy(i, 1.0, j, 1.0) - energy(i, 1.0, j, -1.0) - energy(i, -1.0, j, 1.0)
                + energy(i, -1.0, j, -1.0))
                / (4.0 * h * h);
            let an = hess.get(i, j);
            assert!(
                (fd - an).abs() < 1e-6 * scale,
                "H[{i},{j}]: fd {fd} vs analytic {an}"
            );
            assert!((hess.get(j, i) - an).abs() < 1e-12 * scale, "symmetric");
        }
    }
}

#[test]
fn the_rest_shape_stores_no_energy_and_no_force() {
    let (rod, rest) = test_rod();
    // Without intrinsic twist the rest shape is the natural shape.
    let rod = ElasticRod::new(rod.material, &rest, 0.0).unwrap();
    let (e, g, _) = rod.energy_gradient_hessian(&rest);
    assert!(e.abs() < 1e-28, "{e}");
    assert!(g.iter().all(|v| v.abs() < 1e-14));
}

#[test]
fn a_twisted_straight_rod_stores_gj_theta_squared_over_2l() {
    let n = 10;
    let delta = 0.1;
    let nodes: Vec<Vec3> = (0..=n).map(|i| Vec3::new(0.0, 0.0, i as f64 * delta)).collect();
    let rest = RodConfiguration::from_nodes(&nodes, None);
    let material = RodMaterial::new(2.0e6, 0.5, 0.0, 1e-3).unwrap();
    let rod = ElasticRod::new(material, &rest, 0.0).unwrap();
    let total = 2.7; // rad between the first and last edge
    let mut q = rest.q.clone();
    for j in 0..n {
        q[4 * j + 3] = total * j as f64 / (n - 1) as f64;
    }
    let c = rest.moved_to(q);
    // The twist acts between the midpoints of the first and last edges.
    let length = (n - 1) as f64 * delta;
    let exact = material.twisting_stiffness() * total * total / (2.0 * length);
    let e = rod.energy(&c);
    assert!((e - exact).abs() < 1e-12 * exact, "{e} vs {exact}");
    // GJ = G J with G = E / (2 (1 + nu)) = E / 3 and J = pi r^4 / 2.
    assert!((material.twisting_stiffness() - 2.0e6 / 3.0 * PI * 1e-12 / 2.0).abs() < 1e-20);
}

#[test]
fn a_uniformly_bent_arc_stores_the_bending_energy() {
    let material = RodMaterial::new(1.0e6, 0.5, 0.0, 1e-3).unwrap();
    let ei = material.bending_stiffness();
    let length = 0.2;
    let kappa = 10.0; // 1/m: the arc turns by 2 rad
    let mut previous_error = f64::INFINITY;
    for n in [10usize, 20, 40, 80] {
        let straight: Vec<Vec3> = (0..=n)
            .map(|i| Vec3::new(i as f64 * length / n as f64, 0.0, 0.0))
            .collect();
        let rest = RodConfiguration::from_nodes(&straight, Some(Vec3::y()));
        let rod = ElasticRod::new(material, &rest, 0.0).unwrap();
        let alpha = kappa * length / n as f64; // turning angle per node
        let rho = 1.0 / kappa;
        let arc: Vec<Vec3> = (0..=n)
            .map(|i| {
                Vec3::new(
                    rho * (i as f64 * alpha).sin(),
                    rho * (1.0 - (i as f64 * alpha).cos()),
                    0.0,
                )
            })
            .collect();
        let mut q = rest.q.clone();
        for (i, x) in arc.iter().enumerate() {
            q[4 * i..4 * i + 3].copy_from_slice(x.as_slice());
        }
        let c = rest.moved_to(q);
        let e = rod.energy(&c);
        // Exact discrete value: |kb| = 2 tan(alpha / 2) at each of the n - 1 interior nodes,
        // Voronoi length = rest edge length, plus the stretching of chords 2 rho sin(a/2).
        let rest_edge = length / n as f64;
        let chord = 2.0 * rho * (alpha / 2.0).sin();
        let discrete_bend = (n - 1) as f64 * ei * (2.0 * (alpha / 2.0).tan()).powi(2) / (2.0 * rest_edge);
        let stretch =
            n as f64 * 0.5 * material.stretching_stiffness() * rest_edge * (chord / rest_edge - 1.0).powi(2);
        assert!(
            (e - discrete_bend - stretch).abs() < 1e-10 * e,
            "n = {n}: {e} vs {}",
            discrete_bend + stretch
        );
        // Against the continuum EI kappa^2 l / 2 over the bent length (n - 1) edges: second
        // order in the turning angle.
        let continuum = ei * kappa * kappa * (n - 1) as f64 * rest_edge / 2.0;
        let error = (discrete_bend / continuum - 1.0).abs();
        assert!(error < 0.25 * alpha * alpha, "n = {n}: error {error}");
        assert!(error < previous_error / 3.5, "second-order convergence");
        previous_error = error;
    }
}
