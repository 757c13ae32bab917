//! A fast solver for two identical rigid helices on parallel axes (the paper's pair and the
//! design-space studies of its Fig. 5).
//!
//! The helices only rotate about their own axes, so the self-interaction block of each is a
//! rotated constant: with `Q = I (x) R_z(chi phi)` acting node by node,
//! `A_jj(phi) = Q A_11(0) Q^T` exactly (the kernel is covariant, `S(R x) = R S(x) R^T`, and
//! translation invariant, so both share one block). The block is assembled and
//! LU-factorised once per geometry; for each pair of phases only the two cross blocks are
//! assembled, and the full system
//!
//! ```text
//! [ Q1 S Q1^T   C12      ] [f1]            [u1]
//! [ C21         Q2 S Q2^T] [f2] = 8 pi mu  [u2]
//! ```
//!
//! is solved by GMRES on the Schur complement of the system preconditioned by the exact
//! (rotated, factorised) block diagonal ([`operator`]): `O(N^2)` per iteration instead of
//! the `O(N^3)` of a fresh LU, and the phases of a period average solved in lockstep so that
//! one pass over the factor serves all of them. The isolated helix's thrust is a single
//! solve with `S`.
//!
//! **The half turn.** `R_pi = diag(-1, -1, 1)`, the half turn about the central axis `z`,
//! maps the axis point `(+d/2, 0)` onto `(-d/2, 0)` and commutes with the rotations about
//! `z`: it carries node `k` of flagellum 0 at phase `phi_0` onto node `k` of flagellum 1 at
//! the phase with `chi phi = chi phi_0 + pi`, and flagellum 1 onto flagellum 0 the same way,
//! whatever the chirality `chi` (both helices are the base helix rotated and translated, so
//! the node order and the segments' regularisations are the same). By the covariance of the
//! kernel each `3 x 3` node block obeys `C_10(phi_0, phi_1) = R_pi C_01(phi_1 + pi/chi,
//! phi_0 + pi/chi) R_pi^T`: on the counter-rotation samples (`phi_j = -chi sigma_j s`,
//! `sigma_1 = -sigma_0`) the half-turned configuration of sample `s` is sample `-s - pi`,
//! the [`half_turn_partner`]. Two of the 8 samples (`s = -pi/2` and `pi/2`) are their own
//! partner; their `C_10` is applied as `R_pi C_01 R_pi^T` from their own `C_01` (exact sign
//! flips, [`operator::CrossBlock::HalfTurnOf`]), so a cell assembles 8 cross blocks
//! instead of 10. For the other samples the partner's `C_01` is never assembled (its loads
//! follow from the sample's, [`PairSolver::pair_loads`]), so there is nothing to share.
//!
//! From [`PAIR_HIERARCHICAL_MIN_NODES`] nodes per flagellum on (or with `solver = "fast"`)
//! the dense blocks cost more than the whole problem in compressed form: the `O(N^3)` LU and
//! the `O(N^2)` memory traffic of every GMRES iteration over `3N x 3N` blocks. There each
//! phase's pair (and the isolated helix) is solved as one system by the hierarchical-matrix
//! solver of [`super::system`] ([`SolverKind::Fast`](super::solver::SolverKind::Fast)),
//! `O(N log N)` per phase, to the same relative tolerance.

pub mod operator;

use super::congruence::rotate_nodes;

use super::linear::LuFactor;
use super::rss::{assemble_block, assemble_block_into};
use super::solver::SolverChoice;
use super::system::{segment_epsilons, HydroModel, HydroSystem, RssOptions};
use super::{totals, Regularization};
use crate::geometry::{Filament, Helix, Shape};
use crate::{Mat3, Result, Vec3};
use faer::{Mat, MatRef, Par};
use operator::{CrossBlock, PairOperator};
use std::f64::consts::PI;

/// Relative residual to which the design-space pair solves are converged: far below the
/// discretisation error (about 1 %) of the 5 mm segments.
pub const MAP_TOLERANCE: f64 = 1e-8;

/// Nodes per flagellum from which `solver = "auto"` solves the pair hierarchically (each
/// phase by the `fast` solver) instead of through the dense self block: the measured
/// crossover of the two on the Fig. 5 map cells (`docs/benchmarks.md`).
pub const PAIR_HIERARCHICAL_MIN_NODES: usize = 1600;

