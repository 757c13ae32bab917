//! The paper robot with its head as a regularized Stokeslet surface and with a tank wall:
//! the head's drag factors the full model predicts (the equivalents of the paper's fitted
//! `C_t = 4`, `C_r = 2.3`), and how head and wall change the thrust and the turnover torque
//! of the counter-rotating flagella (docs/bodies.md section 5); then the dynamics: the
//! steady pitch on the pivot and the free swimmer's speed with the head as the fitted drag
//! and as a surface (`[head] hydrodynamics`), free and near a wall (section 8).
//!
//!     cargo run --release -p flagella --example head_and_wall [HEAD_RESOLUTION]

use flagella::body::head::HeadShape;
use flagella::body::Robot;
use flagella::config::{RunConfig, Setup};
use flagella::dynamics::loads::LoadProvider;
use flagella::geometry::{Body, BodyShape, Filament};
use flagella::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use flagella::hydro::wall::Wall;
use flagella::hydro::RssOptions;
use flagella::{Mat6, Vec3};
use std::f64::consts::PI;

struct Case {
    k: Mat6,
    thrust: f64,
    torque: Vec3,
}

/// Resistance about the head centre; the axial force on the fluid of flagellum 1 spinning
/// alone at its motor rate (the other flagellum, the head and the wall at rest: its
/// thrust); and the torque of both counter-rotating (the turnover torque).
fn case(
    flagella: &[Filament],
    axes: &[(Vec3, f64)],
    head: Option<&Body>,
    wall: Option<Wall>,
) -> flagella::Result<Case> {
    let options = RssOptions::default();
    let bodies: Vec<Body> = head.into_iter().cloned().collect();
    let scene = Scene::new(flagella, &bodies, wall, &options)?;
    let system = SceneSystem::new(scene, &options, 1.0, faer::Par::Seq)?;
    let k = system.resistance_matrix(&Vec3::zeros())?.matrix;
    let spin = |which: &[usize]| SceneVelocities {
        filaments: flagella
            .iter()
            .zip(axes)
            .enumerate()
            .map(|(i, (f, (origin, omega)))| {
                let w = if which.contains(&i) { *omega } else { 0.0 };
                f.nodes
                    .iter()
                    .map(|x| (w * Vec3::z()).cross(&(x - origin)))
                    .collect()
            })
            .collect(),
        bodies: system
            .rigid_velocities(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros())
            .bodies,
    };
    if flagella.is_empty() {
        return Ok(Case {
            k,
            thrust: 0.0,
            torque: Vec3::zeros(),
        });
    }
    let forces = system.solve(&[spin(&[0]), spin(&[0, 1])])?;
    let (one, _) = system.totals(&forces[0], &Vec3::zeros(), &Vec3::zeros());
    let (_, both) = system.totals(&forces[1], &Vec3::zeros(), &Vec3::zeros());
    Ok(Case {
        k,
        thrust: one.z,
        torque: both,
    })
}

fn main() -> flagella::Result<()> {
    let robot = Robot::paper();
    let HeadShape::Cylinder { radius, height } = robot.head.shape else {
        unreachable!("the paper's head is a cylinder")
    };
    let flagella = robot.flagella_at(&robot.initial_phases(), 0.005)?;
    let axes: Vec<(Vec3, f64)> = robot
        .flagella
        .iter()
        .zip([20.94, -20.94])
        .map(|(f, w)| (f.position, w))
        .collect();
    let tip = flagella
        .iter()
        .flat_map(|f| f.nodes.iter().map(|x| x.z))
        .fold(f64::MIN, f64::max);
    let mut head = Body {
        shape: BodyShape::Cylinder { radius, height },
        center: Vec3::zeros(),
        axis: Vec3::z(),
        resolution: std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(6),
        refinement: 4,
        epsilon: 1.0,
    };
    head.epsilon = 0.005 * head.cell_size();
    // Walls: a tank floor 25 mm beyond the flagella tips (normal along -z), and a side wall
    // parallel to the axis 50 mm from it (normal along -y).
    let floor = Wall::new(Vec3::new(0.0, 0.0, tip + 0.025), -Vec3::z(), "wall")?;
    let side = Wall::new(Vec3::new(0.0, 0.05, 0.0), -Vec3::y(), "wall")?;
    let (ct0, cr0) = (6.0 * PI * radius, 8.0 * PI * height.powi(3));
    let flagella_alone = case(&flagella, &axes, None, None)?;
    println!("Paper robot: head cylinder r_h = {radius} m, h = {height} m; flagella tips at z = {tip:.4} m");
    println!(
        "| case | head C_t axial | head C_t lateral | head C_r tumble | head C_r spin | robot C_t axial | robot C_r tumble | \
         thrust of flagellum 1 (N) | turnover torque T_y (N m) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let rows: [(&str, Option<&Body>, Option<Wall>); 6] = [
        ("flagella alone", None, None),
        ("head alone", Some(&head), None),
        ("head + flagella", Some(&head), None),
        ("flagella, floor", None, Some(floor)),
        ("head + flagella, floor", Some(&head), Some(floor)),
        ("head + flagella, side wall", Some(&head), Some(side)),
    ];
    for (name, body, wall) in rows {
        let with = if name == "head alone" {
            case(&[], &[], body, wall)?
        } else {
            case(&flagella, &axes, body, wall)?
        };
        // The head's share: the robot's resistance less that of the flagella in the same
        // surroundings.
        let base = if name == "head alone" || body.is_none() {
            None
        } else {
            Some(case(&flagella, &axes, None, wall)?)
        };
        let head_k = match &base {
            Some(b) => with.k - b.k,
            None => with.k,
        };
        let factors = if body.is_some() {
            format!(
                "{:.3} | {:.3} | {:.3} | {:.3}",
                head_k[(2, 2)] / ct0,
                head_k[(0, 0)] / ct0,
                head_k[(3, 3)] / cr0,
                head_k[(5, 5)] / cr0
            )
        } else {
            "- | - | - | -".to_string()
        };
        let whole = format!("{:.3} | {:.3}", with.k[(2, 2)] / ct0, with.k[(3, 3)] / cr0);
        let (thrust, torque) = if name == "head alone" {
            ("-".to_string(), "-".to_string())
        } else {
            (format!("{:.4e}", with.thrust), format!("{:.4e}", with.torque.y))
        };
        println!("| {name} | {factors} | {whole} | {thrust} | {torque} |");
    }
    println!(
        "\nC_t in units of 6 pi mu r_h, C_r of 8 pi mu h^3 (the paper's normalisation); the paper's fitted \
         factors: C_t = {}, C_r = {}. Flagella alone: thrust {:.4e} N, turnover torque {:.4e} N m.",
        robot.head.c_t, robot.head.c_r, flagella_alone.thrust, flagella_alone.torque.y
    );
    let floor = format!(
        "[wall]\npoint = [0.0, 0.0, {}]\nnormal = [0.0, 0.0, -1.0]\n",
        tip + 0.025
    );
    let side = "[wall]\npoint = [0.0, 0.05, 0.0]\nnormal = [0.0, -1.0, 0.0]\n".to_string();
    dynamics(
        head.resolution,
        &[("", "no wall"), (&floor, "floor"), (&side, "side wall")],
    )
}

