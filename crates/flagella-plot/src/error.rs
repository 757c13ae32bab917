//! The crate's error type: what can go wrong when a figure is checked, drawn or written.

use std::path::PathBuf;

use plotters::drawing::DrawingAreaErrorKind;
use thiserror::Error;

/// An error while producing a figure.
#[derive(Debug, Error)]
pub enum PlotError {
    /// The embedded font could not be registered with plotters.
    #[error("the embedded DejaVu Sans font could not be parsed")]
    Font,
    /// The requested figure size is too small or too large.
    #[error("figure {}: size {width}x{height} px is out of range", path.display())]
    Size {
        /// Stem of the figure.
        path: PathBuf,
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// A heat map has a different number of value rows than y coordinates.
    #[error("heat map has {rows} value rows but {y_len} y coordinates")]
    HeatMapRows {
        /// Number of value rows.
        rows: usize,
        /// Number of y coordinates.
        y_len: usize,
    },
    /// A row of a heat map has a different number of values than x coordinates.
    #[error("heat map row {row} has {len} values but there are {x_len} x coordinates")]
    HeatMapRow {
        /// Index of the offending row.
        row: usize,
        /// Number of values in that row.
        len: usize,
        /// Number of x coordinates.
        x_len: usize,
    },
    /// The output directory could not be created.
    #[error("creating {}", path.display())]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The plotting backend failed while drawing a figure.
    #[error("drawing {}: {message}", path.display())]
    Draw {
        /// The output file being drawn.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
    /// The finished figure could not be written.
    #[error("writing {}: {message}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

/// The result of a plotting call.
pub type Result<T, E = PlotError> = std::result::Result<T, E>;

/// A drawing failure inside a figure, before the output path is attached
/// (see [`DrawError::at`]).
#[derive(Debug)]
pub(crate) struct DrawError(String);

impl DrawError {
    /// The [`PlotError::Draw`] for the output file `path`.
    pub(crate) fn at(self, path: impl Into<PathBuf>) -> PlotError {
        PlotError::Draw {
            path: path.into(),
            message: self.0,
        }
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_path() {
        let e = PlotError::Size {
            path: "out/fig".into(),
            width: 0,
            height: 10,
        };
        assert_eq!(e.to_string(), "figure out/fig: size 0x10 px is out of range");
        let e = DrawError("Bad layout".into()).at("out/fig.png");
        assert_eq!(e.to_string(), "drawing out/fig.png: Bad layout");
        let e = PlotError::CreateDir {
            path: "out".into(),
            source: std::io::Error::other("denied"),
        };
        assert_eq!(e.to_string(), "creating out");
        assert!(std::error::Error::source(&e).is_some());
    }

    #[test]
    fn is_send_sync_static() {
        fn check<E: std::error::Error + Send + Sync + 'static>() {}
        check::<PlotError>();
    }
}
