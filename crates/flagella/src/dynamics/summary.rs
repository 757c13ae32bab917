//! Run summaries computed from the recorded samples: the steady state (the simulated plateau
//! beside the analytic one), rise time, oscillation amplitudes, swimming distance and drift.
//! The front ends (CLI, Python) only serialise them (`summary.json`).

use super::clamped::ClampedRun;
use super::free::{FreeModel, FreeRun};
use super::loads::DirectLoads;
use super::pivot::{PivotModel, PivotRun, PivotSample};
use super::ReynoldsNumbers;
use crate::hydro::solver::HydroTiming;
use crate::hydro::HydroModel;
use crate::{Result, Vec3};
use serde::Serialize;
use std::f64::consts::PI;

/// What every summary starts with: the run's parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInfo {
    /// `pivot`, `free` or `clamped`.
    pub setup: &'static str,
    /// Hydrodynamic model word.
    pub model: &'static str,
    /// Coupling word.
    pub coupling: &'static str,
    /// Integrator word.
    pub integrator: &'static str,
    /// Time step (s).
    pub dt_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Whether the rotlet correction was applied.
    pub rotlet_correction: bool,
    /// Number of flagella.
    pub flagella: usize,
    /// Wall-clock time of the hydrodynamic solves (s): assembly, factorisation, solves.
    pub timing_s: HydroTiming,
}

impl RunInfo {
    /// The info of a run.
    pub fn new(
        setup: &'static str,
        model: &HydroModel,
        coupling: super::Coupling,
        time: &super::integrator::TimeStepping,
        flagella: usize,
    ) -> Self {
        RunInfo {
            setup,
            model: model.name(),
            coupling: coupling.name(),
            integrator: time.integrator.name(),
            dt_s: time.dt,
            duration_s: time.duration,
            rotlet_correction: model.rotlet_correction(),
            flagella,
            timing_s: HydroTiming::default(),
        }
    }
}

/// What elastic flagella add to a pivot, free or clamped summary; every key is absent for rigid
/// flagella (and the gap and bundling ones for fewer than two rods).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RodSummary {
    /// Elastic flagella: the tip of each at the end of the run, lab frame (m).
    #[serde(rename = "final_tip_position_m", skip_serializing_if = "Option::is_none")]
    pub final_tip_position: Option<Vec<[f64; 3]>>,
    /// Two or more elastic rods: the smallest surface gap between two rods over the run
    /// (m; negative: overlap).
    #[serde(rename = "min_gap_m", skip_serializing_if = "Option::is_none")]
    pub min_gap: Option<f64>,
    /// Two or more elastic rods: whether the tips of flagella 1 and 2 stay closer than the
    /// helix diameter `2 R` of flagellum 1 over the last quarter of the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bundled: Option<bool>,
}

