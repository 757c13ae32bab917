//! The optimal controller's keys of `[control]` (free setup, `controller = "optimal"`),
//! validated into [`OptimalOptions`]: every bad value names its key and allowed range.

use super::section::{ControlSection, ControllerName};
use crate::control::optimal::{OptimalOptions, PlanSettings};
use crate::control::{Actuation, MotorLimits};
use crate::limits::{require_in, MAX_DURATION};
use crate::{FlagellaError, Result};

/// Most waypoints of `control.waypoints`.
const MAX_WAYPOINTS: usize = 64;

/// `v > 0` and at most `high` (`unit` in the message).
fn positive(field: &str, v: f64, high: f64, unit: &str) -> Result<f64> {
    crate::error::require_positive(field, v)?;
    require_in(field, v, 0.0, high, unit)
}

/// `count` in `range`, else an error naming `field`.
fn count_in(field: &str, count: usize, range: std::ops::RangeInclusive<usize>, why: &str) -> Result<()> {
    if range.contains(&count) {
        Ok(())
    } else {
        Err(FlagellaError::invalid(field, count, why))
    }
}

/// The optimal controller's options of `c` (`None` for another controller); a ParaView
/// frame every `frame_every` steps (`[time] vtk_every`, 0: none).
pub(super) fn options(
    c: &ControlSection,
    actuation: &Actuation,
    limits: MotorLimits,
    sample_period: f64,
    frame_every: usize,
) -> Result<Option<OptimalOptions>> {
    if c.controller != ControllerName::Optimal {
        return Ok(None);
    }
    if let Some(h) = c.horizon {
        positive("control.horizon", h, MAX_DURATION, "s")?;
    }
    count_in(
        "control.planning_samples",
        c.planning_samples,
        2..=64,
        "must be in 2..=64 (and planning_samples^N <= 4096)",
    )?;
    count_in(
        "control.mpc_iterations",
        c.mpc_iterations,
        1..=100,
        "must be in 1..=100",
    )?;
    positive("control.min_horizon", c.min_horizon, MAX_DURATION, "s")?;
    if let Some(h) = c.mpc_horizon {
        positive("control.mpc_horizon", h, MAX_DURATION, "s")?;
    }
    require_in("control.knot_spacing", c.knot_spacing, 1e-3, 1e3, "s")?;
    positive(
        "control.identification_window",
        c.identification_window,
        MAX_DURATION,
        "s",
    )?;
    if c.identification_window < sample_period {
        return Err(FlagellaError::invalid(
            "control.identification_window",
            c.identification_window,
            format!("must be at least the sample period ({sample_period} s)"),
        ));
    }
    count_in(
        "control.waypoints",
        c.waypoints.len(),
        0..=MAX_WAYPOINTS,
        "must list at most 64 directions [x, y, z]",
    )?;
    for (i, w) in c.waypoints.iter().enumerate() {
        if !w.iter().all(|v| v.is_finite()) || w.iter().all(|v| *v == 0.0) {
            return Err(FlagellaError::invalid(
                format!("control.waypoints[{i}]"),
                format!("{w:?}"),
                "must be a finite, non-zero direction [x, y, z]",
            ));
        }
    }
    Ok(Some(OptimalOptions {
        actuation: actuation.clone(),
        target: c.target_direction,
        waypoints: c.waypoints.clone(),
        limits,
        objective: c.objective,
        horizon: c.horizon,
        sample_period,
        align_tolerance: c.align_tolerance,
        mpc: c.mpc,
        mpc_iterations: c.mpc_iterations,
        min_horizon: c.min_horizon,
        mpc_horizon: c.mpc_horizon,
        sensor_noise_std: c.sensor_noise_std,
        noise_seed: c.noise_seed,
        identify_online: c.identify_online,
        identification_window: c.identification_window,
        planning_mismatch: false,
        plan: PlanSettings {
            knot_spacing: c.knot_spacing,
            ..Default::default()
        },
        seed_gains: [c.turn_gain, c.roll_gain],
        frame_every,
    }))
}
