//! Building the linear solver of an RSS system: the dense LU, the iterative solver (filament
//! blocks, congruent filaments sharing one self block, factorised by congruent stretches as
//! restricted additive Schwarz preconditioner) and the fast solver (hierarchical
//! matrix, cluster block-Jacobi preconditioner), with their memory and condition checks
//! (`docs/hydrodynamics.md`, section 1.3a).

use super::{min_length_over_epsilon, KrylovForm, RssOptions, Solver};
use crate::error::SolveError;
use crate::geometry::Filament;
use crate::hydro::congruence;
use crate::hydro::coupling::{ExactlyPreconditioned, FilamentBlocks};
use crate::hydro::hmatrix::entries::RssEntries;
use crate::hydro::hmatrix::pairs::{self, PairHMatrix};
use crate::hydro::hmatrix::{dense_block, HMatrix, HMatrixPlan};
use crate::hydro::krylov::GmresOptions;
use crate::hydro::krylov::LinearOperator;
use crate::hydro::linear::LuFactor;
use crate::hydro::precondition::BlockJacobi;
use crate::hydro::rss;
use crate::hydro::solver::{self, HydroTiming, SolverKind};
use crate::hydro::stretch;
use crate::Result;
use faer::Par;
use std::time::Instant;
/// Assembles and factorises the dense matrix, estimating its condition when asked.
pub(super) fn dense_solver(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
    par: Par,
    timing: &mut HydroTiming,
) -> Result<Solver> {
    let a = timed_assembly(filaments, epsilon, timing);
    let start = Instant::now();
    let lu = LuFactor::new(a, par)?;
    let condition = if options.check_condition {
        Some(check_condition(
            lu.condition_estimate(),
            filaments,
            epsilon,
            options,
        )?)
    } else {
        None
    };
    timing.factor = solver::seconds_since(start);
    Ok(Solver::Dense { lu, condition })
}

/// Refuses an estimated condition number above `options.max_condition`.
fn check_condition(
    c: f64,
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
) -> Result<f64> {
    if c.is_nan() || c > options.max_condition {
        let ratio = min_length_over_epsilon(filaments, epsilon);
        return Err(SolveError::IllConditioned {
            condition: c,
            limit: options.max_condition,
            ratio,
            min_ratio: 0.5,
        }
        .into());
    }
    Ok(c)
}

/// Filaments longer than this many nodes are split into stretches of about this many nodes
/// for the block preconditioner (each block is factorised, `O(n^3)`).
pub const MAX_PRECONDITIONER_BLOCK_NODES: usize = 1024;

/// Nodes kept per stretch of the iterative path's preconditioner (restricted additive
/// Schwarz over overlapping stretches of a filament, `stretch`; filaments of at most this
/// many nodes keep one block). Measured on two helices of 512 nodes, segment length 0.18
/// epsilon (docs/benchmarks.md): 96, 128, 192 and 256 nodes took 15, 14, 14 and 13 GMRES
/// iterations at an overlap of 16 nodes, the factorisation growing like the cube: 128 is
/// the cheapest in total. Helices of 256 and 384 nodes also solve faster by stretches than
/// whole (11-12 iterations either way).
pub const STRETCH_NODES: usize = 128;

/// Overlap of the stretches on either side, in regularization lengths: the stretch blocks'
/// truncation error decays over a few `epsilon` (measured: 1.5, 2.9 and 5.9 epsilon took 24,
/// 14 and 12 iterations).
pub const STRETCH_OVERLAP_EPSILONS: f64 = 4.0;

/// Below this segment length over regularization the preconditioner keeps whole filaments
/// (split only beyond [`MAX_PRECONDITIONER_BLOCK_NODES`]): the system is then nearly
/// singular over the whole filament, and stretch blocks stall GMRES (measured: segment
/// length 0.18 epsilon 12 iterations, 0.12 epsilon 19-178, 0.09 epsilon no convergence in
/// 600).
pub const STRETCH_MIN_LENGTH_OVER_EPSILON: f64 = 0.15;