/// How a [`PairSolver`] solves.
enum PairMethod {
    /// The self block assembled and LU-factorised once; GMRES on the cross coupling.
    SelfBlock(LuFactor),
    /// Each configuration solved as one hierarchical (compressed) system.
    Hierarchical,
}

/// Period-averaged loads of a pair per unit spin rate, about the midpoint of the two
/// attachment points (the head face centre).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairLoads {
    /// Mean thrust (`z` force on the body) of each flagellum per unit `|omega|` (N s/rad).
    pub thrust: [f64; 2],
    /// Mean turnover torque (`y` component on the body) per unit `|omega|` (N m s/rad).
    pub torque_y: f64,
    /// Half the peak-to-peak oscillation of the torque over the phases (N m s/rad).
    pub torque_amplitude: f64,
    /// Largest number of Krylov iterations used by one solve.
    pub iterations: usize,
    /// Phases solved (the others of the `samples` follow by symmetry: 5 of 8 in
    /// counter-rotation).
    pub solves: usize,
}

/// Reusable memory for the cross blocks of [`PairSolver::pair_loads_in`]: a map evaluates
/// many cells one after another on each worker, and buffers of `O(N^2)` allocated fresh for
/// every cell are returned to the system and first-touched again (page faults) each time.
/// One workspace per worker thread keeps them; it holds the capacity of the largest cell
/// solved with it until it is dropped. The results never depend on the workspace.
#[derive(Debug, Default)]
pub struct PairWorkspace {
    /// The two cross blocks (`C_01`, `C_10`, column-major) of each phase of a batch.
    cross: Vec<[Vec<f64>; 2]>,
}

impl PairWorkspace {
    /// Bytes held by the buffers (their capacity).
    pub fn capacity_bytes(&self) -> usize {
        self.cross
            .iter()
            .flatten()
            .map(|b| b.capacity() * std::mem::size_of::<f64>())
            .sum()
    }
}

/// A factorised self block shared by both flagella of a pair.
pub struct PairSolver {
    chirality: f64,
    spin_axis: Vec3,
    spacing: f64,
    viscosity: f64,
    base: Filament,
    epsilon: Vec<f64>,
    method: PairMethod,
    regularization: Regularization,
}

/// Rotation of a helix of chirality `chi` at phase `phi` relative to phase 0 (about its axis
/// `z`): the angle `chi phi`.
pub fn phase_rotation(chirality: f64, phase: f64) -> Mat3 {
    let angle = chirality * phase;
    *nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), angle).matrix()
}

/// The sample of `samples` equally spaced times of a period onto which the half turn about
/// the central axis maps sample `m` of a counter-rotating pair: `s_m -> -s_m - pi`, i.e.
/// index `m -> -m - samples/2 (mod samples)` (module docs; `samples` even). The loads of
/// the two are related exactly (`T_y` equal, thrusts swapped), and `C_10` of one is the
/// half-turned `C_01` of the other.
pub fn half_turn_partner(samples: usize, m: usize) -> usize {
    (2 * samples - m % samples - samples / 2) % samples
}

impl PairSolver {
    /// The phases of both flagella at sample `m` of `samples` equally spaced times of one
    /// period, spinning with signs `signs` from phase 0: the phase moves by `-chi sigma` per
    /// unit turned angle (docs/model.md section 1).
    pub fn sample_phases(&self, signs: [f64; 2], samples: usize, m: usize) -> [f64; 2] {
        let s = 2.0 * PI * m as f64 / samples as f64;
        [-(self.chirality * signs[0]) * s, -(self.chirality * signs[1]) * s]
    }

    /// The discretised helix of the first filament (at the origin, phase 0); the second is
    /// this one rotated about the spin axis and translated by the spacing.
    pub fn base(&self) -> &Filament {
        &self.base
    }

    /// The regularisation length of each segment of [`base`](Self::base) (m).
    pub fn epsilon(&self) -> &[f64] {
        &self.epsilon
    }

