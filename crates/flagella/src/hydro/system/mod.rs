//! One interface over the hydrodynamic models: prepare once for a configuration of
//! filaments, then map node velocities to force densities for any number of motions.
//!
//! For RSS the preparation assembles `A` over all filaments and factorises it (LU with
//! partial pivoting); each motion is then two triangular solves, `F = A^-1 (8 pi mu U)`.
//! For RFT the preparation computes the local drag tensors. Either way the result is the
//! force density on the fluid at every node, filament by filament.

mod build;

use super::coupling::ExactlyPreconditioned;
use super::hmatrix::HMatrixStats;
use super::krylov::{self, GmresOptions, LinearOperator};
use super::linear::LuFactor;
use super::precondition::BlockJacobi;
use super::rft::RftCoefficients;
use super::solver::{self, HydroTiming, SolverChoice, SolverKind};
use super::{rss, totals};
use crate::error::SolveError;
use crate::geometry::Filament;
use crate::{FlagellaError, Mat3, Result, Vec3};
use build::{dense_solver, fast_solver, iterative_solver};
pub use build::{
    FAST_PRECONDITIONER_NODES, MAX_PRECONDITIONER_BLOCK_NODES, OVER_RESOLVED_LENGTH_OVER_EPSILON,
    STRETCH_MIN_LENGTH_OVER_EPSILON, STRETCH_NODES, STRETCH_OVERLAP_EPSILONS,
};
use faer::{Mat, MatMut, MatRef, Par};
use std::f64::consts::PI;
use std::sync::Mutex;
use std::time::Instant;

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
    /// Estimate the condition number after factorising and refuse above `max_condition`
    /// (dense solver only).
    pub check_condition: bool,
    /// Largest acceptable estimated 1-norm condition number.
    pub max_condition: f64,
    /// Memory the system may take (bytes); `None`: [`crate::limits::memory_limit`].
    pub max_memory: Option<f64>,
    /// The linear solver.
    pub solver: SolverChoice,
    /// Relative residual of the iterative solvers (and accuracy of the fast operator).
    pub tolerance: f64,
}

/// The default relative tolerance of the iterative and fast solvers.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

