//! The grand resistance (propulsion) matrix of a rigid set of filaments.
//!
//! For a rigid motion with velocity `U` of the reference point `c` and angular velocity
//! `Omega`, the hydrodynamic force and torque (about `c`) on the body are
//! `[F; T] = -K [U; Omega]`, `K = [[A, B], [B^T, D]]` in the classical notation (Purcell
//! 1997): column `i` of `K` is the force and torque exerted on the fluid by the unit motion
//! `e_i`. For an axial helix `A_zz = F/U` is the drag, `B_zz = F/Omega` the thrust
//! coefficient and `D_zz = T/Omega` the torque coefficient. Reciprocity makes the exact `K`
//! symmetric; a discretisation is symmetric only up to its error.
//!
//! [`ResistanceReport`] is the matrix as `flagella resistance` (and Python's
//! `flagella.resistance`) report it, with its units, axial coefficients and diagnostics.

use super::hmatrix::HMatrixStats;
use super::solver::HydroTiming;
use super::system::{HydroModel, HydroSystem};
use crate::geometry::Filament;
use crate::{Mat6, Result, Vec3};
use serde::Serialize;

/// A resistance matrix with the point it refers to.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResistanceMatrix {
    /// `K` (SI: N s/m, N s, N m s blocks).
    pub matrix: Mat6,
    /// Reference point `c` (m).
    pub reference_point: Vec3,
}

impl ResistanceMatrix {
    /// Relative asymmetry `|K - K^T|_F / |K|_F` after scaling the blocks by a length `ell`
    /// so that all entries share units (`A ell^2`, `B ell`, `D`).
    pub fn relative_asymmetry(&self, length_scale: f64) -> f64 {
        let mut k = self.matrix;
        for i in 0..6 {
            for j in 0..6 {
                let power = (i < 3) as i32 + (j < 3) as i32;
                k[(i, j)] *= length_scale.powi(power);
            }
        }
        (k - k.transpose()).norm() / k.norm()
    }
}

/// The six unit rigid motions `(U, Omega)`: translations along x, y, z, then rotations.
pub fn unit_motions() -> [(Vec3, Vec3); 6] {
    std::array::from_fn(|m| {
        let mut e = [0.0; 6];
        e[m] = 1.0;
        (Vec3::new(e[0], e[1], e[2]), Vec3::new(e[3], e[4], e[5]))
    })
}

/// The 6x6 resistance matrix of every filament of `system`, moving as one rigid body, about
/// `reference_point`.
pub fn resistance_matrix(system: &HydroSystem, reference_point: &Vec3) -> crate::Result<ResistanceMatrix> {
    let motions = unit_motions();
    let velocity_sets: Vec<_> = motions
        .iter()
        .map(|(u, w)| system.rigid_velocities(u, w, reference_point))
        .collect();
    let densities = system.force_densities_multi(&velocity_sets)?;
    Ok(from_unit_motion_totals(
        reference_point,
        densities
            .iter()
            .zip(&motions)
            .map(|(set, (_, w))| system.totals(set, reference_point, w)),
    ))
}

/// `K` about `reference_point` from the total force and torque on the fluid of each of the
/// six [`unit_motions`], in order (column `i` is motion `i`).
pub(crate) fn from_unit_motion_totals(
    reference_point: &Vec3,
    totals: impl Iterator<Item = (Vec3, Vec3)>,
) -> ResistanceMatrix {
    let mut matrix = Mat6::zeros();
    for (col, (force, torque)) in totals.take(6).enumerate() {
        for r in 0..3 {
            matrix[(r, col)] = force[r];
            matrix[(r + 3, col)] = torque[r];
        }
    }
    ResistanceMatrix {
        matrix,
        reference_point: *reference_point,
    }
}

/// The units of the blocks of `K`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResistanceUnits {
    /// `A` (force per velocity).
    pub force_velocity: &'static str,
    /// `B` (force per rotation rate).
    pub force_rotation: &'static str,
    /// `D` (torque per rotation rate).
    pub torque_rotation: &'static str,
}

