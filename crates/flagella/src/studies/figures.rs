//! The paper's figures as data: one pure producer per figure, returning columns (no plotting,
//! no files; the `flagella figures` verb writes CSV, PNG, SVG and the report from them).
//!
//! * [`fig4_modes`]: the four locomotion modes and the force field on each flagellum.
//! * [`fig5_maps`]: normalised thrust `F_bar` of an isolated flagellum and turnover torque
//!   `T_bar` of a counter-rotating pair at `d = 3R` over `(lambda/l, R/lambda)`.
//! * [`fig5_spacing`]: `T_bar` and `F_bar` of the robot's flagella against `d/R`, with the
//!   interacting (pair) against non-interacting (isolated) comparison of the insets.
//! * [`fig6_pitch`]: pitch against time on the pivot and the steady pitch against `omega`,
//!   `R/lambda` and `lambda/l`.
//! * [`fig_rss_forces`]: the normalised force components of the counter-rotating pair
//!   against time (paper Fig. RSS a.2).
//! * [`fig7_control`]: thrust against `omega` with the fitted slopes and the controlled pitch.
//!
//! Normalisation (docs/model.md section 5): `F_bar = F / (mu omega R L)`, `T_bar = T / (mu omega R^2
//! L)`, `L = sqrt((2 pi R)^2 + lambda^2)`; `F` the `z_B` force on the body, `T` the `y_B`
//! torque. Signs are kept (our convention makes the thrust of `omega > 0` negative); the
//! maps report magnitudes where they are drawn on log scales.
//!
//! The Fig. 5 flagellum has no straight shaft (`shaft_length = 0`): the paper's design-space
//! study is of the helix alone. Independent parameter points run in parallel (rayon), each
//! single-threaded, collected in input order, so the results are deterministic.

use crate::body::{FlagellumDesign, Head, Motor, Robot, SpinSchedule};
use crate::dynamics::free::{FreeModel, FreeSetup};
use crate::dynamics::integrator::{Integrator, TimeStepping};
use crate::dynamics::loads::{phase_response, provider_for, DirectLoads, LoadProvider, LoadRequest};
use crate::dynamics::modes::{four_modes, ModeResult};
use crate::dynamics::pivot::{PivotModel, PivotSetup};
use crate::dynamics::Coupling;
use crate::geometry::{Handedness, Shape};
use crate::hydro::{HydroModel, HydroSystem, RssOptions};
use crate::{Result, Vec3};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Settings shared by every figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureContext {
    /// Hydrodynamic model (default: RSS with the paper's regularization).
    pub model: HydroModel,
    /// Viscosity (Pa s); glycerin, 1.
    pub viscosity: f64,
    /// Segment length (m); the paper's 5 mm.
    pub segment_length: f64,
    /// Phase samples per period for period averages.
    pub phase_samples: usize,
    /// Coupling of the pivot model.
    pub coupling: Coupling,
}

impl Default for FigureContext {
    fn default() -> Self {
        FigureContext {
            model: HydroModel::Rss(RssOptions {
                check_condition: false,
                ..RssOptions::default()
            }),
            viscosity: 1.0,
            segment_length: 5e-3,
            phase_samples: 32,
            coupling: Coupling::Paper,
        }
    }
}

/// `mu omega R L` per unit omega (N s/rad): the thrust normalisation.
pub fn thrust_scale(design: &FlagellumDesign, viscosity: f64) -> f64 {
    viscosity * design.helix_radius * design.contour_length_per_turn()
}

/// `mu omega R^2 L` per unit omega (N m s/rad): the torque normalisation.
pub fn torque_scale(design: &FlagellumDesign, viscosity: f64) -> f64 {
    thrust_scale(design, viscosity) * design.helix_radius
}

/// The flagellum of the normalised studies: radius `R`, `lambda = R / (R/lambda)`,
/// `l = lambda / (lambda/l)`, the paper's cross-section, right-handed, no shaft.
pub fn normalised_design(
    helix_radius: f64,
    lambda_over_l: f64,
    r_over_lambda: f64,
    shaft: f64,
) -> FlagellumDesign {
    let pitch = helix_radius / r_over_lambda;
    FlagellumDesign {
        helix_radius,
        pitch,
        axial_length: pitch / lambda_over_l,
        filament_radius: FlagellumDesign::paper().filament_radius,
        handedness: Handedness::Right,
        shaft_length: shaft,
    }
}

/// A robot with the paper's head carrying `design` at spacing `d`.
pub fn robot_with(design: &FlagellumDesign, spacing: f64) -> Robot {
    Robot::pair(
        Head::paper(),
        design,
        spacing,
        [0.0, 0.0],
        [Motor::Constant(1.0), Motor::Constant(-1.0)],
    )
}

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![a];
    }
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// `n` log-spaced values from `a` to `b`.
pub fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    linspace(a.ln(), b.ln(), n).into_iter().map(f64::exp).collect()
}

