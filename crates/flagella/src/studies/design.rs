//! Fast loads of two identical rigid flagella for the design-space studies (paper Fig. 5).
//!
//! The flagella only rotate about their own axes, so the self-interaction block of each is a
//! rotated constant: with `Q = I (x) R_z(chi phi)` acting node by node,
//! `A_jj(phi) = Q A_11(0) Q^T` exactly (the kernel is covariant, `S(R x) = R S(x) R^T`, and
//! translation invariant, so both flagella share one block). The block is assembled and
//! LU-factorised once per geometry; for each pair of phases only the two cross blocks are
//! assembled, and the full system
//!
//! ```text
//! [ Q1 S Q1^T   C12      ] [f1]            [u1]
//! [ C21         Q2 S Q2^T] [f2] = 8 pi mu  [u2]
//! ```
//!
//! is solved by block Gauss-Seidel sweeps with the exact (rotated, factorised) diagonal
//! blocks: `O(N^2)` per sweep instead of the `O(N^3)` of a fresh LU. The isolated flagellum's
//! thrust is a single solve with `S`. (RFT has no interaction: its "pair" is two isolated
//! flagella.)

use crate::body::FlagellumDesign;
use crate::geometry::{Filament, Shape};
use crate::hydro::linear::LuFactor;
use crate::hydro::rss::assemble_block;
use crate::hydro::system::segment_epsilons;
use crate::hydro::{totals, HydroModel, HydroSystem, Regularization};
use crate::{FlagellaError, Mat3, Result, Vec3};
use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Mat, MatMut, MatRef, Par};
use std::f64::consts::PI;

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
}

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

/// A factorised self block shared by both flagella of a pair.
pub struct PairSolver {
    design: FlagellumDesign,
    spacing: f64,
    viscosity: f64,
    base: Filament,
    epsilon: Vec<f64>,
    self_block: Mat<f64>,
    lu: LuFactor,
    regularization: Regularization,
}

/// Rotation of a flagellum at phase `phi` relative to phase 0 (about its axis `z`).
fn phase_rotation(design: &FlagellumDesign, phase: f64) -> Mat3 {
    let angle = design.handedness.chirality() * phase;
    *nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), angle).matrix()
}

/// Multiplies every node's 3-vector (rows `3i..3i+3` of every column) by `r`.
fn rotate_nodes(mut m: MatMut<'_, f64>, r: &Mat3) {
    for col in 0..m.ncols() {
        for node in 0..m.nrows() / 3 {
            let v = Vec3::new(m[(3 * node, col)], m[(3 * node + 1, col)], m[(3 * node + 2, col)]);
            let w = r * v;
            for c in 0..3 {
                m[(3 * node + c, col)] = w[c];
            }
        }
    }
}

