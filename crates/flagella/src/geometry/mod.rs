//! Filament centre-lines and their discretisation (docs/model.md section 1).
//!
//! A [`Filament`] is a polyline of nodes with a local cross-section radius, the input of
//! every hydrodynamic model. It is produced from a [`Shape`]:
//!
//! * [`Helix`]: `r(t) = (R cos(t+phi), chi R sin(t+phi), lambda t / 2 pi)`,
//!   `t in [0, 2 pi l / lambda]`, handedness `chi = +1` (right) or `-1` (left), axial length
//!   `l`, contour length per turn `L = sqrt((2 pi R)^2 + lambda^2)`; optionally preceded by the
//!   paper's straight shaft (connection nodes `n0`, `n1`).
//! * [`Rod`]: a straight filament of constant radius.
//! * [`Spheroid`]: the centre-line of a prolate spheroid with local radius
//!   `b sqrt(1 - s^2/a^2)` (for validation against Chwang & Wu 1975).
//!
//! * [`surface`]: rigid body surfaces (sphere, spheroid, capped cylinder) as force cells and
//!   quadrature points for the regularized Stokeslet boundary method.
//!
//! Shapes are built in a local frame whose `z` axis is the shape's axis, then rotated onto
//! `axis` by the minimal rotation taking `e_z` to `axis` (a half turn about `x` when `axis`
//! is `-e_z`) and translated to `origin`.

mod frame;
mod helix;
mod rod;
mod spheroid;
pub mod surface;

pub use frame::axis_rotation;
pub use helix::{Handedness, Helix};
pub use rod::Rod;
pub use spheroid::{Spheroid, SpheroidSpacing};
pub use surface::{Body, BodyShape, BodySurface};

use crate::{Result, Vec3};
use nalgebra::Rotation3;

/// A discretised filament: nodes `x_0 .. x_N` joined by straight segments, with the local
/// cross-section radius at every node and at every segment midpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Filament {
    /// Node positions (m).
    pub nodes: Vec<Vec3>,
    /// Local filament radius at each node (m).
    pub node_radius: Vec<f64>,
    /// Local filament radius at each segment midpoint (m); `nodes.len() - 1` entries.
    pub segment_radius: Vec<f64>,
    /// Length scales used by resistive force theory.
    pub rft_wavelength: RftWavelength,
}

/// The length scales that enter the resistive-force coefficients of a filament.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RftWavelength {
    /// Wavelength along the axis (the pitch of a helix; Gray & Hancock's lambda) (m).
    pub axial: f64,
    /// Wavelength along the filament (contour length per turn; Lighthill's Lambda) (m).
    pub contour: f64,
}

impl Filament {
    /// Builds a filament, checking that the arrays agree and that it has a segment.
    pub fn new(nodes: Vec<Vec3>, node_radius: Vec<f64>, segment_radius: Vec<f64>) -> Self {
        assert!(nodes.len() >= 2, "a filament needs at least two nodes");
        assert_eq!(nodes.len(), node_radius.len());
        assert_eq!(nodes.len(), segment_radius.len() + 1);
        let length: f64 = nodes.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        Filament {
            nodes,
            node_radius,
            segment_radius,
            rft_wavelength: RftWavelength {
                axial: length,
                contour: length,
            },
        }
    }

    /// Sets the resistive-force-theory length scales.
    pub fn with_rft_wavelength(mut self, axial: f64, contour: f64) -> Self {
        self.rft_wavelength = RftWavelength { axial, contour };
        self
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Number of segments (`node_count - 1`).
    pub fn segment_count(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Length of segment `k` (between nodes `k` and `k+1`).
    pub fn segment_length(&self, k: usize) -> f64 {
        (self.nodes[k + 1] - self.nodes[k]).norm()
    }

    /// Unit tangent of segment `k`, pointing from node `k` to node `k+1`.
    pub fn segment_tangent(&self, k: usize) -> Vec3 {
        (self.nodes[k + 1] - self.nodes[k]).normalize()
    }

    /// Unit tangent at each node: the normalised mean of the adjacent segment tangents.
    pub fn node_tangents(&self) -> Vec<Vec3> {
        let n = self.nodes.len();
        (0..n)
            .map(|i| {
                let before = if i > 0 {
                    self.segment_tangent(i - 1)
                } else {
                    Vec3::zeros()
                };
                let after = if i + 1 < n {
                    self.segment_tangent(i)
                } else {
                    Vec3::zeros()
                };
                let sum = before + after;
                if sum.norm() > 0.0 {
                    sum.normalize()
                } else {
                    after
                }
            })
            .collect()
    }

    /// Total contour length of the polyline (m).
    pub fn contour_length(&self) -> f64 {
        (0..self.segment_count()).map(|k| self.segment_length(k)).sum()
    }

    /// Shortest and longest segment length (m).
    pub fn segment_length_range(&self) -> (f64, f64) {
        (0..self.segment_count())
            .map(|k| self.segment_length(k))
            .fold((f64::INFINITY, 0.0), |(lo, hi), s| (lo.min(s), hi.max(s)))
    }

    /// The same filament after the rigid motion `x -> rotation (x - about) + about + shift`.
    pub fn transformed(&self, rotation: &Rotation3<f64>, about: &Vec3, shift: &Vec3) -> Filament {
        Filament {
            nodes: self
                .nodes
                .iter()
                .map(|x| rotation * (x - about) + about + shift)
                .collect(),
            node_radius: self.node_radius.clone(),
            segment_radius: self.segment_radius.clone(),
            rft_wavelength: self.rft_wavelength,
        }
    }
}

/// Any filament shape the simulator knows how to discretise.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A helix of either handedness.
    Helix(Helix),
    /// A straight rod.
    Rod(Rod),
    /// A prolate spheroid's centre-line.
    Spheroid(Spheroid),
}

impl Shape {
    /// Checks every parameter; `field` is the dotted prefix used in error messages.
    pub fn validate(&self, field: &str) -> Result<()> {
        match self {
            Shape::Helix(h) => h.validate(field),
            Shape::Rod(r) => r.validate(field),
            Shape::Spheroid(s) => s.validate(field),
        }
    }

