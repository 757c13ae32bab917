//! Fig. 5a, b: the design-space maps over the normalised pitch `lambda/l` and radius
//! `R/lambda` at `R = 6.4 mm`.
//!
//! The paper: "We find that the two quantities increases as the normalized pitch and radius
//! increase. The highest value locate at the left-bottom region, indicating the maximum
//! torque and thrust. However, the region represents an elongated flagellum concerning the
//! radius, i.e., L = 1600 R".
//!
//! At every grid point the flagellum is `lambda = R / (R/lambda)`, `l = lambda / (lambda/l)`
//! (no shaft: the design-space flagellum is the helix alone). (a) `F_bar = F_z / (mu omega R
//! L)` of one isolated flagellum spinning about its axis; (b) `T_bar = <T_y> / (mu omega R^2
//! L)` of the counter-rotating pair at `d = 3R`, period-averaged about the attachment midpoint,
//! with its normalised half peak-to-peak oscillation. Both come from one factorisation of the
//! self block per point ([`crate::studies::design::design_point`], the fast pair solver of
//! [`crate::hydro::pair`], GMRES to [`MAP_TOLERANCE`]).
//!
//! The grid is a sweep plan with axes `R_over_lambda` (outer) and `lambda_over_l` (inner,
//! fastest) with the log-spaced values as explicit coordinates, so point `iy * n + ix` is
//! `(lambda/l)[ix], (R/lambda)[iy]`; the longest flagella start first (their cost is about
//! the contour length). A second, small grid re-evaluates the torque on the smallest-`R/lambda`
//! row, where `T_bar` is smallest, with twice the phase samples for the points up to
//! [`CONVERGENCE_MAX_L_OVER_R`] (the others cost as much as the whole map), to state how
//! converged the phase average is.

use super::{column, logspace, normalised_design, outputs, pair_of, pair_section};
use super::{thrust_scale, torque_scale, FigureContext, Grid, GridRunner};
use crate::geometry::Shape;
use crate::hydro::pair::{PairWorkspace, MAP_TOLERANCE};
use crate::io::table::{serialize_cell, serialize_count_cell};
use crate::studies::design;
use crate::studies::sweep::EvaluationOrder;
use crate::{Result, Vec3};
use serde::Serialize;
use std::f64::consts::PI;
use std::sync::{Mutex, PoisonError};

mod summary;

pub use summary::{increasing_fraction, MapSummary};

/// The five bacteria of the paper's Table II and the robot: (label, lambda/l, R/lambda).
pub fn table2_markers() -> Vec<(&'static str, f64, f64)> {
    vec![
        ("1 C. crescentus", 0.1667, 0.1205),
        ("2 E. coli", 0.3571, 0.0909),
        ("3 R. lupini", 0.2500, 0.1852),
        ("4 Salmonella", 0.2500, 0.0909),
        ("5 V. alginolyticus", 0.3243, 0.1167),
        ("robot", 0.33, 0.2),
    ]
}

/// The robot's `(lambda/l, R/lambda)` (the map value reported at the nearest grid point).
pub const ROBOT_RATIOS: (f64, f64) = (0.33, 0.2);

/// The largest `l/R` of the convergence re-evaluation (twice the phase samples).
pub const CONVERGENCE_MAX_L_OVER_R: f64 = 400.0;

/// Grid of the Fig. 5 maps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGrid {
    /// Helix radius (m), 6.4 mm.
    pub helix_radius: f64,
    /// `lambda/l` range (log-spaced).
    pub lambda_over_l: (f64, f64),
    /// `R/lambda` range (log-spaced).
    pub r_over_lambda: (f64, f64),
    /// Points per axis.
    pub points: usize,
    /// `d / R` of the torque map.
    pub spacing_over_radius: f64,
    /// Phase samples of the torque average.
    pub phase_samples: usize,
}

impl Default for MapGrid {
    fn default() -> Self {
        MapGrid {
            helix_radius: 6.4e-3,
            lambda_over_l: (0.025, 0.4),
            r_over_lambda: (0.025, 0.4),
            points: 16,
            spacing_over_radius: 3.0,
            phase_samples: 8,
        }
    }
}

