//! Congruent filaments: node sets related by a rigid motion share one self block.
//!
//! When the nodes of filament `j` are those of filament `i` moved rigidly,
//! `x_j,k = Q x_i,k + t` for every node `k` (`Q` a proper rotation), with the same
//! regularization segment by segment, the regularized Stokeslet is translation invariant
//! and covariant, `S(Q r) = Q S(r) Q^T`, so the self blocks satisfy
//! `A_jj = Q_blk A_ii Q_blk^T` with `Q_blk = I (x) Q` acting node by node (exactly, up to
//! rounding). One assembly and one LU factorisation of `A_ii` then serve both:
//! `A_jj^-1 b = Q_blk A_ii^-1 Q_blk^T b`. Robots are built from identical flagella, so this
//! is the common case.
//!
//! The rotation is the least-squares fit of the centred node sets (Kabsch 1976: the SVD of
//! their cross-covariance, its sign fixed to a proper rotation), accepted only when it maps
//! every node to within [`CONGRUENCE_TOLERANCE`] of the filament's size.

use crate::geometry::Filament;
use crate::{Mat3, Vec3};
use faer::MatMut;

/// Largest distance between a moved node and its image, relative to the filament's size
/// (its largest distance from its centroid), for two filaments to count as congruent.
pub const CONGRUENCE_TOLERANCE: f64 = 1e-12;

/// The rotation `Q` with `b_k = Q a_k + t` for the nodes of `a` and `b` (and equal
/// regularizations `eps_a`, `eps_b`), or `None` when they are not congruent.
pub fn congruence(a: &Filament, eps_a: &[f64], b: &Filament, eps_b: &[f64]) -> Option<Mat3> {
    congruent_nodes(&a.nodes, eps_a, &b.nodes, eps_b)
}

/// [`congruence`] of two node sets `a`, `b` with the regularizations `eps_a`, `eps_b` of
/// their segments (or of any other per-node or per-segment data that must agree).
pub fn congruent_nodes(a: &[Vec3], eps_a: &[f64], b: &[Vec3], eps_b: &[f64]) -> Option<Mat3> {
    let n = a.len();
    if n != b.len() || n == 0 || eps_a.len() != eps_b.len() {
        return None;
    }
    let same_eps = eps_a
        .iter()
        .zip(eps_b)
        .all(|(x, y)| (x - y).abs() <= CONGRUENCE_TOLERANCE * x.abs().max(y.abs()));
    if !same_eps {
        return None;
    }
    let centroid = |nodes: &[Vec3]| nodes.iter().sum::<Vec3>() / n as f64;
    let (ca, cb) = (centroid(a), centroid(b));
    let size = a.iter().map(|x| (x - ca).norm()).fold(0.0, f64::max);
    let mut covariance = Mat3::zeros();
    for (x, y) in a.iter().zip(b) {
        covariance += (y - cb) * (x - ca).transpose();
    }
    let svd = covariance.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let sign = (u * v_t).determinant().signum();
    let q = u * Mat3::from_diagonal(&Vec3::new(1.0, 1.0, sign)) * v_t;
    let fits = a
        .iter()
        .zip(b)
        .all(|(x, y)| (q * (x - ca) + cb - y).norm() <= CONGRUENCE_TOLERANCE * size.max(f64::MIN_POSITIVE));
    fits.then_some(q)
}

/// For every filament, the first filament congruent to it (possibly itself) and the
/// rotation from that one to it (`None`: the identity, the filament is its own class).
pub fn classes(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Vec<(usize, Option<Mat3>)> {
    let mut out: Vec<(usize, Option<Mat3>)> = Vec::with_capacity(filaments.len());
    for (j, f) in filaments.iter().enumerate() {
        let found = (0..j)
            .filter(|&i| out[i].0 == i)
            .find_map(|i| congruence(&filaments[i], &epsilon[i], f, &epsilon[j]).map(|q| (i, Some(q))));
        out.push(found.unwrap_or((j, None)));
    }
    out
}

/// Multiplies every node's 3-vector (rows `3i..3i+3` of every column) by `r`: the action of
/// `I (x) r`.
pub fn rotate_nodes(mut m: MatMut<'_, f64>, r: &Mat3) {
    for col in 0..m.ncols() {
        for node in 0..m.nrows() / 3 {
            let v = Vec3::new(m[(3 * node, col)], m[(3 * node + 1, col)], m[(3 * node + 2, col)]);
            let w = r * v;
            for c in 0..3 {
                m[(3 * node + c, col)] = w[c];
            }
        }
    }
}