// ---------------------------------------------------------------------------------------
// Pair and isolated loads (per unit omega)
// ---------------------------------------------------------------------------------------

/// Period-averaged loads of a pair per unit omega, about the midpoint of the attachments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairAverage {
    /// Mean force on the body from each flagellum (N s/rad).
    pub force: [Vec3; 2],
    /// Mean `y_B` torque of both flagella about the attachment midpoint (N m s/rad).
    pub torque_y: f64,
    /// Half peak-to-peak of the torque (N m s/rad).
    pub torque_amplitude: f64,
    /// The paper's `((f1 - f2) x d/2)_y`, period-averaged (N m s/rad).
    pub torque_approx_y: f64,
}

/// Period-averaged loads of two flagella spun with `signs` (unit magnitude) at `spacing`.
pub fn pair_average(
    design: &FlagellumDesign,
    spacing: f64,
    ctx: &FigureContext,
    signs: [f64; 2],
    phase_samples: usize,
) -> Result<PairAverage> {
    let robot = robot_with(design, spacing);
    robot.validate()?;
    let request = LoadRequest {
        reference: Vec3::new(0.0, 0.0, robot.head.shape.half_length()),
        resistance: false,
        check_condition: false,
    };
    let n = phase_samples.max(1);
    let mut force = [Vec3::zeros(); 2];
    let mut torques = Vec::with_capacity(n);
    let mut approx = 0.0;
    for m in 0..n {
        // One period of the relative motion at unit rates: t in [0, 2 pi).
        let t = 2.0 * PI * m as f64 / n as f64;
        let phase = robot.phase_after(&[signs[0] * t, signs[1] * t]);
        let r = phase_response(
            &robot,
            &ctx.model,
            ctx.viscosity,
            ctx.segment_length,
            &phase,
            &request,
        )?;
        let l = r.loads(&signs);
        force[0] += l.force[0];
        force[1] += l.force[1];
        torques.push(l.torque[0].y + l.torque[1].y);
        approx += Vec3::new(0.5 * spacing, 0.0, 0.0)
            .cross(&(l.force[0] - l.force[1]))
            .y;
    }
    let k = n as f64;
    let max = torques.iter().cloned().fold(f64::MIN, f64::max);
    let min = torques.iter().cloned().fold(f64::MAX, f64::min);
    Ok(PairAverage {
        force: [force[0] / k, force[1] / k],
        torque_y: torques.iter().sum::<f64>() / k,
        torque_amplitude: 0.5 * (max - min),
        torque_approx_y: approx / k,
    })
}

/// Force on the body per unit omega (N s/rad) of one isolated flagellum spun about its axis
/// (phase-independent).
pub fn isolated_force(design: &FlagellumDesign, ctx: &FigureContext) -> Result<Vec3> {
    let origin = Vec3::zeros();
    let filament = Shape::Helix(design.helix(origin, 0.0)).discretize(ctx.segment_length, "flagellum")?;
    let system = HydroSystem::new(
        &ctx.model,
        std::slice::from_ref(&filament),
        ctx.viscosity,
        faer::Par::Seq,
    )?;
    // A flagellum along +z_B spinning at unit rate (angular velocity -z_B).
    let spin = -Vec3::z();
    let velocities: Vec<Vec3> = filament.nodes.iter().map(|x| spin.cross(&(x - origin))).collect();
    let density = system.force_densities(&[velocities]);
    let (f, _) = system.filament_totals(0, &density[0], &origin, &spin);
    Ok(-f)
}

// ---------------------------------------------------------------------------------------
// Fig. 4
// ---------------------------------------------------------------------------------------

/// Fig. 4: the four modes and the force field at the initial phases.
#[derive(Debug, Clone)]
pub struct Fig4Modes {
    /// `|omega|` (rad/s).
    pub omega: f64,
    /// Period-averaged loads and overdamped motion of each mode.
    pub modes: Vec<ModeResult>,
    /// Field rows: mode index (1-4) of each node.
    pub node_mode: Vec<usize>,
    /// Flagellum (1 or 2) of each node.
    pub node_flagellum: Vec<usize>,
    /// Node positions, body frame (m).
    pub node_position: Vec<[f64; 3]>,
    /// Force density on the body (the flagellum receives it from the fluid) (N/m).
    pub node_density: Vec<[f64; 3]>,
    /// Resultant force on the body per flagellum at the initial phases, `[mode][flagellum]` (N).
    pub resultant: Vec<Vec<[f64; 3]>>,
    /// Tip (extremity) of each flagellum, body frame (m).
    pub tip: Vec<[f64; 3]>,
}

