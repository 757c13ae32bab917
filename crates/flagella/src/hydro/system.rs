//! One interface over the hydrodynamic models: prepare once for a configuration of
//! filaments, then map node velocities to force densities for any number of motions.
//!
//! For RSS the preparation assembles `A` over all filaments and factorises it (LU with
//! partial pivoting); each motion is then two triangular solves, `F = A^-1 (8 pi mu U)`.
//! For RFT the preparation computes the local drag tensors. Either way the result is the
//! force density on the fluid at every node, filament by filament.

use super::linear::LuFactor;
use super::rft::RftCoefficients;
use super::{rss, totals};
use crate::geometry::Filament;
use crate::{FlagellaError, Mat3, Result, Vec3};
use faer::{Mat, Par};
use std::f64::consts::PI;

/// The regularization parameter `eps` of RSS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Regularization {
    /// The same `eps` (m) for every segment.
    Absolute(f64),
    /// `eps = factor * r`, `r` the local filament radius at the segment midpoint. The paper
    /// uses 1.031; slender-body matching gives `sqrt(e) = 1.6487`.
    RadiusFactor(f64),
}

impl Regularization {
    /// The slender-body choice `eps = sqrt(e) r`.
    pub fn slender_body() -> Self {
        Regularization::RadiusFactor(std::f64::consts::E.sqrt())
    }

    /// The paper's choice `eps = 1.031 r`.
    pub fn paper() -> Self {
        Regularization::RadiusFactor(1.031)
    }

    /// `eps` for a segment of local radius `radius`.
    pub fn epsilon(&self, radius: f64) -> f64 {
        match *self {
            Regularization::Absolute(eps) => eps,
            Regularization::RadiusFactor(factor) => factor * radius,
        }
    }
}

/// Options of the RSS model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RssOptions {
    /// Regularization.
    pub regularization: Regularization,
    /// Add the rotlet torque of spin about the tangent (a local correction).
    pub rotlet_correction: bool,
    /// Estimate the condition number after factorising and refuse above `max_condition`.
    pub check_condition: bool,
    /// Largest acceptable estimated 1-norm condition number.
    pub max_condition: f64,
    /// Memory the dense system may take (bytes); `None`: [`crate::limits::memory_limit`].
    pub max_memory: Option<f64>,
}

impl Default for RssOptions {
    fn default() -> Self {
        RssOptions {
            regularization: Regularization::paper(),
            rotlet_correction: false,
            check_condition: true,
            max_condition: 1e10,
            max_memory: None,
        }
    }
}

/// A hydrodynamic model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HydroModel {
    /// Regularized Stokeslet Segments with all long-range interactions.
    Rss(RssOptions),
    /// Resistive force theory.
    Rft(RftCoefficients),
}

impl HydroModel {
    /// The config word of the model: `rss`, `rft-gray-hancock` or `rft-lighthill`.
    pub fn name(&self) -> &'static str {
        match self {
            HydroModel::Rss(_) => "rss",
            HydroModel::Rft(RftCoefficients::GrayHancock) => "rft-gray-hancock",
            HydroModel::Rft(RftCoefficients::Lighthill) => "rft-lighthill",
        }
    }

    /// Whether the rotlet correction is applied.
    pub fn rotlet_correction(&self) -> bool {
        matches!(self, HydroModel::Rss(o) if o.rotlet_correction)
    }
}

enum Solver {
    Rss { lu: LuFactor, condition: Option<f64> },
    Rft { drag: Vec<Mat3> },
}

/// A model prepared for one configuration of filaments.
pub struct HydroSystem {
    model: HydroModel,
    viscosity: f64,
    filaments: Vec<Filament>,
    offsets: Vec<usize>,
    solver: Solver,
}