impl Default for RssOptions {
    fn default() -> Self {
        RssOptions {
            regularization: Regularization::paper(),
            rotlet_correction: false,
            check_condition: true,
            max_condition: 1e10,
            max_memory: None,
            solver: SolverChoice::Auto,
            tolerance: DEFAULT_TOLERANCE,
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
    Dense {
        lu: LuFactor,
        condition: Option<f64>,
    },
    Krylov {
        kind: SolverKind,
        condition: Option<f64>,
        form: KrylovForm,
        options: GmresOptions,
        compression: Option<HMatrixStats>,
    },
    Rft {
        drag: Vec<Mat3>,
    },
}

/// The system GMRES solves.
enum KrylovForm {
    /// `A` and a preconditioner `M`: GMRES on `A M^-1`.
    Preconditioned {
        operator: Box<dyn LinearOperator + Send + Sync>,
        preconditioner: BlockJacobi,
    },
    /// `A D^-1 = I + C D^-1` with the exact filament blocks `D` (whole filaments, each
    /// factorised): the same operator without the self products.
    ExactBlocks(Box<ExactlyPreconditioned>),
}

impl KrylovForm {
    /// The preconditioner's blocks.
    fn blocks(&self) -> &BlockJacobi {
        match self {
            KrylovForm::Preconditioned { preconditioner, .. } => preconditioner,
            KrylovForm::ExactBlocks(operator) => operator.blocks(),
        }
    }

    /// Solves `A x = b` by GMRES; `x` holds the initial guesses on entry.
    fn solve(
        &self,
        b: MatRef<'_, f64>,
        x: MatMut<'_, f64>,
        options: &GmresOptions,
    ) -> Result<krylov::GmresStats> {
        match self {
            KrylovForm::Preconditioned {
                operator,
                preconditioner,
            } => krylov::gmres(operator.as_ref(), preconditioner, b, x, options),
            KrylovForm::ExactBlocks(operator) => operator.solve(b, x, options),
        }
    }
}

/// A model prepared for one configuration of filaments.
pub struct HydroSystem {
    model: HydroModel,
    viscosity: f64,
    filaments: Vec<Filament>,
    offsets: Vec<usize>,
    solver: Solver,
    timing: Mutex<HydroTiming>,
    iterations: Mutex<usize>,
}

impl HydroSystem {
    /// Prepares `model` for `filaments` in a fluid of the given viscosity (Pa s). `par` is the
    /// parallelism of the LU factorisations (the dense matrix, or the preconditioner's blocks
    /// when there are fewer of them than threads; `Par::Seq` inside parallel sweeps). The
    /// result does not depend on it.
    pub fn new(model: &HydroModel, filaments: &[Filament], viscosity: f64, par: Par) -> Result<Self> {
        crate::error::require_positive("fluid.viscosity", viscosity)?;
        let offsets = rss::node_offsets(filaments);
        let mut timing = HydroTiming::default();
        let solver = match model {
            HydroModel::Rss(options) => {
                let epsilon = segment_epsilons(filaments, &options.regularization)?;
                let nodes = *offsets.last().unwrap_or(&0);
                let limit = options.max_memory.unwrap_or_else(crate::limits::memory_limit);
                let dense_fits = 8.0 * (3.0 * nodes as f64).powi(2) <= limit;
                let ratio = min_length_over_epsilon(filaments, &epsilon);
                let kind = options.solver.resolve(nodes, ratio, dense_fits);
                check_size(filaments, &epsilon, options, kind)?;
                match kind {
                    SolverKind::Dense => dense_solver(filaments, &epsilon, options, par, &mut timing)?,
                    SolverKind::Iterative => {
                        iterative_solver(filaments, &epsilon, &offsets, options, par, &mut timing)?
                    }
                    SolverKind::Fast => fast_solver(filaments, &epsilon, options, par, &mut timing)?,
                }
            }
            HydroModel::Rft(coefficients) => {
                let mut drag = Vec::with_capacity(*offsets.last().unwrap_or(&0));
                for f in filaments {
                    drag.extend(coefficients.drag_tensors(f, viscosity)?);
                }
                Solver::Rft { drag }
            }
        };
        timing.total = timing.assemble + timing.factor;
        Ok(HydroSystem {
            model: *model,
            viscosity,
            filaments: filaments.to_vec(),
            offsets,
            solver,
            timing: Mutex::new(timing),
            iterations: Mutex::new(0),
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

    /// Estimated 1-norm condition number of the RSS matrix (dense solver), or the largest
    /// of its preconditioner blocks (iterative solvers: a lower bound); None for RFT or if
    /// not checked.
    pub fn condition_estimate(&self) -> Option<f64> {
        match &self.solver {
            Solver::Dense { condition, .. } | Solver::Krylov { condition, .. } => *condition,
            Solver::Rft { .. } => None,
        }
    }

    /// The linear solver in use (None for RFT).
    pub fn solver(&self) -> Option<SolverKind> {
        match &self.solver {
            Solver::Dense { .. } => Some(SolverKind::Dense),
            Solver::Krylov { kind, .. } => Some(*kind),
            Solver::Rft { .. } => None,
        }
    }

    /// What the fast solver's hierarchical matrix holds (None for the other solvers).
    pub fn compression(&self) -> Option<HMatrixStats> {
        match &self.solver {
            Solver::Krylov { compression, .. } => *compression,
            _ => None,
        }
    }

    /// The iterative solvers' preconditioner: its blocks and its distinct factorisations
    /// (fewer when blocks are congruent); None for the other solvers.
    pub fn preconditioner_blocks(&self) -> Option<(usize, usize)> {
        match &self.solver {
            Solver::Krylov { form, .. } => {
                let preconditioner = form.blocks();
                Some((preconditioner.blocks(), preconditioner.factorisations()))
            }
            _ => None,
        }
    }

    /// Number of unknowns (three per node).
    pub fn unknowns(&self) -> usize {
        3 * self.node_count()
    }

    /// Time spent so far: preparing the system, and all solves.
    pub fn timing(&self) -> HydroTiming {
        self.timing.lock().map(|t| *t).unwrap_or_default()
    }

    /// GMRES iterations of all solves so far (0 for the dense solver).
    pub fn iterations(&self) -> usize {
        self.iterations.lock().map(|i| *i).unwrap_or(0)
    }

    /// Force densities on the fluid (N/m) for each of several sets of node velocities
    /// (m/s), each given filament by filament. One factorisation serves all of them.
    pub fn force_densities_multi(&self, velocities: &[Vec<Vec<Vec3>>]) -> Result<Vec<Vec<Vec<Vec3>>>> {
        self.force_densities_from(velocities, None)
    }

    /// [`Self::force_densities_multi`] with initial guesses for the iterative solvers (the
    /// previous time step's densities, one set per velocity set; missing sets start from
    /// zero). The dense solver ignores them.
    pub fn force_densities_from(
        &self,
        velocities: &[Vec<Vec<Vec3>>],
        initial: Option<&[Vec<Vec<Vec3>>]>,
    ) -> Result<Vec<Vec<Vec<Vec3>>>> {
        let start = Instant::now();
        let result = match &self.solver {
            Solver::Rft { drag } => Ok(velocities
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
                .collect()),
            Solver::Dense { lu, .. } => {
                let mut rhs = self.stack(velocities, 8.0 * PI * self.viscosity);
                lu.solve_in_place(rhs.as_mut());
                Ok(self.unstack(&rhs))
            }
            Solver::Krylov {
                kind, form, options, ..
            } => {
                let rhs = self.stack(velocities, 8.0 * PI * self.viscosity);
                let mut x = Mat::<f64>::zeros(rhs.nrows(), rhs.ncols());
                if let Some(initial) = initial {
                    let guess = self.stack(initial, 1.0);
                    let columns = guess.ncols().min(x.ncols());
                    x.as_mut()
                        .subcols_mut(0, columns)
                        .copy_from(guess.as_ref().subcols(0, columns));
                }
                let stats = form
                    .solve(rhs.as_ref(), x.as_mut(), options)
                    .map_err(|e| match e {
                        FlagellaError::Solve(SolveError::NotConverged {
                            iterations,
                            residual,
                            tolerance,
                            ..
                        }) => SolveError::NotConverged {
                            method: format!(
                                "GMRES of the {} RSS solver (discretization.solver; try \"dense\", a larger \
                                 discretization.tolerance, or segments at least as long as epsilon)",
                                kind.name()
                            ),
                            iterations,
                            residual,
                            tolerance,
                        }
                        .into(),
                        other => other,
                    })?;
                if let Ok(mut i) = self.iterations.lock() {
                    *i += stats.iterations;
                }
                Ok(self.unstack(&x))
            }
        };
        let elapsed = solver::seconds_since(start);
        if let Ok(mut t) = self.timing.lock() {
            t.solve += elapsed;
            t.total += elapsed;
        }
        result
    }

    /// Node vectors, set by set and filament by filament, as the columns of a matrix (times
    /// `scale`).
    fn stack(&self, sets: &[Vec<Vec<Vec3>>], scale: f64) -> Mat<f64> {
        let n = self.node_count();
        let mut out = Mat::<f64>::zeros(3 * n, sets.len());
        for (col, set) in sets.iter().enumerate() {
            for (fi, filament_vectors) in set.iter().enumerate().take(self.filaments.len()) {
                for (k, u) in filament_vectors
                    .iter()
                    .enumerate()
                    .take(self.filaments[fi].node_count())
                {
                    let row = 3 * (self.offsets[fi] + k);
                    for c in 0..3 {
                        out[(row + c, col)] = scale * u[c];
                    }
                }
            }
        }
        out
    }

    /// The inverse of [`Self::stack`] (scale 1).
    fn unstack(&self, m: &Mat<f64>) -> Vec<Vec<Vec<Vec3>>> {
        (0..m.ncols())
            .map(|col| {
                self.filaments
                    .iter()
                    .enumerate()
                    .map(|(fi, f)| {
                        (0..f.node_count())
                            .map(|k| {
                                let row = 3 * (self.offsets[fi] + k);
                                Vec3::new(m[(row, col)], m[(row + 1, col)], m[(row + 2, col)])
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect()
    }

    /// Force densities on the fluid for one set of node velocities.
    pub fn force_densities(&self, velocities: &[Vec<Vec3>]) -> Result<Vec<Vec<Vec3>>> {
        Ok(self
            .force_densities_multi(&[velocities.to_vec()])?
            .pop()
            .unwrap_or_default())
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
fn check_size(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
    kind: SolverKind,
) -> Result<()> {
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
    if kind != SolverKind::Fast {
        let bytes = 8.0 * (3.0 * nodes as f64).powi(2);
        let limit = options.max_memory.unwrap_or_else(crate::limits::memory_limit);
        // The matrix grows like 1/segment_length^2: the longest segment that fits.
        let scale = (bytes / limit).sqrt();
        crate::limits::require_memory(
            &format!("the dense RSS matrix of {nodes} nodes"),
            bytes,
            limit,
            "discretization.segment_length",
            &format!(
                "use segments about {scale:.2} times longer, fewer or shorter filaments, or \
                 `discretization.solver = \"fast\"`"
            ),
        )?;
    }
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
