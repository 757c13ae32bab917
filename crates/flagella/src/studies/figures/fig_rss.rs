//! Fig. RSS a.2: the normalised force components on the body from each flagellum of the
//! counter-rotating pair against time.
//!
//! The paper: "Time series of normalized hydrodynamics forces F_bar along x, y, and z direction
//! with flagella spacing distance d = 0.022 m and rotation speed omega_1 = 1 rad/s and
//! omega_2 = -1 rad/s. The sinusoidal wave pattern arises due to the long-ranged hydrodynamics
//! interactions"; "The opposite sign of forces along the z-axis can cancel the propulsive
//! effect but instead generate a turn-over torque".
//!
//! The paper robot with `omega = (1, -1) rad/s`: at `t` the phases have turned by `omega t`
//! and the force on the body from flagellum `i` is `F_i = -int f_i ds` of the RSS solution
//! at those phases, `F_bar = F / (mu omega R L)`. The loads depend on the phases only, so
//! one period `2 pi / |omega|` is computed (its samples in parallel) and tiled exactly. To
//! tell the interaction from the helix's own lateral force (which rotates with its phase),
//! the lateral force `|F_perp|` of one isolated flagellum is computed beside them.

use super::{thrust_scale, FigureContext};
use crate::body::{FlagellumDesign, Robot};
use crate::dynamics::loads::{phase_response, LoadRequest};
use crate::io::table::serialize_cell;
use crate::{Result, Vec3};
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// Periods of the series.
pub const RSS_PERIODS: usize = 3;

/// Samples per period.
pub const RSS_SAMPLES_PER_PERIOD: usize = 64;

/// Fig. RSS a.2: normalised force components of each flagellum against time.
#[derive(Debug, Clone)]
pub struct FigRssForces {
    /// Spin rates (rad/s).
    pub omega: [f64; 2],
    /// Period `2 pi / |omega|` (s).
    pub period: f64,
    /// Samples per period.
    pub samples_per_period: usize,
    /// Times (s).
    pub time: Vec<f64>,
    /// `force_bar[i][c]`: normalised force component `c` (x, y, z) on the body from
    /// flagellum `i`, per time.
    pub force_bar: [[Vec<f64>; 3]; 2],
    /// Dimensional forces (N), same layout.
    pub force: [[Vec<f64>; 3]; 2],
    /// `|F_perp| / (mu omega R L)` of one isolated paper flagellum: the lateral force that
    /// rotates with its phase (the amplitude of its `x` and `y` components).
    pub isolated_lateral_bar: f64,
}

/// Fig. RSS a.2 for the paper robot at `d = 0.022 m`, `omega = (1, -1)`, over `periods`.
pub fn fig_rss_forces(
    ctx: &FigureContext,
    periods: usize,
    samples_per_period: usize,
) -> Result<FigRssForces> {
    let robot = Robot::paper();
    let omega = [1.0, -1.0];
    let period = 2.0 * PI;
    let n = periods * samples_per_period + 1;
    let times: Vec<f64> = (0..n)
        .map(|k| period * k as f64 / samples_per_period as f64)
        .collect();
    let request = LoadRequest {
        reference: Vec3::zeros(),
        resistance: false,
        check_condition: false,
    };
    // The loads repeat every period: compute one period, then tile it exactly.
    let one: Vec<Result<Vec<Vec3>>> = (0..samples_per_period)
        .into_par_iter()
        .map(|k| {
            let t = times[k];
            let phase = robot.phase_after(&[omega[0] * t, omega[1] * t]);
            let r = phase_response(&robot, &ctx.load_solver(), &phase, &request)?;
            Ok(r.loads(&omega).force)
        })
        .collect();
    let one = one.into_iter().collect::<Result<Vec<_>>>()?;
    let scale = thrust_scale(&FlagellumDesign::paper(), ctx.viscosity);
    let mut force: [[Vec<f64>; 3]; 2] = Default::default();
    let mut force_bar: [[Vec<f64>; 3]; 2] = Default::default();
    for k in 0..n {
        let Some(f) = one.get(k % samples_per_period.max(1)) else {
            break;
        };
        for i in 0..2 {
            for c in 0..3 {
                force[i][c].push(f[i][c]);
                force_bar[i][c].push(f[i][c] / scale);
            }
        }
    }
    let isolated = super::fig5_spacing::isolated_force(&FlagellumDesign::paper(), ctx)?;
    Ok(FigRssForces {
        omega,
        period,
        samples_per_period,
        time: times,
        force_bar,
        force,
        isolated_lateral_bar: isolated.x.hypot(isolated.y) / scale,
    })
}

