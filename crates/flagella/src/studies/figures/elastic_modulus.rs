//! The paper's robot with elastic flagella over Young's modulus and motor speed
//! (`elastic_modulus`, `elastic_modulus_deformation`; issue 12, docs/elastic.md "Young's
//! modulus study"): where flexibility starts to matter.
//!
//! Every point is a clamped run (`setup = "clamped"`) of the paper's robot, its two elastic
//! flagella (discrete elastic rods, [`crate::elastic`]) counter-rotating at `(omega, -omega)`,
//! beside the rigid run of the same configuration, with both drags: RSS (all rods
//! interacting, semi-implicit) and RFT (Gray & Hancock). Over the last motor period
//! `T = 2 pi / omega` of the run it reports
//! * the mean thrust `<f_z,j>` of each flagellum on the head and its ratio to the rigid one;
//! * the steady pitch on the pivot, `sin(beta_ss) = <tau_y> / (m g r_m)` with `<tau_y>` the
//!   mean pitching torque about the COG (the pivot): at a steady pitch the head is at rest,
//!   so the rods see what they see on the clamped head (no gravity on the rods), and this is
//!   the rigid analytic steady state of docs/model.md section 4 with the elastic torque;
//! * the deformation: the mean distance of each tip from the rigid helix's tip at the same
//!   motor angle (the rest tip turned by `-omega t` about the motor axis);
//! * the steady pitch on the pivot itself (`pivot_periods > 0`): the elastic robot run on its
//!   pivot (`setup = "pivot"`, BDF2) from the torque-balance pitch above for `pivot_periods`
//!   motor periods, its mean pitch over the last period and that mean's change from the
//!   period before (the drift: whether the pivot run settled). The pivot's step is at most
//!   [`PIVOT_DT_MAX`] (its coupling's start-up check `dt <= I_p / R_RFT`, 5.87e-3 s for this
//!   robot, docs/elastic.md "The pivot, measured").
//!
//! The rigid runs use the rotlet correction with RSS (the rods carry each edge's spin drag,
//! docs/elastic.md). A point whose implicit step does not converge is kept with NaN values and
//! `converged = 0`. Points run in parallel and are collected by index (deterministic).

use super::checks::{check, Check, Verdict};
use crate::config::RunConfig;
use crate::dynamics::clamped::ClampedSample;
use crate::dynamics::simulation::SimulationRun;
use crate::elastic::frames::rotate_about;
use crate::{Result, Vec3};
use rayon::prelude::*;
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// The thrust figure's name.
pub const NAME: &str = "elastic_modulus";
/// The deformation figure's name.
pub const DEFORMATION: &str = "elastic_modulus_deformation";
/// The two drags of the study: their `model` words.
pub const MODELS: [&str; 2] = ["rss", "rft-gray-hancock"];
/// The largest step of the pivot runs (s): the largest stable step measured for the paper's
/// robot on its pivot, below the coupling's start-up limit 5.87e-3 s.
pub const PIVOT_DT_MAX: f64 = 5e-3;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticModulusRequest {
    /// Young's moduli (Pa).
    pub moduli: Vec<f64>,
    /// Motor speeds `omega` (rad/s) of the counter-rotating pair.
    pub omegas: Vec<f64>,
    /// Run length in motor periods (the last one is averaged).
    pub periods: f64,
    /// Time steps per motor period: `dt = 2 pi / (omega steps_per_period)`, the same motor
    /// turn per step at every speed.
    pub steps_per_period: usize,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Segment length (m).
    pub segment_length: f64,
    /// The drags run (`model` words, a subset of [`MODELS`]).
    pub models: Vec<&'static str>,
    /// Length of the pivot runs in motor periods (0: no pivot runs, NaN pivot columns).
    pub pivot_periods: f64,
}

impl Default for ElasticModulusRequest {
    /// The default (docs/elastic.md "Young's modulus study" for its cost): 1e6 .. 1e10 Pa,
    /// finer at the soft end where the helix collapses (the stiff end in the linear regime,
    /// where the deformation goes as 1/E), 100 and 200 rpm, two periods of 60 steps on the
    /// clamped head (dt = 5 ms at 200 rpm: the tip displacement within 1 % of dt = 1 ms),
    /// both drags, pivot runs of six periods.
    fn default() -> Self {
        ElasticModulusRequest {
            moduli: vec![1e6, 2e6, 3e6, 5e6, 1e7, 2e7, 5e7, 1e8, 1e9, 1e10],
            omegas: vec![10.47, 20.94],
            periods: 2.0,
            steps_per_period: 60,
            viscosity: 1.0,
            segment_length: 5e-3,
            models: MODELS.to_vec(),
            pivot_periods: 6.0,
        }
    }
}

