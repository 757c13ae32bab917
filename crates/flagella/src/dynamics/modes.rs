//! Locomotion modes (paper Fig. 4): sign patterns of the spin rates at equal magnitude, each
//! with the period-averaged force and torque on the body and the overdamped rigid motion it
//! produces when free (`D nu = W`, no gravity couple).
//!
//! For two flagella the patterns are the paper's four, in its order: (1) `omega_1 > 0 >
//! omega_2`: left turn; (2) `omega_1 < 0 < omega_2`: right turn; (3) both negative: up; (4) both
//! positive: down. For `N` flagella [`all_patterns`] lists the `2^N` patterns (or a caller
//! passes its own list).
//!
//! Classification ([`Motion`]), with the conventions of [`crate::body`], is the paper's
//! planar one: the sweep speed of the turning about `y_B` at the robot's far end,
//! `|Omega_y| L` (`L` the robot's length), is compared with the swimming speed `|V_z|`; about
//! `+y_B` a left turn (the pitch `beta` grows), about `-y_B` a right turn, else up or down
//! (translation along `+z_B`, towards the tips, is "up"). A turn whose `y_B` part is
//! negligible (below 1e-6 of the turning rate, as for symmetric layouts turning about
//! `x_B`) is named by `x_B`, compared the same way. The full three-dimensional turning is
//! reported beside it: `turn_rate` `|Omega_perp|` and `turn_axis` `Omega_perp / |Omega_perp|`
//! (`Omega_perp` the angular velocity across `z_B`); for the paper's counter-rotating pair
//! the axis is mostly `x_B` (the pair's lateral forces), although the paper names the
//! modes by their `y_B` part.

use super::free::FreeModel;
use super::loads::LoadProvider;
use crate::{FlagellaError, Result, Vec3};
use serde::Serialize;

/// Most flagella for which every sign pattern is evaluated (`2^N` patterns).
pub const MAX_ALL_PATTERNS: usize = 10;

/// The motion a mode produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// Rotation about `+y_B` dominates.
    LeftTurn,
    /// Rotation about `-y_B` dominates.
    RightTurn,
    /// Rotation about `+x_B` dominates (no `y_B` part).
    TurnAboutX,
    /// Rotation about `-x_B` dominates (no `y_B` part).
    TurnAboutMinusX,
    /// Translation along `+z_B` dominates.
    Up,
    /// Translation along `-z_B` dominates.
    Down,
    /// Neither turning nor swimming (no motor turns).
    AtRest,
}

/// One mode's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeResult {
    /// Index in the pattern list, from 1 (the paper's numbering for two flagella).
    pub mode: usize,
    /// Spin rates (rad/s).
    #[serde(rename = "omega_rad_s")]
    pub omega: Vec<f64>,
    /// Period-averaged force on the body, body frame (N).
    #[serde(rename = "force_N")]
    pub force: [f64; 3],
    /// Period-averaged torque on the body about the COG, body frame (N m).
    #[serde(rename = "torque_N_m")]
    pub torque: [f64; 3],
    /// Overdamped velocity of the COG, body frame (m/s).
    #[serde(rename = "velocity_m_s")]
    pub velocity: [f64; 3],
    /// Overdamped angular velocity, body frame (rad/s).
    #[serde(rename = "angular_velocity_rad_s")]
    pub angular_velocity: [f64; 3],
    /// Rate of turning of the axis `z_B`, `|Omega_perp|` (rad/s).
    #[serde(rename = "turn_rate_rad_s")]
    pub turn_rate: f64,
    /// The axis of that turning, `Omega_perp / |Omega_perp|`, body frame (zero when the
    /// turning is negligible: `|Omega_perp| L` below 1e-9 of the speed).
    pub turn_axis: [f64; 3],
    /// Classification (the paper's planar naming; see the module doc).
    pub motion: Motion,
}

/// The paper's four sign combinations at magnitude `omega` (two flagella).
pub fn mode_rates(omega: f64) -> [[f64; 2]; 4] {
    let w = omega.abs();
    [[w, -w], [-w, w], [-w, -w], [w, w]]
}

/// The sign patterns evaluated by default for `n` flagella: the paper's four for two, else
/// all `2^n` patterns in binary order (pattern `k`: flagellum `j` spins with `-1` when bit
/// `j` of `k` is set). Errors beyond [`MAX_ALL_PATTERNS`] flagella.
pub fn all_patterns(n: usize) -> Result<Vec<Vec<f64>>> {
    if n == 2 {
        return Ok(mode_rates(1.0).iter().map(|r| r.to_vec()).collect());
    }
    if n == 0 || n > MAX_ALL_PATTERNS {
        return Err(FlagellaError::invalid(
            "modes.patterns",
            format!("{n} flagella"),
            format!(
                "every sign pattern is listed for 1 to {MAX_ALL_PATTERNS} flagella; list the patterns \
                 to evaluate in [modes] patterns"
            ),
        ));
    }
    Ok((0..1usize << n)
        .map(|k| (0..n).map(|j| if k >> j & 1 == 1 { -1.0 } else { 1.0 }).collect())
        .collect())
}

/// Classifies an overdamped motion of a robot of length `length` (see the module doc).
pub fn classify(velocity: &Vec3, angular: &Vec3, length: f64) -> Motion {
    let turning = (angular.x * angular.x + angular.y * angular.y).sqrt();
    if turning == 0.0 && velocity.z == 0.0 {
        return Motion::AtRest;
    }
    let planar = angular.y.abs() > 1e-6 * turning;
    let sweep = if planar { angular.y.abs() } else { turning };
    if sweep * length > velocity.z.abs() {
        match (planar, angular.y > 0.0, angular.x > 0.0) {
            (true, true, _) => Motion::LeftTurn,
            (true, false, _) => Motion::RightTurn,
            (false, _, true) => Motion::TurnAboutX,
            (false, _, false) => Motion::TurnAboutMinusX,
        }
    } else if velocity.z > 0.0 {
        Motion::Up
    } else {
        Motion::Down
    }
}

