//! Fig. 5c, d and their insets: the turnover torque and the thrust of the robot's flagella
//! against the normalised spacing `d/R`, with and without interaction.
//!
//! The paper: "As d/R increases, T_bar and F_bar monotonically increase, but non-linearity of
//! the curve due to hydrodynamics occurs when two flagellum is in proximity" (caption: "when
//! two flagella are in proximity, i.e., d/R < 5"); "Hydrodynamics escalates the force
//! magnitude when they rotate in the opposite direction but decreases the magnitude when they
//! rotate in the same direction"; "the maximum propulsive force and turnover torque occur when
//! two flagella are spaced an infinite distance".
//!
//! The flagellum is the robot's (`R = 6.4 mm`, `lambda/l = 1/3`, `R/lambda = 0.2`, no shaft)
//! on the paper's head. At every `d/R` the pair's loads per unit `omega` are period-averaged
//! over the phases (`phase_samples` equally spaced, the full dense RSS system at each):
//! `T_bar = <T_y> / (mu omega R^2 L)` about the attachment midpoint for counter-rotation
//! `(+1, -1)`, beside the paper's `((f1 - f2) x d/2)_y`; `F_bar = <F_z,1> / (mu omega R L)` of
//! flagellum 1 in counter- and in co-rotation `(+1, +1)`; `|F|` of the whole resultant. The
//! insets divide by the isolated flagellum's (no interaction, phase-independent).
//!
//! The grid is a sweep plan over `d_over_R` with the values of [`spacing_values`] (24
//! log-spaced from just above the contact distance to 20, plus the robot's 22 mm).

use super::{at, column, logspace, normalised_design, outputs, pair_of, pair_section, robot_with};
use super::{thrust_scale, torque_scale, FigureContext, Grid, GridRunner};
use crate::body::{FlagellumDesign, Robot};
use crate::dynamics::loads::{phase_response, LoadRequest};
use crate::geometry::Shape;
use crate::hydro::HydroSystem;
use crate::io::table::serialize_cell;
use crate::studies::sweep::EvaluationOrder;
use crate::{Result, Vec3};
use serde::Serialize;
use std::f64::consts::PI;

/// The robot's axis spacing (m), marked on the curves.
pub const ROBOT_SPACING: f64 = 22e-3;

/// The `d/R` below which the paper sees the non-linearity.
pub const NEAR_D_OVER_R: f64 = 5.0;

/// Period-averaged loads of a pair per unit omega, about the midpoint of the attachments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairAverage {
    /// Mean force on the body from each flagellum (N s/rad).
    pub force: [Vec3; 2],
    /// Mean `y_B` torque of both flagella about the attachment midpoint (N m s/rad).
    pub torque_y: f64,
    /// Half peak-to-peak of the torque (N m s/rad).
    pub torque_amplitude: f64,
    /// The paper's `((f1 - f2) x d/2)_y`, period-averaged (N m s/rad).
    pub torque_approx_y: f64,
}

/// Period-averaged loads of two flagella of `design` spun with `signs` (unit magnitude) at
/// `spacing` on the paper's head.
pub fn pair_average(
    design: &FlagellumDesign,
    spacing: f64,
    ctx: &FigureContext,
    signs: [f64; 2],
    phase_samples: usize,
) -> Result<PairAverage> {
    pair_average_of(&robot_with(design, spacing), spacing, ctx, signs, phase_samples)
}

