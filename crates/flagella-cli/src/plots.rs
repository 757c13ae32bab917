//! Plot helpers of the verbs: a time-series column as a [`Series`], plots against time, and
//! the mean over one spin period drawn over its pale raw trace (many periods of an oscillating
//! load otherwise render as a solid band).
//!
//! The period mean at `t` is `(1/T) int_{t-T/2}^{t+T/2} y dt'`, the integral of the
//! piecewise-linear samples taken exactly (trapezoids, the window's ends interpolated), for
//! the `t` whose window lies inside the run. For a load that repeats every `T` (the robot
//! spinning at `|omega| = 2 pi / T`) it removes the oscillation and keeps the drift.

use flagella::io::Table;
use flagella_plot::{line_plot, LinePlot, Series, Style};
use std::path::Path;

/// Column `y` of `table` against `time_s`, times `scale`.
pub fn column_series(table: &Table, label: &str, y: &str, scale: f64, style: Style) -> Series {
    let t = table.column("time_s").unwrap_or_default();
    let v = table.column(y).unwrap_or_default();
    Series::new(
        label,
        t.iter().zip(&v).map(|(t, v)| (*t, scale * v)).collect(),
        style,
    )
}

/// The spin period `2 pi / max |omega|` (s) of the fastest motor over the columns
/// `omega{j}_rad_s` of `table` (`None` if no motor turns).
pub fn spin_period(table: &Table, motors: usize) -> Option<f64> {
    let fastest = (1..=motors)
        .filter_map(|j| table.column(&format!("omega{j}_rad_s")))
        .flatten()
        .filter(|w| w.is_finite())
        .fold(0.0f64, |m, w| m.max(w.abs()));
    (fastest > 0.0).then(|| 2.0 * std::f64::consts::PI / fastest)
}

/// The running mean of `points` (ascending `x`) over a window of width `period` centred on
/// each sample whose window lies inside the data; empty if none does or `period` is not
/// positive.
pub fn period_mean(points: &[(f64, f64)], period: f64) -> Vec<(f64, f64)> {
    let ok = points.len() >= 2 && period.is_finite() && period > 0.0;
    if !ok || points.iter().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
        return Vec::new();
    }
    // Cumulative trapezoidal integral at every sample.
    let mut integral = vec![0.0; points.len()];
    for k in 1..points.len() {
        let (a, b) = (points[k - 1], points[k]);
        integral[k] = integral[k - 1] + 0.5 * (a.1 + b.1) * (b.0 - a.0);
    }
    // The integral at any x inside the data (the samples are joined by straight lines).
    let at = |x: f64| -> f64 {
        let k = points.partition_point(|p| p.0 <= x).clamp(1, points.len() - 1);
        let (a, b) = (points[k - 1], points[k]);
        let h = b.0 - a.0;
        if h <= 0.0 {
            return integral[k];
        }
        let s = (x - a.0).clamp(0.0, h);
        let y = a.1 + (b.1 - a.1) * s / h;
        integral[k - 1] + 0.5 * (a.1 + y) * s
    };
    let (first, last) = (points[0].0, points[points.len() - 1].0);
    let half = 0.5 * period;
    points
        .iter()
        .filter(|(x, _)| *x - half >= first - 1e-12 * period && *x + half <= last + 1e-12 * period)
        .map(|&(x, _)| (x, (at(x + half) - at(x - half)) / period))
        .collect()
}

/// `raw` as a pale trace without a legend entry and, when `period` is given and the run
/// holds a whole period, its period mean labelled `label`, both in palette colour `color`.
/// Without a period (or a run shorter than one) the raw series itself carries the label.
pub fn averaged(label: &str, raw: Series, period: Option<f64>, color: usize) -> Vec<Series> {
    let mean = period.map(|p| period_mean(&raw.points, p)).unwrap_or_default();
    if mean.len() < 2 {
        return vec![Series {
            label: label.into(),
            ..raw
        }
        .with_color(color)];
    }
    vec![
        Series::new("", raw.points, Style::Faint).with_color(color),
        Series::new(label, mean, raw.style).with_color(color),
    ]
}

/// `series` with its line broken (a NaN point, which the plot skips) between neighbouring
/// samples that differ by more than half of `range`: the jumps of an angle wrapped into an
/// interval of width `range` (e.g. the roll error `psi` in `[-90, 90]` deg), which joined
/// would draw as lines across the plot.
pub fn break_wraps(mut series: Series, range: f64) -> Series {
    let mut points = Vec::with_capacity(series.points.len());
    for (k, p) in series.points.iter().enumerate() {
        if k > 0 && (p.1 - series.points[k - 1].1).abs() > 0.5 * range {
            points.push((f64::NAN, f64::NAN));
        }
        points.push(*p);
    }
    series.points = points;
    series
}

