//! The paper's linear state-space model of pivot tumbling (section "Control scheme of pivot
//! tumbling"), with the input gains identified from the simulation instead of typed in.
//!
//! With `x = [beta, beta']` and `sin(beta) ~ beta`,
//! `x' = A x + B u`, `A = [[0, 1], [-k/I, -c/I]]`, `k = m g r_m`, `c` the rotational damping
//! (`C_r 8 pi mu h^3` in the paper coupling), `I` the inertia about the pivot.
//!
//! * The paper's input is the pair of thrusts, `B_f = d/(2 I) [[0, 0], [1, -1]]`, with
//!   `f_j = K omega_j` and the tail torque `(f1 - f2) d/2`.
//! * Ours is the differential rate `u` of an [`Actuation`] pattern (`omega_j = u p_j`; the
//!   paper's pair `p = (1, -1)`), `b = [0, G/I]`, where `G` is the period-averaged exact
//!   torque about the pivot per unit `u` and `C` the same for the common rate
//!   (`omega_j = u |sgn p_j|`), both the slopes of simulated period averages at two or more
//!   rates fitted through the origin ([`Identification::identify`]); `K` is the simulated
//!   thrust slope. For the pair the per-motor input matrix is
//!   `B = [[0, 0], [(C + G)/(2I), (C - G)/(2I)]]`. docs/model.md section 6: `f_j = K omega_j`
//!   with the sign of the rotation sense.
//!
//! Steady state (`u` constant, `beta' = 0`): `k sin(beta_ss) = G u` (the paper's linear
//! `beta_ss = (f1 - f2) d / (2 m g r_m)` is its small-angle form with `G ~ -d K`).

use super::Actuation;
use crate::dynamics::loads::LoadProvider;
use crate::dynamics::pivot::PivotModel;
use crate::{FlagellaError, Result};
use nalgebra::{Matrix2, Vector2};

/// Input gains of the pitch equation identified from period-averaged simulations.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Identification {
    /// Rates used for the fit (rad/s).
    #[serde(rename = "omegas_rad_s")]
    pub omegas: Vec<f64>,
    /// The actuation pattern the gains refer to.
    #[serde(rename = "pattern_dimensionless")]
    pub pattern: Vec<f64>,
    /// `G`: effective period-averaged torque about the pivot (`<tau/c>/<1/c>`, equal to
    /// `<tau>` in the paper coupling) per unit differential rate `u`, `omega_j = u p_j`
    /// (N m s/rad).
    #[serde(rename = "differential_gain_N_m_s_per_rad")]
    pub differential_gain: f64,
    /// `C`: the same per unit common rate, `omega_j = u |sgn p_j|` (N m s/rad).
    #[serde(rename = "common_gain_N_m_s_per_rad")]
    pub common_gain: f64,
    /// `K`: period-averaged thrust (`z_B` force on the body) of one driven flagellum per unit
    /// of its own rate in the differential pattern, averaged over the driven flagella
    /// (N s/rad); negative: `omega > 0` pushes towards `-z_B`.
    #[serde(rename = "thrust_slope_N_s_per_rad")]
    pub thrust_slope: f64,
    /// The paper's approximate torque `((f1 - f2) x d/2)_y` per unit `u` (N m s/rad),
    /// `= -d K` in our frame (the paper's pair only).
    #[serde(rename = "paper_torque_gain_N_m_s_per_rad")]
    pub paper_torque_gain: Option<f64>,
    /// Half peak-to-peak torque oscillation per unit `u` (N m s/rad).
    #[serde(rename = "torque_oscillation_per_rate_N_m_s_per_rad")]
    pub torque_oscillation_per_rate: f64,
    /// Largest relative deviation of the per-rate values from the fitted slope (linearity).
    #[serde(rename = "linearity_deviation_dimensionless")]
    pub linearity_deviation: f64,
    /// Mean damping `<c>` (N m s).
    #[serde(rename = "damping_N_m_s")]
    pub damping: f64,
}

impl Identification {
    /// Fits the slopes through the origin from period averages at `omegas` (two or more
    /// distinct non-zero rates), `samples` phases per period.
    pub fn identify(
        model: &PivotModel,
        loads: &mut dyn LoadProvider,
        actuation: &Actuation,
        omegas: &[f64],
        samples: usize,
    ) -> Result<Self> {
        actuation.validate(model.robot.count())?;
        if omegas.len() < 2 || omegas.iter().any(|w| !w.is_finite() || *w == 0.0) {
            return Err(FlagellaError::invalid(
                "control.identification_omegas",
                format!("{omegas:?}"),
                "needs two or more finite, non-zero rates",
            ));
        }
        if samples < 4 {
            return Err(FlagellaError::invalid(
                "control.identification_samples",
                samples,
                "must be at least 4",
            ));
        }
        let mut diff = Vec::new();
        let mut common = Vec::new();
        let mut thrust = Vec::new();
        let mut amplitude = Vec::new();
        let mut damping = 0.0;
        let common_pattern = actuation.common();
        let driven: f64 = actuation.pattern.iter().map(|p| p.abs()).sum();
        for &w in omegas {
            let d = model.period_average(loads, &actuation.rates(w), samples)?;
            let c = model.period_average(loads, &common_pattern.rates(w), samples)?;
            diff.push(d.torque_over_damping / d.inverse_damping);
            common.push(c.torque_over_damping / c.inverse_damping);
            let own: f64 = actuation
                .pattern
                .iter()
                .zip(&d.thrust)
                .fold(0.0, |s, (p, t)| s + t * p);
            thrust.push(own / driven);
            amplitude.push(d.torque_amplitude * w.signum());
            damping += d.damping / omegas.len() as f64;
        }
        let fit = |y: &[f64]| {
            let num: f64 = omegas.iter().zip(y).map(|(w, y)| w * y).sum();
            let den: f64 = omegas.iter().map(|w| w * w).sum();
            num / den
        };
        let g = fit(&diff);
        let deviation = omegas
            .iter()
            .zip(&diff)
            .map(|(w, y)| ((y / w - g) / g).abs())
            .fold(0.0, f64::max);
        let k = fit(&thrust);
        let pair = model
            .robot
            .pair_spacing()
            .filter(|_| *actuation == Actuation::paper());
        Ok(Identification {
            pattern: actuation.pattern.clone(),
            omegas: omegas.to_vec(),
            differential_gain: g,
            common_gain: fit(&common),
            thrust_slope: k,
            paper_torque_gain: pair.map(|d| -d * k),
            torque_oscillation_per_rate: fit(&amplitude).abs(),
            linearity_deviation: deviation,
            damping,
        })
    }
}

