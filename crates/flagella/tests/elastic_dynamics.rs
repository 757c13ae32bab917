//! Dynamics of a discrete elastic rod in a viscous fluid (backward Euler + Newton): a bent
//! clamped cantilever relaxes in its first mode at the rate
//! `sigma = EI (1.8751 / L)^4 / zeta_perp` of the beam equation `zeta_perp y_t = -EI y_xxxx`
//! with resistive-force drag (`zeta_perp = C_n`, the crate's Gray & Hancock coefficient).
//! Backward Euler multiplies a mode by `1 / (1 + sigma dt)` per step; the rate is read off
//! the tip's decay and that factor inverted, leaving the spatial error, which must shrink
//! under refinement. Inertia (density 1000 kg/m^3) changes nothing at this Reynolds number.

use flagella::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use flagella::elastic::hydro_coupling::Coupling;
use flagella::elastic::statics::{solve_static, tip_load, Constraints, StaticOptions};
use flagella::elastic::{ElasticRod, RodConfiguration, RodMaterial};
use flagella::hydro::{RftCoefficients, RssOptions};
use flagella::Vec3;

const LENGTH: f64 = 0.1;
const RADIUS: f64 = 1e-3;
const VISCOSITY: f64 = 1.0;

fn drag() -> RftDrag {
    RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity: VISCOSITY,
        wavelength: (LENGTH, LENGTH),
    }
}

fn zeta_perp() -> f64 {
    RftCoefficients::GrayHancock
        .coefficients(VISCOSITY, RADIUS, LENGTH, LENGTH)
        .unwrap()
        .1
}

/// Clamp at the first edge's midpoint (x = 0), tip at x = LENGTH (as in elastic_statics.rs).
fn clamped_rod(segments: usize, density: f64) -> (ElasticRod, RodConfiguration) {
    let delta = LENGTH / (segments as f64 + 0.5);
    let straight: Vec<Vec3> = (0..=segments + 1)
        .map(|i| Vec3::new((i as f64 - 0.5) * delta, 0.0, 0.0))
        .collect();
    let rest = RodConfiguration::from_nodes(&straight, Some(Vec3::z()));
    let material = RodMaterial::new(1.0e6, 0.5, density, RADIUS).unwrap();
    (ElasticRod::new(material, &rest, 0.0).unwrap(), rest)
}

/// The first-mode decay rate measured on the tip between `0.5 / sigma` and `1.5 / sigma`,
/// with the backward-Euler amplification inverted when `invert_scheme`.
pub fn relaxation_rate(segments: usize, density: f64, sigma_dt: f64, invert_scheme: bool) -> f64 {
    relaxation_rate_with(RodDrag::Rft(drag()), segments, density, sigma_dt, invert_scheme)
}

/// The static shape of `rod` (from `rest`) under `force` at its free tip.
fn bent_by_tip_force(
    rod: &ElasticRod,
    rest: &RodConfiguration,
    constraints: &Constraints,
    force: Vec3,
) -> RodConfiguration {
    let mut bent = rest.clone();
    let load = tip_load(rod.dof(), &force);
    solve_static(rod, &mut bent, constraints, &load, &StaticOptions::default()).unwrap();
    bent
}

fn relaxation_rate_with(
    model: RodDrag,
    segments: usize,
    density: f64,
    sigma_dt: f64,
    invert_scheme: bool,
) -> f64 {
    let (rod, rest) = clamped_rod(segments, density);
    let ei = rod.material.bending_stiffness();
    let sigma = ei * (1.8751 / LENGTH).powi(4) / zeta_perp();
    let constraints = Constraints::clamped_first_edge(rod.dof());
    let force = Vec3::new(0.0, -3.0 * ei * 1e-3 / LENGTH.powi(2), 0.0);
    let c = bent_by_tip_force(&rod, &rest, &constraints, force);
    let dt = sigma_dt / sigma;
    let stepper = RodStepper::new(&rod, constraints, vec![0.0; rod.dof()], model, dt).unwrap();
    let mut state = RodState {
        config: c,
        velocity: vec![0.0; rod.dof()],
        time: 0.0,
    };
    let tip = segments + 1;
    let steps1 = (0.5 / sigma_dt).round() as usize;
    let steps2 = (1.5 / sigma_dt).round() as usize;
    let mut y1 = 0.0;
    for k in 1..=steps2 {
        stepper.step(&mut state, &[]).unwrap();
        if k == steps1 {
            y1 = state.config.node(tip).y;
        }
    }
    let y2 = state.config.node(tip).y;
    let r = (y1 / y2).ln() / ((steps2 - steps1) as f64 * dt);
    let measured = if invert_scheme {
        ((r * dt).exp() - 1.0) / dt
    } else {
        r
    };
    measured / sigma
}

