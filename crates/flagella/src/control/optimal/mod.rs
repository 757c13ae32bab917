//! Optimal control of the free swimmer (the paper's future work, part (i)).
//!
//! * [`planning_model`]: the phase-averaged overdamped map from the motor speeds to the body
//!   velocities, tabulated from the simulator's own loads (RSS or RFT), with the head's drag,
//!   the righting couple and the mean motor power.
//! * [`trajectory`]: time-optimal and energy-optimal reorientation of `z_B` to a target by
//!   sequential convex programming on the planning model, the convex subproblems solved by
//!   Clarabel ([`qp`]), under the motors' rate and acceleration limits (the SCP iteration
//!   itself in the private `scp` module).
//! * [`mpc`]: the plans applied to the full simulation, open loop or re-planned every
//!   sample period from the (noisy) measured attitude (model-predictive control), with
//!   the rate map re-identified online from the plant's response ([`estimator`]).
//! * [`reachability`]: the directions that can be turned to and held against the righting
//!   couple, from the torque balance, and the time to reach them.

pub mod estimator;
pub mod mpc;
pub mod planning_model;
pub mod qp;
pub mod reachability;
mod scp;
pub mod trajectory;

pub use mpc::{simulate_optimal, OptimalOptions, OptimalRun};
pub use planning_model::{motor_power, PlanningModel};
pub use reachability::{largest_hold_tilt, HoldBalance};
pub use trajectory::{energy_optimal, time_optimal, Objective, Plan, PlanRequest, PlanSettings};
