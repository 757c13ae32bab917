//! The cylindrical head: mass, inertia, drag (paper eqs. for `f_t^head`, `T_r^head`) and the
//! righting moment of its offset centre of mass.
//!
//! Translational drag `-C_t 6 pi mu r_h V`; rotational drag `-C_r 8 pi mu h^3 Omega` (the
//! paper drops `mu`; `d_r = h`). `C_t = 4`, `C_r = 2.3` were fitted to drop and rotation tests
//! of the whole robot and so probably absorb the flagella's own drag; the rigorous `coupled`
//! model therefore uses separate head-only coefficients, by default those of the sphere of
//! equal volume (`r_eq = (3 r_h^2 h / 4)^(1/3)`: `C_t = r_eq / r_h`, `C_r = (r_eq / h)^3`).

use crate::error::require_positive;
use crate::{FlagellaError, Result};
use std::f64::consts::PI;

/// Head parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Head {
    /// Radius r_h (m).
    pub radius: f64,
    /// Height h (m).
    pub height: f64,
    /// Mass m (kg).
    pub mass: f64,
    /// Distance r_m from the COG to the centre of mass, along `-z_B` (m).
    pub com_offset: f64,
    /// Translational drag coefficient C_t of the paper coupling.
    pub c_t: f64,
    /// Rotational drag coefficient C_r of the paper coupling.
    pub c_r: f64,
    /// Head-only C_t used by the coupled model.
    pub c_t_coupled: f64,
    /// Head-only C_r used by the coupled model.
    pub c_r_coupled: f64,
    /// Gravitational acceleration g (m/s^2).
    pub gravity: f64,
    /// Moments of inertia about the body axes through the COG (kg m^2).
    pub inertia: [f64; 3],
}

impl Head {
    /// The paper's head (Table I): r_h = 25 mm, h = 43 mm, m = 0.1 kg, r_m = 2 mm, C_t = 4,
    /// C_r = 2.3, g = 9.8, solid-cylinder inertia.
    pub fn paper() -> Self {
        Head::new(25e-3, 43e-3, 0.1, 2e-3, 4.0, 2.3, 9.8)
    }

    /// A head with solid-cylinder inertia and volume-equivalent-sphere coupled coefficients.
    pub fn new(
        radius: f64,
        height: f64,
        mass: f64,
        com_offset: f64,
        c_t: f64,
        c_r: f64,
        gravity: f64,
    ) -> Self {
        let (c_t_coupled, c_r_coupled) = Head::sphere_equivalent(radius, height);
        Head {
            radius,
            height,
            mass,
            com_offset,
            c_t,
            c_r,
            c_t_coupled,
            c_r_coupled,
            gravity,
            inertia: Head::cylinder_inertia(mass, radius, height),
        }
    }

    /// `(C_t, C_r)` of the sphere with the cylinder's volume, in the paper's normalisation.
    pub fn sphere_equivalent(radius: f64, height: f64) -> (f64, f64) {
        let r_eq = (0.75 * radius * radius * height).cbrt();
        (r_eq / radius, (r_eq / height).powi(3))
    }

    /// Solid cylinder about its centre: `I_x = I_y = m (3 r^2 + h^2) / 12`, `I_z = m r^2 / 2`.
    pub fn cylinder_inertia(mass: f64, radius: f64, height: f64) -> [f64; 3] {
        let transverse = mass * (3.0 * radius * radius + height * height) / 12.0;
        [transverse, transverse, 0.5 * mass * radius * radius]
    }

    /// Range checks.
    pub fn validate(&self) -> Result<()> {
        require_positive("head.radius", self.radius)?;
        require_positive("head.height", self.height)?;
        require_positive("head.mass", self.mass)?;
        crate::error::require_non_negative("head.com_offset", self.com_offset)?;
        require_positive("head.c_t", self.c_t)?;
        require_positive("head.c_r", self.c_r)?;
        require_positive("head.c_t_coupled", self.c_t_coupled)?;
        require_positive("head.c_r_coupled", self.c_r_coupled)?;
        crate::error::require_non_negative("head.gravity", self.gravity)?;
        for (i, v) in self.inertia.iter().enumerate() {
            require_positive(&format!("head.inertia[{i}]"), *v)?;
        }
        if self.com_offset >= 0.5 * self.height {
            return Err(FlagellaError::invalid(
                "head.com_offset",
                self.com_offset,
                format!(
                    "must be smaller than half the head height ({})",
                    0.5 * self.height
                ),
            ));
        }
        Ok(())
    }

    /// Translational drag coefficient `C_t 6 pi mu r_h` (N s/m) for the chosen coupling.
    pub fn translational_drag(&self, viscosity: f64, coupled: bool) -> f64 {
        let c = if coupled { self.c_t_coupled } else { self.c_t };
        c * 6.0 * PI * viscosity * self.radius
    }

    /// Rotational drag coefficient `C_r 8 pi mu h^3` (N m s) for the chosen coupling.
    pub fn rotational_drag(&self, viscosity: f64, coupled: bool) -> f64 {
        let c = if coupled { self.c_r_coupled } else { self.c_r };
        c * 8.0 * PI * viscosity * self.height.powi(3)
    }

    /// Righting stiffness `m g r_m` (N m): the righting moment is `-m g r_m sin(beta)`.
    pub fn righting_stiffness(&self) -> f64 {
        self.mass * self.gravity * self.com_offset
    }
}