/// One row of `elastic_modulus.csv`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticModulusRow {
    /// Drag model word.
    pub model: String,
    /// Motor speed (rad/s).
    pub omega_rad_s: f64,
    /// Young's modulus (Pa).
    #[serde(rename = "youngs_modulus_Pa")]
    pub youngs_modulus_pa: f64,
    /// 1 when every step converged, else 0 (and NaN values).
    pub converged: u8,
    /// Mean thrust of flagellum 1 (N).
    #[serde(rename = "thrust_1_N")]
    pub thrust_1_n: f64,
    /// Mean thrust of flagellum 2 (N).
    #[serde(rename = "thrust_2_N")]
    pub thrust_2_n: f64,
    /// The rigid flagellum 1's mean thrust (N).
    #[serde(rename = "rigid_thrust_1_N")]
    pub rigid_thrust_1_n: f64,
    /// `thrust_1 / rigid_thrust_1`.
    #[serde(rename = "thrust_ratio_1_dimensionless")]
    pub thrust_ratio_1: f64,
    /// Mean pitching torque about the COG (N m).
    #[serde(rename = "torque_y_N_m")]
    pub torque_y_n_m: f64,
    /// The rigid robot's (N m).
    #[serde(rename = "rigid_torque_y_N_m")]
    pub rigid_torque_y_n_m: f64,
    /// Steady pitch on the pivot (deg), NaN when the robot tumbles.
    pub steady_pitch_deg: f64,
    /// The rigid robot's (deg).
    pub rigid_steady_pitch_deg: f64,
    /// Mean distance of tip 1 from the rigid helix's tip (m).
    pub tip_displacement_1_m: f64,
    /// Mean distance of tip 2 from the rigid helix's tip (m).
    pub tip_displacement_2_m: f64,
    /// Mean pitch over the last period of the pivot run (deg; NaN: not run or not converged).
    pub pivot_pitch_deg: f64,
    /// Change of the pivot run's period mean pitch over its last period (deg).
    pub pivot_pitch_drift_deg: f64,
}

/// The study's data.
#[derive(Debug, Clone)]
pub struct ElasticModulus {
    /// The request.
    pub request: ElasticModulusRequest,
    /// One row per (model, omega, modulus), in that nesting order.
    pub rows: Vec<ElasticModulusRow>,
}

/// Period means of one run: thrusts, pitching torque, tip displacements.
#[derive(Debug, Clone, Copy)]
struct Means {
    thrust: [f64; 2],
    torque_y: f64,
    tip: [f64; 2],
}

const NAN_MEANS: Means = Means {
    thrust: [f64::NAN; 2],
    torque_y: f64::NAN,
    tip: [f64::NAN; 2],
};

impl ElasticModulusRequest {
    /// The run configuration of one point (`modulus`: `None` for the rigid flagella) on the
    /// clamped head, or on the pivot from the initial pitch `pivot` (rad).
    pub fn source(&self, model: &str, omega: f64, modulus: Option<f64>, pivot: Option<f64>) -> String {
        let (dt, duration, setup) = match pivot {
            None => {
                let dt = self.dt(omega);
                let duration = self.periods * self.steps_per_period as f64 * dt;
                (dt, duration, "setup = \"clamped\"\n".to_string())
            }
            Some(beta) => {
                let dt = self.pivot_dt(omega);
                let duration = self.pivot_periods * 2.0 * PI / omega;
                (
                    dt,
                    duration,
                    format!("setup = \"pivot\"\n[pivot]\ninitial_pitch = {beta:e}\n"),
                )
            }
        };
        let rotlet = model == "rss";
        let flagellum = |x: f64, w: f64| {
            let elastic = modulus.map_or(String::new(), |e| {
                format!("[flagellum.elastic]\nyoungs_modulus = {e:e}\ndensity = 1000.0\n")
            });
            format!("[[flagellum]]\nposition = [{x}, 0.0, 0.0215]\nomega = {w}\n{elastic}")
        };
        format!(
            "model = \"{model}\"\n{setup}[fluid]\nviscosity = {}\n\
             [discretization]\nsegment_length = {}\nrotlet_correction = {rotlet}\n\
             [time]\ndt = {}\nduration = {duration}\noutput_every = 1\nvtk_every = 0\n{}{}",
            self.viscosity,
            self.segment_length,
            dt,
            flagellum(0.011, omega),
            flagellum(-0.011, -omega)
        )
    }

