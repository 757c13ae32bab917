//! The paper's figures as data: one producer per figure group, returning typed CSV rows, the
//! key numbers of `figures.json`, computed checks of the paper's claims and the report
//! (no plotting: the `flagella figures` verb writes CSV, PNG, SVG, `report.md` and
//! `figures.json` from them).
//!
//! | group | module | figures |
//! |---|---|---|
//! | `fig4` | [`fig4`] | the four locomotion modes and the force field on each flagellum |
//! | `fig5ab` | [`fig5_maps`](mod@fig5_maps) | `F_bar` of an isolated flagellum and `T_bar` of a counter-rotating pair at `d = 3R` over `(lambda/l, R/lambda)` |
//! | `fig5cd` | [`fig5_spacing`](mod@fig5_spacing) | `T_bar` and `F_bar` of the robot's flagella against `d/R`; the insets (interacting / isolated) |
//! | `fig6` | [`fig6`] | pitch against time on the pivot; steady pitch against `omega`, `R/lambda`, `lambda/l` |
//! | `rss` | [`fig_rss`] | the normalised force components of the counter-rotating pair against time (Fig. RSS a.2) |
//! | `fig7` | [`fig7`] | thrust against `omega` with the fitted slopes; the controlled pitch |
//! | `reachable` | [`reachable`] | the directions the free swimmer can turn to and hold, and the time to reach each (beyond the paper: its future work) |
//! | `elastic` | [`elastic_modulus`](mod@elastic_modulus) | elastic flagella over Young's modulus and motor speed: thrust, steady pitch, deformation (beyond the paper: its future work) |
//! | `head` | [`head_wall`](mod@head_wall) | the head drag factors the full model predicts (the fitted `C_t`, `C_r`), free and near a tank wall, and how head and wall change thrust, turnover torque, steady pitch and free speed |
//! | `attitude` | [`attitude_map`](mod@attitude_map) | the flexible robot's steady pitch on the pivot over the two motor speeds (both signs), beside the rigid robot's (beyond the paper) |
//!
//! [`checks`] turns the data into verdicts on the paper's claims, [`report`] renders
//! `report.md` from the data and the checks; [`grid`] runs the parameter grids on the sweep
//! engine, [`pivot`] holds the pivot runs shared by Fig. 6 and 7, and [`set`] selects
//! figures ([`Selection`], the names of `--only`) and produces a group's data
//! ([`produce`], [`GroupData`]) with its key numbers, checks and report section.
//!
//! Normalisation (docs/model.md section 5): `F_bar = F / (mu omega R L)`, `T_bar = T / (mu
//! omega R^2 L)`, `L = sqrt((2 pi R)^2 + lambda^2)`; `F` the `z_B` force on the body, `T` the
//! `y_B` torque. Signs are kept (our convention makes the thrust of `omega > 0` negative);
//! the maps report magnitudes where they are drawn on log scales.
//!
//! ## Grids on the sweep engine
//!
//! Every parameter grid (the Fig. 5a/b maps, Fig. 5c/d over `d/R`, Fig. 6b over `omega`, 6c
//! over `R/lambda`, 6d over `lambda/l`, Fig. 7a over `omega`) is a
//! [`SweepPlan`](crate::studies::sweep::SweepPlan): a base [`RunConfig`] (the grid's robot,
//! and [`FigureContext::base_config`]'s hydrodynamic settings, so that the plan's hash
//! changes with them) and axes with explicit values, evaluated by a custom evaluator over
//! the points in parallel ([`GridRunner`]). The evaluators take the geometry and rates from
//! the point's configuration and the hydrodynamic model from the [`FigureContext`]. With a
//! directory ([`GridRunner::root`]) each grid's point files go to
//! `<root>/<group>/<grid>/` (`flagella figures --out DIR`: `DIR/grids/...`) through
//! [`run_sweep_with`](crate::studies::sweep::run_sweep_with), so an interrupted run resumes
//! without recomputing finished points; a directory holding a different grid (another
//! context or request) is refused. The evaluator's code is not part of the hash: delete the
//! directory after changing it. Time series (Fig. 4 modes, Fig. 6a and 7b runs, Fig. RSS a.2)
//! are not grids and are computed directly, in parallel where independent.
//!
//! Every point runs single-threaded linear algebra and the results are collected by index, so
//! the numbers do not depend on the thread count.