/// The torque on the smallest-`R/lambda` row re-evaluated with more phase samples.
#[derive(Debug, Clone, PartialEq)]
pub struct MapConvergence {
    /// Phase samples of the re-evaluation.
    pub samples: usize,
    /// Grid column `ix` of each re-evaluated cell (row `iy = 0`).
    pub columns: Vec<usize>,
    /// `T_bar` with `samples` phase samples.
    pub torque_bar: Vec<f64>,
}

/// Fig. 5a, b: the maps, `values[iy][ix]` with `x = lambda/l`, `y = R/lambda`.
#[derive(Debug, Clone)]
pub struct Fig5Maps {
    /// The grid.
    pub grid: MapGrid,
    /// `lambda/l` (x).
    pub lambda_over_l: Vec<f64>,
    /// `R/lambda` (y).
    pub r_over_lambda: Vec<f64>,
    /// Signed `F_bar` of one isolated flagellum (`z_B` force on the body).
    pub thrust_bar: Vec<Vec<f64>>,
    /// Signed `T_bar` of the counter-rotating pair about the attachment midpoint.
    pub torque_bar: Option<Vec<Vec<f64>>>,
    /// Normalised half peak-to-peak torque oscillation.
    pub torque_amplitude_bar: Option<Vec<Vec<f64>>>,
    /// Phases solved per point of the torque map (the others follow by symmetry).
    pub pair_solves: Option<usize>,
    /// The phase-average convergence re-evaluation (with the torque map).
    pub convergence: Option<MapConvergence>,
    /// Nodes of one flagellum at each grid point.
    pub nodes: Vec<Vec<usize>>,
    /// Relative residual of every pair solve.
    pub tolerance: f64,
    /// Segment length (m).
    pub segment_length: f64,
}

/// The base configuration of the map grids: the pair of `R = grid.helix_radius` at
/// `d = (d/R) R` (pitch and length are set by the axes), the context's hydrodynamics.
fn map_base(ctx: &FigureContext, grid: &MapGrid) -> crate::config::RunConfig {
    let mut base = ctx.base_config();
    let first = normalised_design(grid.helix_radius, grid.lambda_over_l.0, grid.r_over_lambda.0, 0.0);
    base.flagella = Some(pair_section(&first, grid.spacing_over_radius * grid.helix_radius));
    base
}

