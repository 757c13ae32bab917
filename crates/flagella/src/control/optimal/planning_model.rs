//! The reduced planning model of the free swimmer: the phase-averaged, overdamped map from
//! the motor speeds to the body's velocities, built from the simulator's own loads.
//!
//! In the body frame the spin-induced wrench is linear in the rates at fixed phases,
//! `W(omega, phi) = sum_j omega_j W_j(phi)` ([`crate::dynamics::loads`]), and the
//! overdamped body velocity is `nu = D(phi)^-1 (W + [0; tau_g])` with the drag `D` of
//! [`crate::dynamics::free`] and the righting couple `tau_g = k z_B x (q^-1 z_I)`,
//! `k = m g r_m`. The phases turn at the spin rate (tens of rad/s) while the attitude
//! changes over seconds, so (first-order averaging) the planning model replaces `W_j` and
//! `D` by their means over the phase torus, sampled on an `M^N` grid
//! `phi_j = phi_j(0) + 2 pi a_j / M` (spectrally accurate for the smooth periodic loads):
//!
//! `nu = B omega + Mob [0; tau_g(q)]`, `B = Mob Wbar`, `Mob = Dbar^-1`,
//!
//! with the mean motor power `P(omega) = omega^T Pbar omega`, where motor `i` delivers the
//! axial torque `-a_i . (T_i - p_i x F_i)` (minus the fluid's torque on flagellum `i` about
//! its own axis point `p_i` along its spin axis `a_i`), so `Pbar_ij = -a_i . (T_ij - p_i x
//! F_ij)`, symmetrised (Lorentz reciprocity makes it symmetric up to the discretisation).
//!
//! The error of averaging is bounded by the ripple: along a motor's own phase the body
//! rotates by `int (r_j(phi) - rbar_j) omega_j dt = R_j(phi(t)) - R_j(phi(0))` with the
//! periodic antiderivative `R_j` of the rotation ripple, so the predicted attitude stays
//! within `sum_j max |R_j(a) - R_j(b)|` ([`PlanningModel::ripple_angle`]) of the simulated
//! one (plus the head's inertial lag and second-order terms). With RFT (no interaction)
//! the torus mean is exact for any rate ratio; with RSS the interaction of the pair makes
//! the loads depend on the phase difference, and the torus mean is the mean for
//! incommensurate rates (locked phases, e.g. pure counter-rotation, see a slightly
//! different mean: docs/optimal_control.md).

use crate::dynamics::free::FreeModel;
use crate::dynamics::loads::{LoadProvider, PhaseResponse};
use crate::dynamics::Coupling;
use crate::{FlagellaError, Mat3, Mat6, Result, Vec3};
use nalgebra::{DMatrix, UnitQuaternion, Vector6};
use std::f64::consts::PI;

/// Largest number of phase samples of one planning model (`M^N`).
pub const MAX_PLANNING_SOLVES: usize = 4096;

/// The phase-averaged overdamped free swimmer.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanningModel {
    /// Phase samples per motor `M`.
    pub samples: usize,
    /// Mean spin-induced wrench `[F; T]` on the body per unit `omega_j` (column `j`;
    /// N s/rad, N m s/rad), body frame, about the COG.
    pub wrench_per_rate: DMatrix<f64>,
    /// Mean drag matrix `Dbar` (body frame, about the COG).
    pub drag: Mat6,
    /// Its inverse, the mobility.
    pub mobility: Mat6,
    /// `B = Mob Wbar`: body velocity `[V; Omega]` per unit `omega_j` (column `j`).
    pub velocity_per_rate: DMatrix<f64>,
    /// Mean motor power matrix `Pbar` (W s^2/rad^2), symmetric.
    pub power: DMatrix<f64>,
    /// Largest relative asymmetry of the unsymmetrised power matrix (reciprocity check).
    pub power_asymmetry: f64,
    /// Righting stiffness `k = m g r_m` (N m).
    pub righting_stiffness: f64,
    /// Per motor: the bound `max |R_j(a) - R_j(b)|` on the body rotation (rad) that the
    /// ripple of motor `j`'s phase causes (module doc).
    pub ripple_angle: Vec<f64>,
    /// Slowest head inertial time `J_k / D_kk` (s): the overdamped model's lag.
    pub inertial_time: f64,
}

/// Motor `i`'s axial torque on its flagellum per unit `omega_j` at one phase response.
fn motor_torque(model: &FreeModel, response: &PhaseResponse, i: usize, j: usize) -> f64 {
    let f = &model.robot.flagella[i];
    let arm = f.position - model.load_request().reference;
    -f.spin_axis()
        .dot(&(response.torque[i][j] - arm.cross(&response.force[i][j])))
}