    /// The pair of `helix` with axes `spacing` apart as in the paper's experiment: the
    /// paper's regularization, glycerin (1 Pa s), 5 mm segments, spin axis `-e_z`, the
    /// solver chosen automatically ([`with_solver`](Self::with_solver)).
    pub fn in_glycerin(helix: &Helix, spacing: f64) -> Result<Self> {
        Self::with_solver(
            helix,
            spacing,
            Regularization::paper(),
            1.0,
            0.005,
            -Vec3::z(),
            SolverChoice::Auto,
        )
    }

    /// Discretises `helix` (its origin and axis are replaced by the origin and `e_z`, its
    /// phase by 0), assembles and factorises its self block. `spacing` is the distance
    /// between the two axes; `spin_axis` the angular velocity of a flagellum per unit spin
    /// rate (the robot's convention, `-e_z`). `solver`: `fast` solves hierarchically,
    /// `dense` and `iterative` through the factorised self block, `auto` hierarchically from
    /// [`PAIR_HIERARCHICAL_MIN_NODES`] nodes per flagellum on.
    pub fn with_solver(
        helix: &Helix,
        spacing: f64,
        regularization: Regularization,
        viscosity: f64,
        segment_length: f64,
        spin_axis: Vec3,
        solver: SolverChoice,
    ) -> Result<Self> {
        crate::error::require_positive("fluid.viscosity", viscosity)?;
        let helix = Helix {
            origin: Vec3::zeros(),
            axis: Vec3::z(),
            phase: 0.0,
            ..helix.clone()
        };
        let base = Shape::Helix(helix.clone()).discretize(segment_length, "flagellum")?;
        let epsilon = segment_epsilons(std::slice::from_ref(&base), &regularization)?.remove(0);
        let hierarchical = match solver {
            SolverChoice::Fast => true,
            SolverChoice::Dense | SolverChoice::Iterative => false,
            SolverChoice::Auto => base.node_count() >= PAIR_HIERARCHICAL_MIN_NODES,
        };
        let method = if hierarchical {
            PairMethod::Hierarchical
        } else {
            let bytes = 3.0 * 8.0 * (3.0 * base.node_count() as f64).powi(2);
            crate::limits::require_memory(
                &format!("the pair solver's three blocks of {} nodes", base.node_count()),
                bytes,
                crate::limits::memory_limit(),
                "discretization.segment_length",
                "use longer segments",
            )?;
            let self_block = assemble_block(&base.nodes, &base, &epsilon);
            PairMethod::SelfBlock(LuFactor::new(self_block, Par::Seq)?)
        };
        Ok(PairSolver {
            chirality: helix.handedness.chirality(),
            spin_axis,
            spacing,
            viscosity,
            base,
            epsilon,
            method,
            regularization,
        })
    }

    /// Nodes per flagellum.
    pub fn nodes(&self) -> usize {
        self.base.node_count()
    }

    /// Flagellum `j` (0 at `x = +d/2`, 1 at `x = -d/2`) at `phase`, with its axis point.
    pub fn flagellum(&self, j: usize, phase: f64) -> (Filament, Vec3) {
        let axis_point = Vec3::new(if j == 0 { 0.5 } else { -0.5 } * self.spacing, 0.0, 0.0);
        let r = nalgebra::Rotation3::from_matrix_unchecked(phase_rotation(self.chirality, phase));
        (self.base.transformed(&r, &Vec3::zeros(), &axis_point), axis_point)
    }

    /// Whether the pair is solved hierarchically (module docs).
    pub fn is_hierarchical(&self) -> bool {
        matches!(self.method, PairMethod::Hierarchical)
    }

    /// Thrust (`z` force) on the body of the isolated flagellum per unit spin rate (N s/rad)
    /// (hierarchically: to relative residual [`MAP_TOLERANCE`]).
    pub fn isolated_thrust(&self) -> Result<f64> {
        let spin = self.spin_axis;
        let n = self.base.node_count();
        let density: Vec<Vec3> = match &self.method {
            PairMethod::SelfBlock(lu) => {
                let mut rhs = Mat::from_fn(3 * n, 1, |row, _| {
                    8.0 * PI * self.viscosity * spin.cross(&self.base.nodes[row / 3])[row % 3]
                });
                lu.solve_in_place(rhs.as_mut());
                (0..n)
                    .map(|k| Vec3::new(rhs[(3 * k, 0)], rhs[(3 * k + 1, 0)], rhs[(3 * k + 2, 0)]))
                    .collect()
            }
            PairMethod::Hierarchical => {
                let system = self.hierarchical_system(std::slice::from_ref(&self.base), MAP_TOLERANCE)?;
                let velocities = vec![self.base.nodes.iter().map(|x| spin.cross(x)).collect()];
                system.force_densities(&velocities)?.remove(0)
            }
        };
        Ok(-totals::total_force(&self.base, &density).z)
    }

