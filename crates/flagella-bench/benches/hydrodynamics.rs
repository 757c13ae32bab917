//! Benchmarks of the hydrodynamic core (criterion).
//!
//! * `kernel`: RSS segment-block evaluations per second (near field: closed form; far
//!   field: 6-point Gauss-Legendre at ~12 segment lengths, 3-point beyond 40), beside the
//!   baseline of one point regularized Stokeslet.
//! * `kernel/batch_*`: the batched SIMD kernel (`hydro::kernel::batch`) on the same targets.
//! * `assemble` and `lu`: assembly (on 1 and 2 threads; into a fresh matrix and, `reused_*`,
//!   into the matrix of the previous assembly; `reused_plain_stores_*` without the streaming
//!   stores of large matrices) and LU factorisation (sequential) of the dense RSS system for
//!   64, 256, 1024 and 4096 nodes. The `lu` throughput is reported in elements/s where one
//!   element is one floating-point operation (`2/3 n^3` for `n = 3N`), i.e. FLOP/s.
//! * `gemm_ceiling`: a dense matrix product (`2 n^3` flop) in the same run: the practical
//!   floating-point ceiling of the machine that the LU rate is compared with.
//!
//! Run: `cargo bench --workspace --bench hydrodynamics` (the 4096-node LU takes minutes).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use faer::{Mat, Par};
use flagella::geometry::{Helix, Shape};
use flagella::hydro::columns::{Stores, STREAMING_MIN_BYTES};
use flagella::hydro::kernel::batch::{segment_blocks, BlockEntries, Targets};
use flagella::hydro::kernel::{regularized_stokeslet, segment_kernel};
use flagella::hydro::linear::LuFactor;
use flagella::hydro::rss::{assemble, assemble_into, assemble_into_with};
use flagella::hydro::system::segment_epsilons;
use flagella::hydro::Regularization;
use flagella::Vec3;
use std::hint::black_box;
use std::time::Duration;

/// Two Table I helices side by side, refined until they have about `nodes` nodes in all.
fn helix_pair(nodes: usize) -> Vec<flagella::geometry::Filament> {
    let per = nodes / 2;
    let helix = Helix::paper_table1();
    let segment_length = helix.helical_contour_length() / (per - 1) as f64;
    [0.011, -0.011]
        .iter()
        .map(|&x| {
            Shape::Helix(Helix {
                origin: Vec3::new(x, 0.0, 0.0),
                ..helix.clone()
            })
            .discretize(segment_length * 1.000001, "f")
            .unwrap()
        })
        .collect()
}

fn kernel(c: &mut Criterion) {
    let mut group = c.benchmark_group("kernel");
    let start = Vec3::new(0.0, 0.0, 0.0);
    let end = Vec3::new(5e-3, 1e-3, 0.5e-3);
    let near: Vec<Vec3> = (0..1024)
        .map(|i| {
            Vec3::new(
                1e-3 * (i % 7) as f64,
                2e-3 * (i % 5) as f64,
                1e-4 * i as f64 % 0.01,
            )
        })
        .collect();
    let far: Vec<Vec3> = near.iter().map(|x| x + Vec3::new(0.05, 0.03, 0.0)).collect();
    group.throughput(Throughput::Elements(near.len() as u64));
    group.bench_function("segment_near_closed_form", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for t in &near {
                acc += segment_kernel(black_box(t), &start, &end, 1.6e-3).a1[(0, 0)];
            }
            acc
        })
    });
    group.bench_function("segment_far_gauss", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for t in &far {
                acc += segment_kernel(black_box(t), &start, &end, 1.6e-3).a1[(0, 0)];
            }
            acc
        })
    });
    // Targets beyond 40 segment lengths: the 3-point tier that serves most pairs of long
    // filaments.
    let very_far: Vec<Vec3> = near.iter().map(|x| x + Vec3::new(0.25, 0.12, 0.0)).collect();
    group.bench_function("segment_very_far_gauss3", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for t in &very_far {
                acc += segment_kernel(black_box(t), &start, &end, 1.6e-3).a1[(0, 0)];
            }
            acc
        })
    });
    // The batched SIMD kernel over the same targets (one segment, 1024 targets per call).
    let mut out = BlockEntries::default();
    for (name, targets) in [
        ("batch_near_closed_form", &near),
        ("batch_far_gauss", &far),
        ("batch_very_far_gauss3", &very_far),
    ] {
        let batch = Targets::new(targets);
        group.bench_function(name, |b| {
            b.iter(|| {
                segment_blocks(black_box(&batch), &start, &end, 1.6e-3, &mut out);
                out.a1[0][0]
            })
        });
    }
    group.bench_function("baseline_point_stokeslet", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for t in &near {
                acc += regularized_stokeslet(&(black_box(t) - start), 1.6e-3)[(0, 0)];
            }
            acc
        })
    });
    group.finish();
}

