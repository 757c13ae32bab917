//! Fig. 7: the thrust of each flagellum against `omega` with the fitted slopes (a), and the
//! pitch controlled to `beta_ref = 35 deg` (b).
//!
//! The paper: "The slopes K_1 = 0.0006 Ns/rad and K_2 = -0.0006 Ns/rad"; "By solving Equation
//! (condition), we obtain omega_1 = 201.6 rpm, omega_2 = -201.6 rpm" for `beta_ref = 35 deg`;
//! the test platform spins at "0 to 30 rad/s".
//!
//! (a) The paper robot counter-rotating at `(omega, -omega)`, `omega = 2 ... 22 rad/s`: the
//! period-averaged thrust `f_j` of each flagellum and the torque about the head centre; the
//! slopes `K_j` of `f_j = K_j omega_j` through the origin against each flagellum's own rate,
//! and the torque gain `G` of `<tau> = G omega`. (b) The control module's open-loop inverse
//! (`crate::control::inverse::solve` with the identified gains): `m g r_m sin(beta_ref) = G u`,
//! `omega = (u, -u)`, simulated on the pivot for 20 s, beside a run at the paper's 201.6 rpm.
//! The paper's own linear formula `K u d = m g r_m beta_ref` is evaluated for comparison.
//!
//! Grid on the sweep engine: (a) over `omega`; the runs of (b) are direct, in parallel.

use super::pivot::{direct, pitch_series, pivot_average, pivot_model, PitchSeries};
use super::{column, deg, fit_through_origin, FigureContext, Grid, GridRunner};
use crate::body::Robot;
use crate::io::table::serialize_cell;
use crate::studies::sweep::EvaluationOrder;
use crate::Result;
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;

/// The paper's stated rpm for `beta_ref = 35 deg` (compared, never used as an input).
pub const PAPER_CONTROL_RPM: f64 = 201.6;

/// The paper's `|K|` (N s/rad).
pub const PAPER_K: f64 = 6e-4;

/// The upper end of the test platform's motor range (rad/s).
pub const PLATFORM_MAX_OMEGA: f64 = 30.0;

/// The rates of panel a (rad/s): 2, 4, ..., 22.
pub fn fig7_omegas() -> Vec<f64> {
    (1..=11).map(|k| 2.0 * k as f64).collect()
}

/// Fig. 7: thrust against `omega`, the fitted slopes and the controlled pitch.
#[derive(Debug, Clone)]
pub struct Fig7Control {
    /// Rates of the fit (rad/s), counter-rotation `(omega, -omega)`.
    pub omegas: Vec<f64>,
    /// Period-averaged thrust of each flagellum (N).
    pub thrust: [Vec<f64>; 2],
    /// Period-averaged exact torque (N m).
    pub torque: Vec<f64>,
    /// Slopes through the origin of thrust against the flagellum's own rate (N s/rad).
    pub thrust_slope: [f64; 2],
    /// `R^2` of the fits through the origin.
    pub r_squared: [f64; 2],
    /// Torque per unit differential rate `G` (N m s/rad).
    pub torque_gain: f64,
    /// Righting stiffness `m g r_m` (N m).
    pub stiffness: f64,
    /// Axis spacing `d` of the robot (m).
    pub spacing: f64,
    /// Reference pitch (rad).
    pub beta_ref: f64,
    /// Open-loop steady-state inverse `u = k sin(beta_ref) / G` (rad/s).
    pub omega_ref: f64,
    /// Steady pitch at the paper's stated 201.6 rpm (rad).
    pub beta_at_paper_rpm: f64,
    /// Controlled run at `omega_ref`: time (s) and pitch (rad).
    pub time: Vec<f64>,
    /// Pitch (rad) of the controlled run.
    pub pitch: Vec<f64>,
    /// Pitch (rad) of the run at the paper's 201.6 rpm, same times.
    pub pitch_paper_rpm: Vec<f64>,
    /// Cross-check: `k sin(beta_ref) / G` with this figure's own fit of `G` (rad/s).
    pub omega_ref_fit: f64,
    /// The paper's linear formula `K u d = k beta_ref` with our `K` (rpm).
    pub paper_formula_rpm: f64,
    /// The same with the paper's `K = 6e-4 N s/rad` (rpm).
    pub paper_formula_paper_k_rpm: f64,
    /// Which inverse produced `omega_ref`.
    pub method: &'static str,
}

