//! Trajectory optimisation of the motor speeds on the planning model: time-optimal and
//! energy-optimal reorientation of `z_B` to a target, under the motor's rate and
//! acceleration limits.
//!
//! The rates are piecewise linear on `K` knots `omega_0 .. omega_K` of spacing `h = T/K`
//! (`omega_0` is the applied rate, fixed), so the limits are linear constraints:
//! `|omega_kj| <= omega_max`, `|omega_{k+1,j} - omega_kj| <= alpha h`. The attitude follows
//! `q' = q (0, Omega_B / 2)` with `Omega_B` of [`PlanningModel::body_velocity`], integrated
//! by RK4 (`substeps` per interval). The terminal residual is
//! `r = [z_B(T) - t; tau Omega_B(T)]` (`tau` = 1 s): aligned and at rest, so that holding
//! `omega_K` keeps the target. The energy `E = int omega^T Pbar omega dt` is quadratic in
//! the knots (exact for linear pieces: `h/3 (a P a + a P b + b P b)` per interval).
//!
//! Sequential convex programming: at the iterate `x` the residual is linearised
//! (`J` by forward differences, each knot's column propagated from the knot before it), and
//! the convex QP `min w_E E(x') + w_r |r + J (x' - x)|^2` under the limits and a trust
//! region `|x' - x|_inf <= Delta` is solved by Clarabel ([`super::qp`]); the step is kept
//! when the true merit falls (ratio test), else `Delta` shrinks (Nocedal & Wright,
//! "Numerical Optimization", ch. 4 and 18). Time-optimal: bisection on `T` for the
//! shortest horizon whose plan reaches the target (angle and rest tolerances), between the
//! rigorous lower bound `theta_0 / max |Omega_perp|` and a plan warm-started from the
//! feedback law run on the planning model. Energy-optimal: the fixed horizon `T`, warm
//! started from the time-optimal plan stretched to `T`.

use super::planning_model::PlanningModel;
use super::scp::Scp;
use crate::control::inverse::MotorLimits;
use crate::{FlagellaError, Result, Vec3};
use nalgebra::{Quaternion, UnitQuaternion};

/// Time scale of the terminal rest residual (s).
const REST_TIME: f64 = 1.0;

/// What to optimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// Reach the target in the shortest time.
    #[default]
    Time,
    /// Reach the target in a given time with the least motor energy.
    Energy,
}

/// Numerical settings of the planner.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PlanSettings {
    /// Knot spacing target (s); the horizon is split into `ceil(T / spacing)` intervals.
    pub knot_spacing: f64,
    /// RK4 substeps per interval.
    pub substeps: usize,
    /// Largest final angle of a plan that reaches the target (rad).
    pub angle_tolerance: f64,
    /// Largest final body rotation rate of a plan that reaches the target (rad/s).
    pub rest_tolerance: f64,
    /// SCP iterations per solve.
    pub max_iterations: usize,
    /// Weight of the normalised energy in the time objective's fixed-horizon solves (it
    /// picks the least-effort plan among those that reach; MPC uses a larger one so that
    /// holding does not wander).
    pub time_energy_weight: f64,
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            knot_spacing: 0.1,
            substeps: 2,
            angle_tolerance: 1e-3,
            rest_tolerance: 1e-3,
            max_iterations: 40,
            time_energy_weight: 1e-6,
        }
    }
}

/// Where the plan starts and what it must reach.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest<'a> {
    /// The planning model.
    pub model: &'a PlanningModel,
    /// Initial attitude (body to inertial).
    pub start: UnitQuaternion<f64>,
    /// Applied rates at the start (rad/s).
    pub start_rates: Vec<f64>,
    /// Target direction of `z_B` (inertial, unit).
    pub target: Vec3,
    /// Motor limits.
    pub limits: MotorLimits,
}

/// A planned manoeuvre.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Horizon `T` (s).
    pub duration: f64,
    /// Rates at the `K + 1` knots (rad/s).
    pub rates: Vec<Vec<f64>>,
    /// Predicted attitude at the knots.
    pub attitude: Vec<UnitQuaternion<f64>>,
    /// Predicted motor energy (J).
    pub energy: f64,
    /// Predicted final angle to the target (rad).
    pub final_angle: f64,
    /// Predicted final body rotation rate (rad/s).
    pub final_rotation_rate: f64,
    /// SCP iterations spent (all solves).
    pub iterations: usize,
}

impl Plan {
    /// Knot spacing (s).
    pub fn spacing(&self) -> f64 {
        self.duration / (self.rates.len() - 1) as f64
    }

    /// The planned rates at time `t` from the plan's start (the last knot beyond the end).
    pub fn rates_at(&self, t: f64) -> Vec<f64> {
        let k = self.rates.len() - 1;
        let s = (t / self.spacing()).clamp(0.0, k as f64);
        let i = (s.floor() as usize).min(k.saturating_sub(1));
        let f = s - i as f64;
        self.rates[i]
            .iter()
            .zip(&self.rates[(i + 1).min(k)])
            .map(|(a, b)| a + f * (b - a))
            .collect()
    }

