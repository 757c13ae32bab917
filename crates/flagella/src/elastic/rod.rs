//! A discrete elastic rod: material, undeformed shape, configuration, reference frames, and
//! the total elastic energy with its analytical gradient and banded Hessian.
//!
//! Unknowns (Bergou et al. 2008): `q = (x_0, theta_0, x_1, theta_1, ..., theta_{n-1}, x_n)`,
//! `4 n + 3` numbers for `n` edges, the node positions and the angle of each edge's material
//! frame `m1 = cos(theta) d1 + sin(theta) d2`, `m2 = -sin(theta) d1 + cos(theta) d2` about its
//! reference frame `(d1, d2, t)`. The energy
//! `E = sum_edges E_s + sum_interior nodes (E_b + E_t)` ([`super::stretch`], [`super::bend`],
//! [`super::twist`]) with `EA = E pi r^2`, `EI = E pi r^4 / 4`, `GJ = G pi r^4 / 2`,
//! `G = E / (2 (1 + nu))` for a solid circular section of radius `r`.
//!
//! The reference frames are carried from one configuration to the next by time-parallel
//! transport ([`ReferenceFrames::transported`]); the reference twist is accumulated so that
//! it never jumps by `2 pi`.

use super::banded::BandedMatrix;
use super::bend::{bending, Stencil};
use super::frames::{any_perpendicular, parallel_transport, rotate_about, signed_angle};
use super::stretch::stretching;
use super::twist::twisting;
use crate::{FlagellaError, Result, Vec3};
use std::f64::consts::PI;

/// Half-bandwidth of the rod Hessian (one bending stencil spans 11 unknowns).
pub const BANDWIDTH: usize = 10;

/// Material of an elastic rod with a solid circular cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodMaterial {
    /// Young's modulus `E` (Pa).
    pub youngs_modulus: f64,
    /// Poisson ratio `nu` (shear modulus `G = E / (2 (1 + nu))`).
    pub poisson_ratio: f64,
    /// Density (kg/m^3); 0 for an overdamped rod.
    pub density: f64,
    /// Cross-section radius `r` (m).
    pub radius: f64,
}

impl RodMaterial {
    /// A validated material; the errors name the `[flagellum.elastic]` keys.
    pub fn new(youngs_modulus: f64, poisson_ratio: f64, density: f64, radius: f64) -> Result<Self> {
        if !(youngs_modulus.is_finite() && youngs_modulus > 0.0) {
            return Err(FlagellaError::invalid(
                "flagellum.elastic.youngs_modulus",
                youngs_modulus,
                "a finite Young's modulus > 0 Pa",
            ));
        }
        if !(poisson_ratio.is_finite() && poisson_ratio > -1.0 && poisson_ratio <= 0.5) {
            return Err(FlagellaError::invalid(
                "flagellum.elastic.poisson_ratio",
                poisson_ratio,
                "a Poisson ratio in (-1, 0.5]",
            ));
        }
        if !(density.is_finite() && density >= 0.0) {
            return Err(FlagellaError::invalid(
                "flagellum.elastic.density",
                density,
                "a finite density >= 0 kg/m^3 (0: overdamped rod)",
            ));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(FlagellaError::invalid(
                "flagellum.filament_radius",
                radius,
                "a radius > 0 m",
            ));
        }
        Ok(RodMaterial {
            youngs_modulus,
            poisson_ratio,
            density,
            radius,
        })
    }

    /// Shear modulus `G = E / (2 (1 + nu))` (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Axial stiffness `EA` (N).
    pub fn stretching_stiffness(&self) -> f64 {
        self.youngs_modulus * PI * self.radius.powi(2)
    }

    /// Bending stiffness `EI = E pi r^4 / 4` (N m^2).
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * PI * self.radius.powi(4) / 4.0
    }

    /// Twisting stiffness `GJ = G pi r^4 / 2` (N m^2).
    pub fn twisting_stiffness(&self) -> f64 {
        self.shear_modulus() * PI * self.radius.powi(4) / 2.0
    }
}

/// The reference frame `(d1, d2, t)` of every edge and the reference twist at every interior
/// node.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceFrames {
    /// Unit tangent of each edge.
    pub tangent: Vec<Vec3>,
    /// First reference director of each edge.
    pub d1: Vec<Vec3>,
    /// Second reference director `t x d1` of each edge.
    pub d2: Vec<Vec3>,
    /// Reference twist at each interior node `1 ..= n-1` (index `i - 1`).
    pub ref_twist: Vec<f64>,
}

