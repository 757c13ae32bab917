//! Quiver figures: grids of [`QuiverPanel`]s, each with outlines and [`Arrow`]s drawn with
//! equal aspect ratio (light arrows first, emphasised ones on top). The panels of one figure
//! share their scales: every panel shows the box around the data of all of them, so that
//! lengths compare across panels.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{draw_axes, extent, label_areas, tick_target, valid_runs, Axis};
use crate::error::{DrawError, Result};
use crate::render::{render, Figure};
use crate::style::{with_title, Scale, GRID_LIGHT};

/// One arrow of a [`QuiverPanel`], from `(x, y)` to `(x + dx, y + dy)` in plot units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Arrow {
    /// Tail x.
    pub x: f64,
    /// Tail y.
    pub y: f64,
    /// X extent (already scaled to plot units by the caller).
    pub dx: f64,
    /// Y extent (already scaled to plot units by the caller).
    pub dy: f64,
    /// `true` for the emphasised (dark, thick) arrow, e.g. a resultant; others are light.
    pub emphasis: bool,
}

/// One panel of a [`quiver_panels`] figure: outlines plus arrows, drawn with equal aspect.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct QuiverPanel {
    /// Panel title (empty: none).
    pub title: String,
    /// Outlines (e.g. filament centre-lines projected on the panel plane).
    pub polylines: Vec<Vec<(f64, f64)>>,
    /// Arrows; light ones are drawn first, emphasised ones on top.
    pub arrows: Vec<Arrow>,
    /// X-axis label, with units.
    pub x_label: String,
    /// Y-axis label, with units.
    pub y_label: String,
}

/// Writes `<stem>.png` and `<stem>.svg` with `panels` laid out in a grid of `columns`
/// columns (row by row), each panel with equal aspect ratio and the same axes (the box around
/// the data of every panel), in a figure of `size` pixels.
pub fn quiver_panels(panels: &[QuiverPanel], columns: usize, stem: &Path, size: (u32, u32)) -> Result<()> {
    render(stem, size, &PanelGrid { panels, columns })
}

/// The panels of one figure and the number of columns they are laid out in.
struct PanelGrid<'a> {
    panels: &'a [QuiverPanel],
    columns: usize,
}

impl Figure for PanelGrid<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        draw_quiver_panels(root, self.panels, self.columns)
    }
}

/// Rows and columns of the grid for `n` panels in (at most) `columns` columns: at least
/// one column, and no more columns than panels.
fn grid_shape(n: usize, columns: usize) -> (usize, usize) {
    if n == 0 {
        return (0, 0);
    }
    let cols = columns.clamp(1, n);
    (n.div_ceil(cols), cols)
}

fn draw_quiver_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[QuiverPanel],
    columns: usize,
) -> Result<(), DrawError> {
    root.fill(&WHITE)?;
    if panels.is_empty() {
        return Ok(());
    }
    let areas = root.split_evenly(grid_shape(panels.len(), columns));
    let shared = shared_frame(panels);
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_quiver_panel(area, panel, &shared)?;
    }
    Ok(())
}

/// The data box of a panel, padded, before the equal-aspect widening.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frame {
    /// `(x0, x1)`.
    x: (f64, f64),
    /// `(y0, y1)`.
    y: (f64, f64),
    /// Centre of the data.
    centre: (f64, f64),
}

