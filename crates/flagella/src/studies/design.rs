//! Loads of an isolated flagellum and of the paper's pair for the design-space studies
//! (paper Fig. 5): the RSS path uses the fast pair solver of [`crate::hydro::pair`] (one
//! factorisation per geometry); RFT has no interaction, so its "pair" is two isolated
//! flagella.

use crate::body::FlagellumDesign;
use crate::geometry::Shape;
use crate::hydro::pair::{PairLoads, PairSolver, PairWorkspace, MAP_TOLERANCE};
use crate::hydro::{totals, HydroModel, HydroSystem};
use crate::{FlagellaError, Result, Vec3};
use faer::Par;

/// The loads of an isolated flagellum and of the pair, from one factorisation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DesignPoint {
    /// Thrust on the body of one isolated flagellum per unit omega (N s/rad).
    pub isolated_thrust: f64,
    /// The pair's loads.
    pub pair: PairLoads,
    /// Nodes per flagellum.
    pub nodes: usize,
}

/// Angular velocity per unit spin rate of a flagellum along `+z_B` (the body's convention,
/// [`crate::body::Flagellum::spin_axis`]).
fn spin_axis() -> Vec3 {
    -Vec3::z()
}

/// The fast pair solver of `design` with axes `spacing` apart.
fn pair_solver(
    design: &FlagellumDesign,
    spacing: f64,
    options: &crate::hydro::RssOptions,
    viscosity: f64,
    segment_length: f64,
) -> Result<PairSolver> {
    PairSolver::with_solver(
        &design.helix(Vec3::zeros(), 0.0),
        spacing,
        options.regularization,
        viscosity,
        segment_length,
        spin_axis(),
        options.solver,
    )
}

/// Thrust on the body of one isolated flagellum per unit omega (N s/rad), any model.
pub fn isolated_thrust_coefficient(
    design: &FlagellumDesign,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
) -> Result<f64> {
    match model {
        HydroModel::Rss(options) => Ok(pair_solver(
            design,
            4.0 * design.helix_radius,
            options,
            viscosity,
            segment_length,
        )?
        .isolated_thrust()?),
        HydroModel::Rft(_) => {
            Ok(
                isolated_spin_loads(design, model, viscosity, segment_length, Vec3::zeros(), 1.0)?
                    .0
                    .z,
            )
        }
    }
}

/// Force and torque about the origin on the body (N, N m) of one flagellum standing alone with
/// its axis through `axis`, spinning at `omega` (any model; no interaction), and its nodes.
fn isolated_spin_loads(
    design: &FlagellumDesign,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    axis: Vec3,
    omega: f64,
) -> Result<(Vec3, Vec3, usize)> {
    let f = Shape::Helix(design.helix(axis, 0.0)).discretize(segment_length, "flagellum")?;
    let system = HydroSystem::new(model, std::slice::from_ref(&f), viscosity, Par::Seq)?;
    let spin = omega * spin_axis();
    let v = vec![f
        .nodes
        .iter()
        .map(|p| spin.cross(&(p - axis)))
        .collect::<Vec<_>>()];
    let d = system.force_densities(&v)?;
    Ok((
        -totals::total_force(&f, &d[0]),
        -totals::total_torque(&f, &d[0], &Vec3::zeros()),
        f.node_count(),
    ))
}

/// Isolated thrust and pair loads from one factorisation (RSS) or directly (RFT).
pub fn design_point(
    design: &FlagellumDesign,
    spacing: f64,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    signs: [f64; 2],
    phase_samples: usize,
) -> Result<DesignPoint> {
    design_point_in(
        design,
        spacing,
        model,
        viscosity,
        segment_length,
        signs,
        phase_samples,
        &mut PairWorkspace::default(),
    )
}

/// [`design_point`] with the pair's cross blocks in `workspace` (reused from point to point
/// of a map: [`PairWorkspace`]); the same results, bit for bit.
pub fn design_point_in(
    design: &FlagellumDesign,
    spacing: f64,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    signs: [f64; 2],
    phase_samples: usize,
    workspace: &mut PairWorkspace,
) -> Result<DesignPoint> {
    let min_spacing = 2.0 * design.helix_radius + design.filament_radius;
    if spacing <= min_spacing {
        return Err(FlagellaError::invalid(
            "flagella.spacing",
            spacing,
            format!("must exceed 2 helix_radius + filament_radius = {min_spacing:.4e} m"),
        ));
    }
    match model {
        HydroModel::Rss(options) => {
            let solver = pair_solver(design, spacing, options, viscosity, segment_length)?;
            Ok(DesignPoint {
                isolated_thrust: solver.isolated_thrust()?,
                pair: solver.pair_loads_in(signs, phase_samples, MAP_TOLERANCE, workspace)?,
                nodes: solver.nodes(),
            })
        }
        HydroModel::Rft(_) => {
            let isolated = isolated_thrust_coefficient(design, model, viscosity, segment_length)?;
            // No interaction: each flagellum alone; the torque of the pair about the midpoint.
            let mut torque = 0.0;
            let mut thrust = [0.0; 2];
            let mut nodes = 0;
            for j in 0..2 {
                let x = if j == 0 { 0.5 * spacing } else { -0.5 * spacing };
                let (force, moment, count) = isolated_spin_loads(
                    design,
                    model,
                    viscosity,
                    segment_length,
                    Vec3::new(x, 0.0, 0.0),
                    signs[j],
                )?;
                nodes = count;
                thrust[j] = force.z;
                torque += moment.y;
            }
            Ok(DesignPoint {
                isolated_thrust: isolated,
                pair: PairLoads {
                    thrust,
                    torque_y: torque,
                    torque_amplitude: 0.0,
                    iterations: 0,
                    solves: 0,
                },
                nodes,
            })
        }
    }
}
