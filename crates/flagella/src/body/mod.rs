//! The robot: a rigid head carrying any number of rigid helical flagella, each with its own
//! mounting, geometry, phase and motor (docs/model.md sections 1, 3).
//!
//! * [`head`]: shape (cylinder, sphere, prolate spheroid), mass, inertia, drag, righting.
//! * [`flagellum`]: a flagellum's geometry ([`FlagellumDesign`]) and mounting ([`Flagellum`]).
//! * [`spin`]: motors, constant or tabulated ([`Motor`], [`SpinSchedule`]).
//! * [`robot`]: the assembly ([`Robot`]), with the paper's two-flagella layout.
//!
//! Body frame `B`: origin at the head's geometric centre (COG); `z_B` is the head's axis. In
//! the paper's layout ([`Robot::pair`]) both flagellar axes point along `+z_B` from the head's
//! far face, flagellum 1 at `x_B = +d/2`, flagellum 2 at `x_B = -d/2`. Pitch `beta` is
//! rotation about `y_B`; in the pivot set-up `beta = 0` has `z_B` along the vertical `z_I`,
//! so the flagella point up and the centre of mass sits `r_m` below the COG (along `-z_B`),
//! giving the righting moment `-m g r_m sin(beta)` about `y_B`.
//!
//! Spin convention: `omega_j > 0` is counter-clockwise seen from the head looking along the
//! flagellum's `direction`, i.e. its angular velocity relative to the head is
//! `-omega_j direction_j`. A right-handed helix spun with `omega > 0` pushes the fluid towards
//! its tips and is pushed the other way (towards `-z_B`, "down" at `beta = 0` in the
//! paper's layout), as the paper's Fig. 4 says (tested).

pub mod flagellum;
pub mod head;
pub mod robot;
pub mod spin;

pub use flagellum::{Flagellum, FlagellumDesign};
pub use head::{Head, HeadShape};
pub use robot::Robot;
pub use spin::{Motor, MotorFields, SpinInterpolation, SpinSchedule};
