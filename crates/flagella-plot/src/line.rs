//! Line plots: [`LinePlot`] and its [`Series`], drawn as lines, dashes, faint lines or points
//! on linear or logarithmic axes, with a legend that covers no data (see `legend.rs`).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{draw_axes, extent, label_areas, padded_range, tick_target, valid_coord, valid_runs, Axis};
use crate::error::{DrawError, Result};
use crate::legend::{self, Corner, Entry, Footprint, Placement};
use crate::render::{render, Figure};
use crate::style::{with_title, Scale, Style, GRID_BOLD, GRID_LIGHT, PALETTE};
use crate::ticks::TickFormat;

/// One data series of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: String,
    /// The `(x, y)` points, in drawing order. Non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn.
    pub style: Style,
    /// Index into the palette (Tableau 10, cyclic); `None`: the series' position in the plot.
    /// Give a trace and its fit or steady-state line the same index to share a colour.
    pub color: Option<usize>,
}

impl Series {
    /// A series with the given label, points and style, coloured by its position.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            label: label.into(),
            points,
            style,
            color: None,
        }
    }

    /// The same series in palette colour `index` (cyclic).
    pub fn with_color(mut self, index: usize) -> Self {
        self.color = Some(index);
        self
    }
}

/// An x-y plot of one or more series, optionally on logarithmic axes.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Figure title (empty: none).
    pub title: String,
    /// X-axis label, with units.
    pub x_label: String,
    /// Y-axis label, with units.
    pub y_label: String,
    /// The series; colours follow their order unless a series sets its own.
    pub series: Vec<Series>,
    /// Logarithmic x axis (points with `x <= 0` are skipped).
    pub log_x: bool,
    /// Logarithmic y axis (points with `y <= 0` are skipped).
    pub log_y: bool,
    /// Size in pixels `(width, height)` of the PNG (and of the SVG canvas).
    pub size: (u32, u32),
}

impl Default for LinePlot {
    fn default() -> Self {
        Self {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            series: Vec::new(),
            log_x: false,
            log_y: false,
            size: (1200, 800),
        }
    }
}

/// Writes `<stem>.png` and `<stem>.svg` with an x-y plot of `plot.series`.
pub fn line_plot(plot: &LinePlot, stem: &Path) -> Result<()> {
    render(stem, plot.size, plot)
}

impl Figure for LinePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        draw_line_plot(root, self)
    }
}

impl LinePlot {
    /// The colour of series `i`.
    fn color(&self, i: usize) -> RGBColor {
        let k = self.series.get(i).and_then(|s| s.color).unwrap_or(i);
        PALETTE[k % PALETTE.len()]
    }

    /// The legend rows: the labelled series, in order.
    fn legend_entries(&self) -> Vec<Entry> {
        self.series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .map(|(i, s)| Entry {
                label: s.label.clone(),
                style: s.style,
                color: self.color(i),
            })
            .collect()
    }

    /// The x and y axes over `ranges`, with ticks for an area of `width` x `height` pixels.
    fn axes(
        &self,
        ((x0, x1), (y0, y1)): ((f64, f64), (f64, f64)),
        sc: &Scale,
        width: u32,
        height: u32,
    ) -> (Axis, Axis) {
        (
            Axis::new(
                x0,
                x1,
                self.log_x,
                tick_target(width as f64 * 0.75, sc.tick * 6.0),
            ),
            Axis::new(
                y0,
                y1,
                self.log_y,
                tick_target(height as f64 * 0.75, sc.tick * 3.2),
            ),
        )
    }

    /// Every series in fractions of the axes `x`, `y`; markers of `radius` fractions.
    fn footprint(&self, x: &Axis, y: &Axis, radius: (f64, f64)) -> Footprint {
        let mut f = Footprint {
            radius,
            ..Footprint::default()
        };
        for s in &self.series {
            for run in valid_runs(&s.points, self.log_x, self.log_y) {
                let frac: Vec<(f64, f64)> = run.iter().map(|p| (x.fraction(p.0), y.fraction(p.1))).collect();
                if matches!(s.style, Style::Points | Style::LinePoints) {
                    f.points.extend(frac.iter().copied());
                }
                if !matches!(s.style, Style::Points) {
                    f.lines.push(frac);
                }
            }
        }
        f
    }
}

/// A line plot's chart on `area`, with the tick formats of its x and y axes.
type Chart<'a, DB> = (
    ChartContext<'a, DB, Cartesian2d<Axis, Axis>>,
    (TickFormat, TickFormat),
);