pub mod attitude_map;
pub mod checks;
pub mod elastic_modulus;
pub mod fig4;
pub mod fig5_maps;
pub mod fig5_spacing;
pub mod fig6;
pub mod fig7;
pub mod fig_rss;
pub mod grid;
pub mod head_wall;
pub mod pivot;
pub mod reachable;
pub mod report;
pub mod set;

pub use attitude_map::{attitude_map, AttitudeMap, AttitudeMapRequest};
pub use checks::{Check, Verdict};
pub use elastic_modulus::{elastic_modulus, ElasticModulus, ElasticModulusRequest};
pub use fig4::{fig4_modes, Fig4Modes};
pub use fig5_maps::{fig5_maps, Fig5Maps, MapGrid};
pub use fig5_spacing::{fig5_spacing, Fig5Spacing};
pub use fig6::{fig6_pitch, Fig6Pitch, Fig6Request};
pub use fig7::{fig7_control, Fig7Control, PAPER_CONTROL_RPM};
pub use fig_rss::{fig_rss_forces, FigRssForces};
pub(crate) use grid::outputs;
pub use grid::{column, Grid, GridEvaluator, GridRunner};
pub use head_wall::{head_wall_drag, HeadWallDrag, HeadWallRequest};
pub use pivot::PitchRun;
pub use reachable::{reachable_directions, ReachableDirections};
pub use set::{produce, GroupData, Selection};

use crate::body::{FlagellumDesign, Head, Motor, Robot, SpinSchedule};
use crate::config::{FlagellaConfig, ModelName, RunConfig};
use crate::dynamics::free::{FreeModel, FreeSetup};
use crate::dynamics::integrator::TimeStepping;
use crate::dynamics::loads::{DirectLoads, LoadRequest, LoadSolver};
use crate::dynamics::Coupling;
use crate::geometry::Handedness;
use crate::hydro::{HydroModel, Regularization, RftCoefficients, RssOptions};
use crate::{FlagellaError, Result};

/// Settings shared by every figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureContext {
    /// Hydrodynamic model (default: RSS with the paper's regularization).
    pub model: HydroModel,
    /// Viscosity (Pa s); glycerin, 1.
    pub viscosity: f64,
    /// Segment length (m); the paper's 5 mm.
    pub segment_length: f64,
    /// Phase samples per period for period averages.
    pub phase_samples: usize,
    /// Coupling of the pivot model.
    pub coupling: Coupling,
}

impl Default for FigureContext {
    fn default() -> Self {
        FigureContext {
            model: HydroModel::Rss(RssOptions {
                check_condition: false,
                ..RssOptions::default()
            }),
            viscosity: 1.0,
            segment_length: 5e-3,
            phase_samples: 32,
            coupling: Coupling::Paper,
        }
    }
}

impl FigureContext {
    /// The direct load provider of `robot` in this context's fluid, for `request`.
    pub fn direct_loads(&self, robot: &Robot, request: LoadRequest) -> DirectLoads {
        self.load_solver().direct_loads(robot.clone(), request)
    }

    /// The free swimmer `robot` at the origin in this context's fluid, motors at `spin`, for
    /// one second of BDF2 steps of 10 ms (the figures that tabulate it do not step it).
    pub fn free_model(&self, robot: &Robot, spin: SpinSchedule) -> FreeModel {
        FreeModel {
            robot: robot.clone(),
            coupling: self.coupling,
            viscosity: self.viscosity,
            setup: FreeSetup::default(),
            spin,
            time: TimeStepping::bdf2(0.01, 1.0, 1),
        }
    }

    /// The load solve of this context (model, viscosity, segment length).
    pub fn load_solver(&self) -> LoadSolver {
        LoadSolver {
            model: self.model,
            viscosity: self.viscosity,
            segment_length: self.segment_length,
        }
    }

