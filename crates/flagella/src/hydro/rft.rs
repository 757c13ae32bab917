//! Resistive force theory: local drag anisotropy, no interaction between distant parts.
//!
//! The force density exerted on the fluid is `f = [C_t t t^T + C_n (I - t t^T)] u` with the
//! local unit tangent `t` and velocity `u`. Coefficients (radius `r` of the filament):
//!
//! * Gray & Hancock (1955): `C_n = 4 pi mu / (ln(2 lambda / r) + 1/2)`,
//!   `C_t = 2 pi mu / (ln(2 lambda / r) - 1/2)`, `lambda` the axial wavelength (pitch).
//! * Lighthill (1976): `C_n = 4 pi mu / (ln(2 q / r) + 1/2)`, `C_t = 2 pi mu / ln(2 q / r)`,
//!   `q = 0.09 Lambda`, `Lambda` the wavelength measured along the filament (contour length
//!   per turn).
//!
//! For rods and spheroids the wavelength is taken as the filament length.

use crate::geometry::Filament;
use crate::{FlagellaError, Mat3, Result};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Which resistive-force coefficients to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RftCoefficients {
    /// Gray & Hancock (1955).
    GrayHancock,
    /// Lighthill (1976).
    Lighthill,
}

impl RftCoefficients {
    /// `(C_t, C_n)` in N s / m^2 for a filament of radius `radius` and the given wavelengths.
    pub fn coefficients(
        self,
        viscosity: f64,
        radius: f64,
        axial_wavelength: f64,
        contour_wavelength: f64,
    ) -> Result<(f64, f64)> {
        let (c_t, c_n) = match self {
            RftCoefficients::GrayHancock => {
                let log = (2.0 * axial_wavelength / radius).ln();
                if log <= 0.5 {
                    return Err(FlagellaError::invalid(
                        "filament.filament_radius",
                        radius,
                        format!(
                            "Gray-Hancock RFT needs ln(2 lambda / r) > 1/2, i.e. r < {:.4e} m",
                            2.0 * axial_wavelength * (-0.5f64).exp()
                        ),
                    ));
                }
                (
                    2.0 * PI * viscosity / (log - 0.5),
                    4.0 * PI * viscosity / (log + 0.5),
                )
            }
            RftCoefficients::Lighthill => {
                let q = 0.09 * contour_wavelength;
                let log = (2.0 * q / radius).ln();
                if log <= 0.0 {
                    return Err(FlagellaError::invalid(
                        "filament.filament_radius",
                        radius,
                        format!("Lighthill RFT needs r < 2 q = 0.18 Lambda = {:.4e} m", 2.0 * q),
                    ));
                }
                (2.0 * PI * viscosity / log, 4.0 * PI * viscosity / (log + 0.5))
            }
        };
        Ok((c_t, c_n))
    }

    /// The local drag tensor `C_t t t^T + C_n (I - t t^T)` at every node of `filament`.
    pub fn drag_tensors(self, filament: &Filament, viscosity: f64) -> Result<Vec<Mat3>> {
        let tangents = filament.node_tangents();
        tangents
            .iter()
            .zip(&filament.node_radius)
            .map(|(t, &r)| {
                if r <= 0.0 {
                    // A spheroid's tip: zero radius, the logarithm diverges and the drag
                    // coefficients vanish.
                    return Ok(Mat3::zeros());
                }
                let (c_t, c_n) = self.coefficients(
                    viscosity,
                    r,
                    filament.rft_wavelength.axial,
                    filament.rft_wavelength.contour,
                )?;
                let tt = t * t.transpose();
                Ok(tt * c_t + (Mat3::identity() - tt) * c_n)
            })
            .collect()
    }
}
