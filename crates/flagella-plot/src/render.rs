//! The rendering driver: checks the figure size, creates the output directory and draws a
//! figure once per backend, into `<stem>.png` (bitmap) and `<stem>.svg`.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{DrawError, PlotError, Result};
use crate::output_paths;
use crate::style::ensure_font;

/// A figure that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Draws the whole figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError>;
}

/// Smallest and largest accepted figure side, in pixels.
const SIZE_LIMITS: (u32, u32) = (64, 20_000);

/// Draws `figure` once per backend into `<stem>.png` and `<stem>.svg`, each of `size` pixels.
pub(crate) fn render(stem: &Path, size: (u32, u32), figure: &impl Figure) -> Result<()> {
    ensure_font()?;
    let (min, max) = SIZE_LIMITS;
    if size.0 < min || size.1 < min || size.0 > max || size.1 > max {
        return Err(PlotError::Size {
            path: stem.to_path_buf(),
            width: size.0,
            height: size.1,
        });
    }
    if let Some(parent) = stem.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|source| PlotError::CreateDir {
                path: parent.to_path_buf(),
                source,
            })?;
        }
    }
    let (png, svg) = output_paths(stem);
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        figure.draw(&root).map_err(|e| e.at(&png))?;
        root.present().map_err(|e| PlotError::Write {
            path: png.clone(),
            message: e.to_string(),
        })?;
    }
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        figure.draw(&root).map_err(|e| e.at(&svg))?;
        root.present().map_err(|e| PlotError::Write {
            path: svg.clone(),
            message: e.to_string(),
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::OutDir;

    /// A white figure with one black square.
    struct Square;

    impl Figure for Square {
        fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
            root.fill(&WHITE)?;
            root.draw(&Rectangle::new([(10, 10), (50, 50)], BLACK.filled()))?;
            Ok(())
        }
    }

    #[test]
    fn writes_both_files_and_creates_the_directory() {
        let dir = OutDir::new("render");
        let stem = dir.path.join("nested/deeper/square");
        render(&stem, (64, 80), &Square).unwrap();
        let (png, svg) = output_paths(&stem);
        assert!(png.exists() && svg.exists());
    }

    #[test]
    fn sizes_out_of_range_are_errors() {
        let dir = OutDir::new("render-size");
        for size in [(63, 100), (100, 63), (20_001, 100), (0, 0)] {
            let err = render(&dir.path.join("bad"), size, &Square).unwrap_err();
            assert!(
                matches!(err, PlotError::Size { width, height, .. } if (width, height) == size),
                "{err}"
            );
        }
        assert!(!output_paths(&dir.path.join("bad")).0.exists());
    }

    #[test]
    fn an_unwritable_directory_is_an_error() {
        let dir = OutDir::new("render-dir");
        let file = dir.path.join("file");
        std::fs::write(&file, b"not a directory").unwrap();
        let err = render(&file.join("fig"), (100, 100), &Square).unwrap_err();
        assert!(matches!(err, PlotError::CreateDir { .. }), "{err}");
    }
}
