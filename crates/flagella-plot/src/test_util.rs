//! Test helpers: scratch output directories and checks of the written PNG and SVG files.

use std::path::{Path, PathBuf};

use crate::output_paths;

/// A fresh output directory; `FLAGELLA_PLOT_DIR` (if set) keeps the figures for viewing.
pub(crate) struct OutDir {
    pub(crate) path: PathBuf,
    keep: bool,
}

impl OutDir {
    pub(crate) fn new(name: &str) -> Self {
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
pub(crate) fn check_outputs(stem: &Path, size: (u32, u32), texts: &[&str]) {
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
