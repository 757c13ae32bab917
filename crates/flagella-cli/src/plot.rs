//! Figures for reports and papers: line plots, heat maps with a colour bar, and grids of
//! quiver (arrow) panels. Every figure is written twice, as `<stem>.png` and `<stem>.svg`.
//!
//! Text is rendered with DejaVu Sans, embedded in the binary (`assets/DejaVuSans.ttf`,
//! licence in `assets/DejaVu-LICENSE.txt`) and registered once with plotters' `ab_glyph`
//! font table, so the figures render the same on a machine without any system fonts.
//!
//! The drawing code is generic over the plotters backend and runs once per output format.
//! Sizes of fonts, lines and markers scale with the figure size: a 1200 x 800 PNG gets
//! ~28 px axis labels and ~24 px tick labels, which stay legible at paper-figure size.
//!
//! Robustness: non-finite points are skipped (lines are broken there), as are points with a
//! non-positive coordinate on a logarithmic axis; empty inputs give an empty frame; a
//! degenerate range (a single point, all-equal values) is padded. Nothing here panics on
//! bad data; malformed inputs (a heat map whose value grid does not match its coordinates)
//! are reported as errors.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

use anyhow::{bail, Context, Result};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};

// ---------------------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------------------

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Style {
    /// A solid line through the points.
    #[default]
    Line,
    /// Filled circles at the points, no line.
    Points,
    /// A solid line with filled circles at the points.
    LinePoints,
    /// A dashed line through the points.
    Dashed,
}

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

/// Shape of a [`Marker`] on a [`HeatMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MarkerShape {
    /// An upward-pointing triangle.
    #[default]
    Triangle,
    /// A circle.
    Circle,
    /// A five-pointed star.
    Star,
}

/// A labelled point drawn on top of a [`HeatMap`] (e.g. an optimum or a reference design).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Marker {
    /// Text written beside the marker (empty: none).
    pub label: String,
    /// X coordinate, in data units.
    pub x: f64,
    /// Y coordinate, in data units.
    pub y: f64,
    /// Marker shape.
    pub shape: MarkerShape,
}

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
            size: (1200, 900),
        }
    }
}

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

/// Writes `<stem>.png` and `<stem>.svg` with an x-y plot of `plot.series`.
pub fn line_plot(plot: &LinePlot, stem: &Path) -> Result<()> {
    render(
        stem,
        plot.size,
        |root| draw_line_plot(root, plot),
        |root| draw_line_plot(root, plot),
    )
    .with_context(|| format!("line plot {}", stem.display()))
}

/// Writes `<stem>.png` and `<stem>.svg` with a heat map, its colour bar and its markers.
pub fn heat_map(map: &HeatMap, stem: &Path) -> Result<()> {
    check_heat_map(map)?;
    render(
        stem,
        map.size,
        |root| draw_heat_map(root, map),
        |root| draw_heat_map(root, map),
    )
    .with_context(|| format!("heat map {}", stem.display()))
}

/// Writes `<stem>.png` and `<stem>.svg` with `panels` laid out in a grid of `columns`
/// columns (row by row), each panel with equal aspect ratio, in a figure of `size` pixels.
pub fn quiver_panels(panels: &[QuiverPanel], columns: usize, stem: &Path, size: (u32, u32)) -> Result<()> {
    render(
        stem,
        size,
        |root| draw_quiver_panels(root, panels, columns),
        |root| draw_quiver_panels(root, panels, columns),
    )
    .with_context(|| format!("quiver panels {}", stem.display()))
}

/// The two files written for `stem`: `(<stem>.png, <stem>.svg)`. The suffixes are
/// appended, so a stem may itself contain dots.
pub fn output_paths(stem: &Path) -> (PathBuf, PathBuf) {
    let mut png = stem.as_os_str().to_owned();
    png.push(".png");
    let mut svg = stem.as_os_str().to_owned();
    svg.push(".svg");
    (PathBuf::from(png), PathBuf::from(svg))
}