/// Summary of a pivot run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PivotSummary {
    /// The run.
    #[serde(flatten)]
    pub info: RunInfo,
    /// Spin rates at the end (rad/s).
    pub omega_final_rad_s: Vec<f64>,
    /// Mean simulated pitch over the last spin period (rad).
    pub steady_pitch_rad: f64,
    /// The same in degrees.
    pub steady_pitch_deg: f64,
    /// Analytic steady pitch of the final rates (rad); `None` when the robot tumbles over.
    pub steady_pitch_analytic_rad: Option<f64>,
    /// Why there is no analytic steady state.
    pub steady_state_note: Option<String>,
    /// The balance the analytic steady state solves.
    pub steady_torque_balance: &'static str,
    /// Period-averaged thrust (`z_B` force on the body) of each flagellum (N).
    #[serde(rename = "mean_thrust_N")]
    pub mean_thrust: Vec<f64>,
    /// Period-averaged `z_B` force on the head surface from the flow the flagella drive (N;
    /// only with `[head] hydrodynamics = "surface"`).
    #[serde(rename = "mean_head_force_z_N", skip_serializing_if = "Option::is_none")]
    pub mean_head_force_z: Option<f64>,
    /// Period-averaged driving torque about the pivot, `y_B` (N m).
    #[serde(rename = "mean_torque_y_N_m")]
    pub mean_torque_y: f64,
    /// Half the peak-to-peak oscillation of the driving torque (N m).
    #[serde(rename = "torque_oscillation_amplitude_N_m")]
    pub torque_oscillation_amplitude: f64,
    /// Mean simulated torque over the last period (N m).
    #[serde(rename = "mean_torque_y_simulated_window_N_m")]
    pub mean_torque_y_simulated_window: f64,
    /// Mean of the paper's approximate torque over the last period (N m).
    #[serde(rename = "mean_torque_y_paper_approximation_N_m")]
    pub mean_torque_y_paper_approximation: f64,
    /// Half peak-to-peak of each flagellum's thrust over the last period (N).
    #[serde(rename = "thrust_oscillation_amplitude_N")]
    pub thrust_oscillation_amplitude: Vec<f64>,
    /// Half peak-to-peak of the pitch over the last period (rad).
    pub pitch_oscillation_amplitude_rad: f64,
    /// Period of the loads `2 pi / |omega|` (s).
    pub force_period_s: Option<f64>,
    /// Linearised relaxation time of the analytic steady state (s).
    pub time_constant_analytic_s: Option<f64>,
    /// First time the pitch reaches `1 - 1/e` of its plateau (s).
    pub rise_time_63_percent_s: Option<f64>,
    /// Period-averaged damping (N m s).
    #[serde(rename = "mean_damping_N_m_s")]
    pub mean_damping: f64,
    /// Inertia about the pivot (kg m^2).
    pub inertia_kg_m2: f64,
    /// `m g r_m` (N m).
    #[serde(rename = "righting_stiffness_N_m")]
    pub righting_stiffness: f64,
    /// Reynolds numbers.
    pub reynolds: ReynoldsNumbers,
    /// A reminder that fluid inertia is neglected.
    pub fluid_inertia: &'static str,
    /// The pivot, body frame (m).
    pub pivot_point_m: [f64; 3],
    /// Estimated 1-norm condition number of the RSS system at the initial phases.
    pub condition_estimate_1norm: Option<f64>,
    /// Elastic flagella: tips, gaps and bundling (keys absent for rigid flagella).
    #[serde(flatten)]
    pub rods: RodSummary,
}

/// The samples of the last `window` seconds.
fn last_window(samples: &[PivotSample], window: f64) -> Vec<&PivotSample> {
    let end = samples.last().map_or(0.0, |s| s.time);
    samples.iter().filter(|s| s.time > end - window + 1e-12).collect()
}

/// Half peak-to-peak of `values`.
fn half_range(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(lo, hi), v| (lo.min(v), hi.max(v)));
    0.5 * (hi - lo)
}

/// The averaging window at the end of a run of length `end` with final rates `omega`: one
/// spin period (at most half the run), or a tenth of the run without spin.
fn window(omega: &[f64], end: f64) -> (f64, f64) {
    let w = omega.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let window = if w > 0.0 {
        (2.0 * PI / w).min(0.5 * end)
    } else {
        0.1 * end
    };
    (w, window)
}

