//! Closed-loop attitude control of the pivot set-up on the full nonlinear simulation.
//!
//! Plant: `I beta'' = -c(t) beta' - k sin(beta) + tau(phases, omega) + tau_d(t)`, the RSS
//! torque of the flagella at their current phases (linear in the applied rates, so a new
//! rate every step costs one factorisation), stepped by the pivot model's own
//! [`PivotModel::advance`] (BDF2 by default) with the loads at the new time level, exactly as
//! [`PivotModel::simulate`].
//!
//! Actuation ([`Actuation`]): one differential rate `u` drives the motors as
//! `omega_j = u p_j`; the paper's maximum-torque constraint `f_1 + f_2 = 0` is
//! `p = (1, -1)`, `omega = (u, -u)`. The
//! controller runs every `sample_period` on the measured pitch and rate (optional Gaussian
//! noise) and holds its command (zero-order hold); the command is saturated at
//! `|u| <= u_max` (motor and thrust limits) and the motors follow it with
//! `|du/dt| <= max_spin_acceleration` (rate limit), linearly within a step, so the phases
//! advance by the exact trapezoid `int omega dt`.
//!
//! Controllers (`u_ff = k sin(beta_ref) / G` the inverse-problem feedforward, optional):
//! open loop `u = u_ff`; PID `u = u_ff + sgn(G) (k_p e + k_i int e - k_d beta')`
//! ([`super::pid`]); LQR/LQI `u = u_ff - K [beta - beta_ref, beta', int e]` ([`super::lqr`]).

use super::inverse::{self, MotorLimits};
use super::lqr::{self, LqrWeights};
use super::pid::{Pid, PidGains};
use super::state_space::{Identification, StateSpace};
use super::{Actuation, Noise, Reference};
use crate::dynamics::frame::Frame;
use crate::dynamics::integrator::PitchState;
use crate::dynamics::loads::LoadProvider;
use crate::dynamics::pivot::PivotModel;
use crate::{FlagellaError, Result, Vec3};

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerKind {
    /// The inverse-problem rates for the current reference (the paper's scheme).
    OpenLoop,
    /// PID with anti-windup.
    Pid(PidGains),
    /// LQR (LQI when the integral weight is positive) on the linearised model.
    Lqr(LqrWeights),
}

impl ControllerKind {
    /// The config word.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerKind::OpenLoop => "open-loop",
            ControllerKind::Pid(_) => "pid",
            ControllerKind::Lqr(_) => "lqr",
        }
    }
}

/// A disturbance torque pulse about `y_B`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Disturbance {
    /// Start (s).
    #[serde(rename = "start_s")]
    pub start: f64,
    /// End (s).
    #[serde(rename = "end_s")]
    pub end: f64,
    /// Torque (N m).
    #[serde(rename = "torque_N_m")]
    pub torque: f64,
}

impl Disturbance {
    /// The torque at `t`.
    pub fn at(&self, t: f64) -> f64 {
        if t >= self.start && t < self.end {
            self.torque
        } else {
            0.0
        }
    }
}

/// Options of a closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopOptions {
    /// Controller.
    pub controller: ControllerKind,
    /// Reference pitch.
    pub reference: Reference,
    /// Motor and thrust limits.
    pub limits: MotorLimits,
    /// Add the inverse-problem feedforward `k sin(beta_ref)/G` to the feedback.
    pub feedforward: bool,
    /// Controller sample period (s); at most one update per integration step.
    pub sample_period: f64,
    /// Standard deviation of the pitch measurement noise (rad).
    pub sensor_noise_std: f64,
    /// Standard deviation of the rate measurement noise (rad/s).
    pub rate_noise_std: f64,
    /// Noise seed.
    pub noise_seed: u64,
    /// Disturbance torque pulse.
    pub disturbance: Option<Disturbance>,
    /// Band `|beta - beta_ref|` for the settling time (rad).
    pub settle_tolerance: f64,
    /// Record a ParaView [`Frame`] every this many steps (0: none).
    pub frame_every: usize,
    /// How the command drives the motors.
    pub actuation: Actuation,
}

