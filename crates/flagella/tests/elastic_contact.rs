//! Rod-rod contact in the implicit elastic step (`RodSystem` with a `ContactModel`): two
//! crossed rods of `E = 1 MPa`, `r = 1 mm`, `L = 0.1 m`, 11 segments (the crossing at the
//! midpoints of their middle edges, so one edge pair carries the contact).
//!
//! * Pressed together by opposite loads `F`: at rest the contact force on each rod is the
//!   load (equilibrium of a rod whose other forces are internal), and the gap is the root of
//!   the penalty's force law `f(g) = F`, `g ~ -F / k` for `F >> k w`.
//! * Dropped onto a held rod: never passes through at any step the scheme accepts; without
//!   contact it does.
//! * No fluid, no loads, a rod thrown at another: the total energy (elastic + contact +
//!   kinetic) never increases (backward Euler only dissipates) while the rod bounces back.

use flagella::elastic::contact::assembly::{contact_terms, min_gap_between};
use flagella::elastic::contact::ContactModel;
use flagella::elastic::dynamics::{RftDrag, RodDrag, RodState, RodStepper};
use flagella::elastic::statics::Constraints;
use flagella::elastic::system::RodSystem;
use flagella::elastic::{ElasticRod, RodMaterial};
use flagella::hydro::RftCoefficients;
use flagella::Vec3;

use crate::common::elastic::straight_rod;

const LENGTH: f64 = 0.1;
const RADIUS: f64 = 1e-3;
const SEGMENTS: usize = 11;
const YOUNG: f64 = 1.0e6;

/// A straight rod through `centre` along `axis`.
fn rod(centre: Vec3, axis: Vec3, density: f64) -> (ElasticRod, RodState) {
    let material = RodMaterial::new(YOUNG, 0.5, density, RADIUS).unwrap();
    let director = Vec3::new(0.0, 0.0, 1.0).cross(&axis);
    straight_rod(centre, axis, LENGTH, SEGMENTS, director, material)
}

fn drag(viscosity: f64) -> RodDrag {
    RodDrag::Rft(RftDrag {
        coefficients: RftCoefficients::GrayHancock,
        viscosity,
        wavelength: (LENGTH, LENGTH),
    })
}

/// A load `force` spread evenly over the nodes of `rod`.
fn spread(rod: &ElasticRod, force: Vec3) -> Vec<f64> {
    let mut f = vec![0.0; rod.dof()];
    for i in 0..=SEGMENTS {
        for c in 0..3 {
            f[4 * i + c] = force[c] / (SEGMENTS + 1) as f64;
        }
    }
    f
}

fn centre_height(state: &RodState) -> f64 {
    let n = state.config.nodes();
    0.5 * (n[SEGMENTS / 2].z + n[SEGMENTS / 2 + 1].z)
}

#[test]
fn rods_pressed_together_stop_at_contact_carrying_the_load() {
    // k = E r (the default), w = r / 1000: F / (k w) = 10, the quadratic branch.
    let model = ContactModel::new(YOUNG * RADIUS, 1e-3 * RADIUS).unwrap();
    let force = 1e-2;
    let (rod_a, state_a) = rod(Vec3::zeros(), Vec3::x(), 1000.0);
    // Touching at the start, so the load goes through the contact from the first step.
    let (rod_b, state_b) = rod(Vec3::new(0.0, 0.0, 2.0 * RADIUS), Vec3::y(), 1000.0);
    let dt = 0.01;
    // The nodes move only along z: a point contact of two free crossed rods is otherwise an
    // unstable balance (one rod slides and tips off the other).
    let vertical = |rod: &ElasticRod| Constraints {
        fixed: (0..rod.dof()).map(|k| k % 4 < 2).collect(),
    };
    let steppers = vec![
        RodStepper::new(
            &rod_a,
            vertical(&rod_a),
            spread(&rod_a, force * Vec3::z()),
            drag(1.0),
            dt,
        )
        .unwrap(),
        RodStepper::new(
            &rod_b,
            vertical(&rod_b),
            spread(&rod_b, -force * Vec3::z()),
            drag(1.0),
            dt,
        )
        .unwrap(),
    ];
    let system = RodSystem {
        steppers,
        rss: None,
        contact: Some(model),
        head: None,
    };
    let mut states = vec![state_a, state_b];
    for _ in 0..1000 {
        system.step(&mut states, &[vec![], vec![]]).unwrap();
    }
    let q: Vec<Vec<f64>> = states.iter().map(|s| s.config.q.clone()).collect();
    let terms = contact_terms(&model, &[&rod_a, &rod_b], &q, &[0, rod_a.dof()], None);
    let on_b: Vec3 = (0..=SEGMENTS).fold(Vec3::zeros(), |sum, i| {
        sum - Vec3::new(
            terms.gradient[1][4 * i],
            terms.gradient[1][4 * i + 1],
            terms.gradient[1][4 * i + 2],
        )
    });
    let gap = terms.min_gap.unwrap();
    let expected = model.gap_of_force(force, RADIUS);
    println!(
        "contact force on the upper rod {on_b:?} N (load {force} N), gap {gap:.6e} m, force law root {expected:.6e} m, -F/k = {:.3e} m",
        -force / model.stiffness
    );
    assert!((on_b.z - force).abs() < 1e-8 * force, "{on_b:?}");
    assert!(on_b.xy().norm() < 1e-8 * force, "{on_b:?}");
    // One pair carries the load: its gap is the force law's root (the Newton tolerance 1e-10
    // of the edge, 1e-3 of F/k here).
    assert!(
        (gap - expected).abs() < 1e-3 * force / model.stiffness,
        "{gap} {expected}"
    );
    assert!(
        (gap + force / model.stiffness).abs() < 0.1 * force / model.stiffness,
        "{gap}"
    );
    assert_eq!(min_gap_between(&[&rod_a, &rod_b], &[&q[0], &q[1]]), Some(gap));
}