/// Period-averaged phases of the dynamics table.
const PHASES: usize = 16;

/// The pivot (counter-rotating at 20.94 rad/s, paper_robot.toml) and the free swimmer
/// (co-rotating, phases 0 and pi, free_swimmer.toml) with the head as the fitted drag and
/// as a surface, through the run configs' own load providers.
fn dynamics(resolution: usize, walls: &[(&str, &str)]) -> flagella::Result<()> {
    println!(
        "\n| head | coupling | wall | pivot: thrust <F_z> of flagellum 1 (N) | of flagellum 2 (N) | head axial load (N) | turnover torque <T_y> (N m) | \
         damping c (N m s) | steady pitch (deg) | free swimmer speed (mm/s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let cases = [
        ("drag", "paper", 0),
        ("drag", "coupled", 0),
        ("surface", "paper", 0),
        ("surface", "coupled", 0),
        ("surface", "coupled", 1),
        ("surface", "coupled", 2),
    ];
    for (head, coupling, w) in cases {
        let (wall, wall_name) = walls[w];
        let head_keys = if head == "surface" {
            format!("[head]\nhydrodynamics = \"surface\"\nresolution = {resolution}\n")
        } else {
            String::new()
        };
        let pivot = RunConfig::from_toml(&format!("coupling = \"{coupling}\"\n{head_keys}{wall}"))?
            .build()?
            .simulation();
        let Setup::Pivot(setup) = &pivot.setup else {
            unreachable!("the default set-up")
        };
        let model = pivot.pivot_model(setup);
        let mut loads = pivot.direct_loads(model.load_request());
        let omega = pivot.spin.omega(0.0);
        // With a wall the loads depend on the pitch: iterate the steady state twice.
        let mut beta = 0.0;
        let mut average = None;
        for _ in 0..if wall.is_empty() { 1 } else { 3 } {
            loads.set_pose(&model.pose(beta));
            let a = model.period_average(&mut loads, &omega, PHASES)?;
            beta = model.steady_state(&a).map_or(f64::NAN, |s| s.pitch);
            average = Some(a);
        }
        let average = average.expect("one iteration");
        let free = RunConfig::from_toml(&format!(
            "setup = \"free\"\ncoupling = \"{coupling}\"\n{head_keys}{wall}\
             [flagella]\nphase = [0.0, 3.141592653589793]\n[spin]\nomega = [-20.94, -20.94]\n"
        ))?
        .build()?
        .simulation();
        let modes = free.modes(20.94, &[vec![-1.0, -1.0]], PHASES)?;
        let v = modes.modes[0].velocity;
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        println!(
            "| {head} | {coupling} | {wall_name} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.2} | {:.3} |",
            average.thrust[0],
            average.thrust[1],
            average.head_thrust,
            average.torque_y,
            average.damping,
            beta.to_degrees(),
            speed * 1e3
        );
    }
    println!(
        "\nPeriod averages over {PHASES} phases; the steady pitch from m g r_m sin(beta) = <tau/c>/<1/c> (near a \
         wall at the pitch itself); the free speed is the period-averaged overdamped velocity at the start pose."
    );
    Ok(())
}