    /// Discretises the shape with segments of contour length close to `segment_length`
    /// (never longer). `field` names the shape in error messages.
    pub fn discretize(&self, segment_length: f64, field: &str) -> Result<Filament> {
        let filament = match self {
            Shape::Helix(h) => h.discretize(segment_length, field),
            Shape::Rod(r) => r.discretize(segment_length, field),
            Shape::Spheroid(s) => s.discretize(segment_length, field),
        }?;
        Ok(filament.with_rft_wavelength(self.rft_wavelength_axial(), self.rft_wavelength_contour()))
    }

    /// A length scale of the shape used by resistive force theory: the pitch of a helix, the
    /// length of a rod or spheroid (m).
    pub fn rft_wavelength_axial(&self) -> f64 {
        match self {
            Shape::Helix(h) => h.pitch,
            Shape::Rod(r) => r.length,
            Shape::Spheroid(s) => 2.0 * s.semi_major,
        }
    }

    /// The wavelength measured along the filament (Lighthill's Lambda): the contour length per
    /// turn of a helix, the length of a rod or spheroid (m).
    pub fn rft_wavelength_contour(&self) -> f64 {
        match self {
            Shape::Helix(h) => h.contour_length_per_turn(),
            Shape::Rod(r) => r.length,
            Shape::Spheroid(s) => 2.0 * s.semi_major,
        }
    }
}

/// Number of equal segments of length at most `segment_length` that cover `length`;
/// errors if one segment would be longer than the whole piece (naming `field.length_key`,
/// the shape's key that sets its length) or if there would be too many.
pub fn segment_count_for(length: f64, segment_length: f64, field: &str, length_key: &str) -> Result<usize> {
    crate::limits::require_length("discretization.segment_length", segment_length)?;
    if !length.is_finite() {
        return Err(crate::FlagellaError::invalid(
            field.to_string(),
            length,
            "its length overflows: check the geometry keys",
        ));
    }
    let count = length / segment_length;
    let limit = crate::limits::MAX_NODES_PER_FILAMENT - 1;
    if count > limit as f64 {
        return Err(crate::FlagellaError::invalid(
            "discretization.segment_length",
            segment_length,
            format!(
                "gives {count:.3e} segments on `{field}` (contour length {length:.4e} m), more than the {limit} \
                 a filament may have: use segment_length >= {:.4e} m",
                length / limit as f64
            ),
        ));
    }
    if segment_length > length * (1.0 + 1e-12) {
        return Err(crate::FlagellaError::invalid(
            "discretization.segment_length",
            segment_length,
            format!(
                "must not exceed the contour length {length:.6e} m of `{field}` (set by its \
                 {length_key}): use shorter segments or a longer filament"
            ),
        ));
    }
    let n = (length / segment_length * (1.0 - 1e-12)).ceil() as usize;
    Ok(n.max(1))
}

/// Validates a direction vector (finite, non-zero) and returns it normalised.
pub fn unit_axis(field: &str, axis: &Vec3) -> Result<Vec3> {
    let norm = axis.norm();
    let bounded = axis
        .iter()
        .all(|c| c.is_finite() && c.abs() <= crate::limits::MAX_POSITION);
    if !bounded || norm < 1e-12 {
        return Err(crate::FlagellaError::invalid(
            field,
            format!("[{}, {}, {}]", axis.x, axis.y, axis.z),
            "must be a non-zero vector (length >= 1e-12) with finite components within 1e6",
        ));
    }
    Ok(axis / norm)
}

/// Validates a position vector (finite, within [`crate::limits::MAX_POSITION`] of the
/// origin).
pub fn finite_point(field: &str, p: &Vec3) -> Result<()> {
    crate::limits::require_point(field, p)
}