#[test]
fn a_bent_cantilever_relaxes_at_the_beam_rate() {
    let errors: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| (relaxation_rate(n, 0.0, 0.02, true) - 1.0).abs())
        .collect();
    println!("first-mode rate errors at 10, 20, 40 segments: {errors:?}");
    assert!(errors[2] < 0.01, "{errors:?}");
    assert!(
        errors[1] < 0.3 * errors[0] && errors[2] < 0.3 * errors[1],
        "second order: {errors:?}"
    );
}

#[test]
fn inertia_does_not_change_the_overdamped_relaxation() {
    let overdamped = relaxation_rate(20, 0.0, 0.02, true);
    let inertial = relaxation_rate(20, 1000.0, 0.02, true);
    assert!(
        (inertial / overdamped - 1.0).abs() < 1e-3,
        "{inertial} vs {overdamped}"
    );
}

#[test]
fn backward_euler_is_first_order_in_the_time_step() {
    // Without inverting the scheme's amplification, the rate ln(1 + sigma dt) / dt is first
    // order in dt: halving dt halves the error.
    let exact_space = relaxation_rate(20, 0.0, 0.01, true);
    let e1 = (relaxation_rate(20, 0.0, 0.04, false) / exact_space - 1.0).abs();
    let e2 = (relaxation_rate(20, 0.0, 0.02, false) / exact_space - 1.0).abs();
    println!("time-step errors at sigma dt = 0.04, 0.02: {e1:.3e}, {e2:.3e}");
    assert!((e1 / e2 - 2.0).abs() < 0.1, "{e1} / {e2}");
}

#[test]
fn a_time_step_that_is_not_positive_names_the_key() {
    let (rod, _) = clamped_rod(5, 0.0);
    for dt in [0.0, -1.0, f64::NAN] {
        let err = RodStepper::new(
            &rod,
            Constraints::free(rod.dof()),
            vec![0.0; rod.dof()],
            RodDrag::Rft(drag()),
            dt,
        )
        .unwrap_err();
        assert!(err.to_string().contains("time.dt"), "{err}");
    }
}

#[test]
fn bad_materials_name_their_key() {
    let cases = [
        (0.0, 0.5, 0.0, "youngs_modulus"),
        (-1.0, 0.5, 0.0, "youngs_modulus"),
        (1e6, -1.0, 0.0, "poisson_ratio"),
        (1e6, 0.51, 0.0, "poisson_ratio"),
        (1e6, f64::NAN, 0.0, "poisson_ratio"),
        (1e6, 0.3, -1.0, "density"),
    ];
    for (e, nu, rho, key) in cases {
        let err = RodMaterial::new(e, nu, rho, RADIUS).unwrap_err().to_string();
        assert!(err.contains(&format!("flagellum.elastic.{key}")), "{err}");
    }
    assert!(RodMaterial::new(1e6, 0.5, 0.0, RADIUS).is_ok());
    assert!(RodMaterial::new(1e6, -0.99, 1000.0, RADIUS).is_ok());
}

