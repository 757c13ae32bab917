//! The directions the paper's robot can turn to and hold (`reachable_directions`, the
//! paper's future work, part (i), issue 16): a map over the polar angle `theta` (tilt of
//! the target from `z_I`) and the azimuth `phi` of the target, for the paper's robot with
//! its 2 mm centre-of-mass offset and the test platform's motor limits (30 rad/s,
//! 200 rad/s^2), of the time-optimal time to turn `z_B` from upright to the target and hold
//! it there.
//!
//! The set is the cap `theta <= theta_max` of the torque balance
//! ([`crate::control::optimal::reachability`]): held at `theta` the mean spin torque must
//! cancel the righting couple `m g r_m sin(theta)`; with two motors the roll is fixed by the
//! plane of the pair's torques and the motor limit gives
//! `sin(theta_max) = omega_max / max_j |w*_j|`. The times are the horizons of
//! [`crate::control::optimal::trajectory::time_optimal`] on the RSS planning model (plans
//! that end aligned and at rest, holding the target with the last rates), one plan per
//! direction, in parallel and collected by index (deterministic on any thread count).

use super::checks::{check, Check, Verdict};
use super::FigureContext;
use crate::body::{Robot, SpinSchedule};
use crate::control::optimal::reachability::{largest_hold_tilt, time_to_reach, HoldBalance};
use crate::control::optimal::{OptimalOptions, PlanSettings, PlanningModel};
use crate::control::{Actuation, MotorLimits};
use crate::dynamics::loads::LoadRequest;
use crate::io::table::serialize_cell;
use crate::{Result, Vec3};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// The figure's name.
pub const NAME: &str = "reachable_directions";

/// Polar angles of the map (deg): 0, 2, ..., 30.
pub fn polar_grid() -> Vec<f64> {
    (0..=15).map(|k| 2.0 * k as f64).collect()
}

/// Azimuths of the map (deg): 0, 30, ..., 330.
pub fn azimuth_grid() -> Vec<f64> {
    (0..12).map(|k| 30.0 * k as f64).collect()
}

/// The reachability map.
#[derive(Debug, Clone)]
pub struct ReachableDirections {
    /// Polar angles (deg).
    pub polar_deg: Vec<f64>,
    /// Azimuths (deg).
    pub azimuth_deg: Vec<f64>,
    /// `time[i_polar][i_azimuth]`: the time-optimal time (s); `None` beyond the cap.
    pub time: Vec<Vec<Option<f64>>>,
    /// The torque balance.
    pub balance: HoldBalance,
    /// Motor limits.
    pub limits: MotorLimits,
    /// Centre-of-mass offset (m).
    pub com_offset: f64,
    /// Directions inside the cap for which no plan was found.
    pub failed: usize,
}

/// The options of the time-optimal plans.
fn plan_options(limits: MotorLimits) -> OptimalOptions {
    OptimalOptions {
        actuation: Actuation::paper(),
        target: [0.0, 0.0, 1.0],
        waypoints: Vec::new(),
        limits,
        objective: crate::control::optimal::Objective::Time,
        horizon: None,
        sample_period: 0.01,
        align_tolerance: 2f64.to_radians(),
        mpc: false,
        mpc_iterations: 2,
        min_horizon: 0.3,
        mpc_horizon: None,
        sensor_noise_std: 0.0,
        noise_seed: 1,
        identify_online: false,
        identification_window: 0.5,
        planning_mismatch: false,
        plan: PlanSettings::default(),
        seed_gains: [1.0, 1.0],
        frame_every: 0,
    }
}

