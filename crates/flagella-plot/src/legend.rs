//! Legends of line plots: the entries (a glyph in the series' style and colour beside its
//! label), their box measured in pixels from the font, where the box goes, and its drawing.
//!
//! Placement never covers data: the box goes into the first corner of the axes (upper right,
//! upper left, lower right, lower left) in which no point and no line segment of any series
//! (labelled or not) meets the box, tested exactly in axis fractions (segments are clipped
//! against the box, points inflated by their marker radius). When every corner holds data the
//! legend goes outside, to the right of the axes ([`Placement::Outside`]), and the axes are
//! narrowed to make room.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::DrawError;
use crate::style::{text_size, text_style, Scale, Style};

/// One legend row: the series' style and colour, and its label.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Entry {
    /// Label text.
    pub(crate) label: String,
    /// How the series is drawn (the glyph copies it).
    pub(crate) style: Style,
    /// The series' colour.
    pub(crate) color: RGBColor,
}

/// A corner of the axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

impl Corner {
    /// All corners in order of preference.
    pub(crate) const ALL: [Corner; 4] = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ];

    /// The box `(u0, u1, v0, v1)` in axis fractions (`v` upwards) of a legend of `(w, h)`
    /// fractions at `gap` fractions from the edges.
    pub(crate) fn rect(self, (w, h): (f64, f64), (gu, gv): (f64, f64)) -> [f64; 4] {
        let (right, top) = match self {
            Corner::UpperRight => (true, true),
            Corner::UpperLeft => (false, true),
            Corner::LowerRight => (true, false),
            Corner::LowerLeft => (false, false),
        };
        let (u0, u1) = if right {
            (1.0 - gu - w, 1.0 - gu)
        } else {
            (gu, gu + w)
        };
        let (v0, v1) = if top {
            (1.0 - gv - h, 1.0 - gv)
        } else {
            (gv, gv + h)
        };
        [u0, u1, v0, v1]
    }
}

/// Where a legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Placement {
    /// Inside the axes, in this corner (its box covers no data).
    Inside(Corner),
    /// Outside, to the right of the axes.
    Outside,
}

/// The data of a plot in axis fractions (`0..1` across the axes, `v` upwards), as the
/// legend placement sees it.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Footprint {
    /// Polylines (line and dashed series).
    pub(crate) lines: Vec<Vec<(f64, f64)>>,
    /// Marker centres.
    pub(crate) points: Vec<(f64, f64)>,
    /// Marker radius in fractions `(along u, along v)`.
    pub(crate) radius: (f64, f64),
}

impl Footprint {
    /// Whether any point or line of the footprint meets the box `[u0, u1, v0, v1]`.
    pub(crate) fn meets(&self, [u0, u1, v0, v1]: [f64; 4]) -> bool {
        let (ru, rv) = self.radius;
        let dot = self
            .points
            .iter()
            .any(|&(u, v)| u >= u0 - ru && u <= u1 + ru && v >= v0 - rv && v <= v1 + rv);
        dot || self.lines.iter().any(|line| {
            line.windows(2)
                .any(|s| segment_meets(s[0], s[1], [u0, u1, v0, v1]))
                || (line.len() == 1 && segment_meets(line[0], line[0], [u0, u1, v0, v1]))
        })
    }

    /// The first corner whose box (of `size` fractions at `gap` from the edges) meets no
    /// data, else [`Placement::Outside`].
    pub(crate) fn placement(&self, size: (f64, f64), gap: (f64, f64)) -> Placement {
        if size.0 + 2.0 * gap.0 > 1.0 || size.1 + 2.0 * gap.1 > 1.0 {
            return Placement::Outside;
        }
        Corner::ALL
            .into_iter()
            .find(|c| !self.meets(c.rect(size, gap)))
            .map_or(Placement::Outside, Placement::Inside)
    }
}

/// Whether the segment `a`-`b` meets the box `[u0, u1, v0, v1]` (Liang-Barsky clipping).
pub(crate) fn segment_meets(a: (f64, f64), b: (f64, f64), [u0, u1, v0, v1]: [f64; 4]) -> bool {
    let (du, dv) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-du, a.0 - u0), (du, u1 - a.0), (-dv, a.1 - v0), (dv, v1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Pixel lengths of a legend at scale `sc`.
#[derive(Debug, Clone, Copy)]
struct Metrics {
    pad: i32,
    glyph: i32,
    gap: i32,
    row: i32,
}

impl Metrics {
    fn new(sc: &Scale, text_h: i32) -> Self {
        Self {
            pad: sc.px(12.0),
            glyph: sc.px(48.0),
            gap: sc.px(10.0),
            row: text_h.max(sc.px(12.0)) + sc.px(8.0),
        }
    }
}

/// Width and height (pixels) of the legend box of `entries`.
pub(crate) fn measure<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    sc: &Scale,
) -> (i32, i32) {
    if entries.is_empty() {
        return (0, 0);
    }
    let style = text_style(sc.legend);
    let text_h = text_size(area, "Ag", &style).1 as i32;
    let m = Metrics::new(sc, text_h);
    let widest = entries
        .iter()
        .map(|e| text_size(area, &e.label, &style).0 as i32)
        .max()
        .unwrap_or(0);
    (
        2 * m.pad + m.glyph + m.gap + widest,
        2 * m.pad + m.row * entries.len() as i32 - sc.px(8.0),
    )
}

