//! The flexible robot's attitude map (`attitude_map`; issue 13, docs/elastic.md "The flexible
//! robot's attitude map"): the paper's robot with flexible flagella on its pivot over the two
//! motor speeds `(omega_1, omega_2)`, both signs, beside the rigid robot of the same cell.
//!
//! Every cell is a pivot run (`setup = "pivot"`) of the robot of `examples/flexible_robot.toml`
//! (two elastic helices of Table I's geometry, E [`YOUNGS_MODULUS`], density 1000 kg/m^3,
//! rod-rod contact on) with resistive-force drag (Gray & Hancock; the rods do not interact
//! through the fluid, only through contact) and the motors at the cell's constant speeds:
//! `I_p beta'' = -c beta' - m g r_m sin(beta) + tau_rods` (docs/elastic.md "In the
//! simulation"). The initial phases are `(0, pi)`: the robot (head, pivot at the COG, righting
//! moment) is then invariant under the half-turn about `z_B` that swaps the two flagella, so
//! the run of `(omega_2, omega_1)` is the mirror `beta -> -beta` of the run of `(omega_1,
//! omega_2)` and the diagonal `omega_1 = omega_2` keeps `beta = 0`, to rounding.
//!
//! Each cell's flexible run starts at the rigid robot's steady pitch of that cell (the
//! configured pitch where the rigid robot tumbles over): the pitch's own slow rise from zero
//! (a time constant of about 3 s) is then not what the map shows, but how far the flexible
//! flagella move the robot from the rigid plateau.
//!
//! Per cell, over the last window `W` (the common period of every speed of the grid: the
//! grid's speeds are integer multiples of `omega_max / k`, `W = 2 pi k / omega_max`):
//! * the steady pitch (flexible): the mean pitch over `W`;
//! * the mean pitch rate: the drift of the window mean, `(<beta>_last - <beta>_previous) / W`
//!   over the last two windows, and `settled`: that mean moved by at most [`SETTLED_DEG`] plus
//!   [`SETTLED_RELATIVE`] of the pitch from one window to the last;
//! * the mean thrust (the `z_B` load of both rods on the head) and the rods' smallest gap over
//!   the run, their final tip separation and `bundled` ([`crate::dynamics::summary::RodSummary`]);
//! * the rigid robot's steady pitch of the same cell, analytic: `m g r_m sin(beta_ss) = <tau>`
//!   with the period average of the rigid flagella's torque about the pivot at the cell's
//!   rates (docs/model.md section 4; NaN when the robot tumbles over), and its mean thrust.
//!
//! On the pivot the robot can only pitch: the rigid robot's four free modes (paper Fig. 4,
//! [`crate::dynamics::modes`]) appear as the quadrants of the map: (1) `omega_1 > 0 > omega_2`
//! pitches up (`beta > 0`, the left turn), (2) the mirror pitches down, (3) and (4), both
//! motors the same way, hold `beta = 0` and push along `+z_B` (up) or `-z_B` (down) (the sign
//! of the thrust). The cells run on the sweep engine ([`Grid`]): in parallel, collected by
//! index (the same numbers on 1 or N threads), resumable under `grids/attitude/map/`.

use super::checks::{check, Check, Verdict};
use super::{column, outputs, Grid, GridRunner};
use crate::config::RunConfig;
use crate::dynamics::loads::LoadRequest;
use crate::dynamics::pivot::PivotSample;
use crate::dynamics::simulation::{Setup, SimulationRun};
use crate::studies::sweep::EvaluationOrder;
use crate::{FlagellaError, Result};
use serde::Serialize;
use std::f64::consts::PI;

