//! The pivot runs shared by Fig. 6 and Fig. 7: the pivot model of a robot counter-rotating
//! at `(omega, -omega)`, its direct loads, the period average and analytic steady state of
//! the pivot grids' evaluator ([`pivot_average`]), and the simulated pitch history with its
//! plateau ([`pitch_series`], [`PitchRun`]).
//!
//! The pitch equation about the pivot (docs/model.md section 4), `I beta'' + c beta' + m g
//! r_m sin(beta) = tau(t)`, is integrated by BDF2 with tabulated loads along the
//! counter-rotating phase line; the plateau is the mean over the last spin period. The
//! analytic steady state is `m g r_m sin(beta_ss) = <tau / c> / <1 / c>` over the phases
//! (`<tau>` when `c` is constant, as in the paper coupling).

use super::{counter_rate_of, outputs, FigureContext};
use crate::body::{Robot, SpinSchedule};
use crate::config::RunConfig;
use crate::dynamics::integrator::{Integrator, TimeStepping};
use crate::dynamics::loads::{provider_for, DirectLoads, LoadRequest};
use crate::dynamics::pivot::{PivotModel, PivotSetup};
use crate::Result;
use std::f64::consts::PI;

/// The pivot model of `robot` counter-rotating at `omega` for `duration`.
pub fn pivot_model(ctx: &FigureContext, robot: &Robot, omega: f64, duration: f64, dt: f64) -> PivotModel {
    PivotModel {
        robot: robot.clone(),
        coupling: ctx.coupling,
        viscosity: ctx.viscosity,
        setup: PivotSetup::default(),
        spin: SpinSchedule::constant(&[omega, -omega]),
        time: TimeStepping {
            dt,
            duration,
            integrator: Integrator::Bdf2,
            output_every: 1,
        },
    }
}

/// The direct loads of `model` (no condition estimate).
pub fn direct(ctx: &FigureContext, model: &PivotModel) -> DirectLoads {
    let request = LoadRequest {
        check_condition: false,
        ..model.load_request()
    };
    ctx.direct_loads(&model.robot, request)
}

/// The pivot grids' evaluator: the robot of the point's configuration counter-rotating at its
/// `spin.omega = (omega, -omega)`, period-averaged over `samples` phases: `thrust_1_N`,
/// `thrust_2_N`, `torque_y_N_m` (about the pivot) and `steady_pitch_analytic_rad` (NaN when
/// the robot tumbles over).
pub fn pivot_average(ctx: &FigureContext, config: &RunConfig, samples: usize) -> Result<Vec<(String, f64)>> {
    let robot = config.robot()?;
    let omega = counter_rate_of(config)?;
    let model = pivot_model(ctx, &robot, omega, 1.0, 0.01);
    let mut loads = direct(ctx, &model);
    let average = model.period_average(&mut loads, &[omega, -omega], samples)?;
    let steady = model.steady_state(&average).map_or(f64::NAN, |s| s.pitch);
    let thrust = |j: usize| average.thrust.get(j).copied().unwrap_or(f64::NAN);
    Ok(outputs([
        ("thrust_1_N", thrust(0)),
        ("thrust_2_N", thrust(1)),
        ("torque_y_N_m", average.torque_y),
        ("steady_pitch_analytic_rad", steady),
    ]))
}

/// The pitch history of one counter-rotating run and its plateau.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchSeries {
    /// Times (s).
    pub time: Vec<f64>,
    /// Pitch (rad).
    pub pitch: Vec<f64>,
    /// Mean pitch over the last period (rad).
    pub plateau: f64,
}

/// Simulates `robot` on the pivot counter-rotating at `omega` for `duration`.
pub fn pitch_series(
    ctx: &FigureContext,
    robot: &Robot,
    omega: f64,
    duration: f64,
    dt: f64,
) -> Result<PitchSeries> {
    let model = pivot_model(ctx, robot, omega, duration, dt);
    // The run follows the counter-rotating phase line: tabulated loads (equal to the
    // direct solve to rounding, tests/fast_paths.rs) make the time stepping cheap.
    let mut table = provider_for(direct(ctx, &model), &model.spin, 64)?;
    let run = model.simulate(table.as_mut(), 0, &mut |_, _| {})?;
    let period = 2.0 * PI / omega.abs();
    let end = run.samples.last().map_or(0.0, |s| s.time);
    let last: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.time > end - period + 1e-12)
        .map(|s| s.beta)
        .collect();
    Ok(PitchSeries {
        time: run.samples.iter().map(|s| s.time).collect(),
        pitch: run.samples.iter().map(|s| s.beta).collect(),
        plateau: last.iter().sum::<f64>() / last.len().max(1) as f64,
    })
}

/// Simulated pitch history and analytic steady state of one counter-rotating run.
#[derive(Debug, Clone)]
pub struct PitchRun {
    /// `omega` (rad/s), `omega = (omega, -omega)`.
    pub omega: f64,
    /// Times (s).
    pub time: Vec<f64>,
    /// Pitch (rad).
    pub pitch: Vec<f64>,
    /// Mean pitch over the last period (rad).
    pub plateau: f64,
    /// Analytic steady pitch (rad), NaN when unreachable.
    pub steady: f64,
    /// Period-averaged exact torque (N m).
    pub torque: f64,
    /// Period-averaged thrust of each flagellum (N).
    pub thrust: Vec<f64>,
}

impl PitchRun {
    /// The spin period `2 pi / |omega|` (s).
    pub fn period(&self) -> f64 {
        2.0 * PI / self.omega.abs()
    }

    /// The mean pitch over each whole spin period from `t = 0` (rad); the last, incomplete
    /// period is left out.
    pub fn period_means(&self) -> Vec<f64> {
        let period = self.period();
        let mut means = Vec::new();
        let (mut sum, mut count, mut window) = (0.0, 0usize, 0.0);
        for (t, b) in self.time.iter().zip(&self.pitch) {
            let w = (t / period).floor();
            if w != window {
                if count > 0 {
                    means.push(sum / count as f64);
                }
                (sum, count, window) = (0.0, 0, w);
            }
            sum += b;
            count += 1;
        }
        means
    }

    /// Half the peak-to-peak pitch over the last period (rad): the oscillation the torque's
    /// oscillation drives about the plateau.
    pub fn oscillation(&self) -> f64 {
        let end = super::last(&self.time);
        let last: Vec<f64> = self
            .time
            .iter()
            .zip(&self.pitch)
            .filter(|(t, _)| **t > end - self.period() + 1e-12)
            .map(|(_, b)| *b)
            .collect();
        let max = last.iter().cloned().fold(f64::MIN, f64::max);
        let min = last.iter().cloned().fold(f64::MAX, f64::min);
        0.5 * (max - min)
    }
}
