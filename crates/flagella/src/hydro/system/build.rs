//! Building the linear solver of an RSS system: the dense LU, the iterative solver (filament
//! blocks, congruent filaments sharing one factorised self block, as block-Jacobi
//! preconditioner) and the fast solver (hierarchical
//! matrix, cluster block-Jacobi preconditioner), with their memory and condition checks
//! (`docs/hydrodynamics.md`, section 1.3a).

use super::{min_length_over_epsilon, RssOptions, Solver};
use crate::error::SolveError;
use crate::geometry::Filament;
use crate::hydro::congruence;
use crate::hydro::coupling::FilamentBlocks;
use crate::hydro::hmatrix::entries::RssEntries;
use crate::hydro::hmatrix::{dense_block, HMatrix, HMatrixPlan};
use crate::hydro::krylov::GmresOptions;
use crate::hydro::linear::LuFactor;
use crate::hydro::precondition::BlockJacobi;
use crate::hydro::rss;
use crate::hydro::solver::{self, HydroTiming, SolverKind};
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
/// preconditioned by the self blocks' LU factorisations, one per class of congruent
/// filaments (long filaments by stretches).
pub(super) fn iterative_solver(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    offsets: &[usize],
    options: &RssOptions,
    timing: &mut HydroTiming,
) -> Result<Solver> {
    let start = Instant::now();
    let classes = congruence::classes(filaments, epsilon);
    let operator = FilamentBlocks::new(filaments, epsilon, classes.clone(), options.tolerance);
    timing.assemble = solver::seconds_since(start);
    let start = Instant::now();
    let ranges = filament_blocks(filaments, offsets);
    // The stretches of each filament, in order: stretch `p` of a filament is stretch `p` of
    // its class representative, rotated.
    let mut distinct = Vec::new();
    let mut first_factor = vec![usize::MAX; filaments.len()];
    let mut uses = Vec::with_capacity(ranges.len());
    for (fi, &(representative, rotation)) in classes.iter().enumerate() {
        let own: Vec<_> = ranges
            .iter()
            .filter(|r| r.start >= 3 * offsets[fi] && r.end <= 3 * offsets[fi + 1])
            .collect();
        if representative == fi {
            first_factor[fi] = distinct.len();
            let Some(block) = operator.self_block(fi) else {
                unreachable!("a class representative holds its self block");
            };
            for r in &own {
                let local = r.start - 3 * offsets[fi];
                distinct.push(
                    block
                        .as_ref()
                        .submatrix(local, local, r.len(), r.len())
                        .to_owned(),
                );
            }
        }
        for p in 0..own.len() {
            uses.push((first_factor[representative] + p, rotation));
        }
    }
    let preconditioner = BlockJacobi::shared(ranges, distinct, uses)?;
    let condition = block_condition(&preconditioner, filaments, epsilon, options)?;
    timing.factor = solver::seconds_since(start);
    Ok(Solver::Krylov {
        kind: SolverKind::Iterative,
        condition,
        operator: Box::new(operator),
        preconditioner,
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

/// The hierarchical matrix as an operator, preconditioned by the dense diagonal blocks of
/// clusters of about [`FAST_PRECONDITIONER_NODES`] nodes. The memory of the dense parts is
/// checked before any entry is computed.
pub(super) fn fast_solver(
    filaments: &[Filament],
    epsilon: &[Vec<f64>],
    options: &RssOptions,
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
    let bytes = plan.dense_bytes() + preconditioner_bytes;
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
    let operator = HMatrix::new(plan, filaments, epsilon, options.tolerance)?;
    let compression = Some(operator.stats());
    timing.assemble = solver::seconds_since(start);
    let start = Instant::now();
    let preconditioner = match order {
        Some(order) => BlockJacobi::new(blocks)?.with_permutation(order),
        None => BlockJacobi::new(blocks)?,
    };
    let condition = block_condition(&preconditioner, filaments, epsilon, options)?;
    timing.factor = solver::seconds_since(start);
    Ok(Solver::Krylov {
        kind: SolverKind::Fast,
        condition,
        operator: Box::new(operator),
        preconditioner,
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