/// The axial coefficients of an axial filament: `A_zz`, `B_zz`, `D_zz`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AxialCoefficients {
    /// Drag `A = K_zz` (N s/m).
    #[serde(rename = "drag_A_N_s_per_m")]
    pub drag: f64,
    /// Thrust coefficient `B = -K_{z, rot_z}` (N s): the thrust on the body per unit spin
    /// about `+z`, positive for a right-handed helix along `+z` (`docs/hydrodynamics.md`,
    /// section 1.5).
    #[serde(rename = "thrust_B_N_s")]
    pub thrust: f64,
    /// Torque coefficient `D = K_{rot_z, rot_z}` (N m s).
    #[serde(rename = "torque_D_N_m_s")]
    pub torque: f64,
}

/// The resistance matrix of a rigid set of filaments as reported (the JSON of `flagella
/// resistance`; keys are the serialised field names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResistanceReport {
    /// The model's config word.
    pub model: &'static str,
    /// Reference point `c` (m).
    pub reference_point: [f64; 3],
    /// `K`, rows of the 6x6 matrix (SI, see `units`).
    pub resistance: [[f64; 6]; 6],
    /// How `resistance` is laid out.
    pub resistance_layout: &'static str,
    /// Units of the blocks.
    pub units: ResistanceUnits,
    /// Axial coefficients.
    pub axial: AxialCoefficients,
    /// [`ResistanceMatrix::relative_asymmetry`] at the longest filament's contour length.
    pub relative_asymmetry: f64,
    /// Viscosity (Pa s).
    #[serde(rename = "viscosity_Pa_s")]
    pub viscosity: f64,
    /// Nodes of the discretisation.
    pub nodes: usize,
    /// Number of filaments.
    pub filaments: usize,
    /// Whether the rotlet correction is applied.
    pub rotlet_correction: bool,
    /// Estimated 1-norm condition number of the RSS matrix (RSS only).
    #[serde(rename = "condition_estimate_1norm")]
    pub condition_estimate: Option<f64>,
    /// Unknowns of the linear solve (3 per node; 0 for RFT).
    pub unknowns: usize,
    /// The solver that ran (`dense`, `iterative`, `fast`; none for RFT).
    pub solver: Option<&'static str>,
    /// GMRES iterations of the iterative and fast solvers (0 for the dense one).
    pub gmres_iterations: usize,
    /// Number of rigid bodies in the solve.
    pub bodies: usize,
    /// Force cells of the bodies (three unknowns each).
    pub body_cells: usize,
    /// Whether a no-slip plane wall is in the solve.
    pub wall: bool,
    /// What the fast solver's hierarchical matrix holds (`None` for the other solvers).
    pub hierarchical_matrix: Option<HMatrixStats>,
    /// Wall-clock seconds of assembly, factorisation and solves (volatile: not a result).
    #[serde(rename = "timing_s")]
    pub timing: HydroTiming,
}

/// The layout of [`ResistanceReport::resistance`].
pub const RESISTANCE_LAYOUT: &str =
    "row-major 6x6; [F; T] on the body = -K [U; Omega]; rows/cols (x, y, z, rot_x, rot_y, rot_z)";

impl ResistanceReport {
    /// Solves for the resistance matrix of `filaments` (one rigid body) in a fluid of
    /// `viscosity` (Pa s) about `reference_point` (m) with `model`, single-threaded; refuses
    /// a non-finite matrix.
    pub fn compute(
        model: &HydroModel,
        filaments: &[Filament],
        viscosity: f64,
        reference_point: &Vec3,
    ) -> Result<Self> {
        let system = HydroSystem::new(model, filaments, viscosity, faer::Par::Seq)?;
        let k = resistance_matrix(&system, reference_point)?;
        crate::io::finite::check("the resistance matrix", &k.matrix)?;
        let scale = filaments.iter().map(|f| f.contour_length()).fold(0.0, f64::max);
        Ok(ResistanceReport {
            nodes: system.node_count(),
            condition_estimate: system.condition_estimate(),
            unknowns: system.unknowns(),
            solver: system.solver().map(|s| s.name()),
            gmres_iterations: system.iterations(),
            hierarchical_matrix: system.compression(),
            timing: system.timing(),
            ..Self::of_matrix(&k, model, filaments.len(), viscosity, scale)
        })
    }