impl ClosedLoopOptions {
    /// Range checks (fields as in the `[control]` section).
    pub fn validate(&self) -> Result<()> {
        self.reference.validate()?;
        crate::error::require_positive("control.max_spin_rate", self.limits.max_spin_rate)?;
        crate::error::require_positive("control.max_spin_acceleration", self.limits.max_spin_acceleration)?;
        if let Some(f) = self.limits.f_max {
            crate::error::require_positive("control.f_max", f)?;
        }
        crate::error::require_positive("control.sample_period", self.sample_period)?;
        crate::error::require_non_negative("control.sensor_noise_std", self.sensor_noise_std)?;
        crate::error::require_non_negative("control.rate_noise_std", self.rate_noise_std)?;
        crate::error::require_positive("control.settle_tolerance", self.settle_tolerance)?;
        if let ControllerKind::Pid(g) = self.controller {
            crate::error::require_non_negative("control.kp", g.kp)?;
            crate::error::require_non_negative("control.ki", g.ki)?;
            crate::error::require_non_negative("control.kd", g.kd)?;
        }
        if let Some(d) = self.disturbance {
            crate::error::require_non_negative("control.disturbance", d.start)?;
            crate::error::require_finite("control.disturbance", d.torque)?;
            if d.end.is_nan() || d.end < d.start {
                return Err(FlagellaError::invalid(
                    "control.disturbance",
                    format!("[{}, {}, {}]", d.start, d.end, d.torque),
                    "must be [t_start, t_end >= t_start, torque N m]",
                ));
            }
        }
        Ok(())
    }
}

/// One recorded time level.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSample {
    /// Time (s).
    pub time: f64,
    /// Pitch (rad).
    pub beta: f64,
    /// Pitch rate (rad/s).
    pub rate: f64,
    /// Reference (rad).
    pub reference: f64,
    /// Last measured pitch (rad).
    pub measured: f64,
    /// Commanded rates after saturation, before the rate limit (rad/s).
    pub omega_cmd: Vec<f64>,
    /// Applied rates (rad/s).
    pub omega: Vec<f64>,
    /// Spin-induced force on the body from each flagellum, body frame (N).
    pub force: Vec<Vec3>,
    /// Spin-induced torque of each flagellum about the pivot (N m).
    pub torque: Vec<Vec3>,
    /// Flagellar torque about `y_B` (N m).
    pub torque_y: f64,
    /// The paper's `((f1 - f2) x d/2)_y` (N m).
    pub torque_approx_y: f64,
    /// Disturbance torque (N m).
    pub disturbance: f64,
}

/// Metrics of one reference segment `[start, end)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SegmentMetrics {
    /// Segment start (s).
    #[serde(rename = "start_s")]
    pub start: f64,
    /// Segment end (s).
    #[serde(rename = "end_s")]
    pub end: f64,
    /// `"step"` (the reference jumps at the start, then holds), `"hold"` (no jump) or `"ramp"`.
    pub kind: String,
    /// Reference at the end of the segment (rad).
    #[serde(rename = "target_rad")]
    pub target: f64,
    /// Change of the reference at the start (steps; from the initial pitch for the first).
    #[serde(rename = "step_size_rad")]
    pub step_size: f64,
    /// Time from the start until `|beta - beta_ref|` stays within the tolerance (s).
    #[serde(rename = "settling_time_s")]
    pub settling_time: Option<f64>,
    /// Overshoot beyond the target in the direction of the step, percent of the step.
    pub overshoot_percent: Option<f64>,
    /// Mean `beta - beta_ref` over the last second (at most half the segment) (rad).
    #[serde(rename = "steady_error_rad")]
    pub steady_error: f64,
    /// Largest `|beta - beta_ref|` after settling, or over a ramp (rad).
    #[serde(rename = "max_tracking_error_rad")]
    pub max_tracking_error: f64,
    /// Largest applied `|omega|` on the segment (rad/s).
    #[serde(rename = "peak_spin_rate_rad_s")]
    pub peak_spin_rate: f64,
}

