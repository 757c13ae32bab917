//! Helical filaments of either handedness (docs/model.md section 1).
//!
//! In the helix's local frame, `r(t) = (R cos(t + phi), chi R sin(t + phi), lambda t / (2 pi))`
//! for `t in [0, 2 pi l / lambda]`: radius `R`, pitch `lambda`, **axial** length `l`,
//! handedness `chi = +1` (right) or `-1` (left), phase `phi`. The contour length per turn is
//! `L = sqrt((2 pi R)^2 + lambda^2)` and the total contour length `l L / lambda`; since `t` is
//! proportional to arc length, equal steps in `t` are equal contour segments.
//!
//! With `shaft_length > 0` the filament starts with the paper's connection nodes: `n0` at
//! `origin`, a straight shaft along the axis to `n1 = origin + shaft_length axis`, a radial
//! connector from `n1` to the helix start, then the helix, whose axial coordinate starts at
//! `shaft_length`. Without a shaft the helix starts at `origin` (on its axis).

use super::{axis_rotation, finite_point, segment_count_for, unit_axis, Filament};
use crate::limits::{require_angle, require_length, require_length_or_zero};
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Handedness of a helix: the sign `chi` of its `y` component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Handedness {
    /// Right-handed (`chi = +1`), like the paper's robot.
    #[default]
    Right,
    /// Left-handed (`chi = -1`), like the normal flagellum of E. coli.
    Left,
}

impl Handedness {
    /// The sign `chi`.
    pub fn chirality(self) -> f64 {
        match self {
            Handedness::Right => 1.0,
            Handedness::Left => -1.0,
        }
    }
}

/// A helix with an optional straight shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct Helix {
    /// Helix radius `R` (m).
    pub helix_radius: f64,
    /// Pitch `lambda`: axial advance per turn (m).
    pub pitch: f64,
    /// Axial length `l` of the helical part (m).
    pub axial_length: f64,
    /// Cross-section radius `r0` of the filament (m).
    pub filament_radius: f64,
    /// Handedness.
    pub handedness: Handedness,
    /// Point on the axis where the filament starts (m).
    pub origin: Vec3,
    /// Direction of the helix axis (normalised on use).
    pub axis: Vec3,
    /// Phase `phi` (rad): rotation of the helix about its own axis.
    pub phase: f64,
    /// Length of the straight shaft before the helix (m); zero for none.
    pub shaft_length: f64,
}

impl Helix {
    /// A helix on the `z` axis starting at the origin, with no shaft and zero phase.
    pub fn new(
        helix_radius: f64,
        pitch: f64,
        axial_length: f64,
        filament_radius: f64,
        handedness: Handedness,
    ) -> Self {
        Helix {
            helix_radius,
            pitch,
            axial_length,
            filament_radius,
            handedness,
            origin: Vec3::zeros(),
            axis: Vec3::z(),
            phase: 0.0,
            shaft_length: 0.0,
        }
    }

    /// The flagellum of the paper's Table I: R = 6.36 mm, lambda = 31.8 mm, l = 95.4 mm,
    /// r0 = 1.58 mm, right-handed.
    pub fn paper_table1() -> Self {
        Helix::new(6.36e-3, 31.8e-3, 95.4e-3, 1.58e-3, Handedness::Right)
    }

    /// Contour length of one turn, `L = sqrt((2 pi R)^2 + lambda^2)` (m).
    pub fn contour_length_per_turn(&self) -> f64 {
        ((2.0 * PI * self.helix_radius).powi(2) + self.pitch.powi(2)).sqrt()
    }

    /// Contour length of the helical part, `l L / lambda` (m).
    pub fn helical_contour_length(&self) -> f64 {
        self.axial_length * self.contour_length_per_turn() / self.pitch
    }

    /// Number of turns `l / lambda`.
    pub fn turns(&self) -> f64 {
        self.axial_length / self.pitch
    }

    /// Pitch angle between the tangent and the axis, `atan(2 pi R / lambda)` (rad).
    pub fn pitch_angle(&self) -> f64 {
        (2.0 * PI * self.helix_radius / self.pitch).atan()
    }

    /// Checks the parameters; `field` prefixes the names in error messages.
    pub fn validate(&self, field: &str) -> Result<()> {
        let f = |name: &str| format!("{field}.{name}");
        require_length(&f("helix_radius"), self.helix_radius)?;
        require_length(&f("pitch"), self.pitch)?;
        require_length(&f("axial_length"), self.axial_length)?;
        require_length(&f("filament_radius"), self.filament_radius)?;
        require_angle(&f("phase"), self.phase)?;
        require_length_or_zero(&f("shaft_length"), self.shaft_length)?;
        finite_point(&f("origin"), &self.origin)?;
        unit_axis(&f("axis"), &self.axis)?;
        if self.filament_radius >= self.helix_radius {
            return Err(FlagellaError::invalid(
                f("filament_radius"),
                self.filament_radius,
                format!("must be smaller than helix_radius = {}", self.helix_radius),
            ));
        }
        if self.pitch <= 2.0 * self.filament_radius {
            return Err(FlagellaError::invalid(
                f("pitch"),
                self.pitch,
                format!(
                    "must exceed twice the filament radius ({}) or neighbouring turns overlap",
                    2.0 * self.filament_radius
                ),
            ));
        }
        Ok(())
    }

    /// Point of the helical part at turning angle `t`, in the global frame (m).
    pub fn point(&self, t: f64) -> Vec3 {
        let chi = self.handedness.chirality();
        let local = Vec3::new(
            self.helix_radius * (t + self.phase).cos(),
            chi * self.helix_radius * (t + self.phase).sin(),
            self.shaft_length + self.pitch * t / (2.0 * PI),
        );
        self.origin + axis_rotation(&self.axis) * local
    }

    /// Discretises the filament into segments of contour length at most `segment_length`.
    pub fn discretize(&self, segment_length: f64, field: &str) -> Result<Filament> {
        self.validate(field)?;
        let contour = self.helical_contour_length();
        let n = segment_count_for(contour, segment_length, field, "axial_length")?;
        let t_end = 2.0 * PI * self.turns();
        let mut nodes = Vec::with_capacity(n + 3);
        if self.shaft_length > 0.0 {
            let axis = self.axis.normalize();
            // Bounded like the helix (the count below is the historical ceil, kept exactly).
            segment_count_for(
                self.shaft_length.max(segment_length),
                segment_length,
                field,
                "shaft_length",
            )?;
            let shaft_segments = (self.shaft_length / segment_length).ceil().max(1.0) as usize;
            for i in 0..=shaft_segments {
                nodes.push(self.origin + axis * (self.shaft_length * i as f64 / shaft_segments as f64));
            }
        }
        for i in 0..=n {
            nodes.push(self.point(t_end * i as f64 / n as f64));
        }
        let count = nodes.len();
        Ok(Filament::new(
            nodes,
            vec![self.filament_radius; count],
            vec![self.filament_radius; count - 1],
        )
        .with_rft_wavelength(self.pitch, self.contour_length_per_turn()))
    }
}