    /// The `fast` RSS system of `filaments` at relative `tolerance` (no condition estimate,
    /// as the dense pair path has none).
    fn hierarchical_system(&self, filaments: &[Filament], tolerance: f64) -> Result<HydroSystem> {
        let model = HydroModel::Rss(RssOptions {
            regularization: self.regularization,
            check_condition: false,
            solver: SolverChoice::Fast,
            tolerance,
            ..RssOptions::default()
        });
        HydroSystem::new(&model, filaments, self.viscosity, Par::Seq)
    }

    /// Force densities on the fluid of both flagella at `phase` spinning at `omega`, by the
    /// block-preconditioned GMRES (to relative residual `tolerance`); with the number of
    /// iterations.
    pub fn solve(
        &self,
        phase: [f64; 2],
        omega: [f64; 2],
        tolerance: f64,
    ) -> Result<([Vec<Vec3>; 2], [Filament; 2], usize)> {
        let mut buffers = [Vec::new(), Vec::new()];
        self.solve_with(phase, omega, tolerance, &mut buffers)
    }

    /// [`solve`](Self::solve) reusing `buffers` for the two cross blocks (no fresh
    /// allocation of `O(N^2)` memory per phase).
    pub fn solve_with(
        &self,
        phase: [f64; 2],
        omega: [f64; 2],
        tolerance: f64,
        buffers: &mut [Vec<f64>; 2],
    ) -> Result<([Vec<Vec3>; 2], [Filament; 2], usize)> {
        let lu = match &self.method {
            PairMethod::SelfBlock(lu) => lu,
            PairMethod::Hierarchical => return self.solve_hierarchical(phase, omega, tolerance),
        };
        let (rhs, filaments, rotation) = self.phase_system(phase, omega, false, buffers);
        let operator = self.operator(rotation, false, buffers);
        let (mut density, iterations) = operator::solve_phases(lu, &[operator], &[rhs], tolerance)?;
        let [f0, f1] = density
            .pop()
            .unwrap_or_else(|| [Mat::zeros(0, 1), Mat::zeros(0, 1)]);
        Ok(([split_nodes(&f0), split_nodes(&f1)], filaments, iterations))
    }

    /// One configuration solved as one hierarchical system.
    fn solve_hierarchical(
        &self,
        phase: [f64; 2],
        omega: [f64; 2],
        tolerance: f64,
    ) -> Result<([Vec<Vec3>; 2], [Filament; 2], usize)> {
        let (f0, a0) = self.flagellum(0, phase[0]);
        let (f1, a1) = self.flagellum(1, phase[1]);
        let spin = [omega[0] * self.spin_axis, omega[1] * self.spin_axis];
        let pair = [f0, f1];
        let system = self.hierarchical_system(&pair, tolerance)?;
        let velocities: Vec<Vec<Vec3>> = pair
            .iter()
            .zip([(a0, spin[0]), (a1, spin[1])])
            .map(|(f, (axis, w))| f.nodes.iter().map(|x| w.cross(&(x - axis))).collect())
            .collect();
        let mut density = system.force_densities(&velocities)?;
        let second = density.pop().unwrap_or_default();
        let first = density.pop().unwrap_or_default();
        Ok(([first, second], pair, system.iterations()))
    }