/// Fig. 4 for `robot` at `|omega|`.
pub fn fig4_modes(ctx: &FigureContext, robot: &Robot, omega: f64) -> Result<Fig4Modes> {
    let model = FreeModel {
        robot: robot.clone(),
        coupling: ctx.coupling,
        viscosity: ctx.viscosity,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&[omega, -omega]),
        time: TimeStepping {
            dt: 0.01,
            duration: 1.0,
            integrator: Integrator::Bdf2,
            output_every: 1,
        },
    };
    let mut loads = DirectLoads::new(
        robot.clone(),
        ctx.model,
        ctx.viscosity,
        ctx.segment_length,
        model.load_request(),
    );
    let modes = four_modes(&model, &mut loads, omega, ctx.phase_samples)?;
    let response = loads.response(&robot.initial_phases())?;
    let mut out = Fig4Modes {
        omega,
        modes: Vec::new(),
        node_mode: Vec::new(),
        node_flagellum: Vec::new(),
        node_position: Vec::new(),
        node_density: Vec::new(),
        resultant: Vec::new(),
        tip: response
            .filaments
            .iter()
            .map(|f| (*f.nodes.last().unwrap_or(&Vec3::zeros())).into())
            .collect(),
    };
    for m in &modes {
        let densities = response.densities(&m.omega);
        let l = response.loads(&m.omega);
        out.resultant.push(l.force.iter().map(|f| (*f).into()).collect());
        for (i, f) in response.filaments.iter().enumerate() {
            for (k, x) in f.nodes.iter().enumerate() {
                out.node_mode.push(m.mode);
                out.node_flagellum.push(i + 1);
                out.node_position.push((*x).into());
                out.node_density.push((-densities[i][k]).into());
            }
        }
    }
    out.modes = modes;
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Fig. 5
// ---------------------------------------------------------------------------------------

/// The five bacteria of the paper's Table II and the robot: (label, lambda/l, R/lambda).
pub fn table2_markers() -> Vec<(&'static str, f64, f64)> {
    vec![
        ("1 C. crescentus", 0.1667, 0.1205),
        ("2 E. coli", 0.3571, 0.0909),
        ("3 R. lupini", 0.2500, 0.1852),
        ("4 Salmonella", 0.2500, 0.0909),
        ("5 V. alginolyticus", 0.3243, 0.1167),
        ("robot", 0.33, 0.2),
    ]
}

/// Grid of the Fig. 5 maps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGrid {
    /// Helix radius (m), 6.4 mm.
    pub helix_radius: f64,
    /// `lambda/l` range (log-spaced).
    pub lambda_over_l: (f64, f64),
    /// `R/lambda` range (log-spaced).
    pub r_over_lambda: (f64, f64),
    /// Points per axis.
    pub points: usize,
    /// `d / R` of the torque map.
    pub spacing_over_radius: f64,
    /// Phase samples of the torque average.
    pub phase_samples: usize,
}

impl Default for MapGrid {
    fn default() -> Self {
        MapGrid {
            helix_radius: 6.4e-3,
            lambda_over_l: (0.025, 0.4),
            r_over_lambda: (0.025, 0.4),
            points: 16,
            spacing_over_radius: 3.0,
            phase_samples: 8,
        }
    }
}

/// Fig. 5a, b: the maps, `values[iy][ix]` with `x = lambda/l`, `y = R/lambda`.
#[derive(Debug, Clone)]
pub struct Fig5Maps {
    /// The grid.
    pub grid: MapGrid,
    /// `lambda/l` (x).
    pub lambda_over_l: Vec<f64>,
    /// `R/lambda` (y).
    pub r_over_lambda: Vec<f64>,
    /// Signed `F_bar` of one isolated flagellum (`z_B` force on the body).
    pub thrust_bar: Option<Vec<Vec<f64>>>,
    /// Signed `T_bar` of the counter-rotating pair about the attachment midpoint.
    pub torque_bar: Option<Vec<Vec<f64>>>,
    /// Normalised half peak-to-peak torque oscillation.
    pub torque_amplitude_bar: Option<Vec<Vec<f64>>>,
    /// Nodes of one flagellum at each grid point.
    pub nodes: Vec<Vec<usize>>,
    /// Whether the fast solvers of `studies::design` were used.
    pub fast_solver: bool,
}