/// Fig. 5a (always) and 5b (`torque`), on the sweep engine through `runner`.
pub fn fig5_maps(ctx: &FigureContext, grid: &MapGrid, torque: bool, runner: &GridRunner) -> Result<Fig5Maps> {
    let xs = logspace(grid.lambda_over_l.0, grid.lambda_over_l.1, grid.points);
    let ys = logspace(grid.r_over_lambda.0, grid.r_over_lambda.1, grid.points);
    // Largest points first, so the parallel schedule does not end on a long one.
    let cost: Vec<f64> = ys
        .iter()
        .flat_map(|y| {
            xs.iter().map(move |x| {
                normalised_design(grid.helix_radius, *x, *y, 0.0).axial_length
                    * (1.0 + (2.0 * PI * y).powi(2)).sqrt()
            })
        })
        .collect();
    // The pair's cross-block buffers, reused from cell to cell: one workspace per worker
    // at a time (taken for a cell, given back after it), all freed with the maps.
    let workspaces: Mutex<Vec<PairWorkspace>> = Mutex::new(Vec::new());
    let evaluate_torque = |config: &crate::config::RunConfig, samples: usize| {
        let (d, spacing) = pair_of(config)?;
        let take = || workspaces.lock().unwrap_or_else(PoisonError::into_inner).pop();
        let mut workspace = take().unwrap_or_default();
        // One factorisation serves the isolated thrust and the pair.
        let point = design::design_point_in(
            &d,
            spacing,
            &ctx.model,
            ctx.viscosity,
            ctx.segment_length,
            [1.0, -1.0],
            samples,
            &mut workspace,
        );
        workspaces
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(workspace);
        let point = point?;
        let s = torque_scale(&d, ctx.viscosity);
        Ok(outputs([
            ("F_bar", point.isolated_thrust / thrust_scale(&d, ctx.viscosity)),
            ("T_bar", point.pair.torque_y / s),
            ("T_amplitude_bar", point.pair.torque_amplitude / s),
            ("nodes", point.nodes as f64),
            ("solves", point.pair.solves as f64),
        ]))
    };
    let evaluate_thrust = |config: &crate::config::RunConfig, _: usize| {
        let (d, _) = pair_of(config)?;
        let f = design::isolated_thrust_coefficient(&d, &ctx.model, ctx.viscosity, ctx.segment_length)?;
        let nodes = Shape::Helix(d.helix(Vec3::zeros(), 0.0))
            .discretize(ctx.segment_length, "flagellum")?
            .node_count();
        Ok(outputs([
            ("F_bar", f / thrust_scale(&d, ctx.viscosity)),
            ("nodes", nodes as f64),
        ]))
    };
    let map = Grid {
        group: "fig5ab",
        name: if torque { "maps" } else { "thrust_map" },
        base: map_base(ctx, grid),
        phase_samples: grid.phase_samples,
        axes: vec![("R_over_lambda", ys.clone()), ("lambda_over_l", xs.clone())],
        order: EvaluationOrder::CostliestFirst(cost),
    };
    let results = if torque {
        map.run(runner, &evaluate_torque)?
    } else {
        map.run(runner, &evaluate_thrust)?
    };
    let n = grid.points;
    let square = |v: &[f64]| v.chunks(n.max(1)).map(<[f64]>::to_vec).collect::<Vec<_>>();
    let nodes = column(&results, "nodes")?;
    let mut out = Fig5Maps {
        grid: *grid,
        lambda_over_l: xs.clone(),
        r_over_lambda: ys.clone(),
        thrust_bar: square(&column(&results, "F_bar")?),
        torque_bar: None,
        torque_amplitude_bar: None,
        pair_solves: None,
        convergence: None,
        nodes: nodes
            .chunks(n.max(1))
            .map(|r| r.iter().map(|v| *v as usize).collect())
            .collect(),
        tolerance: MAP_TOLERANCE,
        segment_length: ctx.segment_length,
    };
    if torque {
        out.torque_bar = Some(square(&column(&results, "T_bar")?));
        out.torque_amplitude_bar = Some(square(&column(&results, "T_amplitude_bar")?));
        out.pair_solves = column(&results, "solves")?.first().map(|v| *v as usize);
        let y0 = ys.first().copied().unwrap_or(f64::NAN);
        let columns: Vec<usize> = (0..xs.len())
            .filter(|&ix| 1.0 / (xs[ix] * y0) <= CONVERGENCE_MAX_L_OVER_R)
            .collect();
        if !columns.is_empty() {
            let samples = 2 * grid.phase_samples;
            let check = Grid {
                group: "fig5ab",
                name: "convergence",
                base: map_base(ctx, grid),
                phase_samples: samples,
                axes: vec![
                    ("R_over_lambda", vec![y0]),
                    ("lambda_over_l", columns.iter().map(|&ix| xs[ix]).collect()),
                ],
                order: EvaluationOrder::Index,
            };
            out.convergence = Some(MapConvergence {
                samples,
                torque_bar: column(&check.run(runner, &evaluate_torque)?, "T_bar")?,
                columns,
            });
        }
    }
    Ok(out)
}

/// Which map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapKind {
    /// Fig. 5a, `F_bar`.
    Thrust,
    /// Fig. 5b, `T_bar`.
    Torque,
}

impl MapKind {
    /// The figure name.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Thrust => "fig5a_thrust_map",
            MapKind::Torque => "fig5b_torque_map",
        }
    }

    /// The symbol (`F_bar`, `T_bar`).
    pub fn symbol(self) -> &'static str {
        match self {
            MapKind::Thrust => "F_bar",
            MapKind::Torque => "T_bar",
        }
    }

    /// The panel letter.
    pub fn panel(self) -> &'static str {
        match self {
            MapKind::Thrust => "a",
            MapKind::Torque => "b",
        }
    }
}

/// One row of `fig5a_thrust_map.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig5aRow {
    /// `lambda/l`.
    #[serde(serialize_with = "serialize_cell")]
    pub lambda_over_l_dimensionless: f64,
    /// `R/lambda`.
    #[serde(serialize_with = "serialize_cell")]
    pub r_over_lambda_dimensionless: f64,
    /// `l/R = 1 / ((lambda/l)(R/lambda))`.
    #[serde(serialize_with = "serialize_cell")]
    pub l_over_r_dimensionless: f64,
    /// Signed `F_bar`.
    #[serde(serialize_with = "serialize_cell")]
    pub f_bar_signed_dimensionless: f64,
    /// `|F_bar|`.
    #[serde(serialize_with = "serialize_cell")]
    pub f_bar_abs_dimensionless: f64,
    /// Nodes of one flagellum.
    #[serde(serialize_with = "serialize_count_cell")]
    pub nodes_per_flagellum: usize,
}

