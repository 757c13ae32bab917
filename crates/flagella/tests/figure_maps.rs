//! The design-space maps (paper Fig. 5a, b) on a coarse grid inside the paper's range: the
//! isolated flagellum's normalised thrust |F_bar| falls as lambda/l grows at every R/lambda
//! (fewer turns carry less load per mu omega R L), and the counter-rotating pair's turnover
//! torque T_bar is positive (mode 1 turns left) everywhere. The full 16 x 16 maps over
//! l/R = 6.25 .. 1600 are produced by `flagella figures` (timed in docs/benchmarks.md).

use flagella::studies::figures::{fig5_maps, FigureContext, MapGrid};

#[test]
fn coarse_maps_have_the_paper_trends() {
    let grid = MapGrid {
        lambda_over_l: (0.05, 0.4),
        r_over_lambda: (0.05, 0.4),
        points: 4,
        ..MapGrid::default()
    };
    let maps = fig5_maps(&FigureContext::default(), &grid, true, true).unwrap();
    let thrust = maps.thrust_bar.unwrap();
    let torque = maps.torque_bar.unwrap();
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
}