    /// The predicted axis `z_B` at time `t` (linear in the quaternion between knots,
    /// normalised: the knots are `h` apart, far below the turning time).
    pub fn axis_at(&self, t: f64) -> Vec3 {
        let k = self.attitude.len() - 1;
        let s = (t / self.spacing()).clamp(0.0, k as f64);
        let i = (s.floor() as usize).min(k.saturating_sub(1));
        let f = s - i as f64;
        let a = self.attitude[i];
        let b = self.attitude[(i + 1).min(k)];
        a.slerp(&b, f) * Vec3::z()
    }
}

/// `q` advanced by `h` with the rates linear from `a` to `b`.
pub(super) fn step(
    model: &PlanningModel,
    q: UnitQuaternion<f64>,
    a: &[f64],
    b: &[f64],
    h: f64,
    substeps: usize,
) -> UnitQuaternion<f64> {
    let n = a.len();
    let mut rates = vec![0.0; n];
    let mut derivative = |q: &Quaternion<f64>, f: f64| -> Quaternion<f64> {
        for j in 0..n {
            rates[j] = a[j] + f * (b[j] - a[j]);
        }
        let unit = UnitQuaternion::new_normalize(*q);
        let (_, w) = model.body_velocity(&rates, &unit);
        q * Quaternion::new(0.0, 0.5 * w.x, 0.5 * w.y, 0.5 * w.z)
    };
    let dt = h / substeps as f64;
    let mut q = q.into_inner();
    for s in 0..substeps {
        let f0 = s as f64 / substeps as f64;
        let df = 1.0 / substeps as f64;
        let k1 = derivative(&q, f0);
        let k2 = derivative(&(q + k1 * (0.5 * dt)), f0 + 0.5 * df);
        let k3 = derivative(&(q + k2 * (0.5 * dt)), f0 + 0.5 * df);
        let k4 = derivative(&(q + k3 * dt), f0 + df);
        q += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    UnitQuaternion::new_normalize(q)
}

/// The knot attitudes from `start` for `rates`.
pub fn propagate(
    model: &PlanningModel,
    start: UnitQuaternion<f64>,
    rates: &[Vec<f64>],
    h: f64,
    substeps: usize,
) -> Vec<UnitQuaternion<f64>> {
    let mut q = vec![start];
    for k in 0..rates.len() - 1 {
        let next = step(model, q[k], &rates[k], &rates[k + 1], h, substeps);
        q.push(next);
    }
    q
}

/// The exact energy of piecewise-linear rates (J).
pub fn energy(model: &PlanningModel, rates: &[Vec<f64>], h: f64) -> f64 {
    rates
        .windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let mid: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + y).collect();
            // a P a + a P b + b P b = (a P a + b P b + (a+b) P (a+b)) / 2.
            h / 3.0 * 0.5 * (model.power_at(a) + model.power_at(b) + model.power_at(&mid))
        })
        .sum()
}

/// Terminal residual `[z_B(T) - t; tau Omega_B(T)]`.
pub(super) fn residual(request: &PlanRequest, q: &UnitQuaternion<f64>, last: &[f64]) -> [f64; 6] {
    let z = q * Vec3::z() - request.target;
    let (_, w) = request.model.body_velocity(last, q);
    [z.x, z.y, z.z, REST_TIME * w.x, REST_TIME * w.y, REST_TIME * w.z]
}

/// `rates` (knots of spacing `duration / (len - 1)`) resampled to `knots + 1` knots over
/// `new_duration`, time scaled by `new_duration / duration`.
fn resample(rates: &[Vec<f64>], knots: usize) -> Vec<Vec<f64>> {
    let k_old = rates.len() - 1;
    (0..=knots)
        .map(|k| {
            let s = k as f64 * k_old as f64 / knots as f64;
            let i = (s.floor() as usize).min(k_old.saturating_sub(1));
            let f = s - i as f64;
            rates[i]
                .iter()
                .zip(&rates[(i + 1).min(k_old)])
                .map(|(a, b)| a + f * (b - a))
                .collect()
        })
        .collect()
}