// ---------------------------------------------------------------------------------------
// Fonts, output and common helpers
// ---------------------------------------------------------------------------------------

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVu-LICENSE.txt`).
static FONT_TTF: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Font family name under which the embedded font is registered (and named in SVGs).
const FAMILY: &str = "sans-serif";
static FONT_ONCE: Once = Once::new();
static FONT_OK: AtomicBool = AtomicBool::new(false);

/// Registers the embedded font once per process; must run before any drawing.
fn ensure_font() -> Result<()> {
    FONT_ONCE.call_once(|| {
        let ok = register_font(FAMILY, FontStyle::Normal, FONT_TTF).is_ok();
        FONT_OK.store(ok, Ordering::SeqCst);
    });
    if FONT_OK.load(Ordering::SeqCst) {
        Ok(())
    } else {
        bail!("the embedded DejaVu Sans font could not be parsed")
    }
}

/// Draws the figure once per backend into `<stem>.png` and `<stem>.svg`.
fn render<P, S>(stem: &Path, size: (u32, u32), draw_png: P, draw_svg: S) -> Result<()>
where
    P: for<'a> FnOnce(&DrawingArea<BitMapBackend<'a>, Shift>) -> Result<()>,
    S: for<'a> FnOnce(&DrawingArea<SVGBackend<'a>, Shift>) -> Result<()>,
{
    ensure_font()?;
    if size.0 < 64 || size.1 < 64 || size.0 > 20_000 || size.1 > 20_000 {
        bail!("figure size {}x{} px is out of range", size.0, size.1);
    }
    if let Some(parent) = stem.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
        }
    }
    let (png, svg) = output_paths(stem);
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw_png(&root)?;
        root.present()
            .with_context(|| format!("writing {}", png.display()))?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw_svg(&root)?;
        root.present()
            .with_context(|| format!("writing {}", svg.display()))?;
    }
    Ok(())
}

/// Font sizes and pixel lengths, scaled with the figure size.
#[derive(Debug, Clone, Copy)]
struct Scale {
    s: f64,
    title: f64,
    label: f64,
    tick: f64,
    legend: f64,
}

impl Scale {
    fn new(s: f64) -> Self {
        let s = if s.is_finite() { s.clamp(0.5, 3.0) } else { 1.0 };
        Self {
            s,
            title: 34.0 * s,
            label: 28.0 * s,
            tick: 24.0 * s,
            legend: 24.0 * s,
        }
    }

    /// Scale of a whole single-chart figure (reference 1200 x 800).
    fn for_figure(w: u32, h: u32) -> Self {
        Self::new((w as f64 / 1200.0).min(h as f64 / 800.0))
    }

    /// A length of `v` reference pixels, at least 1.
    fn px(&self, v: f64) -> i32 {
        ((v * self.s).round() as i32).max(1)
    }

    fn upx(&self, v: f64) -> u32 {
        self.px(v) as u32
    }
}

fn text_style(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// Width and height of `text` in pixels (0 for an empty text).
fn text_size<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle) -> (u32, u32) {
    if text.is_empty() {
        return (0, 0);
    }
    area.estimate_text_size(text, style).unwrap_or_else(|_| {
        // Fallback estimate; only reached if the font could not lay out the text.
        let size = style.font.get_size();
        ((0.6 * size * text.chars().count() as f64) as u32, size as u32)
    })
}

/// Draws a title centred at the top of `area` and returns the area below it.
fn with_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
    sc: &Scale,
) -> Result<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    if title.is_empty() {
        return Ok(area.clone());
    }
    let style = text_style(size);
    let (_, th) = text_size(area, title, &style);
    let pad = sc.px(12.0);
    let height = th as i32 + 2 * pad;
    let (w, _) = area.dim_in_pixel();
    let (top, body) = area.split_vertically(height);
    top.draw_text(
        title,
        &style.pos(Pos::new(HPos::Center, VPos::Center)),
        (w as i32 / 2, height / 2),
    )?;
    Ok(body)
}

/// Tableau-10 colours (matplotlib's default cycle).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
const MISSING: RGBColor = RGBColor(190, 190, 190);

/// Viridis sampled at ten evenly spaced points (matplotlib / R `viridis(10)`).
const VIRIDIS: [(u8, u8, u8); 10] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x28, 0x78),
    (0x3e, 0x4a, 0x89),
    (0x31, 0x68, 0x8e),
    (0x26, 0x82, 0x8e),
    (0x1f, 0x9e, 0x89),
    (0x35, 0xb7, 0x79),
    (0x6d, 0xcd, 0x59),
    (0xb4, 0xde, 0x2c),
    (0xfd, 0xe7, 0x25),
];

/// The viridis colour at `t` in `[0, 1]` (clamped; NaN maps to the low end).
fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let pos = t * (VIRIDIS.len() - 1) as f64;
    let i = (pos.floor() as usize).min(VIRIDIS.len() - 2);
    let f = pos - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

fn valid_coord(v: f64, log: bool) -> bool {
    v.is_finite() && (!log || v > 0.0)
}

/// Minimum and maximum of the valid values, if any.
fn extent(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    values
        .filter(|v| valid_coord(*v, log))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// An axis range around `ext` with a relative margin `frac`; degenerate ranges are padded.
fn padded_range(ext: Option<(f64, f64)>, log: bool, frac: f64) -> (f64, f64) {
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
fn tick_target(len: f64, spacing: f64) -> usize {
    ((len / spacing.max(1.0)).floor() as usize).clamp(3, 10)
}

// ---------------------------------------------------------------------------------------
// Axes: plotters' linear / log_scale() mapping with our own ticks and tick labels
// ---------------------------------------------------------------------------------------

enum Mapping {
    Lin(RangedCoordf64),
    Log(LogCoord<f64>),
}

/// A numeric axis whose mapping is plotters' own (linear, or `.log_scale()`), with tick
/// positions and labels chosen here (plotters' log axis gives no ticks within a decade).
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    mapping: Mapping,
    bold: Vec<f64>,
    light: Vec<f64>,
    fmt: TickFormat,
}

impl Axis {
    /// An axis over `lo..hi` with about `target` labelled ticks.
    fn new(lo: f64, hi: f64, log: bool, target: usize) -> Self {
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
    fn bare(lo: f64, hi: f64) -> Self {
        let mut a = Self::new(lo, hi, false, 3);
        a.bold.clear();
        a.light.clear();
        a
    }

    fn labels(&self) -> Vec<String> {
        self.bold.iter().map(|v| self.fmt.format(*v)).collect()
    }

    /// Position of `v` along the axis as a fraction of its length.
    fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// The value at fraction `t` of the axis.
    fn value_at(&self, t: f64) -> f64 {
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

/// "Nice" linear ticks (steps of 1, 2 or 5 times a power of ten) and minor ticks.
fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>) {
    let raw = (hi - lo) / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return (vec![], vec![]);
    }
    let e = raw.log10().floor() as i32;
    let norm = raw / 10f64.powi(e);
    // Steps as (integer multiplier, power of ten), so that ticks are computed exactly as
    // `i * m / 10^-e` (0.6, not 0.6000000000000001).
    // The nice step nearest to the raw one (geometric midpoints between 1, 2, 5, 10).
    let (bold, light) = if norm < 1.5 {
        ((1, e), (2, e - 1))
    } else if norm < 3.2 {
        ((2, e), (5, e - 1))
    } else if norm < 7.0 {
        ((5, e), (1, e))
    } else {
        ((1, e + 1), (2, e))
    };
    let make = |(m, e): (i64, i32)| -> Vec<f64> {
        let value = |i: i64| {
            if e < 0 {
                (i * m) as f64 / 10f64.powi(-e)
            } else {
                (i * m) as f64 * 10f64.powi(e)
            }
        };
        let step = value(1);
        let i0 = (lo / step - 1e-9).ceil();
        let i1 = (hi / step + 1e-9).floor();
        if i1.is_nan() || i0.is_nan() || i1 < i0 || i1 - i0 > 1000.0 {
            return vec![];
        }
        (i0 as i64..=i1 as i64).map(value).collect()
    };
    (make(bold), make(light))
}

/// Ticks of a logarithmic axis: powers of ten when the range holds at least two, else
/// 1-2-5 (or 1..9) times powers of ten, else linear ticks.
fn log_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>, TickFormat) {
    let (a, b) = (lo.log10(), hi.log10());
    let kmin = (a - 1e-9).ceil() as i32;
    let kmax = (b + 1e-9).floor() as i32;
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let npow = kmax - kmin + 1;
    if npow >= 2 {
        let stride = ((npow as f64 / target.max(1) as f64).ceil() as i32).max(1);
        let bold: Vec<f64> = (kmin..=kmax)
            .filter(|k| (k - kmin) % stride == 0)
            .map(|k| 10f64.powi(k))
            .collect();
        let light: Vec<f64> = if stride == 1 {
            (kmin - 1..=kmax)
                .flat_map(|k| (2..=9).map(move |m| m as f64 * 10f64.powi(k)))
                .filter(|v| inside(*v))
                .collect()
        } else {
            (kmin..=kmax).map(|k| 10f64.powi(k)).collect()
        };
        return (bold, light, TickFormat::Decade);
    }
    let mantissa_ticks = |ms: &[f64]| -> Vec<f64> {
        (a.floor() as i32..=b.ceil() as i32)
            .flat_map(|k| ms.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| inside(*v))
            .collect()
    };
    let all: Vec<f64> = (1..=9).map(|m| m as f64).collect();
    let coarse = mantissa_ticks(&[1.0, 2.0, 5.0]);
    if coarse.len() >= 3 {
        let light = mantissa_ticks(&all);
        return (coarse, light, TickFormat::PerValue);
    }
    let fine = mantissa_ticks(&all);
    if fine.len() >= 3 {
        return (fine, vec![], TickFormat::PerValue);
    }
    let (bold, light) = linear_ticks(lo, hi, target.min(5));
    let fmt = TickFormat::for_linear(&bold);
    (bold, light, fmt)
}

/// How tick values are written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TickFormat {
    /// Powers of ten, written `10ᵏ`.
    Decade,
    /// Each value written on its own: plain decimal, or `m×10ᵏ` if very small or large.
    PerValue,
    /// Fixed-point with `decimals` decimals after scaling by `10^exp` (written `m×10ᵏ`).
    Fixed { exp: i32, decimals: usize },
}

impl TickFormat {
    /// A common format for a set of linear ticks: the fewest decimals that show them all
    /// exactly, with a power-of-ten factor for very small or large magnitudes.
    fn for_linear(ticks: &[f64]) -> Self {
        let maxabs = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let exp = if maxabs > 0.0 && !(1e-3..1e5).contains(&maxabs) {
            maxabs.log10().floor() as i32
        } else {
            0
        };
        let scale = 10f64.powi(exp);
        let decimals = (0..=12)
            .find(|&d| {
                let f = 10f64.powi(d as i32);
                ticks.iter().all(|t| {
                    let x = t / scale * f;
                    (x - x.round()).abs() < 1e-6 * x.abs().max(1.0)
                })
            })
            .unwrap_or(12);
        TickFormat::Fixed { exp, decimals }
    }

    fn format(&self, v: f64) -> String {
        if !v.is_finite() {
            return String::new();
        }
        match *self {
            TickFormat::Decade => {
                let k = v.log10().round() as i32;
                format!("10{}", superscript(k))
            }
            TickFormat::PerValue => format_value(v),
            TickFormat::Fixed { exp, decimals } => {
                let m = v / 10f64.powi(exp);
                let s = minus_sign(&format!("{m:.decimals$}"));
                if exp == 0 {
                    s
                } else if m == 0.0 || s.trim_start_matches('−').chars().all(|c| c == '0' || c == '.') {
                    "0".to_string()
                } else {
                    format!("{s}×10{}", superscript(exp))
                }
            }
        }
    }
}

/// A single value in a compact form: `0.002`, `35`, `3×10⁻⁷`, `10⁻⁶`.
fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let e = (v.abs().log10() + 1e-9).floor() as i32;
    if (-3..=4).contains(&e) {
        let d = (0..=12)
            .find(|&d| {
                let x = v * 10f64.powi(d);
                (x - x.round()).abs() < 1e-6 * x.abs().max(1.0)
            })
            .unwrap_or(6) as usize;
        minus_sign(&format!("{v:.d$}"))
    } else {
        let m = v / 10f64.powi(e);
        let mr = (m * 100.0).round() / 100.0;
        if (mr.abs() - 1.0).abs() < 1e-9 {
            let sign = if mr < 0.0 { "−" } else { "" };
            format!("{sign}10{}", superscript(e))
        } else {
            let s = format!("{mr}");
            format!("{}×10{}", minus_sign(&s), superscript(e))
        }
    }
}

/// Replaces a leading ASCII hyphen by a typographic minus sign and `-0` by `0`.
fn minus_sign(s: &str) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        Some(rest) => format!("−{rest}"),
        None => s.to_string(),
    }
}

/// `k` in Unicode superscript digits (`-3` → `⁻³`).
fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect()
}

/// Label-area sizes (y area width, x area height) for the given axes and descriptions.
fn label_areas<DB: DrawingBackend>(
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
fn valid_runs(points: &[(f64, f64)], log_x: bool, log_y: bool) -> Vec<Vec<(f64, f64)>> {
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

// ---------------------------------------------------------------------------------------
// Line plots
// ---------------------------------------------------------------------------------------

fn draw_line_plot<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, plot: &LinePlot) -> Result<()>
where
    DB::ErrorType: 'static,
{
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

// ---------------------------------------------------------------------------------------
// Heat maps
// ---------------------------------------------------------------------------------------

fn check_heat_map(map: &HeatMap) -> Result<()> {
    if map.values.len() != map.y.len() {
        bail!(
            "heat map has {} value rows but {} y coordinates",
            map.values.len(),
            map.y.len()
        );
    }
    if let Some((iy, row)) = map
        .values
        .iter()
        .enumerate()
        .find(|(_, r)| r.len() != map.x.len())
    {
        bail!(
            "heat map row {iy} has {} values but there are {} x coordinates",
            row.len(),
            map.x.len()
        );
    }
    Ok(())
}

/// Valid coordinates with their original indices, sorted ascending.
fn sorted_coords(c: &[f64], log: bool) -> Vec<(f64, usize)> {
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
fn cell_edges(centres: &[f64], log: bool) -> Vec<f64> {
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

fn draw_heat_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, map: &HeatMap) -> Result<()>
where
    DB::ErrorType: 'static,
{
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
    let (bw, bh) = body.dim_in_pixel();
    let margin = sc.px(14.0);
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

    let xfmt = move |v: &f64| xf.format(*v);
    let yfmt = move |v: &f64| yf.format(*v);
    {
        let mut mesh = chart.configure_mesh();
        mesh.disable_mesh()
            .label_style(text_style(sc.tick))
            .axis_desc_style(text_style(sc.label))
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .axis_style(BLACK.stroke_width(sc.upx(2.0)))
            .set_all_tick_mark_size(tick);
        if !map.x_label.is_empty() {
            mesh.x_desc(map.x_label.as_str());
        }
        if !map.y_label.is_empty() {
            mesh.y_desc(map.y_label.as_str());
        }
        mesh.draw()?;
    }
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

/// Draws one heat-map marker (white fill, black outline) and its label in a white box.
fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sc: &Scale,
    m: &Marker,
    (mx, my): (i32, i32),
    (left, right): (i32, i32),
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let r = sc.px(13.0) as f64;
    let edge = BLACK.stroke_width(sc.upx(3.0));
    let fill = WHITE.filled();
    let pt = |dx: f64, dy: f64| (mx + dx.round() as i32, my + dy.round() as i32);
    match m.shape {
        MarkerShape::Circle => {
            root.draw(&Circle::new((mx, my), r as i32, fill))?;
            root.draw(&Circle::new((mx, my), r as i32, edge))?;
        }
        MarkerShape::Triangle | MarkerShape::Star => {
            let verts: Vec<(i32, i32)> = if m.shape == MarkerShape::Triangle {
                let rr = r * 1.2;
                (0..3)
                    .map(|k| {
                        let a = -std::f64::consts::FRAC_PI_2 + k as f64 * 2.0 * std::f64::consts::PI / 3.0;
                        pt(rr * a.cos(), rr * a.sin() + 0.2 * rr)
                    })
                    .collect()
            } else {
                (0..10)
                    .map(|k| {
                        let rr = if k % 2 == 0 { 1.35 * r } else { 0.55 * r };
                        let a = -std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::PI / 5.0;
                        pt(rr * a.cos(), rr * a.sin())
                    })
                    .collect()
            };
            root.draw(&Polygon::new(verts.clone(), fill))?;
            let mut closed = verts;
            if let Some(first) = closed.first().copied() {
                closed.push(first);
            }
            root.draw(&PathElement::new(closed, edge))?;
        }
    }
    if m.label.is_empty() {
        return Ok(());
    }
    let style = text_style(sc.legend);
    let (tw, th) = text_size(root, &m.label, &style);
    let (tw, th) = (tw as i32, th as i32);
    let pad = sc.px(5.0);
    let off = r as i32 + sc.px(10.0);
    let x = if mx + off + tw + pad < right || mx - off - tw - pad < left {
        mx + off
    } else {
        mx - off - tw
    };
    root.draw(&Rectangle::new(
        [(x - pad, my - th / 2 - pad), (x + tw + pad, my + th / 2 + pad)],
        WHITE.mix(0.85).filled(),
    ))?;
    root.draw_text(&m.label, &style.pos(Pos::new(HPos::Left, VPos::Center)), (x, my))?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Quiver panels
// ---------------------------------------------------------------------------------------

fn draw_quiver_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[QuiverPanel],
    columns: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    if panels.is_empty() {
        return Ok(());
    }
    let cols = columns.clamp(1, panels.len());
    let rows = panels.len().div_ceil(cols);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_quiver_panel(area, panel)?;
    }
    Ok(())
}

fn draw_quiver_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &QuiverPanel) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let sc = Scale::new((w as f64 / 600.0).min(h as f64 / 520.0));
    let body = with_title(area, &p.title, sc.title * 0.85, &sc)?;

    // Data bounds: outlines, arrow tails and tips.
    let mut pts: Vec<(f64, f64)> = p.polylines.iter().flatten().copied().collect();
    for a in &p.arrows {
        pts.push((a.x, a.y));
        pts.push((a.x + a.dx, a.y + a.dy));
    }
    pts.retain(|(x, y)| x.is_finite() && y.is_finite());
    let ex = extent(pts.iter().map(|p| p.0), false);
    let ey = extent(pts.iter().map(|p| p.1), false);
    let (mut x0, mut x1, mut y0, mut y1) = match (ex, ey) {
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
    (x0, x1, y0, y1) = (cx - half_x, cx + half_x, cy - half_y, cy + half_y);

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

    let xfmt = move |v: &f64| xf.format(*v);
    let yfmt = move |v: &f64| yf.format(*v);
    {
        let mut mesh = chart.configure_mesh();
        mesh.label_style(text_style(sc.tick))
            .axis_desc_style(text_style(sc.label))
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .bold_line_style(GRID_LIGHT.stroke_width(sc.upx(1.0)))
            .light_line_style(TRANSPARENT.stroke_width(0))
            .axis_style(BLACK.stroke_width(sc.upx(2.0)))
            .set_all_tick_mark_size(sc.px(8.0));
        if !p.x_label.is_empty() {
            mesh.x_desc(p.x_label.as_str());
        }
        if !p.y_label.is_empty() {
            mesh.y_desc(p.y_label.as_str());
        }
        mesh.draw()?;
    }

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

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh output directory; `FLAGELLA_PLOT_DIR` (if set) keeps the figures for viewing.
    struct OutDir {
        path: PathBuf,
        keep: bool,
    }

    impl OutDir {
        fn new(name: &str) -> Self {
            let (base, keep) = match std::env::var_os("FLAGELLA_PLOT_DIR") {
                Some(d) => (PathBuf::from(d), true),
                None => (std::env::temp_dir(), false),
            };
            let path = base.join(format!("flagella-plot-{}-{name}", std::process::id()));
            std::fs::create_dir_all(&path).unwrap();
            Self { path, keep }
        }
    }

    impl Drop for OutDir {
        fn drop(&mut self) {
            if !self.keep {
                let _ = std::fs::remove_dir_all(&self.path);
            }
        }
    }

    /// Checks both files: PNG magic and header size, plausible file size, SVG texts.
    fn check_outputs(stem: &Path, size: (u32, u32), texts: &[&str]) {
        let (png, svg) = output_paths(stem);
        let bytes = std::fs::read(&png).expect("png written");
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG magic");
        assert_eq!(&bytes[12..16], b"IHDR");
        let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
        assert_eq!((width, height), size);
        assert!(
            bytes.len() > 5_000,
            "PNG suspiciously small: {} bytes",
            bytes.len()
        );
        assert!(bytes.len() < 20_000_000);
        let text = std::fs::read_to_string(&svg).expect("svg written");
        assert!(text.starts_with("<svg") || text.starts_with("<?xml"));
        assert!(text.trim_end().ends_with("</svg>"));
        for t in texts {
            assert!(text.contains(t), "SVG lacks text {t:?}");
        }
    }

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
        assert!(line_plot(&plot, &dir.path.join("zero")).is_err());
    }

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
        let bad_rows = HeatMap {
            x: vec![1.0],
            y: vec![1.0, 2.0],
            values: vec![vec![1.0]],
            ..HeatMap::default()
        };
        assert!(heat_map(&bad_rows, &dir.path.join("bad-rows")).is_err());
    }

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
    fn output_paths_append_suffixes() {
        let (png, svg) = output_paths(Path::new("out/fig.v2"));
        assert_eq!(png, Path::new("out/fig.v2.png"));
        assert_eq!(svg, Path::new("out/fig.v2.svg"));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(TickFormat::Decade.format(1e-3), "10⁻³");
        assert_eq!(TickFormat::Decade.format(1.0), "10⁰");
        assert_eq!(format_value(0.002), "0.002");
        assert_eq!(format_value(35.0), "35");
        assert_eq!(format_value(3e-7), "3×10⁻⁷");
        assert_eq!(format_value(1e-6), "10⁻⁶");
        let (t, _) = linear_ticks(0.0, 1.0, 5);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        let f = TickFormat::for_linear(&t);
        assert_eq!(
            t.iter().map(|v| f.format(*v)).collect::<Vec<_>>(),
            ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]
        );
        let (t, _) = linear_ticks(-2.0, 2.0, 4);
        let f = TickFormat::for_linear(&t);
        assert_eq!(f.format(-2.0), "−2");
        let (t, _) = linear_ticks(0.0, 3e-6, 3);
        let f = TickFormat::for_linear(&t);
        assert_eq!(f.format(t[1]), "1×10⁻⁶");
        assert_eq!(f.format(0.0), "0");
        // A log range within one decade still gets ticks.
        let (b, _, _) = log_ticks(2.0, 8.0, 6);
        assert!(b.len() >= 3, "{b:?}");
        let (b, _, fmt) = log_ticks(1e-6, 1e2, 6);
        assert_eq!(fmt, TickFormat::Decade);
        assert!(b.len() >= 3 && b.len() <= 9, "{b:?}");
    }

    #[test]
    fn viridis_ends() {
        let RGBColor(r, g, b) = viridis(0.0);
        assert_eq!((r, g, b), (0x44, 0x01, 0x54));
        let RGBColor(r, g, b) = viridis(1.0);
        assert_eq!((r, g, b), (0xfd, 0xe7, 0x25));
        let RGBColor(r, _, _) = viridis(f64::NAN);
        assert_eq!(r, 0x44);
    }
}