/// Fig. 5a (`thrust`) and/or 5b (`torque`).
pub fn fig5_maps(ctx: &FigureContext, grid: &MapGrid, thrust: bool, torque: bool) -> Result<Fig5Maps> {
    use super::design;
    let xs = logspace(grid.lambda_over_l.0, grid.lambda_over_l.1, grid.points);
    let ys = logspace(grid.r_over_lambda.0, grid.r_over_lambda.1, grid.points);
    let points: Vec<(usize, usize)> = (0..ys.len())
        .flat_map(|iy| (0..xs.len()).map(move |ix| (iy, ix)))
        .collect();
    // Largest points first, so the parallel schedule does not end on a long one.
    let mut order: Vec<usize> = (0..points.len()).collect();
    let size = |p: usize| {
        let (iy, ix) = points[p];
        normalised_design(grid.helix_radius, xs[ix], ys[iy], 0.0).axial_length
            * (1.0 + (2.0 * PI * ys[iy]).powi(2)).sqrt()
    };
    order.sort_by(|a, b| size(*b).total_cmp(&size(*a)));
    /// Normalised thrust, torque, torque amplitude and node count of one map point.
    type MapValue = (f64, f64, f64, usize);
    let results: Vec<(usize, Result<MapValue>)> = order
        .par_iter()
        .map(|&p| {
            let (iy, ix) = points[p];
            let d = normalised_design(grid.helix_radius, xs[ix], ys[iy], 0.0);
            let run = || -> Result<MapValue> {
                let spacing = grid.spacing_over_radius * grid.helix_radius;
                if torque {
                    // One factorisation serves the isolated thrust and the pair.
                    let point = design::design_point(
                        &d,
                        spacing,
                        &ctx.model,
                        ctx.viscosity,
                        ctx.segment_length,
                        [1.0, -1.0],
                        grid.phase_samples,
                    )?;
                    let s = torque_scale(&d, ctx.viscosity);
                    Ok((
                        point.isolated_thrust / thrust_scale(&d, ctx.viscosity),
                        point.pair.torque_y / s,
                        point.pair.torque_amplitude / s,
                        point.nodes,
                    ))
                } else {
                    let f = design::isolated_thrust_coefficient(
                        &d,
                        &ctx.model,
                        ctx.viscosity,
                        ctx.segment_length,
                    )?;
                    let nodes = Shape::Helix(d.helix(Vec3::zeros(), 0.0))
                        .discretize(ctx.segment_length, "flagellum")?
                        .node_count();
                    Ok((f / thrust_scale(&d, ctx.viscosity), f64::NAN, f64::NAN, nodes))
                }
            };
            (p, run())
        })
        .collect();
    let n = grid.points;
    let mut f_map = vec![vec![f64::NAN; n]; n];
    let mut t_map = vec![vec![f64::NAN; n]; n];
    let mut a_map = vec![vec![f64::NAN; n]; n];
    let mut nodes = vec![vec![0; n]; n];
    for (p, r) in results {
        let (iy, ix) = points[p];
        let (f, t, a, k) = r?;
        f_map[iy][ix] = f;
        t_map[iy][ix] = t;
        a_map[iy][ix] = a;
        nodes[iy][ix] = k;
    }
    Ok(Fig5Maps {
        grid: *grid,
        lambda_over_l: xs,
        r_over_lambda: ys,
        thrust_bar: (thrust || torque).then_some(f_map),
        torque_bar: torque.then_some(t_map),
        torque_amplitude_bar: torque.then_some(a_map),
        nodes,
        fast_solver: true,
    })
}

/// Fig. 5c, d: the robot's flagella against `d/R`.
#[derive(Debug, Clone)]
pub struct Fig5Spacing {
    /// The flagellum.
    pub design: FlagellumDesign,
    /// `d/R`.
    pub d_over_r: Vec<f64>,
    /// Signed `T_bar` of the counter-rotating pair (exact, about the attachment midpoint).
    pub torque_bar: Vec<f64>,
    /// The paper's `((f1 - f2) x d/2)_y`, normalised.
    pub torque_approx_bar: Vec<f64>,
    /// Signed `F_bar` of flagellum 1 in counter-rotation (`omega_1 = +1`).
    pub counter_thrust_bar: Vec<f64>,
    /// Signed `F_bar` of flagellum 1 in co-rotation (`omega = (+1, +1)`).
    pub co_thrust_bar: Vec<f64>,
    /// `|F|` of flagellum 1 (whole resultant vector), normalised, counter-rotation.
    pub counter_force_bar: Vec<f64>,
    /// The same in co-rotation.
    pub co_force_bar: Vec<f64>,
    /// Isolated flagellum: signed `F_bar` (same for every `d`).
    pub isolated_thrust_bar: f64,
    /// Isolated flagellum: `|F|` normalised.
    pub isolated_force_bar: f64,
}

/// The flagellum of Fig. 5c, d: `R = 6.4 mm`, `lambda/l = 1/3`, `R/lambda = 0.2`, no shaft.
pub fn fig5_spacing_design() -> FlagellumDesign {
    normalised_design(6.4e-3, 1.0 / 3.0, 0.2, 0.0)
}

/// The `d/R` at which two parallel helices of `design` touch: `(2R + r0)/R`.
pub fn contact_d_over_r(design: &FlagellumDesign) -> f64 {
    (2.0 * design.helix_radius + design.filament_radius) / design.helix_radius
}