impl PairSolver {
    /// Discretises the flagellum at phase 0 on the `z` axis through the origin, assembles and
    /// factorises its self block. `spacing` is the distance between the two axes.
    pub fn new(
        design: &FlagellumDesign,
        spacing: f64,
        regularization: Regularization,
        viscosity: f64,
        segment_length: f64,
    ) -> Result<Self> {
        crate::error::require_positive("fluid.viscosity", viscosity)?;
        let base = Shape::Helix(design.helix(Vec3::zeros(), 0.0)).discretize(segment_length, "flagellum")?;
        let epsilon = segment_epsilons(std::slice::from_ref(&base), &regularization)?.remove(0);
        let self_block = assemble_block(&base.nodes, &base, &epsilon);
        let lu = LuFactor::new(self_block.clone(), Par::Seq)?;
        Ok(PairSolver {
            design: design.clone(),
            spacing,
            viscosity,
            base,
            epsilon,
            self_block,
            lu,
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
        let r = nalgebra::Rotation3::from_matrix_unchecked(phase_rotation(&self.design, phase));
        (self.base.transformed(&r, &Vec3::zeros(), &axis_point), axis_point)
    }

    /// Thrust on the body of the isolated flagellum per unit omega (N s/rad).
    pub fn isolated_thrust(&self) -> f64 {
        let spin = crate::body::Robot::spin_vector(1.0);
        let n = self.base.node_count();
        let mut rhs = Mat::from_fn(3 * n, 1, |row, _| {
            8.0 * PI * self.viscosity * spin.cross(&self.base.nodes[row / 3])[row % 3]
        });
        self.lu.solve_in_place(rhs.as_mut());
        let density: Vec<Vec3> = (0..n)
            .map(|k| Vec3::new(rhs[(3 * k, 0)], rhs[(3 * k + 1, 0)], rhs[(3 * k + 2, 0)]))
            .collect();
        -totals::total_force(&self.base, &density).z
    }

    /// Force densities on the fluid of both flagella at `phase` spinning at `omega`, by the
    /// block Gauss-Seidel iteration (to relative residual `tolerance`); with the number of
    /// sweeps.
    pub fn solve(
        &self,
        phase: [f64; 2],
        omega: [f64; 2],
        tolerance: f64,
    ) -> Result<([Vec<Vec3>; 2], [Filament; 2], usize)> {
        let (f0, a0) = self.flagellum(0, phase[0]);
        let (f1, a1) = self.flagellum(1, phase[1]);
        let n = self.base.node_count();
        let operator = PairOperator {
            n3: 3 * n,
            self_block: self.self_block.as_ref(),
            rotation: [
                phase_rotation(&self.design, phase[0]),
                phase_rotation(&self.design, phase[1]),
            ],
            c01: assemble_block(&f0.nodes, &f1, &self.epsilon),
            c10: assemble_block(&f1.nodes, &f0, &self.epsilon),
        };
        let scale = 8.0 * PI * self.viscosity;
        let spin = [
            crate::body::Robot::spin_vector(omega[0]),
            crate::body::Robot::spin_vector(omega[1]),
        ];
        let rhs_of = |filament: &Filament, axis: Vec3, w: Vec3| {
            Mat::from_fn(3 * n, 1, |row, _| {
                scale * w.cross(&(filament.nodes[row / 3] - axis))[row % 3]
            })
        };
        let rhs = [rhs_of(&f0, a0, spin[0]), rhs_of(&f1, a1, spin[1])];
        let (x, iterations) = operator.block_gauss_seidel(&self.lu, &rhs, tolerance)?;
        let split = |m: &Mat<f64>| {
            (0..n)
                .map(|k| Vec3::new(m[(3 * k, 0)], m[(3 * k + 1, 0)], m[(3 * k + 2, 0)]))
                .collect::<Vec<_>>()
        };
        Ok(([split(&x[0]), split(&x[1])], [f0, f1], iterations))
    }

    /// Period-averaged pair loads per unit `|omega|` for spin signs `signs` (e.g. `[1, -1]`
    /// counter-rotation), from `samples` equally spaced times of one period.
    pub fn pair_loads(&self, signs: [f64; 2], samples: usize) -> Result<PairLoads> {
        let mut thrust = [0.0; 2];
        let mut torques = Vec::with_capacity(samples);
        let mut iterations = 0;
        for m in 0..samples {
            let s = 2.0 * PI * m as f64 / samples as f64;
            let phase = [-signs[0] * s, -signs[1] * s];
            let (density, filaments, iters) = self.solve(phase, signs, 1e-12)?;
            iterations = iterations.max(iters);
            let mut torque = 0.0;
            for j in 0..2 {
                thrust[j] -= totals::total_force(&filaments[j], &density[j]).z;
                torque -= totals::total_torque(&filaments[j], &density[j], &Vec3::zeros()).y;
            }
            torques.push(torque);
        }
        let n = samples as f64;
        let max = torques.iter().cloned().fold(f64::MIN, f64::max);
        let min = torques.iter().cloned().fold(f64::MAX, f64::min);
        Ok(PairLoads {
            thrust: [thrust[0] / n, thrust[1] / n],
            torque_y: torques.iter().sum::<f64>() / n,
            torque_amplitude: 0.5 * (max - min),
            iterations,
        })
    }

    /// The regularization in use.
    pub fn regularization(&self) -> Regularization {
        self.regularization
    }
}

/// The full pair matrix applied without forming it.
#[derive(Debug)]
struct PairOperator<'a> {
    n3: usize,
    self_block: MatRef<'a, f64>,
    rotation: [Mat3; 2],
    c01: Mat<f64>,
    c10: Mat<f64>,
}

impl PairOperator<'_> {
    /// `out_j = Q_j S Q_j^T x_j` for one flagellum's block of rows.
    fn rotated_self(&self, mut out: MatMut<'_, f64>, x: MatRef<'_, f64>, j: usize) {
        let mut local = x.to_owned();
        rotate_nodes(local.as_mut(), &self.rotation[j].transpose());
        matmul(
            out.rb_mut(),
            Accum::Replace,
            self.self_block,
            local.as_ref(),
            1.0,
            Par::Seq,
        );
        rotate_nodes(out, &self.rotation[j]);
    }
}

