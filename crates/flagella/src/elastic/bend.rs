//! Bending of a discrete elastic rod at one interior node: energy, gradient and Hessian.
//!
//! At node `i` between edges `e = e^{i-1}` and `f = e^i` (unit tangents `t_e`, `t_f`,
//! material directors `m1`, `m2` of each edge) the discrete curvature binormal is
//! `kb = 2 t_e x t_f / (1 + t_e . t_f)` and the material curvatures are
//! `kappa1 = (m2_e + m2_f) . kb / 2`, `kappa2 = -(m1_e + m1_f) . kb / 2`
//! (Bergou et al. 2008, eq. 5 with the edge-averaged frame of Bergou et al. 2010). The
//! energy is `E_b = EI / (2 l_i) [(kappa1 - kappa1_bar)^2 + (kappa2 - kappa2_bar)^2]` with
//! the undeformed Voronoi length `l_i = (|e_bar| + |f_bar|) / 2`.
//!
//! The gradient and Hessian of `kappa1,2` with respect to the stencil's 11 unknowns
//! `(x_{i-1}, theta_{i-1}, x_i, theta_i, x_{i+1})` are the closed forms of Jawed, Novelia &
//! O'Reilly, "A primer on the kinematics of discrete elastic rods" (2018), sections 7.2 and
//! 7.3, with the material frames moved by parallel transport under a change of the edges
//! (the infinitesimal form of the time-parallel reference frame).

use crate::Vec3;
use nalgebra::{Matrix3, SMatrix, SVector};

/// Gradient of the 11 stencil unknowns.
pub type Grad11 = SVector<f64, 11>;
/// Hessian of the 11 stencil unknowns.
pub type Hess11 = SMatrix<f64, 11, 11>;

/// The geometry of one bending/twisting stencil: its two edges and their material frames.
#[derive(Debug, Clone, Copy)]
pub struct Stencil {
    /// Edge `e^{i-1} = x_i - x_{i-1}`.
    pub e: Vec3,
    /// Edge `e^i = x_{i+1} - x_i`.
    pub f: Vec3,
    /// First material director of edge `i-1`.
    pub m1e: Vec3,
    /// Second material director of edge `i-1`.
    pub m2e: Vec3,
    /// First material director of edge `i`.
    pub m1f: Vec3,
    /// Second material director of edge `i`.
    pub m2f: Vec3,
}

/// The tangent geometry of a stencil shared by the bending and twisting derivatives:
/// edge lengths, unit tangents, `chi = 1 + t_e . t_f`, the curvature binormal `kb` and
/// `t~ = (t_e + t_f) / chi` (Jawed, Novelia & O'Reilly 2018, section 7).
#[derive(Debug, Clone, Copy)]
pub struct TangentGeometry {
    /// `|e^{i-1}|`.
    pub ne: f64,
    /// `|e^i|`.
    pub nf: f64,
    /// Unit tangent of edge `i - 1`.
    pub te: Vec3,
    /// Unit tangent of edge `i`.
    pub tf: Vec3,
    /// `1 + t_e . t_f`.
    pub chi: f64,
    /// The curvature binormal `kb = 2 t_e x t_f / chi`.
    pub kb: Vec3,
    /// `t~ = (t_e + t_f) / chi`.
    pub tt: Vec3,
}

impl Stencil {
    /// The curvature binormal `kb`.
    pub fn curvature_binormal(&self) -> Vec3 {
        self.tangent_geometry().kb
    }

    /// Edge lengths, tangents, `chi`, `kb` and `t~` of the stencil.
    pub fn tangent_geometry(&self) -> TangentGeometry {
        let (ne, nf) = (self.e.norm(), self.f.norm());
        let (te, tf) = (self.e / ne, self.f / nf);
        let chi = 1.0 + te.dot(&tf);
        let kb = 2.0 * te.cross(&tf) / chi;
        TangentGeometry {
            ne,
            nf,
            te,
            tf,
            chi,
            kb,
            tt: (te + tf) / chi,
        }
    }

    /// The material curvatures `(kappa1, kappa2)`.
    pub fn curvatures(&self) -> [f64; 2] {
        let kb = self.curvature_binormal();
        [
            0.5 * kb.dot(&(self.m2e + self.m2f)),
            -0.5 * kb.dot(&(self.m1e + self.m1f)),
        ]
    }
}