/// The `d/R` of Fig. 5c, d for `design`: 24 log-spaced values from just beyond contact
/// (`2R + r0`, at least 2.3) to 20, plus the paper robot's `d = 22 mm`, ascending.
pub fn fig5_spacing_grid(design: &FlagellumDesign) -> Vec<f64> {
    let min = contact_d_over_r(design);
    let mut d_over_r = logspace(2.3_f64.max(min * 1.01), 20.0, 24);
    d_over_r.push(22e-3 / design.helix_radius);
    d_over_r.sort_by(|a, b| a.total_cmp(b));
    d_over_r
}

/// Fig. 5c, d for `design` over `d_over_r`.
pub fn fig5_spacing(ctx: &FigureContext, design: &FlagellumDesign, d_over_r: &[f64]) -> Result<Fig5Spacing> {
    let r = design.helix_radius;
    let fs = thrust_scale(design, ctx.viscosity);
    let ts = torque_scale(design, ctx.viscosity);
    let rows: Vec<Result<(PairAverage, PairAverage)>> = d_over_r
        .par_iter()
        .map(|&x| {
            let counter = pair_average(design, x * r, ctx, [1.0, -1.0], ctx.phase_samples)?;
            let co = pair_average(design, x * r, ctx, [1.0, 1.0], ctx.phase_samples)?;
            Ok((counter, co))
        })
        .collect();
    let isolated = isolated_force(design, ctx)?;
    let mut out = Fig5Spacing {
        design: design.clone(),
        d_over_r: d_over_r.to_vec(),
        torque_bar: Vec::new(),
        torque_approx_bar: Vec::new(),
        counter_thrust_bar: Vec::new(),
        co_thrust_bar: Vec::new(),
        counter_force_bar: Vec::new(),
        co_force_bar: Vec::new(),
        isolated_thrust_bar: isolated.z / fs,
        isolated_force_bar: isolated.norm() / fs,
    };
    for row in rows {
        let (c, o) = row?;
        out.torque_bar.push(c.torque_y / ts);
        out.torque_approx_bar.push(c.torque_approx_y / ts);
        out.counter_thrust_bar.push(c.force[0].z / fs);
        out.co_thrust_bar.push(o.force[0].z / fs);
        out.counter_force_bar.push(c.force[0].norm() / fs);
        out.co_force_bar.push(o.force[0].norm() / fs);
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Fig. 6
// ---------------------------------------------------------------------------------------

/// The pivot model of `robot` counter-rotating at `omega` for `duration`.
pub fn pivot_model(ctx: &FigureContext, robot: &Robot, omega: f64, duration: f64, dt: f64) -> PivotModel {
    PivotModel {
        robot: robot.clone(),
        coupling: ctx.coupling,
        viscosity: ctx.viscosity,
        setup: PivotSetup::default(),
        spin: SpinSchedule::constant(&[omega, -omega]),
        time: TimeStepping {
            dt,
            duration,
            integrator: Integrator::Bdf2,
            output_every: 1,
        },
    }
}

fn direct(ctx: &FigureContext, model: &PivotModel) -> DirectLoads {
    DirectLoads::new(
        model.robot.clone(),
        ctx.model,
        ctx.viscosity,
        ctx.segment_length,
        LoadRequest {
            check_condition: false,
            ..model.load_request()
        },
    )
}

/// Simulated pitch history and analytic steady state of one counter-rotating run.
#[derive(Debug, Clone)]
pub struct PitchRun {
    /// `omega` (rad/s), `omega = (omega, -omega)`.
    pub omega: f64,
    /// Times (s).
    pub time: Vec<f64>,
    /// Pitch (rad).
    pub pitch: Vec<f64>,
    /// Mean pitch over the last period (rad).
    pub plateau: f64,
    /// Analytic steady pitch (rad), NaN when unreachable.
    pub steady: f64,
    /// Period-averaged exact torque (N m).
    pub torque: f64,
    /// Period-averaged thrust of each flagellum (N).
    pub thrust: Vec<f64>,
}

fn pitch_run(ctx: &FigureContext, robot: &Robot, omega: f64, duration: f64, dt: f64) -> Result<PitchRun> {
    let model = pivot_model(ctx, robot, omega, duration, dt);
    let mut loads = direct(ctx, &model);
    // The run follows the counter-rotating phase line: tabulated loads (equal to the
    // direct solve to rounding, tests/fast_paths.rs) make the time stepping cheap.
    let mut table = provider_for(loads.clone(), &model.spin, 64)?;
    let run = model.simulate(table.as_mut(), 0, &mut |_, _| {})?;
    let period = 2.0 * PI / omega.abs();
    let end = run.samples.last().map_or(0.0, |s| s.time);
    let last: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time > end - period + 1e-12)
        .map(|s| s.beta)
        .collect();
    let average = model.period_average(&mut loads, &[omega, -omega], ctx.phase_samples)?;
    let steady = model.steady_state(&average).map_or(f64::NAN, |s| s.pitch);
    Ok(PitchRun {
        omega,
        time: run.samples.iter().map(|s| s.time).collect(),
        pitch: run.samples.iter().map(|s| s.beta).collect(),
        plateau: last.iter().sum::<f64>() / last.len().max(1) as f64,
        steady,
        torque: average.torque_y,
        thrust: average.thrust,
    })
}

fn steady_pitch(ctx: &FigureContext, robot: &Robot, omega: f64) -> Result<(f64, f64)> {
    let model = pivot_model(ctx, robot, omega, 1.0, 0.01);
    let mut loads = direct(ctx, &model);
    let average = model.period_average(&mut loads, &[omega, -omega], ctx.phase_samples)?;
    Ok((
        model.steady_state(&average).map_or(f64::NAN, |s| s.pitch),
        average.torque_y,
    ))
}

/// Fig. 6: time series and steady pitches.
#[derive(Debug, Clone)]
pub struct Fig6Pitch {
    /// The runs of panels a, b (paper robot).
    pub runs: Vec<PitchRun>,
    /// Panel c: `R/lambda` at `l/R = 15`, `d/R = 3.5`, `R = 6.36 mm`.
    pub r_over_lambda: Vec<f64>,
    /// Panel c: steady pitch (rad).
    pub steady_vs_radius: Vec<f64>,
    /// Panel c: mean torque (N m).
    pub torque_vs_radius: Vec<f64>,
    /// Panel d: `lambda/l` at `R/lambda = 0.2`.
    pub lambda_over_l: Vec<f64>,
    /// Panel d: steady pitch (rad).
    pub steady_vs_length: Vec<f64>,
    /// Panel d: mean torque (N m).
    pub torque_vs_length: Vec<f64>,
    /// `omega` of panels c, d (rad/s).
    pub sweep_omega: f64,
}

/// What [`fig6_pitch`] computes.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig6Request {
    /// Spin rates of panels a, b (rad/s).
    pub omegas: Vec<f64>,
    /// Duration of the runs (s).
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// Run panels a, b.
    pub runs: bool,
    /// Panel c values of `R/lambda`.
    pub r_over_lambda: Vec<f64>,
    /// Panel d values of `lambda/l`.
    pub lambda_over_l: Vec<f64>,
}