/// Summarises a pivot run; `loads` is a direct provider of the same robot (the period
/// average at the final rates uses 64 phases of it).
pub fn pivot_summary(
    info: RunInfo,
    model: &PivotModel,
    loads: &mut DirectLoads,
    run: &PivotRun,
    reynolds: ReynoldsNumbers,
) -> Result<PivotSummary> {
    let samples = &run.samples;
    let end = samples.last().map_or(0.0, |s| s.time);
    let omega_end = model.spin.omega(model.time.duration);
    let (w, window) = window(&omega_end, end);
    let last = last_window(samples, window);
    let mean = |f: &dyn Fn(&PivotSample) -> f64| last.iter().map(|s| f(s)).sum::<f64>() / last.len() as f64;
    let steady_simulated = mean(&|s| s.beta);
    // With a wall, the period average at the final pitch.
    super::loads::LoadProvider::set_pose(loads, &model.pose(samples.last().map_or(0.0, |s| s.beta)));
    let average = model.period_average(loads, &omega_end, 64)?;
    let steady = model.steady_state(&average);
    let (steady_analytic, time_constant, steady_error) = match &steady {
        Ok(s) => (Some(s.pitch), Some(s.time_constant), None),
        Err(e) => (None, None, Some(e.to_string())),
    };
    // The time the simulated pitch first reaches 1 - 1/e of its plateau.
    let start = samples[0].beta;
    let rise = samples
        .iter()
        .find(|s| (s.beta - start).abs() >= (1.0 - (-1.0f64).exp()) * (steady_simulated - start).abs())
        .map(|s| s.time);
    let condition = loads.checked_response(&model.robot.initial_phases())?.condition;
    let n = model.robot.count();
    Ok(PivotSummary {
        info,
        omega_final_rad_s: omega_end,
        steady_pitch_rad: steady_simulated,
        steady_pitch_deg: steady_simulated.to_degrees(),
        steady_pitch_analytic_rad: steady_analytic,
        steady_state_note: steady_error,
        steady_torque_balance:
            "m g r_m sin(beta_ss) = <tau / c> / <1 / c> (period averages over the spin phase)",
        mean_thrust: average.thrust.clone(),
        mean_head_force_z: model.robot.head.is_surface().then_some(average.head_thrust),
        mean_torque_y: average.torque_y,
        torque_oscillation_amplitude: average.torque_amplitude,
        mean_torque_y_simulated_window: mean(&|s| s.torque.iter().fold(0.0, |a, t| a + t.y)),
        mean_torque_y_paper_approximation: mean(&|s| s.torque_approx_y),
        thrust_oscillation_amplitude: (0..n)
            .map(|j| half_range(last.iter().map(|s| s.force[j].z)))
            .collect(),
        pitch_oscillation_amplitude_rad: half_range(last.iter().map(|s| s.beta)),
        force_period_s: (w > 0.0).then(|| 2.0 * PI / w),
        time_constant_analytic_s: time_constant,
        rise_time_63_percent_s: rise,
        mean_damping: average.damping,
        inertia_kg_m2: model.inertia(),
        righting_stiffness: model.robot.head.righting_stiffness(),
        reynolds,
        fluid_inertia: "neglected (Stokes flow); see reynolds",
        pivot_point_m: [model.setup.pivot.x, model.setup.pivot.y, model.setup.pivot.z],
        condition_estimate_1norm: condition,
        rods: RodSummary {
            final_tip_position: final_tips(samples.last().map(|s| s.tips.as_slice())),
            min_gap: None,
            bundled: None,
        },
    })
}

/// Elastic flagella on the pivot: the thrust, driving torque and damping averaged over the
/// simulated last window (one spin period) instead of the rigid flagella's period averages;
/// the analytic steady state stays that of rigid flagella of the same geometry (noted), with
/// `model` the coupled model (the elastic pivot's rigid counterpart).
pub fn elastic_pivot_averages(summary: &mut PivotSummary, model: &PivotModel, run: &PivotRun) {
    let end = run.samples.last().map_or(0.0, |s| s.time);
    let (_, window) = window(&model.spin.omega(model.time.duration), end);
    let last = last_window(&run.samples, window);
    let count = last.len() as f64;
    let n = model.robot.count();
    summary.mean_thrust = (0..n)
        .map(|j| last.iter().map(|s| s.force[j].z).sum::<f64>() / count)
        .collect();
    summary.mean_torque_y = summary.mean_torque_y_simulated_window;
    summary.torque_oscillation_amplitude = half_range(last.iter().map(|s| s.torque_y));
    summary.mean_damping = last.iter().map(|s| s.damping).sum::<f64>() / count;
    summary.steady_state_note = Some(
        "elastic flagella: mean_thrust_N, mean_torque_y_N_m and mean_damping_N_m_s are simulated \
         averages over the last window; steady_pitch_analytic_rad and time_constant_analytic_s are \
         those of rigid flagella of the same geometry with coupling = \"coupled\" (the elastic \
         pivot's model: head-only drag, the flagella resisting the pitch with their own drag)"
            .into(),
    );
}

