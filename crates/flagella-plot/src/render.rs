//! The rendering driver: checks the figure size, creates the output directory and draws a
//! figure once per backend, into `<stem>.png` (bitmap) and `<stem>.svg`.
//!
//! The bitmap is drawn into an RGB buffer and encoded here with the `png` crate, with the
//! settings plotters' own encoder (through `image`) used: fast compression, adaptive
//! filtering starting from `Sub`. The files are byte for byte the ones `image` wrote, without
//! compiling `image` and its JPEG and BMP codecs.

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
        let mut pixels = vec![0u8; 3 * size.0 as usize * size.1 as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
            figure.draw(&root).map_err(|e| e.at(&png))?;
            root.present().map_err(|e| DrawError::from(e).at(&png))?;
        }
        write_png(&png, size, &pixels).map_err(|message| PlotError::Write {
            path: png.clone(),
            message,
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

/// Writes the RGB `pixels` of a `size` image to `path` as an 8-bit RGB PNG.
fn write_png(path: &Path, size: (u32, u32), pixels: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    encoder.set_filter(png::FilterType::Sub);
    encoder.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    writer.write_image_data(pixels).map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())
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
