//! Heat-map markers: labelled points ([`Marker`]) drawn as a white triangle, circle or star
//! with a black outline, their label in a white box beside them.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::error::DrawError;
use crate::style::{text_size, text_style, Scale};

/// Shape of a [`Marker`] on a [`HeatMap`](crate::HeatMap).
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

/// A labelled point drawn on top of a [`HeatMap`](crate::HeatMap) (e.g. an optimum or a
/// reference design).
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

/// Draws one heat-map marker (white fill, black outline) and its label in a white box.
pub(crate) fn draw_marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sc: &Scale,
    m: &Marker,
    (mx, my): (i32, i32),
    (left, right): (i32, i32),
) -> Result<(), DrawError> {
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

/// The rows of a marker key: entries (shape, text) laid out left to right, wrapped to fit
/// `width` pixels; each row lists the indices of its entries.
pub(crate) fn key_rows(widths: &[i32], width: i32, gap: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0;
    for (i, w) in widths.iter().enumerate() {
        match rows.last_mut() {
            Some(row) if used + gap + w <= width => {
                row.push(i);
                used += gap + w;
            }
            _ => {
                rows.push(vec![i]);
                used = *w;
            }
        }
    }
    rows
}

/// Geometry of a marker key at scale `sc`: (glyph width, gap between glyph and text, gap
/// between entries, row height).
fn key_metrics<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, sc: &Scale) -> (i32, i32, i32, i32) {
    let text_h = text_size(root, "Ag", &text_style(sc.legend)).1 as i32;
    (
        sc.px(34.0),
        sc.px(8.0),
        sc.px(36.0),
        text_h.max(sc.px(30.0)) + sc.px(10.0),
    )
}

/// Pixel width of each key entry (glyph and text).
fn key_widths<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sc: &Scale,
    key: &[(MarkerShape, String)],
) -> Vec<i32> {
    let (glyph, inner, _, _) = key_metrics(root, sc);
    let style = text_style(sc.legend);
    key.iter()
        .map(|(_, t)| glyph + inner + text_size(root, t, &style).0 as i32)
        .collect()
}

/// Height (pixels) of the key of `key` wrapped to `width`, with a margin above.
pub(crate) fn key_height<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sc: &Scale,
    key: &[(MarkerShape, String)],
    width: i32,
) -> i32 {
    if key.is_empty() {
        return 0;
    }
    let (_, _, gap, row) = key_metrics(root, sc);
    key_rows(&key_widths(root, sc, key), width, gap).len() as i32 * row + sc.px(8.0)
}

/// Draws the key (each shape as on the map, then its text), rows centred on `centre_x`,
/// the first row's centre line at `top + row / 2`; wrapped to `width` pixels.
pub(crate) fn draw_key<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    sc: &Scale,
    key: &[(MarkerShape, String)],
    (centre_x, top): (i32, i32),
    width: i32,
) -> Result<(), DrawError> {
    let (glyph, inner, gap, row) = key_metrics(root, sc);
    let widths = key_widths(root, sc, key);
    let style = text_style(sc.legend);
    for (r, members) in key_rows(&widths, width, gap).iter().enumerate() {
        let total: i32 = members.iter().map(|&i| widths[i]).sum::<i32>() + gap * (members.len() as i32 - 1);
        let mut x = centre_x - total / 2;
        let y = top + row * r as i32 + row / 2;
        for &i in members {
            let (shape, text) = &key[i];
            let m = Marker {
                shape: *shape,
                ..Marker::default()
            };
            draw_marker(root, sc, &m, (x + glyph / 2, y), (x, x + glyph))?;
            root.draw_text(
                text,
                &style.pos(Pos::new(HPos::Left, VPos::Center)),
                (x + glyph + inner, y),
            )?;
            x += widths[i] + gap;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_rows_wrap_to_the_width() {
        assert_eq!(key_rows(&[100, 100, 100], 400, 20), vec![vec![0, 1, 2]]);
        assert_eq!(key_rows(&[100, 100, 100], 300, 20), vec![vec![0, 1], vec![2]]);
        // An entry wider than the row gets a row of its own.
        assert_eq!(key_rows(&[50, 500, 50], 300, 20), vec![vec![0], vec![1], vec![2]]);
        assert!(key_rows(&[], 300, 20).is_empty());
    }
}