    /// The time step at `omega` (s).
    pub fn dt(&self, omega: f64) -> f64 {
        2.0 * PI / (omega * self.steps_per_period as f64)
    }

    /// The pivot runs' time step at `omega` (s): a whole number of steps per period, at
    /// least `steps_per_period` and at most [`PIVOT_DT_MAX`] long.
    pub fn pivot_dt(&self, omega: f64) -> f64 {
        let period = 2.0 * PI / omega;
        period / (period / PIVOT_DT_MAX).ceil().max(self.steps_per_period as f64)
    }

    /// Runs one point and averages its last period.
    fn means(&self, model: &str, omega: f64, modulus: Option<f64>) -> Result<(Means, f64)> {
        let problem = RunConfig::from_toml(&self.source(model, omega, modulus, None))?.build()?;
        let righting = problem.robot.head.righting_stiffness();
        let mounts: Vec<(Vec3, Vec3)> = problem
            .robot
            .flagella
            .iter()
            .map(|f| (f.position, f.direction))
            .collect();
        let run = match problem.simulation().run(&mut |_, _| {})? {
            SimulationRun::Clamped { run, .. } => run,
            _ => unreachable!("the study's runs are clamped"),
        };
        let samples = &run.samples;
        let end = samples.last().map_or(0.0, |s| s.time);
        let window: Vec<&ClampedSample> = samples
            .iter()
            .skip(1)
            .filter(|s| s.time > end - 2.0 * PI / omega + 1e-9)
            .collect();
        let n = window.len() as f64;
        let mean = |f: &dyn Fn(&ClampedSample) -> f64| window.iter().map(|s| f(s)).sum::<f64>() / n;
        let rest = samples[0].tips.clone();
        let tip = |j: usize, s: &ClampedSample| -> f64 {
            let Some(t) = s.tips.get(j) else {
                return 0.0;
            };
            let (p, d) = mounts[j];
            let w = if j == 0 { omega } else { -omega };
            let rigid = p + rotate_about(&(rest[j] - p), &d, -w * s.time);
            (t - rigid).norm()
        };
        Ok((
            Means {
                thrust: [mean(&|s| s.force[0].z), mean(&|s| s.force[1].z)],
                torque_y: mean(&|s| s.torque.iter().map(|t| t.y).sum()),
                tip: [mean(&|s| tip(0, s)), mean(&|s| tip(1, s))],
            },
            righting,
        ))
    }

    /// Runs the elastic robot on its pivot from `beta0` (rad): the mean pitch over the last
    /// period and its change from the period before (rad).
    fn pivot(&self, model: &str, omega: f64, modulus: f64, beta0: f64) -> Result<(f64, f64)> {
        let problem =
            RunConfig::from_toml(&self.source(model, omega, Some(modulus), Some(beta0)))?.build()?;
        let run = match problem.simulation().run(&mut |_, _| {})? {
            SimulationRun::Pivot { run, .. } => run,
            _ => unreachable!("the study's pivot runs are on the pivot"),
        };
        let period = 2.0 * PI / omega;
        let end = run.samples.last().map_or(0.0, |s| s.time);
        let mean_pitch = |from: f64, to: f64| {
            let set: Vec<f64> = run
                .samples
                .iter()
                .filter(|s| s.time > end - from + 1e-9 && s.time <= end - to + 1e-9)
                .map(|s| s.beta)
                .collect();
            set.iter().sum::<f64>() / set.len() as f64
        };
        let last = mean_pitch(period, 0.0);
        Ok((last, last - mean_pitch(2.0 * period, period)))
    }
}

fn pitch_deg(torque: f64, righting: f64) -> f64 {
    let ratio = torque / righting;
    if ratio.abs() <= 1.0 {
        ratio.asin().to_degrees()
    } else {
        f64::NAN
    }
}