/// Metrics of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TrackingMetrics {
    /// Per segment.
    pub segments: Vec<SegmentMetrics>,
    /// Largest applied `|omega|` (rad/s).
    #[serde(rename = "peak_spin_rate_rad_s")]
    pub peak_spin_rate: f64,
    /// Largest applied `|d omega/dt|` (rad/s^2).
    #[serde(rename = "peak_spin_acceleration_rad_s2")]
    pub peak_spin_acceleration: f64,
    /// Fraction of the controller updates with the raw command beyond the motor limit.
    #[serde(rename = "saturated_fraction_dimensionless")]
    pub saturated_fraction: f64,
    /// Fraction of the controller updates with the motor rate-limited (command further than
    /// `max_spin_acceleration * sample_period` from the applied rate).
    #[serde(rename = "rate_limited_fraction_dimensionless")]
    pub rate_limited_fraction: f64,
    /// The applied rates stayed within `max_spin_rate` and `max_spin_acceleration`.
    pub limits_respected: bool,
    /// Settling band (rad).
    #[serde(rename = "settle_tolerance_rad")]
    pub settle_tolerance: f64,
}

/// Output of a closed-loop run.
#[derive(Debug, Clone)]
pub struct ClosedLoopRun {
    /// Samples (every `output_every` steps and the last).
    pub samples: Vec<ControlSample>,
    /// Metrics (from every step).
    pub metrics: TrackingMetrics,
    /// The linear model used.
    pub state_space: StateSpace,
    /// The LQR, when used.
    pub lqr: Option<lqr::Lqr>,
    /// Snapshots for visualisation (every `frame_every` steps).
    pub frames: Vec<Frame>,
}

