//! Twisting of a discrete elastic rod at one interior node: energy, gradient and Hessian.
//!
//! The discrete twist at node `i` is `tau = theta^i - theta^{i-1} + m_ref`, with `m_ref` the
//! reference twist (the angle from the space-parallel transported reference director of edge
//! `i-1` to that of edge `i`), and the energy `E_t = GJ / (2 l_i) (tau - tau_bar)^2`
//! (Bergou et al. 2010, section 4.2). The reference twist changes with the edges as
//! `d m_ref / d e = kb / (2 |e|)`, `d m_ref / d f = kb / (2 |f|)` (Bergou et al. 2008,
//! section 7); its Hessian is eq. (45)-(47) of Jawed, Novelia & O'Reilly (2018).

use super::bend::{assemble, Grad11, Hess11, Stencil};
use nalgebra::Matrix3;

/// Gradient and Hessian of the discrete twist `tau` over the stencil's 11 unknowns.
pub fn twist_derivatives(s: &Stencil) -> (Grad11, Hess11) {
    let g = s.tangent_geometry();
    let (ne, nf, te, tf) = (g.ne, g.nf, g.te, g.tf);
    let (chi, kb, tt) = (g.chi, g.kb, g.tt);
    let de = kb / (2.0 * ne);
    let df = kb / (2.0 * nf);
    let mut g = Grad11::zeros();
    for k in 0..3 {
        g[k] = -de[k];
        g[4 + k] = de[k] - df[k];
        g[8 + k] = df[k];
    }
    g[3] = -1.0;
    g[7] = 1.0;
    let sym = |a: &crate::Vec3, b: &crate::Vec3| -> Matrix3<f64> { a * b.transpose() + b * a.transpose() };
    let dee = -0.25 / (ne * ne) * sym(&kb, &(te + tt));
    let dff = -0.25 / (nf * nf) * sym(&kb, &(tf + tt));
    let def = 0.5 / (ne * nf) * (2.0 / chi * te.cross_matrix() - kb * tt.transpose());
    let z = crate::Vec3::zeros();
    let h = assemble(&dee, &dff, &def, 0.0, 0.0, &z, &z, &z, &z);
    (g, h)
}

/// Twisting energy, gradient and Hessian of one stencil with discrete twist `tau`, natural
/// twist `tau_bar` and stiffness `GJ / l_i`.
pub fn twisting(s: &Stencil, tau: f64, tau_bar: f64, gj_over_l: f64) -> (f64, Grad11, Hess11) {
    let (g, h) = twist_derivatives(s);
    let dt = tau - tau_bar;
    (
        0.5 * gj_over_l * dt * dt,
        gj_over_l * dt * g,
        gj_over_l * (g * g.transpose() + dt * h),
    )
}
