//! Fig. 4: the four locomotion modes of the paper's robot and the force field on its flagella.
//!
//! The paper: "(a.1) Left turn when omega_1>0, omega_2<0, (a.2) Right turn when omega_1<0,
//! omega_2>0, (a.3) upward translation when omega_1<0, omega_2<0, (a.4) downward translation
//! when omega_1>0, omega_2>0"; "a counterclockwise rotation yield a resultant force pointing
//! obliquely downward, while the clockwise rotation yield an upward force".
//!
//! For each sign pattern `omega = (s1 w, s2 w)` the loads on the body are period-averaged
//! over the phases (`crate::dynamics::modes::four_modes`, about the head centre) and the
//! overdamped free rigid motion `U = K^-1 F` of the whole robot classifies the mode (a left
//! turn is a `+y_B` rotation, up is `+z_B`). The field is the force density on the body
//! `-f(s)` at the initial phases (`f` the density on the fluid), with each flagellum's
//! resultant `-int f ds`.

use super::FigureContext;
use crate::body::{Robot, SpinSchedule};
use crate::dynamics::free::{FreeModel, FreeSetup};
use crate::dynamics::integrator::{Integrator, TimeStepping};
use crate::dynamics::loads::{DirectLoads, LoadProvider};
use crate::dynamics::modes::{four_modes, ModeResult, Motion};
use crate::io::table::{serialize_cell, serialize_count_cell};
use crate::{Result, Vec3};
use serde::Serialize;

/// The paper's `|omega|` of the modes (rad/s): 200 rpm.
pub const FIG4_OMEGA: f64 = 20.94;

/// The paper's motion of modes 1-4.
pub const PAPER_MOTIONS: [Motion; 4] = [Motion::LeftTurn, Motion::RightTurn, Motion::Up, Motion::Down];

/// Fig. 4: the four modes and the force field at the initial phases.
#[derive(Debug, Clone)]
pub struct Fig4Modes {
    /// `|omega|` (rad/s).
    pub omega: f64,
    /// The robot.
    pub robot: Robot,
    /// Period-averaged loads and overdamped motion of each mode.
    pub modes: Vec<ModeResult>,
    /// Field rows: mode index (1-4) of each node.
    pub node_mode: Vec<usize>,
    /// Flagellum (1 or 2) of each node.
    pub node_flagellum: Vec<usize>,
    /// Node positions, body frame (m).
    pub node_position: Vec<[f64; 3]>,
    /// Force density on the body (the flagellum receives it from the fluid) (N/m).
    pub node_density: Vec<[f64; 3]>,
    /// Resultant force on the body per flagellum at the initial phases, `[mode][flagellum]` (N).
    pub resultant: Vec<Vec<[f64; 3]>>,
    /// Tip (extremity) of each flagellum, body frame (m).
    pub tip: Vec<[f64; 3]>,
}

/// Fig. 4 for `robot` at `|omega|`.
pub fn fig4_modes(ctx: &FigureContext, robot: &Robot, omega: f64) -> Result<Fig4Modes> {
    let model = FreeModel {
        robot: robot.clone(),
        coupling: ctx.coupling,
        viscosity: ctx.viscosity,
        setup: FreeSetup::default(),
        spin: SpinSchedule::constant(&[omega, -omega]),
        time: TimeStepping {
            dt: 0.01,
            duration: 1.0,
            integrator: Integrator::Bdf2,
            output_every: 1,
        },
    };
    let mut loads = DirectLoads::new(
        robot.clone(),
        ctx.model,
        ctx.viscosity,
        ctx.segment_length,
        model.load_request(),
    );
    let modes = four_modes(&model, &mut loads, omega, ctx.phase_samples)?;
    let response = loads.response(&robot.initial_phases())?;
    let mut out = Fig4Modes {
        omega,
        robot: robot.clone(),
        modes: Vec::new(),
        node_mode: Vec::new(),
        node_flagellum: Vec::new(),
        node_position: Vec::new(),
        node_density: Vec::new(),
        resultant: Vec::new(),
        tip: response
            .filaments
            .iter()
            .map(|f| (*f.nodes.last().unwrap_or(&Vec3::zeros())).into())
            .collect(),
    };
    for m in &modes {
        let densities = response.densities(&m.omega);
        let l = response.loads(&m.omega);
        out.resultant.push(l.force.iter().map(|f| (*f).into()).collect());
        for (i, f) in response.filaments.iter().enumerate() {
            for (k, x) in f.nodes.iter().enumerate() {
                out.node_mode.push(m.mode);
                out.node_flagellum.push(i + 1);
                out.node_position.push((*x).into());
                out.node_density.push((-densities[i][k]).into());
            }
        }
    }
    out.modes = modes;
    Ok(out)
}