impl PairOperator<'_> {
    /// Solves the pair system by block Gauss-Seidel sweeps
    /// `f1 <- A11^-1 (b1 - C12 f2)`, `f2 <- A22^-1 (b2 - C21 f1)` with the exact (rotated,
    /// factorised) diagonal blocks, until the relative residual of the whole system is below
    /// `tolerance`. The sweep contracts by the spectral radius of the coupling
    /// `A11^-1 C12 A22^-1 C21` (the method of reflections between two bodies), about 0.1 for
    /// the paper's pair; a stagnating or growing residual is reported as an error.
    fn block_gauss_seidel(
        &self,
        lu: &LuFactor,
        rhs: &[Mat<f64>; 2],
        tolerance: f64,
    ) -> Result<([Mat<f64>; 2], usize)> {
        let solve_diagonal = |j: usize, mut v: Mat<f64>| {
            rotate_nodes(v.as_mut(), &self.rotation[j].transpose());
            lu.solve_in_place(v.as_mut());
            rotate_nodes(v.as_mut(), &self.rotation[j]);
            v
        };
        let norm = |m: &Mat<f64>| m.norm_l2();
        let b_norm = (norm(&rhs[0]).powi(2) + norm(&rhs[1]).powi(2)).sqrt();
        let mut x0 = solve_diagonal(0, rhs[0].clone());
        let mut previous = f64::INFINITY;
        for sweep in 1..=200 {
            let mut r1 = rhs[1].clone();
            matmul(
                r1.as_mut(),
                Accum::Add,
                self.c10.as_ref(),
                x0.as_ref(),
                -1.0,
                Par::Seq,
            );
            let x1 = solve_diagonal(1, r1);
            let mut r0 = rhs[0].clone();
            matmul(
                r0.as_mut(),
                Accum::Add,
                self.c01.as_ref(),
                x1.as_ref(),
                -1.0,
                Par::Seq,
            );
            let x0_new = solve_diagonal(0, r0);
            // After the sweep only the first block's equation has a residual: A11 dx0.
            let mut dx = x0_new.clone();
            dx -= &x0;
            let mut residual = Mat::<f64>::zeros(self.n3, 1);
            self.rotated_self(residual.as_mut(), dx.as_ref(), 0);
            x0 = x0_new;
            let relative = norm(&residual) / b_norm;
            if !relative.is_finite() || (sweep > 5 && relative > previous) {
                return Err(FlagellaError::NonFinite {
                    quantity: format!("block Gauss-Seidel pair solve diverged at sweep {sweep} (residual {relative:.2e}): the flagella interact too strongly for the block iteration"),
                });
            }
            if relative < tolerance {
                return Ok(([x0, x1], sweep));
            }
            previous = relative;
        }
        Err(FlagellaError::NonFinite {
            quantity: "block Gauss-Seidel pair solve: no convergence in 200 sweeps".into(),
        })
    }
}

/// Thrust on the body of one isolated flagellum per unit omega (N s/rad), any model.
pub fn isolated_thrust_coefficient(
    design: &FlagellumDesign,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
) -> Result<f64> {
    match model {
        HydroModel::Rss(options) => Ok(PairSolver::new(
            design,
            4.0 * design.helix_radius,
            options.regularization,
            viscosity,
            segment_length,
        )?
        .isolated_thrust()),
        HydroModel::Rft(_) => {
            let f = Shape::Helix(design.helix(Vec3::zeros(), 0.0)).discretize(segment_length, "flagellum")?;
            let system = HydroSystem::new(model, std::slice::from_ref(&f), viscosity, Par::Seq)?;
            let spin = crate::body::Robot::spin_vector(1.0);
            let v = vec![f.nodes.iter().map(|x| spin.cross(x)).collect::<Vec<_>>()];
            let d = system.force_densities(&v);
            Ok(-totals::total_force(&f, &d[0]).z)
        }
    }
}