impl HydroSystem {
    /// Prepares `model` for `filaments` in a fluid of the given viscosity (Pa s). `par` is the
    /// parallelism of the dense factorisation (`Par::Seq` inside parallel sweeps).
    pub fn new(model: &HydroModel, filaments: &[Filament], viscosity: f64, par: Par) -> Result<Self> {
        crate::error::require_positive("fluid.viscosity", viscosity)?;
        let offsets = rss::node_offsets(filaments);
        let solver = match model {
            HydroModel::Rss(options) => {
                let epsilon = segment_epsilons(filaments, &options.regularization)?;
                check_size(filaments, &epsilon, options)?;
                let a = rss::assemble(filaments, &epsilon);
                let lu = LuFactor::new(a, par)?;
                let condition = if options.check_condition {
                    let c = lu.condition_estimate();
                    if c.is_nan() || c > options.max_condition {
                        let ratio = min_length_over_epsilon(filaments, &epsilon);
                        return Err(crate::error::SolveError::IllConditioned {
                            condition: c,
                            limit: options.max_condition,
                            ratio,
                            min_ratio: 0.5,
                        }
                        .into());
                    }
                    Some(c)
                } else {
                    None
                };
                Solver::Rss { lu, condition }
            }
            HydroModel::Rft(coefficients) => {
                let mut drag = Vec::with_capacity(*offsets.last().unwrap_or(&0));
                for f in filaments {
                    drag.extend(coefficients.drag_tensors(f, viscosity)?);
                }
                Solver::Rft { drag }
            }
        };
        Ok(HydroSystem {
            model: *model,
            viscosity,
            filaments: filaments.to_vec(),
            offsets,
            solver,
        })
    }

    /// The model.
    pub fn model(&self) -> &HydroModel {
        &self.model
    }

    /// The viscosity (Pa s).
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }

    /// The filaments the system was prepared for.
    pub fn filaments(&self) -> &[Filament] {
        &self.filaments
    }

    /// Total number of nodes.
    pub fn node_count(&self) -> usize {
        *self.offsets.last().unwrap_or(&0)
    }

    /// Estimated 1-norm condition number of the RSS matrix (None for RFT or if not checked).
    pub fn condition_estimate(&self) -> Option<f64> {
        match &self.solver {
            Solver::Rss { condition, .. } => *condition,
            Solver::Rft { .. } => None,
        }
    }

    /// Force densities on the fluid (N/m) for each of several sets of node velocities
    /// (m/s), each given filament by filament. One factorisation serves all of them.
    pub fn force_densities_multi(&self, velocities: &[Vec<Vec<Vec3>>]) -> Vec<Vec<Vec<Vec3>>> {
        let n = self.node_count();
        match &self.solver {
            Solver::Rss { lu, .. } => {
                let scale = 8.0 * PI * self.viscosity;
                let mut rhs = Mat::<f64>::zeros(3 * n, velocities.len());
                for (col, set) in velocities.iter().enumerate() {
                    for (fi, filament_velocities) in set.iter().enumerate() {
                        for (k, u) in filament_velocities.iter().enumerate() {
                            let row = 3 * (self.offsets[fi] + k);
                            for c in 0..3 {
                                rhs[(row + c, col)] = scale * u[c];
                            }
                        }
                    }
                }
                lu.solve_in_place(rhs.as_mut());
                (0..velocities.len())
                    .map(|col| {
                        self.filaments
                            .iter()
                            .enumerate()
                            .map(|(fi, f)| {
                                (0..f.node_count())
                                    .map(|k| {
                                        let row = 3 * (self.offsets[fi] + k);
                                        Vec3::new(rhs[(row, col)], rhs[(row + 1, col)], rhs[(row + 2, col)])
                                    })
                                    .collect()
                            })
                            .collect()
                    })
                    .collect()
            }
            Solver::Rft { drag } => velocities
                .iter()
                .map(|set| {
                    set.iter()
                        .enumerate()
                        .map(|(fi, filament_velocities)| {
                            filament_velocities
                                .iter()
                                .enumerate()
                                .map(|(k, u)| drag[self.offsets[fi] + k] * u)
                                .collect()
                        })
                        .collect()
                })
                .collect(),
        }
    }

    /// Force densities on the fluid for one set of node velocities.
    pub fn force_densities(&self, velocities: &[Vec<Vec3>]) -> Vec<Vec<Vec3>> {
        self.force_densities_multi(&[velocities.to_vec()])
            .pop()
            .unwrap_or_default()
    }

    /// Node velocities of a rigid motion `u = U + Omega x (x - about)` of every filament.
    pub fn rigid_velocities(&self, velocity: &Vec3, angular_velocity: &Vec3, about: &Vec3) -> Vec<Vec<Vec3>> {
        self.filaments
            .iter()
            .map(|f| {
                f.nodes
                    .iter()
                    .map(|x| velocity + angular_velocity.cross(&(x - about)))
                    .collect()
            })
            .collect()
    }

    /// Total force and torque about `about` on the fluid from filament `index` with the given
    /// force densities, including the rotlet torque of `angular_velocity` when the model
    /// applies the correction.
    pub fn filament_totals(
        &self,
        index: usize,
        density: &[Vec3],
        about: &Vec3,
        angular_velocity: &Vec3,
    ) -> (Vec3, Vec3) {
        let f = &self.filaments[index];
        let force = totals::total_force(f, density);
        let mut torque = totals::total_torque(f, density, about);
        if self.model.rotlet_correction() {
            torque += totals::rotlet_torque(f, angular_velocity, self.viscosity);
        }
        (force, torque)
    }

    /// Total force and torque about `about` on the fluid from every filament with the given
    /// force densities (one set per filament), rigid rotation `angular_velocity` for the
    /// rotlet correction.
    pub fn totals(&self, densities: &[Vec<Vec3>], about: &Vec3, angular_velocity: &Vec3) -> (Vec3, Vec3) {
        let mut force = Vec3::zeros();
        let mut torque = Vec3::zeros();
        for (i, density) in densities.iter().enumerate() {
            let (f, t) = self.filament_totals(i, density, about, angular_velocity);
            force += f;
            torque += t;
        }
        (force, torque)
    }
}