impl Default for Fig6Request {
    fn default() -> Self {
        Fig6Request {
            // The paper's 6.28 rad/s is one turn per second.
            omegas: vec![std::f64::consts::TAU, 10.47, 14.66, 18.85, 20.94],
            duration: 20.0,
            dt: 0.01,
            runs: true,
            // The experiments' ranges: lambda 15.9-63.6 mm, l 63.6-127.2 mm at R = 6.36 mm.
            r_over_lambda: linspace(0.1, 0.4, 10),
            lambda_over_l: linspace(0.25, 0.5, 10),
        }
    }
}

/// Fig. 6 on the paper's robot (`R = 6.36 mm`, `lambda/l = 1/3`, `R/lambda = 0.2`, `d/R = 3.46`).
pub fn fig6_pitch(ctx: &FigureContext, request: &Fig6Request) -> Result<Fig6Pitch> {
    let robot = Robot::paper();
    let runs: Vec<Result<PitchRun>> = if request.runs {
        request
            .omegas
            .par_iter()
            .map(|&w| pitch_run(ctx, &robot, w, request.duration, request.dt))
            .collect()
    } else {
        Vec::new()
    };
    let runs = runs.into_iter().collect::<Result<Vec<_>>>()?;
    let paper_design = FlagellumDesign::paper();
    let r = paper_design.helix_radius;
    let omega = 20.9;
    let spacing = 3.5 * r;
    let radius: Vec<Result<(f64, f64)>> = request
        .r_over_lambda
        .par_iter()
        .map(|&x| {
            let mut design = paper_design.clone();
            design.pitch = r / x;
            design.axial_length = 15.0 * r;
            steady_pitch(ctx, &robot_with(&design, spacing), omega)
        })
        .collect();
    let length: Vec<Result<(f64, f64)>> = request
        .lambda_over_l
        .par_iter()
        .map(|&x| {
            let mut design = paper_design.clone();
            design.pitch = r / 0.2;
            design.axial_length = design.pitch / x;
            steady_pitch(ctx, &robot_with(&design, spacing), omega)
        })
        .collect();
    let radius = radius.into_iter().collect::<Result<Vec<_>>>()?;
    let length = length.into_iter().collect::<Result<Vec<_>>>()?;
    Ok(Fig6Pitch {
        runs,
        r_over_lambda: request.r_over_lambda.clone(),
        steady_vs_radius: radius.iter().map(|v| v.0).collect(),
        torque_vs_radius: radius.iter().map(|v| v.1).collect(),
        lambda_over_l: request.lambda_over_l.clone(),
        steady_vs_length: length.iter().map(|v| v.0).collect(),
        torque_vs_length: length.iter().map(|v| v.1).collect(),
        sweep_omega: omega,
    })
}

