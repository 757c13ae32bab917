//! Which directions the free swimmer can turn to and hold: the torque balance of the
//! planning model against the righting couple.
//!
//! Held at tilt `theta` (angle of `z_B` from `z_I`) the body must be at rest:
//! `Omega_B = B_rot omega + k Mob_rr (z_B x up_B) = 0`, with `up_B = q^-1 z_I =
//! (sin theta cos beta, sin theta sin beta, cos theta)` in the body frame (`beta`: where
//! "up" lies about `z_B`, set by the roll). So `B_rot omega = -sin(theta) v(beta)`,
//! `v(beta) = k Mob_rr (-sin beta, cos beta, 0)`. With two motors (or any rank-2 `B_rot`)
//! `v(beta)` must lie in the plane `range(B_rot)` (normal `m`): `m . v(beta) = 0` fixes the
//! roll `beta*` (up to `pi`), and `omega = sin(theta) w*`, `w* = -B_rot^+ v(beta*)`. The
//! motor limit `|omega_j| <= omega_max` then gives the largest tilt that can be held,
//!
//! `sin(theta_max) = omega_max / max_j |w*_j|`,
//!
//! i.e. the spin torque at full rate equals the righting couple `m g r_m sin(theta)`. Beyond
//! it the couple turns the axis back up whatever the motors do, so from upright the
//! reachable set is the cap `theta <= theta_max` (every azimuth: gravity is axisymmetric);
//! with `k = 0` every direction. With a full-rank `B_rot` (three or more independent
//! motors) any roll works and `beta` is chosen to minimise `max_j |w_j|` (scanned).

use super::planning_model::PlanningModel;
use crate::control::inverse::MotorLimits;
use crate::{Result, Vec3};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// The hold balance of a planning model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HoldBalance {
    /// Largest tilt that can be held (rad; `pi` when nothing rights the body).
    pub largest_tilt: f64,
    /// Rates per unit `sin(theta)` that hold the tilt (rad/s).
    pub rates_per_sin: Vec<f64>,
    /// Roll `beta*` (rad): the body-frame azimuth of "up" about `z_B` at the hold.
    pub roll: f64,
    /// Righting stiffness `m g r_m` (N m).
    pub righting_stiffness: f64,
    /// Spin torque against the couple at the motor limit (N m): `k sin(theta_max)`.
    pub torque_at_limit: f64,
}

/// Minimum-norm solution of `B w = rhs`, and its relative residual.
fn solve_min_norm(b: &DMatrix<f64>, rhs: &Vec3) -> (DVector<f64>, f64) {
    let svd = b.clone().svd(true, true);
    let r = DVector::from_column_slice(rhs.as_slice());
    let w = svd
        .solve(&r, 1e-12 * svd.singular_values.max())
        .unwrap_or_else(|_| DVector::zeros(b.ncols()));
    let res = (b * &w - &r).norm() / r.norm().max(f64::MIN_POSITIVE);
    (w, res)
}