/// The preconditioner's stretches of a filament (regularizations `epsilon` by segment):
/// overlapping stretches of [`STRETCH_NODES`] nodes for resolved filaments, else the
/// whole filament (long ones by non-overlapping stretches of at most
/// [`MAX_PRECONDITIONER_BLOCK_NODES`]).
fn preconditioner_stretches(filament: &Filament, epsilon: &[f64]) -> Vec<stretch::Stretch> {
    let n = filament.node_count();
    let segments = 0..filament.segment_count();
    let shortest = segments
        .clone()
        .map(|k| filament.segment_length(k))
        .fold(f64::INFINITY, f64::min);
    let ratio = segments
        .map(|k| filament.segment_length(k) / epsilon[k])
        .fold(f64::INFINITY, f64::min);
    if ratio < STRETCH_MIN_LENGTH_OVER_EPSILON {
        return stretch::stretches(n, MAX_PRECONDITIONER_BLOCK_NODES, 0);
    }
    let widest = epsilon.iter().copied().fold(0.0, f64::max);
    let overlap = (STRETCH_OVERLAP_EPSILONS * widest / shortest).ceil() as usize;
    stretch::stretches(n, STRETCH_NODES, overlap)
}

/// The unknown ranges of the block preconditioner: one block per filament, long filaments
/// split into near-equal stretches of at most [`MAX_PRECONDITIONER_BLOCK_NODES`] nodes.
fn filament_blocks(filaments: &[Filament], offsets: &[usize]) -> Vec<std::ops::Range<usize>> {
    let mut ranges = Vec::new();
    for (fi, f) in filaments.iter().enumerate() {
        let n = f.node_count();
        let pieces = n.div_ceil(MAX_PRECONDITIONER_BLOCK_NODES).max(1);
        for p in 0..pieces {
            let (first, last) = (offsets[fi] + p * n / pieces, offsets[fi] + (p + 1) * n / pieces);
            if last > first {
                ranges.push(3 * first..3 * last);
            }
        }
    }
    ranges
}

/// The matrix by filament blocks as an operator (self blocks shared by congruent filaments,
/// cross blocks of separated filaments compressed to the tolerance, `coupling`),
/// preconditioned by restricted additive Schwarz over stretches of the filaments
/// ([`preconditioner_stretches`]), the stretch blocks taken from the assembled self blocks
/// and factorised once per class of congruent stretches.
pub(super) fn iterative_solver(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    offsets: &[usize],
    options: &RssOptions,
    par: Par,
    timing: &mut HydroTiming,
) -> Result<Solver> {
    let start = Instant::now();
    let classes = congruence::classes(filaments, epsilon);
    let mut operator = FilamentBlocks::new(filaments, epsilon, classes.clone(), options.tolerance);
    timing.assemble = solver::seconds_since(start);
    let start = Instant::now();
    let stretches: Vec<Vec<stretch::Stretch>> = filaments
        .iter()
        .zip(epsilon)
        .map(|(f, e)| preconditioner_stretches(f, e))
        .collect();
    let whole = stretches.iter().zip(filaments).all(|(pieces, f)| {
        let all = 0..f.node_count();
        matches!(pieces.as_slice(), [s] if s.block == all && s.kept == all)
    });
    if whole {
        // Every block a whole filament: the preconditioner is the exact block diagonal `D`,
        // its factors the self blocks themselves (factorised in place), and GMRES runs on
        // `I + C D^-1` (`coupling::ExactlyPreconditioned`).
        let mut self_blocks = operator.take_self_blocks();
        let mut distinct = Vec::new();
        let mut factor_of = vec![usize::MAX; filaments.len()];
        let mut uses = Vec::with_capacity(filaments.len());
        for (fi, &(representative, rotation)) in classes.iter().enumerate() {
            if representative == fi {
                let Some(block) = self_blocks[fi].take() else {
                    unreachable!("a class representative holds its self block");
                };
                factor_of[fi] = distinct.len();
                distinct.push(block);
            }
            uses.push((factor_of[representative], rotation));
        }
        let ranges = (0..filaments.len())
            .map(|fi| 3 * offsets[fi]..3 * offsets[fi + 1])
            .collect();
        let blocks = BlockJacobi::shared(ranges, distinct, uses, par)?;
        let condition = block_condition(&blocks, filaments, epsilon, options)?;
        timing.factor = solver::seconds_since(start);
        return Ok(Solver::Krylov {
            kind: SolverKind::Iterative,
            condition,
            form: KrylovForm::ExactBlocks(Box::new(ExactlyPreconditioned::new(operator, blocks))),
            options: gmres_options(options),
            compression: None,
        });
    }
    // Per class representative: the factor and rotation of each of its stretches; every
    // member's stretch `p` is its representative's stretch `p`, rotated.
    let mut ranges = Vec::new();
    let mut kept = Vec::new();
    let mut distinct = Vec::new();
    let mut own_uses: Vec<Vec<(usize, Option<crate::Mat3>)>> = vec![Vec::new(); filaments.len()];
    let mut uses = Vec::new();
    for (fi, &(representative, rotation)) in classes.iter().enumerate() {
        let pieces = &stretches[fi];
        if representative == fi {
            let Some(block) = operator.self_block(fi) else {
                unreachable!("a class representative holds its self block");
            };
            let found = stretch::stretch_classes(&filaments[fi], &epsilon[fi], pieces);
            let mut factor_of = vec![usize::MAX; pieces.len()];
            for (p, s) in pieces.iter().enumerate() {
                let (first, q) = found[p];
                let r = &s.block;
                if first == p {
                    factor_of[p] = distinct.len();
                    distinct.push(
                        block
                            .as_ref()
                            .submatrix(3 * r.start, 3 * r.start, 3 * r.len(), 3 * r.len())
                            .to_owned(),
                    );
                }
                own_uses[fi].push((factor_of[first], q));
            }
        }
        for (p, s) in pieces.iter().enumerate() {
            let (factor, q) = own_uses[representative][p];
            uses.push((factor, stretch::compose(rotation, q)));
            ranges.push(3 * (offsets[fi] + s.block.start)..3 * (offsets[fi] + s.block.end));
            kept.push(3 * (offsets[fi] + s.kept.start)..3 * (offsets[fi] + s.kept.end));
        }
    }
    let preconditioner = BlockJacobi::shared(ranges, distinct, uses, par)?.restricted_to(kept);
    let condition = block_condition(&preconditioner, filaments, epsilon, options)?;
    timing.factor = solver::seconds_since(start);
    Ok(Solver::Krylov {
        kind: SolverKind::Iterative,
        condition,
        form: KrylovForm::Preconditioned {
            operator: Box::new(operator),
            preconditioner,
        },
        options: gmres_options(options),
        compression: None,
    })
}

