//! The head as a surface in the flagella's Stokes solve and a tank wall in run configs
//! (`[head] hydrodynamics = "surface"`, `[wall]`; docs/bodies.md section 8): the drag model
//! is unchanged; the surface head's loads are those of the scene solve itself and differ
//! from the drag model's by the head's shielding (bounded); the free surface-head swimmer is
//! force- and torque-free; the no-slip condition holds on the wall with the robot present;
//! bad keys are refused by name.

use flagella::config::{ControlConfig, RunConfig, Setup};
use flagella::dynamics::loads::{LoadProvider, LoadRequest};
use flagella::dynamics::simulation::SimulationRun;
use flagella::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use flagella::hydro::wall::Wall;
use flagella::hydro::RssOptions;
use flagella::Vec3;
use std::f64::consts::PI;

/// The paper robot with the head a surface of `resolution` (coarse: fast tests).
fn surface(extra: &str, resolution: usize) -> String {
    format!("[head]\nhydrodynamics = \"surface\"\nresolution = {resolution}\n{extra}")
}

fn field_of(source: &str) -> String {
    let e = RunConfig::from_toml(source)
        .and_then(|c| c.build().map(|_| ()))
        .unwrap_err();
    e.field().unwrap_or("").to_string()
}

#[test]
fn the_drag_model_is_the_default_and_unchanged() {
    let run = |source: &str| {
        let sim = RunConfig::from_toml(source)
            .unwrap()
            .build()
            .unwrap()
            .simulation();
        match sim.with_time(0.2, 0.01).run(&mut |_, _| {}).unwrap() {
            SimulationRun::Pivot { run, summary } => (
                run.samples
                    .iter()
                    .map(|s| (s.beta, s.torque_y))
                    .collect::<Vec<_>>(),
                {
                    // Everything but the wall-clock timings.
                    let mut value = serde_json::to_value(&summary).unwrap();
                    value.as_object_mut().unwrap().remove("timing_s");
                    value.to_string()
                },
            ),
            _ => unreachable!(),
        }
    };
    let default = run("");
    let explicit = run("[head]\nhydrodynamics = \"drag\"\n");
    assert_eq!(default, explicit);
    // No head-surface key appears in the drag model's summary.
    assert!(!default.1.contains("mean_head_force_z_N"));
}

#[test]
fn the_surface_head_loads_are_the_scene_solve_and_the_head_shields_the_flagella() {
    let config = RunConfig::from_toml(&surface("", 4)).unwrap();
    let problem = config.build().unwrap();
    let sim = problem.simulation();
    let Setup::Pivot(setup) = &sim.setup else {
        unreachable!()
    };
    let model = sim.pivot_model(setup);
    let request = LoadRequest {
        resistance: true,
        ..model.load_request()
    };
    let phase = problem.robot.initial_phases();
    let response = sim.direct_loads(request).response(&phase).unwrap();
    let head = response.head.as_ref().expect("a head surface response");

    // Independently: the same scene solved by hand, flagellum 1 spinning alone at unit rate.
    let filaments = problem.robot.flagella_at(&phase, problem.segment_length).unwrap();
    let options = RssOptions::default();
    let body = problem.robot.head.surface_body();
    let scene = Scene::new(&filaments, std::slice::from_ref(&body), None, &options).unwrap();
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap();
    let spin = problem.robot.flagella[0].spin_axis();
    let origin = problem.robot.flagella[0].position;
    let set = SceneVelocities {
        filaments: vec![
            filaments[0]
                .nodes
                .iter()
                .map(|x| spin.cross(&(x - origin)))
                .collect(),
            vec![Vec3::zeros(); filaments[1].node_count()],
        ],
        bodies: vec![vec![Vec3::zeros(); system.scene().body_cells()]],
    };
    let forces = system.solve(&[set]).unwrap();
    let (total, _) = system.totals(&forces[0], &Vec3::zeros(), &spin);
    let ours = response.force[0][0] + response.force[1][0] + head.force[0];
    assert!(
        (ours + total).norm() < 1e-9 * total.norm(),
        "{ours} vs {}",
        -total
    );
    // The head's and the whole robot's resistance: reciprocal to the discretisation's
    // accuracy (scaled symmetric blocks within 1 %, docs/bodies.md section 4).
    let k = head.resistance + response.resistance.unwrap();
    let rel = (k[(0, 4)] - k[(4, 0)]).abs() / (k[(0, 0)] * k[(4, 4)]).sqrt();
    assert!(rel < 1e-2, "K not reciprocal: {rel}");

    // Against the drag model: period averages over 8 phases of the counter-rotating pair.
    let omega = problem.spin.omega(0.0);
    let drag_sim = RunConfig::from_toml("").unwrap().build().unwrap().simulation();
    let mut drag_loads = drag_sim.direct_loads(model.load_request());
    let drag = model.period_average(&mut drag_loads, &omega, 8).unwrap();
    let mut loads = sim.direct_loads(model.load_request());
    let with_head = model.period_average(&mut loads, &omega, 8).unwrap();
    // The head shields the flagella: the turnover torque falls (by about a fifth, the
    // flow the helices pump along their axes is stopped at the head's face), but stays of
    // the same sign and size.
    let ratio = with_head.torque_y / drag.torque_y;
    assert!((0.6..0.95).contains(&ratio), "torque ratio {ratio}");
    // The head's predicted pitching damping about the COG is far below the fitted
    // C_r = 2.3 (head C_r about 0.3 of 8 pi mu h^3, docs/bodies.md section 5).
    let h = 0.043f64;
    let c_r = with_head.damping / (8.0 * PI * h.powi(3));
    assert!((0.15..0.45).contains(&c_r), "predicted C_r {c_r}");
    // The flow the pair drives pushes on the head: the head's own axial load is a fraction
    // of the flagella's thrust, opposing it.
    let flagella: f64 = with_head.thrust.iter().sum();
    assert!(with_head.head_thrust * flagella <= 0.0 || with_head.head_thrust.abs() < 0.5 * flagella.abs());
}

