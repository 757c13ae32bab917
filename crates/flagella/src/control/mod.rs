//! Attitude control of the bi-flagellated robot (the paper's sections "Control scheme of
//! pivot tumbling" and "Attitude control of bi-flagellated robot", and beyond them).
//!
//! * [`state_space`]: the paper's linear model `x' = A x + B u`, `x = [beta, beta']`, its
//!   eigenvalues and steady state, with the torque and thrust slopes identified from
//!   simulated period averages ([`Identification`]).
//! * [`inverse`]: the spin rates that hold `beta_ref` under `f_1 + f_2 = 0` and the motor and
//!   thrust limits, with the largest reachable pitch when the reference is beyond them.
//! * [`pid`], [`lqr`]: feedback laws (PID with anti-windup; LQR/LQI from the CARE).
//! * [`closed_loop`]: the full nonlinear pivot simulation (RSS forces at the current phases,
//!   `sin(beta)`, BDF2) driven by a controller with sampling, sensor noise, motor saturation,
//!   a rate limit and a disturbance torque; tracking metrics.
//! * [`session`]: a whole `flagella control` run: identification, inverse problem, closed
//!   loop, summary and time series.
//! * [`free_swimming`]: turning the free swimmer's axis to a target direction with the two
//!   spin rates, then swimming along it (the paper's future work).
//! * [`optimal`]: time- and energy-optimal plans on a phase-averaged planning model, applied
//!   open loop or by MPC to the full simulation, and the reachable directions.
//!
//! The commands change in time, so the flagellar phases are integrated here from the applied
//! rates, `phase_j(t) = phase_j(0) - chi_j int omega_j dt` ([`crate::body::Robot::phase_after`]).
//!
//! A controller acts on any subset of the motors through an [`Actuation`] pattern: one
//! scalar command `u` sets `omega_j = u p_j` (`p_j = 0`: motor `j` at rest); the paper's pair
//! uses `p = (1, -1)`.

pub mod closed_loop;
mod free_plant;
pub mod free_swimming;
pub mod inverse;
pub mod lqr;
pub mod optimal;
pub mod pid;
pub mod session;
pub mod state_space;

pub use closed_loop::{
    simulate_pivot, ClosedLoopOptions, ClosedLoopRun, ControlSample, ControllerKind, Disturbance,
    SegmentMetrics, TrackingMetrics,
};
pub use free_swimming::{simulate_free, FreeControlOptions, FreeControlRun, FreeControlSample, FreeTurnMap};
pub use inverse::{InverseSolution, MotorLimits};
pub use lqr::{Lqr, LqrWeights};
pub use pid::{Pid, PidGains};
pub use state_space::{Identification, StateSpace};

use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

/// How one scalar command drives the motors: `omega_j = u p_j`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Actuation {
    /// `p_j` in `[-1, 1]`, the largest magnitude 1; `0` leaves motor `j` at rest.
    pub pattern: Vec<f64>,
}

impl Actuation {
    /// The paper's maximum-torque pattern of its pair, `f_1 + f_2 = 0`: `p = (1, -1)`.
    pub fn paper() -> Self {
        Actuation {
            pattern: vec![1.0, -1.0],
        }
    }

    /// The default for `count` flagella: the paper's `(1, -1)` for two, none otherwise.
    pub fn default_for(count: usize) -> Option<Self> {
        (count == 2).then(Actuation::paper)
    }

    /// Checks the pattern against a robot of `count` flagella (field `control.pattern`).
    pub fn validate(&self, count: usize) -> Result<()> {
        let bad = |why: String| FlagellaError::invalid("control.pattern", format!("{:?}", self.pattern), why);
        if self.pattern.len() != count {
            return Err(bad(format!("needs one entry per flagellum ({count})")));
        }
        if self.pattern.iter().any(|p| !p.is_finite() || p.abs() > 1.0) {
            return Err(bad("entries must lie in [-1, 1]".into()));
        }
        if self.pattern.iter().fold(0.0f64, |m, p| m.max(p.abs())) != 1.0 {
            return Err(bad(
                "the largest |entry| must be 1 (the motor limit applies to it)".into(),
            ));
        }
        Ok(())
    }

    /// The motor rates for the command `u` (rad/s).
    pub fn rates(&self, u: f64) -> Vec<f64> {
        self.pattern.iter().map(|p| u * p).collect()
    }

