//! Figures for reports and papers: line plots, heat maps with a colour bar, and grids of
//! quiver (arrow) panels. Every figure is written twice, as `<stem>.png` and `<stem>.svg`.
//! The crate knows nothing of the physics; it draws what the caller gives it.
//!
//! Text is rendered with DejaVu Sans, embedded in the library (`assets/DejaVuSans.ttf`,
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
//! are reported as errors ([`PlotError`]).
//!
//! ```no_run
//! use flagella_plot::{line_plot, LinePlot, Series, Style};
//!
//! let plot = LinePlot {
//!     x_label: "Frequency f (Hz)".into(),
//!     y_label: "Speed U (mm/s)".into(),
//!     series: vec![Series::new("RSS", vec![(1.0, 0.8), (2.0, 1.6)], Style::LinePoints)],
//!     ..LinePlot::default()
//! };
//! line_plot(&plot, std::path::Path::new("out/speed"))?; // out/speed.png, out/speed.svg
//! # Ok::<(), flagella_plot::PlotError>(())
//! ```

mod axis;
mod error;
mod grid;
mod heatmap;
mod legend;
mod line;
mod marker;
mod quiver;
mod render;
mod style;
#[cfg(test)]
mod test_util;
mod ticks;

use std::path::{Path, PathBuf};

pub use error::{PlotError, Result};
pub use heatmap::{heat_map, HeatMap};
pub use line::{line_plot, LinePlot, Series};
pub use marker::{Marker, MarkerShape};
pub use quiver::{quiver_panels, Arrow, QuiverPanel};
pub use style::Style;

/// The two files written for `stem`: `(<stem>.png, <stem>.svg)`. The suffixes are
/// appended, so a stem may itself contain dots.
pub fn output_paths(stem: &Path) -> (PathBuf, PathBuf) {
    let mut png = stem.as_os_str().to_owned();
    png.push(".png");
    let mut svg = stem.as_os_str().to_owned();
    svg.push(".svg");
    (PathBuf::from(png), PathBuf::from(svg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_paths_append_suffixes() {
        let (png, svg) = output_paths(Path::new("out/fig.v2"));
        assert_eq!(png, Path::new("out/fig.v2.png"));
        assert_eq!(svg, Path::new("out/fig.v2.svg"));
    }

    #[test]
    fn output_paths_of_a_bare_name() {
        let (png, svg) = output_paths(Path::new("fig"));
        assert_eq!(
            (png.as_path(), svg.as_path()),
            (Path::new("fig.png"), Path::new("fig.svg"))
        );
    }
}