    /// The run configuration of the paper's robot with this context's hydrodynamic settings
    /// (model, regularization, rotlet correction, viscosity, segment length, coupling): the
    /// base of every figure grid, so that a grid's hash changes with the context.
    pub fn base_config(&self) -> RunConfig {
        let mut c = RunConfig {
            coupling: self.coupling,
            ..RunConfig::default()
        };
        c.fluid.viscosity = self.viscosity;
        c.discretization.segment_length = self.segment_length;
        match self.model {
            HydroModel::Rss(o) => {
                c.model = ModelName::Rss;
                match o.regularization {
                    Regularization::RadiusFactor(f) => c.discretization.epsilon_factor = Some(f),
                    Regularization::Absolute(e) => c.discretization.epsilon = Some(e),
                }
                c.discretization.rotlet_correction = o.rotlet_correction;
                c.discretization.max_condition = o.max_condition;
            }
            HydroModel::Rft(RftCoefficients::GrayHancock) => c.model = ModelName::RftGrayHancock,
            HydroModel::Rft(RftCoefficients::Lighthill) => c.model = ModelName::RftLighthill,
        }
        c
    }
}

// ---------------------------------------------------------------------------------------
// Figure names and groups
// ---------------------------------------------------------------------------------------

/// A group of figures computed together (one data producer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    /// The group's name (`fig4`, `fig5ab`, ...): its timing key in `figures.json` and its
    /// grid directory `grids/<name>/`.
    pub name: &'static str,
    /// Its figures, in output order.
    pub figures: &'static [&'static str],
    /// One of the paper's figures (the default selection of `flagella figures`); `false`: a
    /// study beyond the paper (optimal control, elastic flagella, the head and the wall, the
    /// attitude map), chosen by name with `--only` or with the rest by `--all`.
    pub paper: bool,
}

/// Every figure group, in output order.
pub const GROUPS: [Group; 10] = [
    Group {
        name: "fig4",
        figures: &["fig4_modes"],
        paper: true,
    },
    // One factorisation per grid point serves both maps.
    Group {
        name: "fig5ab",
        figures: &["fig5a_thrust_map", "fig5b_torque_map"],
        paper: true,
    },
    Group {
        name: "fig5cd",
        figures: &[
            "fig5c_torque_vs_spacing",
            "fig5d_thrust_vs_spacing",
            "fig5cd_inset_force_ratio",
        ],
        paper: true,
    },
    Group {
        name: "fig6",
        figures: &[
            "fig6a_pitch_vs_time",
            "fig6b_steady_vs_omega",
            "fig6c_steady_vs_radius",
            "fig6d_steady_vs_pitch",
        ],
        paper: true,
    },
    Group {
        name: "rss",
        figures: &["fig_rss_a2_forces"],
        paper: true,
    },
    Group {
        name: "fig7",
        figures: &["fig7a_thrust_vs_omega", "fig7b_controlled_pitch"],
        paper: true,
    },
    Group {
        name: "reachable",
        figures: &[reachable::NAME],
        paper: false,
    },
    Group {
        name: "elastic",
        figures: &[elastic_modulus::NAME, elastic_modulus::DEFORMATION],
        paper: false,
    },
    Group {
        name: "head",
        figures: &[head_wall::NAME],
        paper: false,
    },
    Group {
        name: attitude_map::GROUP,
        figures: &[attitude_map::NAME],
        paper: false,
    },
];

/// Every figure name, in output order (the names of `--only`).
pub fn figure_names() -> Vec<&'static str> {
    GROUPS.iter().flat_map(|g| g.figures.iter().copied()).collect()
}

/// The names of the paper's figures, in output order (the default of `flagella figures`).
pub fn paper_figure_names() -> Vec<&'static str> {
    GROUPS
        .iter()
        .filter(|g| g.paper)
        .flat_map(|g| g.figures.iter().copied())
        .collect()
}

// ---------------------------------------------------------------------------------------
// Shared helpers
// ---------------------------------------------------------------------------------------

/// `mu omega R L` per unit omega (N s/rad): the thrust normalisation.
pub fn thrust_scale(design: &FlagellumDesign, viscosity: f64) -> f64 {
    viscosity * design.helix_radius * design.contour_length_per_turn()
}

/// `mu omega R^2 L` per unit omega (N m s/rad): the torque normalisation.
pub fn torque_scale(design: &FlagellumDesign, viscosity: f64) -> f64 {
    thrust_scale(design, viscosity) * design.helix_radius
}