/// One row of `fig_rss_a2_forces.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FigRssRow {
    /// Time.
    #[serde(serialize_with = "serialize_cell")]
    pub time_s: f64,
    /// `F_bar_x` of flagellum 1.
    #[serde(serialize_with = "serialize_cell")]
    pub f1_bar_x_dimensionless: f64,
    /// `F_bar_y` of flagellum 1.
    #[serde(serialize_with = "serialize_cell")]
    pub f1_bar_y_dimensionless: f64,
    /// `F_bar_z` of flagellum 1.
    #[serde(serialize_with = "serialize_cell")]
    pub f1_bar_z_dimensionless: f64,
    /// `F_bar_x` of flagellum 2.
    #[serde(serialize_with = "serialize_cell")]
    pub f2_bar_x_dimensionless: f64,
    /// `F_bar_y` of flagellum 2.
    #[serde(serialize_with = "serialize_cell")]
    pub f2_bar_y_dimensionless: f64,
    /// `F_bar_z` of flagellum 2.
    #[serde(serialize_with = "serialize_cell")]
    pub f2_bar_z_dimensionless: f64,
    /// `F_x` of flagellum 1.
    #[serde(rename = "f1_x_N", serialize_with = "serialize_cell")]
    pub f1_x: f64,
    /// `F_y` of flagellum 1.
    #[serde(rename = "f1_y_N", serialize_with = "serialize_cell")]
    pub f1_y: f64,
    /// `F_z` of flagellum 1.
    #[serde(rename = "f1_z_N", serialize_with = "serialize_cell")]
    pub f1_z: f64,
    /// `F_x` of flagellum 2.
    #[serde(rename = "f2_x_N", serialize_with = "serialize_cell")]
    pub f2_x: f64,
    /// `F_y` of flagellum 2.
    #[serde(rename = "f2_y_N", serialize_with = "serialize_cell")]
    pub f2_y: f64,
    /// `F_z` of flagellum 2.
    #[serde(rename = "f2_z_N", serialize_with = "serialize_cell")]
    pub f2_z: f64,
}

/// Mean and half peak-to-peak of a series.
pub fn mean_and_amplitude(v: &[f64]) -> (f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let max = v.iter().cloned().fold(f64::MIN, f64::max);
    let min = v.iter().cloned().fold(f64::MAX, f64::min);
    (mean, 0.5 * (max - min))
}

/// Key numbers of Fig. RSS a.2 (`figures.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RssSummary {
    /// Mean `F_bar_x` of flagellum 1.
    pub f1_bar_x_mean: f64,
    /// Its amplitude.
    pub f1_bar_x_amplitude: f64,
    /// Mean `F_bar_x` of flagellum 2.
    pub f2_bar_x_mean: f64,
    /// Mean `F_bar_y` of flagellum 1.
    pub f1_bar_y_mean: f64,
    /// Its amplitude.
    pub f1_bar_y_amplitude: f64,
    /// Mean `F_bar_y` of flagellum 2.
    pub f2_bar_y_mean: f64,
    /// Mean `F_bar_z` of flagellum 1.
    pub f1_bar_z_mean: f64,
    /// Its amplitude.
    pub f1_bar_z_amplitude: f64,
    /// Mean `F_bar_z` of flagellum 2.
    pub f2_bar_z_mean: f64,
    /// The period (s).
    pub period_s: f64,
    /// `[flagellum][component]` mean and amplitude.
    #[serde(skip)]
    pub stats: [[(f64, f64); 3]; 2],
}

impl FigRssForces {
    /// Rows of `fig_rss_a2_forces.csv`.
    pub fn rows(&self) -> Vec<FigRssRow> {
        let b = |i: usize, c: usize, k: usize| super::at(&self.force_bar[i][c], k);
        let f = |i: usize, c: usize, k: usize| super::at(&self.force[i][c], k);
        (0..self.time.len())
            .map(|k| FigRssRow {
                time_s: self.time[k],
                f1_bar_x_dimensionless: b(0, 0, k),
                f1_bar_y_dimensionless: b(0, 1, k),
                f1_bar_z_dimensionless: b(0, 2, k),
                f2_bar_x_dimensionless: b(1, 0, k),
                f2_bar_y_dimensionless: b(1, 1, k),
                f2_bar_z_dimensionless: b(1, 2, k),
                f1_x: f(0, 0, k),
                f1_y: f(0, 1, k),
                f1_z: f(0, 2, k),
                f2_x: f(1, 0, k),
                f2_y: f(1, 1, k),
                f2_z: f(1, 2, k),
            })
            .collect()
    }

    /// Samples in the whole periods of the series: the tiled series ends on the first
    /// sample of the next period, which a mean must leave out (it would count that phase
    /// twice and give the flagella different means from the same loads).
    pub fn whole_period_samples(&self) -> usize {
        let spp = self.samples_per_period.max(1);
        let whole = self.time.len().saturating_sub(1) / spp * spp;
        if whole == 0 {
            self.time.len()
        } else {
            whole
        }
    }

    /// Means (over whole periods) and amplitudes of the normalised components.
    pub fn summary(&self) -> RssSummary {
        let m = self.whole_period_samples();
        let stats: [[(f64, f64); 3]; 2] = std::array::from_fn(|i| {
            std::array::from_fn(|c| {
                let v = &self.force_bar[i][c];
                mean_and_amplitude(&v[..m.min(v.len())])
            })
        });
        RssSummary {
            f1_bar_x_mean: stats[0][0].0,
            f1_bar_x_amplitude: stats[0][0].1,
            f2_bar_x_mean: stats[1][0].0,
            f1_bar_y_mean: stats[0][1].0,
            f1_bar_y_amplitude: stats[0][1].1,
            f2_bar_y_mean: stats[1][1].0,
            f1_bar_z_mean: stats[0][2].0,
            f1_bar_z_amplitude: stats[0][2].1,
            f2_bar_z_mean: stats[1][2].0,
            period_s: self.period,
            stats,
        }
    }
}
