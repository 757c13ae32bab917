//! Heat maps: [`HeatMap`], a colour map (viridis, linear or logarithmic) of values on a
//! rectilinear grid, with its colour bar, labelled markers and a key saying what each marker
//! shape stands for.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{draw_axes, extent, label_areas, padded_range, tick_target, valid_coord, Axis};
use crate::error::{DrawError, Result};
use crate::grid::{cell_edges, check_grid, sorted_coords};
use crate::marker::{draw_key, draw_marker, key_height, Marker, MarkerShape};
use crate::render::{render, Figure};
use crate::style::{text_size, text_style, viridis, with_title, Scale, MISSING};

/// A colour map of values on a rectilinear grid, with a colour bar.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Figure title (empty: none).
    pub title: String,
    /// X-axis label, with units.
    pub x_label: String,
    /// Y-axis label, with units.
    pub y_label: String,
    /// Colour-bar label, with units.
    pub colorbar_label: String,
    /// Cell-centre x coordinates (any order; may be log-spaced).
    pub x: Vec<f64>,
    /// Cell-centre y coordinates (any order; may be log-spaced).
    pub y: Vec<f64>,
    /// `values[iy][ix]`; non-finite cells (and cells `<= 0` when `log_color`) are grey.
    pub values: Vec<Vec<f64>>,
    /// Logarithmic x axis (columns with `x <= 0` are left out).
    pub log_x: bool,
    /// Logarithmic y axis (rows with `y <= 0` are left out).
    pub log_y: bool,
    /// Logarithmic colour scale (colour-bar ticks labelled `10^k`).
    pub log_color: bool,
    /// Labelled markers drawn over the map.
    pub markers: Vec<Marker>,
    /// Key written below the map: each marker shape with what it marks (e.g. the numbers of
    /// the labels spelled out); empty: no key.
    pub key: Vec<(MarkerShape, String)>,
    /// Size in pixels `(width, height)`.
    pub size: (u32, u32),
}

impl Default for HeatMap {
    fn default() -> Self {
        Self {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            colorbar_label: String::new(),
            x: Vec::new(),
            y: Vec::new(),
            values: Vec::new(),
            log_x: false,
            log_y: false,
            log_color: false,
            markers: Vec::new(),
            key: Vec::new(),
            size: (1200, 900),
        }
    }
}

/// Writes `<stem>.png` and `<stem>.svg` with a heat map, its colour bar and its markers.
///
/// A value grid whose shape does not match the coordinates is an error
/// ([`PlotError::HeatMapRows`](crate::PlotError::HeatMapRows),
/// [`PlotError::HeatMapRow`](crate::PlotError::HeatMapRow)); nothing is written then.
pub fn heat_map(map: &HeatMap, stem: &Path) -> Result<()> {
    check_grid(&map.x, &map.y, &map.values)?;
    render(stem, map.size, map)
}

impl Figure for HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        draw_heat_map(root, self)
    }
}

