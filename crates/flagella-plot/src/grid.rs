//! The rectilinear grid of a heat map: its shape check, the valid cell centres in ascending
//! order, and the cell edges around them (midpoints, geometric on a log axis).

use crate::axis::valid_coord;
use crate::error::{PlotError, Result};

/// Checks that `values` has one row per `y` and one value per `x` in every row.
pub(crate) fn check_grid(x: &[f64], y: &[f64], values: &[Vec<f64>]) -> Result<()> {
    if values.len() != y.len() {
        return Err(PlotError::HeatMapRows {
            rows: values.len(),
            y_len: y.len(),
        });
    }
    if let Some((row, r)) = values.iter().enumerate().find(|(_, r)| r.len() != x.len()) {
        return Err(PlotError::HeatMapRow {
            row,
            len: r.len(),
            x_len: x.len(),
        });
    }
    Ok(())
}

/// Valid coordinates with their original indices, sorted ascending.
pub(crate) fn sorted_coords(c: &[f64], log: bool) -> Vec<(f64, usize)> {
    let mut v: Vec<(f64, usize)> = c
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, v)| valid_coord(*v, log))
        .map(|(i, v)| (v, i))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

/// Cell edges around sorted cell centres: midpoints (geometric on a log axis), the outer
/// edges half a spacing out; a single cell (or all-equal centres) gets a padded width.
pub(crate) fn cell_edges(centres: &[f64], log: bool) -> Vec<f64> {
    let t: Vec<f64> = if log {
        centres.iter().map(|v| v.log10()).collect()
    } else {
        centres.to_vec()
    };
    let n = t.len();
    if n == 0 {
        return vec![];
    }
    let mut e = Vec::with_capacity(n + 1);
    if n == 1 || t[n - 1] - t[0] <= 0.0 {
        let half = if log || t[0] == 0.0 { 0.5 } else { 0.1 * t[0].abs() };
        let w = 2.0 * half / n as f64;
        e.extend((0..=n).map(|i| t[0] - half + i as f64 * w));
    } else {
        e.push(t[0] - (t[1] - t[0]) / 2.0);
        e.extend(t.windows(2).map(|p| (p[0] + p[1]) / 2.0));
        e.push(t[n - 1] + (t[n - 1] - t[n - 2]) / 2.0);
    }
    if log {
        e.iter().map(|v| 10f64.powf(*v)).collect()
    } else {
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * y.abs().max(1.0))
    }

    #[test]
    fn grid_shapes() {
        let row = vec![1.0, 2.0];
        assert!(check_grid(&[0.0, 1.0], &[0.0], std::slice::from_ref(&row)).is_ok());
        assert!(check_grid(&[], &[], &[]).is_ok());
        let err = check_grid(&[0.0, 1.0], &[0.0, 1.0], std::slice::from_ref(&row)).unwrap_err();
        assert!(
            matches!(err, PlotError::HeatMapRows { rows: 1, y_len: 2 }),
            "{err}"
        );
        let err = check_grid(&[0.0], &[0.0, 1.0], &[vec![1.0], row]).unwrap_err();
        assert!(
            matches!(
                err,
                PlotError::HeatMapRow {
                    row: 1,
                    len: 2,
                    x_len: 1
                }
            ),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            "heat map row 1 has 2 values but there are 1 x coordinates"
        );
    }

    #[test]
    fn coordinates_are_sorted_and_filtered() {
        let c = [3.0, f64::NAN, -1.0, 2.0, 0.0];
        assert_eq!(
            sorted_coords(&c, false),
            vec![(-1.0, 2), (0.0, 4), (2.0, 3), (3.0, 0)]
        );
        assert_eq!(sorted_coords(&c, true), vec![(2.0, 3), (3.0, 0)]);
        assert!(sorted_coords(&[], false).is_empty());
    }

    #[test]
    fn cell_edges_on_a_linear_axis() {
        // Uniform: midpoints, and half a spacing beyond the outer centres.
        assert!(close(
            &cell_edges(&[0.0, 1.0, 2.0], false),
            &[-0.5, 0.5, 1.5, 2.5]
        ));
        // Non-uniform: the outer cells take the spacing of their neighbour.
        assert!(close(
            &cell_edges(&[0.0, 1.0, 4.0], false),
            &[-0.5, 0.5, 2.5, 5.5]
        ));
        assert!(cell_edges(&[], false).is_empty());
    }

    #[test]
    fn cell_edges_on_a_log_axis_are_geometric() {
        let e = cell_edges(&[1.0, 10.0, 100.0], true);
        let r = 10f64.sqrt();
        assert!(close(&e, &[1.0 / r, r, 10.0 * r, 100.0 * r]), "{e:?}");
    }

    #[test]
    fn cell_edges_of_degenerate_grids_are_padded() {
        // A single cell: +-10 % of its centre, +-1/2 around zero, half a decade on a log axis.
        assert!(close(&cell_edges(&[5.0], false), &[4.5, 5.5]));
        assert!(close(&cell_edges(&[-5.0], false), &[-5.5, -4.5]));
        assert!(close(&cell_edges(&[0.0], false), &[-0.5, 0.5]));
        let e = cell_edges(&[10.0], true);
        assert!(close(&e, &[10f64.powf(0.5), 10f64.powf(1.5)]), "{e:?}");
        // All-equal centres share the padded width evenly.
        assert!(close(&cell_edges(&[2.0, 2.0], false), &[1.8, 2.0, 2.2]));
    }
}
