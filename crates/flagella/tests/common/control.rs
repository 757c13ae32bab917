//! The free-swimming steering example's controller settings (examples/control_free.toml),
//! shared by the feedback and optimal-control tests.

use flagella::control::{Actuation, FreeControlOptions, MotorLimits};

/// Motor limits: `max` rad/s and 200 rad/s^2, no thrust limit.
pub fn limits(max: f64) -> MotorLimits {
    MotorLimits {
        max_spin_rate: max,
        max_spin_acceleration: 200.0,
        f_max: None,
    }
}

/// The example's feedback law towards (1, 1, 1): gains 1/s, swimming at 20 rad/s once within
/// 2 degrees, sampled every 10 ms, no frames.
pub fn feedback_towards_example_target(limits: MotorLimits) -> FreeControlOptions {
    FreeControlOptions {
        actuation: Actuation::paper(),
        target: [1.0, 1.0, 1.0],
        limits,
        turn_gain: 1.0,
        roll_gain: 1.0,
        swim_rate: 20.0,
        align_tolerance: 2.0_f64.to_radians(),
        sample_period: 0.01,
        frame_every: 0,
    }
}