/// `title`, saying that the lines are spin-period means when `period` is given.
pub fn period_title(title: &str, period: Option<f64>) -> String {
    match period {
        Some(_) => format!("{title}: spin-period means"),
        None => title.to_string(),
    }
}

/// The legend entry of the pale raw traces among `series` (grey, no points), if any.
pub fn raw_key(series: &[Series], period: Option<f64>) -> Option<Series> {
    let pale = series.iter().any(|s| s.style == Style::Faint);
    period
        .filter(|_| pale)
        .map(|p| Series::new(format!("raw samples (period {p:.3} s)"), vec![], Style::Faint).with_color(7))
}

/// Writes `series` against time to `out/name.{png,svg}` under `title`, `y_label` on the
/// vertical axis.
pub fn time_plot(
    out: &Path,
    name: &str,
    title: impl Into<String>,
    y_label: &str,
    series: Vec<Series>,
) -> anyhow::Result<()> {
    let plot = LinePlot {
        title: title.into(),
        x_label: "time t (s)".into(),
        y_label: y_label.into(),
        series,
        ..LinePlot::default()
    };
    line_plot(&plot, &out.join(name))?;
    Ok(())
}

/// The free swimmer's head position `position_{x,y,z}_m` against time (`position.{png,svg}`).
pub fn position_plot(out: &Path, table: &Table) -> anyhow::Result<()> {
    let series = ["x", "y", "z"]
        .iter()
        .map(|c| column_series(table, c, &format!("position_{c}_m"), 1.0, Style::Line))
        .collect();
    time_plot(
        out,
        "position",
        "Free swimmer: position of the head",
        "position (m)",
        series,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_period_mean_removes_the_oscillation_and_keeps_the_drift() {
        let period = 0.3;
        let dt = period / 30.0;
        let pts: Vec<(f64, f64)> = (0..=1500)
            .map(|k| {
                let t = k as f64 * dt;
                (t, 2.0 + 0.5 * t + 3.0 * (2.0 * PI * t / period).sin())
            })
            .collect();
        let mean = period_mean(&pts, period);
        // The windows inside the run: all samples but 15 at each end.
        assert_eq!(mean.len(), pts.len() - 30);
        assert!((mean[0].0 - 15.0 * dt).abs() < 1e-12);
        // The trapezoid mean of a sampled sine over a whole period is 0 (to rounding); the
        // linear drift is integrated exactly.
        let worst = mean
            .iter()
            .map(|(t, m)| (m - (2.0 + 0.5 * t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{worst}");
    }

    #[test]
    fn the_period_mean_of_short_or_bad_data_is_empty() {
        let pts = vec![(0.0, 1.0), (0.1, 2.0)];
        assert!(period_mean(&pts, 1.0).is_empty());
        assert!(period_mean(&pts, 0.0).is_empty());
        assert!(period_mean(&pts, f64::NAN).is_empty());
        assert!(period_mean(&[(0.0, 1.0), (1.0, f64::NAN)], 0.5).is_empty());
        // A window of exactly the run: one mean, at the middle sample.
        let pts = vec![(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)];
        assert_eq!(period_mean(&pts, 1.0), vec![(0.5, 0.5)]);
    }

    #[test]
    fn wrapped_angles_are_not_joined_across_the_jump() {
        let raw = Series::new(
            "psi",
            vec![(0.0, 80.0), (1.0, 89.0), (2.0, -89.0), (3.0, -80.0), (4.0, 10.0)],
            Style::Line,
        );
        let broken = break_wraps(raw, 180.0);
        let nan: Vec<usize> = (0..broken.points.len())
            .filter(|&k| broken.points[k].0.is_nan())
            .collect();
        // One break, between 89 and -89; the 90-degree step (not more than half the range)
        // stays joined.
        assert_eq!(nan, vec![2]);
        assert_eq!(broken.points.len(), 6);
        assert_eq!(broken.points[3], (2.0, -89.0));
    }

    #[test]
    fn averaged_series_share_their_colour() {
        let raw = Series::new(
            "x",
            (0..100).map(|k| (k as f64, (k % 2) as f64)).collect(),
            Style::Line,
        );
        let s = averaged("thrust", raw.clone(), Some(2.0), 3);
        assert_eq!(s.len(), 2);
        assert_eq!(
            (s[0].style, s[0].label.as_str(), s[0].color),
            (Style::Faint, "", Some(3))
        );
        assert_eq!(
            (s[1].style, s[1].label.as_str(), s[1].color),
            (Style::Line, "thrust", Some(3))
        );
        assert!(s[1].points.iter().all(|(_, m)| (m - 0.5).abs() < 1e-12));
        let plain = averaged("thrust", raw, None, 3);
        assert_eq!(plain.len(), 1);
        assert_eq!((plain[0].label.as_str(), plain[0].style), ("thrust", Style::Line));
    }
}