/// The box around the outlines, arrow tails and tips of `p` (non-finite points skipped),
/// padded by 8 % of its larger side and at least 5 % of it wide in each direction.
fn frame(p: &QuiverPanel) -> Frame {
    let mut pts: Vec<(f64, f64)> = p.polylines.iter().flatten().copied().collect();
    for a in &p.arrows {
        pts.push((a.x, a.y));
        pts.push((a.x + a.dx, a.y + a.dy));
    }
    pts.retain(|(x, y)| x.is_finite() && y.is_finite());
    let ex = extent(pts.iter().map(|p| p.0), false);
    let ey = extent(pts.iter().map(|p| p.1), false);
    let (x0, x1, y0, y1) = match (ex, ey) {
        (Some((a, b)), Some((c, d))) => (a, b, c, d),
        _ => (-1.0, 1.0, -1.0, 1.0),
    };
    let mut span = (x1 - x0).max(y1 - y0);
    if !(span.is_finite() && span > 0.0) {
        let m = x0.abs().max(y0.abs());
        span = if m > 0.0 { 0.2 * m } else { 1.0 };
    }
    let pad = 0.08 * span;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let half_x = ((x1 - x0) / 2.0).max(span * 0.05) + pad;
    let half_y = ((y1 - y0) / 2.0).max(span * 0.05) + pad;
    Frame {
        x: (cx - half_x, cx + half_x),
        y: (cy - half_y, cy + half_y),
        centre: (cx, cy),
    }
}

/// The box around the frames of all `panels` (their union), centred on its middle.
fn shared_frame(panels: &[QuiverPanel]) -> Frame {
    let frames: Vec<Frame> = panels.iter().map(frame).collect();
    let lo = |f: fn(&Frame) -> f64| frames.iter().map(f).fold(f64::INFINITY, f64::min);
    let hi = |f: fn(&Frame) -> f64| frames.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1) = (lo(|f| f.x.0), hi(|f| f.x.1));
    let (y0, y1) = (lo(|f| f.y.0), hi(|f| f.y.1));
    if !(x0 < x1 && y0 < y1) {
        return frame(&QuiverPanel::default());
    }
    Frame {
        x: (x0, x1),
        y: (y0, y1),
        centre: ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
    }
}

