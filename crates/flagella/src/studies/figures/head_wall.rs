//! The head and the tank wall in the Stokes solve (`head_wall_drag`, issue 14 item 4): the
//! head drag factors the full model predicts for the paper's robot, the equivalents of its
//! fitted `C_t = 4` and `C_r = 2.3`, free and near a tank wall, and how head and wall change
//! the thrust, the turnover torque, the steady pitch and the free swimmer's speed.
//!
//! The factors are the paper's normalisation of the head drag (docs/model.md section 3.1):
//! force `-C_t 6 pi mu r_h V`, torque `-C_r 8 pi mu h^3 Omega` (`d_r = h`), so
//! `C_t = K_zz / (6 pi mu r_h)` (axial) or `K_xx / (6 pi mu r_h)` (lateral) and
//! `C_r = K_{Omega_x Omega_x} / (8 pi mu h^3)` (tumbling) or about `z` (spin), `K` the head's
//! resistance about its centre. The head is a capped-cylinder regularized Stokeslet surface
//! (docs/bodies.md section 2) in one dense solve with the paper's flagella at their initial
//! phases; its *share* of the robot's resistance is the robot's less that of the flagella in
//! the same surroundings (the flagella shield the head and it them). The wall is the
//! regularized image system of Ainley et al. (2008): a tank floor a gap beyond the flagella
//! tips (normal along `-z_B`) or a side wall parallel to the axis a gap from the robot's side.
//!
//! The dynamics are those of the run configs (`[head] hydrodynamics`, `[wall]`,
//! docs/bodies.md section 8) through their own load providers: the pivot's period-averaged
//! loads and steady pitch (near a wall iterated at the pitch itself) and the free swimmer's
//! period-averaged overdamped speed at its start pose (`flagella modes`).

use super::FigureContext;
use crate::body::head::HeadHydrodynamics;
use crate::body::Robot;
use crate::config::{SetupName, SpinConfig, WallConfig};
use crate::dynamics::loads::scene::scene_options;
use crate::dynamics::loads::LoadProvider;
use crate::dynamics::Coupling;
use crate::geometry::{Body, Filament};
use crate::hydro::scene::{Scene, SceneSystem, SceneVelocities};
use crate::hydro::wall::Wall;
use crate::io::table::serialize_cell;
use crate::{FlagellaError, Mat6, Result, Vec3};
use serde::Serialize;
use std::f64::consts::PI;

/// The figure's name.
pub const NAME: &str = "head_wall_drag";

/// The motor rate of the loads (rad/s): the paper's 200 rpm.
pub const OMEGA: f64 = 20.94;

/// What the producer computes.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadWallRequest {
    /// Force cells per quarter circumference of the head surface.
    pub resolution: usize,
    /// The coarser resolution of the convergence check.
    pub coarse_resolution: usize,
    /// Gaps between the wall and the robot (m): the floor's beyond the flagella tips, the
    /// side wall's beyond the robot's lateral extent.
    pub gaps: Vec<f64>,
    /// The gap of the dynamics rows near the floor (m).
    pub dynamics_gap: f64,
    /// Phase samples of the pivot's period averages.
    pub phases: usize,
    /// Phase samples of the free swimmer's period-averaged velocity.
    pub free_phases: usize,
    /// Steady-pitch iterations near a wall (the loads depend on the pitch).
    pub wall_iterations: usize,
}

impl Default for HeadWallRequest {
    fn default() -> Self {
        HeadWallRequest {
            resolution: 6,
            coarse_resolution: 4,
            gaps: vec![0.0125, 0.025, 0.05, 0.1, 0.2],
            dynamics_gap: 0.025,
            phases: 8,
            free_phases: 16,
            wall_iterations: 2,
        }
    }
}

/// Where the wall is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Surroundings {
    /// Unbounded fluid.
    Free,
    /// A floor normal to the axis, the gap beyond the flagella tips.
    Floor,
    /// A side wall parallel to the axis (normal along `-y_B`), the gap beyond the robot's side.
    Side,
}

impl Surroundings {
    /// The word of the CSV and the report.
    pub fn name(self) -> &'static str {
        match self {
            Surroundings::Free => "free",
            Surroundings::Floor => "floor",
            Surroundings::Side => "side wall",
        }
    }
}