/// Runs the closed loop. The reference must be reachable within the limits (else
/// [`crate::error::ControlError::Unreachable`] with the largest reachable pitch).
pub fn simulate_pivot(
    model: &PivotModel,
    loads: &mut dyn LoadProvider,
    id: &Identification,
    options: &ClosedLoopOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<ClosedLoopRun> {
    model.time.validate()?;
    model.robot.validate()?;
    options.validate()?;
    options.actuation.validate(model.robot.count())?;
    let k = model.robot.head.righting_stiffness();
    for &(_, b) in &options.reference.points {
        inverse::solve(id, k, model.robot.pair_spacing(), b, &options.limits)?;
    }
    let ss = StateSpace::new(model, id);
    let design = match options.controller {
        ControllerKind::Lqr(w) => Some(lqr::design(&ss, &w)?),
        _ => None,
    };
    let sign_g = id.differential_gain.signum();
    let u_max = options.limits.max_differential_rate(id);
    let du_max = options.limits.max_spin_acceleration;
    let steps = model.time.steps();
    let dt = model.time.dt;
    let actuation = &options.actuation;
    let mut noise = Noise::new(options.noise_seed);
    let mut pid = match options.controller {
        ControllerKind::Pid(g) => Some(Pid::new(g)),
        _ => None,
    };
    let mut lqr_integral = 0.0;

    let mut state = PitchState {
        beta: model.setup.initial_pitch,
        rate: model.setup.initial_rate,
    };
    let mut turned = vec![0.0; model.robot.count()];
    // The applied differential rate u; the motors run at u p_j.
    let mut applied = 0.0;
    let mut omega = actuation.rates(applied);
    let mut frames = Vec::new();
    let response = loads.response(&model.robot.phase_after(&turned))?;
    let mut coefficients =
        model.coefficients(&response, &omega, options.disturbance.map_or(0.0, |d| d.at(0.0)));
    if model.time.integrator == crate::dynamics::integrator::Integrator::Overdamped {
        state = model.initial_state(&coefficients);
    }
    let record = |t: f64,
                  state: &PitchState,
                  response: &crate::dynamics::loads::PhaseResponse,
                  omega: &[f64],
                  cmd: f64,
                  measured: f64,
                  tau_d: f64,
                  coefficients: &crate::dynamics::integrator::PitchCoefficients| {
        let l = response.loads(omega);
        let resistance = response.resistance.map_or(0.0, |m| -m[(4, 4)] * state.rate);
        ControlSample {
            time: t,
            beta: state.beta,
            rate: state.rate,
            reference: options.reference.value(t),
            measured,
            omega_cmd: actuation.rates(cmd),
            omega: omega.to_vec(),
            torque_y: coefficients.torque - tau_d + resistance,
            torque_approx_y: model.approximate_torque_y(&l.force),
            force: l.force,
            torque: l.torque,
            disturbance: tau_d,
        }
    };
    let tau_d0 = options.disturbance.map_or(0.0, |d| d.at(0.0));
    let mut samples = vec![record(
        0.0,
        &state,
        &response,
        &omega,
        0.0,
        state.beta,
        tau_d0,
        &coefficients,
    )];
    let mut all: Vec<(f64, f64, f64, f64)> = vec![(0.0, state.beta, options.reference.value(0.0), 0.0)];
    let mut previous: Option<PitchState> = None;
    let mut next_sample = 0.0;
    let mut command = 0.0;
    let mut measured = state.beta;
    let mut saturated_steps = 0usize;
    let mut rate_limited_steps = 0usize;
    let mut updates = 0usize;
    let mut peak_acc: f64 = 0.0;
    for n in 1..=steps {
        let t_old = (n - 1) as f64 * dt;
        let t = (n as f64 * dt).min(model.time.duration);
        let h = t - t_old;
        if t_old >= next_sample - 1e-9 * dt {
            // Sample, compute and hold the command.
            let beta_m = state.beta + options.sensor_noise_std * noise.gaussian();
            let rate_m = state.rate + options.rate_noise_std * noise.gaussian();
            measured = beta_m;
            let r = options.reference.value(t_old);
            let ff = if options.feedforward || options.controller == ControllerKind::OpenLoop {
                inverse::steady_rate(id, k, r)
            } else {
                0.0
            };
            let error = r - beta_m;
            let ts = options.sample_period;
            let raw = match options.controller {
                ControllerKind::OpenLoop => ff,
                ControllerKind::Pid(_) => {
                    let p = pid.as_mut().expect("pid state");
                    ff + sign_g * (p.command(error, rate_m, 0.0))
                }
                ControllerKind::Lqr(_) => {
                    let g = &design.as_ref().expect("lqr design").gain;
                    let mut u = ff - g[0] * (beta_m - r) - g[1] * rate_m;
                    if g.len() > 2 {
                        u -= g[2] * lqr_integral;
                    }
                    u
                }
            };
            command = raw.clamp(-u_max, u_max);
            // Anti-windup: the saturation seen by the plant (motor limit, else rate limit).
            let saturation = if raw > u_max {
                1.0
            } else if raw < -u_max {
                -1.0
            } else if (command - applied).abs() > du_max * ts.max(h) {
                (command - applied).signum()
            } else {
                0.0
            };
            updates += 1;
            if raw.abs() > u_max {
                saturated_steps += 1;
            } else if saturation != 0.0 {
                rate_limited_steps += 1;
            }
            match options.controller {
                ControllerKind::Pid(_) => {
                    pid.as_mut()
                        .expect("pid")
                        .integrate(error, ts, saturation * sign_g)
                }
                ControllerKind::Lqr(_) => {
                    // u decreases with the integral of (beta - r) through -K_i.
                    let e = state_error(beta_m, r);
                    let g = &design.as_ref().expect("lqr").gain;
                    if g.len() > 2 && (saturation == 0.0 || -g[2] * e * saturation < 0.0) {
                        lqr_integral += e * ts;
                    }
                }
                ControllerKind::OpenLoop => {}
            }
            next_sample = super::next_sample_after(next_sample, t_old, options.sample_period, dt);
        }
        let delta = (command - applied).clamp(-du_max * h, du_max * h);
        applied += delta;
        let new_omega = actuation.rates(applied);
        peak_acc = peak_acc.max(delta.abs() / h);
        for j in 0..turned.len() {
            turned[j] += 0.5 * (omega[j] + new_omega[j]) * h;
        }
        omega = new_omega;
        let response = loads.response(&model.robot.phase_after(&turned))?;
        let tau_d = options.disturbance.map_or(0.0, |d| d.at(t));
        let new_coefficients = model.coefficients(&response, &omega, tau_d);
        let next = model.advance(previous, state, &coefficients, &new_coefficients, h, t)?;
        previous = Some(state);
        state = next;
        coefficients = new_coefficients;
        all.push((t, state.beta, options.reference.value(t), applied.abs()));
        if n % model.time.output_every == 0 || n == steps {
            samples.push(record(
                t,
                &state,
                &response,
                &omega,
                command,
                measured,
                tau_d,
                &coefficients,
            ));
        }
        if options.frame_every > 0 && (n % options.frame_every == 0 || n == steps) {
            frames.push(model.frame(t, state.beta, &response, &omega));
        }
        progress(n, steps);
        crate::interrupt::check()?;
    }
    let peak = all.iter().fold(0.0f64, |m, s| m.max(s.3));
    let metrics = TrackingMetrics {
        segments: segment_metrics(
            &options.reference,
            &all,
            model.setup.initial_pitch,
            options.settle_tolerance,
        ),
        peak_spin_rate: peak,
        peak_spin_acceleration: peak_acc,
        saturated_fraction: saturated_steps as f64 / updates.max(1) as f64,
        rate_limited_fraction: rate_limited_steps as f64 / updates.max(1) as f64,
        limits_respected: peak <= options.limits.max_spin_rate * (1.0 + 1e-12)
            && peak <= u_max * (1.0 + 1e-12)
            && peak_acc <= du_max * (1.0 + 1e-9),
        settle_tolerance: options.settle_tolerance,
    };
    Ok(ClosedLoopRun {
        samples,
        metrics,
        state_space: ss,
        lqr: design,
        frames,
    })
}

fn state_error(beta: f64, reference: f64) -> f64 {
    beta - reference
}

/// Tracking metrics per reference segment from `(t, beta, beta_ref, |omega|)` at every step.
pub fn segment_metrics(
    reference: &Reference,
    all: &[(f64, f64, f64, f64)],
    initial_pitch: f64,
    tolerance: f64,
) -> Vec<SegmentMetrics> {
    let end_time = all.last().map_or(0.0, |s| s.0);
    let starts: Vec<f64> = reference
        .segment_starts()
        .into_iter()
        .filter(|&s| s < end_time)
        .collect();
    let mut out = Vec::new();
    for (i, &start) in starts.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(end_time);
        let seg: Vec<&(f64, f64, f64, f64)> = all
            .iter()
            .filter(|s| s.0 >= start - 1e-12 && (s.0 < end - 1e-12 || (i + 1 == starts.len() && s.0 <= end)))
            .collect();
        if seg.is_empty() {
            continue;
        }
        let target = reference.value(end - 1e-9);
        let ramp = seg.iter().any(|s| (s.2 - target).abs() > 1e-12);
        let before = if start == 0.0 {
            initial_pitch
        } else {
            reference.value(start - 1e-9)
        };
        let step_size = reference.value(start) - before;
        let settled_from = seg
            .iter()
            .rposition(|s| (s.1 - s.2).abs() > tolerance)
            .map_or(Some(0), |p| if p + 1 < seg.len() { Some(p + 1) } else { None });
        let settling_time = settled_from.map(|p| seg[p].0 - start);
        let step_size = if step_size.abs() > 1e-9 { step_size } else { 0.0 };
        let overshoot = if !ramp && step_size != 0.0 {
            let s = step_size.signum();
            let worst = seg.iter().map(|x| (x.1 - target) * s).fold(0.0f64, f64::max);
            Some(100.0 * worst / step_size.abs())
        } else {
            None
        };
        let window = (end - start).min(2.0) * 0.5;
        let tail: Vec<f64> = seg
            .iter()
            .filter(|s| s.0 >= end - window - 1e-12)
            .map(|s| s.1 - s.2)
            .collect();
        let steady_error = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
        let from = if ramp {
            0
        } else {
            settled_from.unwrap_or(seg.len() - 1)
        };
        let max_err = seg[from..].iter().fold(0.0f64, |m, s| m.max((s.1 - s.2).abs()));
        out.push(SegmentMetrics {
            start,
            end,
            kind: if ramp {
                "ramp"
            } else if step_size != 0.0 {
                "step"
            } else {
                "hold"
            }
            .into(),
            target,
            step_size,
            settling_time,
            overshoot_percent: overshoot,
            steady_error,
            max_tracking_error: max_err,
            peak_spin_rate: seg.iter().fold(0.0f64, |m, s| m.max(s.3)),
        });
    }
    out
}
