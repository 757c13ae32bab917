//! Straight rods of constant radius, centred on their origin.

use super::{axis_rotation, finite_point, segment_count_for, unit_axis, Filament};
use crate::limits::require_length;
use crate::{FlagellaError, Result, Vec3};

/// A straight rod of length `length` along `axis`, centred on `origin`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rod {
    /// Length (m).
    pub length: f64,
    /// Cross-section radius (m).
    pub filament_radius: f64,
    /// Centre (m).
    pub origin: Vec3,
    /// Direction (normalised on use).
    pub axis: Vec3,
}

impl Rod {
    /// Checks the parameters.
    pub fn validate(&self, field: &str) -> Result<()> {
        let f = |name: &str| format!("{field}.{name}");
        require_length(&f("length"), self.length)?;
        require_length(&f("filament_radius"), self.filament_radius)?;
        if self.filament_radius * 2.0 >= self.length {
            return Err(FlagellaError::invalid(
                f("filament_radius"),
                self.filament_radius,
                format!(
                    "must be less than half the length ({}) for a slender rod",
                    self.length / 2.0
                ),
            ));
        }
        finite_point(&f("origin"), &self.origin)?;
        unit_axis(&f("axis"), &self.axis)?;
        Ok(())
    }

    /// Discretises into equal segments of length at most `segment_length`.
    pub fn discretize(&self, segment_length: f64, field: &str) -> Result<Filament> {
        self.validate(field)?;
        let n = segment_count_for(self.length, segment_length, field, "length")?;
        let rotation = axis_rotation(&self.axis);
        let nodes: Vec<Vec3> = (0..=n)
            .map(|i| {
                let s = -0.5 * self.length + self.length * i as f64 / n as f64;
                self.origin + rotation * Vec3::new(0.0, 0.0, s)
            })
            .collect();
        Ok(Filament::new(
            nodes,
            vec![self.filament_radius; n + 1],
            vec![self.filament_radius; n],
        ))
    }
}