/// The paper robot's extent that places the walls (body frame, m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Extent {
    /// The flagella tips' largest `z_B`.
    tip: f64,
    /// The largest `y_B` of head and flagella.
    side: f64,
}

impl Extent {
    fn of(robot: &Robot, flagella: &[Filament]) -> Self {
        let nodes = || flagella.iter().flat_map(|f| f.nodes.iter());
        Extent {
            tip: nodes().map(|x| x.z).fold(f64::MIN, f64::max),
            side: nodes()
                .map(|x| x.y)
                .fold(robot.head.shape.extent_along(&Vec3::y()), f64::max),
        }
    }

    /// The wall's point and normal in the body frame (= the inertial frame at the start pose).
    fn wall(&self, place: Surroundings, gap: f64) -> Option<([f64; 3], [f64; 3])> {
        match place {
            Surroundings::Free => None,
            Surroundings::Floor => Some(([0.0, 0.0, self.tip + gap], [0.0, 0.0, -1.0])),
            Surroundings::Side => Some(([0.0, self.side + gap, 0.0], [0.0, -1.0, 0.0])),
        }
    }
}

/// One row of the factor table: the head's predicted factors and the loads of the flagella,
/// with and without the head, in given surroundings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FactorRow {
    /// `free`, `floor` or `side wall`.
    pub surroundings: &'static str,
    /// The wall's gap from the robot (m; empty when free).
    #[serde(rename = "gap_m", serialize_with = "serialize_cell")]
    pub gap_m: f64,
    /// The head's share of the axial translational resistance over `6 pi mu r_h`.
    #[serde(rename = "head_c_t_axial_dimensionless", serialize_with = "serialize_cell")]
    pub head_c_t_axial: f64,
    /// ... of the lateral (`x_B`) one.
    #[serde(rename = "head_c_t_lateral_dimensionless", serialize_with = "serialize_cell")]
    pub head_c_t_lateral: f64,
    /// The head's share of the tumbling (about `x_B`) rotational resistance over `8 pi mu h^3`.
    #[serde(rename = "head_c_r_tumble_dimensionless", serialize_with = "serialize_cell")]
    pub head_c_r_tumble: f64,
    /// ... of the spin (about `z_B`) one.
    #[serde(rename = "head_c_r_spin_dimensionless", serialize_with = "serialize_cell")]
    pub head_c_r_spin: f64,
    /// The whole robot's (head and flagella held rigid) axial resistance over `6 pi mu r_h`.
    #[serde(rename = "robot_c_t_axial_dimensionless", serialize_with = "serialize_cell")]
    pub robot_c_t_axial: f64,
    /// The whole robot's tumbling resistance over `8 pi mu h^3`.
    #[serde(rename = "robot_c_r_tumble_dimensionless", serialize_with = "serialize_cell")]
    pub robot_c_r_tumble: f64,
    /// The `z_B` force on the fluid of flagellum 1 spinning alone at [`OMEGA`], the rest held,
    /// with the head (N).
    #[serde(rename = "thrust_N", serialize_with = "serialize_cell")]
    pub thrust_n: f64,
    /// The same without the head (N).
    #[serde(rename = "thrust_without_head_N", serialize_with = "serialize_cell")]
    pub thrust_without_head_n: f64,
    /// The `y_B` torque on the fluid of the pair counter-rotating at `(OMEGA, -OMEGA)`, with the
    /// head (N m).
    #[serde(rename = "turnover_torque_N_m", serialize_with = "serialize_cell")]
    pub turnover_torque_n_m: f64,
    /// The same without the head (N m).
    #[serde(
        rename = "turnover_torque_without_head_N_m",
        serialize_with = "serialize_cell"
    )]
    pub turnover_torque_without_head_n_m: f64,
}