/// The linear model `x' = A x + B u` with `x = [beta, beta']`, `u = [omega_1, omega_2]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// `A = [[0, 1], [-k/I, -c/I]]`.
    pub a: Matrix2<f64>,
    /// `B` for the two spin rates of the paper's pair (columns `omega_1`, `omega_2`),
    /// 1/s^2 per rad/s; `None` for other actuations.
    pub b: Option<Matrix2<f64>>,
    /// `b` for the differential rate `u` (`omega_j = u p_j`): `[0, G/I]`.
    pub b_differential: Vector2<f64>,
    /// The paper's `B_f = d/(2I) [[0, 0], [1, -1]]` for thrust magnitudes (1/(kg m)); the
    /// paper's pair only.
    pub b_paper_thrust: Option<Matrix2<f64>>,
    /// Inertia about the pivot `I` (kg m^2).
    pub inertia: f64,
    /// Damping `c` (N m s).
    pub damping: f64,
    /// Righting stiffness `k = m g r_m` (N m).
    pub stiffness: f64,
    /// Differential torque gain `G` (N m s/rad).
    pub gain: f64,
}

impl StateSpace {
    /// Assembles the model of `model` (inertia, head damping plus the identified mean
    /// flagellar damping of the coupled model) with the identified gains.
    pub fn new(model: &PivotModel, id: &Identification) -> Self {
        let inertia = model.inertia();
        let damping = id.damping;
        let stiffness = model.robot.head.righting_stiffness();
        let a = Matrix2::new(0.0, 1.0, -stiffness / inertia, -damping / inertia);
        let (g, c) = (id.differential_gain, id.common_gain);
        let pair = id.pattern == Actuation::paper().pattern;
        let b = pair.then(|| Matrix2::new(0.0, 0.0, 0.5 * (c + g) / inertia, 0.5 * (c - g) / inertia));
        let b_paper_thrust = model.robot.pair_spacing().filter(|_| pair).map(|d| {
            let half = d / (2.0 * inertia);
            Matrix2::new(0.0, 0.0, half, -half)
        });
        StateSpace {
            a,
            b,
            b_differential: Vector2::new(0.0, g / inertia),
            b_paper_thrust,
            inertia,
            damping,
            stiffness,
            gain: g,
        }
    }

    /// Eigenvalues of `A` as `(re, im)` pairs (1/s): `(-c/I +- sqrt((c/I)^2 - 4 k/I)) / 2`.
    pub fn eigenvalues(&self) -> [(f64, f64); 2] {
        let tr = self.a[(1, 1)];
        let det = -self.a[(1, 0)];
        let disc = tr * tr - 4.0 * det;
        if disc >= 0.0 {
            let s = disc.sqrt();
            [(0.5 * (tr - s), 0.0), (0.5 * (tr + s), 0.0)]
        } else {
            let s = (-disc).sqrt();
            [(0.5 * tr, -0.5 * s), (0.5 * tr, 0.5 * s)]
        }
    }

    /// Asymptotically stable: both eigenvalues in the open left half plane.
    pub fn is_stable(&self) -> bool {
        self.eigenvalues().iter().all(|(re, _)| *re < 0.0)
    }

    /// Controllability matrix `[b, A b]` of the differential input has full rank.
    pub fn is_controllable(&self) -> bool {
        let ab = self.a * self.b_differential;
        (self.b_differential.x * ab.y - self.b_differential.y * ab.x).abs() > 0.0
    }

    /// Steady pitch of the linear model for a constant differential rate `u` (rad):
    /// `G u / k` (the paper's `beta_ss`).
    pub fn linear_steady_state(&self, u: f64) -> f64 {
        self.gain * u / self.stiffness
    }

    /// Steady pitch with the full `sin(beta)` (rad): `asin(G u / k)`, or `None` when the
    /// torque exceeds `k` (no steady state: the robot tumbles over).
    pub fn steady_state(&self, u: f64) -> Option<f64> {
        let s = self.gain * u / self.stiffness;
        (s.abs() <= 1.0).then(|| s.asin())
    }
}