/// Summary of a free-swimming run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FreeSummary {
    /// The run.
    #[serde(flatten)]
    pub info: RunInfo,
    /// Final COG position, inertial (m).
    pub final_position_m: [f64; 3],
    /// Final body axis `z_B`, inertial (unit).
    pub final_axis: [f64; 3],
    /// Final angle between `z_B` and `z_I` (rad).
    pub final_tilt_rad: f64,
    /// Largest angle between the body axis and its initial direction over the run (rad).
    pub max_axis_deviation_rad: f64,
    /// Distance from the initial position along the initial body axis (m).
    pub distance_along_initial_axis_m: f64,
    /// Distance from the initial position across the initial body axis (m).
    pub lateral_drift_m: f64,
    /// Mean speed of the COG over the run (m/s).
    pub mean_speed_m_s: f64,
    /// Mean thrust (`z_B` force on the body) of each flagellum over the run (N).
    #[serde(rename = "mean_thrust_N")]
    pub mean_thrust: Vec<f64>,
    /// Reynolds numbers.
    pub reynolds: ReynoldsNumbers,
    /// A reminder that fluid inertia is neglected.
    pub fluid_inertia: &'static str,
    /// Elastic flagella: tips, gaps and bundling (keys absent for rigid flagella).
    #[serde(flatten)]
    pub rods: RodSummary,
}

/// Summarises a free-swimming run.
pub fn free_summary(
    info: RunInfo,
    model: &FreeModel,
    run: &FreeRun,
    reynolds: ReynoldsNumbers,
) -> FreeSummary {
    let first = &run.samples[0];
    let last = run.samples.last().unwrap_or(first);
    let axis0 = first.state.axis();
    let displacement = last.state.position - first.state.position;
    let along = displacement.dot(&axis0);
    let n = run.samples.len() as f64;
    let count = model.robot.count();
    let elapsed = last.time - first.time;
    // The free swimmer has its own stepper (`dynamics::free`): report the one that ran.
    let info = RunInfo {
        integrator: if model.time.integrator == super::integrator::Integrator::Overdamped {
            "overdamped"
        } else {
            super::free::FREE_STEPPER
        },
        ..info
    };
    FreeSummary {
        info,
        final_position_m: last.state.position.into(),
        final_axis: last.state.axis().into(),
        final_tilt_rad: last.state.tilt(),
        max_axis_deviation_rad: run
            .samples
            .iter()
            .map(|s| s.state.axis().dot(&axis0).clamp(-1.0, 1.0).acos())
            .fold(0.0, f64::max),
        distance_along_initial_axis_m: along,
        lateral_drift_m: (displacement - along * axis0).norm(),
        mean_speed_m_s: if elapsed > 0.0 {
            path_length(run.samples.iter().map(|s| s.state.position)) / elapsed
        } else {
            0.0
        },
        mean_thrust: (0..count)
            .map(|j| run.samples.iter().map(|s| s.force[j].z).sum::<f64>() / n)
            .collect(),
        reynolds,
        fluid_inertia: "neglected (Stokes flow); see reynolds",
        rods: RodSummary {
            final_tip_position: final_tips(Some(last.tips.as_slice())),
            min_gap: None,
            bundled: None,
        },
    }
}

/// Length of the polyline through `points` (m).
fn path_length(points: impl Iterator<Item = Vec3>) -> f64 {
    let mut total = 0.0;
    let mut previous: Option<Vec3> = None;
    for p in points {
        if let Some(q) = previous {
            total += (p - q).norm();
        }
        previous = Some(p);
    }
    total
}