/// The CSV code of a motion (`motion_1left_2right_3up_4down`; 5, 6 the turns about `+-x_B`,
/// 0 at rest).
pub fn motion_code(m: Motion) -> usize {
    match m {
        Motion::LeftTurn => 1,
        Motion::RightTurn => 2,
        Motion::Up => 3,
        Motion::Down => 4,
        Motion::TurnAboutX => 5,
        Motion::TurnAboutMinusX => 6,
        Motion::AtRest => 0,
    }
}

/// One row of `fig4_modes.csv`: a mode's rates, period-averaged loads and motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig4ModeRow {
    /// Mode number (1-4).
    #[serde(serialize_with = "serialize_count_cell")]
    pub mode: usize,
    /// Rate of flagellum 1.
    #[serde(serialize_with = "serialize_cell")]
    pub omega1_rad_s: f64,
    /// Rate of flagellum 2.
    #[serde(serialize_with = "serialize_cell")]
    pub omega2_rad_s: f64,
    /// Force on the body, `x_B`.
    #[serde(rename = "force_x_N", serialize_with = "serialize_cell")]
    pub force_x: f64,
    /// Force on the body, `y_B`.
    #[serde(rename = "force_y_N", serialize_with = "serialize_cell")]
    pub force_y: f64,
    /// Force on the body, `z_B`.
    #[serde(rename = "force_z_N", serialize_with = "serialize_cell")]
    pub force_z: f64,
    /// Torque about the head centre, `x_B`.
    #[serde(rename = "torque_x_N_m", serialize_with = "serialize_cell")]
    pub torque_x: f64,
    /// Torque, `y_B`.
    #[serde(rename = "torque_y_N_m", serialize_with = "serialize_cell")]
    pub torque_y: f64,
    /// Torque, `z_B`.
    #[serde(rename = "torque_z_N_m", serialize_with = "serialize_cell")]
    pub torque_z: f64,
    /// Overdamped velocity of the head centre, `x_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub velocity_x_m_s: f64,
    /// Velocity, `y_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub velocity_y_m_s: f64,
    /// Velocity, `z_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub velocity_z_m_s: f64,
    /// Angular velocity, `x_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub angular_velocity_x_rad_s: f64,
    /// Angular velocity, `y_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub angular_velocity_y_rad_s: f64,
    /// Angular velocity, `z_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub angular_velocity_z_rad_s: f64,
    /// [`motion_code`] of the classification.
    #[serde(serialize_with = "serialize_count_cell")]
    pub motion_1left_2right_3up_4down: usize,
}

/// One row of `fig4_modes_field.csv`: a node of a flagellum in one mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig4FieldRow {
    /// Mode number (1-4).
    #[serde(serialize_with = "serialize_count_cell")]
    pub mode: usize,
    /// Flagellum (1 or 2).
    #[serde(serialize_with = "serialize_count_cell")]
    pub flagellum: usize,
    /// Node position, body frame.
    #[serde(serialize_with = "serialize_cell")]
    pub x_m: f64,
    /// Node position, `y_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub y_m: f64,
    /// Node position, `z_B`.
    #[serde(serialize_with = "serialize_cell")]
    pub z_m: f64,
    /// Force density on the body, `x_B`.
    #[serde(rename = "density_on_body_x_N_per_m", serialize_with = "serialize_cell")]
    pub density_x: f64,
    /// Force density on the body, `y_B`.
    #[serde(rename = "density_on_body_y_N_per_m", serialize_with = "serialize_cell")]
    pub density_y: f64,
    /// Force density on the body, `z_B`.
    #[serde(rename = "density_on_body_z_N_per_m", serialize_with = "serialize_cell")]
    pub density_z: f64,
}