// ---------------------------------------------------------------------------------------
// Fig. RSS a.2
// ---------------------------------------------------------------------------------------

/// Fig. RSS a.2: normalised force components of each flagellum against time.
#[derive(Debug, Clone)]
pub struct FigRssForces {
    /// Spin rates (rad/s).
    pub omega: [f64; 2],
    /// Period `2 pi / |omega|` (s).
    pub period: f64,
    /// Times (s).
    pub time: Vec<f64>,
    /// `force_bar[i][c]`: normalised force component `c` (x, y, z) on the body from
    /// flagellum `i`, per time.
    pub force_bar: [[Vec<f64>; 3]; 2],
    /// Dimensional forces (N), same layout.
    pub force: [[Vec<f64>; 3]; 2],
}

/// Fig. RSS a.2 for the paper robot at `d = 0.022 m`, `omega = (1, -1)`, over `periods`.
pub fn fig_rss_forces(
    ctx: &FigureContext,
    periods: usize,
    samples_per_period: usize,
) -> Result<FigRssForces> {
    let robot = Robot::paper();
    let omega = [1.0, -1.0];
    let period = 2.0 * PI;
    let n = periods * samples_per_period + 1;
    let times: Vec<f64> = (0..n)
        .map(|k| period * k as f64 / samples_per_period as f64)
        .collect();
    let request = LoadRequest {
        reference: Vec3::zeros(),
        resistance: false,
        check_condition: false,
    };
    // The loads repeat every period: compute one period, then tile it exactly.
    let one: Vec<Result<Vec<Vec3>>> = (0..samples_per_period)
        .into_par_iter()
        .map(|k| {
            let t = times[k];
            let phase = robot.phase_after(&[omega[0] * t, omega[1] * t]);
            let r = phase_response(
                &robot,
                &ctx.model,
                ctx.viscosity,
                ctx.segment_length,
                &phase,
                &request,
            )?;
            Ok(r.loads(&omega).force)
        })
        .collect();
    let one = one.into_iter().collect::<Result<Vec<_>>>()?;
    let scale = thrust_scale(&FlagellumDesign::paper(), ctx.viscosity);
    let mut force: [[Vec<f64>; 3]; 2] = Default::default();
    let mut force_bar: [[Vec<f64>; 3]; 2] = Default::default();
    for k in 0..n {
        let f = &one[k % samples_per_period];
        for i in 0..2 {
            for c in 0..3 {
                force[i][c].push(f[i][c]);
                force_bar[i][c].push(f[i][c] / scale);
            }
        }
    }
    Ok(FigRssForces {
        omega,
        period,
        time: times,
        force_bar,
        force,
    })
}

// ---------------------------------------------------------------------------------------
// Fig. 7
// ---------------------------------------------------------------------------------------

/// Fig. 7: thrust against `omega`, the fitted slopes and the controlled pitch.
#[derive(Debug, Clone)]
pub struct Fig7Control {
    /// Rates of the fit (rad/s), counter-rotation `(omega, -omega)`.
    pub omegas: Vec<f64>,
    /// Period-averaged thrust of each flagellum (N).
    pub thrust: [Vec<f64>; 2],
    /// Period-averaged exact torque (N m).
    pub torque: Vec<f64>,
    /// Slopes through the origin of thrust against the flagellum's own rate (N s/rad).
    pub thrust_slope: [f64; 2],
    /// `R^2` of the fits through the origin.
    pub r_squared: [f64; 2],
    /// Torque per unit differential rate `G` (N m s/rad).
    pub torque_gain: f64,
    /// Righting stiffness `m g r_m` (N m).
    pub stiffness: f64,
    /// Reference pitch (rad).
    pub beta_ref: f64,
    /// Open-loop steady-state inverse `u = k sin(beta_ref) / G` (rad/s).
    pub omega_ref: f64,
    /// Steady pitch at the paper's stated 201.6 rpm (rad).
    pub beta_at_paper_rpm: f64,
    /// Controlled run at `omega_ref`: time (s) and pitch (rad).
    pub time: Vec<f64>,
    /// Pitch (rad) of the controlled run.
    pub pitch: Vec<f64>,
    /// Pitch (rad) of the run at the paper's 201.6 rpm, same times.
    pub pitch_paper_rpm: Vec<f64>,
    /// Cross-check: `k sin(beta_ref) / G` with this figure's own fit of `G` (rad/s).
    pub omega_ref_fit: f64,
    /// The paper's linear formula `K u d = k beta_ref` with our `K` (rpm).
    pub paper_formula_rpm: f64,
    /// The same with the paper's `K = 6e-4 N s/rad` (rpm).
    pub paper_formula_paper_k_rpm: f64,
    /// Which inverse produced `omega_ref`.
    pub method: &'static str,
}

