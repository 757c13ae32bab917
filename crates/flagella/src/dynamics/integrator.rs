//! Time stepping of the pitch equation `I beta'' = -c(t) beta' - k sin(beta) + tau(t)`.
//!
//! The head's inertia time `I/c` (about 7 ms for the paper's robot) is comparable to the
//! paper's step of 10 ms: forward Euler is stable only for `dt < 2 I / c` and rings near it.
//! The default is the second-order, L-stable BDF2 scheme (started by one implicit Euler
//! step), implicit in the stiff linear damping and in `sin(beta)` (scalar Newton), with the
//! loads evaluated at the new time. The overdamped limit `I -> 0`
//! (`c beta' = tau - k sin(beta)`) is offered too, with the same BDF2 scheme.

use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

/// Largest number of time steps of one run.
pub const MAX_STEPS: f64 = 5e7;

/// Time-stepping parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepping {
    /// Step (s).
    pub dt: f64,
    /// Duration (s).
    pub duration: f64,
    /// Scheme.
    pub integrator: Integrator,
    /// Record every this many steps.
    pub output_every: usize,
}

impl TimeStepping {
    /// Steps of `dt` over `duration` with the default scheme (BDF2), recording every
    /// `output_every` steps.
    pub fn bdf2(dt: f64, duration: f64, output_every: usize) -> Self {
        TimeStepping {
            dt,
            duration,
            integrator: Integrator::Bdf2,
            output_every,
        }
    }

    /// Range checks (fields `time.*`).
    pub fn validate(&self) -> Result<()> {
        use crate::limits::{require_in, MAX_DURATION, MIN_TIME_STEP};
        require_in("time.duration", self.duration, MIN_TIME_STEP, MAX_DURATION, "s")?;
        require_in("time.dt", self.dt, MIN_TIME_STEP, MAX_DURATION, "s")?;
        if self.dt > self.duration {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.dt,
                format!("must not exceed time.duration = {:e} s", self.duration),
            ));
        }
        if self.output_every == 0 {
            return Err(FlagellaError::invalid(
                "time.output_every",
                0,
                "must be at least 1",
            ));
        }
        if self.duration / self.dt > MAX_STEPS {
            return Err(FlagellaError::invalid(
                "time.dt",
                self.dt,
                format!("more than {MAX_STEPS:e} steps: use a larger dt"),
            ));
        }
        Ok(())
    }

    /// Number of steps.
    pub fn steps(&self) -> usize {
        (self.duration / self.dt - 1e-9).ceil() as usize
    }
}

/// The time-stepping scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Second-order backward differentiation (L-stable); the default.
    #[default]
    Bdf2,
    /// First-order implicit (backward) Euler.
    ImplicitEuler,
    /// Forward Euler, for demonstrating its instability at large `dt c / I`.
    ExplicitEuler,
    /// The overdamped limit (no head inertia), BDF2 in time.
    Overdamped,
}

impl Integrator {
    /// The config word.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Bdf2 => "bdf2",
            Integrator::ImplicitEuler => "implicit-euler",
            Integrator::ExplicitEuler => "explicit-euler",
            Integrator::Overdamped => "overdamped",
        }
    }
}

/// The coefficients of the pitch equation at the new time level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchCoefficients {
    /// Moment of inertia about the pivot axis `I` (kg m^2).
    pub inertia: f64,
    /// Rotational damping `c` (N m s).
    pub damping: f64,
    /// Righting stiffness `k = m g r_m` (N m).
    pub stiffness: f64,
    /// Driving torque `tau` (N m).
    pub torque: f64,
}

/// State `(beta, beta')` with the previous level kept for BDF2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchState {
    /// Pitch (rad).
    pub beta: f64,
    /// Pitch rate (rad/s).
    pub rate: f64,
}

/// Advances `current` (and `previous`, the level before, for BDF2) by `dt` with the
/// coefficients `new` at the new time and `old` at the current time (explicit Euler only).
pub fn step(
    integrator: Integrator,
    dt: f64,
    previous: Option<PitchState>,
    current: PitchState,
    old: &PitchCoefficients,
    new: &PitchCoefficients,
) -> PitchState {
    match integrator {
        Integrator::ExplicitEuler => {
            let acceleration =
                (old.torque - old.damping * current.rate - old.stiffness * current.beta.sin()) / old.inertia;
            PitchState {
                beta: current.beta + dt * current.rate,
                rate: current.rate + dt * acceleration,
            }
        }
        Integrator::ImplicitEuler => second_order_implicit(dt, current.beta, current.rate, new),
        Integrator::Bdf2 => match previous {
            // beta_{n+1} = (4 beta_n - beta_{n-1})/3 + (2 dt / 3) v_{n+1}, same for v.
            Some(p) => second_order_implicit(
                2.0 * dt / 3.0,
                (4.0 * current.beta - p.beta) / 3.0,
                (4.0 * current.rate - p.rate) / 3.0,
                new,
            ),
            None => second_order_implicit(dt, current.beta, current.rate, new),
        },
        Integrator::Overdamped => {
            let (h, base) = match previous {
                Some(p) => (2.0 * dt / 3.0, (4.0 * current.beta - p.beta) / 3.0),
                None => (dt, current.beta),
            };
            // beta = base + h (tau - k sin beta) / c, Newton on g(beta).
            let beta = newton(current.beta, |beta| {
                let g = beta - base - h * (new.torque - new.stiffness * beta.sin()) / new.damping;
                let dg = 1.0 + h * new.stiffness * beta.cos() / new.damping;
                (g, dg)
            });
            PitchState {
                beta,
                rate: (new.torque - new.stiffness * beta.sin()) / new.damping,
            }
        }
    }
}

/// Newton's iteration for a root of `g` from `beta`: `residual(beta) = (g, dg/dbeta)`, to a
/// step below 1e-15 relative (at most 50 iterations; the pitch equations are smooth and
/// monotone for the steps the schemes take).
fn newton(mut beta: f64, residual: impl Fn(f64) -> (f64, f64)) -> f64 {
    for _ in 0..50 {
        let (g, dg) = residual(beta);
        let delta = g / dg;
        beta -= delta;
        if delta.abs() < 1e-15 * (1.0 + beta.abs()) {
            break;
        }
    }
    beta
}

/// Solves `beta = base_beta + h v`, `v = base_rate + h (tau - c v - k sin beta) / I` for the
/// new level by Newton on `beta` (the equations are linear in `v`).
fn second_order_implicit(h: f64, base_beta: f64, base_rate: f64, new: &PitchCoefficients) -> PitchState {
    let (inertia, c, k, tau) = (new.inertia, new.damping, new.stiffness, new.torque);
    // v = (beta - base_beta) / h; residual
    // g(beta) = I (v - base_rate) - h (tau - c v - k sin beta).
    let beta = newton(base_beta + h * base_rate, |beta| {
        let v = (beta - base_beta) / h;
        let g = inertia * (v - base_rate) - h * (tau - c * v - k * beta.sin());
        let dg = inertia / h + c + h * k * beta.cos();
        (g, dg)
    });
    PitchState {
        beta,
        rate: (beta - base_beta) / h,
    }
}