/// [`pair_average`] for a pair robot whose axes are `spacing` apart.
pub fn pair_average_of(
    robot: &Robot,
    spacing: f64,
    ctx: &FigureContext,
    signs: [f64; 2],
    phase_samples: usize,
) -> Result<PairAverage> {
    robot.validate()?;
    if robot.count() != 2 {
        return Err(crate::FlagellaError::invalid(
            "flagellum",
            format!("{} flagella", robot.count()),
            "the pair averages need a pair",
        ));
    }
    let request = LoadRequest {
        reference: Vec3::new(0.0, 0.0, robot.head.shape.half_length()),
        resistance: false,
        check_condition: false,
    };
    let n = phase_samples.max(1);
    let mut force = [Vec3::zeros(); 2];
    let mut torques = Vec::with_capacity(n);
    let mut approx = 0.0;
    for m in 0..n {
        // One period of the relative motion at unit rates: t in [0, 2 pi).
        let t = 2.0 * PI * m as f64 / n as f64;
        let phase = robot.phase_after(&[signs[0] * t, signs[1] * t]);
        let r = phase_response(robot, &ctx.load_solver(), &phase, &request)?;
        let l = r.loads(&signs);
        force[0] += l.force[0];
        force[1] += l.force[1];
        torques.push(l.torque[0].y + l.torque[1].y);
        approx += Vec3::new(0.5 * spacing, 0.0, 0.0)
            .cross(&(l.force[0] - l.force[1]))
            .y;
    }
    let k = n as f64;
    let max = torques.iter().cloned().fold(f64::MIN, f64::max);
    let min = torques.iter().cloned().fold(f64::MAX, f64::min);
    Ok(PairAverage {
        force: [force[0] / k, force[1] / k],
        torque_y: torques.iter().sum::<f64>() / k,
        torque_amplitude: 0.5 * (max - min),
        torque_approx_y: approx / k,
    })
}

/// Force on the body per unit omega (N s/rad) of one isolated flagellum spun about its axis
/// (phase-independent).
pub fn isolated_force(design: &FlagellumDesign, ctx: &FigureContext) -> Result<Vec3> {
    let origin = Vec3::zeros();
    let filament = Shape::Helix(design.helix(origin, 0.0)).discretize(ctx.segment_length, "flagellum")?;
    let system = HydroSystem::new(
        &ctx.model,
        std::slice::from_ref(&filament),
        ctx.viscosity,
        faer::Par::Seq,
    )?;
    // A flagellum along +z_B spinning at unit rate (angular velocity -z_B).
    let spin = -Vec3::z();
    let velocities: Vec<Vec3> = filament.nodes.iter().map(|x| spin.cross(&(x - origin))).collect();
    let density = system.force_densities(&[velocities])?;
    let (f, _) = system.filament_totals(0, &density[0], &origin, &spin);
    Ok(-f)
}

/// The flagellum of Fig. 5c, d: the robot's ratios at `R = 6.4 mm`, no shaft.
pub fn spacing_design() -> FlagellumDesign {
    normalised_design(6.4e-3, 1.0 / 3.0, 0.2, 0.0)
}

/// The `d/R` of Fig. 5c, d: 24 log-spaced values from `max(2.3, 1.01 (2R + r0)/R)` to 20
/// and the robot's 22 mm, sorted.
pub fn spacing_values(design: &FlagellumDesign) -> Vec<f64> {
    let min = contact_d_over_r(design);
    let mut d_over_r = logspace(2.3_f64.max(min * 1.01), 20.0, 24);
    d_over_r.push(ROBOT_SPACING / design.helix_radius);
    d_over_r.sort_by(|a, b| a.total_cmp(b));
    d_over_r
}

/// `(2R + r0) / R`: the flagella touch below it.
pub fn contact_d_over_r(design: &FlagellumDesign) -> f64 {
    (2.0 * design.helix_radius + design.filament_radius) / design.helix_radius
}

/// Fig. 5c, d: the robot's flagella against `d/R`.
#[derive(Debug, Clone)]
pub struct Fig5Spacing {
    /// The flagellum.
    pub design: FlagellumDesign,
    /// Phase samples of the averages.
    pub phase_samples: usize,
    /// `d/R`.
    pub d_over_r: Vec<f64>,
    /// Signed `T_bar` of the counter-rotating pair (exact, about the attachment midpoint).
    pub torque_bar: Vec<f64>,
    /// The paper's `((f1 - f2) x d/2)_y`, normalised.
    pub torque_approx_bar: Vec<f64>,
    /// Signed `F_bar` of flagellum 1 in counter-rotation (`omega_1 = +1`).
    pub counter_thrust_bar: Vec<f64>,
    /// Signed `F_bar` of flagellum 1 in co-rotation (`omega = (+1, +1)`).
    pub co_thrust_bar: Vec<f64>,
    /// `|F|` of flagellum 1 (whole resultant vector), normalised, counter-rotation.
    pub counter_force_bar: Vec<f64>,
    /// The same in co-rotation.
    pub co_force_bar: Vec<f64>,
    /// Isolated flagellum: signed `F_bar` (same for every `d`).
    pub isolated_thrust_bar: f64,
    /// Isolated flagellum: `|F|` normalised.
    pub isolated_force_bar: f64,
}

