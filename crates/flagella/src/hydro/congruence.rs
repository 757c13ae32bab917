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
    let fit = |q: &Mat3| {
        a.iter().zip(b).all(|(x, y)| {
            (q * (x - ca) + cb - y).norm() <= CONGRUENCE_TOLERANCE * size.max(f64::MIN_POSITIVE)
        })
    };
    // A translated copy first: exact, where the SVD below can miss it when two singular
    // values of the covariance nearly coincide (two parallel helices side by side), its
    // singular vectors then being fixed only to rounding over the gap.
    let identity = Mat3::identity();
    if fit(&identity) {
        return Some(identity);
    }
    let mut covariance = Mat3::zeros();
    for (x, y) in a.iter().zip(b) {
        covariance += (y - cb) * (x - ca).transpose();
    }
    let svd = covariance.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let sign = (u * v_t).determinant().signum();
    let q = u * Mat3::from_diagonal(&Vec3::new(1.0, 1.0, sign)) * v_t;
    fit(&q).then_some(q)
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

/// Classes of congruent ordered pairs of filaments (see [`pair_classes`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PairClasses {
    /// The representative pair `(i, j)` of each class, in order of first appearance.
    pub representatives: Vec<(usize, usize)>,
    /// Every ordered pair `(i, j)`, row by row (index `i n + j`): its class and the rotation
    /// `Q` from the class representative's pair (`None` for the representative itself).
    pub of_pair: Vec<(usize, Option<Mat3>)>,
}

/// Classes of congruent ordered pairs `(i, j)` of `filaments`, the self pairs `(i, i)`
/// included: `(i, j)` and `(i', j')` share a class when one rigid motion `x -> Q x + t`
/// moves the nodes of `i` onto those of `i'` and the nodes of `j` onto those of `j'`, node
/// by node, with the same regularizations. Their blocks then satisfy
/// `A_i'j' = Q_blk A_ij Q_blk^T` (module documentation). Identical flagella side by side
/// share one block per relative position: the 380 cross pairs of 20 translated copies on a
/// 4 x 5 grid fall into 62 classes.
///
/// A candidate class is one whose filaments are of the same own classes ([`classes`]) and
/// whose distances between the first, middle and last nodes of the two filaments agree
/// (cheap, and unchanged by any rigid motion); it is confirmed by [`congruent_nodes`] on the
/// two filaments' nodes together (exact to [`CONGRUENCE_TOLERANCE`]). The search compares
/// every pair with the classes found so far.
pub fn pair_classes(filaments: &[Filament], epsilon: &[Vec<f64>]) -> PairClasses {
    let n = filaments.len();
    let own = classes(filaments, epsilon);
    let size = filaments
        .iter()
        .map(|f| {
            let c = f.nodes.iter().sum::<Vec3>() / f.node_count().max(1) as f64;
            f.nodes.iter().map(|x| (x - c).norm()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    // Distances between the first, middle and last nodes of the two filaments: unchanged by
    // a rigid motion, so equal for congruent pairs.
    let signature = |i: usize, j: usize| {
        let marks = |f: &Filament| {
            let last = f.node_count().saturating_sub(1);
            [0, last / 2, last].map(|k| f.nodes.get(k).copied().unwrap_or_else(Vec3::zeros))
        };
        let (a, b) = (marks(&filaments[i]), marks(&filaments[j]));
        let mut out = [0.0; 9];
        for (p, x) in a.iter().enumerate() {
            for (q, y) in b.iter().enumerate() {
                out[3 * p + q] = (x - y).norm();
            }
        }
        out
    };
    let joined = |i: usize, j: usize| {
        let nodes: Vec<Vec3> = filaments[i]
            .nodes
            .iter()
            .chain(&filaments[j].nodes)
            .copied()
            .collect();
        let eps: Vec<f64> = epsilon[i].iter().chain(&epsilon[j]).copied().collect();
        (nodes, eps)
    };
    // Prefilter: well above rounding, well below any real difference of position.
    let near = 1e-9 * size;
    let mut representatives: Vec<(usize, usize)> = Vec::new();
    let mut keys: Vec<(usize, usize, [f64; 9])> = Vec::new();
    let mut of_pair = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let marks = signature(i, j);
            let candidates = keys.iter().enumerate().filter(|(_, key)| {
                key.0 == own[i].0
                    && key.1 == own[j].0
                    && key.2.iter().zip(&marks).all(|(a, b)| (a - b).abs() <= near)
            });
            let mut found = None;
            let mut this_pair = None;
            for (c, _) in candidates {
                let (i0, j0) = representatives[c];
                let (a, eps_a) = joined(i0, j0);
                let (b, eps_b) = this_pair.get_or_insert_with(|| joined(i, j));
                if let Some(q) = congruent_nodes(&a, &eps_a, b, eps_b) {
                    // A translation needs no rotation.
                    found = Some((c, (q != Mat3::identity()).then_some(q)));
                    break;
                }
            }
            of_pair.push(found.unwrap_or_else(|| {
                representatives.push((i, j));
                keys.push((own[i].0, own[j].0, marks));
                (representatives.len() - 1, None)
            }));
        }
    }
    PairClasses {
        representatives,
        of_pair,
    }
}
