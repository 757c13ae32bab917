//! An elastic flagellum of the robot (`[flagellum.elastic]`): its material, the constant
//! force on its free end, its undeformed shape, and the rod built from them on a mounted
//! [`Flagellum`].
//!
//! Shapes (`shape` of `[[flagellum]]`):
//! * `helix`: the rigid flagellum's own discretisation (shaft then helix, body frame) is the
//!   undeformed rod; its first edge (the shaft's first segment) is clamped to the head.
//! * `rod`: a straight rod along `direction` whose first edge is centred on `position`
//!   (nodes `position + (i - 1/2) Delta direction`, `i = 0..n`, tip at `position + L
//!   direction`). The clamp acts at the first edge's midpoint, where its material frame lives
//!   (docs/elastic.md, "Clamp"), so the free length is `L` and a small transverse tip force
//!   deflects the tip by `F L^3 / (3 E I)`.

use super::rod::{ElasticRod, RodConfiguration, RodMaterial};
use crate::body::Flagellum;
use crate::{FlagellaError, Result, Vec3};

/// The undeformed shape of an elastic flagellum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ElasticShape {
    /// The flagellum's helix with its shaft.
    Helix,
    /// A straight rod of free length `length` (m).
    Rod {
        /// Free length from the clamp to the tip (m).
        length: f64,
    },
}

/// An elastic flagellum's material, tip load and shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticFlagellum {
    /// Material (its radius is the flagellum's `filament_radius`).
    pub material: RodMaterial,
    /// Constant force on the free end, lab frame (a dead load; N).
    pub tip_force: Vec3,
    /// Undeformed shape.
    pub shape: ElasticShape,
}

impl ElasticFlagellum {
    /// The undeformed nodes of this flagellum mounted as `flagellum` at its initial phase,
    /// body frame, with segments of at most `segment_length` (`field` names it in errors).
    pub fn rest_nodes(&self, flagellum: &Flagellum, segment_length: f64, field: &str) -> Result<Vec<Vec3>> {
        let nodes = match self.shape {
            ElasticShape::Helix => {
                flagellum
                    .filament_at(flagellum.phase, segment_length, field)?
                    .nodes
            }
            ElasticShape::Rod { length } => {
                // The free length plus the half edge behind the clamp.
                let n = crate::geometry::segment_count_for(
                    length + 0.5 * segment_length,
                    segment_length,
                    field,
                    "length",
                )?
                .max(2);
                let delta = length / (n as f64 - 0.5);
                (0..=n)
                    .map(|i| flagellum.position + (i as f64 - 0.5) * delta * flagellum.direction)
                    .collect()
            }
        };
        if nodes.len() < 3 {
            return Err(FlagellaError::invalid(
                "discretization.segment_length",
                segment_length,
                format!("{field}: an elastic flagellum needs at least 2 segments"),
            ));
        }
        Ok(nodes)
    }

    /// The rod (stiffness and natural shape) and its undeformed configuration.
    pub fn rod(
        &self,
        flagellum: &Flagellum,
        segment_length: f64,
        field: &str,
    ) -> Result<(ElasticRod, RodConfiguration)> {
        let nodes = self.rest_nodes(flagellum, segment_length, field)?;
        let rest = RodConfiguration::from_nodes(&nodes, None);
        let rod = ElasticRod::new(self.material, &rest, 0.0)?;
        Ok((rod, rest))
    }

    /// The RFT wavelengths of this shape (axial, contour; m): the helix's pitch and contour
    /// length per turn, or the rod's length.
    pub fn rft_wavelength(&self, flagellum: &Flagellum) -> (f64, f64) {
        match self.shape {
            ElasticShape::Helix => (flagellum.design.pitch, flagellum.design.contour_length_per_turn()),
            ElasticShape::Rod { length } => (length, length),
        }
    }
}

/// The deformation of `config` at every node of `rod`: the twist rate
/// `(tau_i - tau_bar_i) / l_i` (rad/m, relative to the natural twist) and the curvature
/// `sqrt(kappa1^2 + kappa2^2) / l_i` (1/m) at the interior nodes, 0 at the two ends.
pub fn twist_and_curvature(rod: &ElasticRod, config: &RodConfiguration) -> (Vec<f64>, Vec<f64>) {
    let n = config.edge_count();
    let mut twist = vec![0.0; n + 1];
    let mut curvature = vec![0.0; n + 1];
    for i in 1..n {
        let l = rod.voronoi_length[i - 1];
        twist[i] = (config.twist(i) - rod.natural_twist[i - 1]) / l;
        let [k1, k2] = config.stencil(i).curvatures();
        curvature[i] = k1.hypot(k2) / l;
    }
    (twist, curvature)
}