/// Fig. 7 on the paper robot (panel a on the sweep engine through `runner`).
pub fn fig7_control(
    ctx: &FigureContext,
    omegas: &[f64],
    beta_ref: f64,
    duration: f64,
    dt: f64,
    runner: &GridRunner,
) -> Result<Fig7Control> {
    let robot = Robot::paper();
    let grid = Grid {
        group: "fig7",
        name: "omega",
        base: ctx.base_config(),
        phase_samples: ctx.phase_samples,
        axes: vec![("omega", omegas.to_vec())],
        order: EvaluationOrder::Index,
    };
    let results = grid.run(runner, &|config, samples| pivot_average(ctx, config, samples))?;
    let t1 = column(&results, "thrust_1_N")?;
    let t2 = column(&results, "thrust_2_N")?;
    let torque = column(&results, "torque_y_N_m")?;
    let own2: Vec<f64> = omegas.iter().map(|w| -w).collect();
    let (k1, r1) = fit_through_origin(omegas, &t1);
    let (k2, r2) = fit_through_origin(&own2, &t2);
    let (g, _) = fit_through_origin(omegas, &torque);
    let stiffness = robot.head.righting_stiffness();
    let fastest = omegas
        .last()
        .copied()
        .ok_or_else(|| crate::FlagellaError::invalid("omegas", "[]", "Fig. 7 needs at least one rate"))?;
    // The control module's open-loop inverse with its identified gains; the motor range is
    // reported beside it, not imposed (the paper's 35 deg lies beyond it).
    let identified = {
        let model = pivot_model(ctx, &robot, fastest, 1.0, dt);
        let mut loads = direct(ctx, &model);
        crate::control::Identification::identify(
            &model,
            &mut loads,
            &crate::control::Actuation::paper(),
            omegas,
            ctx.phase_samples,
        )?
    };
    let unlimited = crate::control::MotorLimits {
        max_spin_rate: f64::INFINITY,
        max_spin_acceleration: f64::INFINITY,
        f_max: None,
    };
    let solution =
        crate::control::inverse::solve(&identified, stiffness, robot.pair_spacing(), beta_ref, &unlimited)?;
    let u = solution.omega[0];
    let paper_omega = PAPER_CONTROL_RPM * 2.0 * PI / 60.0;
    let beta_at_paper = (g * paper_omega / stiffness).clamp(-1.0, 1.0).asin();
    let sims: Vec<Result<PitchSeries>> = [u, paper_omega]
        .par_iter()
        .map(|&w| pitch_series(ctx, &robot, w, duration, dt))
        .collect();
    let mut sims = sims.into_iter().collect::<Result<Vec<_>>>()?;
    let (Some(paper_run), Some(run)) = (sims.pop(), sims.pop()) else {
        return Err(crate::FlagellaError::non_finite("the Fig. 7b runs"));
    };
    Ok(Fig7Control {
        omegas: omegas.to_vec(),
        thrust: [t1, t2],
        torque,
        thrust_slope: [k1, k2],
        r_squared: [r1, r2],
        torque_gain: g,
        stiffness,
        spacing: robot.pair_spacing().unwrap_or(f64::NAN),
        beta_ref,
        omega_ref: u,
        beta_at_paper_rpm: beta_at_paper,
        time: run.time,
        pitch: run.pitch,
        pitch_paper_rpm: paper_run.pitch,
        omega_ref_fit: stiffness * beta_ref.sin() / g,
        paper_formula_rpm: solution.rpm_paper_formula.unwrap_or(f64::NAN),
        paper_formula_paper_k_rpm: solution.rpm_paper_formula_paper_k.unwrap_or(f64::NAN),
        method: "flagella::control::inverse::solve: open-loop steady-state inverse k sin(beta_ref) = G u",
    })
}

/// One row of `fig7a_thrust_vs_omega.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig7aRow {
    /// Rate of flagellum 1.
    #[serde(serialize_with = "serialize_cell")]
    pub omega1_rad_s: f64,
    /// Rate of flagellum 2.
    #[serde(serialize_with = "serialize_cell")]
    pub omega2_rad_s: f64,
    /// Period-averaged thrust of flagellum 1.
    #[serde(rename = "thrust1_N", serialize_with = "serialize_cell")]
    pub thrust1: f64,
    /// Period-averaged thrust of flagellum 2.
    #[serde(rename = "thrust2_N", serialize_with = "serialize_cell")]
    pub thrust2: f64,
    /// `K_1 omega_1`.
    #[serde(rename = "fit1_N", serialize_with = "serialize_cell")]
    pub fit1: f64,
    /// `K_2 omega_2`.
    #[serde(rename = "fit2_N", serialize_with = "serialize_cell")]
    pub fit2: f64,
    /// Period-averaged torque about the head centre.
    #[serde(rename = "mean_torque_y_N_m", serialize_with = "serialize_cell")]
    pub mean_torque_y: f64,
}

