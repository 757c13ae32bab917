//! Assembly of the dense matrix of a scene: filaments (RSS segments), rigid body surfaces
//! (regularized Stokeslet cells) and, optionally, the image system of a plane wall.
//!
//! Unknowns: the force densities at the filament nodes (N/m, filament-major as in
//! [`crate::hydro::rss`]), then for every force cell `j` of every body `g_j = F_j /
//! sqrt(A_j)` (N/m: the cell force `F_j` over the square root of its area, so that body
//! columns have the size of filament columns). Rows: the velocities at the filament nodes,
//! then at the cells' collocation points. `8 pi mu U = A [f; g]` with
//!
//! * filament columns: the closed-form segment blocks `A1, A2` (`kernel`), plus, with a wall,
//!   the image kernel integrated along each segment against the hat functions by
//!   Gauss-Legendre quadrature on `p` sub-intervals of 6 points, `p = ceil(4 L / D)` with
//!   `D` the distance from the target to the mirrored segment (so every sub-interval is
//!   shorter than `D / 4`: a Bernstein-ellipse error below `16^-12 ~ 4e-15` relative; the
//!   test compares with a rule 500 times finer);
//! * body columns: `sum_q (w_q / sqrt(A_j)) [S(x - X_q) + W(x, X_q)]` over the quadrature
//!   points `q` of cell `j` ([`crate::geometry::surface`]).
//!
//! Every column is computed by one thread from the same terms in the same order, so the
//! matrix is bit-identical on any number of threads.

use super::Scene;
use crate::hydro::kernel::batch::{self, BlockEntries, Targets};
use crate::hydro::kernel::GAUSS_6;
use crate::hydro::wall::{stokeslet, Wall};
use crate::hydro::{columns, rss};
use crate::{Mat3, Vec3};
use faer::Mat;
use rayon::prelude::*;

/// Where each column of the scene matrix comes from.
#[derive(Debug, Clone, Copy)]
enum Column {
    /// Node `k` of filament `f`.
    Node { filament: usize, node: usize },
    /// Force cell `cell` of body `body`.
    Cell { body: usize, cell: usize },
}

/// The targets of the scene: filament nodes, then collocation points.
pub fn targets(scene: &Scene) -> Vec<Vec3> {
    let mut points: Vec<Vec3> = scene
        .filaments
        .iter()
        .flat_map(|f| f.nodes.iter().copied())
        .collect();
    for s in &scene.surfaces {
        points.extend(s.surface.cells.iter().map(|c| c.collocation));
    }
    points
}

/// Assembles the scene matrix (without the factor `8 pi mu`).
pub fn assemble(scene: &Scene) -> Mat<f64> {
    let filament_nodes: usize = scene.filaments.iter().map(|f| f.node_count()).sum();
    let points = targets(scene);
    let n = points.len();
    let rows = 3 * n;
    let mut columns = Vec::with_capacity(n);
    for (fi, f) in scene.filaments.iter().enumerate() {
        columns.extend((0..f.node_count()).map(|node| Column::Node { filament: fi, node }));
    }
    for (bi, s) in scene.surfaces.iter().enumerate() {
        columns.extend((0..s.surface.cells.len()).map(|cell| Column::Cell { body: bi, cell }));
    }
    // Filament-on-filament: the existing (parallel, deterministic) assembly.
    let free = rss::assemble(&scene.filaments, &scene.epsilon);
    let body_targets = Targets::new(&points[filament_nodes..]);
    let mut data = vec![0.0; rows * rows];
    data.par_chunks_mut(3 * rows)
        .zip(columns.par_iter())
        .enumerate()
        .for_each(|(index, (block, column))| match *column {
            Column::Node { filament, node } => {
                for j in 0..3 {
                    let col = &mut block[j * rows..(j + 1) * rows];
                    let global = 3 * index + j;
                    for (i, value) in col[..3 * filament_nodes].iter_mut().enumerate() {
                        *value = free[(i, global)];
                    }
                }
                filament_column_on_bodies(scene, filament, node, &body_targets, filament_nodes, rows, block);
                if let Some(wall) = &scene.wall {
                    filament_column_images(scene, wall, filament, node, &points, rows, block);
                }
            }
            Column::Cell { body, cell } => body_column(scene, body, cell, &points, rows, block),
        });
    Mat::from_fn(rows, rows, |i, j| data[j * rows + i])
}