/// Below this segment length over regularization the fast path's preconditioner takes whole
/// filaments (up to [`MAX_PRECONDITIONER_BLOCK_NODES`] nodes) instead of clusters: such
/// over-resolved filaments are ill-conditioned along their whole length, and cluster blocks
/// leave GMRES hundreds of iterations.
pub const OVER_RESOLVED_LENGTH_OVER_EPSILON: f64 = 1.0;

/// Nodes per block of the fast path's preconditioner: the largest clusters of at most this
/// many nodes, each block factorised.
pub const FAST_PRECONDITIONER_NODES: usize = 256;

/// Most filaments for which the fast path looks for congruent pairs (the search compares
/// every ordered pair with the classes found so far).
pub const MAX_PAIR_FILAMENTS: usize = 64;

/// The congruent pair classes of `filaments` when they pay: two filaments or more (at most
/// [`MAX_PAIR_FILAMENTS`]) whose `n^2` pair blocks fall into at most `n^2 / 2` classes.
fn shared_pairs(filaments: &[Filament], epsilon: &[Vec<f64>]) -> Option<congruence::PairClasses> {
    let n = filaments.len();
    if !(2..=MAX_PAIR_FILAMENTS).contains(&n) {
        return None;
    }
    let pairs = congruence::pair_classes(filaments, epsilon);
    (2 * pairs.representatives.len() <= n * n).then_some(pairs)
}