/// One row of the dynamics table (run configs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsRow {
    /// `drag` (the fitted factors) or `surface`.
    pub head: &'static str,
    /// `paper` or `coupled`.
    pub coupling: &'static str,
    /// `free` or `floor`.
    pub surroundings: &'static str,
    /// The pivot's period-averaged `z_B` load of flagellum 1 (N).
    #[serde(rename = "thrust_N", serialize_with = "serialize_cell")]
    pub thrust_n: f64,
    /// The pivot's period-averaged turnover torque `<T_y>` (N m).
    #[serde(rename = "turnover_torque_N_m", serialize_with = "serialize_cell")]
    pub turnover_torque_n_m: f64,
    /// The pivot's mean pitching damping (N m s).
    #[serde(rename = "damping_N_m_s", serialize_with = "serialize_cell")]
    pub damping_n_m_s: f64,
    /// The steady pitch (deg).
    #[serde(rename = "steady_pitch_deg", serialize_with = "serialize_cell")]
    pub steady_pitch_deg: f64,
    /// The co-rotating free swimmer's period-averaged speed at its start pose (mm/s).
    #[serde(rename = "free_speed_mm_s", serialize_with = "serialize_cell")]
    pub free_speed_mm_s: f64,
}

/// The figure's data.
#[derive(Debug, Clone)]
pub struct HeadWallDrag {
    /// The request.
    pub request: HeadWallRequest,
    /// The paper's fitted factors `(C_t, C_r)`.
    pub fitted: (f64, f64),
    /// The head alone in free fluid: `[C_t axial, C_t lateral, C_r tumble, C_r spin]`.
    pub head_alone: [f64; 4],
    /// The same at the coarse resolution.
    pub head_alone_coarse: [f64; 4],
    /// The free factor row at the coarse resolution.
    pub coarse: FactorRow,
    /// Free, then the floor and the side wall at each gap.
    pub factors: Vec<FactorRow>,
    /// The dynamics: the fitted drag (paper coupling, the paper's model), the surface
    /// (coupled) free and above the floor at the dynamics gap.
    pub dynamics: Vec<DynamicsRow>,
}

/// The resistance about the head centre and the two spin loads of one scene.
struct SceneLoads {
    k: Mat6,
    thrust: f64,
    torque: f64,
}

fn scene_loads(
    ctx: &FigureContext,
    robot: &Robot,
    flagella: &[Filament],
    head: Option<&Body>,
    wall: Option<Wall>,
) -> Result<SceneLoads> {
    let options = scene_options(&ctx.model)?;
    let bodies: Vec<Body> = head.into_iter().cloned().collect();
    let scene = Scene::new(flagella, &bodies, wall, &options)?;
    let system = SceneSystem::new(scene, &options, ctx.viscosity, faer::Par::Seq)?;
    let origin = Vec3::zeros();
    let k = system.resistance_matrix(&origin)?.matrix;
    if flagella.is_empty() {
        return Ok(SceneLoads {
            k,
            thrust: 0.0,
            torque: 0.0,
        });
    }
    let rates = [OMEGA, -OMEGA];
    let spin = |spinning: usize| SceneVelocities {
        filaments: flagella
            .iter()
            .zip(&robot.flagella)
            .enumerate()
            .map(|(i, (f, attached))| {
                let w = if i < spinning { rates[i % 2] } else { 0.0 };
                let axis = w * Vec3::z();
                f.nodes
                    .iter()
                    .map(|x| axis.cross(&(x - attached.position)))
                    .collect()
            })
            .collect(),
        bodies: system.rigid_velocities(&origin, &origin, &origin).bodies,
    };
    let forces = system.solve(&[spin(1), spin(2)])?;
    let (one, _) = system.totals(&forces[0], &origin, &origin);
    let (_, both) = system.totals(&forces[1], &origin, &origin);
    Ok(SceneLoads {
        k,
        thrust: one.z,
        torque: both.y,
    })
}

/// The paper's head drag per unit factor (`6 pi mu r_h`, `8 pi mu h^3` for the cylinder):
/// translational and rotational `[x, y, z]`.
type UnitDrag = ([f64; 3], [f64; 3]);

/// `[C_t axial, C_t lateral, C_r tumble, C_r spin]` of a resistance about the head centre.
fn factors_of(k: &Mat6, (t, r): &UnitDrag) -> [f64; 4] {
    [
        k[(2, 2)] / t[2],
        k[(0, 0)] / t[0],
        k[(3, 3)] / r[0],
        k[(5, 5)] / r[2],
    ]
}

