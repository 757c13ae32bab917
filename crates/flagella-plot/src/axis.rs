//! Axes: which data are valid on a linear or log axis, padded data ranges, and [`Axis`], a
//! numeric axis with plotters' own mapping (linear or `log_scale()`) and our own ticks.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::DrawError;
use crate::style::{text_size, text_style, Scale};
use crate::ticks::{linear_ticks, log_ticks, TickFormat};

/// Whether `v` can be placed on an axis (finite; positive on a log axis).
pub(crate) fn valid_coord(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Minimum and maximum of the valid values, if any.
pub(crate) fn extent(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    values
        .filter(|v| valid_coord(*v, log))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// An axis range around `ext` with a relative margin `frac`; degenerate ranges are padded.
pub(crate) fn padded_range(ext: Option<(f64, f64)>, log: bool, frac: f64) -> (f64, f64) {
    match (ext, log) {
        (None, false) => (0.0, 1.0),
        (None, true) => (1.0, 10.0),
        (Some((lo, hi)), false) => {
            let span = hi - lo;
            if span.is_finite() && span > 1e-12 * lo.abs().max(hi.abs()) {
                (lo - frac * span, hi + frac * span)
            } else {
                let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                (lo - pad, hi + pad)
            }
        }
        (Some((lo, hi)), true) => {
            let ratio = hi / lo;
            if ratio.is_finite() && ratio > 1.0 + 1e-12 {
                let f = ratio.powf(frac);
                (lo / f, hi * f)
            } else {
                (lo / 2.0, hi * 2.0)
            }
        }
    }
}

/// Number of ticks wanted on an axis of `len` pixels with labels `spacing` pixels apart.
pub(crate) fn tick_target(len: f64, spacing: f64) -> usize {
    ((len / spacing.max(1.0)).floor() as usize).clamp(3, 10)
}

/// The pixel mapping of an [`Axis`].
enum Mapping {
    Lin(RangedCoordf64),
    Log(LogCoord<f64>),
}

/// A numeric axis whose mapping is plotters' own (linear, or `.log_scale()`), with tick
/// positions and labels chosen here (plotters' log axis gives no ticks within a decade).
pub(crate) struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    mapping: Mapping,
    /// Labelled (major) tick positions.
    bold: Vec<f64>,
    /// Minor tick positions.
    light: Vec<f64>,
    /// How the labelled ticks are written.
    pub(crate) fmt: TickFormat,
}

impl Axis {
    /// An axis over `lo..hi` with about `target` labelled ticks.
    pub(crate) fn new(lo: f64, hi: f64, log: bool, target: usize) -> Self {
        let (lo, hi) = if valid_coord(lo, log) && valid_coord(hi, log) && hi > lo {
            (lo, hi)
        } else {
            let ext = [lo, hi].into_iter().filter(|v| valid_coord(*v, log));
            padded_range(extent(ext, log), log, 0.0)
        };
        let (bold, light, fmt) = if log {
            log_ticks(lo, hi, target)
        } else {
            let (b, l) = linear_ticks(lo, hi, target);
            let fmt = TickFormat::for_linear(&b);
            (b, l, fmt)
        };
        let mapping = if log {
            Mapping::Log((lo..hi).log_scale().into())
        } else {
            Mapping::Lin((lo..hi).into())
        };
        Self {
            lo,
            hi,
            log,
            mapping,
            bold,
            light,
            fmt,
        }
    }

    /// An axis over `lo..hi` without ticks.
    pub(crate) fn bare(lo: f64, hi: f64) -> Self {
        let mut a = Self::new(lo, hi, false, 3);
        a.bold.clear();
        a.light.clear();
        a
    }

    /// The labels of the labelled ticks.
    pub(crate) fn labels(&self) -> Vec<String> {
        self.bold.iter().map(|v| self.fmt.format(*v)).collect()
    }

    /// Position of `v` along the axis as a fraction of its length.
    pub(crate) fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// The value at fraction `t` of the axis.
    pub(crate) fn value_at(&self, t: f64) -> f64 {
        if self.log {
            (self.lo.ln() + t * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + t * (self.hi - self.lo)
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        match &self.mapping {
            Mapping::Lin(r) => r.map(value, limit),
            Mapping::Log(r) => r.map(value, limit),
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Label-area sizes (y area width, x area height) for the given axes and descriptions.
pub(crate) fn label_areas<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    sc: &Scale,
    y: &Axis,
    x_desc: &str,
    y_desc: &str,
) -> (u32, u32) {
    let tick_style = text_style(sc.tick);
    let desc_style = text_style(sc.label);
    let tick = sc.upx(8.0);
    let max_w = y
        .labels()
        .iter()
        .map(|l| text_size(area, l, &tick_style).0)
        .max()
        .unwrap_or(0);
    let desc_h = if y_desc.is_empty() {
        0
    } else {
        text_size(area, y_desc, &desc_style).1 + sc.upx(14.0)
    };
    let y_area = 2 * tick + max_w + desc_h + sc.upx(10.0);
    let tick_h = text_size(area, "0123456789", &tick_style).1;
    let x_desc_h = if x_desc.is_empty() {
        0
    } else {
        text_size(area, x_desc, &desc_style).1 + sc.upx(14.0)
    };
    let x_area = 2 * tick + tick_h + x_desc_h + sc.upx(10.0);
    (y_area, x_area)
}

/// Splits `points` into runs of consecutive valid points (invalid points break the line).
pub(crate) fn valid_runs(points: &[(f64, f64)], log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![];
    let mut cur = vec![];
    for &(x, y) in points {
        if valid_coord(x, log_x) && valid_coord(y, log_y) {
            cur.push((x, y));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// How [`draw_axes`] draws the grid: bold (major) and light (minor) line styles, or no grid.
pub(crate) type Grid = Option<(ShapeStyle, ShapeStyle)>;

/// The axes of `chart`: tick labels in `formats` (x, y), axis titles `labels` (x, y; empty for
/// none), black axes of 2 px and ticks of `tick` px, and the `grid` lines.
pub(crate) fn draw_axes<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<Axis, Axis>>,
    sc: &Scale,
    formats: (TickFormat, TickFormat),
    labels: (&str, &str),
    grid: Grid,
    tick: i32,
) -> Result<(), DrawError> {
    let (xf, yf) = formats;
    let xfmt = move |v: &f64| xf.format(*v);
    let yfmt = move |v: &f64| yf.format(*v);
    let mut mesh = chart.configure_mesh();
    match grid {
        Some((bold, light)) => mesh.bold_line_style(bold).light_line_style(light),
        None => mesh.disable_mesh(),
    };
    mesh.label_style(text_style(sc.tick))
        .axis_desc_style(text_style(sc.label))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .axis_style(BLACK.stroke_width(sc.upx(2.0)))
        .set_all_tick_mark_size(tick);
    if !labels.0.is_empty() {
        mesh.x_desc(labels.0);
    }
    if !labels.1.is_empty() {
        mesh.y_desc(labels.1);
    }
    mesh.draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::BoldPoints;

    #[test]
    fn valid_coordinates() {
        assert!(valid_coord(-1.0, false) && valid_coord(0.0, false));
        assert!(!valid_coord(0.0, true) && !valid_coord(-1.0, true) && valid_coord(1e-300, true));
        assert!(!valid_coord(f64::NAN, false) && !valid_coord(f64::INFINITY, false));
    }

    #[test]
    fn extent_skips_invalid_values() {
        let v = [3.0, f64::NAN, -2.0, 0.0, f64::NEG_INFINITY, 5.0];
        assert_eq!(extent(v.into_iter(), false), Some((-2.0, 5.0)));
        assert_eq!(extent(v.into_iter(), true), Some((3.0, 5.0)));
        assert_eq!(extent([f64::NAN, -1.0].into_iter(), true), None);
        assert_eq!(extent(std::iter::empty(), false), None);
    }

    #[test]
    fn padded_ranges() {
        // No data: a unit range (a decade on a log axis).
        assert_eq!(padded_range(None, false, 0.05), (0.0, 1.0));
        assert_eq!(padded_range(None, true, 0.05), (1.0, 10.0));
        // A margin of `frac` of the span on each side.
        let (lo, hi) = padded_range(Some((0.0, 10.0)), false, 0.05);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12, "{lo} {hi}");
        assert_eq!(padded_range(Some((2.0, 4.0)), false, 0.0), (2.0, 4.0));
        // A log margin is a factor of ratio^frac on each side.
        let (lo, hi) = padded_range(Some((1.0, 100.0)), true, 0.5);
        assert!(
            (lo - 0.1).abs() < 1e-12 && (hi - 1000.0).abs() < 1e-9,
            "{lo} {hi}"
        );
        // Degenerate ranges: +-1 around zero, +-10 % elsewhere, a factor 2 on a log axis.
        assert_eq!(padded_range(Some((0.0, 0.0)), false, 0.05), (-1.0, 1.0));
        let (lo, hi) = padded_range(Some((5.0, 5.0)), false, 0.05);
        assert!((lo - 4.5).abs() < 1e-12 && (hi - 5.5).abs() < 1e-12, "{lo} {hi}");
        let (lo, hi) = padded_range(Some((-5.0, -5.0)), false, 0.05);
        assert!((lo + 5.5).abs() < 1e-12 && (hi + 4.5).abs() < 1e-12, "{lo} {hi}");
        assert_eq!(padded_range(Some((3.0, 3.0)), true, 0.05), (1.5, 6.0));
        // A span lost in rounding counts as degenerate.
        let (lo, hi) = padded_range(Some((1e6, 1e6 + 1e-9)), false, 0.05);
        assert!(hi - lo > 1e5, "{lo} {hi}");
    }

    #[test]
    fn tick_targets_are_clamped() {
        assert_eq!(tick_target(600.0, 100.0), 6);
        assert_eq!(tick_target(10.0, 100.0), 3);
        assert_eq!(tick_target(1e6, 100.0), 10);
        assert_eq!(tick_target(500.0, 0.0), 10);
    }

    #[test]
    fn axis_repairs_bad_ranges() {
        let a = Axis::new(2.0, 1.0, false, 5);
        let r = a.range();
        assert!(r.start < r.end, "{r:?}");
        let a = Axis::new(-1.0, 10.0, true, 5);
        let r = a.range();
        assert!(r.start > 0.0 && r.start < r.end, "{r:?}");
        let a = Axis::new(f64::NAN, f64::NAN, false, 5);
        assert_eq!(a.range(), 0.0..1.0);
        let a = Axis::bare(0.0, 1.0);
        assert!(a.key_points(BoldPoints(10)).is_empty() && a.key_points(10usize).is_empty());
    }

    #[test]
    fn axis_fractions_and_ticks() {
        let lin = Axis::new(-1.0, 3.0, false, 4);
        assert_eq!(lin.fraction(1.0), 0.5);
        assert_eq!(lin.value_at(0.25), 0.0);
        assert_eq!(lin.key_points(BoldPoints(10)), vec![-1.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!(lin.labels(), ["−1", "0", "1", "2", "3"]);
        assert_eq!(lin.map(&1.0, (0, 100)), 50);

        let log = Axis::new(1e-2, 1e2, true, 5);
        assert!((log.fraction(1.0) - 0.5).abs() < 1e-12);
        assert!((log.value_at(0.75) - 10.0).abs() < 1e-12);
        let bold = log.key_points(BoldPoints(10));
        let want = [1e-2, 1e-1, 1.0, 1e1, 1e2];
        assert_eq!(bold.len(), want.len(), "{bold:?}");
        assert!(
            bold.iter().zip(want).all(|(t, w)| (t / w - 1.0).abs() < 1e-12),
            "{bold:?}"
        );
        // Minor ticks at 2..9 times each power of ten.
        assert_eq!(log.key_points(10usize).len(), 4 * 8);
        assert_eq!(log.labels(), ["10⁻²", "10⁻¹", "10⁰", "10¹", "10²"]);
        assert_eq!(log.map(&1.0, (0, 100)), 50);
    }

    #[test]
    fn runs_break_at_invalid_points() {
        let pts = [
            (1.0, 1.0),
            (2.0, 2.0),
            (f64::NAN, 1.0),
            (3.0, 3.0),
            (4.0, -1.0),
            (5.0, 5.0),
            (6.0, 6.0),
        ];
        assert_eq!(
            valid_runs(&pts, false, false),
            vec![
                vec![(1.0, 1.0), (2.0, 2.0)],
                vec![(3.0, 3.0), (4.0, -1.0), (5.0, 5.0), (6.0, 6.0)]
            ]
        );
        assert_eq!(
            valid_runs(&pts, false, true),
            vec![
                vec![(1.0, 1.0), (2.0, 2.0)],
                vec![(3.0, 3.0)],
                vec![(5.0, 5.0), (6.0, 6.0)]
            ]
        );
        assert!(valid_runs(&[], false, false).is_empty());
        assert!(valid_runs(&[(f64::NAN, 0.0)], false, false).is_empty());
    }
}