/// Regularization of every segment of every filament, validated.
pub fn segment_epsilons(filaments: &[Filament], regularization: &Regularization) -> Result<Vec<Vec<f64>>> {
    match *regularization {
        Regularization::Absolute(eps) => {
            crate::error::require_positive("discretization.epsilon", eps)?;
        }
        Regularization::RadiusFactor(factor) => {
            crate::error::require_positive("discretization.epsilon_factor", factor)?;
        }
    }
    Ok(filaments
        .iter()
        .map(|f| {
            f.segment_radius
                .iter()
                .map(|&r| regularization.epsilon(r))
                .collect()
        })
        .collect())
}

/// Below this segment length over regularization the RSS matrix is numerically singular
/// (condition number beyond 1e16 for the paper's flagellum, docs/model.md section 2):
/// refused before anything is assembled when the condition is checked.
pub const MIN_LENGTH_OVER_EPSILON: f64 = 0.1;

/// The size checks made before assembling: the node count, the memory of the dense matrix
/// (`8 (3N)^2` bytes, factorised in place) and, when the condition is checked, the
/// segment length over the regularization.
fn check_size(filaments: &[Filament], epsilon: &[Vec<f64>], options: &RssOptions) -> Result<()> {
    let nodes: usize = filaments.iter().map(Filament::node_count).sum();
    if nodes > crate::limits::MAX_NODES {
        return Err(FlagellaError::invalid(
            "discretization.segment_length",
            format!("{nodes} nodes"),
            format!(
                "at most {} nodes in one system: use longer segments",
                crate::limits::MAX_NODES
            ),
        ));
    }
    let bytes = 8.0 * (3.0 * nodes as f64).powi(2);
    let limit = options.max_memory.unwrap_or_else(crate::limits::memory_limit);
    // The matrix grows like 1/segment_length^2: the longest segment that fits.
    let scale = (bytes / limit).sqrt();
    crate::limits::require_memory(
        &format!("the dense RSS matrix of {nodes} nodes"),
        bytes,
        limit,
        "discretization.segment_length",
        &format!("use segments about {scale:.2} times longer, or fewer or shorter filaments"),
    )?;
    if options.check_condition {
        let ratio = min_length_over_epsilon(filaments, epsilon);
        if ratio < MIN_LENGTH_OVER_EPSILON {
            return Err(FlagellaError::invalid(
                "discretization.segment_length",
                format!("segment length / epsilon = {ratio:.3e}"),
                format!(
                    "below {MIN_LENGTH_OVER_EPSILON} the RSS matrix is numerically singular: use segments at \
                     least 0.5 epsilon long, or a smaller epsilon"
                ),
            ));
        }
    }
    Ok(())
}

fn min_length_over_epsilon(filaments: &[Filament], epsilon: &[Vec<f64>]) -> f64 {
    filaments
        .iter()
        .zip(epsilon)
        .flat_map(|(f, e)| (0..f.segment_count()).map(move |k| f.segment_length(k) / e[k]))
        .fold(f64::INFINITY, f64::min)
}