fn draw_heat_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &HeatMap) -> Result<(), DrawError> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let sc = Scale::for_figure(w, h);
    let xs = sorted_coords(&map.x, map.log_x);
    let ys = sorted_coords(&map.y, map.log_y);
    let xc: Vec<f64> = xs.iter().map(|p| p.0).collect();
    let yc: Vec<f64> = ys.iter().map(|p| p.0).collect();
    let xe = cell_edges(&xc, map.log_x);
    let ye = cell_edges(&yc, map.log_y);

    let cell_ok = |v: f64| v.is_finite() && (!map.log_color || v > 0.0);
    let vals = ys
        .iter()
        .flat_map(|&(_, iy)| xs.iter().map(move |&(_, ix)| map.values[iy][ix]));
    let vext = extent(vals.filter(|v| cell_ok(*v)), map.log_color);
    let (v0, v1) = padded_range(vext, map.log_color, 0.0);
    let (x0, x1) = match (xe.first(), xe.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => padded_range(None, map.log_x, 0.0),
    };
    let (y0, y1) = match (ye.first(), ye.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => padded_range(None, map.log_y, 0.0),
    };

    let body = with_title(root, &map.title, sc.title, &sc)?;
    let margin = sc.px(14.0);
    // The marker key takes a strip at the bottom.
    let (bw, bh) = body.dim_in_pixel();
    let key_width = bw as i32 - 2 * margin;
    let key_h = key_height(&body, &sc, &map.key, key_width).min(bh as i32 / 3);
    let (body, key_area) = body.split_vertically(bh as i32 - key_h);
    if key_h > 0 {
        let (kx, ky) = key_area.get_base_pixel();
        draw_key(root, &sc, &map.key, (kx + bw as i32 / 2, ky), key_width)?;
    }
    let (bw, bh) = body.dim_in_pixel();
    let margin_top = margin + (sc.tick / 2.0) as i32;
    let tick = sc.px(8.0);

    // Colour bar geometry.
    let c_axis = Axis::new(v0, v1, map.log_color, tick_target(bh as f64 * 0.7, sc.tick * 2.6));
    let tick_style = text_style(sc.tick);
    let desc_style = text_style(sc.label);
    let c_label_w = c_axis
        .labels()
        .iter()
        .map(|l| text_size(&body, l, &tick_style).0 as i32)
        .max()
        .unwrap_or(0);
    let c_desc = if map.colorbar_label.is_empty() {
        0
    } else {
        text_size(&body, &map.colorbar_label, &desc_style).1 as i32 + sc.px(14.0)
    };
    let c_fmt = c_axis.fmt;
    let c_area = 2 * tick + c_label_w + c_desc + sc.px(8.0);
    let bar_w = sc.px(38.0);
    let cb_gap = sc.px(28.0);
    let cb_total = cb_gap + bar_w + c_area + margin;
    let split = (bw as i32 - cb_total).max(bw as i32 / 2);
    let (main, cbar) = body.split_horizontally(split);

    // Main chart.
    let (mw, mh) = main.dim_in_pixel();
    let x_axis = Axis::new(x0, x1, map.log_x, tick_target(mw as f64 * 0.7, sc.tick * 6.0));
    let y_axis = Axis::new(y0, y1, map.log_y, tick_target(mh as f64 * 0.75, sc.tick * 3.2));
    let (y_area, x_area) = label_areas(&main, &sc, &y_axis, &map.x_label, &map.y_label);
    let (xf, yf) = (x_axis.fmt, y_axis.fmt);
    let mut chart = ChartBuilder::on(&main)
        .margin(margin)
        .margin_top(margin_top)
        .margin_right(sc.px(6.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_axis, y_axis)?;

    let color_of = |v: f64| -> RGBColor {
        if !cell_ok(v) {
            return MISSING;
        }
        let t = if v1 > v0 {
            if map.log_color {
                (v.ln() - v0.ln()) / (v1.ln() - v0.ln())
            } else {
                (v - v0) / (v1 - v0)
            }
        } else {
            0.5
        };
        if vext.is_some_and(|(a, b)| a == b) {
            viridis(0.5)
        } else {
            viridis(t)
        }
    };
    if xs.is_empty() || ys.is_empty() {
        chart.plotting_area().fill(&MISSING)?;
    }
    let mut cells = Vec::with_capacity(xs.len() * ys.len());
    for (jy, &(_, iy)) in ys.iter().enumerate() {
        for (jx, &(_, ix)) in xs.iter().enumerate() {
            cells.push(Rectangle::new(
                [(xe[jx], ye[jy]), (xe[jx + 1], ye[jy + 1])],
                color_of(map.values[iy][ix]).filled(),
            ));
        }
    }
    chart.draw_series(cells)?;

    draw_axes(
        &mut chart,
        &sc,
        (xf, yf),
        (&map.x_label, &map.y_label),
        None,
        tick,
    )?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [(px.start, py.start), (px.end - 1, py.end - 1)],
        BLACK.stroke_width(sc.upx(2.0)),
    ))?;

    // Markers with labels, in absolute pixel coordinates on `root`.
    for m in &map.markers {
        if !valid_coord(m.x, map.log_x) || !valid_coord(m.y, map.log_y) {
            continue;
        }
        let (mx, my) = chart.backend_coord(&(m.x, m.y));
        if !px.contains(&mx) || !py.contains(&my) {
            continue;
        }
        draw_marker(root, &sc, m, (mx, my), (px.start, px.end))?;
    }

    // Colour bar: a strip of 256 colours on the colour axis, ticks on its right.
    let mut cb = ChartBuilder::on(&cbar)
        .margin_top(margin_top)
        .margin_bottom(margin + x_area as i32)
        .margin_left(cb_gap)
        .margin_right(margin)
        .set_label_area_size(LabelAreaPosition::Right, c_area)
        .build_cartesian_2d(Axis::bare(0.0, 1.0), c_axis)?;
    let steps = 256;
    let strip: Vec<_> = {
        let ax = Axis::new(v0, v1, map.log_color, 3);
        (0..steps)
            .map(|k| {
                let (t0, t1) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
                let color = if vext.is_some_and(|(a, b)| a == b) {
                    viridis(0.5)
                } else {
                    viridis((t0 + t1) / 2.0)
                };
                Rectangle::new([(0.0, ax.value_at(t0)), (1.0, ax.value_at(t1))], color.filled())
            })
            .collect()
    };
    cb.draw_series(strip)?;
    let cfmt = move |v: &f64| c_fmt.format(*v);
    {
        let mut mesh = cb.configure_mesh();
        mesh.disable_mesh()
            .disable_x_axis()
            .label_style(text_style(sc.tick))
            .axis_desc_style(text_style(sc.label))
            .y_label_formatter(&cfmt)
            .axis_style(BLACK.stroke_width(sc.upx(2.0)))
            .set_all_tick_mark_size(tick);
        if !map.colorbar_label.is_empty() {
            mesh.y_desc(map.colorbar_label.as_str());
        }
        mesh.draw()?;
    }
    let (cx, cy) = cb.plotting_area().get_pixel_range();
    root.draw(&Rectangle::new(
        [(cx.start, cy.start), (cx.end - 1, cy.end - 1)],
        BLACK.stroke_width(sc.upx(2.0)),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::marker::MarkerShape;
    use crate::output_paths;
    use crate::test_util::{check_outputs, OutDir};
    use crate::PlotError;

    fn demo_heat_map() -> HeatMap {
        let x: Vec<f64> = (0..30).map(|i| 10f64.powf(-1.0 + i as f64 * 0.1)).collect();
        let y: Vec<f64> = (0..20).map(|j| 10f64.powf(-6.0 + j as f64 * 0.15)).collect();
        let values: Vec<Vec<f64>> = y
            .iter()
            .enumerate()
            .map(|(j, yv)| {
                x.iter()
                    .enumerate()
                    .map(|(i, xv)| {
                        if i == 3 && j == 4 {
                            f64::NAN
                        } else if i == 20 && j == 15 {
                            0.0
                        } else {
                            xv * yv.sqrt() * 1e3
                        }
                    })
                    .collect()
            })
            .collect();
        HeatMap {
            title: "Thrust efficiency".into(),
            x_label: "Pitch λ (mm)".into(),
            y_label: "Radius a (m)".into(),
            colorbar_label: "Efficiency η (-)".into(),
            x,
            y,
            values,
            log_x: true,
            log_y: true,
            log_color: true,
            markers: vec![
                Marker {
                    label: "optimum".into(),
                    x: 3.0,
                    y: 1e-4,
                    shape: MarkerShape::Star,
                },
                Marker {
                    label: "E. coli".into(),
                    x: 0.3,
                    y: 1e-5,
                    shape: MarkerShape::Triangle,
                },
                Marker {
                    label: "prototype".into(),
                    x: 70.0,
                    y: 3e-4,
                    shape: MarkerShape::Circle,
                },
                Marker {
                    label: "outside".into(),
                    x: 1e6,
                    y: 1.0,
                    shape: MarkerShape::Circle,
                },
            ],
            key: vec![],
            size: (1200, 900),
        }
    }

    #[test]
    fn heat_map_writes_png_and_svg() {
        let dir = OutDir::new("heat");
        let map = demo_heat_map();
        let stem = dir.path.join("efficiency");
        heat_map(&map, &stem).unwrap();
        check_outputs(
            &stem,
            (1200, 900),
            &[
                "Pitch λ (mm)",
                "Radius a (m)",
                "Efficiency η (-)",
                "optimum",
                "10⁻",
            ],
        );
    }

    #[test]
    fn the_marker_key_is_written_below_the_map() {
        let dir = OutDir::new("heat-key");
        let map = HeatMap {
            key: vec![
                (
                    MarkerShape::Triangle,
                    "bacteria: 1 C. crescentus, 2 E. coli".into(),
                ),
                (MarkerShape::Circle, "the robot".into()),
                (MarkerShape::Star, "grid corners".into()),
            ],
            ..demo_heat_map()
        };
        let stem = dir.path.join("key");
        heat_map(&map, &stem).unwrap();
        check_outputs(
            &stem,
            (1200, 900),
            &[
                "bacteria: 1 C. crescentus, 2 E. coli",
                "the robot",
                "grid corners",
            ],
        );
    }

    #[test]
    fn heat_map_linear_and_edge_cases() {
        let dir = OutDir::new("heat-edge");
        let lin = HeatMap {
            title: "Linear".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            colorbar_label: "value (N)".into(),
            x: vec![3.0, 1.0, 2.0], // unsorted on purpose
            y: vec![-1.0, 1.0],
            values: vec![vec![1.0, 2.0, 3.0], vec![4.0, f64::INFINITY, -6.0]],
            size: (900, 700),
            ..HeatMap::default()
        };
        heat_map(&lin, &dir.path.join("linear")).unwrap();
        check_outputs(&dir.path.join("linear"), (900, 700), &["x (m)", "value (N)"]);

        let single = HeatMap {
            x: vec![5.0],
            y: vec![5.0],
            values: vec![vec![2.0]],
            log_color: true,
            log_x: true,
            ..HeatMap::default()
        };
        heat_map(&single, &dir.path.join("single")).unwrap();

        let flat = HeatMap {
            x: vec![0.0, 1.0],
            y: vec![0.0, 1.0],
            values: vec![vec![7.0; 2]; 2],
            ..HeatMap::default()
        };
        heat_map(&flat, &dir.path.join("flat")).unwrap();

        let all_bad = HeatMap {
            x: vec![1.0, 2.0],
            y: vec![1.0],
            values: vec![vec![f64::NAN, -1.0]],
            log_color: true,
            ..HeatMap::default()
        };
        heat_map(&all_bad, &dir.path.join("all-bad")).unwrap();

        let no_valid_coords = HeatMap {
            x: vec![-1.0, 0.0],
            y: vec![1.0],
            values: vec![vec![1.0, 2.0]],
            log_x: true,
            ..HeatMap::default()
        };
        heat_map(&no_valid_coords, &dir.path.join("no-coords")).unwrap();

        let empty = HeatMap::default();
        heat_map(&empty, &dir.path.join("empty")).unwrap();
    }

    #[test]
    fn heat_map_shape_mismatch_is_an_error() {
        let dir = OutDir::new("heat-bad");
        let bad = HeatMap {
            x: vec![1.0, 2.0],
            y: vec![1.0],
            values: vec![vec![1.0]],
            ..HeatMap::default()
        };
        let err = heat_map(&bad, &dir.path.join("bad")).unwrap_err();
        assert!(format!("{err:#}").contains("row 0"), "{err:#}");
        assert!(
            matches!(
                err,
                PlotError::HeatMapRow {
                    row: 0,
                    len: 1,
                    x_len: 2
                }
            ),
            "{err}"
        );
        let bad_rows = HeatMap {
            x: vec![1.0],
            y: vec![1.0, 2.0],
            values: vec![vec![1.0]],
            ..HeatMap::default()
        };
        let err = heat_map(&bad_rows, &dir.path.join("bad-rows")).unwrap_err();
        assert!(
            matches!(err, PlotError::HeatMapRows { rows: 1, y_len: 2 }),
            "{err}"
        );
        // A ragged grid (the last row short) is caught too, and nothing is written.
        let ragged = HeatMap {
            x: vec![1.0, 2.0],
            y: vec![1.0, 2.0],
            values: vec![vec![1.0, 2.0], vec![3.0]],
            ..HeatMap::default()
        };
        let err = heat_map(&ragged, &dir.path.join("ragged")).unwrap_err();
        assert!(matches!(err, PlotError::HeatMapRow { row: 1, .. }), "{err}");
        for stem in ["bad", "bad-rows", "ragged"] {
            let (png, svg) = output_paths(&dir.path.join(stem));
            assert!(!png.exists() && !svg.exists(), "{stem}");
        }
    }

    #[test]
    fn markers_at_the_edges_and_outside_are_drawn_or_skipped() {
        let dir = OutDir::new("heat-markers");
        let shapes = [MarkerShape::Triangle, MarkerShape::Circle, MarkerShape::Star];
        let markers = [
            (0.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (f64::NAN, 0.5),
            (5.0, 5.0),
        ]
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| Marker {
            label: if i % 2 == 0 {
                format!("a long marker label {i}")
            } else {
                String::new()
            },
            x,
            y,
            shape: shapes[i % 3],
        })
        .collect();
        let map = HeatMap {
            x: vec![0.0, 0.5, 1.0],
            y: vec![0.0, 1.0],
            values: vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]],
            markers,
            size: (640, 480),
            ..HeatMap::default()
        };
        let stem = dir.path.join("markers");
        heat_map(&map, &stem).unwrap();
        check_outputs(
            &stem,
            (640, 480),
            &["a long marker label 0", "a long marker label 4"],
        );
    }
}