/// The figure's name.
pub const NAME: &str = "attitude_map";
/// Its group (`grids/attitude/`).
pub const GROUP: &str = "attitude";
/// Young's modulus of the flagella (Pa): `examples/flexible_robot.toml`'s soft silicone rubber.
pub const YOUNGS_MODULUS: f64 = 3.0e6;
/// A cell is settled when its pitch moved by at most this over the last window (deg) ...
pub const SETTLED_DEG: f64 = 0.01;
/// ... plus this fraction of its pitch.
pub const SETTLED_RELATIVE: f64 = 0.01;
/// The rods touched in a cell whose smallest gap fell below this fraction of the filament
/// radius (the contact's default reach is a hundredth of it).
pub const TOUCH_FRACTION: f64 = 0.1;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct AttitudeMapRequest {
    /// The largest motor speed (rad/s): the grid spans `[-omega_max, omega_max]` for each motor.
    pub omega_max: f64,
    /// Speeds per motor (the map has `grid^2` cells), at least 2.
    pub grid: usize,
    /// Run length of a cell (s), at least two windows.
    pub duration: f64,
    /// Time step (s).
    pub dt: f64,
    /// Young's modulus of the flagella (Pa).
    pub youngs_modulus: f64,
    /// Viscosity (Pa s).
    pub viscosity: f64,
    /// Segment length of the rods and of the rigid flagella (m).
    pub segment_length: f64,
    /// Phase samples per period of the rigid average (`samples^2` with two speed magnitudes).
    pub phase_samples: usize,
}

impl Default for AttitudeMapRequest {
    /// The paper's motor range (200 rpm) on a 5 x 5 grid (0, 100 and 200 rpm each way), 3 s
    /// per cell (more than six relaxation times) at dt 5 ms, the paper's 5 mm segments, 32
    /// phases: about two and a half minutes on one core (docs/elastic.md).
    fn default() -> Self {
        AttitudeMapRequest {
            omega_max: 20.94,
            grid: 5,
            duration: 3.0,
            dt: 5e-3,
            youngs_modulus: YOUNGS_MODULUS,
            viscosity: 1.0,
            segment_length: 5e-3,
            phase_samples: 32,
        }
    }
}

impl AttitudeMapRequest {
    /// The speeds of each motor (rad/s), ascending, `omega_max (2 i - (n - 1)) / (n - 1)`:
    /// exact opposites in pairs.
    pub fn omegas(&self) -> Vec<f64> {
        let n = self.grid.max(2);
        (0..n)
            .map(|i| self.omega_max * (2.0 * i as f64 - (n - 1) as f64) / (n - 1) as f64)
            .collect()
    }

    /// The averaging window (s): the common period of the grid's speeds, all integer multiples
    /// of `omega_max / k` (`k = (n - 1) / 2` for an odd grid, `n - 1` for an even one).
    pub fn window(&self) -> f64 {
        let n = self.grid.max(2);
        let k = if n % 2 == 1 { (n - 1) / 2 } else { n - 1 };
        2.0 * PI * k as f64 / self.omega_max
    }

    /// Refuses a request the map cannot run, naming the field and its range.
    pub fn validate(&self) -> Result<()> {
        let field = |f: &str| format!("{NAME}.{f}");
        if self.grid < 2 || self.grid > 41 {
            return Err(FlagellaError::invalid(
                field("grid"),
                self.grid,
                "2 to 41 speeds per motor",
            ));
        }
        if !(self.omega_max.is_finite() && self.omega_max > 0.0) {
            return Err(FlagellaError::invalid(
                field("omega_max"),
                self.omega_max,
                "> 0 rad/s",
            ));
        }
        if !(self.duration.is_finite() && self.duration >= 2.0 * self.window()) {
            return Err(FlagellaError::invalid(
                field("duration"),
                self.duration,
                format!(
                    "at least two averaging windows, {:.4} s (the settled check compares the last one with the pitch before it)",
                    2.0 * self.window()
                ),
            ));
        }
        Ok(())
    }

