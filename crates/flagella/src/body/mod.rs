//! The robot: a cylindrical head carrying two rigid helical flagella (MODEL.md sections 1, 3).
//!
//! Body frame `B`: origin at the head's geometric centre (COG); `z_B` is the common direction
//! of the flagellar axes, pointing from the head towards the tips; the head spans
//! `z_B in [-h/2, h/2]` and the flagella start on its face `z_B = h/2` at `x_B = +d/2`
//! (flagellum 1) and `x_B = -d/2` (flagellum 2), `y_B = 0`. Pitch `beta` is rotation about
//! `y_B`; in the pivot set-up `beta = 0` has `z_B` along the vertical `z_I`, so the flagella
//! point up and the centre of mass sits `r_m` below the COG (along `-z_B`), giving the
//! righting moment `-m g r_m sin(beta)` about `y_B`.
//!
//! Spin convention: `omega_j > 0` is counter-clockwise seen from the head looking along
//! `+z_B`, i.e. the flagellum's angular velocity relative to the head is `-omega_j z_B`. A
//! right-handed helix spun with `omega > 0` pushes the fluid towards its tips and is pushed
//! towards `-z_B` ("down" at `beta = 0`), as the paper's Fig. 4 says (tested).

mod head;
mod spin;

pub use head::Head;
pub use spin::{SpinInterpolation, SpinSchedule};

use crate::error::{require_non_negative, require_positive};
use crate::geometry::{Filament, Handedness, Helix, Shape};
use crate::{FlagellaError, Result, Vec3};

/// Geometry shared by both flagella.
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
    /// Handedness of both flagella.
    pub handedness: Handedness,
    /// Straight shaft between the head face and the helix (m): the paper's nodes n0, n1.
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
        Helix {
            helix_radius: self.helix_radius,
            pitch: self.pitch,
            axial_length: self.axial_length,
            filament_radius: self.filament_radius,
            handedness: self.handedness,
            origin,
            axis: Vec3::z(),
            phase,
            shaft_length: self.shaft_length,
        }
    }
}

/// The bi-flagellated robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The head.
    pub head: Head,
    /// The flagella's geometry.
    pub flagellum: FlagellumDesign,
    /// Distance d between the two flagellar axes (m).
    pub spacing: f64,
    /// Initial phases of the two flagella (rad).
    pub initial_phase: [f64; 2],
}

impl Robot {
    /// The paper's robot (Table I): d = 22 mm.
    pub fn paper() -> Self {
        Robot {
            head: Head::paper(),
            flagellum: FlagellumDesign::paper(),
            spacing: 22e-3,
            initial_phase: [0.0, 0.0],
        }
    }

    /// Range and consistency checks (field names as in the `[robot]` config sections).
    pub fn validate(&self) -> Result<()> {
        self.head.validate()?;
        require_positive("flagella.spacing", self.spacing)?;
        require_non_negative("flagella.shaft_length", self.flagellum.shaft_length)?;
        for (i, p) in self.initial_phase.iter().enumerate() {
            crate::error::require_finite(&format!("flagella.phase[{i}]"), *p)?;
        }
        self.flagellum.helix(Vec3::zeros(), 0.0).validate("flagella")?;
        let min_spacing = 2.0 * self.flagellum.helix_radius + self.flagellum.filament_radius;
        if self.spacing <= min_spacing {
            return Err(FlagellaError::invalid(
                "flagella.spacing",
                self.spacing,
                format!(
                    "must exceed 2 helix_radius + filament_radius = {min_spacing:.4e} m, or the two \
                     flagella overlap"
                ),
            ));
        }
        if 0.5 * self.spacing + self.flagellum.helix_radius > self.head.radius + 1e-12 {
            // Allowed, but note: the helices reach beyond the head's rim.
        }
        Ok(())
    }

    /// Point on the head face where flagellum `j` (0 or 1) starts, body frame (m).
    pub fn attachment(&self, j: usize) -> Vec3 {
        let x = if j == 0 {
            0.5 * self.spacing
        } else {
            -0.5 * self.spacing
        };
        Vec3::new(x, 0.0, 0.5 * self.head.height)
    }

    /// Both flagella discretised at the given phases, in the body frame.
    pub fn flagella_at(&self, phase: [f64; 2], segment_length: f64) -> Result<Vec<Filament>> {
        (0..2)
            .map(|j| {
                Shape::Helix(self.flagellum.helix(self.attachment(j), phase[j]))
                    .discretize(segment_length, &format!("flagellum[{j}]"))
            })
            .collect()
    }

    /// Phase of each flagellum after the spins have turned it by `turned[j] = int omega_j dt`:
    /// the angular velocity is `-omega_j z_B`, so the phase decreases.
    pub fn phase_after(&self, turned: [f64; 2]) -> [f64; 2] {
        [
            self.initial_phase[0] - turned[0],
            self.initial_phase[1] - turned[1],
        ]
    }

    /// Spin angular velocity of flagellum `j` relative to the head, body frame (rad/s).
    pub fn spin_vector(omega: f64) -> Vec3 {
        Vec3::new(0.0, 0.0, -omega)
    }
}