/// The factor row of `place` at `gap` with the head at `resolution`.
fn factor_row(
    ctx: &FigureContext,
    robot: &Robot,
    flagella: &[Filament],
    extent: &Extent,
    (place, gap): (Surroundings, f64),
    resolution: usize,
) -> Result<FactorRow> {
    let unit = robot.head.shape.unit_drag(ctx.viscosity);
    let wall = match extent.wall(place, gap) {
        Some((p, n)) => Some(Wall::new(Vec3::from(p), Vec3::from(n), "wall")?),
        None => None,
    };
    let head = robot.head.shape.surface_body(resolution);
    let bare = scene_loads(ctx, robot, flagella, None, wall)?;
    let with = scene_loads(ctx, robot, flagella, Some(&head), wall)?;
    let share = factors_of(&(with.k - bare.k), &unit);
    Ok(FactorRow {
        surroundings: place.name(),
        gap_m: if place == Surroundings::Free {
            f64::NAN
        } else {
            gap
        },
        head_c_t_axial: share[0],
        head_c_t_lateral: share[1],
        head_c_r_tumble: share[2],
        head_c_r_spin: share[3],
        robot_c_t_axial: with.k[(2, 2)] / unit.0[2],
        robot_c_r_tumble: with.k[(3, 3)] / unit.1[0],
        thrust_n: with.thrust,
        thrust_without_head_n: bare.thrust,
        turnover_torque_n_m: with.torque,
        turnover_torque_without_head_n_m: bare.torque,
    })
}

/// The pivot's period averages and steady pitch and the free swimmer's speed of one head
/// model, coupling and wall, through the run configs.
fn dynamics_row(
    ctx: &FigureContext,
    request: &HeadWallRequest,
    (head, coupling): (HeadHydrodynamics, Coupling),
    wall: Option<([f64; 3], [f64; 3])>,
    surroundings: &'static str,
) -> Result<DynamicsRow> {
    let mut config = ctx.base_config();
    config.coupling = coupling;
    config.head.hydrodynamics = head;
    if head == HeadHydrodynamics::Surface {
        config.head.resolution = Some(request.resolution);
    }
    config.wall = wall.map(|(point, normal)| WallConfig { point, normal });
    let pivot = config.build()?.simulation();
    let crate::config::Setup::Pivot(setup) = &pivot.setup else {
        return Err(FlagellaError::invalid(
            "setup",
            "not pivot",
            "the figure's base is the pivot",
        ));
    };
    let model = pivot.pivot_model(setup);
    let mut loads = pivot.direct_loads(model.load_request());
    let omega = [OMEGA, -OMEGA];
    let mut beta = 0.0;
    let mut average = None;
    for _ in 0..if wall.is_some() {
        request.wall_iterations.max(1)
    } else {
        1
    } {
        loads.set_pose(&model.pose(beta));
        let a = model.period_average(&mut loads, &omega, request.phases)?;
        beta = model.steady_state(&a)?.pitch;
        average = Some(a);
    }
    let average = average.ok_or_else(|| FlagellaError::invalid("phases", "0", "at least one phase"))?;
    // The free swimmer co-rotates with the phases 0 and pi (examples/free_swimmer.toml).
    config.setup = SetupName::Free;
    config
        .flagella
        .get_or_insert_with(crate::config::FlagellaConfig::default)
        .phase = [0.0, PI];
    config.spin = Some(SpinConfig {
        omega: Some([-OMEGA, -OMEGA]),
        ..SpinConfig::default()
    });
    let free = config.build()?.simulation();
    let modes = free.modes(OMEGA, &[vec![-1.0, -1.0]], request.free_phases)?;
    let v = modes.modes.first().map_or([f64::NAN; 3], |m| m.velocity);
    Ok(DynamicsRow {
        head: head.name(),
        coupling: coupling.name(),
        surroundings,
        thrust_n: average.thrust.first().copied().unwrap_or(f64::NAN),
        turnover_torque_n_m: average.torque_y,
        damping_n_m_s: average.damping,
        steady_pitch_deg: beta.to_degrees(),
        free_speed_mm_s: 1e3 * Vec3::new(v[0], v[1], v[2]).norm(),
    })
}