    /// The run configuration every cell starts from (the axes set the two `omega`s).
    pub fn source(&self) -> String {
        let flagellum = |x: f64, phase: f64| {
            format!(
                "[[flagellum]]\nposition = [{x}, 0.0, 0.0215]\nomega = {:e}\nphase = {phase:e}\n\
                 [flagellum.elastic]\nyoungs_modulus = {:e}\npoisson_ratio = 0.5\ndensity = 1000.0\n",
                self.omega_max, self.youngs_modulus
            )
        };
        format!(
            "setup = \"pivot\"\nmodel = \"rft-gray-hancock\"\n[fluid]\nviscosity = {:e}\n\
             [discretization]\nsegment_length = {:e}\n[time]\ndt = {:e}\nduration = {:e}\n\
             integrator = \"bdf2\"\noutput_every = 1\nvtk_every = 0\n[pivot]\npoint = [0.0, 0.0, 0.0]\n\
             [contact]\nenabled = true\n{}{}",
            self.viscosity,
            self.segment_length,
            self.dt,
            self.duration,
            flagellum(0.011, 0.0),
            flagellum(-0.011, PI)
        )
    }

    /// The grid on the sweep engine: `flagellum[0].omega` (outer) by `flagellum[1].omega`.
    pub fn grid(&self) -> Result<Grid> {
        Ok(Grid {
            group: GROUP,
            name: "map",
            base: RunConfig::from_toml(&self.source())?,
            phase_samples: self.phase_samples,
            axes: vec![
                ("flagellum[0].omega", self.omegas()),
                ("flagellum[1].omega", self.omegas()),
            ],
            order: EvaluationOrder::Index,
        })
    }

    /// Runs one cell: the flexible run and the rigid period average.
    fn cell(&self, config: &RunConfig, samples: usize) -> Result<Vec<(String, f64)>> {
        let mut simulation = config.build()?.simulation();
        let Setup::Pivot(setup) = &simulation.setup else {
            return Err(FlagellaError::invalid(
                "setup",
                simulation.setup.name(),
                "the map runs the pivot",
            ));
        };
        let omega = simulation.spin.omega(0.0);
        // The rigid robot of the same cell: the torque balance of its period average.
        let model = simulation.pivot_model(setup);
        let mut loads = simulation.direct_loads(LoadRequest {
            check_condition: false,
            ..model.load_request()
        });
        let average = model.period_average(&mut loads, &omega, samples)?;
        let rigid = model.steady_state(&average).map_or(f64::NAN, |s| s.pitch);
        // The flexible run starts from the rigid plateau (where the robot tumbles over, from
        // the configured pitch): what remains is the flagella's own effect, not the pitch's
        // slow rise from zero.
        if let Setup::Pivot(setup) = &mut simulation.setup {
            if rigid.is_finite() {
                setup.initial_pitch = rigid;
            }
        }
        let (run, summary) = match simulation.run(&mut |_, _| {})? {
            SimulationRun::Pivot { run, summary } => (run, summary),
            _ => unreachable!("the map's runs are on the pivot"),
        };
        // The last two windows: the mean pitch of each, and the drift between them.
        let window = self.window();
        let end = run.samples.last().map_or(0.0, |s| s.time);
        let within = |from: f64, to: f64| -> Vec<&PivotSample> {
            run.samples
                .iter()
                .filter(|s| s.time > end - from + 1e-9 && s.time <= end - to + 1e-9)
                .collect()
        };
        let (last, previous) = (within(window, 0.0), within(2.0 * window, window));
        let mean_of = |set: &[&PivotSample], f: &dyn Fn(&PivotSample) -> f64| {
            set.iter().map(|s| f(s)).sum::<f64>() / set.len() as f64
        };
        let mean = |f: &dyn Fn(&PivotSample) -> f64| mean_of(&last, f);
        let pitch = mean(&|s| s.beta);
        let rate = (pitch - mean_of(&previous, &|s| s.beta)) / window;
        let settled = (rate * window).abs() <= SETTLED_DEG.to_radians() + SETTLED_RELATIVE * pitch.abs();
        let thrust = mean(&|s| s.force.iter().map(|f| f.z).sum());
        let rods = &summary.rods;
        let separation = match rods.final_tip_position.as_deref() {
            Some([a, b, ..]) => {
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            }
            _ => f64::NAN,
        };
        Ok(outputs([
            ("pitch_flexible_rad", pitch),
            ("pitch_rigid_rad", rigid),
            ("pitch_rate_rad_s", rate),
            ("settled", f64::from(u8::from(settled))),
            ("thrust_flexible_N", thrust),
            ("thrust_rigid_N", average.thrust.iter().sum()),
            ("min_gap_m", rods.min_gap.unwrap_or(f64::NAN)),
            ("tip_separation_m", separation),
            (
                "bundled",
                rods.bundled.map_or(f64::NAN, |b| f64::from(u8::from(b))),
            ),
            (
                "filament_radius_m",
                simulation.robot.flagella[0].design.filament_radius,
            ),
        ]))
    }
}