/// Motor power `sum_i omega_i tau_i` at one phase response for the rates `omega` (W): the
/// spin-induced part (exact in the paper coupling; the coupled model's body-motion part
/// is left out).
pub fn motor_power(model: &FreeModel, response: &PhaseResponse, omega: &[f64]) -> f64 {
    let n = response.count();
    let mut p = 0.0;
    for i in 0..n {
        for j in 0..n {
            p += omega[i] * motor_torque(model, response, i, j) * omega[j];
        }
    }
    p
}

impl PlanningModel {
    /// Tabulates the model of `model` with `loads` on an `samples^N` phase grid.
    pub fn tabulate(model: &FreeModel, loads: &mut dyn LoadProvider, samples: usize) -> Result<Self> {
        model.robot.validate()?;
        let n = model.robot.count();
        let total = (samples as f64).powi(n as i32);
        if samples < 2 || total > MAX_PLANNING_SOLVES as f64 {
            return Err(FlagellaError::invalid(
                "control.planning_samples",
                samples,
                format!("must be >= 2 with planning_samples^{n} <= {MAX_PLANNING_SOLVES} phase samples"),
            ));
        }
        let total = total as usize;
        let phase0 = model.robot.initial_phases();
        let coupled = model.coupling == Coupling::Coupled;
        let mut wrench = DMatrix::zeros(6, n);
        let mut drag = Mat6::zeros();
        let mut power = DMatrix::zeros(n, n);
        // Per motor j and per sample: the rotation per unit omega_j (for the ripple).
        let mut rotation: Vec<Vec<Vec3>> = vec![Vec::with_capacity(total); n];
        for index in 0..total {
            let mut rest = index;
            let phase: Vec<f64> = phase0
                .iter()
                .map(|p0| {
                    let a = rest % samples;
                    rest /= samples;
                    p0 + 2.0 * PI * a as f64 / samples as f64
                })
                .collect();
            let response = loads.response(&phase)?;
            let d = model.drag_matrix(&response);
            let lu = d.lu();
            for j in 0..n {
                let mut w = Vector6::zeros();
                for i in 0..n {
                    for r in 0..3 {
                        w[r] += response.force[i][j][r];
                        w[r + 3] += response.torque[i][j][r];
                    }
                    power[(i, j)] += motor_torque(model, &response, i, j);
                }
                for r in 0..6 {
                    wrench[(r, j)] += w[r];
                }
                let nu = lu
                    .solve(&w)
                    .ok_or_else(|| FlagellaError::non_finite("planning model (singular drag)"))?;
                rotation[j].push(Vec3::new(nu[3], nu[4], nu[5]));
            }
            drag += d;
        }
        let scale = 1.0 / total as f64;
        wrench *= scale;
        drag *= scale;
        power *= scale;
        let sym = 0.5 * (&power + power.transpose());
        let asym = (&power - power.transpose()).abs().max() / sym.abs().max().max(f64::MIN_POSITIVE);
        let mobility = drag
            .try_inverse()
            .ok_or_else(|| FlagellaError::non_finite("planning model (singular mean drag)"))?;
        let mob = DMatrix::from_iterator(6, 6, mobility.iter().copied());
        let velocity_per_rate = &mob * &wrench;
        let ripple_angle = (0..n).map(|j| ripple_bound(&rotation[j], samples, j)).collect();
        let (_, rot) = model.robot.head.drag(model.viscosity, coupled);
        let inertia = model.robot.head.inertia;
        let inertial_time = (0..3)
            .map(|k| inertia[k] / rot[k].max(drag[(k + 3, k + 3)]).max(f64::MIN_POSITIVE))
            .fold(0.0, f64::max);
        Ok(PlanningModel {
            samples,
            wrench_per_rate: wrench,
            drag,
            mobility,
            velocity_per_rate,
            power: sym,
            power_asymmetry: asym,
            righting_stiffness: model.robot.head.righting_stiffness(),
            ripple_angle,
            inertial_time,
        })
    }

    /// Number of motors.
    pub fn count(&self) -> usize {
        self.velocity_per_rate.ncols()
    }

    /// Body angular velocity per unit `omega_j` (column `j`), body frame.
    pub fn rotation_per_rate(&self) -> DMatrix<f64> {
        self.velocity_per_rate.rows(3, 3).into_owned()
    }