#[test]
fn a_free_surface_head_swimmer_is_force_and_torque_free() {
    let source = surface("com_offset = 0.0\n[spin]\nomega = [-20.94, -20.94]\n", 4);
    let source =
        format!("setup = \"free\"\ncoupling = \"coupled\"\n[time]\nintegrator = \"overdamped\"\n{source}");
    let problem = RunConfig::from_toml(&source).unwrap().build().unwrap();
    let sim = problem.simulation();
    let Setup::Free(setup) = &sim.setup else {
        unreachable!()
    };
    let model = sim.free_model(setup);
    let phase = [0.3, 1.1];
    let mut loads = sim.direct_loads(model.load_request());
    let response = loads.response(&phase).unwrap();
    let omega = problem.spin.omega(0.0);
    let nu = model
        .overdamped_velocity(&response, &omega, &nalgebra::UnitQuaternion::identity())
        .unwrap();
    let (v, w) = (Vec3::new(nu[0], nu[1], nu[2]), Vec3::new(nu[3], nu[4], nu[5]));
    assert!(v.norm() > 1e-4, "the swimmer should move: {v}");
    // Spin plus the rigid motion nu, in one scene solve: every part's load, and their sum.
    let filaments = problem.robot.flagella_at(&phase, problem.segment_length).unwrap();
    let options = RssOptions::default();
    let body = problem.robot.head.surface_body();
    let scene = Scene::new(&filaments, std::slice::from_ref(&body), None, &options).unwrap();
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap();
    let mut set = system.rigid_velocities(&v, &w, &Vec3::zeros());
    for (i, f) in filaments.iter().enumerate() {
        let fl = &problem.robot.flagella[i];
        let spin = omega[i] * fl.spin_axis();
        for (u, x) in set.filaments[i].iter_mut().zip(&f.nodes) {
            *u += spin.cross(&(x - fl.position));
        }
    }
    let forces = system.solve(&[set]).unwrap();
    let (f_head, t_head) = system.body_totals(0, &forces[0], &Vec3::zeros());
    let (f_total, t_total) = system.totals(&forces[0], &Vec3::zeros(), &w);
    assert!(f_head.norm() > 1e-4 && t_head.norm() > 1e-7, "{f_head} {t_head}");
    assert!(
        f_total.norm() < 1e-9 * f_head.norm(),
        "net force {f_total} vs head {f_head}"
    );
    assert!(
        t_total.norm() < 1e-9 * t_head.norm(),
        "net torque {t_total} vs head {t_head}"
    );
}

#[test]
fn a_short_pivot_run_near_a_wall_steps_and_the_wall_changes_the_torque() {
    let base = "[time]\nduration = 0.05\ndt = 0.01\nintegrator = \"overdamped\"\nvtk_every = 0\n";
    let wall = "[wall]\npoint = [0.0, 0.0, 0.15]\nnormal = [0.0, 0.0, -1.0]\n";
    let mean_torque = |source: &str| {
        let sim = RunConfig::from_toml(source)
            .unwrap()
            .build()
            .unwrap()
            .simulation();
        match sim.run(&mut |_, _| {}).unwrap() {
            SimulationRun::Pivot { run, .. } => run.samples[1].torque_y,
            _ => unreachable!(),
        }
    };
    let free = mean_torque(base);
    let near = mean_torque(&format!("{base}{wall}"));
    // A floor 25 mm beyond the tips screens the flow: the torque changes by some 10-30 %.
    let ratio = near / free;
    assert!((0.6..0.98).contains(&ratio), "wall / free torque {ratio}");
}