fn outer(a: &Vec3, b: &Vec3) -> Matrix3<f64> {
    a * b.transpose()
}

fn put3(g: &mut Grad11, at: usize, v: &Vec3) {
    for k in 0..3 {
        g[at + k] = v[k];
    }
}

fn add_block(h: &mut Hess11, r: usize, c: usize, m: &Matrix3<f64>) {
    for a in 0..3 {
        for b in 0..3 {
            h[(r + a, c + b)] += m[(a, b)];
        }
    }
}

/// Assembles the 11x11 Hessian of a function of the two edges and two angles from its
/// second derivatives in the edges (`dee`, `dff`, `def` = d^2/de df), the angle-angle terms
/// and the mixed edge-angle vectors (`de_te` = d^2/de dtheta_e, ...).
pub(crate) fn assemble(
    dee: &Matrix3<f64>,
    dff: &Matrix3<f64>,
    def: &Matrix3<f64>,
    d_tete: f64,
    d_tftf: f64,
    de_te: &Vec3,
    de_tf: &Vec3,
    df_te: &Vec3,
    df_tf: &Vec3,
) -> Hess11 {
    let dfe = def.transpose();
    let mut h = Hess11::zeros();
    // Node blocks: x_{i-1} -> -e, x_i -> +e - f, x_{i+1} -> +f.
    add_block(&mut h, 0, 0, dee);
    add_block(&mut h, 0, 4, &(-dee + def));
    add_block(&mut h, 0, 8, &(-def));
    add_block(&mut h, 4, 0, &(-dee + dfe));
    add_block(&mut h, 4, 4, &(dee - def - dfe + dff));
    add_block(&mut h, 4, 8, &(def - dff));
    add_block(&mut h, 8, 0, &(-dfe));
    add_block(&mut h, 8, 4, &(dfe - dff));
    add_block(&mut h, 8, 8, dff);
    h[(3, 3)] = d_tete;
    h[(7, 7)] = d_tftf;
    let col_te = [-de_te, de_te - df_te, *df_te];
    let col_tf = [-de_tf, de_tf - df_tf, *df_tf];
    for (block, (a, b)) in col_te.iter().zip(&col_tf).enumerate() {
        for k in 0..3 {
            let r = 4 * block + k;
            h[(r, 3)] = a[k];
            h[(3, r)] = a[k];
            h[(r, 7)] = b[k];
            h[(7, r)] = b[k];
        }
    }
    h
}