/// Key numbers of Fig. 4 (`figures.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Fig4Key<'a> {
    /// `|omega|` (rad/s).
    pub omega_rad_s: f64,
    /// Whether every mode moves as the paper says.
    pub modes_match_paper: bool,
    /// The modes.
    pub modes: &'a [ModeResult],
}

impl Fig4Modes {
    /// Rows of `fig4_modes.csv`.
    pub fn mode_rows(&self) -> Vec<Fig4ModeRow> {
        let rate = |m: &ModeResult, j: usize| m.omega.get(j).copied().unwrap_or(f64::NAN);
        self.modes
            .iter()
            .map(|m| Fig4ModeRow {
                mode: m.mode,
                omega1_rad_s: rate(m, 0),
                omega2_rad_s: rate(m, 1),
                force_x: m.force[0],
                force_y: m.force[1],
                force_z: m.force[2],
                torque_x: m.torque[0],
                torque_y: m.torque[1],
                torque_z: m.torque[2],
                velocity_x_m_s: m.velocity[0],
                velocity_y_m_s: m.velocity[1],
                velocity_z_m_s: m.velocity[2],
                angular_velocity_x_rad_s: m.angular_velocity[0],
                angular_velocity_y_rad_s: m.angular_velocity[1],
                angular_velocity_z_rad_s: m.angular_velocity[2],
                motion_1left_2right_3up_4down: motion_code(m.motion),
            })
            .collect()
    }

    /// Rows of `fig4_modes_field.csv`.
    pub fn field_rows(&self) -> Vec<Fig4FieldRow> {
        let nodes = self.node_mode.iter().zip(&self.node_flagellum);
        nodes
            .zip(self.node_position.iter().zip(&self.node_density))
            .map(|((mode, flagellum), (p, d))| Fig4FieldRow {
                mode: *mode,
                flagellum: *flagellum,
                x_m: p[0],
                y_m: p[1],
                z_m: p[2],
                density_x: d[0],
                density_y: d[1],
                density_z: d[2],
            })
            .collect()
    }

    /// Whether mode `i` (0-based) moves as the paper says.
    pub fn matches_paper(&self, i: usize) -> bool {
        match (self.modes.get(i), PAPER_MOTIONS.get(i)) {
            (Some(m), Some(p)) => m.motion == *p,
            _ => false,
        }
    }

    /// Whether all four modes move as the paper says.
    pub fn all_match_paper(&self) -> bool {
        self.modes.len() == PAPER_MOTIONS.len() && (0..PAPER_MOTIONS.len()).all(|i| self.matches_paper(i))
    }

    /// The co-rotating modes (both rates of one sign), 0-based.
    pub fn co_rotating(&self) -> Vec<usize> {
        (0..self.modes.len())
            .filter(|&i| {
                let w = &self.modes[i].omega;
                w.len() == 2 && w[0] * w[1] > 0.0
            })
            .collect()
    }

    /// Angle (deg) between the two flagella's resultants at the initial phases in mode `i`
    /// (0-based); NaN when absent.
    pub fn resultant_angle_deg(&self, i: usize) -> f64 {
        match self.resultant.get(i).map(|r| r.as_slice()) {
            Some([a, b, ..]) => Vec3::from(*a).angle(&Vec3::from(*b)).to_degrees(),
            _ => f64::NAN,
        }
    }

    /// Angle (deg) of flagellum `j`'s resultant in mode `i` from the `z_B` axis: in space, and
    /// in the `x_B z_B` plane of the panels (its projection); NaN when absent.
    pub fn obliquity_deg(&self, i: usize, j: usize) -> (f64, f64) {
        match self.resultant.get(i).and_then(|r| r.get(j)) {
            Some(v) => (
                v[0].hypot(v[1]).atan2(v[2].abs()).to_degrees(),
                v[0].abs().atan2(v[2].abs()).to_degrees(),
            ),
            None => (f64::NAN, f64::NAN),
        }
    }

    /// The key numbers.
    pub fn key(&self) -> Fig4Key<'_> {
        Fig4Key {
            omega_rad_s: self.omega,
            modes_match_paper: self.all_match_paper(),
            modes: &self.modes,
        }
    }
}