/// The hierarchical matrix as an operator, preconditioned by the dense diagonal blocks of
/// clusters of about [`FAST_PRECONDITIONER_NODES`] nodes. When congruent filaments repeat
/// their pair blocks ([`shared_pairs`]), the operator is the matrix by filament pairs, one
/// hierarchical block per class of congruent pairs ([`PairHMatrix`]); otherwise one
/// hierarchical matrix over all the nodes. The memory of the dense parts is checked before
/// any entry is computed.
pub(super) fn fast_solver(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
    par: Par,
    timing: &mut HydroTiming,
) -> Result<Solver> {
    let start = Instant::now();
    let plan = HMatrixPlan::new(filaments);
    let tree = plan.tree();
    let cut = tree.cut(FAST_PRECONDITIONER_NODES);
    let preconditioner_bytes: f64 = cut
        .iter()
        .map(|&c| 72.0 * (tree.clusters[c].len() as f64).powi(2))
        .sum::<f64>()
        .max(
            filament_blocks(filaments, &rss::node_offsets(filaments))
                .iter()
                .map(|r| 8.0 * (r.len() as f64).powi(2))
                .sum(),
        );
    let shared = shared_pairs(filaments, epsilon).map(|p| {
        let plans = pairs::plans(filaments, &p);
        (p, plans)
    });
    let near_field_bytes = match &shared {
        Some((_, plans)) => plans.iter().map(HMatrixPlan::dense_bytes).sum(),
        None => plan.dense_bytes(),
    };
    let bytes = near_field_bytes + preconditioner_bytes;
    let limit = options.max_memory.unwrap_or_else(crate::limits::memory_limit);
    crate::limits::require_memory(
        "the near-field blocks of the hierarchical RSS matrix",
        bytes,
        limit,
        "discretization.segment_length",
        "use longer segments, or fewer or shorter filaments",
    )?;
    let entries = RssEntries::new(filaments, epsilon);
    let over_resolved = min_length_over_epsilon(filaments, epsilon) < OVER_RESOLVED_LENGTH_OVER_EPSILON;
    let (blocks, order): (Vec<_>, Option<Vec<usize>>) = if over_resolved {
        // Segments much shorter than the regularization make the system ill-conditioned
        // over whole filaments: block the preconditioner by filament (or long stretches).
        let offsets = rss::node_offsets(filaments);
        let blocks = filament_blocks(filaments, &offsets)
            .into_iter()
            .map(|r| {
                let nodes = r.start / 3..r.end / 3;
                let block = entries.self_block(nodes);
                (r, block)
            })
            .collect();
        (blocks, None)
    } else {
        let blocks = cut
            .iter()
            .map(|&c| {
                let range = tree.clusters[c].range.clone();
                (3 * range.start..3 * range.end, dense_block(&entries, tree, c, c))
            })
            .collect();
        let order = tree
            .order
            .iter()
            .flat_map(|&node| (0..3).map(move |c| 3 * node + c))
            .collect();
        (blocks, Some(order))
    };
    let (operator, compression): (Box<dyn LinearOperator + Send + Sync>, _) = match shared {
        Some((shared, plans)) => {
            let operator = PairHMatrix::new(filaments, epsilon, &shared, plans, options.tolerance)?;
            let stats = operator.stats();
            (Box::new(operator), stats)
        }
        None => {
            let operator = HMatrix::new(plan, filaments, epsilon, options.tolerance)?;
            let stats = operator.stats();
            (Box::new(operator), stats)
        }
    };
    let compression = Some(compression);
    timing.assemble = solver::seconds_since(start);
    let start = Instant::now();
    let preconditioner = match order {
        Some(order) => BlockJacobi::new(blocks, par)?.with_permutation(order),
        None => BlockJacobi::new(blocks, par)?,
    };
    let condition = block_condition(&preconditioner, filaments, epsilon, options)?;
    timing.factor = solver::seconds_since(start);
    Ok(Solver::Krylov {
        kind: SolverKind::Fast,
        condition,
        form: KrylovForm::Preconditioned {
            operator,
            preconditioner,
        },
        options: gmres_options(options),
        compression,
    })
}

/// The iterative solvers' condition check: the largest block condition of the
/// preconditioner (a lower bound of the system's), refused above `max_condition`.
fn block_condition(
    preconditioner: &BlockJacobi,
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
) -> Result<Option<f64>> {
    if !options.check_condition {
        return Ok(None);
    }
    check_condition(
        preconditioner.max_condition_estimate(),
        filaments,
        epsilon,
        options,
    )
    .map(Some)
}

/// GMRES options for a tolerance.
fn gmres_options(options: &RssOptions) -> GmresOptions {
    GmresOptions {
        tolerance: options.tolerance,
        ..GmresOptions::default()
    }
}

/// The dense RSS matrix, its assembly time recorded in `timing.assemble`.
fn timed_assembly(filaments: &[Filament], epsilon: &[Vec<f64>], timing: &mut HydroTiming) -> faer::Mat<f64> {
    let start = Instant::now();
    let a = rss::assemble(filaments, epsilon);
    timing.assemble = solver::seconds_since(start);
    a
}