    /// The cross blocks of the pair at `phase` (assembled into `buffers`; only `C_01` if
    /// `self_half_turn`, a phase that the half turn maps onto itself, module docs), the
    /// right-hand sides `8 pi mu u_j` of both flagella spinning at `omega`, the two flagella
    /// and the rotations of their frames from the base helix's.
    fn phase_system(
        &self,
        phase: [f64; 2],
        omega: [f64; 2],
        self_half_turn: bool,
        buffers: &mut [Vec<f64>; 2],
    ) -> ([Mat<f64>; 2], [Filament; 2], [Mat3; 2]) {
        let (f0, a0) = self.flagellum(0, phase[0]);
        let (f1, a1) = self.flagellum(1, phase[1]);
        let n = self.base.node_count();
        let [b01, b10] = buffers;
        assemble_block_into(b01, &f0.nodes, &f1, &self.epsilon);
        if !self_half_turn {
            assemble_block_into(b10, &f1.nodes, &f0, &self.epsilon);
        }
        let scale = 8.0 * PI * self.viscosity;
        let rhs_of = |filament: &Filament, axis: Vec3, w: Vec3| {
            Mat::from_fn(3 * n, 1, |row, _| {
                scale * w.cross(&(filament.nodes[row / 3] - axis))[row % 3]
            })
        };
        let rhs = [
            rhs_of(&f0, a0, omega[0] * self.spin_axis),
            rhs_of(&f1, a1, omega[1] * self.spin_axis),
        ];
        let rotation = [
            phase_rotation(self.chirality, phase[0]),
            phase_rotation(self.chirality, phase[1]),
        ];
        (rhs, [f0, f1], rotation)
    }