impl ReferenceFrames {
    /// Frames of the node positions `nodes` built by space-parallel transport of `d1_first`
    /// (or any unit vector normal to the first edge) along the rod: zero reference twist.
    pub fn space_parallel(nodes: &[Vec3], d1_first: Option<Vec3>) -> Self {
        let tangent: Vec<Vec3> = nodes.windows(2).map(|w| (w[1] - w[0]).normalize()).collect();
        let t0 = tangent[0];
        let mut d = match d1_first {
            Some(v) => (v - t0 * t0.dot(&v)).normalize(),
            None => any_perpendicular(&t0),
        };
        let mut d1 = Vec::with_capacity(tangent.len());
        d1.push(d);
        for w in tangent.windows(2) {
            d = parallel_transport(&d, &w[0], &w[1]);
            d = (d - w[1] * w[1].dot(&d)).normalize();
            d1.push(d);
        }
        let d2 = tangent.iter().zip(&d1).map(|(t, d)| t.cross(d)).collect();
        let mut frames = ReferenceFrames {
            tangent,
            d1,
            d2,
            ref_twist: vec![],
        };
        frames.ref_twist = vec![0.0; frames.tangent.len().saturating_sub(1)];
        frames.update_ref_twist();
        frames
    }

    /// The frames of the configuration `q`, carried from these by time-parallel transport of
    /// each edge's frame from its old tangent to its new one; the reference twist follows
    /// continuously from the old.
    pub fn transported(&self, q: &[f64]) -> Self {
        let n = self.tangent.len();
        let mut out = self.clone();
        for j in 0..n {
            let t = (node(q, j + 1) - node(q, j)).normalize();
            let d = parallel_transport(&self.d1[j], &self.tangent[j], &t);
            let d = (d - t * t.dot(&d)).normalize();
            out.tangent[j] = t;
            out.d1[j] = d;
            out.d2[j] = t.cross(&d);
        }
        out.update_ref_twist();
        out
    }

    /// Recomputes the reference twist, each the old value plus the signed change.
    fn update_ref_twist(&mut self) {
        for i in 1..self.tangent.len() {
            let u = parallel_transport(&self.d1[i - 1], &self.tangent[i - 1], &self.tangent[i]);
            let u = rotate_about(&u, &self.tangent[i], self.ref_twist[i - 1]);
            self.ref_twist[i - 1] += signed_angle(&u, &self.d1[i], &self.tangent[i]);
        }
    }

    /// Material directors `(m1, m2)` of edge `j` at angle `theta`.
    pub fn material(&self, j: usize, theta: f64) -> (Vec3, Vec3) {
        let (s, c) = theta.sin_cos();
        (c * self.d1[j] + s * self.d2[j], -s * self.d1[j] + c * self.d2[j])
    }
}

/// Position of node `i` in the unknowns `q`.
pub fn node(q: &[f64], i: usize) -> Vec3 {
    Vec3::new(q[4 * i], q[4 * i + 1], q[4 * i + 2])
}

/// The configuration of a rod: its unknowns and its reference frames.
#[derive(Debug, Clone, PartialEq)]
pub struct RodConfiguration {
    /// `(x_0, theta_0, ..., theta_{n-1}, x_n)`.
    pub q: Vec<f64>,
    /// Reference frames of `q`.
    pub frames: ReferenceFrames,
}

impl RodConfiguration {
    /// Node positions and zero material angles, frames by space-parallel transport.
    pub fn from_nodes(nodes: &[Vec3], d1_first: Option<Vec3>) -> Self {
        let n = nodes.len() - 1;
        let mut q = vec![0.0; 4 * n + 3];
        for (i, x) in nodes.iter().enumerate() {
            q[4 * i..4 * i + 3].copy_from_slice(x.as_slice());
        }
        RodConfiguration {
            q,
            frames: ReferenceFrames::space_parallel(nodes, d1_first),
        }
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.frames.tangent.len()
    }

    /// Node `i`.
    pub fn node(&self, i: usize) -> Vec3 {
        node(&self.q, i)
    }

    /// All nodes.
    pub fn nodes(&self) -> Vec<Vec3> {
        (0..=self.edge_count()).map(|i| self.node(i)).collect()
    }

    /// Material angle of edge `j`.
    pub fn theta(&self, j: usize) -> f64 {
        self.q[4 * j + 3]
    }

    /// The bending/twisting stencil of interior node `i`.
    pub fn stencil(&self, i: usize) -> Stencil {
        let (m1e, m2e) = self.frames.material(i - 1, self.theta(i - 1));
        let (m1f, m2f) = self.frames.material(i, self.theta(i));
        Stencil {
            e: self.node(i) - self.node(i - 1),
            f: self.node(i + 1) - self.node(i),
            m1e,
            m2e,
            m1f,
            m2f,
        }
    }

    /// Discrete twist `theta_i - theta_{i-1} + m_ref` at interior node `i`.
    pub fn twist(&self, i: usize) -> f64 {
        self.theta(i) - self.theta(i - 1) + self.frames.ref_twist[i - 1]
    }

