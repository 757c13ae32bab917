//! One rigid helical flagellum: its geometry ([`FlagellumDesign`]), where and how it is
//! mounted on the head, its initial phase and its motor ([`Flagellum`]).
//!
//! Mounting (body frame): the shaft starts at `position` (where it meets the head) and runs
//! along the unit `direction` (the helix axis, head to tip); the helix follows. The helix's
//! local frame is the minimal rotation taking `e_z` onto `direction`
//! ([`crate::geometry::axis_rotation`]), so `phase = 0` puts the helix start on that
//! rotation's image of `e_x`.
//!
//! Spin (docs/model.md section 1): `omega > 0` is counter-clockwise seen from the head looking
//! along `direction`, i.e. the flagellum's angular velocity relative to the head is
//! `-omega direction`, about the axis through `position`. The rigid rotation by an angle
//! `alpha` about `direction` changes the helix phase by `chi alpha` (`chi = +1` right-, `-1`
//! left-handed), so after the motor has turned by `theta = int omega dt` the phase is
//! `phase(0) - chi theta`.

use super::spin::Motor;
use crate::geometry::{Filament, Handedness, Helix, Shape};
use crate::{Result, Vec3};

/// The geometry of a helical flagellum with its straight shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct FlagellumDesign {
    /// Helix radius R (m).
    pub helix_radius: f64,
    /// Pitch lambda (m).
    pub pitch: f64,
    /// Axial length l (m).
    pub axial_length: f64,
    /// Cross-section radius r0 (m).
    pub filament_radius: f64,
    /// Handedness.
    pub handedness: Handedness,
    /// Straight shaft between the head and the helix (m): the paper's nodes n0, n1.
    pub shaft_length: f64,
}

impl FlagellumDesign {
    /// The paper's Table I flagellum with a 5 mm shaft.
    pub fn paper() -> Self {
        FlagellumDesign {
            helix_radius: 6.36e-3,
            pitch: 31.8e-3,
            axial_length: 95.4e-3,
            filament_radius: 1.58e-3,
            handedness: Handedness::Right,
            shaft_length: 5e-3,
        }
    }

    /// Contour length per turn `L = sqrt((2 pi R)^2 + lambda^2)` (m).
    pub fn contour_length_per_turn(&self) -> f64 {
        self.helix(Vec3::zeros(), 0.0).contour_length_per_turn()
    }

    /// The helix of this design starting at `origin` on an axis along `z_B`, at `phase`.
    pub fn helix(&self, origin: Vec3, phase: f64) -> Helix {
        self.helix_along(origin, Vec3::z(), phase)
    }

    /// The helix of this design starting at `origin` on the axis `direction`, at `phase`.
    pub fn helix_along(&self, origin: Vec3, direction: Vec3, phase: f64) -> Helix {
        Helix {
            helix_radius: self.helix_radius,
            pitch: self.pitch,
            axial_length: self.axial_length,
            filament_radius: self.filament_radius,
            handedness: self.handedness,
            origin,
            axis: direction,
            phase,
            shaft_length: self.shaft_length,
        }
    }

    /// Distance from the shaft base to the far end of the helix along the axis (m).
    pub fn reach(&self) -> f64 {
        self.shaft_length + self.axial_length
    }

    /// Range checks of the geometry; `field` prefixes the key names (e.g. `flagellum[1]`).
    pub fn validate(&self, field: &str) -> Result<()> {
        self.helix(Vec3::zeros(), 0.0).validate(field)
    }
}

/// A flagellum mounted on the head, with its motor.
#[derive(Debug, Clone, PartialEq)]
pub struct Flagellum {
    /// Geometry.
    pub design: FlagellumDesign,
    /// Where the shaft meets the head, body frame (m).
    pub position: Vec3,
    /// The helix axis, head to tip, body frame (unit vector).
    pub direction: Vec3,
    /// Initial phase (rad).
    pub phase: f64,
    /// The motor.
    pub motor: Motor,
}

impl Flagellum {
    /// The helix at `phase`, in the body frame.
    pub fn helix_at(&self, phase: f64) -> Helix {
        self.design.helix_along(self.position, self.direction, phase)
    }

    /// The discretised flagellum at `phase`; `field` names it in error messages.
    pub fn filament_at(&self, phase: f64, segment_length: f64, field: &str) -> Result<Filament> {
        Shape::Helix(self.helix_at(phase)).discretize(segment_length, field)
    }

    /// Angular velocity relative to the head per unit spin rate, `-direction` (rad/s per
    /// rad/s): `omega > 0` is counter-clockwise seen from the head.
    pub fn spin_axis(&self) -> Vec3 {
        -self.direction
    }

    /// Velocity of the body-frame point `x` on the flagellum spinning at `omega` relative
    /// to the head (m/s).
    pub fn spin_velocity(&self, x: &Vec3, omega: f64) -> Vec3 {
        (omega * self.spin_axis()).cross(&(x - self.position))
    }

    /// The phase after the motor has turned by `turned` (rad): `phase - chi turned`.
    pub fn phase_after(&self, turned: f64) -> f64 {
        self.phase - self.design.handedness.chirality() * turned
    }

    /// The rate of change of the phase per unit spin rate, `-chi`.
    pub fn phase_rate(&self) -> f64 {
        -self.design.handedness.chirality()
    }

    /// The tip (far end of the helix's axis), body frame (m).
    pub fn axis_end(&self) -> Vec3 {
        self.position + self.design.reach() * self.direction
    }
}