/// One row of `attitude_map.csv` (one cell).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttitudeMapRow {
    /// Speed of motor 1 (rad/s).
    pub omega1_rad_s: f64,
    /// Speed of motor 2 (rad/s).
    pub omega2_rad_s: f64,
    /// The rigid robot's mode of the sign pattern (paper Fig. 4): 1 `(+, -)`, 2 `(-, +)`,
    /// 3 `(-, -)`, 4 `(+, +)`; 0 with a motor off.
    pub rigid_mode: u8,
    /// Steady pitch of the flexible robot: the mean over the last window (deg).
    pub pitch_flexible_deg: f64,
    /// The rigid robot's analytic steady pitch (deg; NaN: it tumbles over).
    pub pitch_rigid_deg: f64,
    /// Mean pitch rate over the last window (deg/s).
    pub pitch_rate_deg_s: f64,
    /// 1 when the pitch settled (module doc), else 0.
    pub settled: u8,
    /// Mean `z_B` load of both flexible flagella on the head (N).
    #[serde(rename = "thrust_flexible_N")]
    pub thrust_flexible_n: f64,
    /// The rigid flagella's period-averaged `z_B` load (N).
    #[serde(rename = "thrust_rigid_N")]
    pub thrust_rigid_n: f64,
    /// Smallest surface gap between the rods over the run (m; negative: overlap).
    pub min_gap_m: f64,
    /// Distance between the two tips at the end of the run (m).
    pub tip_separation_m: f64,
    /// 1 when the tips stayed within a helix diameter over the last quarter of the run.
    pub bundled: u8,
}

/// The map's data.
#[derive(Debug, Clone)]
pub struct AttitudeMap {
    /// The request.
    pub request: AttitudeMapRequest,
    /// The filament radius of the rods (m).
    pub filament_radius: f64,
    /// One row per cell, `omega1` outer, `omega2` inner (both ascending).
    pub rows: Vec<AttitudeMapRow>,
}

/// The mode of a sign pattern (see [`AttitudeMapRow::rigid_mode`]).
pub fn rigid_mode(omega1: f64, omega2: f64) -> u8 {
    match (omega1.partial_cmp(&0.0), omega2.partial_cmp(&0.0)) {
        (Some(std::cmp::Ordering::Greater), Some(std::cmp::Ordering::Less)) => 1,
        (Some(std::cmp::Ordering::Less), Some(std::cmp::Ordering::Greater)) => 2,
        (Some(std::cmp::Ordering::Less), Some(std::cmp::Ordering::Less)) => 3,
        (Some(std::cmp::Ordering::Greater), Some(std::cmp::Ordering::Greater)) => 4,
        _ => 0,
    }
}

/// Runs the map on `runner` (cells in parallel, resumable under its root).
pub fn attitude_map(request: &AttitudeMapRequest, runner: &GridRunner) -> Result<AttitudeMap> {
    request.validate()?;
    let grid = request.grid()?;
    let results = grid.run(runner, &|config, samples| request.cell(config, samples))?;
    let col = |name: &str| column(&results, name);
    let (pitch, rigid, rate, settled) = (
        col("pitch_flexible_rad")?,
        col("pitch_rigid_rad")?,
        col("pitch_rate_rad_s")?,
        col("settled")?,
    );
    let (thrust, thrust_rigid, gap, separation, bundled) = (
        col("thrust_flexible_N")?,
        col("thrust_rigid_N")?,
        col("min_gap_m")?,
        col("tip_separation_m")?,
        col("bundled")?,
    );
    let rows = results
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let (w1, w2) = (r.coordinates[0], r.coordinates[1]);
            AttitudeMapRow {
                omega1_rad_s: w1,
                omega2_rad_s: w2,
                rigid_mode: rigid_mode(w1, w2),
                pitch_flexible_deg: pitch[k].to_degrees(),
                pitch_rigid_deg: rigid[k].to_degrees(),
                pitch_rate_deg_s: rate[k].to_degrees(),
                settled: u8::from(settled[k] == 1.0),
                thrust_flexible_n: thrust[k],
                thrust_rigid_n: thrust_rigid[k],
                min_gap_m: gap[k],
                tip_separation_m: separation[k],
                bundled: u8::from(bundled[k] == 1.0),
            }
        })
        .collect();
    let filament_radius = col("filament_radius_m")?.first().copied().unwrap_or(f64::NAN);
    Ok(AttitudeMap {
        request: request.clone(),
        filament_radius,
        rows,
    })
}