/// Fig. 5c, d for `design` over `d_over_r` (on the sweep engine through `runner`).
pub fn fig5_spacing(
    ctx: &FigureContext,
    design: &FlagellumDesign,
    d_over_r: &[f64],
    runner: &GridRunner,
) -> Result<Fig5Spacing> {
    let fs = thrust_scale(design, ctx.viscosity);
    let ts = torque_scale(design, ctx.viscosity);
    let mut base = ctx.base_config();
    base.flagella = Some(pair_section(design, ROBOT_SPACING));
    let grid = Grid {
        group: "fig5cd",
        name: "spacing",
        base,
        phase_samples: ctx.phase_samples,
        axes: vec![("d_over_R", d_over_r.to_vec())],
        order: EvaluationOrder::Index,
    };
    let results = grid.run(runner, &|config, samples| {
        let (_, spacing) = pair_of(config)?;
        let robot = config.robot()?;
        let c = pair_average_of(&robot, spacing, ctx, [1.0, -1.0], samples)?;
        let o = pair_average_of(&robot, spacing, ctx, [1.0, 1.0], samples)?;
        Ok(outputs([
            ("counter_force_1_x_N_s", c.force[0].x),
            ("counter_force_1_y_N_s", c.force[0].y),
            ("counter_force_1_z_N_s", c.force[0].z),
            ("counter_torque_y_N_m_s", c.torque_y),
            ("counter_torque_approx_y_N_m_s", c.torque_approx_y),
            ("co_force_1_x_N_s", o.force[0].x),
            ("co_force_1_y_N_s", o.force[0].y),
            ("co_force_1_z_N_s", o.force[0].z),
        ]))
    })?;
    let vector = |prefix: &str| -> Result<Vec<Vec3>> {
        let [x, y, z] = ["x", "y", "z"].map(|c| column(&results, &format!("{prefix}_{c}_N_s")));
        let (x, y, z) = (x?, y?, z?);
        Ok(x.iter()
            .zip(&y)
            .zip(&z)
            .map(|((x, y), z)| Vec3::new(*x, *y, *z))
            .collect())
    };
    let counter = vector("counter_force_1")?;
    let co = vector("co_force_1")?;
    let isolated = isolated_force(design, ctx)?;
    Ok(Fig5Spacing {
        design: design.clone(),
        phase_samples: ctx.phase_samples,
        d_over_r: d_over_r.to_vec(),
        torque_bar: column(&results, "counter_torque_y_N_m_s")?
            .iter()
            .map(|t| t / ts)
            .collect(),
        torque_approx_bar: column(&results, "counter_torque_approx_y_N_m_s")?
            .iter()
            .map(|t| t / ts)
            .collect(),
        counter_thrust_bar: counter.iter().map(|f| f.z / fs).collect(),
        co_thrust_bar: co.iter().map(|f| f.z / fs).collect(),
        counter_force_bar: counter.iter().map(|f| f.norm() / fs).collect(),
        co_force_bar: co.iter().map(|f| f.norm() / fs).collect(),
        isolated_thrust_bar: isolated.z / fs,
        isolated_force_bar: isolated.norm() / fs,
    })
}

