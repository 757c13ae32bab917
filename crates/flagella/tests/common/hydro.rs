//! Fixtures of the hydrodynamics tests: a row of the paper's helices with the paper's
//! regularisation, running a closure on a pool of a given size, and the check that an
//! operator's product is the dense product and the same on one and on two threads.

use faer::{Mat, MatRef};
use flagella::geometry::{Filament, Helix, Shape};
use flagella::hydro::krylov::LinearOperator;
use flagella::Vec3;

/// Copies of the paper's helix (Table I) with their origins at `origins` and the given
/// `axial_length` (m), discretised at `segment` (m), and the regularisation
/// `epsilon = 1.031 a` of every segment (the paper's choice, docs/hydrodynamics.md).
pub fn paper_helices(origins: &[Vec3], axial_length: f64, segment: f64) -> (Vec<Filament>, Vec<Vec<f64>>) {
    let filaments: Vec<Filament> = origins
        .iter()
        .map(|&origin| {
            let helix = Helix {
                origin,
                axial_length,
                ..Helix::paper_table1()
            };
            Shape::Helix(helix).discretize(segment, "flagellum").unwrap()
        })
        .collect();
    let epsilon = filaments
        .iter()
        .map(|f| f.segment_radius.iter().map(|r| 1.031 * r).collect())
        .collect();
    (filaments, epsilon)
}

/// `work` run inside a fresh rayon pool of `threads` worker threads.
pub fn on_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}

/// `operator` applied to the columns `x` on one and on two threads: every column of the
/// product within the relative 2-norm error `10 tolerance` of the dense product `want`, and
/// the two products bit-identical.
pub fn assert_product_on_one_and_two_threads(
    operator: &impl LinearOperator,
    x: MatRef<'_, f64>,
    want: MatRef<'_, f64>,
    tolerance: f64,
) {
    let on = |threads: usize| {
        let mut y = Mat::<f64>::zeros(x.nrows(), x.ncols());
        on_threads(threads, || operator.apply(x, y.as_mut()));
        y
    };
    let (one, two) = (on(1), on(2));
    for j in 0..x.ncols() {
        let error = (one.col(j) - want.col(j)).norm_l2() / want.col(j).norm_l2();
        assert!(
            error < 10.0 * tolerance,
            "tolerance {tolerance:e}: error {error:e}"
        );
        for i in 0..x.nrows() {
            assert_eq!(one[(i, j)].to_bits(), two[(i, j)].to_bits());
        }
    }
}
