//! Line plots: [`LinePlot`] and its [`Series`], drawn as lines, dashes or points on linear
//! or logarithmic axes, with a legend placed in the emptiest corner.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::axis::{extent, label_areas, padded_range, tick_target, valid_coord, valid_runs, Axis};
use crate::error::{DrawError, Result};
use crate::render::{render, Figure};
use crate::style::{text_style, with_title, Scale, Style, GRID_BOLD, GRID_LIGHT, PALETTE};

/// One data series of a [`LinePlot`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: String,
    /// The `(x, y)` points, in drawing order. Non-finite points break the line.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn.
    pub style: Style,
}

impl Series {
    /// A series with the given label, points and style.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Self {
            label: label.into(),
            points,
            style,
        }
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
    /// The series; colours follow their order.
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
    let (bw, bh) = body.dim_in_pixel();
    let x_axis = Axis::new(x0, x1, lx, tick_target(bw as f64 * 0.75, sc.tick * 6.0));
    let y_axis = Axis::new(y0, y1, ly, tick_target(bh as f64 * 0.75, sc.tick * 3.2));
    let (y_area, x_area) = label_areas(&body, &sc, &y_axis, &plot.x_label, &plot.y_label);
    let (xf, yf) = (x_axis.fmt, y_axis.fmt);

    // Legend corner: the one with the least data under it (computed in axis fractions).
    let legend_pos = legend_corner(plot, &x_axis, &y_axis);

    let mut chart = ChartBuilder::on(&body)
        .margin(sc.px(14.0))
        .margin_top(sc.px(14.0) + (sc.tick / 2.0) as i32)
        .margin_right(sc.px(44.0))
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x_axis, y_axis)?;

    let xfmt = move |v: &f64| xf.format(*v);
    let yfmt = move |v: &f64| yf.format(*v);
    {
        let mut mesh = chart.configure_mesh();
        mesh.label_style(text_style(sc.tick))
            .axis_desc_style(text_style(sc.label))
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .bold_line_style(GRID_BOLD.stroke_width(sc.upx(1.0)))
            .light_line_style(GRID_LIGHT.stroke_width(sc.upx(1.0)))
            .axis_style(BLACK.stroke_width(sc.upx(2.0)))
            .set_all_tick_mark_size(sc.px(8.0));
        if !plot.x_label.is_empty() {
            mesh.x_desc(plot.x_label.as_str());
        }
        if !plot.y_label.is_empty() {
            mesh.y_desc(plot.y_label.as_str());
        }
        mesh.draw()?;
    }

    let lw = sc.upx(3.0);
    let radius = sc.px(6.0);
    let dash = sc.px(14.0);
    let gap = sc.px(9.0);
    let glyph = sc.px(48.0);
    let mut any_label = false;
    for (i, s) in plot.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let runs = valid_runs(&s.points, lx, ly);
        let line = color.stroke_width(lw);
        match s.style {
            Style::Line | Style::LinePoints => {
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
        if s.label.is_empty() {
            continue;
        }
        any_label = true;
        let anno = chart.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?;
        anno.label(s.label.as_str());
        match s.style {
            Style::Line => {
                anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + glyph, y)], line));
            }
            Style::Points => {
                anno.legend(move |(x, y)| Circle::new((x + glyph / 2, y), radius, color.filled()));
            }
            Style::LinePoints => {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (glyph, 0)], line)
                        + Circle::new((glyph / 2, 0), radius, color.filled())
                });
            }
            Style::Dashed => {
                anno.legend(move |(x, y)| {
                    let d = (glyph - gap) / 2;
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (d, 0)], line)
                        + PathElement::new(vec![(glyph - d, 0), (glyph, 0)], line)
                });
            }
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .position(legend_pos)
            .background_style(WHITE.mix(0.88))
            .border_style(RGBColor(120, 120, 120).stroke_width(1))
            .label_font(text_style(sc.legend))
            .legend_area_size(glyph + sc.px(12.0))
            .margin(sc.upx(12.0))
            .draw()?;
    }
    Ok(())
}