/// Drops a rod from 5 mm above a held one under its weight `force` with step `dt`: the
/// smallest gap over the run (or the error the step is refused with) and the final height.
fn drop_onto(dt: f64, contact: Option<ContactModel>) -> flagella::Result<(f64, f64)> {
    let force = 1e-2;
    let (rod_a, state_a) = rod(Vec3::zeros(), Vec3::x(), 1000.0);
    let (rod_b, state_b) = rod(Vec3::new(0.0, 0.0, 2.0 * RADIUS + 5e-3), Vec3::y(), 1000.0);
    let held = Constraints {
        fixed: vec![true; rod_a.dof()],
    };
    let steppers = vec![
        RodStepper::new(&rod_a, held, vec![0.0; rod_a.dof()], drag(1.0), dt)?,
        RodStepper::new(
            &rod_b,
            Constraints::free(rod_b.dof()),
            spread(&rod_b, -force * Vec3::z()),
            drag(1.0),
            dt,
        )?,
    ];
    let system = RodSystem {
        steppers,
        rss: None,
        contact,
        head: None,
    };
    let mut states = vec![state_a, state_b];
    let steps = ((1.0 / dt).ceil() as usize).max(10);
    let mut smallest = f64::INFINITY;
    for _ in 0..steps {
        system.step(&mut states, &[vec![], vec![]])?;
        let q: Vec<&[f64]> = states.iter().map(|s| s.config.q.as_slice()).collect();
        smallest = smallest.min(min_gap_between(&[&rod_a, &rod_b], &q).unwrap());
    }
    Ok((smallest, centre_height(&states[1])))
}

#[test]
fn a_dropped_rod_never_passes_through_at_any_accepted_step() {
    let model = ContactModel::new(YOUNG * RADIUS, 1e-2 * RADIUS).unwrap();
    let overlap = 1e-2 / model.stiffness;
    let mut accepted = 0;
    for dt in [1e-3, 1e-2, 1e-1, 1.0, 10.0] {
        match drop_onto(dt, Some(model)) {
            Ok((smallest, height)) => {
                println!("dt {dt:e} s: smallest gap {smallest:.4e} m, final height {height:.4e} m");
                assert!(smallest > -2.0 * overlap, "dt {dt}: {smallest}");
                assert!(height > 0.0, "dt {dt}: {height}");
                accepted += 1;
            }
            Err(e) => {
                println!("dt {dt:e} s refused: {e}");
                assert!(e.to_string().contains("time.dt"), "{e}");
            }
        }
    }
    assert!(accepted >= 3, "{accepted}");
    // Without contact the same drop goes through the lower rod.
    let (smallest, height) = drop_onto(1e-2, None).unwrap();
    assert!(
        smallest < -RADIUS && height < -2.0 * RADIUS,
        "{smallest} {height}"
    );
}