/// The map for the paper's robot (2 mm offset) and the test platform's limits, on `polar`
/// x `azimuth` (deg), the planning model of `ctx`'s hydrodynamics (8 phase samples per
/// motor).
pub fn reachable_directions(
    ctx: &FigureContext,
    polar: &[f64],
    azimuth: &[f64],
) -> Result<ReachableDirections> {
    let robot = Robot::paper();
    let com_offset = robot.head.com_offset;
    let model = ctx.free_model(&robot, SpinSchedule::constant(&[0.0; 2]));
    let request = LoadRequest {
        check_condition: false,
        ..model.load_request()
    };
    let mut loads = ctx.direct_loads(&robot, request);
    let planning = PlanningModel::tabulate(&model, &mut loads, 8)?;
    let limits = MotorLimits {
        max_spin_rate: super::fig7::PLATFORM_MAX_OMEGA,
        max_spin_acceleration: 200.0,
        f_max: None,
    };
    let balance = largest_hold_tilt(&planning, &limits)?;
    let options = plan_options(limits);
    let cells: Vec<(usize, usize)> = (0..polar.len())
        .flat_map(|i| (0..azimuth.len()).map(move |j| (i, j)))
        .collect();
    let times: Vec<Option<f64>> = cells
        .par_iter()
        .map(|&(i, j)| {
            let (theta, phi) = (polar[i].to_radians(), azimuth[j].to_radians());
            if theta > balance.largest_tilt {
                return None;
            }
            let target = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            time_to_reach(&planning, &options, nalgebra::UnitQuaternion::identity(), &target).ok()
        })
        .collect();
    let mut time = vec![vec![None; azimuth.len()]; polar.len()];
    let mut failed = 0;
    for (&(i, j), t) in cells.iter().zip(times) {
        if t.is_none() && polar[i].to_radians() <= balance.largest_tilt {
            failed += 1;
        }
        time[i][j] = t;
    }
    Ok(ReachableDirections {
        polar_deg: polar.to_vec(),
        azimuth_deg: azimuth.to_vec(),
        time,
        balance,
        limits,
        com_offset,
        failed,
    })
}

/// One row of `reachable_directions.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReachableRow {
    /// Polar angle of the target from `z_I`.
    #[serde(serialize_with = "serialize_cell")]
    pub polar_deg: f64,
    /// Azimuth of the target about `z_I` from `x_I`.
    #[serde(serialize_with = "serialize_cell")]
    pub azimuth_deg: f64,
    /// 1 if the direction can be turned to and held, else 0.
    #[serde(rename = "reachable_0no_1yes")]
    pub reachable: u8,
    /// Time-optimal time from upright (NaN: unreachable).
    #[serde(rename = "time_to_reach_s", serialize_with = "serialize_cell")]
    pub time: f64,
    /// The largest tilt that can be held.
    #[serde(serialize_with = "serialize_cell")]
    pub largest_tilt_deg: f64,
}

/// Key numbers (`figures.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReachableSummary {
    /// The largest tilt that can be held (deg).
    pub largest_tilt_deg: f64,
    /// Righting stiffness `m g r_m` (N m).
    #[serde(rename = "righting_stiffness_N_m")]
    pub righting_stiffness: f64,
    /// Spin torque against the couple at the motor limit (N m).
    #[serde(rename = "torque_at_limit_N_m")]
    pub torque_at_limit: f64,
    /// Rates per unit `sin(theta)` of the hold (rad/s).
    pub hold_rates_per_sin_rad_s: Vec<f64>,
    /// Centre-of-mass offset (m).
    #[serde(rename = "com_offset_m")]
    pub com_offset: f64,
    /// Shortest and longest times over the reachable directions off the vertical (s).
    pub time_range_s: [f64; 2],
    /// Directions inside the cap without a plan.
    pub failed: usize,
}

impl ReachableDirections {
    /// Rows, polar-major.
    pub fn rows(&self) -> Vec<ReachableRow> {
        let mut rows = Vec::new();
        for (i, p) in self.polar_deg.iter().enumerate() {
            for (j, a) in self.azimuth_deg.iter().enumerate() {
                let t = self.time[i][j];
                rows.push(ReachableRow {
                    polar_deg: *p,
                    azimuth_deg: *a,
                    reachable: u8::from(t.is_some()),
                    time: t.unwrap_or(f64::NAN),
                    largest_tilt_deg: self.balance.largest_tilt.to_degrees(),
                });
            }
        }
        rows
    }

    /// `values[i_polar][i_azimuth]` (s; NaN beyond the cap) for the heat map.
    pub fn values(&self) -> Vec<Vec<f64>> {
        self.time
            .iter()
            .map(|r| r.iter().map(|t| t.unwrap_or(f64::NAN)).collect())
            .collect()
    }

    /// Shortest and longest time off the vertical (s).
    pub fn time_range(&self) -> [f64; 2] {
        let all: Vec<f64> = self
            .time
            .iter()
            .flatten()
            .flatten()
            .copied()
            .filter(|t| *t > 0.0)
            .collect();
        [
            all.iter().copied().fold(f64::INFINITY, f64::min),
            all.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ]
    }