    /// These unknowns moved to `q`, the frames carried by time-parallel transport.
    pub fn moved_to(&self, q: Vec<f64>) -> Self {
        let frames = self.frames.transported(&q);
        RodConfiguration { q, frames }
    }
}

/// The elastic part of a rod: stiffnesses and undeformed (natural) shape.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticRod {
    /// Material.
    pub material: RodMaterial,
    /// Undeformed edge lengths.
    pub rest_length: Vec<f64>,
    /// Undeformed Voronoi length `l_i` of each interior node (index `i - 1`).
    pub voronoi_length: Vec<f64>,
    /// Natural material curvatures `(kappa1_bar, kappa2_bar)` of each interior node.
    pub natural_curvature: Vec<[f64; 2]>,
    /// Natural twist of each interior node.
    pub natural_twist: Vec<f64>,
}

impl ElasticRod {
    /// A rod whose natural shape is `rest` (zero energy there), with an added intrinsic twist
    /// rate `twist_rate` (rad/m) of the material frame about the centre-line.
    pub fn new(material: RodMaterial, rest: &RodConfiguration, twist_rate: f64) -> Result<Self> {
        let n = rest.edge_count();
        if n < 2 {
            return Err(FlagellaError::invalid(
                "discretization.segment_length",
                n,
                "an elastic rod needs at least 2 segments",
            ));
        }
        let rest_length: Vec<f64> = (0..n).map(|j| (rest.node(j + 1) - rest.node(j)).norm()).collect();
        let voronoi_length: Vec<f64> = (1..n)
            .map(|i| 0.5 * (rest_length[i - 1] + rest_length[i]))
            .collect();
        let natural_curvature = (1..n).map(|i| rest.stencil(i).curvatures()).collect();
        let natural_twist = (1..n)
            .map(|i| rest.twist(i) + twist_rate * voronoi_length[i - 1])
            .collect();
        Ok(ElasticRod {
            material,
            rest_length,
            voronoi_length,
            natural_curvature,
            natural_twist,
        })
    }

    /// Number of unknowns `4 n + 3`.
    pub fn dof(&self) -> usize {
        4 * self.rest_length.len() + 3
    }

    /// Total elastic energy of `c` (J).
    pub fn energy(&self, c: &RodConfiguration) -> f64 {
        self.evaluate(c, false).0
    }

    /// Energy, gradient `dE/dq` and banded Hessian `d^2E/dq^2` of `c`.
    pub fn energy_gradient_hessian(&self, c: &RodConfiguration) -> (f64, Vec<f64>, BandedMatrix) {
        let (e, g, h) = self.evaluate(c, true);
        (e, g, h.expect("hessian requested"))
    }

    fn evaluate(
        &self,
        c: &RodConfiguration,
        with_derivatives: bool,
    ) -> (f64, Vec<f64>, Option<BandedMatrix>) {
        let n = self.rest_length.len();
        let ndof = self.dof();
        let ea = self.material.stretching_stiffness();
        let ei = self.material.bending_stiffness();
        let gj = self.material.twisting_stiffness();
        let mut energy = 0.0;
        let mut grad = vec![0.0; if with_derivatives { ndof } else { 0 }];
        let mut hess = with_derivatives.then(|| BandedMatrix::zeros(ndof, BANDWIDTH, BANDWIDTH));
        for j in 0..n {
            let e = c.node(j + 1) - c.node(j);
            let (es, ge, he) = stretching(&e, self.rest_length[j], ea);
            energy += es;
            if let Some(h) = hess.as_mut() {
                let idx = [4 * j, 4 * j + 4];
                let sign = [-1.0, 1.0];
                for a in 0..2 {
                    for k in 0..3 {
                        grad[idx[a] + k] += sign[a] * ge[k];
                        for b in 0..2 {
                            for l in 0..3 {
                                h.add(idx[a] + k, idx[b] + l, sign[a] * sign[b] * he[(k, l)]);
                            }
                        }
                    }
                }
            }
        }
        for i in 1..n {
            let s = c.stencil(i);
            let l = self.voronoi_length[i - 1];
            let (eb, gb, hb) = bending(&s, self.natural_curvature[i - 1], ei / l);
            let (et, gt, ht) = twisting(&s, c.twist(i), self.natural_twist[i - 1], gj / l);
            energy += eb + et;
            if let Some(h) = hess.as_mut() {
                let base = 4 * (i - 1);
                let g = gb + gt;
                let hh = hb + ht;
                for a in 0..11 {
                    grad[base + a] += g[a];
                    for b in 0..11 {
                        h.add(base + a, base + b, hh[(a, b)]);
                    }
                }
            }
        }
        (energy, grad, hess)
    }
}