/// The distance (m) between the tips of flagella 1 and 2, `None` with fewer than two tips.
pub fn tip_separation(tips: &[Vec3]) -> Option<f64> {
    match tips {
        [a, b, ..] => Some((a - b).norm()),
        _ => None,
    }
}

/// `min_gap_m` and `bundled` of a run of two or more elastic rods from its samples
/// `(time, min_gap, tips)`: the smallest gap over the run, and whether the tip separation
/// stays below `diameter` (m) at every sample of the last quarter of the run; `(None, None)`
/// for rigid flagella or a single rod.
pub fn rod_pair_summary<'a>(
    samples: impl Iterator<Item = (f64, Option<f64>, &'a [Vec3])> + Clone,
    diameter: f64,
) -> (Option<f64>, Option<bool>) {
    let end = samples.clone().map(|s| s.0).fold(0.0, f64::max);
    let min_gap = samples.clone().filter_map(|s| s.1).reduce(f64::min);
    if min_gap.is_none() {
        return (None, None);
    }
    let bundled = samples
        .filter(|s| s.0 >= 0.75 * end)
        .all(|s| tip_separation(s.2).is_some_and(|d| d < diameter));
    (min_gap, Some(bundled))
}

/// The tips of the last sample (elastic flagella), `None` for rigid flagella.
fn final_tips(tips: Option<&[Vec3]>) -> Option<Vec<[f64; 3]>> {
    tips.filter(|t| !t.is_empty())
        .map(|t| t.iter().map(|x| (*x).into()).collect())
}

/// Summary of a clamped run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClampedSummary {
    /// The run.
    #[serde(flatten)]
    pub info: RunInfo,
    /// Mean thrust (`z_B` force on the head) of each flagellum over the run (N).
    #[serde(rename = "mean_thrust_N")]
    pub mean_thrust: Vec<f64>,
    /// Mean total force on the head over the run, body frame (N).
    #[serde(rename = "mean_force_N")]
    pub mean_force: [f64; 3],
    /// Mean total torque on the head about the COG over the run, body frame (N m).
    #[serde(rename = "mean_torque_N_m")]
    pub mean_torque: [f64; 3],
    /// Half peak-to-peak of each flagellum's thrust over the run (N).
    #[serde(rename = "thrust_oscillation_amplitude_N")]
    pub thrust_oscillation_amplitude: Vec<f64>,
    /// Reynolds numbers.
    pub reynolds: ReynoldsNumbers,
    /// A reminder that fluid inertia is neglected.
    pub fluid_inertia: &'static str,
    /// Elastic flagella: tips, gaps and bundling (keys absent for rigid flagella).
    #[serde(flatten)]
    pub rods: RodSummary,
}

/// Summarises a clamped run.
pub fn clamped_summary(info: RunInfo, run: &ClampedRun, reynolds: ReynoldsNumbers) -> ClampedSummary {
    let n = run.samples.len() as f64;
    let count = run.samples.first().map_or(0, |s| s.force.len());
    let mut force = Vec3::zeros();
    let mut torque = Vec3::zeros();
    for s in &run.samples {
        force += s.force.iter().fold(Vec3::zeros(), |a, f| a + f);
        torque += s.torque.iter().fold(Vec3::zeros(), |a, t| a + t);
    }
    ClampedSummary {
        info,
        mean_thrust: (0..count)
            .map(|j| run.samples.iter().map(|s| s.force[j].z).sum::<f64>() / n)
            .collect(),
        mean_force: (force / n).into(),
        mean_torque: (torque / n).into(),
        thrust_oscillation_amplitude: (0..count)
            .map(|j| half_range(run.samples.iter().map(|s| s.force[j].z)))
            .collect(),
        reynolds,
        fluid_inertia: "neglected (Stokes flow); see reynolds",
        rods: RodSummary {
            final_tip_position: final_tips(run.samples.last().map(|s| s.tips.as_slice())),
            min_gap: None,
            bundled: None,
        },
    }
}