/// Gradients and Hessians of `kappa1` and `kappa2` over the stencil's unknowns.
pub fn curvature_derivatives(s: &Stencil) -> ([f64; 2], [Grad11; 2], [Hess11; 2]) {
    let g = s.tangent_geometry();
    let (ne, nf, te, tf) = (g.ne, g.nf, g.te, g.tf);
    let (chi, kb, tt) = (g.chi, g.kb, g.tt);
    let d1t = (s.m1e + s.m1f) / chi;
    let d2t = (s.m2e + s.m2f) / chi;
    let k1 = 0.5 * kb.dot(&(s.m2e + s.m2f));
    let k2 = -0.5 * kb.dot(&(s.m1e + s.m1f));

    let dk1de = (-k1 * tt + tf.cross(&d2t)) / ne;
    let dk1df = (-k1 * tt - te.cross(&d2t)) / nf;
    let dk2de = (-k2 * tt - tf.cross(&d1t)) / ne;
    let dk2df = (-k2 * tt + te.cross(&d1t)) / nf;

    let mut g1 = Grad11::zeros();
    put3(&mut g1, 0, &(-dk1de));
    put3(&mut g1, 4, &(dk1de - dk1df));
    put3(&mut g1, 8, &dk1df);
    g1[3] = -0.5 * kb.dot(&s.m1e);
    g1[7] = -0.5 * kb.dot(&s.m1f);
    let mut g2 = Grad11::zeros();
    put3(&mut g2, 0, &(-dk2de));
    put3(&mut g2, 4, &(dk2de - dk2df));
    put3(&mut g2, 8, &dk2df);
    g2[3] = -0.5 * kb.dot(&s.m2e);
    g2[7] = -0.5 * kb.dot(&s.m2f);

    let id = Matrix3::identity();
    let (ne2, nf2) = (ne * ne, nf * nf);
    let tt_tt = outer(&tt, &tt);

    // kappa1
    let a = outer(&tf.cross(&d2t), &tt);
    let b = outer(&te.cross(&d2t), &tt);
    let kb_d2e = outer(&kb, &s.m2e);
    let kb_d2f = outer(&kb, &s.m2f);
    let h1ee = (2.0 * k1 * tt_tt - a - a.transpose()) / ne2 - k1 / (chi * ne2) * (id - outer(&te, &te))
        + (kb_d2e + kb_d2e.transpose()) / (4.0 * ne2);
    let h1ff = (2.0 * k1 * tt_tt + b + b.transpose()) / nf2 - k1 / (chi * nf2) * (id - outer(&tf, &tf))
        + (kb_d2f + kb_d2f.transpose()) / (4.0 * nf2);
    let h1ef = -k1 / (chi * ne * nf) * (id + outer(&te, &tf))
        + (2.0 * k1 * tt_tt - a + b.transpose() - d2t.cross_matrix()) / (ne * nf);

    // kappa2
    let c = outer(&tf.cross(&d1t), &tt);
    let d = outer(&te.cross(&d1t), &tt);
    let kb_d1e = outer(&kb, &s.m1e);
    let kb_d1f = outer(&kb, &s.m1f);
    let h2ee = (2.0 * k2 * tt_tt + c + c.transpose()) / ne2
        - k2 / (chi * ne2) * (id - outer(&te, &te))
        - (kb_d1e + kb_d1e.transpose()) / (4.0 * ne2);
    let h2ff = (2.0 * k2 * tt_tt - d - d.transpose()) / nf2
        - k2 / (chi * nf2) * (id - outer(&tf, &tf))
        - (kb_d1f + kb_d1f.transpose()) / (4.0 * nf2);
    let h2ef = -k2 / (chi * ne * nf) * (id + outer(&te, &tf))
        + (2.0 * k2 * tt_tt + c - d.transpose() + d1t.cross_matrix()) / (ne * nf);

    let mixed = |m: &Vec3, norm: f64, t_other: &Vec3, sign: f64| -> Vec3 {
        (0.5 * kb.dot(m) * tt + sign / chi * t_other.cross(m)) / norm
    };
    let h1 = assemble(
        &h1ee,
        &h1ff,
        &h1ef,
        -0.5 * kb.dot(&s.m2e),
        -0.5 * kb.dot(&s.m2f),
        &mixed(&s.m1e, ne, &tf, -1.0),
        &mixed(&s.m1f, ne, &tf, -1.0),
        &mixed(&s.m1e, nf, &te, 1.0),
        &mixed(&s.m1f, nf, &te, 1.0),
    );
    let h2 = assemble(
        &h2ee,
        &h2ff,
        &h2ef,
        0.5 * kb.dot(&s.m1e),
        0.5 * kb.dot(&s.m1f),
        &mixed(&s.m2e, ne, &tf, -1.0),
        &mixed(&s.m2f, ne, &tf, -1.0),
        &mixed(&s.m2e, nf, &te, 1.0),
        &mixed(&s.m2f, nf, &te, 1.0),
    );
    ([k1, k2], [g1, g2], [h1, h2])
}

/// Bending energy, gradient and Hessian of one stencil with natural curvatures `kappa_bar`
/// and stiffness `EI / l_i`.
pub fn bending(s: &Stencil, kappa_bar: [f64; 2], ei_over_l: f64) -> (f64, Grad11, Hess11) {
    let (k, g, h) = curvature_derivatives(s);
    let mut energy = 0.0;
    let mut grad = Grad11::zeros();
    let mut hess = Hess11::zeros();
    for c in 0..2 {
        let dk = k[c] - kappa_bar[c];
        energy += 0.5 * ei_over_l * dk * dk;
        grad += ei_over_l * dk * g[c];
        hess += ei_over_l * (g[c] * g[c].transpose() + dk * h[c]);
    }
    (energy, grad, hess)
}
