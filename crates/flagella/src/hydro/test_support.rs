//! Fixtures shared by the unit tests of the hydrodynamics modules: a row of the paper's
//! helices with the paper's regularisation, and running a closure on a pool of a given size
//! (for the bit-identity-on-any-thread-count checks).

use crate::geometry::{Filament, Helix, Shape};
use crate::Vec3;

/// Copies of the paper's helix (Table I) with their origins at `origins` and the given
/// `axial_length` (m), discretised at `segment` (m), and the regularisation
/// `epsilon = 1.031 a` of every segment (the paper's choice, docs/hydrodynamics.md).
pub(crate) fn paper_helices(
    origins: &[Vec3],
    axial_length: f64,
    segment: f64,
) -> (Vec<Filament>, Vec<Vec<f64>>) {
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
pub(crate) fn on_threads<T: Send>(threads: usize, work: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(work)
}