/// Key numbers of `figures.json`.
#[derive(Debug, Clone, Serialize)]
pub struct AttitudeMapSummary {
    /// Speeds per motor.
    pub grid: usize,
    /// The largest speed (rad/s).
    pub omega_max_rad_s: f64,
    /// Per rigid mode 1-4 at `|omega| = omega_max`: the flexible and the rigid steady pitch
    /// (deg) and the flexible and rigid thrust (N).
    pub corners: Vec<ModeCorner>,
    /// Largest `|pitch(omega_1, omega_2) + pitch(omega_2, omega_1)|` (deg): the mirror symmetry.
    pub mirror_asymmetry_deg: f64,
    /// Largest `|pitch|` on the diagonal `omega_1 = omega_2` (deg).
    pub diagonal_pitch_deg: f64,
    /// Largest `|pitch_flexible / pitch_rigid - 1|` over the cells with `|pitch_rigid| > 0.5 deg`.
    pub largest_pitch_change: f64,
    /// Cells that did not settle.
    pub unsettled_cells: usize,
    /// Cells whose rods came within [`TOUCH_FRACTION`] filament radii.
    pub touching_cells: usize,
    /// Cells whose tips bundled.
    pub bundled_cells: usize,
    /// The smallest gap over every cell (m).
    pub smallest_gap_m: f64,
}

/// A corner of the map: the rigid robot's mode at full speed.
#[derive(Debug, Clone, Serialize)]
pub struct ModeCorner {
    /// The mode (1-4).
    pub mode: u8,
    /// Flexible steady pitch (deg).
    pub pitch_flexible_deg: f64,
    /// Rigid steady pitch (deg).
    pub pitch_rigid_deg: f64,
    /// Flexible thrust (N).
    #[serde(rename = "thrust_flexible_N")]
    pub thrust_flexible_n: f64,
    /// Rigid thrust (N).
    #[serde(rename = "thrust_rigid_N")]
    pub thrust_rigid_n: f64,
    /// Smallest gap (m).
    pub min_gap_m: f64,
}

impl AttitudeMap {
    /// The row of `(omega1, omega2)` by grid index.
    pub fn at(&self, i1: usize, i2: usize) -> Option<&AttitudeMapRow> {
        self.rows.get(i1 * self.request.grid + i2)
    }

    /// `values[i2][i1]` of a column (the heat map's rows are `omega2`).
    pub fn matrix(&self, value: fn(&AttitudeMapRow) -> f64) -> Vec<Vec<f64>> {
        let n = self.request.grid;
        (0..n)
            .map(|i2| (0..n).map(|i1| self.at(i1, i2).map_or(f64::NAN, value)).collect())
            .collect()
    }

    /// Whether a row's rods came within [`TOUCH_FRACTION`] filament radii.
    pub fn touched(&self, row: &AttitudeMapRow) -> bool {
        row.min_gap_m < TOUCH_FRACTION * self.filament_radius
    }