/// Draws the legend box of `entries` with its upper-left corner at `(x, y)` (pixels of
/// `area`).
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    sc: &Scale,
    (x, y): (i32, i32),
) -> Result<(), DrawError> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = measure(area, entries, sc);
    let style = text_style(sc.legend);
    let text_h = text_size(area, "Ag", &style).1 as i32;
    let m = Metrics::new(sc, text_h);
    area.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))?;
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        RGBColor(120, 120, 120).stroke_width(1),
    ))?;
    for (k, e) in entries.iter().enumerate() {
        let cy = y + m.pad + m.row * k as i32 + text_h / 2;
        let gx = x + m.pad;
        draw_glyph(area, e, sc, (gx, cy), m.glyph)?;
        area.draw_text(
            &e.label,
            &style.pos(Pos::new(HPos::Left, VPos::Center)),
            (gx + m.glyph + m.gap, cy),
        )?;
    }
    Ok(())
}

/// The glyph of an entry: a short stretch of its line (solid, dashed or faint) and/or a dot,
/// `len` pixels long from `(x, y)`.
fn draw_glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    e: &Entry,
    sc: &Scale,
    (x, y): (i32, i32),
    len: i32,
) -> Result<(), DrawError> {
    let line = e.style.line_style(e.color, sc);
    match e.style {
        Style::Line | Style::LinePoints | Style::Faint => {
            area.draw(&PathElement::new(vec![(x, y), (x + len, y)], line))?;
        }
        Style::Dashed => {
            let d = (len - sc.px(9.0)) / 2;
            area.draw(&PathElement::new(vec![(x, y), (x + d, y)], line))?;
            area.draw(&PathElement::new(vec![(x + len - d, y), (x + len, y)], line))?;
        }
        Style::Points => {}
    }
    if matches!(e.style, Style::Points | Style::LinePoints) {
        area.draw(&Circle::new((x + len / 2, y), sc.px(6.0), e.color.filled()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_meet_boxes_exactly() {
        let unit = [0.0, 1.0, 0.0, 1.0];
        // Crossing, inside, touching, missing, degenerate.
        assert!(segment_meets((-1.0, 0.5), (2.0, 0.5), unit));
        assert!(segment_meets((0.2, 0.2), (0.3, 0.3), unit));
        assert!(segment_meets((1.0, 2.0), (1.0, -2.0), unit));
        assert!(!segment_meets((1.1, 2.0), (1.1, -2.0), unit));
        assert!(!segment_meets(
            (1.5, 0.0),
            (0.0, 1.5 + 1e-9),
            [0.0, 0.7, 0.0, 0.7]
        ));
        // A diagonal that cuts the corner of the box although both ends lie far outside.
        assert!(segment_meets((0.85, 1.1), (1.1, 0.85), [0.8, 1.0, 0.8, 1.0]));
        assert!(segment_meets((0.5, 0.5), (0.5, 0.5), unit));
        assert!(!segment_meets((1.5, 0.5), (1.5, 0.5), unit));
    }

    #[test]
    fn corner_boxes() {
        let r = Corner::UpperRight.rect((0.3, 0.2), (0.01, 0.02));
        let want = [0.69, 0.99, 0.78, 0.98];
        assert!(r.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12), "{r:?}");
        let r = Corner::LowerLeft.rect((0.3, 0.2), (0.01, 0.02));
        let want = [0.01, 0.31, 0.02, 0.22];
        assert!(r.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12), "{r:?}");
    }

    #[test]
    fn placement_avoids_every_point_and_segment() {
        let size = (0.3, 0.2);
        let gap = (0.0, 0.0);
        let line = |pts: &[(f64, f64)]| Footprint {
            lines: vec![pts.to_vec()],
            ..Footprint::default()
        };
        assert_eq!(
            Footprint::default().placement(size, gap),
            Placement::Inside(Corner::UpperRight)
        );
        // A rising diagonal leaves the upper left free.
        assert_eq!(
            line(&[(0.0, 0.0), (1.0, 1.0)]).placement(size, gap),
            Placement::Inside(Corner::UpperLeft)
        );
        // A band filling the whole axes (an oscillation over many periods): outside.
        let band: Vec<(f64, f64)> = (0..=200)
            .map(|k| (k as f64 / 200.0, if k % 2 == 0 { 0.0 } else { 1.0 }))
            .collect();
        assert_eq!(line(&band).placement(size, gap), Placement::Outside);
        // Only the lower right is free of a horizontal line at the top and a rising one.
        let two = Footprint {
            lines: vec![vec![(0.0, 0.9), (1.0, 0.9)], vec![(0.0, 0.1), (0.5, 0.6)]],
            ..Footprint::default()
        };
        assert_eq!(two.placement(size, gap), Placement::Inside(Corner::LowerRight));
        // A marker just outside the box still meets it through its radius.
        let dot = Footprint {
            points: vec![(0.65, 0.95)],
            radius: (0.01, 0.01),
            ..Footprint::default()
        };
        assert_eq!(dot.placement(size, gap), Placement::Inside(Corner::UpperRight));
        let dot = Footprint {
            radius: (0.06, 0.06),
            ..dot
        };
        assert_eq!(dot.placement(size, gap), Placement::Inside(Corner::UpperLeft));
        // A legend larger than the axes goes outside.
        assert_eq!(
            Footprint::default().placement((0.9, 0.6), (0.06, 0.0)),
            Placement::Outside
        );
    }
}