    /// The report of `k` (the matrix, its axial coefficients and asymmetry at length
    /// `scale`), with the solve's diagnostics empty for the caller to fill.
    fn of_matrix(
        k: &ResistanceMatrix,
        model: &HydroModel,
        filaments: usize,
        viscosity: f64,
        scale: f64,
    ) -> Self {
        ResistanceReport {
            model: model.name(),
            reference_point: k.reference_point.into(),
            resistance: std::array::from_fn(|i| std::array::from_fn(|j| k.matrix[(i, j)])),
            resistance_layout: RESISTANCE_LAYOUT,
            units: ResistanceUnits {
                force_velocity: "N s/m",
                force_rotation: "N s",
                torque_rotation: "N m s",
            },
            axial: AxialCoefficients {
                drag: k.matrix[(2, 2)],
                thrust: -k.matrix[(2, 5)],
                torque: k.matrix[(5, 5)],
            },
            relative_asymmetry: k.relative_asymmetry(scale),
            viscosity,
            nodes: 0,
            filaments,
            rotlet_correction: model.rotlet_correction(),
            condition_estimate: None,
            unknowns: 0,
            solver: None,
            gmres_iterations: 0,
            bodies: 0,
            body_cells: 0,
            wall: false,
            hierarchical_matrix: None,
            timing: HydroTiming::default(),
        }
    }

    /// [`Self::compute`] with rigid bodies and a wall in the same (dense) solve; without
    /// either it is [`Self::compute`].
    pub fn compute_scene(
        model: &HydroModel,
        filaments: &[Filament],
        bodies: &[crate::geometry::Body],
        wall: Option<super::wall::Wall>,
        viscosity: f64,
        reference_point: &Vec3,
    ) -> Result<Self> {
        if bodies.is_empty() && wall.is_none() {
            return Self::compute(model, filaments, viscosity, reference_point);
        }
        let HydroModel::Rss(options) = model else {
            return Err(crate::FlagellaError::invalid(
                "model",
                model.name(),
                "\"rss\": bodies and walls need the regularized Stokeslet model",
            ));
        };
        let scene = super::scene::Scene::new(filaments, bodies, wall, options)?;
        let system = super::scene::SceneSystem::new(scene, options, viscosity, faer::Par::Seq)?;
        let k = system.resistance_matrix(reference_point)?;
        crate::io::finite::check("the resistance matrix", &k.matrix)?;
        let scale = filaments
            .iter()
            .map(|f| f.contour_length())
            .chain(bodies.iter().map(|b| b.bounding_radius()))
            .fold(0.0, f64::max);
        let nodes: usize = filaments.iter().map(|f| f.node_count()).sum();
        let mut timing = system.timing();
        timing.total = timing.assemble + timing.factor;
        Ok(ResistanceReport {
            nodes,
            condition_estimate: system.condition_estimate(),
            unknowns: system.unknowns(),
            solver: Some("dense"),
            bodies: bodies.len(),
            body_cells: system.scene().body_cells(),
            wall: wall.is_some(),
            timing,
            ..Self::of_matrix(&k, model, filaments.len(), viscosity, scale)
        })
    }

    /// The report as a JSON value (keys sorted, as every JSON output of the crate).
    pub fn json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// The matrix.
    pub fn matrix(&self) -> Mat6 {
        Mat6::from_fn(|i, j| self.resistance[i][j])
    }
}