/// The free-space segment blocks of the segments adjacent to a filament node at the body
/// collocation points.
fn filament_column_on_bodies(
    scene: &Scene,
    filament: usize,
    node: usize,
    body_targets: &Targets,
    filament_nodes: usize,
    rows: usize,
    block: &mut [f64],
) {
    if body_targets.is_empty() {
        return;
    }
    let f = &scene.filaments[filament];
    let mut entries = BlockEntries::default();
    // Segment `node` (this node first: A1) and segment `node - 1` (this node second: A2).
    let mut add = |k: usize, second: bool| {
        batch::segment_blocks(
            body_targets,
            &f.nodes[k],
            &f.nodes[k + 1],
            scene.epsilon[filament][k],
            &mut entries,
        );
        let blocks = if second { &entries.a2 } else { &entries.a1 };
        for j in 0..3 {
            let col = &mut block[j * rows + 3 * filament_nodes..(j + 1) * rows];
            columns::add_block_column(col, j, blocks);
        }
    };
    if node < f.segment_count() {
        add(node, false);
    }
    if node > 0 {
        add(node - 1, true);
    }
}

/// Gauss points `(s, weight)` on `[0, 1]` for the image of a segment of length `length`
/// seen from a target at distance `distance` from the mirrored segment.
pub fn image_rule(length: f64, distance: f64) -> impl Iterator<Item = (f64, f64)> {
    let pieces = ((4.0 * length / distance.max(1e-300)).ceil() as usize).clamp(1, 256);
    let h = 1.0 / pieces as f64;
    (0..pieces).flat_map(move |p| GAUSS_6.iter().map(move |&(s, w)| ((p as f64 + s) * h, w * h)))
}

/// The wall image of a segment from `start` to `end` at `target`: the blocks multiplying the
/// force densities at the first and second node (hat functions).
pub fn segment_image(wall: &Wall, target: &Vec3, start: &Vec3, end: &Vec3, epsilon: f64) -> (Mat3, Mat3) {
    let length = (end - start).norm();
    let (a, b) = (wall.mirror(start), wall.mirror(end));
    let t = ((target - a).dot(&(b - a)) / (b - a).norm_squared().max(1e-300)).clamp(0.0, 1.0);
    let distance = (target - (a + t * (b - a))).norm();
    let (mut a1, mut a2) = (Mat3::zeros(), Mat3::zeros());
    for (s, w) in image_rule(length, distance) {
        let y = start + s * (end - start);
        let k = wall.image_kernel(target, &y, epsilon) * (w * length);
        a1 += k * (1.0 - s);
        a2 += k * s;
    }
    (a1, a2)
}

/// The wall images of the segments adjacent to a filament node at every target.
fn filament_column_images(
    scene: &Scene,
    wall: &Wall,
    filament: usize,
    node: usize,
    points: &[Vec3],
    rows: usize,
    block: &mut [f64],
) {
    let f = &scene.filaments[filament];
    for (m, target) in points.iter().enumerate() {
        // The node starts segment `node` (its A1 block) and ends segment `node - 1` (A2).
        let touching = [
            (node < f.segment_count()).then_some((node, false)),
            (node > 0).then(|| (node - 1, true)),
        ];
        let mut total = Mat3::zeros();
        for (k, node_ends_segment) in touching.into_iter().flatten() {
            let (a1, a2) = segment_image(
                wall,
                target,
                &f.nodes[k],
                &f.nodes[k + 1],
                scene.epsilon[filament][k],
            );
            total += if node_ends_segment { a2 } else { a1 };
        }
        add_point_block(block, rows, m, &total);
    }
}

/// The column block of force cell `cell` of body `body` at every target.
fn body_column(scene: &Scene, body: usize, cell: usize, points: &[Vec3], rows: usize, block: &mut [f64]) {
    let surface = &scene.surfaces[body];
    let scale = 1.0 / surface.surface.cells[cell].area.sqrt();
    let epsilon = scene.body_epsilon[body];
    for (m, target) in points.iter().enumerate() {
        let mut total = Mat3::zeros();
        for q in surface.rule(cell, target) {
            let mut k = stokeslet(&(target - q.point), epsilon);
            if let Some(wall) = &scene.wall {
                k += wall.image_kernel(target, &q.point, epsilon);
            }
            total += k * (q.weight * scale);
        }
        add_point_block(block, rows, m, &total);
    }
}

/// Adds the 3x3 block `k` at target `m` into a three-column block.
#[inline]
fn add_point_block(block: &mut [f64], rows: usize, m: usize, k: &Mat3) {
    for j in 0..3 {
        for i in 0..3 {
            block[j * rows + 3 * m + i] += k[(i, j)];
        }
    }
}