fn draw_quiver_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &QuiverPanel,
    shared: &Frame,
) -> Result<(), DrawError> {
    let (w, h) = area.dim_in_pixel();
    let sc = Scale::new((w as f64 / 600.0).min(h as f64 / 520.0));
    let body = with_title(area, &p.title, sc.title * 0.85, &sc)?;

    // Data bounds: outlines, arrow tails and tips of every panel.
    let Frame {
        x: (x0, x1),
        y: (y0, y1),
        centre: (cx, cy),
    } = *shared;

    // Label areas from the provisional ticks, plus room for one more character.
    let (bw, bh) = body.dim_in_pixel();
    let xt = tick_target(bw as f64 * 0.7, sc.tick * 5.5);
    let yt = tick_target(bh as f64 * 0.7, sc.tick * 3.0);
    let (mut y_area, x_area) = label_areas(&body, &sc, &Axis::new(y0, y1, false, yt), &p.x_label, &p.y_label);
    y_area += sc.upx(14.0);
    let margin = sc.px(12.0);
    let build = |xa: Axis, ya: Axis| {
        ChartBuilder::on(&body)
            .margin(margin)
            .margin_top(margin + (sc.tick / 2.0) as i32)
            .margin_right(sc.px(28.0))
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(xa, ya)
    };

    // Equal aspect: widen the range in the direction with spare room.
    let (pw, ph) = build(Axis::bare(x0, x1), Axis::bare(y0, y1))?
        .plotting_area()
        .dim_in_pixel();
    let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
    let k = ((x1 - x0) / pw).max((y1 - y0) / ph);
    let (hx, hy) = (k * pw / 2.0, k * ph / 2.0);
    let x_axis = Axis::new(cx - hx, cx + hx, false, xt);
    let y_axis = Axis::new(cy - hy, cy + hy, false, yt);
    let (xf, yf) = (x_axis.fmt, y_axis.fmt);
    let mut chart = build(x_axis, y_axis)?;

    draw_axes(
        &mut chart,
        &sc,
        (xf, yf),
        (&p.x_label, &p.y_label),
        Some((GRID_LIGHT.stroke_width(sc.upx(1.0)), TRANSPARENT.stroke_width(0))),
        sc.px(8.0),
    )?;

    let outline = RGBColor(70, 70, 70).stroke_width(sc.upx(2.5));
    for line in &p.polylines {
        let runs = valid_runs(line, false, false);
        chart.draw_series(runs.into_iter().map(|r| PathElement::new(r, outline)))?;
    }

    // Arrows: light ones first, the emphasised ones on top. Heads are sized in pixels
    // (k = plot units per pixel, equal on both axes) but never longer than 40 % of the arrow.
    for emphasis in [false, true] {
        let (color, width, head_px) = if emphasis {
            (RGBColor(20, 20, 20), sc.upx(4.5), 24.0)
        } else {
            (RGBColor(140, 165, 200), sc.upx(2.5), 18.0)
        };
        for a in p.arrows.iter().filter(|a| a.emphasis == emphasis) {
            let len = a.dx.hypot(a.dy);
            let ok = len.is_finite() && len > 0.0 && a.x.is_finite() && a.y.is_finite();
            if !ok {
                continue;
            }
            let (ux, uy) = (a.dx / len, a.dy / len);
            let head = (sc.s * head_px * k).min(0.4 * len);
            let half = 0.42 * head;
            let tip = (a.x + a.dx, a.y + a.dy);
            let base = (tip.0 - ux * head, tip.1 - uy * head);
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(a.x, a.y), base],
                color.stroke_width(width),
            )))?;
            chart.draw_series(std::iter::once(Polygon::new(
                vec![
                    tip,
                    (base.0 - uy * half, base.1 + ux * half),
                    (base.0 + uy * half, base.1 - ux * half),
                ],
                color.filled(),
            )))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output_paths;
    use crate::test_util::{check_outputs, OutDir};

    fn demo_quiver() -> Vec<QuiverPanel> {
        let helix = |phase: f64, y0: f64| -> Vec<(f64, f64)> {
            (0..=80)
                .map(|i| {
                    let s = i as f64 / 80.0;
                    (
                        1.0 + 4.0 * s,
                        y0 + 0.3 * (2.0 * std::f64::consts::PI * 2.0 * s + phase).sin(),
                    )
                })
                .collect()
        };
        let head: Vec<(f64, f64)> = vec![(-1.0, -0.6), (1.0, -0.6), (1.0, 0.6), (-1.0, 0.6), (-1.0, -0.6)];
        let mut arrows: Vec<Arrow> = (0..8)
            .map(|i| Arrow {
                x: 1.0 + i as f64 * 0.5,
                y: 0.0,
                dx: -0.3,
                dy: 0.2 * (i as f64).cos(),
                emphasis: false,
            })
            .collect();
        arrows.push(Arrow {
            x: 0.0,
            y: 0.0,
            dx: -2.0,
            dy: 0.3,
            emphasis: true,
        });
        vec![
            QuiverPanel {
                title: "Side view (x-z)".into(),
                polylines: vec![head.clone(), helix(0.0, 0.0)],
                arrows: arrows.clone(),
                x_label: "x (mm)".into(),
                y_label: "z (mm)".into(),
            },
            QuiverPanel {
                title: "Top view (x-y)".into(),
                polylines: vec![head, helix(1.0, 0.8), helix(2.0, -0.8)],
                arrows,
                x_label: "x (mm)".into(),
                y_label: "y (mm)".into(),
            },
            QuiverPanel {
                title: "Degenerate".into(),
                polylines: vec![vec![(f64::NAN, 1.0)], vec![]],
                arrows: vec![
                    Arrow {
                        x: 1.0,
                        y: 1.0,
                        dx: 0.0,
                        dy: 0.0,
                        emphasis: true,
                    },
                    Arrow {
                        x: f64::NAN,
                        y: 1.0,
                        dx: 1.0,
                        dy: 0.0,
                        emphasis: false,
                    },
                ],
                x_label: "y (mm)".into(),
                y_label: "z (mm)".into(),
            },
        ]
    }

    #[test]
    fn quiver_panels_write_png_and_svg() {
        let dir = OutDir::new("quiver");
        let stem = dir.path.join("forces");
        quiver_panels(&demo_quiver(), 2, &stem, (1400, 1200)).unwrap();
        check_outputs(&stem, (1400, 1200), &["x (mm)", "z (mm)", "Top view (x-y)"]);
    }

    #[test]
    fn quiver_edge_cases() {
        let dir = OutDir::new("quiver-edge");
        quiver_panels(&[], 3, &dir.path.join("none"), (600, 400)).unwrap();
        let (png, svg) = output_paths(&dir.path.join("none"));
        assert!(png.exists() && svg.exists());
        let one = vec![QuiverPanel::default()];
        quiver_panels(&one, 0, &dir.path.join("one"), (600, 600)).unwrap();
        quiver_panels(&demo_quiver(), 10, &dir.path.join("wide"), (1800, 600)).unwrap();
    }

    #[test]
    fn grid_shapes() {
        assert_eq!(grid_shape(0, 3), (0, 0));
        assert_eq!(grid_shape(1, 0), (1, 1));
        assert_eq!(grid_shape(3, 10), (1, 3));
        assert_eq!(grid_shape(4, 4), (1, 4));
        assert_eq!(grid_shape(5, 2), (3, 2));
        assert_eq!(grid_shape(8, 3), (3, 3));
    }

    fn assert_close(a: (f64, f64), b: (f64, f64)) {
        assert!(
            (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
            "{a:?} != {b:?}"
        );
    }

    #[test]
    fn frames_pad_the_data() {
        let outline = |pts: Vec<(f64, f64)>| QuiverPanel {
            polylines: vec![pts],
            ..QuiverPanel::default()
        };
        // Padded by 8 % of the larger side.
        let f = frame(&outline(vec![(0.0, 0.0), (4.0, 2.0)]));
        assert_close(f.centre, (2.0, 1.0));
        assert_close(f.x, (-0.32, 4.32));
        assert_close(f.y, (-0.32, 2.32));
        // A flat outline still gets 5 % of the span in height.
        let f = frame(&outline(vec![(0.0, 0.0), (10.0, 0.0)]));
        assert_close(f.x, (-0.8, 10.8));
        assert_close(f.y, (-1.3, 1.3));
        // A single point: a span of 20 % of its distance from the origin, else of 1.
        let f = frame(&outline(vec![(5.0, 5.0)]));
        assert_close(f.x, (4.87, 5.13));
        let f = frame(&outline(vec![(0.0, 0.0)]));
        assert_close(f.y, (-0.13, 0.13));
        // Nothing valid: the box -1..1.
        let f = frame(&outline(vec![(f64::NAN, 1.0)]));
        assert_close(f.x, (-1.16, 1.16));
        assert_close(f.y, (-1.16, 1.16));
    }

    #[test]
    fn panels_share_one_frame() {
        let outline = |pts: Vec<(f64, f64)>| QuiverPanel {
            polylines: vec![pts],
            ..QuiverPanel::default()
        };
        let a = outline(vec![(0.0, 0.0), (4.0, 2.0)]);
        let b = outline(vec![(-10.0, 1.0), (-6.0, 3.0)]);
        let f = shared_frame(&[a.clone(), b.clone()]);
        let (fa, fb) = (frame(&a), frame(&b));
        assert_close(f.x, (fb.x.0, fa.x.1));
        assert_close(f.y, (fa.y.0, fb.y.1));
        assert_close(f.centre, ((fb.x.0 + fa.x.1) / 2.0, (fa.y.0 + fb.y.1) / 2.0));
        let one = shared_frame(&[a]);
        assert_close(one.x, fa.x);
        assert_close(one.y, fa.y);
        assert_close(one.centre, fa.centre);
        assert_eq!(shared_frame(&[]), frame(&QuiverPanel::default()));
    }

    #[test]
    fn frames_hold_arrow_tails_and_tips() {
        let arrow = |x, y, dx, dy| Arrow {
            x,
            y,
            dx,
            dy,
            emphasis: false,
        };
        let p = QuiverPanel {
            arrows: vec![arrow(0.0, 0.0, 2.0, 2.0), arrow(f64::NAN, 0.0, 50.0, 0.0)],
            ..QuiverPanel::default()
        };
        let f = frame(&p);
        assert_close(f.centre, (1.0, 1.0));
        assert_close(f.x, (-0.16, 2.16));
        assert_close(f.y, (-0.16, 2.16));
    }
}