/// Solves at horizon `duration` from the initial rates `guess` (any knot count, time
/// scaled onto the horizon).
pub fn optimise(
    request: &PlanRequest,
    settings: &PlanSettings,
    duration: f64,
    guess: &[Vec<f64>],
    objective: Objective,
) -> Result<Plan> {
    let n = request.start_rates.len();
    if n != request.model.count() || guess.iter().any(|g| g.len() != n) || guess.len() < 2 {
        return Err(FlagellaError::invalid(
            "control.pattern",
            n,
            "the plan needs one rate per motor of the planning model",
        ));
    }
    let knots = ((duration / settings.knot_spacing).ceil() as usize).max(2);
    let h = duration / knots as f64;
    let p_scale = request.model.power.abs().max().max(f64::MIN_POSITIVE);
    let scp = Scp {
        request,
        settings: *settings,
        knots,
        h,
        energy_scale: p_scale * request.limits.max_spin_rate.powi(2) * duration,
    };
    let mut start = resample(guess, knots);
    start[0] = request.start_rates.clone();
    let x = scp.variables(&start);
    let (w_e, w_r) = match objective {
        Objective::Time => (settings.time_energy_weight, 1e2),
        Objective::Energy => (1.0, 1e6),
    };
    let (x, iterations) = scp.solve(x, w_e, w_r)?;
    let rates = scp.rates(&x);
    let attitude = propagate(request.model, request.start, &rates, h, settings.substeps);
    let last = *attitude.last().unwrap();
    let axis = last * Vec3::z();
    let (_, w) = request.model.body_velocity(rates.last().unwrap(), &last);
    Ok(Plan {
        duration,
        energy: energy(request.model, &rates, h),
        final_angle: axis.dot(&request.target).clamp(-1.0, 1.0).acos(),
        final_rotation_rate: w.norm(),
        rates,
        attitude,
        iterations,
    })
}

impl Plan {
    /// Whether the plan reaches the target within the settings' tolerances.
    pub fn reaches(&self, settings: &PlanSettings) -> bool {
        self.final_angle <= settings.angle_tolerance && self.final_rotation_rate <= settings.rest_tolerance
    }
}

/// The largest rate of change of the axis direction `|Omega_perp| <= max over the box
/// corners of |(B omega)_perp| + k |Mob_rr|` (rad/s): a rigorous bound for the time.
fn max_turn_rate(model: &PlanningModel, limits: &MotorLimits) -> f64 {
    let n = model.count();
    let rot = model.rotation_per_rate();
    let mut best: f64 = 0.0;
    for corner in 0..(1usize << n) {
        let mut w = Vec3::zeros();
        for j in 0..n {
            let s = if corner >> j & 1 == 1 { 1.0 } else { -1.0 };
            w += s * limits.max_spin_rate * Vec3::new(rot[(0, j)], rot[(1, j)], rot[(2, j)]);
        }
        best = best.max((w.x * w.x + w.y * w.y).sqrt());
    }
    best + model.righting_stiffness * model.rotational_mobility().norm()
}

/// The time-optimal plan: bisection on the horizon between the lower bound and the first
/// horizon (from `guess` of length `guess_duration`) whose plan reaches the target.
pub fn time_optimal(
    request: &PlanRequest,
    settings: &PlanSettings,
    guess: &[Vec<f64>],
    guess_duration: f64,
) -> Result<Plan> {
    let theta0 = (request.start * Vec3::z())
        .dot(&request.target)
        .clamp(-1.0, 1.0)
        .acos();
    let mut lower = theta0 / max_turn_rate(request.model, &request.limits);
    let mut upper = guess_duration.max(lower).max(2.0 * settings.knot_spacing);
    let mut best = None;
    let mut iterations = 0;
    let mut seed = guess.to_vec();
    for _ in 0..6 {
        let plan = optimise(request, settings, upper, &seed, Objective::Time)?;
        iterations += plan.iterations;
        if plan.reaches(settings) {
            best = Some(plan);
            break;
        }
        seed = plan.rates;
        lower = upper;
        upper *= 1.5;
    }
    let mut best = best.ok_or_else(|| {
        FlagellaError::unreachable(
            format!(
                "no plan reaches the target within {upper:.2} s (the planning model's final angle stays above {:.3} deg)",
                settings.angle_tolerance.to_degrees()
            ),
            None,
        )
    })?;
    while upper - lower > (0.01 * upper).max(0.5 * settings.knot_spacing) {
        let mid = 0.5 * (lower + upper);
        let plan = optimise(request, settings, mid, &best.rates, Objective::Time)?;
        iterations += plan.iterations;
        if plan.reaches(settings) {
            upper = mid;
            best = plan;
        } else {
            lower = mid;
        }
    }
    best.iterations = iterations;
    Ok(best)
}

/// The energy-optimal plan over `duration`, started from `guess`.
pub fn energy_optimal(
    request: &PlanRequest,
    settings: &PlanSettings,
    guess: &[Vec<f64>],
    duration: f64,
) -> Result<Plan> {
    let plan = optimise(request, settings, duration, guess, Objective::Energy)?;
    if !plan.reaches(settings) {
        return Err(FlagellaError::unreachable(
            format!(
                "the energy-optimal plan over {duration:.2} s ends {:.3} deg from the target (tolerance {:.3} deg): lengthen control.horizon",
                plan.final_angle.to_degrees(),
                settings.angle_tolerance.to_degrees()
            ),
            None,
        ));
    }
    Ok(plan)
}