/// One row of `fig5c_torque_vs_spacing.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig5cRow {
    /// `d/R`.
    #[serde(serialize_with = "serialize_cell")]
    pub d_over_r_dimensionless: f64,
    /// `d`.
    #[serde(serialize_with = "serialize_cell")]
    pub d_m: f64,
    /// Signed `T_bar`.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_signed_dimensionless: f64,
    /// `|T_bar|`.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_abs_dimensionless: f64,
    /// The paper's `((f1 - f2) x d/2)_y`, normalised.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_paper_approx_dimensionless: f64,
    /// Approximate over exact.
    #[serde(serialize_with = "serialize_cell")]
    pub approx_over_exact_dimensionless: f64,
    /// Inset: `|F|` counter-rotating over isolated.
    #[serde(serialize_with = "serialize_cell")]
    pub inset_force_ratio_counter_over_isolated_dimensionless: f64,
    /// Inset: `|F|` co-rotating over isolated.
    #[serde(serialize_with = "serialize_cell")]
    pub inset_force_ratio_co_over_isolated_dimensionless: f64,
}

/// One row of `fig5d_thrust_vs_spacing.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig5dRow {
    /// `d/R`.
    #[serde(serialize_with = "serialize_cell")]
    pub d_over_r_dimensionless: f64,
    /// `d`.
    #[serde(serialize_with = "serialize_cell")]
    pub d_m: f64,
    /// Signed `F_bar` of flagellum 1, counter-rotation.
    #[serde(serialize_with = "serialize_cell")]
    pub f_bar_counter_dimensionless: f64,
    /// Signed `F_bar` of flagellum 1, co-rotation.
    #[serde(serialize_with = "serialize_cell")]
    pub f_bar_co_dimensionless: f64,
    /// Signed `F_bar` of the isolated flagellum.
    #[serde(serialize_with = "serialize_cell")]
    pub f_bar_isolated_dimensionless: f64,
    /// Counter-rotating thrust over isolated.
    #[serde(serialize_with = "serialize_cell")]
    pub thrust_ratio_counter_over_isolated_dimensionless: f64,
    /// Co-rotating thrust over isolated.
    #[serde(serialize_with = "serialize_cell")]
    pub thrust_ratio_co_over_isolated_dimensionless: f64,
    /// `|F|` normalised, counter-rotation.
    #[serde(serialize_with = "serialize_cell")]
    pub force_magnitude_bar_counter_dimensionless: f64,
    /// `|F|` normalised, co-rotation.
    #[serde(serialize_with = "serialize_cell")]
    pub force_magnitude_bar_co_dimensionless: f64,
    /// `|F|` normalised, isolated.
    #[serde(serialize_with = "serialize_cell")]
    pub force_magnitude_bar_isolated_dimensionless: f64,
}

/// Key numbers of Fig. 5c, d (`figures.json`), also the inputs of the checks and report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpacingSummary {
    /// First and last `d/R`.
    pub d_over_r_range: [f64; 2],
    /// Whether `|T_bar|` increases monotonically.
    pub torque_bar_monotonic_increase: bool,
    /// Largest relative residual of a straight line fitted on `d/R >= 5`, there.
    pub linear_fit_residual_far_max: f64,
    /// The same line's largest relative residual for `d/R < 5`.
    pub linear_fit_residual_near_max: f64,
    /// Isolated signed `F_bar`.
    pub isolated_thrust_bar: f64,
    /// Counter-rotating thrust ratio at the smallest `d`.
    pub thrust_ratio_counter_smallest_d: f64,
    /// Co-rotating thrust ratio at the smallest `d`.
    pub thrust_ratio_co_smallest_d: f64,
    /// Counter-rotating thrust ratio at the largest `d`.
    pub thrust_ratio_counter_largest_d: f64,
    /// Co-rotating thrust ratio at the largest `d`.
    pub thrust_ratio_co_largest_d: f64,
    /// `|F|` ratio counter-rotating, at the robot's 22 mm.
    pub force_ratio_counter_d22mm: f64,
    /// `|F|` ratio co-rotating, at 22 mm.
    pub force_ratio_co_d22mm: f64,
    /// Thrust ratio counter-rotating, at 22 mm.
    pub thrust_ratio_counter_d22mm: f64,
    /// Thrust ratio co-rotating, at 22 mm.
    pub thrust_ratio_co_d22mm: f64,
    /// The paper's approximate torque over the exact one, at 22 mm.
    pub paper_torque_over_exact_d22mm: f64,
    /// Index of the robot's 22 mm.
    #[serde(skip)]
    pub robot_index: usize,
    /// Whether `|F_bar|` of the counter-rotating flagellum decreases monotonically.
    #[serde(skip)]
    pub counter_thrust_monotonic_decrease: bool,
    /// Whether `|F_bar|` of the counter-rotating flagellum increases monotonically.
    #[serde(skip)]
    pub counter_thrust_monotonic_increase: bool,
    /// Whether `|F_bar|` of the co-rotating flagellum increases monotonically.
    #[serde(skip)]
    pub co_thrust_monotonic_increase: bool,
    /// Whether both thrust ratios approach 1 monotonically (`|ratio - 1|` decreasing).
    #[serde(skip)]
    pub ratios_fade_monotonically: bool,
    /// Whether every counter-rotating ratio exceeds 1 and every co-rotating one is below 1.
    #[serde(skip)]
    pub ratios_on_their_sides: bool,
}