#[test]
fn rss_relaxation_is_the_same_with_both_couplings_and_converges() {
    let rss = |coupling, segments| {
        let model = RodDrag::Rss {
            options: RssOptions::default(),
            coupling,
            local: drag(),
        };
        relaxation_rate_with(model, segments, 0.0, 0.02, true)
    };
    let semi_10 = rss(Coupling::SemiImplicit, 10);
    let semi = rss(Coupling::SemiImplicit, 20);
    let semi_40 = rss(Coupling::SemiImplicit, 40);
    let lagged = rss(Coupling::Lagged, 20);
    println!(
        "RSS first-mode rate / RFT prediction: semi-implicit {semi_10:.4} (10 seg.), {semi:.4} (20), \
         {semi_40:.4} (40), lagged {lagged:.4} (20)"
    );
    // Both couplings approximate the same continuous-time problem: O(dt) apart.
    assert!((lagged / semi - 1.0).abs() < 0.02, "{lagged} vs {semi}");
    assert!(
        (semi_40 - semi).abs() < 0.6 * (semi - semi_10).abs(),
        "refinement: {semi_10}, {semi}, {semi_40}"
    );
    // The RSS drag differs from RFT's by a logarithmic factor, not more.
    assert!(semi > 0.5 && semi < 2.0, "{semi}");
}

/// Stability at the literature's step: a paper-scale helix (R = 6.36 mm, pitch 31.8 mm,
/// three turns, r = 1.58 mm, E = 3 MPa, 5 mm segments, mu = 1 Pa s) clamped at its first
/// edge, released from a statically deflected shape and stepped with dt = 1e-3 s under RSS
/// drag. The semi-implicit coupling dissipates energy every step; the lagged one does not.
#[test]
fn the_semi_implicit_coupling_is_stable_at_a_millisecond_for_the_paper_helix() {
    let turns = 3.0;
    let (radius, pitch) = (6.36e-3, 31.8e-3);
    let contour = ((2.0 * std::f64::consts::PI * radius).powi(2) + pitch * pitch).sqrt() * turns;
    let segments = (contour / 5e-3).round() as usize;
    let t_max = 2.0 * std::f64::consts::PI * turns;
    let nodes: Vec<Vec3> = (0..=segments)
        .map(|i| {
            let t = t_max * i as f64 / segments as f64;
            Vec3::new(
                radius * t.cos(),
                radius * t.sin(),
                pitch * t / (2.0 * std::f64::consts::PI),
            )
        })
        .collect();
    let rest = RodConfiguration::from_nodes(&nodes, None);
    let material = RodMaterial::new(3.0e6, 0.5, 0.0, 1.58e-3).unwrap();
    let rod = ElasticRod::new(material, &rest, 0.0).unwrap();
    let constraints = Constraints::clamped_first_edge(rod.dof());
    let c = bent_by_tip_force(&rod, &rest, &constraints, Vec3::new(1e-3, 0.0, 0.0));
    let local = RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity: 1.0,
        wavelength: (pitch, contour / turns),
    };
    for coupling in [Coupling::SemiImplicit, Coupling::Lagged] {
        let model = RodDrag::Rss {
            options: RssOptions::default(),
            coupling,
            local,
        };
        let stepper = RodStepper::new(&rod, constraints.clone(), vec![0.0; rod.dof()], model, 1e-3).unwrap();
        let mut state = RodState {
            config: c.clone(),
            velocity: vec![0.0; rod.dof()],
            time: 0.0,
        };
        let mut energy = rod.energy(&state.config);
        let e0 = energy;
        let mut max_ratio = 1.0f64;
        for _ in 0..40 {
            stepper.step(&mut state, &[]).unwrap();
            let e = rod.energy(&state.config);
            if coupling == Coupling::SemiImplicit {
                assert!(
                    e <= energy * (1.0 + 1e-9),
                    "energy grew at t = {}: {e} > {energy}",
                    state.time
                );
            }
            max_ratio = max_ratio.max(e / e0);
            energy = e;
        }
        println!(
            "{coupling:?}: elastic energy after 40 ms = {:.4} of the initial (largest {max_ratio:.6})",
            energy / e0
        );
        match coupling {
            Coupling::SemiImplicit => assert!(energy < e0),
            // Measured: the lagged coupling is unstable at this step (the RSS drag of the
            // helix's fast modes differs from RFT's by more than the factor two the scheme
            // tolerates); docs/elastic.md records the growth.
            Coupling::Lagged => assert!(max_ratio > 2.0, "lagged coupling became stable: {max_ratio}"),
        }
    }
}