/// Computes the figure for the paper's robot.
pub fn head_wall_drag(ctx: &FigureContext, request: &HeadWallRequest) -> Result<HeadWallDrag> {
    let robot = Robot::paper();
    let flagella = robot.flagella_at(&robot.initial_phases(), ctx.segment_length)?;
    let extent = Extent::of(&robot, &flagella);
    let unit = robot.head.shape.unit_drag(ctx.viscosity);
    let alone = |resolution: usize| -> Result<[f64; 4]> {
        let head = robot.head.shape.surface_body(resolution);
        Ok(factors_of(
            &scene_loads(ctx, &robot, &[], Some(&head), None)?.k,
            &unit,
        ))
    };
    let free = (Surroundings::Free, 0.0);
    let mut places = vec![free];
    for place in [Surroundings::Floor, Surroundings::Side] {
        places.extend(request.gaps.iter().map(|g| (place, *g)));
    }
    let factors = places
        .iter()
        .map(|p| factor_row(ctx, &robot, &flagella, &extent, *p, request.resolution))
        .collect::<Result<Vec<_>>>()?;
    let floor = extent.wall(Surroundings::Floor, request.dynamics_gap);
    let dynamics = [
        ((HeadHydrodynamics::Drag, Coupling::Paper), None, "free"),
        ((HeadHydrodynamics::Surface, Coupling::Coupled), None, "free"),
        ((HeadHydrodynamics::Surface, Coupling::Coupled), floor, "floor"),
    ]
    .into_iter()
    .map(|(model, wall, name)| dynamics_row(ctx, request, model, wall, name))
    .collect::<Result<Vec<_>>>()?;
    Ok(HeadWallDrag {
        request: request.clone(),
        fitted: (robot.head.c_t, robot.head.c_r),
        head_alone: alone(request.resolution)?,
        head_alone_coarse: alone(request.coarse_resolution)?,
        coarse: factor_row(ctx, &robot, &flagella, &extent, free, request.coarse_resolution)?,
        factors,
        dynamics,
    })
}

/// The key numbers of `figures.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeadWallSummary {
    /// The paper's fitted `[C_t, C_r]`.
    pub fitted: [f64; 2],
    /// The head alone, free: `[C_t axial, C_t lateral, C_r tumble, C_r spin]`.
    pub head_alone: [f64; 4],
    /// The head's share in the robot, free.
    pub head_in_robot: [f64; 4],
    /// The head's share above the floor at the dynamics gap.
    pub head_near_floor: [f64; 4],
    /// The head's share beside the side wall at the dynamics gap.
    pub head_near_side_wall: [f64; 4],
    /// The largest relative change of the free factors from the coarse resolution.
    pub resolution_change: f64,
    /// Head resolution and the coarse one.
    pub resolutions: [usize; 2],
}

impl HeadWallDrag {
    /// The factor row of `place` at `gap` (the free row for [`Surroundings::Free`]).
    pub fn row(&self, place: Surroundings, gap: f64) -> Option<&FactorRow> {
        self.factors
            .iter()
            .find(|r| r.surroundings == place.name() && (place == Surroundings::Free || r.gap_m == gap))
    }

    /// The free row.
    pub fn free(&self) -> Option<&FactorRow> {
        self.row(Surroundings::Free, 0.0)
    }

    /// The largest relative change of the head-alone and head-in-robot factors from the coarse
    /// resolution to the figure's.
    pub fn resolution_change(&self) -> f64 {
        let four = |r: &FactorRow| {
            [
                r.head_c_t_axial,
                r.head_c_t_lateral,
                r.head_c_r_tumble,
                r.head_c_r_spin,
            ]
        };
        let fine = self.free().map_or([f64::NAN; 4], four);
        self.head_alone
            .iter()
            .zip(&self.head_alone_coarse)
            .chain(fine.iter().zip(&four(&self.coarse)))
            .map(|(a, b)| (a / b - 1.0).abs())
            .fold(0.0, f64::max)
    }

    /// The key numbers.
    pub fn summary(&self) -> HeadWallSummary {
        let four = |r: Option<&FactorRow>| {
            r.map_or([f64::NAN; 4], |r| {
                [
                    r.head_c_t_axial,
                    r.head_c_t_lateral,
                    r.head_c_r_tumble,
                    r.head_c_r_spin,
                ]
            })
        };
        let gap = self.request.dynamics_gap;
        HeadWallSummary {
            fitted: [self.fitted.0, self.fitted.1],
            head_alone: self.head_alone,
            head_in_robot: four(self.free()),
            head_near_floor: four(self.row(Surroundings::Floor, gap)),
            head_near_side_wall: four(self.row(Surroundings::Side, gap)),
            resolution_change: self.resolution_change(),
            resolutions: [self.request.resolution, self.request.coarse_resolution],
        }
    }
}