/// One row of `fig5b_torque_map.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fig5bRow {
    /// `lambda/l`.
    #[serde(serialize_with = "serialize_cell")]
    pub lambda_over_l_dimensionless: f64,
    /// `R/lambda`.
    #[serde(serialize_with = "serialize_cell")]
    pub r_over_lambda_dimensionless: f64,
    /// `l/R`.
    #[serde(serialize_with = "serialize_cell")]
    pub l_over_r_dimensionless: f64,
    /// Signed `T_bar`.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_signed_dimensionless: f64,
    /// `|T_bar|`.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_abs_dimensionless: f64,
    /// Normalised half peak-to-peak oscillation of the torque.
    #[serde(serialize_with = "serialize_cell")]
    pub t_bar_oscillation_amplitude_dimensionless: f64,
    /// Nodes of one flagellum.
    #[serde(serialize_with = "serialize_count_cell")]
    pub nodes_per_flagellum: usize,
}

impl Fig5Maps {
    /// The signed values of one map (empty if not computed).
    pub fn values(&self, kind: MapKind) -> &[Vec<f64>] {
        match kind {
            MapKind::Thrust => &self.thrust_bar,
            MapKind::Torque => self.torque_bar.as_deref().unwrap_or(&[]),
        }
    }

    /// `values[iy][ix]`, NaN outside the map.
    pub fn value(&self, kind: MapKind, ix: usize, iy: usize) -> f64 {
        self.values(kind)
            .get(iy)
            .and_then(|r| r.get(ix))
            .copied()
            .unwrap_or(f64::NAN)
    }

    fn node_count(&self, ix: usize, iy: usize) -> usize {
        self.nodes.get(iy).and_then(|r| r.get(ix)).copied().unwrap_or(0)
    }

    /// Rows of `fig5a_thrust_map.csv` (row-major, `lambda/l` fastest).
    pub fn thrust_rows(&self) -> Vec<Fig5aRow> {
        self.cells()
            .map(|(ix, iy, x, y)| {
                let v = self.value(MapKind::Thrust, ix, iy);
                Fig5aRow {
                    lambda_over_l_dimensionless: x,
                    r_over_lambda_dimensionless: y,
                    l_over_r_dimensionless: 1.0 / (x * y),
                    f_bar_signed_dimensionless: v,
                    f_bar_abs_dimensionless: v.abs(),
                    nodes_per_flagellum: self.node_count(ix, iy),
                }
            })
            .collect()
    }

    /// Rows of `fig5b_torque_map.csv` (empty without the torque map).
    pub fn torque_rows(&self) -> Vec<Fig5bRow> {
        if self.torque_bar.is_none() {
            return Vec::new();
        }
        self.cells()
            .map(|(ix, iy, x, y)| {
                let v = self.value(MapKind::Torque, ix, iy);
                let a = self
                    .torque_amplitude_bar
                    .as_ref()
                    .and_then(|a| a.get(iy))
                    .and_then(|r| r.get(ix))
                    .copied()
                    .unwrap_or(f64::NAN);
                Fig5bRow {
                    lambda_over_l_dimensionless: x,
                    r_over_lambda_dimensionless: y,
                    l_over_r_dimensionless: 1.0 / (x * y),
                    t_bar_signed_dimensionless: v,
                    t_bar_abs_dimensionless: v.abs(),
                    t_bar_oscillation_amplitude_dimensionless: a,
                    nodes_per_flagellum: self.node_count(ix, iy),
                }
            })
            .collect()
    }

    /// `(ix, iy, lambda/l, R/lambda)` in row-major order.
    fn cells(&self) -> impl Iterator<Item = (usize, usize, f64, f64)> + '_ {
        self.r_over_lambda.iter().enumerate().flat_map(move |(iy, y)| {
            self.lambda_over_l
                .iter()
                .enumerate()
                .map(move |(ix, x)| (ix, iy, *x, *y))
        })
    }

    /// `|values|` of one map.
    pub fn magnitudes(&self, kind: MapKind) -> Vec<Vec<f64>> {
        self.values(kind)
            .iter()
            .map(|r| r.iter().map(|v| v.abs()).collect())
            .collect()
    }
}