/// Period-averaged loads of the pair at axis spacing `spacing` per unit omega, with spin
/// signs `signs`, about the midpoint of the attachment points, any model.
pub fn pair_loads(
    design: &FlagellumDesign,
    spacing: f64,
    model: &HydroModel,
    viscosity: f64,
    segment_length: f64,
    signs: [f64; 2],
    phase_samples: usize,
) -> Result<PairLoads> {
    Ok(design_point(
        design,
        spacing,
        model,
        viscosity,
        segment_length,
        signs,
        phase_samples,
    )?
    .pair)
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
            let solver = PairSolver::new(design, spacing, options.regularization, viscosity, segment_length)?;
            Ok(DesignPoint {
                isolated_thrust: solver.isolated_thrust(),
                pair: solver.pair_loads(signs, phase_samples)?,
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
                let axis = Vec3::new(x, 0.0, 0.0);
                let f = Shape::Helix(design.helix(axis, 0.0)).discretize(segment_length, "flagellum")?;
                nodes = f.node_count();
                let system = HydroSystem::new(model, std::slice::from_ref(&f), viscosity, Par::Seq)?;
                let spin = crate::body::Robot::spin_vector(signs[j]);
                let v = vec![f
                    .nodes
                    .iter()
                    .map(|p| spin.cross(&(p - axis)))
                    .collect::<Vec<_>>()];
                let d = system.force_densities(&v);
                thrust[j] = -totals::total_force(&f, &d[0]).z;
                torque -= totals::total_torque(&f, &d[0], &Vec3::zeros()).y;
            }
            Ok(DesignPoint {
                isolated_thrust: isolated,
                pair: PairLoads {
                    thrust,
                    torque_y: torque,
                    torque_amplitude: 0.0,
                    iterations: 0,
                },
                nodes,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::rss::assemble;

    #[test]
    fn operator_matches_the_assembled_matrix() {
        let design = FlagellumDesign::paper();
        let solver = PairSolver::new(&design, 0.022, Regularization::paper(), 1.0, 0.005).unwrap();
        let phase = [0.4, -0.9];
        let (f0, _) = solver.flagellum(0, phase[0]);
        let (f1, _) = solver.flagellum(1, phase[1]);
        let eps = segment_epsilons(&[f0.clone(), f1.clone()], &Regularization::paper()).unwrap();
        let full = assemble(&[f0.clone(), f1.clone()], &eps);
        let n = solver.nodes();
        let operator = PairOperator {
            n3: 3 * n,
            self_block: solver.self_block.as_ref(),
            rotation: [
                phase_rotation(&design, phase[0]),
                phase_rotation(&design, phase[1]),
            ],
            c01: assemble_block(&f0.nodes, &f1, &solver.epsilon),
            c10: assemble_block(&f1.nodes, &f0, &solver.epsilon),
        };
        // The rotated self block equals the directly assembled diagonal block.
        let x = Mat::from_fn(3 * n, 1, |i, _| ((i * 37 % 11) as f64 - 5.0) / 7.0);
        for (j, f) in [&f0, &f1].into_iter().enumerate() {
            let mut y = Mat::<f64>::zeros(3 * n, 1);
            operator.rotated_self(y.as_mut(), x.as_ref(), j);
            let direct = assemble_block(&f.nodes, f, &eps[j]);
            let mut want = Mat::<f64>::zeros(3 * n, 1);
            matmul(
                want.as_mut(),
                Accum::Replace,
                direct.as_ref(),
                x.as_ref(),
                1.0,
                Par::Seq,
            );
            let err = (0..3 * n)
                .map(|i| (y[(i, 0)] - want[(i, 0)]).abs())
                .fold(0.0, f64::max);
            let scale = (0..3 * n).map(|i| want[(i, 0)].abs()).fold(0.0, f64::max);
            assert!(
                err < 1e-12 * scale,
                "rotated self block differs by {:e}",
                err / scale
            );
        }
        // The cross blocks are the off-diagonal blocks of the full matrix.
        for i in 0..3 * n {
            for k in 0..3 * n {
                assert_eq!(operator.c01[(i, k)], full[(i, 3 * n + k)]);
                assert_eq!(operator.c10[(i, k)], full[(3 * n + i, k)]);
            }
        }
    }
}