#[test]
fn without_fluid_the_energy_never_increases_through_a_contact() {
    let model = ContactModel::new(YOUNG * RADIUS, 1e-2 * RADIUS).unwrap();
    let (rod_a, state_a) = rod(Vec3::zeros(), Vec3::x(), 1000.0);
    let (rod_b, mut state_b) = rod(Vec3::new(0.0, 0.0, 2.0 * RADIUS + 1e-3), Vec3::y(), 1000.0);
    let speed = 0.1;
    for i in 0..=SEGMENTS {
        state_b.velocity[4 * i + 2] = -speed;
    }
    let dt = 1e-4;
    let steppers = vec![
        RodStepper::new(
            &rod_a,
            Constraints::free(rod_a.dof()),
            vec![0.0; rod_a.dof()],
            drag(0.0),
            dt,
        )
        .unwrap(),
        RodStepper::new(
            &rod_b,
            Constraints::free(rod_b.dof()),
            vec![0.0; rod_b.dof()],
            drag(0.0),
            dt,
        )
        .unwrap(),
    ];
    let kinetic = |s: &RodStepper, state: &RodState| -> f64 {
        s.mass()
            .iter()
            .zip(&state.velocity)
            .map(|(m, v)| 0.5 * m * v * v)
            .sum()
    };
    let system = RodSystem {
        steppers,
        rss: None,
        contact: Some(model),
        head: None,
    };
    let mut states = vec![state_a, state_b];
    let total = |states: &[RodState], contact: f64| -> f64 {
        contact
            + [&rod_a, &rod_b]
                .iter()
                .zip(states)
                .zip(&system.steppers)
                .map(|((rod, st), s)| rod.energy(&st.config) + kinetic(s, st))
                .sum::<f64>()
    };
    let initial = total(&states, 0.0);
    let mut last = initial;
    let mut peak_contact = 0.0f64;
    for n in 0..300 {
        let report = system.step(&mut states, &[vec![], vec![]]).unwrap();
        let now = total(&states, report.contact_energy);
        assert!(now <= last * (1.0 + 1e-12), "step {n}: {now} > {last}");
        peak_contact = peak_contact.max(report.contact_energy);
        last = now;
    }
    let momentum: f64 = system
        .steppers
        .iter()
        .zip(&states)
        .map(|(s, st)| {
            (0..=SEGMENTS)
                .map(|i| s.mass()[4 * i + 2] * st.velocity[4 * i + 2])
                .sum::<f64>()
        })
        .sum();
    let initial_momentum = -speed * system.steppers[1].mass().iter().step_by(4).sum::<f64>();
    println!(
        "initial energy {initial:.4e} J, final {last:.4e} J, peak contact energy {peak_contact:.4e} J, \
         vertical momentum {momentum:.6e} (initial {initial_momentum:.6e}) kg m/s"
    );
    // The contact happened, its forces are equal and opposite (momentum kept to the Newton
    // tolerance) and it dissipated (backward Euler).
    assert!(peak_contact > 1e-2 * initial, "{peak_contact} {initial}");
    assert!(
        (momentum - initial_momentum).abs() < 1e-8 * initial_momentum.abs(),
        "{momentum}"
    );
    assert!(last < initial, "{last}");
}

/// Two straight elastic rods (`shape = "rod"`, `E = 1 MPa`, `r = 1.58 mm`, 0.1 m) on the
/// clamped head, 6 mm apart (`helix_radius` 2 mm: the bundling diameter 4 mm), bent towards each other by tip forces that would cross them
/// (13.6 mm of free deflection each), RFT drag, 10 s; `contact` is the `[contact]` table.
fn pushed_pair(contact: &str) -> String {
    let rod = |x: f64, f: f64| {
        format!(
            "[[flagellum]]\nposition = [{x}, 0.0, 0.0215]\nomega = 0.0\nshape = \"rod\"\nlength = 0.1\nhelix_radius = 0.002\n\
             [flagellum.elastic]\nyoungs_modulus = 1e6\ndensity = 1000.0\ntip_force = [{f}, 0.0, 0.0]\n"
        )
    };
    format!(
        "setup = \"clamped\"\nmodel = \"rft-gray-hancock\"\n[time]\ndt = 0.1\nduration = 10.0\nvtk_every = 0\n\
         {contact}\n{}{}",
        rod(0.003, -2e-4),
        rod(-0.003, 2e-4)
    )
}