    /// The key numbers.
    pub fn summary(&self) -> AttitudeMapSummary {
        let n = self.request.grid;
        let mut mirror: f64 = 0.0;
        let mut diagonal: f64 = 0.0;
        for i in 0..n {
            for j in 0..n {
                if let (Some(a), Some(b)) = (self.at(i, j), self.at(j, i)) {
                    mirror = mirror.max((a.pitch_flexible_deg + b.pitch_flexible_deg).abs());
                }
            }
            diagonal = diagonal.max(self.at(i, i).map_or(f64::NAN, |r| r.pitch_flexible_deg.abs()));
        }
        let corners = [(n - 1, 0), (0, n - 1), (0, 0), (n - 1, n - 1)]
            .iter()
            .filter_map(|&(i, j)| self.at(i, j))
            .map(|r| ModeCorner {
                mode: r.rigid_mode,
                pitch_flexible_deg: r.pitch_flexible_deg,
                pitch_rigid_deg: r.pitch_rigid_deg,
                thrust_flexible_n: r.thrust_flexible_n,
                thrust_rigid_n: r.thrust_rigid_n,
                min_gap_m: r.min_gap_m,
            })
            .collect();
        AttitudeMapSummary {
            grid: n,
            omega_max_rad_s: self.request.omega_max,
            corners,
            mirror_asymmetry_deg: mirror,
            diagonal_pitch_deg: diagonal,
            largest_pitch_change: self
                .rows
                .iter()
                .filter(|r| r.pitch_rigid_deg.abs() > 0.5)
                .map(|r| (r.pitch_flexible_deg / r.pitch_rigid_deg - 1.0).abs())
                .fold(0.0, f64::max),
            unsettled_cells: self.rows.iter().filter(|r| r.settled == 0).count(),
            touching_cells: self.rows.iter().filter(|r| self.touched(r)).count(),
            bundled_cells: self.rows.iter().filter(|r| r.bundled == 1).count(),
            smallest_gap_m: self
                .rows
                .iter()
                .map(|r| r.min_gap_m)
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The checks: the half-turn symmetry (swapping the motors mirrors the pitch, the diagonal
    /// holds it at zero) and the rigid robot's turning modes keeping their direction.
    pub fn checks(&self) -> Vec<Check> {
        let s = self.summary();
        let scale = self
            .rows
            .iter()
            .map(|r| r.pitch_flexible_deg.abs())
            .fold(0.0, f64::max);
        let symmetric = s.mirror_asymmetry_deg.max(s.diagonal_pitch_deg);
        let turning: Vec<&ModeCorner> = s.corners.iter().filter(|c| c.mode == 1 || c.mode == 2).collect();
        let same_sign = turning.iter().all(|c| {
            c.pitch_flexible_deg * c.pitch_rigid_deg > 0.0 && (c.mode == 1) == (c.pitch_flexible_deg > 0.0)
        });
        let ratio = turning
            .iter()
            .map(|c| c.pitch_flexible_deg / c.pitch_rigid_deg)
            .fold(f64::NAN, f64::min);
        vec![
            check(
                NAME,
                "swapping the two motors mirrors the pitch, equal speeds keep it at zero (the half-turn \
                 symmetry of the robot about z_B with phases 0 and pi)"
                    .into(),
                format!(
                    "largest |pitch(w1, w2) + pitch(w2, w1)| = {:.2e} deg, largest |pitch(w, w)| = {:.2e} deg, \
                     against pitches up to {scale:.2} deg",
                    s.mirror_asymmetry_deg, s.diagonal_pitch_deg
                ),
                Verdict::grade(symmetric <= 1e-6 * scale.max(1.0), symmetric <= 1e-2 * scale.max(1.0)),
                "agrees to 1e-6 of the largest pitch (rounding), partly to 1 %".into(),
            ),
            check(
                NAME,
                "the rigid robot's turning modes 1 and 2 (counter-rotation) pitch the flexible robot the same way"
                    .into(),
                format!(
                    "flexible / rigid steady pitch at full counter-rotation: {}",
                    turning
                        .iter()
                        .map(|c| format!(
                            "mode {}: {:.3} / {:.3} deg",
                            c.mode, c.pitch_flexible_deg, c.pitch_rigid_deg
                        ))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                Verdict::grade(same_sign && ratio > 0.5, same_sign),
                "agrees when both keep their sign with at least half the rigid pitch, partly with the sign alone"
                    .into(),
            ),
        ]
    }
}
