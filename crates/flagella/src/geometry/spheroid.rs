//! The centre-line of a prolate spheroid, with local radius `b sqrt(1 - s^2/a^2)`.
//!
//! Used to validate the hydrodynamics against the exact resistance of a prolate spheroid
//! (Chwang & Wu 1975): with a line of regularized Stokeslets whose regularization is
//! proportional to the local radius, slender-body theory reproduces it (Cortez 2018).

use super::{axis_rotation, finite_point, segment_count_for, unit_axis, Filament};
use crate::limits::require_length;
use crate::{FlagellaError, Result, Vec3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Node placement along the spheroid's axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpheroidSpacing {
    /// Equal axial steps of at most `segment_length`.
    Uniform,
    /// Chebyshev (cosine) spacing `s_i = -a cos(pi i / n)`, finer towards the tips, with the
    /// middle (longest) segment at most `segment_length`. Because the local radius also
    /// vanishes like `sin`, the ratio segment length / radius is nearly uniform: the tips are
    /// resolved and the RSS matrix stays well conditioned. The default.
    #[default]
    Cosine,
}

/// A prolate spheroid with semi-axes `semi_major >= semi_minor`, centred on `origin`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spheroid {
    /// Semi-major axis `a` (m).
    pub semi_major: f64,
    /// Semi-minor axis `b` (m).
    pub semi_minor: f64,
    /// Centre (m).
    pub origin: Vec3,
    /// Direction of the major axis (normalised on use).
    pub axis: Vec3,
    /// Node placement.
    pub spacing: SpheroidSpacing,
}

impl Spheroid {
    /// Eccentricity `e = sqrt(1 - b^2/a^2)`.
    pub fn eccentricity(&self) -> f64 {
        (1.0 - (self.semi_minor / self.semi_major).powi(2)).sqrt()
    }

    /// Local radius at axial coordinate `s` (m).
    pub fn local_radius(&self, s: f64) -> f64 {
        let x = (s / self.semi_major).clamp(-1.0, 1.0);
        self.semi_minor * (1.0 - x * x).max(0.0).sqrt()
    }

    /// Checks the parameters.
    pub fn validate(&self, field: &str) -> Result<()> {
        let f = |name: &str| format!("{field}.{name}");
        require_length(&f("semi_major"), self.semi_major)?;
        require_length(&f("semi_minor"), self.semi_minor)?;
        if self.semi_minor >= self.semi_major {
            return Err(FlagellaError::invalid(
                f("semi_minor"),
                self.semi_minor,
                format!(
                    "must be smaller than semi_major = {} (prolate spheroid)",
                    self.semi_major
                ),
            ));
        }
        finite_point(&f("origin"), &self.origin)?;
        unit_axis(&f("axis"), &self.axis)?;
        Ok(())
    }

    /// Discretises the axis: `ceil(2a / segment_length)` uniform segments, or
    /// `ceil(pi a / segment_length)` cosine-spaced ones (longest segment `<= segment_length`).
    pub fn discretize(&self, segment_length: f64, field: &str) -> Result<Filament> {
        self.validate(field)?;
        let a = self.semi_major;
        let uniform = segment_count_for(2.0 * a, segment_length, field, "semi_major")?;
        let n = match self.spacing {
            SpheroidSpacing::Uniform => uniform,
            SpheroidSpacing::Cosine => segment_count_for(PI * a, segment_length, field, "semi_major")?.max(2),
        };
        let s_of = |i: usize| match self.spacing {
            SpheroidSpacing::Uniform => -a + 2.0 * a * i as f64 / n as f64,
            SpheroidSpacing::Cosine => -a * (PI * i as f64 / n as f64).cos(),
        };
        let rotation = axis_rotation(&self.axis);
        let s: Vec<f64> = (0..=n).map(s_of).collect();
        let nodes = s
            .iter()
            .map(|&si| self.origin + rotation * Vec3::new(0.0, 0.0, si))
            .collect();
        let node_radius = s.iter().map(|&si| self.local_radius(si)).collect();
        let segment_radius = s
            .windows(2)
            .map(|w| self.local_radius(0.5 * (w[0] + w[1])))
            .collect();
        Ok(Filament::new(nodes, node_radius, segment_radius))
    }
}
