//! Tests of line plots: files written, edge cases, legend placement and colours.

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
fn legends_never_cover_data() {
    let axis = || Axis::new(0.0, 1.0, false, 5);
    let plot = |series: Vec<Series>| LinePlot {
        series,
        ..LinePlot::default()
    };
    // A legend of 30 % x 20 % of the axes, 1 % from the edges.
    let place = |p: &LinePlot| {
        p.footprint(&axis(), &axis(), (0.005, 0.005))
            .placement((0.3, 0.2), (0.01, 0.01))
    };
    assert_eq!(place(&plot(vec![])), Placement::Inside(Corner::UpperRight));
    let rising = Series::new("up", vec![(0.0, 0.0), (1.0, 1.0)], Style::Line);
    assert_eq!(place(&plot(vec![rising])), Placement::Inside(Corner::UpperLeft));
    let falling = Series::new("down", vec![(0.0, 1.0), (1.0, 0.0)], Style::Line);
    assert_eq!(place(&plot(vec![falling])), Placement::Inside(Corner::UpperRight));
    // Points count where they are, lines along their whole length: this chord cuts the
    // upper-right box, its two ends lie outside every box.
    let chord = vec![(0.65, 1.0), (1.0, 0.65)];
    let dots = Series::new("dots", chord.clone(), Style::Points);
    assert_eq!(place(&plot(vec![dots])), Placement::Inside(Corner::UpperRight));
    let line = Series::new("line", chord, Style::Dashed);
    assert_eq!(place(&plot(vec![line])), Placement::Inside(Corner::UpperLeft));
    // Unlabelled series are data too; a steady line across the top and a trace rising to
    // it leave only the lower right.
    let steady = Series::new("", vec![(0.0, 0.9), (1.0, 0.9)], Style::Dashed);
    let trace = Series::new("trace", vec![(0.0, 0.05), (0.3, 0.85), (1.0, 0.9)], Style::Line);
    assert_eq!(
        place(&plot(vec![trace.clone(), steady.clone()])),
        Placement::Inside(Corner::LowerRight)
    );
    // Fifty periods of an oscillation fill every corner: the legend goes outside.
    let band: Vec<(f64, f64)> = (0..=1000)
        .map(|k| {
            let t = k as f64 / 1000.0;
            (t, 0.5 + 0.48 * (2.0 * std::f64::consts::PI * 50.0 * t).sin())
        })
        .collect();
    assert_eq!(
        place(&plot(vec![Series::new("band", band, Style::Line)])),
        Placement::Outside
    );
    // Invalid points are ignored.
    let nan = Series::new("nan", vec![(f64::NAN, 0.9); 5], Style::Line);
    assert_eq!(place(&plot(vec![nan])), Placement::Inside(Corner::UpperRight));
}

#[test]
fn colours_follow_the_position_unless_set() {
    let p = LinePlot {
        series: vec![
            Series::new("a", vec![], Style::Line),
            Series::new("b", vec![], Style::Line),
            Series::new("a fit", vec![], Style::Dashed).with_color(0),
            Series::new("", vec![], Style::Faint).with_color(11),
        ],
        ..LinePlot::default()
    };
    assert_eq!(p.color(0), PALETTE[0]);
    assert_eq!(p.color(1), PALETTE[1]);
    assert_eq!(p.color(2), PALETTE[0]);
    assert_eq!(p.color(3), PALETTE[1]);
    let labels: Vec<String> = p.legend_entries().into_iter().map(|e| e.label).collect();
    assert_eq!(labels, ["a", "b", "a fit"]);
}

#[test]
fn a_crowded_plot_renders_with_its_legend_outside() {
    let dir = OutDir::new("line-outside");
    let t: Vec<f64> = (0..3000).map(|k| k as f64 * 0.005).collect();
    let wave = |phase: f64| -> Vec<(f64, f64)> { t.iter().map(|t| (*t, (20.9 * t + phase).sin())).collect() };
    let plot = LinePlot {
        title: "Fifty periods".into(),
        x_label: "time t (s)".into(),
        y_label: "force (N)".into(),
        series: vec![
            Series::new("", wave(0.0), Style::Faint),
            Series::new(
                "flagellum 1, period mean",
                vec![(0.0, 0.1), (15.0, 0.1)],
                Style::Line,
            )
            .with_color(0),
            Series::new("", wave(1.0), Style::Faint).with_color(1),
        ],
        ..LinePlot::default()
    };
    let stem = dir.path.join("outside");
    line_plot(&plot, &stem).unwrap();
    check_outputs(&stem, (1200, 800), &["flagellum 1, period mean", "time t (s)"]);
}