/// The flagellum of the normalised studies: radius `R`, `lambda = R / (R/lambda)`,
/// `l = lambda / (lambda/l)`, the paper's cross-section, right-handed, no shaft.
pub fn normalised_design(
    helix_radius: f64,
    lambda_over_l: f64,
    r_over_lambda: f64,
    shaft: f64,
) -> FlagellumDesign {
    let pitch = helix_radius / r_over_lambda;
    FlagellumDesign {
        helix_radius,
        pitch,
        axial_length: pitch / lambda_over_l,
        filament_radius: FlagellumDesign::paper().filament_radius,
        handedness: Handedness::Right,
        shaft_length: shaft,
    }
}

/// A robot with the paper's head carrying `design` at spacing `d`.
pub fn robot_with(design: &FlagellumDesign, spacing: f64) -> Robot {
    Robot::pair(
        Head::paper(),
        design,
        spacing,
        [0.0, 0.0],
        [Motor::Constant(1.0), Motor::Constant(-1.0)],
    )
}

/// The `[flagella]` section of the pair carrying `design` at `spacing` (the base of a grid).
pub fn pair_section(design: &FlagellumDesign, spacing: f64) -> FlagellaConfig {
    FlagellaConfig {
        helix_radius: design.helix_radius,
        pitch: design.pitch,
        axial_length: design.axial_length,
        filament_radius: design.filament_radius,
        handedness: design.handedness,
        spacing,
        shaft_length: design.shaft_length,
        phase: [0.0, 0.0],
    }
}

/// The pair's shared design and axis spacing in a grid point's configuration.
pub fn pair_of(config: &RunConfig) -> Result<(FlagellumDesign, f64)> {
    let pair = config.flagella.as_ref().ok_or_else(|| {
        FlagellaError::invalid("flagella", "absent", "the figure grids vary the [flagella] pair")
    })?;
    Ok((pair.design(), pair.spacing))
}

/// The constant counter-rotation `(omega, -omega)` of a grid point's configuration (rad/s;
/// without `[spin]`, the default's).
pub fn counter_rate_of(config: &RunConfig) -> Result<f64> {
    match config.with_explicit_flagella().spin.and_then(|s| s.omega) {
        Some([w1, w2]) if w1 == -w2 => Ok(w1),
        other => Err(FlagellaError::invalid(
            "spin.omega",
            format!("{other:?}"),
            "the figure grids run a constant counter-rotation (omega, -omega)",
        )),
    }
}

/// `n` equally spaced values from `a` to `b` (both included).
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![a];
    }
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// `n` log-spaced values from `a` to `b`.
pub fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    linspace(a.ln(), b.ln(), n).into_iter().map(f64::exp).collect()
}

/// Slope through the origin and its `R^2` (about zero, as for a fit without intercept).
pub fn fit_through_origin(x: &[f64], y: &[f64]) -> (f64, f64) {
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| a * b).sum();
    let sxx: f64 = x.iter().map(|a| a * a).sum();
    let k = sxy / sxx;
    let ss_res: f64 = x.iter().zip(y).map(|(a, b)| (b - k * a).powi(2)).sum();
    let ss_tot: f64 = y.iter().map(|b| b * b).sum();
    (k, 1.0 - ss_res / ss_tot)
}

/// Radians to degrees.
pub fn deg(v: f64) -> f64 {
    v.to_degrees()
}

/// Whether `v` strictly increases.
pub fn increasing(v: &[f64]) -> bool {
    v.windows(2).all(|p| p[1] > p[0])
}

/// Whether `v` strictly decreases.
pub fn decreasing(v: &[f64]) -> bool {
    v.windows(2).all(|p| p[1] < p[0])
}

/// `y` at `x` by linear interpolation between the points `(xs[i], ys[i])` (`xs` ascending);
/// NaN outside `xs`.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len().min(ys.len());
    (1..n)
        .find(|&i| x >= xs[i - 1] && x <= xs[i])
        .map_or(f64::NAN, |i| {
            let t = if xs[i] > xs[i - 1] {
                (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            } else {
                0.0
            };
            ys[i - 1] + t * (ys[i] - ys[i - 1])
        })
}

/// `v[i]`, NaN when out of range (the producers never return empty series; a check on bad
/// data reads NaN instead of panicking).
pub fn at(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(f64::NAN)
}

/// The last entry of `v`, NaN if empty.
pub fn last(v: &[f64]) -> f64 {
    v.last().copied().unwrap_or(f64::NAN)
}