/// Evaluates the modes of the sign `patterns` (entries `+1`, `-1` or `0`) at magnitude
/// `omega`, averaging over `samples` phases of one period.
pub fn modes(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    omega: f64,
    patterns: &[Vec<f64>],
    samples: usize,
) -> Result<Vec<ModeResult>> {
    crate::error::require_positive("spin.omega", omega.abs())?;
    let period = 2.0 * std::f64::consts::PI / omega.abs();
    let length = model.robot.length();
    let w = omega.abs();
    patterns
        .iter()
        .enumerate()
        .map(|(index, pattern)| {
            if pattern.len() != model.robot.count() {
                return Err(FlagellaError::invalid(
                    format!("modes.patterns[{index}]"),
                    format!("{} entries", pattern.len()),
                    format!("needs one sign per flagellum ({})", model.robot.count()),
                ));
            }
            let rates: Vec<f64> = pattern.iter().map(|s| s * w).collect();
            let mut force = Vec3::zeros();
            let mut torque = Vec3::zeros();
            let mut drag = nalgebra::Matrix6::<f64>::zeros();
            for m in 0..samples {
                crate::interrupt::check()?;
                let t = period * m as f64 / samples as f64;
                let turned: Vec<f64> = rates.iter().map(|r| r * t).collect();
                let response = loads.response(&model.robot.phase_after(&turned))?;
                let (f, tq) = response.loads(&rates).total();
                force += f;
                torque += tq;
                drag += model.drag_matrix(&response);
            }
            let n = samples as f64;
            force /= n;
            torque /= n;
            drag /= n;
            let nu = drag
                .lu()
                .solve(&nalgebra::Vector6::new(
                    force.x, force.y, force.z, torque.x, torque.y, torque.z,
                ))
                .unwrap_or_else(nalgebra::Vector6::zeros);
            let velocity = Vec3::new(nu[0], nu[1], nu[2]);
            let angular = Vec3::new(nu[3], nu[4], nu[5]);
            let perp = Vec3::new(angular.x, angular.y, 0.0);
            // A turning below 1e-9 of the swimming speed is rounding noise: no axis.
            let turn_rate = perp.norm();
            let negligible = turn_rate * length <= 1e-9 * velocity.norm();
            Ok(ModeResult {
                turn_rate: if negligible { 0.0 } else { turn_rate },
                turn_axis: if negligible {
                    [0.0; 3]
                } else {
                    (perp / turn_rate).into()
                },
                mode: index + 1,
                omega: rates,
                force: force.into(),
                torque: torque.into(),
                velocity: velocity.into(),
                angular_velocity: angular.into(),
                motion: classify(&velocity, &angular, length),
            })
        })
        .collect()
}

/// The modes as `flagella modes --json` (and Python's `flagella.modes`) report them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// The hydrodynamic model's config word.
    pub model: &'static str,
    /// The coupling's config word.
    pub coupling: &'static str,
    /// Spin magnitude of the patterns (rad/s).
    pub omega_rad_s: f64,
    /// Frame and meaning of the reported loads and motions.
    pub frame: &'static str,
    /// One result per pattern.
    pub modes: Vec<ModeResult>,
}

/// [`ModesReport::frame`].
pub const MODES_FRAME: &str = "body frame, about the head centre; force/torque on the body, period-averaged; motion = overdamped free rigid motion";

impl ModesReport {
    /// The report as a JSON value (keys sorted).
    pub fn json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }
}

/// Components below this fraction of the largest component of the same quantity over all
/// modes are reported as 0: they are zero by symmetry and what remains is round-off of the
/// solves and averages (1e-20 N against forces of 1e-2 N for the paper robot, 1e-16
/// relative), far below any physical asymmetry the discretisation can resolve.
pub const ROUND_OFF_RELATIVE: f64 = 1e-12;

/// Sets every component of force, torque, velocity and angular velocity that is below
/// [`ROUND_OFF_RELATIVE`] of the largest one of its quantity (over all `modes`) to 0; the
/// turn rate and axis follow the cleaned angular velocity only through the caller.
pub fn clean_round_off(modes: &mut [ModeResult]) {
    fn clean(modes: &mut [ModeResult], field: fn(&mut ModeResult) -> &mut [f64; 3]) {
        let largest = modes
            .iter_mut()
            .flat_map(|m| field(m).map(f64::abs))
            .fold(0.0, f64::max);
        for m in modes.iter_mut() {
            for x in field(m).iter_mut() {
                if x.abs() <= ROUND_OFF_RELATIVE * largest {
                    *x = 0.0;
                }
            }
        }
    }
    clean(modes, |m| &mut m.force);
    clean(modes, |m| &mut m.torque);
    clean(modes, |m| &mut m.velocity);
    clean(modes, |m| &mut m.angular_velocity);
}

/// The paper's four modes of a two-flagella robot (or every pattern of `N` flagella).
pub fn four_modes(
    model: &FreeModel,
    loads: &mut dyn LoadProvider,
    omega: f64,
    samples: usize,
) -> Result<Vec<ModeResult>> {
    let patterns = all_patterns(model.robot.count())?;
    modes(model, loads, omega, &patterns, samples)
}
