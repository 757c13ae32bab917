//! Assembly of the Regularized Stokeslet Segments system (MODEL.md section 2).
//!
//! Over the nodes of all filaments (filament-major, three components per node) the
//! velocities and force densities satisfy `8 pi mu U = A F` with
//! `8 pi mu u(x_m) = sum_k (A1^k(x_m) f_k + A2^k(x_m) f_{k+1})`, the sum running over every
//! segment of every filament: the interaction between filaments is exact, not approximated.
//! `A` is dense and not symmetric.

use super::kernel::segment_kernel;
use crate::geometry::Filament;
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
