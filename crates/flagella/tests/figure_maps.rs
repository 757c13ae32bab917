//! The design-space maps (paper Fig. 5a, b) on a coarse grid inside the paper's range: the
//! isolated flagellum's normalised thrust |F_bar| falls as lambda/l grows at every R/lambda
//! (fewer turns carry less load per mu omega R L), and the counter-rotating pair's turnover
//! torque T_bar is positive (mode 1 turns left) everywhere. The maps run on the sweep engine:
//! written to a grid directory they equal the in-memory maps bit for bit, and a second run
//! (or one after a point file is lost) recomputes only the missing points. The full 16 x 16
//! maps over l/R = 6.25 .. 1600 are produced by `flagella figures` (timed in
//! docs/benchmarks.md).

use flagella::studies::figures::{fig5_maps, FigureContext, GridRunner, MapGrid};
use flagella::studies::sweep::point_path;
use std::sync::Mutex;

#[test]
fn coarse_maps_have_the_paper_trends_and_resume_from_their_point_files() {
    let grid = MapGrid {
        lambda_over_l: (0.05, 0.4),
        r_over_lambda: (0.05, 0.4),
        points: 4,
        ..MapGrid::default()
    };
    let ctx = FigureContext::default();
    let maps = fig5_maps(&ctx, &grid, true, &GridRunner::IN_MEMORY).unwrap();
    let thrust = &maps.thrust_bar;
    let torque = maps.torque_bar.as_ref().unwrap();
    for iy in 0..grid.points {
        for ix in 0..grid.points {
            assert!(torque[iy][ix] > 0.0, "T_bar <= 0 at ({ix}, {iy})");
            assert!(thrust[iy][ix].is_finite() && torque[iy][ix].is_finite());
        }
        for ix in 1..grid.points {
            assert!(
                thrust[iy][ix].abs() < thrust[iy][ix - 1].abs(),
                "|F_bar| does not fall with lambda/l at R/lambda index {iy}: {:?}",
                thrust[iy]
            );
        }
    }

    // On disk (a small grid of short flagella): the same numbers as in memory, and a rerun
    // after a point file is lost recomputes that point only.
    let small = MapGrid {
        lambda_over_l: (0.2, 0.4),
        r_over_lambda: (0.2, 0.4),
        points: 2,
        ..MapGrid::default()
    };
    let in_memory = fig5_maps(&ctx, &small, true, &GridRunner::IN_MEMORY).unwrap();
    let root = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figure-maps-grids");
    let _ = std::fs::remove_dir_all(&root);
    let calls = Mutex::new(Vec::new());
    let progress =
        |grid: &str, n: usize, total: usize| calls.lock().unwrap().push((grid.to_string(), n, total));
    let runner = GridRunner {
        root: Some(&root),
        threads: Some(2),
        progress: &progress,
    };
    let on_disk = fig5_maps(&ctx, &small, true, &runner).unwrap();
    assert_eq!(on_disk.thrust_bar, in_memory.thrust_bar);
    assert_eq!(on_disk.torque_bar, in_memory.torque_bar);
    assert_eq!(on_disk.torque_amplitude_bar, in_memory.torque_amplitude_bar);
    assert_eq!(on_disk.convergence, in_memory.convergence);
    let dir = root.join("fig5ab").join("maps");
    std::fs::remove_file(point_path(&dir, 2)).unwrap();
    calls.lock().unwrap().clear();
    let resumed = fig5_maps(&ctx, &small, true, &runner).unwrap();
    assert_eq!(resumed.torque_bar, in_memory.torque_bar);
    let calls = calls.lock().unwrap();
    let map_calls: Vec<(usize, usize)> = calls
        .iter()
        .filter(|(g, _, _)| g == "fig5ab/maps")
        .map(|(_, n, t)| (*n, *t))
        .collect();
    // 3 points found finished, then the lost one computed.
    assert_eq!(map_calls, [(3, 4), (4, 4)]);
    std::fs::remove_dir_all(&root).unwrap();
}