    /// The pair operator of the cross blocks in `buffers` with frame rotations `rotation`
    /// (`C_10` the half-turned `C_01` if `self_half_turn`, module docs).
    fn operator<'a>(
        &self,
        rotation: [Mat3; 2],
        self_half_turn: bool,
        buffers: &'a [Vec<f64>; 2],
    ) -> PairOperator<'a> {
        let n3 = 3 * self.base.node_count();
        let c01 = MatRef::from_column_major_slice(&buffers[0], n3, n3);
        PairOperator {
            n3,
            rotation,
            c01,
            c10: if self_half_turn {
                CrossBlock::HalfTurnOf(c01)
            } else {
                CrossBlock::Assembled(MatRef::from_column_major_slice(&buffers[1], n3, n3))
            },
        }
    }

    /// Period-averaged pair loads per unit `|omega|` for spin signs `signs` (e.g. `[1, -1]`
    /// counter-rotation), from `samples` equally spaced times of one period, each solved to
    /// relative residual `tolerance`.
    ///
    /// For counter-rotation the half turn `R_pi` about the central axis `z` maps the
    /// configuration at `s` onto the one at `-s - pi` with both spins reversed, so
    /// `T_y(s) = T_y(-s - pi)` and the thrusts swap with a sign, `F_1(s) = -F_2(-s - pi)`:
    /// only the samples of one half need a solve (5 of 8), the others follow exactly; the
    /// two samples that are their own partner assemble one cross block, not two (module
    /// docs: 8 blocks for the 5 phases).
    /// Through the factorised self block the phases are solved together
    /// ([`operator::solve_phases`]: the cross blocks of every phase held at once, or of as
    /// many as the memory limit allows).
    pub fn pair_loads(&self, signs: [f64; 2], samples: usize, tolerance: f64) -> Result<PairLoads> {
        self.pair_loads_in(signs, samples, tolerance, &mut PairWorkspace::default())
    }

    /// [`pair_loads`](Self::pair_loads) with the cross blocks assembled into `workspace`
    /// (grown as needed, kept for the next call): the same results, bit for bit.
    pub fn pair_loads_in(
        &self,
        signs: [f64; 2],
        samples: usize,
        tolerance: f64,
        workspace: &mut PairWorkspace,
    ) -> Result<PairLoads> {
        let counter = signs[0] == -signs[1] && samples % 2 == 0;
        // The samples solved, and the partner each one's loads also give.
        let mut covered = vec![false; samples];
        let mut solved: Vec<(usize, Option<usize>)> = Vec::new();
        for m in 0..samples {
            if covered[m] {
                continue;
            }
            covered[m] = true;
            let partner = half_turn_partner(samples, m);
            let partner = (counter && !covered[partner]).then_some(partner);
            if let Some(p) = partner {
                covered[p] = true;
            }
            solved.push((m, partner));
        }
        // A sample the half turn maps onto itself: C_10 = R_pi C_01 R_pi^T.
        let self_half_turn = |m: usize| counter && half_turn_partner(samples, m) == m;
        let phase_of = |m: usize| self.sample_phases(signs, samples, m);
        let (densities, filaments, iterations) = match &self.method {
            PairMethod::SelfBlock(lu) => {
                // As many phases at once as their cross blocks fit in memory (each phase
                // converges to its own tolerance, so the batches do not change the result).
                let n3 = 3 * self.base.node_count();
                let per_phase = 2.0 * 8.0 * (n3 as f64).powi(2);
                let limit = crate::limits::memory_limit();
                crate::limits::require_memory(
                    &format!("the cross blocks of a pair phase of {n3} unknowns per flagellum"),
                    per_phase,
                    limit,
                    "discretization.segment_length",
                    "use longer segments",
                )?;
                let batch = ((limit / per_phase).floor() as usize).clamp(1, solved.len().max(1));
                let mut densities = Vec::with_capacity(solved.len());
                let mut filaments = Vec::with_capacity(solved.len());
                let mut iterations = 0;
                if workspace.cross.len() < batch {
                    workspace.cross.resize_with(batch, Default::default);
                }
                let buffers = &mut workspace.cross[..batch];
                for chunk in solved.chunks(batch) {
                    let mut rhs = Vec::with_capacity(chunk.len());
                    let mut rotations = Vec::with_capacity(chunk.len());
                    for (&(m, _), buffer) in chunk.iter().zip(buffers.iter_mut()) {
                        let (b, f, r) = self.phase_system(phase_of(m), signs, self_half_turn(m), buffer);
                        rhs.push(b);
                        filaments.push(f);
                        rotations.push(r);
                    }
                    let operators: Vec<PairOperator> = rotations
                        .into_iter()
                        .zip(chunk)
                        .zip(buffers.iter())
                        .map(|((r, &(m, _)), b)| self.operator(r, self_half_turn(m), b))
                        .collect();
                    let (solutions, used) = operator::solve_phases(lu, &operators, &rhs, tolerance)?;
                    iterations = iterations.max(used);
                    densities.extend(
                        solutions
                            .iter()
                            .map(|[f0, f1]| [split_nodes(f0), split_nodes(f1)]),
                    );
                }
                (densities, filaments, iterations)
            }
            PairMethod::Hierarchical => {
                let mut densities = Vec::with_capacity(solved.len());
                let mut filaments = Vec::with_capacity(solved.len());
                let mut iterations = 0;
                for &(m, _) in &solved {
                    let (d, f, i) = self.solve_hierarchical(phase_of(m), signs, tolerance)?;
                    densities.push(d);
                    filaments.push(f);
                    iterations = iterations.max(i);
                }
                (densities, filaments, iterations)
            }
        };
        let mut torque = vec![f64::NAN; samples];
        let mut thrust = vec![[f64::NAN; 2]; samples];
        for ((&(m, partner), density), filaments) in solved.iter().zip(&densities).zip(&filaments) {
            let mut t = 0.0;
            let mut f = [0.0; 2];
            for j in 0..2 {
                f[j] = -totals::total_force(&filaments[j], &density[j]).z;
                t -= totals::total_torque(&filaments[j], &density[j], &Vec3::zeros()).y;
            }
            torque[m] = t;
            thrust[m] = f;
            if let Some(p) = partner {
                torque[p] = t;
                thrust[p] = [-f[1], -f[0]];
            }
        }
        let n = samples as f64;
        let max = torque.iter().cloned().fold(f64::MIN, f64::max);
        let min = torque.iter().cloned().fold(f64::MAX, f64::min);
        Ok(PairLoads {
            thrust: [
                thrust.iter().map(|f| f[0]).sum::<f64>() / n,
                thrust.iter().map(|f| f[1]).sum::<f64>() / n,
            ],
            torque_y: torque.iter().sum::<f64>() / n,
            torque_amplitude: 0.5 * (max - min),
            iterations,
            solves: solved.len(),
        })
    }

    /// The regularization in use.
    pub fn regularization(&self) -> Regularization {
        self.regularization
    }
}

/// The node vectors of a `3N x 1` column.
fn split_nodes(m: &Mat<f64>) -> Vec<Vec3> {
    (0..m.nrows() / 3)
        .map(|k| Vec3::new(m[(3 * k, 0)], m[(3 * k + 1, 0)], m[(3 * k + 2, 0)]))
        .collect()
}