/// Runs the study: the rigid and elastic runs of every (model, omega, modulus) in parallel.
pub fn elastic_modulus(request: &ElasticModulusRequest) -> Result<ElasticModulus> {
    let mut points: Vec<(&str, f64, Option<f64>)> = Vec::new();
    for &model in &request.models {
        for &omega in &request.omegas {
            points.push((model, omega, None));
            for &e in &request.moduli {
                points.push((model, omega, Some(e)));
            }
        }
    }
    let results: Vec<Result<(Means, f64)>> = points
        .par_iter()
        .map(|(m, w, e)| request.means(m, *w, *e))
        .collect();
    let mut rows = Vec::new();
    let mut rigid = NAN_MEANS;
    for ((model, omega, modulus), result) in points.iter().zip(results) {
        let (means, righting, converged) = match (result, modulus) {
            (Ok((m, k)), _) => (m, k, 1),
            // The rigid runs must succeed; an elastic point may fail to converge.
            (Err(e), None) => return Err(e),
            (Err(_), Some(_)) => (NAN_MEANS, f64::NAN, 0),
        };
        let Some(e) = modulus else {
            rigid = means;
            continue;
        };
        let k = if righting.is_nan() {
            crate::body::Head::paper().righting_stiffness()
        } else {
            righting
        };
        rows.push(ElasticModulusRow {
            model: model.to_string(),
            omega_rad_s: *omega,
            youngs_modulus_pa: *e,
            converged,
            thrust_1_n: means.thrust[0],
            thrust_2_n: means.thrust[1],
            rigid_thrust_1_n: rigid.thrust[0],
            thrust_ratio_1: means.thrust[0] / rigid.thrust[0],
            torque_y_n_m: means.torque_y,
            rigid_torque_y_n_m: rigid.torque_y,
            steady_pitch_deg: pitch_deg(means.torque_y, k),
            rigid_steady_pitch_deg: pitch_deg(rigid.torque_y, k),
            tip_displacement_1_m: means.tip[0],
            tip_displacement_2_m: means.tip[1],
            pivot_pitch_deg: f64::NAN,
            pivot_pitch_drift_deg: f64::NAN,
        });
    }
    // The pivot runs, each from its torque balance (the rigid one where the elastic robot
    // tumbles over on it).
    if request.pivot_periods > 0.0 {
        let pivots: Vec<(f64, f64)> = rows
            .par_iter()
            .map(|r| {
                let start = if r.steady_pitch_deg.is_finite() {
                    r.steady_pitch_deg
                } else {
                    r.rigid_steady_pitch_deg
                };
                match (r.converged, start.is_finite()) {
                    (1, true) => request
                        .pivot(&r.model, r.omega_rad_s, r.youngs_modulus_pa, start.to_radians())
                        .unwrap_or((f64::NAN, f64::NAN)),
                    _ => (f64::NAN, f64::NAN),
                }
            })
            .collect();
        for (r, (pitch, drift)) in rows.iter_mut().zip(pivots) {
            r.pivot_pitch_deg = pitch.to_degrees();
            r.pivot_pitch_drift_deg = drift.to_degrees();
        }
    }
    Ok(ElasticModulus {
        request: request.clone(),
        rows,
    })
}

/// Key numbers of `figures.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ElasticModulusSummary {
    /// Per series `model@omega`: the thrust ratio at the stiffest modulus.
    pub stiff_thrust_ratio: Vec<(String, f64)>,
    /// Per series: the largest modulus (Pa) whose thrust differs from the rigid one by more
    /// than 5 % (NaN: none in the grid).
    pub modulus_thrust_change_5pct_pa: Vec<(String, f64)>,
    /// Per series: the tip displacement at the stiffest modulus (m).
    pub stiff_tip_displacement_m: Vec<(String, f64)>,
}

impl ElasticModulus {
    /// The rows of one series.
    pub fn series(&self, model: &str, omega: f64) -> Vec<&ElasticModulusRow> {
        self.rows
            .iter()
            .filter(|r| r.model == model && r.omega_rad_s == omega)
            .collect()
    }

    /// Every `(model, omega)` in output order.
    pub fn keys(&self) -> Vec<(&'static str, f64)> {
        self.request
            .models
            .iter()
            .flat_map(|m| self.request.omegas.iter().map(move |w| (*m, *w)))
            .collect()
    }

    /// The key numbers.
    pub fn summary(&self) -> ElasticModulusSummary {
        let mut s = ElasticModulusSummary {
            stiff_thrust_ratio: Vec::new(),
            modulus_thrust_change_5pct_pa: Vec::new(),
            stiff_tip_displacement_m: Vec::new(),
        };
        for (m, w) in self.keys() {
            let rows = self.series(m, w);
            let label = format!("{m}@{w}");
            let stiff = rows
                .iter()
                .max_by(|a, b| a.youngs_modulus_pa.total_cmp(&b.youngs_modulus_pa));
            s.stiff_thrust_ratio
                .push((label.clone(), stiff.map_or(f64::NAN, |r| r.thrust_ratio_1)));
            s.stiff_tip_displacement_m
                .push((label.clone(), stiff.map_or(f64::NAN, |r| r.tip_displacement_1_m)));
            let change = rows
                .iter()
                .filter(|r| (r.thrust_ratio_1 - 1.0).abs() > 0.05)
                .map(|r| r.youngs_modulus_pa)
                .fold(f64::NAN, f64::max);
            s.modulus_thrust_change_5pct_pa.push((label, change));
        }
        s
    }