/// Slope through the origin and its `R^2` (about zero, as for a fit without intercept).
pub fn fit_through_origin(x: &[f64], y: &[f64]) -> (f64, f64) {
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let sxx: f64 = x.iter().map(|a| a * a).sum();
    let k = sxy / sxx;
    let ss_res: f64 = x.iter().zip(y).map(|(a, b)| (b - k * a).powi(2)).sum();
    let ss_tot: f64 = y.iter().map(|b| b * b).sum();
    (k, 1.0 - ss_res / ss_tot)
}

/// The paper's stated rpm for `beta_ref = 35 deg` (compared, never used as an input).
pub const PAPER_CONTROL_RPM: f64 = 201.6;

/// Fig. 7 on the paper robot.
pub fn fig7_control(
    ctx: &FigureContext,
    omegas: &[f64],
    beta_ref: f64,
    duration: f64,
    dt: f64,
) -> Result<Fig7Control> {
    let robot = Robot::paper();
    let rows: Vec<Result<([f64; 2], f64)>> = omegas
        .par_iter()
        .map(|&w| {
            let model = pivot_model(ctx, &robot, w, 1.0, dt);
            let mut loads = direct(ctx, &model);
            let a = model.period_average(&mut loads, &[w, -w], ctx.phase_samples)?;
            Ok(([a.thrust[0], a.thrust[1]], a.torque_y))
        })
        .collect();
    let rows = rows.into_iter().collect::<Result<Vec<_>>>()?;
    let t1: Vec<f64> = rows.iter().map(|r| r.0[0]).collect();
    let t2: Vec<f64> = rows.iter().map(|r| r.0[1]).collect();
    let torque: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let own2: Vec<f64> = omegas.iter().map(|w| -w).collect();
    let (k1, r1) = fit_through_origin(omegas, &t1);
    let (k2, r2) = fit_through_origin(&own2, &t2);
    let (g, _) = fit_through_origin(omegas, &torque);
    let stiffness = robot.head.righting_stiffness();
    // The control module's open-loop inverse with its identified gains; the motor range is
    // reported beside it, not imposed (the paper's 35 deg lies beyond it).
    let identified = {
        let model = pivot_model(ctx, &robot, omegas[omegas.len() - 1], 1.0, dt);
        let mut loads = direct(ctx, &model);
        crate::control::Identification::identify(
            &model,
            &mut loads,
            &crate::control::Actuation::paper(),
            omegas,
            ctx.phase_samples,
        )?
    };
    let unlimited = crate::control::MotorLimits {
        max_spin_rate: f64::INFINITY,
        max_spin_acceleration: f64::INFINITY,
        f_max: None,
    };
    let solution =
        crate::control::inverse::solve(&identified, stiffness, robot.pair_spacing(), beta_ref, &unlimited)?;
    let u = solution.omega[0];
    let paper_omega = PAPER_CONTROL_RPM * 2.0 * PI / 60.0;
    let beta_at_paper = (g * paper_omega / stiffness).clamp(-1.0, 1.0).asin();
    let sims: Vec<Result<PitchRun>> = [u, paper_omega]
        .par_iter()
        .map(|&w| pitch_run(ctx, &robot, w, duration, dt))
        .collect();
    let mut sims = sims.into_iter().collect::<Result<Vec<_>>>()?;
    let paper_run = sims.pop().expect("two runs");
    let run = sims.pop().expect("two runs");
    Ok(Fig7Control {
        omegas: omegas.to_vec(),
        thrust: [t1, t2],
        torque,
        thrust_slope: [k1, k2],
        r_squared: [r1, r2],
        torque_gain: g,
        stiffness,
        beta_ref,
        omega_ref: u,
        beta_at_paper_rpm: beta_at_paper,
        time: run.time,
        pitch: run.pitch,
        pitch_paper_rpm: paper_run.pitch,
        omega_ref_fit: stiffness * beta_ref.sin() / g,
        paper_formula_rpm: solution.rpm_paper_formula.unwrap_or(f64::NAN),
        paper_formula_paper_k_rpm: solution.rpm_paper_formula_paper_k.unwrap_or(f64::NAN),
        method: "flagella::control::inverse::solve: open-loop steady-state inverse k sin(beta_ref) = G u",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origin_fit_is_exact_on_a_line() {
        let x = [1.0, 2.0, 3.0];
        let y = [2.0, 4.0, 6.0];
        let (k, r2) = fit_through_origin(&x, &y);
        assert!((k - 2.0).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normalised_design_matches_ratios() {
        let d = normalised_design(6.4e-3, 0.025, 0.025, 0.0);
        assert!((d.axial_length / d.helix_radius - 1600.0).abs() < 1e-9);
        let d = normalised_design(6.4e-3, 0.4, 0.4, 0.0);
        assert!((d.axial_length / d.helix_radius - 6.25).abs() < 1e-9);
    }
}