/// One row of `fig7b_controlled_pitch.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig7bRow {
    /// Time.
    #[serde(serialize_with = "serialize_cell")]
    pub time_s: f64,
    /// Pitch of the controlled run.
    #[serde(serialize_with = "serialize_cell")]
    pub pitch_controlled_deg: f64,
    /// Pitch of the run at the paper's 201.6 rpm.
    #[serde(serialize_with = "serialize_cell")]
    pub pitch_at_paper_201_6_rpm_deg: f64,
    /// The reference.
    #[serde(serialize_with = "serialize_cell")]
    pub beta_ref_deg: f64,
}

/// Key numbers of Fig. 7 (`figures.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fig7Summary {
    /// `K_1` (N s/rad).
    #[serde(rename = "k1_N_s_rad")]
    pub k1: f64,
    /// `K_2` (N s/rad).
    #[serde(rename = "k2_N_s_rad")]
    pub k2: f64,
    /// `R^2` of both fits.
    pub r_squared: [f64; 2],
    /// `G` (N m s/rad).
    #[serde(rename = "torque_gain_N_m_s_rad")]
    pub torque_gain: f64,
    /// `beta_ref` (deg).
    pub beta_ref_deg: f64,
    /// `u` (rad/s).
    pub omega_ref_rad_s: f64,
    /// `|u|` (rpm).
    pub rpm_ours: f64,
    /// The paper's 201.6 rpm.
    pub rpm_paper_stated: f64,
    /// Steady pitch at the paper's rpm (deg).
    pub beta_at_paper_rpm_deg: f64,
    /// Last pitch of the controlled run (deg).
    pub final_pitch_deg: f64,
    /// The inverse used.
    pub method: &'static str,
}

impl Fig7Control {
    /// Rows of `fig7a_thrust_vs_omega.csv`.
    pub fn thrust_rows(&self) -> Vec<Fig7aRow> {
        (0..self.omegas.len())
            .map(|i| Fig7aRow {
                omega1_rad_s: self.omegas[i],
                omega2_rad_s: -self.omegas[i],
                thrust1: super::at(&self.thrust[0], i),
                thrust2: super::at(&self.thrust[1], i),
                fit1: self.thrust_slope[0] * self.omegas[i],
                fit2: self.thrust_slope[1] * -self.omegas[i],
                mean_torque_y: super::at(&self.torque, i),
            })
            .collect()
    }

    /// Rows of `fig7b_controlled_pitch.csv`.
    pub fn pitch_rows(&self) -> Vec<Fig7bRow> {
        (0..self.time.len())
            .map(|k| Fig7bRow {
                time_s: self.time[k],
                pitch_controlled_deg: deg(super::at(&self.pitch, k)),
                pitch_at_paper_201_6_rpm_deg: deg(super::at(&self.pitch_paper_rpm, k)),
                beta_ref_deg: deg(self.beta_ref),
            })
            .collect()
    }

    /// `|u|` in rpm.
    pub fn rpm(&self) -> f64 {
        self.omega_ref.abs() * 60.0 / (2.0 * PI)
    }

    /// Last pitch of the controlled run (deg).
    pub fn final_pitch_deg(&self) -> f64 {
        deg(super::last(&self.pitch))
    }

    /// The largest steady pitch within the platform's motor range (deg).
    pub fn platform_max_pitch_deg(&self) -> f64 {
        deg((self.torque_gain.abs() * PLATFORM_MAX_OMEGA / self.stiffness)
            .min(1.0)
            .asin())
    }

    /// The paper's torque gain `-(K_1) d` (from `(f1 - f2) d / 2` with `f_j = K omega_j`).
    pub fn paper_torque_gain(&self) -> f64 {
        -self.spacing * self.thrust_slope[0]
    }

    /// The key numbers.
    pub fn summary(&self) -> Fig7Summary {
        Fig7Summary {
            k1: self.thrust_slope[0],
            k2: self.thrust_slope[1],
            r_squared: self.r_squared,
            torque_gain: self.torque_gain,
            beta_ref_deg: deg(self.beta_ref),
            omega_ref_rad_s: self.omega_ref,
            rpm_ours: self.rpm(),
            rpm_paper_stated: PAPER_CONTROL_RPM,
            beta_at_paper_rpm_deg: deg(self.beta_at_paper_rpm),
            final_pitch_deg: self.final_pitch_deg(),
            method: self.method,
        }
    }
}