/// The axes over `ranges` with ticks for a `width` x `height` area, and the chart built on
/// `area` with them (and the tick formats of its two axes).
fn build_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    plot: &LinePlot,
    sc: &Scale,
    ranges: ((f64, f64), (f64, f64)),
) -> Result<Chart<'a, DB>, DrawError> {
    let (bw, bh) = area.dim_in_pixel();
    let (x_axis, y_axis) = plot.axes(ranges, sc, bw, bh);
    let (y_area, x_area) = label_areas(area, sc, &y_axis, &plot.x_label, &plot.y_label);
    let fmt = (x_axis.fmt, y_axis.fmt);
    let chart = ChartBuilder::on(area)
        .margin(sc.px(14.0))
        .margin_top(sc.px(14.0) + (sc.tick / 2.0) as i32)
        .margin_right(sc.px(44.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_axis, y_axis)?;
    Ok((chart, fmt))
}

fn draw_line_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &LinePlot,
) -> Result<(), DrawError> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let sc = Scale::for_figure(w, h);
    let (lx, ly) = (plot.log_x, plot.log_y);

    let all_points = || {
        plot.series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(move |(x, y)| valid_coord(*x, lx) && valid_coord(*y, ly))
    };
    let (x0, x1) = padded_range(extent(all_points().map(|p| p.0), lx), lx, 0.03);
    let (y0, y1) = padded_range(extent(all_points().map(|p| p.1), ly), ly, 0.05);

    let body = with_title(root, &plot.title, sc.title, &sc)?;
    let ranges = ((x0, x1), (y0, y1));
    let axes = |width: u32, height: u32| plot.axes(ranges, &sc, width, height);

    // The legend: inside, in a corner whose box meets no data, else outside on the right.
    let entries = plot.legend_entries();
    let (lw, lh) = legend::measure(&body, &entries, &sc);
    let inset = sc.px(12.0);
    let (bw, bh) = body.dim_in_pixel();
    let placement = if entries.is_empty() {
        None
    } else {
        let (pw, ph) = build_chart(&body, plot, &sc, ranges)?
            .0
            .plotting_area()
            .dim_in_pixel();
        let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
        let (x_axis, y_axis) = axes(bw, bh);
        let r = sc.px(6.0) as f64;
        let footprint = plot.footprint(&x_axis, &y_axis, (r / pw, r / ph));
        Some(footprint.placement(
            (lw as f64 / pw, lh as f64 / ph),
            (inset as f64 / pw, inset as f64 / ph),
        ))
    };
    // Outside: the axes give up the legend's width (their right margin stays as the gap).
    let outside_gap = sc.px(24.0);
    let chart_area = match placement {
        Some(Placement::Outside) => {
            let keep = (bw as i32 - lw - sc.px(8.0)).max(bw as i32 / 2);
            body.split_horizontally(keep).0
        }
        _ => body.clone(),
    };
    let (mut chart, (xf, yf)) = build_chart(&chart_area, plot, &sc, ranges)?;
    draw_axes(
        &mut chart,
        &sc,
        (xf, yf),
        (&plot.x_label, &plot.y_label),
        Some((
            GRID_BOLD.stroke_width(sc.upx(1.0)),
            GRID_LIGHT.stroke_width(sc.upx(1.0)),
        )),
        sc.px(8.0),
    )?;

    let radius = sc.px(6.0);
    let dash = sc.px(14.0);
    let gap = sc.px(9.0);
    // Faint series first, under the others.
    let order = (0..plot.series.len())
        .filter(|&i| plot.series[i].style == Style::Faint)
        .chain((0..plot.series.len()).filter(|&i| plot.series[i].style != Style::Faint));
    for i in order {
        let s = &plot.series[i];
        let color = plot.color(i);
        let runs = valid_runs(&s.points, lx, ly);
        let line = s.style.line_style(color, &sc);
        match s.style {
            Style::Line | Style::LinePoints | Style::Faint => {
                chart.draw_series(runs.iter().map(|r| PathElement::new(r.clone(), line)))?;
            }
            Style::Dashed => {
                for r in &runs {
                    chart.draw_series(DashedLineSeries::new(r.iter().copied(), dash, gap, line))?;
                }
            }
            Style::Points => {}
        }
        if matches!(s.style, Style::Points | Style::LinePoints) {
            chart.draw_series(
                runs.iter()
                    .flatten()
                    .map(|p| Circle::new(*p, radius, color.filled())),
            )?;
        }
    }

    // The legend, in absolute pixels of `root` (the plotting area's range is absolute).
    let (px, py) = chart.plotting_area().get_pixel_range();
    let corner = |c: Corner| match c {
        Corner::UpperRight => (px.end - inset - lw, py.start + inset),
        Corner::UpperLeft => (px.start + inset, py.start + inset),
        Corner::LowerRight => (px.end - inset - lw, py.end - inset - lh),
        Corner::LowerLeft => (px.start + inset, py.end - inset - lh),
    };
    let at = match placement {
        None => return Ok(()),
        Some(Placement::Inside(c)) => corner(c),
        Some(Placement::Outside) => (px.end + outside_gap, py.start),
    };
    legend::draw(root, &entries, &sc, at)
}

#[cfg(test)]
mod tests;