/// The corner (upper right, upper left, lower right, lower left, in that preference)
/// whose legend-sized box covers the fewest data points and line samples.
fn legend_corner(plot: &LinePlot, x: &Axis, y: &Axis) -> SeriesLabelPosition {
    let (bw, bh) = (0.35, 0.1 + 0.075 * plot.series.len() as f64);
    let corners = [
        (SeriesLabelPosition::UpperRight, (1.0 - bw, 1.0), (1.0 - bh, 1.0)),
        (SeriesLabelPosition::UpperLeft, (0.0, bw), (1.0 - bh, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - bw, 1.0), (0.0, bh)),
        (SeriesLabelPosition::LowerLeft, (0.0, bw), (0.0, bh)),
    ];
    let mut counts = [0usize; 4];
    let mut count = |u: f64, v: f64| {
        for (c, (_, (u0, u1), (v0, v1))) in counts.iter_mut().zip(corners.iter()) {
            if u >= *u0 && u <= *u1 && v >= *v0 && v <= *v1 {
                *c += 1;
            }
        }
    };
    for s in &plot.series {
        for run in valid_runs(&s.points, plot.log_x, plot.log_y) {
            let frac: Vec<(f64, f64)> = run.iter().map(|p| (x.fraction(p.0), y.fraction(p.1))).collect();
            for (u, v) in &frac {
                count(*u, *v);
            }
            if !matches!(s.style, Style::Points) {
                for seg in frac.windows(2) {
                    for k in 1..10 {
                        let t = k as f64 / 10.0;
                        count(
                            seg[0].0 + t * (seg[1].0 - seg[0].0),
                            seg[0].1 + t * (seg[1].1 - seg[0].1),
                        );
                    }
                }
            }
        }
    }
    let best = (0..4).min_by_key(|&i| (counts[i], i)).unwrap_or(0);
    match best {
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        3 => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::UpperRight,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output_paths;
    use crate::test_util::{check_outputs, OutDir};
    use crate::PlotError;

    fn demo_line_plot() -> LinePlot {
        let f: Vec<f64> = (0..60).map(|i| 0.5 + i as f64 * 0.25).collect();
        LinePlot {
            title: "Swimming speed against actuation frequency".into(),
            x_label: "Frequency f (Hz)".into(),
            y_label: "Speed U (mm/s)".into(),
            series: vec![
                Series::new(
                    "RSS, 3 flagella",
                    f.iter().map(|x| (*x, 0.8 * x)).collect(),
                    Style::Line,
                ),
                Series::new(
                    "RFT",
                    f.iter().map(|x| (*x, 0.7 * x + 0.3 * x.sin())).collect(),
                    Style::Dashed,
                ),
                Series::new(
                    "Experiment",
                    f.iter().step_by(6).map(|x| (*x, 0.75 * x + 0.4)).collect(),
                    Style::Points,
                ),
                Series::new(
                    "Single flagellum",
                    f.iter().step_by(4).map(|x| (*x, 0.3 * x)).collect(),
                    Style::LinePoints,
                ),
            ],
            ..LinePlot::default()
        }
    }

    #[test]
    fn line_plot_writes_png_and_svg() {
        let dir = OutDir::new("line");
        let plot = demo_line_plot();
        let stem = dir.path.join("speed");
        line_plot(&plot, &stem).unwrap();
        check_outputs(&stem, (1200, 800), &["Frequency f (Hz)", "Speed U (mm/s)", "RFT"]);
    }

    #[test]
    fn line_plot_log_axes_skip_invalid_points() {
        let dir = OutDir::new("line-log");
        let mut pts: Vec<(f64, f64)> = (0..40)
            .map(|i| {
                let x = 10f64.powf(-3.0 + i as f64 * 0.15);
                (x, 2e-6 * x.powf(1.5))
            })
            .collect();
        pts.insert(5, (f64::NAN, 1.0));
        pts.insert(9, (0.0, 1.0));
        pts.insert(12, (1.0, -3.0));
        pts.push((f64::INFINITY, 1.0));
        let plot = LinePlot {
            title: "Convergence".into(),
            x_label: "Segment length (m)".into(),
            y_label: "Relative error".into(),
            series: vec![Series::new("error", pts, Style::LinePoints)],
            log_x: true,
            log_y: true,
            size: (1000, 700),
        };
        let stem = dir.path.join("log.v1"); // a dot in the stem is kept
        line_plot(&plot, &stem).unwrap();
        check_outputs(
            &stem,
            (1000, 700),
            &["Segment length (m)", "Relative error", "10⁻³"],
        );
        assert!(dir.path.join("log.v1.png").exists());
    }

    #[test]
    fn line_plot_edge_cases_do_not_panic() {
        let dir = OutDir::new("line-edge");
        let cases: Vec<(&str, Vec<Series>, bool, bool)> = vec![
            ("no-series", vec![], false, false),
            (
                "empty-series",
                vec![Series::new("nothing", vec![], Style::Line)],
                true,
                false,
            ),
            (
                "single",
                vec![Series::new("one", vec![(2.0, 3.0)], Style::Points)],
                false,
                false,
            ),
            (
                "single-log",
                vec![Series::new("one", vec![(2.0, 3.0)], Style::Line)],
                true,
                true,
            ),
            (
                "flat",
                vec![Series::new(
                    "flat",
                    (0..10).map(|i| (i as f64, 5.0)).collect(),
                    Style::Dashed,
                )],
                false,
                true,
            ),
            (
                "zero-flat",
                vec![Series::new(
                    "",
                    (0..10).map(|_| (0.0, 0.0)).collect(),
                    Style::LinePoints,
                )],
                false,
                false,
            ),
            (
                "all-nan",
                vec![Series::new("nan", vec![(f64::NAN, f64::NAN); 3], Style::Line)],
                false,
                false,
            ),
            (
                "all-nonpositive-log",
                vec![Series::new("neg", vec![(-1.0, -2.0), (0.0, 0.0)], Style::Line)],
                true,
                true,
            ),
            (
                "tiny-values",
                vec![Series::new(
                    "tiny",
                    (0..10).map(|i| (i as f64 * 1e-7, 3e-9 * i as f64)).collect(),
                    Style::Line,
                )],
                false,
                false,
            ),
            (
                "narrow-log",
                vec![Series::new("narrow", vec![(2.0, 2.1), (2.5, 2.3)], Style::Line)],
                true,
                true,
            ),
        ];
        for (name, series, log_x, log_y) in cases {
            let plot = LinePlot {
                title: name.into(),
                x_label: "x (m)".into(),
                y_label: "y (s)".into(),
                series,
                log_x,
                log_y,
                size: (800, 600),
            };
            let stem = dir.path.join(name);
            line_plot(&plot, &stem).unwrap_or_else(|e| panic!("{name}: {e:#}"));
            let (png, svg) = output_paths(&stem);
            assert!(png.exists() && svg.exists(), "{name}");
        }
    }

    #[test]
    fn bad_sizes_are_errors() {
        let dir = OutDir::new("bad-size");
        let plot = LinePlot {
            size: (0, 0),
            ..LinePlot::default()
        };
        let err = line_plot(&plot, &dir.path.join("zero")).unwrap_err();
        assert!(
            matches!(
                err,
                PlotError::Size {
                    width: 0,
                    height: 0,
                    ..
                }
            ),
            "{err}"
        );
        assert!(!output_paths(&dir.path.join("zero")).0.exists());
    }

    #[test]
    fn nan_and_empty_data_render_both_files() {
        let dir = OutDir::new("line-nan");
        let gappy: Vec<(f64, f64)> = (0..20)
            .map(|i| {
                let x = i as f64;
                (x, if i % 5 == 2 { f64::NAN } else { x.sin() })
            })
            .collect();
        for (name, log) in [("linear", false), ("log", true)] {
            let plot = LinePlot {
                title: "Gaps".into(),
                x_label: "t (s)".into(),
                y_label: "y (m)".into(),
                series: vec![
                    Series::new("gappy", gappy.clone(), Style::LinePoints),
                    Series::new("empty", vec![], Style::Dashed),
                    Series::new(
                        "infinite",
                        vec![(f64::INFINITY, f64::NEG_INFINITY); 4],
                        Style::Points,
                    ),
                    Series::new("nan", vec![(f64::NAN, f64::NAN)], Style::Line),
                ],
                log_x: log,
                log_y: log,
                size: (640, 480),
            };
            let stem = dir.path.join(name);
            line_plot(&plot, &stem).unwrap_or_else(|e| panic!("{name}: {e}"));
            let (png, svg) = output_paths(&stem);
            assert!(png.exists() && svg.exists(), "{name}");
            check_outputs(&stem, (640, 480), &["gappy", "empty"]);
        }
    }

    #[test]
    fn legend_goes_to_the_emptiest_corner() {
        let axis = || Axis::new(0.0, 1.0, false, 5);
        let plot = |series: Vec<Series>| LinePlot {
            series,
            ..LinePlot::default()
        };
        let corner = |p: &LinePlot| legend_corner(p, &axis(), &axis());
        // Nothing drawn: the first preference.
        assert_eq!(corner(&plot(vec![])), SeriesLabelPosition::UpperRight);
        // A rising diagonal leaves the upper left free.
        let rising = Series::new("up", vec![(0.0, 0.0), (1.0, 1.0)], Style::Line);
        assert_eq!(corner(&plot(vec![rising])), SeriesLabelPosition::UpperLeft);
        // A falling one leaves the upper right free.
        let falling = Series::new("down", vec![(0.0, 1.0), (1.0, 0.0)], Style::Line);
        assert_eq!(corner(&plot(vec![falling])), SeriesLabelPosition::UpperRight);
        // Points only count where they are, not along the line between them: this chord
        // cuts the upper-right corner, its two ends lie outside every corner.
        let chord = vec![(0.6, 1.0), (1.0, 0.6)];
        let dots = Series::new("dots", chord.clone(), Style::Points);
        assert_eq!(corner(&plot(vec![dots])), SeriesLabelPosition::UpperRight);
        let line = Series::new("line", chord, Style::Dashed);
        assert_eq!(corner(&plot(vec![line])), SeriesLabelPosition::UpperLeft);
        // Invalid points are ignored.
        let nan = Series::new("nan", vec![(f64::NAN, 0.9); 5], Style::Line);
        assert_eq!(corner(&plot(vec![nan])), SeriesLabelPosition::UpperRight);
    }
}