/// The balance of `model` under `limits` (see the module doc).
pub fn largest_hold_tilt(model: &PlanningModel, limits: &MotorLimits) -> Result<HoldBalance> {
    let k = model.righting_stiffness;
    let rot = model.rotation_per_rate();
    let n = rot.ncols();
    if k == 0.0 {
        return Ok(HoldBalance {
            largest_tilt: PI,
            rates_per_sin: vec![0.0; n],
            roll: 0.0,
            righting_stiffness: 0.0,
            torque_at_limit: 0.0,
        });
    }
    let mrr = model.rotational_mobility();
    let v = |beta: f64| k * mrr * Vec3::new(-beta.sin(), beta.cos(), 0.0);
    let sv = rot.clone().svd(true, false);
    let s = &sv.singular_values;
    let rank2 = n < 3 || s.min() < 1e-9 * s.max();
    let candidates: Vec<f64> = if rank2 {
        // Normal of range(B): the left singular vector of the smallest singular value, or
        // the cross product of the two columns.
        let m = if n == 2 {
            let b1 = Vec3::new(rot[(0, 0)], rot[(1, 0)], rot[(2, 0)]);
            let b2 = Vec3::new(rot[(0, 1)], rot[(1, 1)], rot[(2, 1)]);
            b1.cross(&b2)
        } else {
            let u = sv.u.as_ref().expect("svd with u");
            let i = s.imin();
            Vec3::new(u[(0, i)], u[(1, i)], u[(2, i)])
        };
        let (v1, v2) = (v(0.0), v(0.5 * PI));
        let beta = (-m.dot(&v1)).atan2(m.dot(&v2));
        vec![beta, beta + PI]
    } else {
        (0..720).map(|i| 2.0 * PI * i as f64 / 720.0).collect()
    };
    let mut best: Option<(f64, DVector<f64>, f64)> = None;
    for beta in candidates {
        let (w, res) = solve_min_norm(&rot, &(-v(beta)));
        if res > 1e-6 {
            continue;
        }
        let big = w.amax();
        if best.as_ref().is_none_or(|b| big < b.0) {
            best = Some((big, w, beta));
        }
    }
    let Some((big, w, beta)) = best else {
        // No roll balances the couple: nothing but upright can be held.
        return Ok(HoldBalance {
            largest_tilt: 0.0,
            rates_per_sin: vec![0.0; n],
            roll: 0.0,
            righting_stiffness: k,
            torque_at_limit: 0.0,
        });
    };
    let sin_max = (limits.max_spin_rate / big).min(1.0);
    let largest_tilt = if sin_max >= 1.0 { 0.5 * PI } else { sin_max.asin() };
    Ok(HoldBalance {
        largest_tilt,
        rates_per_sin: w.iter().copied().collect(),
        roll: beta.rem_euclid(2.0 * PI),
        righting_stiffness: k,
        torque_at_limit: k * sin_max,
    })
}

/// The tilt of the inertial direction `target` from `z_I` (rad).
pub fn tilt_of(target: &Vec3) -> f64 {
    (target.z / target.norm()).clamp(-1.0, 1.0).acos()
}

/// The time-optimal time (s) to turn `z_B` from `start` (at rest, motors stopped) to the
/// inertial direction `target` on `model` under `options`' limits: the horizon of
/// [`super::trajectory::time_optimal`], seeded as the controller seeds it. A target beyond
/// the largest held tilt is refused (`ControlError::Unreachable` with that tilt).
pub fn time_to_reach(
    model: &PlanningModel,
    options: &super::OptimalOptions,
    start: nalgebra::UnitQuaternion<f64>,
    target: &Vec3,
) -> Result<f64> {
    let balance = largest_hold_tilt(model, &options.limits)?;
    let tilt = tilt_of(target);
    if tilt > balance.largest_tilt + 1e-9 {
        return Err(unreachable(
            "control.target_direction",
            target,
            tilt,
            &balance,
            options.limits.max_spin_rate,
        ));
    }
    let start_axis = start * Vec3::z();
    if start_axis.dot(&target.normalize()) >= 1.0 - 1e-15 {
        return Ok(0.0);
    }
    let request = super::PlanRequest {
        model,
        start,
        start_rates: vec![0.0; model.count()],
        target: target.normalize(),
        limits: options.limits,
    };
    let time = super::OptimalOptions {
        objective: super::Objective::Time,
        ..options.clone()
    };
    Ok(super::mpc::first_plan(&request, &time)?.1)
}

/// The error for a `target` at `tilt` beyond `balance.largest_tilt`, naming the config
/// `key` it came from (`control.target_direction`, `control.waypoints[i]`); carries the
/// largest reachable tilt.
pub fn unreachable(
    key: &str,
    target: &Vec3,
    tilt: f64,
    balance: &HoldBalance,
    max_spin_rate: f64,
) -> crate::FlagellaError {
    crate::FlagellaError::unreachable(
        format!(
            "{key} [{:?}, {:?}, {:?}] is {:.2} deg from vertical, beyond the largest tilt that can be held, {:.2} deg: there the righting couple m g r_m sin(theta) = {:.3e} N m exceeds the largest spin torque against it at control.max_spin_rate = {} rad/s ({:.3e} N m)",
            target.x,
            target.y,
            target.z,
            tilt.to_degrees(),
            balance.largest_tilt.to_degrees(),
            balance.righting_stiffness * tilt.sin(),
            max_spin_rate,
            balance.torque_at_limit
        ),
        Some(balance.largest_tilt),
    )
}