impl Fig5Spacing {
    /// Counter-rotating thrust over isolated.
    pub fn thrust_ratio_counter(&self) -> Vec<f64> {
        self.counter_thrust_bar
            .iter()
            .map(|v| v / self.isolated_thrust_bar)
            .collect()
    }

    /// Co-rotating thrust over isolated.
    pub fn thrust_ratio_co(&self) -> Vec<f64> {
        self.co_thrust_bar
            .iter()
            .map(|v| v / self.isolated_thrust_bar)
            .collect()
    }

    /// Counter-rotating `|F|` over isolated.
    pub fn force_ratio_counter(&self) -> Vec<f64> {
        self.counter_force_bar
            .iter()
            .map(|v| v / self.isolated_force_bar)
            .collect()
    }

    /// Co-rotating `|F|` over isolated.
    pub fn force_ratio_co(&self) -> Vec<f64> {
        self.co_force_bar
            .iter()
            .map(|v| v / self.isolated_force_bar)
            .collect()
    }

    /// Rows of `fig5c_torque_vs_spacing.csv`.
    pub fn torque_rows(&self) -> Vec<Fig5cRow> {
        let (fc, fo) = (self.force_ratio_counter(), self.force_ratio_co());
        (0..self.d_over_r.len())
            .map(|i| Fig5cRow {
                d_over_r_dimensionless: self.d_over_r[i],
                d_m: self.d_over_r[i] * self.design.helix_radius,
                t_bar_signed_dimensionless: at(&self.torque_bar, i),
                t_bar_abs_dimensionless: at(&self.torque_bar, i).abs(),
                t_bar_paper_approx_dimensionless: at(&self.torque_approx_bar, i),
                approx_over_exact_dimensionless: at(&self.torque_approx_bar, i) / at(&self.torque_bar, i),
                inset_force_ratio_counter_over_isolated_dimensionless: at(&fc, i),
                inset_force_ratio_co_over_isolated_dimensionless: at(&fo, i),
            })
            .collect()
    }

    /// Rows of `fig5d_thrust_vs_spacing.csv`.
    pub fn thrust_rows(&self) -> Vec<Fig5dRow> {
        let (rc, ro) = (self.thrust_ratio_counter(), self.thrust_ratio_co());
        (0..self.d_over_r.len())
            .map(|i| Fig5dRow {
                d_over_r_dimensionless: self.d_over_r[i],
                d_m: self.d_over_r[i] * self.design.helix_radius,
                f_bar_counter_dimensionless: at(&self.counter_thrust_bar, i),
                f_bar_co_dimensionless: at(&self.co_thrust_bar, i),
                f_bar_isolated_dimensionless: self.isolated_thrust_bar,
                thrust_ratio_counter_over_isolated_dimensionless: at(&rc, i),
                thrust_ratio_co_over_isolated_dimensionless: at(&ro, i),
                force_magnitude_bar_counter_dimensionless: at(&self.counter_force_bar, i),
                force_magnitude_bar_co_dimensionless: at(&self.co_force_bar, i),
                force_magnitude_bar_isolated_dimensionless: self.isolated_force_bar,
            })
            .collect()
    }

