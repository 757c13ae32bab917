//! The parallel driver: the points of one shard evaluated in a local rayon pool (each point
//! single-threaded, a panic recorded as the point's error), every result written as soon as
//! it is known and the points already written skipped, so that an interrupted sweep
//! resumes; and [`evaluate_all`] / [`evaluate_all_ordered`], the same in memory. An
//! [`EvaluationOrder`] chooses which points start first, the workers taking them from one
//! queue in that order (load balance only: results, files and their contents never depend
//! on it). All stop at the interruption of the caller's
//! [`crate::interrupt`] token (a sweep keeping the points it finished).

use super::evaluate::{evaluate_point, PointResult};
use super::plan::{Point, SweepPlan};
use super::shard::Shard;
use super::store::{prepare_directory, read_point, write_point};
use crate::io::atomic;
use crate::{FlagellaError, Result};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Driver options.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepOptions {
    /// Which points to run.
    pub shard: Shard,
    /// Worker threads (a local pool); `None`: rayon's default (the number of CPUs).
    pub threads: Option<usize>,
    /// The order in which the points are started (default: index order).
    pub order: EvaluationOrder,
}

/// The order in which a driver hands the points to its workers. It only balances the load:
/// every point is evaluated on its own, so results, point files and merged outputs do not
/// depend on it.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum EvaluationOrder {
    /// Index order.
    #[default]
    Index,
    /// Largest estimated cost first: `costs[i]` is the cost of point `i` (one entry per point
    /// of the plan, any unit); equal costs keep index order. Starting the long points first
    /// keeps a parallel run from ending on one of them.
    CostliestFirst(Vec<f64>),
}

impl EvaluationOrder {
    /// `indices` (points of a plan of `len` points) rearranged into this order; refuses a
    /// cost list of the wrong length.
    pub fn arrange(&self, len: usize, indices: &mut [usize]) -> Result<()> {
        match self {
            EvaluationOrder::Index => indices.sort_unstable(),
            EvaluationOrder::CostliestFirst(costs) => {
                if costs.len() != len {
                    return Err(FlagellaError::invalid(
                        "order",
                        format!("{} costs", costs.len()),
                        format!("needs one cost per point of the sweep ({len})"),
                    ));
                }
                indices.sort_unstable();
                // A stable sort: equal costs stay in index order.
                indices.sort_by(|a, b| costs[*b].total_cmp(&costs[*a]));
            }
        }
        Ok(())
    }
}

/// What a driver call did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepReport {
    /// Points of the whole sweep.
    pub total: usize,
    /// Points of this shard.
    pub in_shard: usize,
    /// Points of this shard found finished and skipped.
    pub skipped: usize,
    /// Points computed by this call.
    pub computed: usize,
    /// Points of this shard whose result carries an error.
    pub errors: usize,
}

/// Runs the points of `options.shard` with [`evaluate_point`]; see [`run_sweep_with`].
pub fn run_sweep(
    plan: &SweepPlan,
    dir: &Path,
    options: &SweepOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepReport> {
    run_sweep_with(plan, dir, options, &evaluate_point, progress)
}

/// The parallel driver. Prepares `dir` (creates it with `points/` and the manifest, or checks
/// that its manifest describes this sweep), skips the points of the shard whose result file
/// is valid, evaluates the others with `evaluate` in a local rayon
/// pool of `options.threads` threads (the global pool is never used), started in
/// `options.order`, and writes every result atomically as soon as it is known. `progress(n)` is called with the number of the
/// shard's points finished so far (skipped ones included; first with the skipped count). A
/// panicking evaluation is recorded as the point's error; an I/O error stops the sweep, and
/// so does an interruption of the caller's [`crate::interrupt`] token
/// ([`FlagellaError::Interrupted`]; the points finished before it are on disk, the ones it
/// stopped are not written).
pub fn run_sweep_with(
    plan: &SweepPlan,
    dir: &Path,
    options: &SweepOptions,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SweepReport> {
    let shard = Shard::new(options.shard.index, options.shard.count)?;
    prepare_directory(dir, plan)?;
    let mine: Vec<usize> = (0..plan.len()).filter(|i| shard.contains(*i)).collect();
    let mut todo = Vec::new();
    let mut errors = 0;
    for &i in &mine {
        match read_point(dir, plan.hash(), i) {
            Some(r) => errors += usize::from(r.error.is_some()),
            None => todo.push(i),
        }
    }
    // Stale temporary files of this shard's points (a killed writer) are removed.
    if let Ok(entries) = std::fs::read_dir(dir.join("points")) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            // `.point_NNNNNN.json.tmp.<pid>`, as `atomic::write` names its temporary files.
            if let Some((target, pid)) = atomic::temporary_target(&name) {
                let index = target
                    .strip_prefix("point_")
                    .and_then(|t| t.strip_suffix(".json"));
                if let Some(Ok(i)) = index.map(str::parse::<usize>) {
                    if shard.contains(i) && pid != std::process::id() {
                        let _ = std::fs::remove_file(entry.path());
                    }
                }
            }
        }
    }
    options.order.arrange(plan.len(), &mut todo)?;
    let skipped = mine.len() - todo.len();
    let finished = AtomicUsize::new(skipped);
    let failed = AtomicUsize::new(0);
    progress(skipped);
    let pool = local_pool(options.threads)?;
    let interrupt = crate::interrupt::current();
    for_each_in_order(&pool, &todo, |i| -> Result<()> {
        crate::interrupt::within_option(interrupt.as_ref(), || {
            crate::interrupt::check()?;
            let point = plan.point(i);
            let result = guarded(plan, &point, evaluate);
            // A point stopped by the interruption is not finished: no file, recomputed
            // on resume.
            if result.error.is_some() && crate::interrupt::is_requested() {
                return Err(FlagellaError::Interrupted);
            }
            if result.error.is_some() {
                failed.fetch_add(1, Ordering::Relaxed);
            }
            write_point(dir, plan, &result)?;
            progress(finished.fetch_add(1, Ordering::SeqCst) + 1);
            Ok(())
        })
    })?;
    Ok(SweepReport {
        total: plan.len(),
        in_shard: mine.len(),
        skipped,
        computed: todo.len(),
        errors: errors + failed.load(Ordering::Relaxed),
    })
}