fn assembly_and_lu(c: &mut Criterion) {
    let mut assemble_group = c.benchmark_group("assemble");
    assemble_group
        .sample_size(10)
        .measurement_time(Duration::from_secs(3));
    let sizes = [64usize, 256, 1024, 4096];
    for &n in &sizes {
        let filaments = helix_pair(n);
        let eps = segment_epsilons(&filaments, &Regularization::paper()).unwrap();
        let nodes: usize = filaments.iter().map(|f| f.node_count()).sum();
        let segments: usize = filaments.iter().map(|f| f.segment_count()).sum();
        assemble_group.throughput(Throughput::Elements((nodes * segments) as u64));
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let id = BenchmarkId::new(format!("{threads}_threads"), nodes);
            assemble_group.bench_with_input(id, &n, |b, _| {
                b.iter(|| pool.install(|| assemble(black_box(&filaments), &eps)))
            });
            // Into a matrix kept from the previous assembly (time stepping, sweeps): the
            // kernel and the writes without the operating system's first touch of fresh pages.
            let mut reused = assemble(&filaments, &eps);
            let id = BenchmarkId::new(format!("reused_{threads}_threads"), nodes);
            assemble_group.bench_with_input(id, &n, |b, _| {
                b.iter(|| pool.install(|| assemble_into(black_box(&mut reused), &filaments, &eps)))
            });
            // The same with plain stores, the baseline of the streaming stores that matrices
            // of 8 MB or more get (1024 nodes and up here).
            if reused.nrows() * reused.ncols() * 8 >= STREAMING_MIN_BYTES {
                let id = BenchmarkId::new(format!("reused_plain_stores_{threads}_threads"), nodes);
                assemble_group.bench_with_input(id, &n, |b, _| {
                    b.iter(|| {
                        pool.install(|| {
                            assemble_into_with(black_box(&mut reused), &filaments, &eps, Stores::Cached)
                        })
                    })
                });
            }
        }
    }
    assemble_group.finish();
    let mut lu_group = c.benchmark_group("lu");
    lu_group.sample_size(10).measurement_time(Duration::from_secs(3));
    for &n in &sizes {
        let filaments = helix_pair(n);
        let eps = segment_epsilons(&filaments, &Regularization::paper()).unwrap();
        let a = assemble(&filaments, &eps);
        let dim = a.nrows() as f64;
        lu_group.throughput(Throughput::Elements((2.0 / 3.0 * dim * dim * dim) as u64));
        lu_group.bench_with_input(BenchmarkId::from_parameter(a.nrows() / 3), &n, |b, _| {
            b.iter(|| LuFactor::new(black_box(a.clone()), Par::Seq).unwrap())
        });
    }
    lu_group.finish();
}

fn gemm_ceiling(c: &mut Criterion) {
    let mut group = c.benchmark_group("gemm_ceiling");
    group.sample_size(10);
    let n = 2048;
    let a = Mat::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0);
    let b = Mat::from_fn(n, n, |i, j| ((i * 5 + j * 2) % 13) as f64 - 6.0);
    group.throughput(Throughput::Elements(2 * (n as u64).pow(3)));
    group.bench_function(BenchmarkId::from_parameter(n), |bench| {
        bench.iter(|| {
            let mut out = Mat::<f64>::zeros(n, n);
            faer::linalg::matmul::matmul(
                out.as_mut(),
                faer::Accum::Replace,
                a.as_ref(),
                b.as_ref(),
                1.0,
                Par::Seq,
            );
            out
        })
    });
    group.finish();
}

criterion_group!(benches, kernel, assembly_and_lu, gemm_ceiling);
criterion_main!(benches);