    /// The key numbers.
    pub fn summary(&self) -> ReachableSummary {
        ReachableSummary {
            largest_tilt_deg: self.balance.largest_tilt.to_degrees(),
            righting_stiffness: self.balance.righting_stiffness,
            torque_at_limit: self.balance.torque_at_limit,
            hold_rates_per_sin_rad_s: self.balance.rates_per_sin.clone(),
            com_offset: self.com_offset,
            time_range_s: self.time_range(),
            failed: self.failed,
        }
    }

    /// The checks: every direction of the cap is reached by a plan, and the cap's edge is
    /// the torque balance at the motor limit.
    pub fn checks(&self) -> Vec<Check> {
        let k = self.balance.righting_stiffness;
        let edge = k * self.balance.largest_tilt.sin();
        let balance_gap = (edge - self.balance.torque_at_limit).abs() / k;
        let inside: usize = self
            .polar_deg
            .iter()
            .filter(|p| p.to_radians() <= self.balance.largest_tilt)
            .count()
            * self.azimuth_deg.len();
        vec![
            check(
                NAME,
                "every direction within the largest held tilt can be turned to and held (time-optimal plan from upright)".into(),
                format!("{} of {} grid directions in the cap reached", inside - self.failed, inside),
                Verdict::grade(self.failed == 0, self.failed * 10 < inside),
                "agrees when every grid direction with theta <= theta_max has a plan that ends aligned and at rest".into(),
            ),
            check(
                NAME,
                "the largest held tilt is where the righting couple m g r_m sin(theta) equals the largest spin torque at the motor limit".into(),
                format!(
                    "theta_max = {:.2} deg: m g r_m sin(theta_max) = {:.3e} N m, spin torque at {} rad/s = {:.3e} N m",
                    self.balance.largest_tilt.to_degrees(),
                    edge,
                    self.limits.max_spin_rate,
                    self.balance.torque_at_limit
                ),
                Verdict::grade(balance_gap < 1e-9, balance_gap < 1e-3),
                "agrees when the two torques match to 1e-9 of m g r_m".into(),
            ),
        ]
    }

    /// The report section.
    pub fn section(&self, checks: &[Check]) -> String {
        let s = self.summary();
        let mut r = String::from("## Reachable directions of the free swimmer (`reachable_directions`)\n\n");
        let _ = writeln!(
            r,
            "The paper's robot free in the fluid, with its {:.0} mm centre-of-mass offset and the test platform's \
             limits ({} rad/s, {} rad/s^2): which directions of its axis z_B it can turn to and hold, and the \
             time-optimal time from upright to each (the map; grey: unreachable).\n",
            self.com_offset * 1e3,
            self.limits.max_spin_rate,
            self.limits.max_spin_acceleration
        );
        let _ = writeln!(
            r,
            "**The tilt limit is a torque balance.** Held at a tilt theta the body must be at rest, so the mean \
             spin torque of the flagella must cancel the righting couple of the offset centre of mass, m g r_m \
             sin(theta) with m g r_m = {:.3e} N m. The pair's torque lies in a plane of the body (counter-rotation \
             tilts, co-rotation rolls), which fixes the roll at the hold; the largest torque the motors give \
             against the couple at |omega_j| <= {} rad/s is {:.3e} N m (rates {:.1} and {:.1} rad/s per unit \
             sin(theta)). So sin(theta_max) = {:.3e} / {:.3e}: **theta_max = {:.2} deg**. Beyond it the couple turns \
             the axis back up whatever the motors do; below it every azimuth is reachable, gravity being \
             axisymmetric. The time grows with the tilt (the axis turns at most at the pair's tilt rate, and near \
             the limit the hold takes nearly all of the motors' range): from {:.2} s to {:.2} s over the map. A \
             target beyond the limit is refused by `flagella control` with the largest reachable tilt.\n",
            s.righting_stiffness,
            self.limits.max_spin_rate,
            s.torque_at_limit,
            s.hold_rates_per_sin_rad_s.first().copied().unwrap_or(f64::NAN),
            s.hold_rates_per_sin_rad_s.get(1).copied().unwrap_or(f64::NAN),
            s.torque_at_limit,
            s.righting_stiffness,
            s.largest_tilt_deg,
            s.time_range_s[0],
            s.time_range_s[1]
        );
        super::report::verdicts(&mut r, checks);
        r
    }
}
