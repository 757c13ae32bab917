//! Assembly of the Regularized Stokeslet Segments system (docs/model.md section 2).
//!
//! Over the nodes of all filaments (filament-major, three components per node) the
//! velocities and force densities satisfy `8 pi mu U = A F` with
//! `8 pi mu u(x_m) = sum_k (A1^k(x_m) f_k + A2^k(x_m) f_{k+1})`, the sum running over every
//! segment of every filament: the interaction between filaments is exact, not approximated.
//! `A` is dense and not symmetric.

use super::kernel::segment_kernel;
use crate::geometry::Filament;
use crate::Vec3;
use faer::Mat;

/// Global index of the first node of each filament, plus the total node count at the end.
pub fn node_offsets(filaments: &[Filament]) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(filaments.len() + 1);
    let mut total = 0;
    for f in filaments {
        offsets.push(total);
        total += f.node_count();
    }
    offsets.push(total);
    offsets
}

/// Assembles the block of `A` mapping the nodal force densities of `source` to the
/// velocities at `targets` (`3 targets x 3 source nodes`), `epsilon[k]` the regularization
/// of segment `k` of `source`.
pub fn assemble_block(targets: &[Vec3], source: &Filament, epsilon: &[f64]) -> Mat<f64> {
    let mut data = Vec::new();
    let (rows, cols) = assemble_block_into(&mut data, targets, source, epsilon);
    Mat::from_fn(rows, cols, |i, j| data[j * rows + i])
}

/// [`assemble_block`] into a reusable column-major buffer (resized and zeroed; the hot loop
/// of long filaments writes with plain index arithmetic). Returns `(rows, cols)`; view the
/// result with `faer::MatRef::from_column_major_slice(data, rows, cols)`.
pub fn assemble_block_into(
    data: &mut Vec<f64>,
    targets: &[Vec3],
    source: &Filament,
    epsilon: &[f64],
) -> (usize, usize) {
    let rows = 3 * targets.len();
    let cols = 3 * source.node_count();
    data.clear();
    data.resize(rows * cols, 0.0);
    for k in 0..source.segment_count() {
        let start = source.nodes[k];
        let end = source.nodes[k + 1];
        for (m, target) in targets.iter().enumerate() {
            let blocks = segment_kernel(target, &start, &end, epsilon[k]);
            for j in 0..3 {
                let first = (3 * k + j) * rows + 3 * m;
                let second = (3 * k + 3 + j) * rows + 3 * m;
                for i in 0..3 {
                    data[first + i] += blocks.a1[(i, j)];
                    data[second + i] += blocks.a2[(i, j)];
                }
            }
        }
    }
    (rows, cols)
}

/// Assembles `A` (without the factor `8 pi mu`) for all `filaments`, where
/// `epsilon[i][k]` is the regularization of segment `k` of filament `i`.
pub fn assemble(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Mat<f64> {
    let offsets = node_offsets(filaments);
    let n = *offsets.last().unwrap_or(&0);
    let targets: Vec<_> = filaments.iter().flat_map(|f| f.nodes.iter().copied()).collect();
    let mut a = Mat::<f64>::zeros(3 * n, 3 * n);
    for (fi, filament) in filaments.iter().enumerate() {
        for k in 0..filament.segment_count() {
            let start = filament.nodes[k];
            let end = filament.nodes[k + 1];
            let eps = epsilon[fi][k];
            let col_first = 3 * (offsets[fi] + k);
            let col_second = col_first + 3;
            for (m, target) in targets.iter().enumerate() {
                let blocks = segment_kernel(target, &start, &end, eps);
                for j in 0..3 {
                    for i in 0..3 {
                        a[(3 * m + i, col_first + j)] += blocks.a1[(i, j)];
                        a[(3 * m + i, col_second + j)] += blocks.a2[(i, j)];
                    }
                }
            }
        }
    }
    a
}