fn run(source: &str) -> flagella::Result<flagella::dynamics::simulation::SimulationRun> {
    let problem = flagella::config::RunConfig::from_toml(source)?.build()?;
    problem.simulation().run(&mut |_, _| {})
}

#[test]
fn a_run_with_contact_keeps_the_rods_apart_and_reports_gap_and_tips() {
    let radius = 1.58e-3;
    let with = run(&pushed_pair("[contact]\nenabled = true")).unwrap();
    let table = with.timeseries();
    let column = |name: &str| {
        let k = table
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{name}"));
        table.rows.iter().map(move |r| r[k])
    };
    let smallest = column("min_gap_m").fold(f64::INFINITY, f64::min);
    let summary = with.summary_json();
    println!(
        "with contact: smallest gap {smallest:.4e} m, summary {}",
        summary["min_gap_m"]
    );
    assert!(
        smallest > -0.05 * radius && smallest < 0.05 * radius,
        "{smallest}"
    );
    assert_eq!(summary["min_gap_m"].as_f64(), Some(smallest));
    assert_eq!(summary["bundled"].as_bool(), Some(true));
    // tip_separation_m is the distance of the tip columns.
    let last = table.rows.last().unwrap();
    let at = |name: &str| last[table.header.iter().position(|h| h == name).unwrap()];
    let d = ((at("tip1_x_m") - at("tip2_x_m")).powi(2)
        + (at("tip1_y_m") - at("tip2_y_m")).powi(2)
        + (at("tip1_z_m") - at("tip2_z_m")).powi(2))
    .sqrt();
    assert!((at("tip_separation_m") - d).abs() <= 1e-15, "{d}");
    assert!(d > 2.0 * radius * 0.95, "{d}");
    // The same run without contact: the rods pass through each other.
    let without = run(&pushed_pair("")).unwrap();
    let gap = without.summary_json()["min_gap_m"].as_f64().unwrap();
    println!("without contact: smallest gap {gap:.4e} m");
    assert!(gap < -radius, "{gap}");
}

#[test]
fn bad_contact_input_names_the_key_and_the_range() {
    let expect = |contact: &str, field: &str, words: &str| {
        let e = run(&pushed_pair(contact)).map(|_| ()).expect_err(contact);
        assert_eq!(e.field(), Some(field), "{e}");
        assert!(e.to_string().contains(words), "{e}");
    };
    expect(
        "[contact]\nenabled = true\nstiffness = 0.0",
        "contact.stiffness",
        "> 0",
    );
    expect(
        "[contact]\nenabled = true\nstiffness = -1.0",
        "contact.stiffness",
        "> 0",
    );
    expect(
        "[contact]\nenabled = true\nwidth = 0.0",
        "contact.width",
        "(0, 1.5800e-3]",
    );
    expect(
        "[contact]\nenabled = true\nwidth = 0.002",
        "contact.width",
        "(0, 1.5800e-3]",
    );
    let rigid = "setup = \"clamped\"\n[time]\ndt = 0.01\nduration = 0.02\n[contact]\nenabled = true";
    let e = run(rigid).map(|_| ()).expect_err("rigid");
    assert_eq!(e.field(), Some("contact.enabled"), "{e}");
    assert!(run(&pushed_pair("[contact]\nenabled = true\nstiffnes = 1.0")).is_err());
}

/// `examples/{name}` with its duration replaced by `duration` (s).
fn example(name: &str, duration: f64) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .map(|l| {
            if l.starts_with("duration = ") {
                format!("duration = {duration}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_bundling_and_flexible_robot_examples_run_shortened() {
    // The full runs are recorded in docs/elastic.md ("Bundling"); here their first steps.
    for (name, duration, radius) in [
        ("bundling.toml", 0.5, 1e-3),
        ("bundling_counter.toml", 0.5, 1e-3),
        ("flexible_robot.toml", 0.02, 1.58e-3),
    ] {
        let out = run(&example(name, duration)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let summary = out.summary_json();
        let gap = summary["min_gap_m"].as_f64().unwrap();
        println!(
            "{name}, {duration} s: min_gap_m {gap:.4e}, bundled {}",
            summary["bundled"]
        );
        assert!(gap >= -0.05 * radius, "{name}: {gap}");
        assert!(summary["bundled"].is_boolean(), "{name}");
    }
}