    /// The checks: the stiff end is the rigid robot, and the deformation falls with the
    /// modulus, as `1/E` at the stiff end (linear elasticity).
    pub fn checks(&self) -> Vec<Check> {
        let mut worst_ratio: f64 = 0.0;
        let mut monotone = true;
        let mut worst_linear: f64 = 0.0;
        for (m, w) in self.keys() {
            let mut rows = self.series(m, w);
            rows.sort_by(|a, b| a.youngs_modulus_pa.total_cmp(&b.youngs_modulus_pa));
            if let Some(stiff) = rows.last() {
                worst_ratio = worst_ratio.max((stiff.thrust_ratio_1 - 1.0).abs());
            }
            let tips: Vec<&ElasticModulusRow> = rows.iter().copied().filter(|r| r.converged == 1).collect();
            monotone &= tips
                .windows(2)
                .all(|p| p[1].tip_displacement_1_m < p[0].tip_displacement_1_m);
            if let [.., a, b] = tips.as_slice() {
                let expected = b.youngs_modulus_pa / a.youngs_modulus_pa;
                let got = a.tip_displacement_1_m / b.tip_displacement_1_m;
                worst_linear = worst_linear.max((got / expected - 1.0).abs());
            }
        }
        let stiff = self.request.moduli.iter().copied().fold(f64::NAN, f64::max);
        vec![
            check(
                NAME,
                format!("at the stiffest modulus ({stiff:.1e} Pa) the elastic robot's thrust is the rigid robot's"),
                format!("largest |f_elastic / f_rigid - 1| = {:.2} %", 100.0 * worst_ratio),
                Verdict::grade(worst_ratio < 0.01, worst_ratio < 0.03),
                "agrees within 1 % (the rods' drag lumped at the nodes against the rigid segments, and the time step)".into(),
            ),
            check(
                DEFORMATION,
                "the helix deforms less the stiffer it is, as 1/E at the stiff end (linear elasticity)".into(),
                format!(
                    "tip displacement decreasing with E in every series: {monotone}; the two stiffest moduli's \
                     displacement ratio against their modulus ratio: worst {:.1} % off",
                    100.0 * worst_linear
                ),
                Verdict::grade(monotone && worst_linear < 0.2, monotone),
                "agrees when the displacement falls monotonically and the stiff end is linear within 20 %".into(),
            ),
        ]
    }

    /// The report section.
    pub fn section(&self, checks: &[Check]) -> String {
        let mut r = String::from("## Elastic flagella over Young's modulus (`elastic_modulus`)\n\n");
        let _ = writeln!(
            r,
            "The paper's robot on its fixed head with elastic flagella (discrete elastic rods, density \
             1000 kg/m^3), counter-rotating, {} motor periods of {} steps, means over the last period; \
             steady pitch `asin(<tau_y> / (m g r_m))`; tip displacement from the rigid helix's tip; \
             the pitch on the pivot over the last of {} periods started at that balance, and its drift \
             over that period.\n",
            self.request.periods, self.request.steps_per_period, self.request.pivot_periods
        );
        r.push_str(
            "| model | omega (rad/s) | E (Pa) | thrust / rigid | steady pitch (deg; rigid) | tip displacement (mm) | pivot pitch (deg; drift) |\n",
        );
        r.push_str("|---|---|---|---|---|---|---|\n");
        for row in &self.rows {
            let _ = writeln!(
                r,
                "| {} | {} | {:.1e} | {:.4} | {:.3} ({:.3}) | {:.3} | {:.3} ({:.3}) |",
                row.model,
                row.omega_rad_s,
                row.youngs_modulus_pa,
                row.thrust_ratio_1,
                row.steady_pitch_deg,
                row.rigid_steady_pitch_deg,
                1e3 * row.tip_displacement_1_m,
                row.pivot_pitch_deg,
                row.pivot_pitch_drift_deg
            );
        }
        r.push('\n');
        for c in checks {
            let _ = writeln!(r, "- {}: {} ({:?})", c.claim, c.ours, c.verdict);
        }
        r.push('\n');
        r
    }
}
