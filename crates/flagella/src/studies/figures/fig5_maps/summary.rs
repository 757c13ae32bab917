//! The key numbers of a map (`figures.json`, the inputs of its checks and report section):
//! its extremes and where they lie, the fraction of adjacent grid pairs along each axis where
//! `|value|` increases, the value nearest the robot, the optimum `R/lambda` on the left edge;
//! for the torque map, the alternation along its smallest-`R/lambda` row and the change of the
//! convergence re-evaluation.

use super::{Fig5Maps, MapKind, ROBOT_RATIOS};
use crate::studies::figures::at;
use serde::Serialize;

/// Key numbers of one map (`figures.json`), also the inputs of its checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapSummary {
    /// `[n, n]`.
    pub grid_points: [usize; 2],
    /// Largest `|value|`.
    pub max_abs: f64,
    /// Its `lambda/l`.
    pub max_at_lambda_over_l: f64,
    /// Its `R/lambda`.
    pub max_at_r_over_lambda: f64,
    /// Smallest `|value|`.
    pub min_abs: f64,
    /// Fraction of adjacent pairs along `lambda/l` where `|value|` increases.
    pub increasing_fraction_lambda_over_l: f64,
    /// The same along `R/lambda`.
    pub increasing_fraction_r_over_lambda: f64,
    /// The signed value at the grid point nearest the robot (in log space).
    pub robot_value: f64,
    /// Most nodes of one flagellum.
    pub max_nodes_per_flagellum: usize,
    /// The `R/lambda` of the largest `|value|` on the left edge (smallest `lambda/l`).
    pub optimum_r_over_lambda_left_edge: f64,
    /// Grid indices `(ix, iy)` of the maximum.
    #[serde(skip)]
    pub max_at: (usize, usize),
    /// Grid indices `(ix, iy)` of the minimum.
    #[serde(skip)]
    pub min_at: (usize, usize),
    /// Grid indices `(ix, iy)` nearest the robot.
    #[serde(skip)]
    pub robot_at: (usize, usize),
}

/// Fraction of adjacent pairs along each axis where `|v|` increases with the coordinate.
pub fn increasing_fraction(values: &[Vec<f64>]) -> (f64, f64) {
    let (mut up_x, mut n_x, mut up_y, mut n_y) = (0, 0, 0, 0);
    for iy in 0..values.len() {
        for ix in 0..values[iy].len() {
            if ix + 1 < values[iy].len() {
                n_x += 1;
                if values[iy][ix + 1].abs() > values[iy][ix].abs() {
                    up_x += 1;
                }
            }
            if iy + 1 < values.len() && ix < values[iy + 1].len() {
                n_y += 1;
                if values[iy + 1][ix].abs() > values[iy][ix].abs() {
                    up_y += 1;
                }
            }
        }
    }
    (up_x as f64 / n_x.max(1) as f64, up_y as f64 / n_y.max(1) as f64)
}

/// The index of the value of `axis` nearest `v` in log space (0 if empty).
fn nearest(v: f64, axis: &[f64]) -> usize {
    (0..axis.len())
        .min_by(|a, b| {
            (axis[*a].ln() - v.ln())
                .abs()
                .total_cmp(&(axis[*b].ln() - v.ln()).abs())
        })
        .unwrap_or(0)
}

impl Fig5Maps {
    /// Extremes, trends and the robot's value of one map.
    pub fn summary(&self, kind: MapKind) -> MapSummary {
        let abs = self.magnitudes(kind);
        let mut best = (0.0, 0, 0);
        let mut worst = (f64::INFINITY, 0, 0);
        for (iy, row) in abs.iter().enumerate() {
            for (ix, v) in row.iter().enumerate() {
                if *v > best.0 {
                    best = (*v, iy, ix);
                }
                if *v < worst.0 {
                    worst = (*v, iy, ix);
                }
            }
        }
        let (up_x, up_y) = increasing_fraction(self.values(kind));
        let robot = (
            nearest(ROBOT_RATIOS.0, &self.lambda_over_l),
            nearest(ROBOT_RATIOS.1, &self.r_over_lambda),
        );
        // The maximum over R/lambda on the left edge (smallest lambda/l).
        let left_best = (0..abs.len())
            .max_by(|a, b| {
                let v = |iy: usize| abs[iy].first().copied().unwrap_or(f64::NAN);
                v(*a).total_cmp(&v(*b))
            })
            .unwrap_or(0);
        let y = |iy: usize| at(&self.r_over_lambda, iy);
        MapSummary {
            grid_points: [self.grid.points, self.grid.points],
            max_abs: best.0,
            max_at_lambda_over_l: at(&self.lambda_over_l, best.2),
            max_at_r_over_lambda: y(best.1),
            min_abs: worst.0,
            increasing_fraction_lambda_over_l: up_x,
            increasing_fraction_r_over_lambda: up_y,
            robot_value: self.value(kind, robot.0, robot.1),
            max_nodes_per_flagellum: self.nodes.iter().flatten().copied().max().unwrap_or(0),
            optimum_r_over_lambda_left_edge: y(left_best),
            max_at: (best.2, best.1),
            min_at: (worst.2, worst.1),
            robot_at: robot,
        }
    }

    /// On the smallest-`R/lambda` row of the torque map: the interior cells that are local
    /// extrema of `T_bar` along `lambda/l` (alternation from cell to cell), and the interior
    /// cells.
    pub fn bottom_row_alternation(&self) -> (usize, usize) {
        let row = self.values(MapKind::Torque).first().cloned().unwrap_or_default();
        let interior = row.len().saturating_sub(2);
        let extrema = row
            .windows(3)
            .filter(|w| (w[1] - w[0]) * (w[2] - w[1]) < 0.0)
            .count();
        (extrema, interior)
    }

    /// The convergence re-evaluation: the largest change of `T_bar` relative to its value and
    /// relative to the oscillation amplitude, and the cell of the former; `None` without it.
    pub fn convergence_change(&self) -> Option<(f64, f64, usize)> {
        let c = self.convergence.as_ref()?;
        let amplitude = self.torque_amplitude_bar.as_ref()?.first()?;
        let mut worst: Option<(f64, f64, usize)> = None;
        for (ix, refined) in c.columns.iter().zip(&c.torque_bar) {
            let coarse = self.value(MapKind::Torque, *ix, 0);
            let change = (coarse - refined).abs();
            let rel = change / refined.abs();
            let over_amplitude = change / amplitude.get(*ix).copied().unwrap_or(f64::NAN);
            worst = Some(match worst {
                Some((r, a, i)) if r >= rel => (r, a.max(over_amplitude), i),
                Some((_, a, _)) => (rel, a.max(over_amplitude), *ix),
                None => (rel, over_amplitude, *ix),
            });
        }
        worst
    }
}
