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
