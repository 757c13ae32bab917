//! Evaluating one point: its run configuration ([`SweepPlan::config_at`]) and the sweep's
//! quantity on it (`evaluate_config`: period-averaged loads, the analytic steady state or a
//! simulation of the pivot model), the outputs or the error kept in a [`PointResult`].

use super::config::Quantity;
use super::plan::{Point, SweepPlan};
use crate::config::{RunConfig, Setup};
use crate::dynamics::loads::{DirectLoads, LoadProvider, PhaseResponse};
use crate::{FlagellaError, Result};

/// The result of one point: named outputs (units in the names) or the error that stopped it.
#[derive(Debug, Clone, PartialEq)]
pub struct PointResult {
    /// Point index.
    pub index: usize,
    /// Coordinates (as in [`Point`]).
    pub coordinates: Vec<f64>,
    /// Outputs in a fixed order, e.g. `("thrust_1_N", 1.2e-3)`.
    pub outputs: Vec<(String, f64)>,
    /// Why the point has no (or partial) outputs.
    pub error: Option<String>,
}

impl PointResult {
    /// The result at `point` of an evaluation: its outputs, or none and the error's message.
    pub fn of(point: &Point, result: Result<Vec<(String, f64)>>) -> Self {
        let (outputs, error) = match result {
            Ok(o) => (o, None),
            Err(e) => (Vec::new(), Some(e.to_string())),
        };
        PointResult {
            index: point.index,
            coordinates: point.coordinates.clone(),
            outputs,
            error,
        }
    }

    /// The value of output `name`.
    pub fn output(&self, name: &str) -> Option<f64> {
        self.outputs.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }
}

/// A load provider that remembers the first condition estimate.
struct Recording {
    inner: DirectLoads,
    condition: Option<f64>,
}

impl LoadProvider for Recording {
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse> {
        let r = self.inner.response(phase)?;
        if self.condition.is_none() {
            self.condition = r.condition;
        }
        Ok(r)
    }
}

/// Evaluates `quantity` for one run configuration (single-threaded). The outputs start with
/// the point's geometry (of flagellum 1: `helix_radius_m`, `pitch_m`, `axial_length_m`; the
/// pair's `spacing_m` when the robot is a pair) and rates (`omega_{i}_rad_s`, `i = 1..N`),
/// then:
///
/// * loads: `thrust_{i}_N`, `torque_y_N_m`, `torque_amplitude_N_m`, `damping_N_m_s`, `F_bar`
///   (of flagellum 1), `T_bar`, `condition`;
/// * steady: `torque_y_N_m`, `steady_torque_N_m`, `steady_pitch_analytic_rad`,
///   `time_constant_s`;
/// * pivot: `steady_pitch_rad`, `steady_pitch_analytic_rad` (NaN if the robot tumbles),
///   `rise_time_s` (NaN if never reached), `pitch_oscillation_amplitude_rad`.
///
/// Rates are the constant `spin.omega` (a table's final rates).
pub fn evaluate_config(
    config: &RunConfig,
    quantity: Quantity,
    phase_samples: usize,
) -> Result<Vec<(String, f64)>> {
    let problem = config.build()?;
    if problem.wall.is_some() {
        return Err(FlagellaError::invalid(
            "wall",
            "given",
            "sweeps evaluate robots without a wall (run `flagella run` for a robot near a wall)",
        ));
    }
    let setup = match &problem.setup {
        Setup::Pivot(s) => s.clone(),
        Setup::Free(_) | Setup::Clamped => {
            return Err(FlagellaError::invalid(
                "setup",
                config.setup.name(),
                "sweeps evaluate the pivot set-up",
            ))
        }
    };
    let simulation = problem.simulation();
    let model = simulation.pivot_model(&setup);
    let mut loads = Recording {
        inner: simulation.direct_loads(model.load_request()),
        condition: None,
    };
    let omega = problem.spin.omega(problem.time.duration);
    let f = &problem.robot.flagella[0].design;
    let mut out: Vec<(String, f64)> = Vec::new();
    let mut put = |name: &str, v: f64| out.push((name.to_string(), v));
    put("helix_radius_m", f.helix_radius);
    put("pitch_m", f.pitch);
    put("axial_length_m", f.axial_length);
    if let Some(d) = problem.robot.pair_spacing() {
        put("spacing_m", d);
    }
    for (i, w) in omega.iter().enumerate() {
        put(&format!("omega_{}_rad_s", i + 1), *w);
    }
    let w = omega.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    match quantity {
        Quantity::Loads => {
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let l = f.contour_length_per_turn();
            let mu = problem.viscosity;
            let r = f.helix_radius;
            for (i, t) in avg.thrust.iter().enumerate() {
                put(&format!("thrust_{}_N", i + 1), *t);
            }
            put("torque_y_N_m", avg.torque_y);
            put("torque_amplitude_N_m", avg.torque_amplitude);
            put("damping_N_m_s", avg.damping);
            // The normalised loads need a spin; RFT has no condition number: left out, so
            // that every output is a finite number (an empty cell in the merged CSV).
            if w > 0.0 {
                put("F_bar", avg.thrust[0] / (mu * w * r * l));
                put("T_bar", avg.torque_y / (mu * w * r * r * l));
            }
            if let Some(c) = loads.condition {
                put("condition", c);
            }
        }
        Quantity::Steady => {
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let s = model.steady_state(&avg)?;
            put("torque_y_N_m", avg.torque_y);
            put("steady_torque_N_m", s.torque);
            put("steady_pitch_analytic_rad", s.pitch);
            put("time_constant_s", s.time_constant);
        }
        Quantity::Pivot => {
            let run = model.simulate(&mut loads, 0, &mut |_, _| {})?;
            let samples = &run.samples;
            let end = samples.last().map_or(0.0, |s| s.time);
            let window = if w > 0.0 {
                (2.0 * std::f64::consts::PI / w).min(0.5 * end)
            } else {
                0.1 * end
            };
            let last: Vec<f64> = samples
                .iter()
                .filter(|s| s.time > end - window + 1e-12)
                .map(|s| s.beta)
                .collect();
            let steady = last.iter().sum::<f64>() / last.len().max(1) as f64;
            let amplitude = 0.5
                * (last.iter().cloned().fold(f64::MIN, f64::max)
                    - last.iter().cloned().fold(f64::MAX, f64::min));
            let avg = model.period_average(&mut loads, &omega, phase_samples)?;
            let analytic = model.steady_state(&avg).ok().map(|s| s.pitch);
            let start = samples[0].beta;
            let rise = samples
                .iter()
                .find(|s| (s.beta - start).abs() >= (1.0 - (-1.0f64).exp()) * (steady - start).abs())
                .map(|s| s.time);
            put("steady_pitch_rad", steady);
            // Left out when the robot tumbles (no steady state) or never rises.
            if let Some(a) = analytic {
                put("steady_pitch_analytic_rad", a);
            }
            if let Some(t) = rise {
                put("rise_time_s", t);
            }
            put("pitch_oscillation_amplitude_rad", amplitude);
        }
    }
    Ok(out)
}

/// The default evaluator: [`SweepPlan::config_at`] then `evaluate_config` (the sweep's
/// quantity on that configuration; the outputs are listed in docs/sweeps.md); any error
/// (invalid configuration, ill-conditioned system, unreachable steady state) is recorded in
/// the result.
pub fn evaluate_point(plan: &SweepPlan, point: &Point) -> PointResult {
    let result = plan
        .config_at(point)
        .and_then(|c| evaluate_config(&c, plan.config.quantity, plan.config.phase_samples));
    PointResult::of(point, result)
}