    /// Rotational mobility block (rad/(N m s)).
    pub fn rotational_mobility(&self) -> Mat3 {
        self.mobility.fixed_view::<3, 3>(3, 3).into_owned()
    }

    /// Righting couple in the body frame at `orientation` (N m).
    pub fn righting_torque(&self, orientation: &UnitQuaternion<f64>) -> Vec3 {
        let up = orientation.inverse() * Vec3::z();
        self.righting_stiffness * Vec3::z().cross(&up)
    }

    /// Body velocity `(V_B, Omega_B)` at rates `omega` and `orientation`.
    pub fn body_velocity(&self, omega: &[f64], orientation: &UnitQuaternion<f64>) -> (Vec3, Vec3) {
        let mut nu = Vector6::zeros();
        for (j, w) in omega.iter().enumerate() {
            for r in 0..6 {
                nu[r] += self.velocity_per_rate[(r, j)] * w;
            }
        }
        let tau = self.righting_torque(orientation);
        nu += self.mobility * Vector6::new(0.0, 0.0, 0.0, tau.x, tau.y, tau.z);
        (Vec3::new(nu[0], nu[1], nu[2]), Vec3::new(nu[3], nu[4], nu[5]))
    }

    /// Mean motor power at rates `omega` (W).
    pub fn power_at(&self, omega: &[f64]) -> f64 {
        let w = nalgebra::DVector::from_column_slice(omega);
        (w.transpose() * &self.power * &w)[(0, 0)]
    }

    /// Body angular velocity per unit command of an actuation pattern (body frame).
    pub fn rotation_per_pattern(&self, pattern: &[f64]) -> Vec3 {
        let r = self.rotation_per_rate();
        (0..pattern.len()).fold(Vec3::zeros(), |s, j| {
            s + pattern[j] * Vec3::new(r[(0, j)], r[(1, j)], r[(2, j)])
        })
    }

    /// Body velocity per unit command of an actuation pattern (body frame, m/rad).
    pub fn velocity_per_pattern(&self, pattern: &[f64]) -> Vec3 {
        let b = &self.velocity_per_rate;
        (0..pattern.len()).fold(Vec3::zeros(), |s, j| {
            s + pattern[j] * Vec3::new(b[(0, j)], b[(1, j)], b[(2, j)])
        })
    }
}

/// `max |R(a) - R(b)|` of the periodic antiderivative (in motor `j`'s phase) of the
/// rotation ripple, the largest over the other motors' phases. The antiderivative is the
/// trigonometric one of the `M` samples along `phi_j`, evaluated on a 4x finer grid.
fn ripple_bound(rotation: &[Vec3], samples: usize, j: usize) -> f64 {
    let stride = samples.pow(j as u32);
    let lines = rotation.len() / samples;
    let fine = 4 * samples;
    let mut worst: f64 = 0.0;
    for line in 0..lines {
        // The line's start index: every digit but j's from `line`.
        let low = line % stride;
        let high = line / stride;
        let start = low + high * stride * samples;
        let values: Vec<Vec3> = (0..samples).map(|a| rotation[start + a * stride]).collect();
        let mean = values.iter().fold(Vec3::zeros(), |s, v| s + v) / samples as f64;
        // Fourier coefficients c_k (k = 1..M/2) of the ripple, antiderivative sum c_k/(i k).
        let kmax = samples / 2;
        let mut coeffs = Vec::with_capacity(kmax);
        for k in 1..=kmax {
            let (mut re, mut im) = (Vec3::zeros(), Vec3::zeros());
            for (a, v) in values.iter().enumerate() {
                let x = 2.0 * PI * (k * a) as f64 / samples as f64;
                re += (v - mean) * x.cos();
                im -= (v - mean) * x.sin();
            }
            let half = if 2 * k == samples { 0.5 } else { 1.0 };
            coeffs.push((
                k as f64,
                re * (2.0 * half / samples as f64),
                im * (2.0 * half / samples as f64),
            ));
        }
        let r: Vec<Vec3> = (0..fine)
            .map(|m| {
                let s = 2.0 * PI * m as f64 / fine as f64;
                coeffs.iter().fold(Vec3::zeros(), |acc, (k, re, im)| {
                    // Antiderivative of A cos(k s) + B sin(k s) with re = A, im = -B.
                    acc + (re * (k * s).sin() + im * (k * s).cos()) / *k
                })
            })
            .collect();
        for a in &r {
            for b in &r {
                worst = worst.max((a - b).norm());
            }
        }
    }
    worst
}