#[test]
fn the_wall_stays_at_rest_with_the_robot_and_head_present() {
    let problem = RunConfig::from_toml(&surface("", 4)).unwrap().build().unwrap();
    let robot = &problem.robot;
    let filaments = robot.flagella_at(&robot.initial_phases(), 0.005).unwrap();
    let tip = filaments
        .iter()
        .flat_map(|f| f.nodes.iter().map(|x| x.z))
        .fold(f64::MIN, f64::max);
    let wall = Wall::new(Vec3::new(0.0, 0.0, tip + 0.01), -Vec3::z(), "wall").unwrap();
    let options = RssOptions::default();
    let body = robot.head.surface_body();
    let scene = Scene::new(&filaments, std::slice::from_ref(&body), Some(wall), &options).unwrap();
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq).unwrap();
    let omega = robot.spin_schedule().omega(0.0);
    let set = SceneVelocities {
        filaments: filaments
            .iter()
            .zip(&robot.flagella)
            .zip(&omega)
            .map(|((f, fl), w)| {
                f.nodes
                    .iter()
                    .map(|x| (*w * fl.spin_axis()).cross(&(x - fl.position)))
                    .collect()
            })
            .collect(),
        bodies: vec![vec![Vec3::zeros(); system.scene().body_cells()]],
    };
    let scale = set
        .filaments
        .iter()
        .flatten()
        .map(|u| u.norm())
        .fold(0.0, f64::max);
    let forces = system.solve(&[set]).unwrap();
    let points: Vec<Vec3> = (0..40)
        .map(|k| {
            let t = k as f64;
            Vec3::new(0.04 * (0.7 * t).sin(), 0.04 * (1.3 * t).cos(), tip + 0.01)
        })
        .collect();
    let on_wall = system.velocity(&forces[0], &points);
    let largest = on_wall.iter().map(|u| u.norm()).fold(0.0, f64::max);
    // Just off the wall the flow is of the motors' size; on it, zero to the quadrature.
    let off: Vec<Vec3> = points.iter().map(|p| p - 0.005 * Vec3::z()).collect();
    let near = system
        .velocity(&forces[0], &off)
        .iter()
        .map(|u| u.norm())
        .fold(0.0, f64::max);
    assert!(near > 1e-3 * scale, "the flow near the wall {near} vs {scale}");
    assert!(largest < 1e-9 * scale, "slip on the wall {largest} vs {scale}");
}

#[test]
fn bad_head_and_wall_keys_are_refused_by_name() {
    assert_eq!(field_of(&surface("", 2)), "head.resolution");
    assert_eq!(field_of(&surface("c_t = 4.0\n", 6)), "head.c_t");
    assert_eq!(
        field_of("[wall]\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, 0.0]\n"),
        "wall.normal"
    );
    assert_eq!(
        field_of("[wall]\npoint = [0.0, 0.0, 1e9]\nnormal = [0.0, 0.0, 1.0]\n"),
        "wall.point"
    );
    // The head overlaps a wall through its centre; a flagellum crosses a wall at z = 0.05.
    let overlap = "[wall]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n";
    assert_eq!(field_of(overlap), "wall.point");
    let e = RunConfig::from_toml(overlap)
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("head overlaps the wall"), "{e}");
    assert_eq!(
        field_of("[wall]\npoint = [0.0, 0.0, 0.05]\nnormal = [0.0, 0.0, -1.0]\n"),
        "wall.point"
    );
    // Pitched 90 degrees on the pivot, the robot reaches along x: a wall at x = 0.05 is hit.
    assert_eq!(
        field_of("[pivot]\ninitial_pitch = 1.5707963\n[wall]\npoint = [0.05, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]\n"),
        "wall.point"
    );
    // The wall and the surface need RSS and the dense solver.
    assert_eq!(
        field_of(&format!("model = \"rft-lighthill\"\n{}", surface("", 6))),
        "model"
    );
    let iterative = format!("[discretization]\nsolver = \"iterative\"\n{}", surface("", 4));
    let sim = RunConfig::from_toml(&iterative)
        .unwrap()
        .build()
        .unwrap()
        .simulation();
    let e = sim.with_time(0.02, 0.01).run(&mut |_, _| {}).unwrap_err();
    assert_eq!(e.field(), Some("discretization.solver"), "{e}");
    // Unknown keys; `flagella control` has no wall.
    assert!(
        RunConfig::from_toml("[wall]\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, 1.0]\nnormals = 1\n")
            .is_err()
    );
    let control =
        "[wall]\npoint = [0.0, 0.0, 1.0]\nnormal = [0.0, 0.0, -1.0]\n[control]\ncontroller = \"pid\"\n";
    assert_eq!(
        ControlConfig::from_toml(control).unwrap_err().field(),
        Some("wall")
    );
}
