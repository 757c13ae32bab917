//! How figures look: the series line styles, the colours (Tableau-10 palette, viridis), the
//! embedded font, and text sizes, measurement and titles scaled with the figure size.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::{DrawError, PlotError, Result};

/// How a [`Series`](crate::Series) is drawn.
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
    /// A thin, pale solid line (e.g. the raw samples behind their running mean).
    Faint,
}

impl Style {
    /// The stroke of the series' line in `color` at scale `sc` (pale and thin for
    /// [`Style::Faint`]).
    pub(crate) fn line_style(self, color: RGBColor, sc: &Scale) -> ShapeStyle {
        match self {
            Style::Faint => pale(color, 0.6).stroke_width(sc.upx(1.5)),
            _ => color.stroke_width(sc.upx(3.0)),
        }
    }
}

/// `color` blended towards white by the fraction `t` (0: unchanged, 1: white).
pub(crate) fn pale(color: RGBColor, t: f64) -> RGBColor {
    let mix = |c: u8| (c as f64 + (255.0 - c as f64) * t.clamp(0.0, 1.0)).round() as u8;
    RGBColor(mix(color.0), mix(color.1), mix(color.2))
}

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVu-LICENSE.txt`).
static FONT_TTF: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
/// Font family name under which the embedded font is registered (and named in SVGs).
const FAMILY: &str = "sans-serif";
static FONT_ONCE: Once = Once::new();
static FONT_OK: AtomicBool = AtomicBool::new(false);

/// Registers the embedded font once per process; must run before any drawing.
pub(crate) fn ensure_font() -> Result<()> {
    FONT_ONCE.call_once(|| {
        let ok = register_font(FAMILY, FontStyle::Normal, FONT_TTF).is_ok();
        FONT_OK.store(ok, Ordering::SeqCst);
    });
    if FONT_OK.load(Ordering::SeqCst) {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// Font sizes and pixel lengths, scaled with the figure size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale {
    /// The scale factor itself (1 at the reference size).
    pub(crate) s: f64,
    /// Title font size.
    pub(crate) title: f64,
    /// Axis-description font size.
    pub(crate) label: f64,
    /// Tick-label font size.
    pub(crate) tick: f64,
    /// Legend (and marker-label) font size.
    pub(crate) legend: f64,
}

impl Scale {
    /// Scale factor `s` (clamped to `0.5..=3`; 1 if not finite).
    pub(crate) fn new(s: f64) -> Self {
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
    pub(crate) fn for_figure(w: u32, h: u32) -> Self {
        Self::new((w as f64 / 1200.0).min(h as f64 / 800.0))
    }

    /// A length of `v` reference pixels, at least 1.
    pub(crate) fn px(&self, v: f64) -> i32 {
        ((v * self.s).round() as i32).max(1)
    }

    /// [`Scale::px`] as an unsigned length.
    pub(crate) fn upx(&self, v: f64) -> u32 {
        self.px(v) as u32
    }
}

/// Black text of the embedded font at `size` pixels.
pub(crate) fn text_style(size: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

/// Width and height of `text` in pixels (0 for an empty text).
pub(crate) fn text_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    style: &TextStyle,
) -> (u32, u32) {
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
pub(crate) fn with_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    size: f64,
    sc: &Scale,
) -> Result<DrawingArea<DB, Shift>, DrawError> {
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
pub(crate) const PALETTE: [RGBColor; 10] = [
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

/// Major grid lines.
pub(crate) const GRID_BOLD: RGBColor = RGBColor(215, 215, 215);
/// Minor grid lines.
pub(crate) const GRID_LIGHT: RGBColor = RGBColor(238, 238, 238);
/// Heat-map cells without a valid value.
pub(crate) const MISSING: RGBColor = RGBColor(190, 190, 190);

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
pub(crate) fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let pos = t * (VIRIDIS.len() - 1) as f64;
    let i = (pos.floor() as usize).min(VIRIDIS.len() - 2);
    let f = pos - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends() {
        let RGBColor(r, g, b) = viridis(0.0);
        assert_eq!((r, g, b), (0x44, 0x01, 0x54));
        let RGBColor(r, g, b) = viridis(1.0);
        assert_eq!((r, g, b), (0xfd, 0xe7, 0x25));
        let RGBColor(r, _, _) = viridis(f64::NAN);
        assert_eq!(r, 0x44);
    }

    #[test]
    fn viridis_hits_its_samples_and_clamps() {
        for (i, &(r, g, b)) in VIRIDIS.iter().enumerate() {
            let RGBColor(vr, vg, vb) = viridis(i as f64 / 9.0);
            assert_eq!((vr, vg, vb), (r, g, b), "sample {i}");
        }
        let RGBColor(r, g, b) = viridis(-3.0);
        assert_eq!((r, g, b), VIRIDIS[0]);
        let RGBColor(r, g, b) = viridis(f64::INFINITY);
        assert_eq!((r, g, b), VIRIDIS[0]);
        let RGBColor(r, g, b) = viridis(7.0);
        assert_eq!((r, g, b), VIRIDIS[9]);
    }

    #[test]
    fn scale_is_clamped_and_lengths_are_at_least_one_pixel() {
        let sc = Scale::for_figure(1200, 800);
        assert_eq!(sc.s, 1.0);
        assert_eq!((sc.title, sc.label, sc.tick, sc.legend), (34.0, 28.0, 24.0, 24.0));
        assert_eq!(Scale::for_figure(2400, 800).s, 1.0);
        assert_eq!(Scale::for_figure(64, 64).s, 0.5);
        assert_eq!(Scale::for_figure(20_000, 20_000).s, 3.0);
        assert_eq!(Scale::new(f64::NAN).s, 1.0);
        assert_eq!(sc.px(0.1), 1);
        assert_eq!(sc.upx(8.0), 8);
    }

    #[test]
    fn pale_blends_towards_white() {
        let RGBColor(r, g, b) = pale(RGBColor(0, 100, 255), 0.5);
        assert_eq!((r, g, b), (128, 178, 255));
        let RGBColor(r, g, b) = pale(RGBColor(10, 20, 30), 0.0);
        assert_eq!((r, g, b), (10, 20, 30));
    }

    #[test]
    fn embedded_font_registers() {
        ensure_font().unwrap();
        ensure_font().unwrap();
    }
}