    /// Trends, the linear fit far from contact and the values at the robot's spacing.
    pub fn summary(&self) -> SpacingSummary {
        let x = &self.d_over_r;
        let t: Vec<f64> = self.torque_bar.iter().map(|v| v.abs()).collect();
        let n = x.len().min(t.len());
        // Nonlinearity: fit |T| = a + b d/R on d/R >= 5 and compare below.
        let far: Vec<usize> = (0..n).filter(|&i| x[i] >= NEAR_D_OVER_R).collect();
        let (mx, my) = far.iter().fold((0.0, 0.0), |(a, b), &i| (a + x[i], b + t[i]));
        let (mx, my) = (mx / far.len() as f64, my / far.len() as f64);
        let slope = far.iter().map(|&i| (x[i] - mx) * (t[i] - my)).sum::<f64>()
            / far.iter().map(|&i| (x[i] - mx).powi(2)).sum::<f64>();
        let dev = |i: usize| (t[i] - (my + slope * (x[i] - mx))) / t[i];
        let dev_far = far.iter().map(|&i| dev(i).abs()).fold(0.0, f64::max);
        let dev_near = (0..n)
            .filter(|&i| x[i] < NEAR_D_OVER_R)
            .map(|i| dev(i).abs())
            .fold(0.0, f64::max);
        let r = self.design.helix_radius;
        let i22 = (0..n)
            .min_by(|a, b| {
                (x[*a] * r - ROBOT_SPACING)
                    .abs()
                    .total_cmp(&(x[*b] * r - ROBOT_SPACING).abs())
            })
            .unwrap_or(0);
        let (rc, ro) = (self.thrust_ratio_counter(), self.thrust_ratio_co());
        let (fc, fo) = (self.force_ratio_counter(), self.force_ratio_co());
        let last = |v: &[f64]| super::last(v);
        let fades = |v: &[f64]| v.windows(2).all(|w| (w[1] - 1.0).abs() < (w[0] - 1.0).abs());
        let counter_abs: Vec<f64> = self.counter_thrust_bar.iter().map(|v| v.abs()).collect();
        let co_abs: Vec<f64> = self.co_thrust_bar.iter().map(|v| v.abs()).collect();
        SpacingSummary {
            d_over_r_range: [at(x, 0), last(x)],
            torque_bar_monotonic_increase: super::increasing(&t),
            linear_fit_residual_far_max: dev_far,
            linear_fit_residual_near_max: dev_near,
            isolated_thrust_bar: self.isolated_thrust_bar,
            thrust_ratio_counter_smallest_d: at(&rc, 0),
            thrust_ratio_co_smallest_d: at(&ro, 0),
            thrust_ratio_counter_largest_d: last(&rc),
            thrust_ratio_co_largest_d: last(&ro),
            force_ratio_counter_d22mm: at(&fc, i22),
            force_ratio_co_d22mm: at(&fo, i22),
            thrust_ratio_counter_d22mm: at(&rc, i22),
            thrust_ratio_co_d22mm: at(&ro, i22),
            paper_torque_over_exact_d22mm: at(&self.torque_approx_bar, i22) / at(&self.torque_bar, i22),
            robot_index: i22,
            counter_thrust_monotonic_decrease: super::decreasing(&counter_abs),
            counter_thrust_monotonic_increase: super::increasing(&counter_abs),
            co_thrust_monotonic_increase: super::increasing(&co_abs),
            ratios_fade_monotonically: fades(&rc) && fades(&ro),
            ratios_on_their_sides: !rc.is_empty()
                && rc.iter().all(|v| *v > 1.0)
                && ro.iter().all(|v| *v < 1.0),
        }
    }

    /// The relative change of `|T_bar|` from the smallest `d/R` to `d_over_r` (linear
    /// interpolation between the grid points): `(exact, the paper's (f1 - f2) x d/2)`; NaN
    /// outside the grid.
    pub fn torque_change_to(&self, d_over_r: f64) -> (f64, f64) {
        let change = |v: &[f64]| {
            let abs: Vec<f64> = v.iter().map(|t| t.abs()).collect();
            super::interpolate(&self.d_over_r, &abs, d_over_r) / at(&abs, 0) - 1.0
        };
        (change(&self.torque_bar), change(&self.torque_approx_bar))
    }
}