    /// The common (co-rotating) pattern of the same motors: `1` where `p_j != 0`.
    pub fn common(&self) -> Actuation {
        Actuation {
            pattern: self
                .pattern
                .iter()
                .map(|p| if *p == 0.0 { 0.0 } else { 1.0 })
                .collect(),
        }
    }
}

/// The next sampling instant after the one at `t` on the grid `next + k period`, at most
/// one per time step: periods below the step (even ones too small to move `next` in floating
/// point) sample every step.
pub(crate) fn next_sample_after(next: f64, t: f64, period: f64, dt: f64) -> f64 {
    let due = t + 1e-9 * dt;
    let mut next = next;
    for _ in 0..4 {
        if next > due {
            return next;
        }
        next += period;
    }
    if next > due {
        next
    } else {
        // A period far below the step: the grid point after `t`, or the next step.
        let grid = ((due / period).floor() + 1.0) * period;
        if grid > due && grid.is_finite() {
            grid.min(t + dt)
        } else {
            t + dt
        }
    }
}

/// How a reference schedule is read between its points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceInterpolation {
    /// Hold each point's value until the next point's time.
    Step,
    /// Linear between points (a repeated time makes a step); constant beyond the ends.
    #[default]
    Linear,
}

/// A piecewise reference pitch `beta_ref(t)` (rad): points `(t, beta)` with non-decreasing
/// times (a repeated time is a jump: the later point holds from that time on).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reference {
    /// `(time s, pitch rad)` points.
    pub points: Vec<(f64, f64)>,
    /// Interpolation.
    pub interpolation: ReferenceInterpolation,
}

impl Reference {
    /// A constant reference.
    pub fn constant(beta: f64) -> Self {
        Reference {
            points: vec![(0.0, beta)],
            interpolation: ReferenceInterpolation::Step,
        }
    }

    /// Checks ordering and finiteness (field `control.reference`).
    pub fn validate(&self) -> Result<()> {
        if self.points.is_empty() {
            return Err(FlagellaError::invalid(
                "control.reference",
                "[]",
                "needs at least one [time, pitch] point",
            ));
        }
        for (i, (t, b)) in self.points.iter().enumerate() {
            if !t.is_finite() || !b.is_finite() || *t < 0.0 {
                return Err(FlagellaError::invalid(
                    "control.reference",
                    format!("point {i}: [{t}, {b}]"),
                    "times must be finite and >= 0, pitches finite (rad)",
                ));
            }
        }
        for w in self.points.windows(2) {
            if w[1].0 < w[0].0 {
                return Err(FlagellaError::invalid(
                    "control.reference",
                    format!("time {} after {}", w[1].0, w[0].0),
                    "times must be non-decreasing (a repeated time is a step)",
                ));
            }
        }
        Ok(())
    }

    /// `beta_ref(t)` (rad).
    pub fn value(&self, t: f64) -> f64 {
        let p = &self.points;
        let i = p.partition_point(|&(ti, _)| ti <= t);
        if i == 0 {
            return p[0].1;
        }
        let (t0, b0) = p[i - 1];
        match self.interpolation {
            ReferenceInterpolation::Step => b0,
            ReferenceInterpolation::Linear => match p.get(i) {
                Some(&(t1, b1)) if t1 > t0 => b0 + (b1 - b0) * (t - t0) / (t1 - t0),
                _ => b0,
            },
        }
    }

    /// Distinct point times: the starts of the reference's segments.
    pub fn segment_starts(&self) -> Vec<f64> {
        let mut starts: Vec<f64> = Vec::new();
        for &(t, _) in &self.points {
            if starts.last().is_none_or(|&l| t > l) {
                starts.push(t);
            }
        }
        if starts.first().is_none_or(|&f| f > 0.0) {
            starts.insert(0, 0.0);
        }
        starts
    }

    /// Largest |beta_ref| (rad).
    pub fn max_abs(&self) -> f64 {
        self.points.iter().fold(0.0, |m, p| m.max(p.1.abs()))
    }
}

/// Deterministic Gaussian noise: xorshift64* with the Box-Muller transform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    state: u64,
    spare: Option<f64>,
}

impl Noise {
    /// Seeded generator (seed 0 is replaced by a fixed non-zero value).
    pub fn new(seed: u64) -> Self {
        Noise {
            state: if seed == 0 { 0x9E37_79B9_7F4A_7C15 } else { seed },
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        let mut x = self.state;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.state = x;
        let r = x.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((r >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal sample.
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let a = 2.0 * std::f64::consts::PI * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}