/// Evaluates every point in memory (no files), in a local pool of `threads` threads (`None`:
/// rayon's default); results in index order. For callers that want the numbers directly
/// (figures); `progress(n)` as in [`run_sweep_with`].
pub fn evaluate_all(
    plan: &SweepPlan,
    threads: Option<usize>,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PointResult>> {
    evaluate_all_ordered(plan, threads, &EvaluationOrder::Index, evaluate, progress)
}

/// [`evaluate_all`] with the points started in `order`; results still in index order.
pub fn evaluate_all_ordered(
    plan: &SweepPlan,
    threads: Option<usize>,
    order: &EvaluationOrder,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PointResult>> {
    let mut todo: Vec<usize> = (0..plan.len()).collect();
    order.arrange(plan.len(), &mut todo)?;
    let pool = local_pool(threads)?;
    let finished = AtomicUsize::new(0);
    let interrupt = crate::interrupt::current();
    let mut results: Vec<(usize, PointResult)> = for_each_in_order(&pool, &todo, |i| {
        crate::interrupt::within_option(interrupt.as_ref(), || {
            let r = guarded(plan, &plan.point(i), evaluate);
            progress(finished.fetch_add(1, Ordering::SeqCst) + 1);
            Ok(r)
        })
    })?;
    crate::interrupt::check()?;
    results.sort_by_key(|(i, _)| *i);
    Ok(results.into_iter().map(|(_, r)| r).collect())
}

/// Runs `work(i)` for the entries `i` of `order` on every worker of `pool`, each worker
/// taking the next entry of the list whenever it is free (one shared queue), and returns
/// `(i, work(i))` of every entry (in no particular order). The points thus start exactly in
/// `order`: a costliest-first order is the greedy longest-first schedule, whose tail after
/// the last start is at most the cost of the point started last, the cheapest. (A
/// `par_iter` over the list would not keep it: rayon splits the list in halves and a second
/// worker starts in the middle, so that the costly points of the first half can be the
/// last ones running.) The first error stops the workers from taking further entries and is
/// returned.
fn for_each_in_order<T: Send>(
    pool: &rayon::ThreadPool,
    order: &[usize],
    work: impl Fn(usize) -> Result<T> + Sync,
) -> Result<Vec<(usize, T)>> {
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let per_worker: Vec<Result<Vec<(usize, T)>>> = pool.broadcast(|_| {
        let mut done = Vec::new();
        while !stop.load(Ordering::SeqCst) {
            let Some(&i) = order.get(next.fetch_add(1, Ordering::SeqCst)) else {
                break;
            };
            match work(i) {
                Ok(value) => done.push((i, value)),
                Err(e) => {
                    stop.store(true, Ordering::SeqCst);
                    return Err(e);
                }
            }
        }
        Ok(done)
    });
    let mut all = Vec::with_capacity(order.len());
    for done in per_worker {
        all.extend(done?);
    }
    Ok(all)
}

/// A rayon pool of `threads` workers (rayon's default size if `None`); 0 is an error naming
/// the key `threads`.
pub fn local_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(FlagellaError::invalid("threads", 0, "must be at least 1"));
        }
        builder = builder.num_threads(n);
    }
    builder
        .build()
        .map_err(|e| FlagellaError::io_message(std::path::Path::new("thread pool"), e.to_string()))
}

/// Runs `evaluate`, turning a panic into the point's error.
pub fn guarded(
    plan: &SweepPlan,
    point: &Point,
    evaluate: &(dyn Fn(&SweepPlan, &Point) -> PointResult + Sync),
) -> PointResult {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| evaluate(plan, point))).unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        PointResult {
            index: point.index,
            coordinates: point.coordinates.clone(),
            outputs: Vec::new(),
            error: Some(format!("evaluation panicked: {message}")),
        }
    })
}
