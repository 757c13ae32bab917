//! Output directories that hold one complete run or nothing new.
//!
//! A run writes into a staging directory beside its destination (`.<name>.partial.<pid>`);
//! [`OutputDir::commit`] writes `manifest.json` (every file with its size and SHA-256, and the
//! program version) and then puts the staging directory in place of the destination, so a
//! destination directory always holds the files of exactly one finished run: no stale files
//! of an earlier run, no half-written mix. A failed run removes its staging directory (the
//! destination is untouched); a killed one leaves only the clearly marked `.partial`
//! directory. An existing destination is replaced only when it is empty or was written by
//! flagella (has a `manifest.json`), never a directory of other files.

use super::atomic::io_error;
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The manifest's name.
pub const MANIFEST: &str = "manifest.json";

/// One written file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// Path relative to the output directory, `/`-separated.
    pub path: String,
    /// Size (bytes).
    pub bytes: u64,
    /// SHA-256 of the contents, lower-case hex.
    pub sha256: String,
}

/// `manifest.json`: the completion marker of an output directory.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct OutputManifest {
    /// The program that wrote it.
    pub program: String,
    /// Its version.
    pub version: String,
    /// The git commit it was built from ([`crate::GIT_COMMIT`]).
    #[serde(default)]
    pub commit: String,
    /// Always true: a manifest is written last, when every file is complete.
    pub complete: bool,
    /// Every file, sorted by path.
    pub files: Vec<ManifestEntry>,
}

/// SHA-256 of `bytes` as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// A staging directory for the outputs of one run.
#[derive(Debug)]
pub struct OutputDir {
    destination: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputDir {
    /// Prepares to write the outputs for `destination` (refusing a destination that is a
    /// file, or a non-empty directory that flagella did not write).
    pub fn create(destination: &Path) -> Result<Self> {
        if destination.exists() {
            if !destination.is_dir() {
                return Err(FlagellaError::io_message(
                    destination,
                    "exists and is not a directory",
                ));
            }
            let empty = std::fs::read_dir(destination)
                .map_err(|e| FlagellaError::io(destination, e))?
                .next()
                .is_none();
            let ours = std::fs::read_to_string(destination.join(MANIFEST))
                .ok()
                .and_then(|t| serde_json::from_str::<OutputManifest>(&t).ok())
                .is_some();
            if !empty && !ours {
                return Err(FlagellaError::io_message(
                    destination,
                    "exists, is not empty and does not hold a run's outputs (no run manifest.json): choose \
                     another output directory or empty this one",
                ));
            }
        }
        let name = destination
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        let parent = match destination.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(|e| FlagellaError::io(&parent, e))?;
        let staging = parent.join(format!(".{name}.partial.{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(|e| FlagellaError::io(&staging, e))?;
        }
        std::fs::create_dir_all(&staging).map_err(|e| FlagellaError::io(&staging, e))?;
        Ok(OutputDir {
            destination: destination.to_path_buf(),
            staging,
            committed: false,
        })
    }

    /// Where to write the files now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The final directory.
    pub fn destination(&self) -> &Path {
        &self.destination
    }

    /// Writes the manifest and moves the outputs into place.
    pub fn commit(mut self) -> Result<OutputManifest> {
        let mut files = Vec::new();
        collect(&self.staging, &self.staging, &mut files)?;
        files.sort_by(|a, b| a.path.cmp(&b.path));
        let manifest = OutputManifest {
            program: "flagella".into(),
            version: crate::VERSION.into(),
            commit: crate::GIT_COMMIT.into(),
            complete: true,
            files,
        };
        super::atomic::write_json(&self.staging.join(MANIFEST), &manifest)?;
        let old = self.staging.with_file_name(
            self.staging
                .file_name()
                .map(|n| n.to_string_lossy().replace(".partial.", ".old."))
                .unwrap_or_default(),
        );
        if self.destination.exists() {
            std::fs::rename(&self.destination, &old).map_err(|e| FlagellaError::io(&self.destination, e))?;
        }
        std::fs::rename(&self.staging, &self.destination)
            .map_err(|e| FlagellaError::io(&self.destination, e))?;
        self.committed = true;
        if old.exists() {
            std::fs::remove_dir_all(&old).map_err(|e| FlagellaError::io(&old, e))?;
        }
        Ok(manifest)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Every file below `dir` with its size and hash, paths relative to `root`.
fn collect(root: &Path, dir: &Path, out: &mut Vec<ManifestEntry>) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|e| FlagellaError::io(dir, e))?;
    for entry in entries {
        let entry = entry.map_err(|e| FlagellaError::io(dir, e))?;
        let path = entry.path();
        if path.is_dir() {
            collect(root, &path, out)?;
        } else {
            let bytes = std::fs::read(&path).map_err(|e| io_error(&path, e))?;
            let relative = path.strip_prefix(root).unwrap_or(&path);
            out.push(ManifestEntry {
                path: relative
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy())
                    .collect::<Vec<_>>()
                    .join("/"),
                bytes: bytes.len() as u64,
                sha256: sha256_hex(&bytes),
            });
        }
    }
    Ok(())
}

/// Checks every file of the manifest of `dir` against its size and hash.
pub fn verify(dir: &Path) -> Result<OutputManifest> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|e| FlagellaError::io(&path, e))?;
    let manifest: OutputManifest = serde_json::from_str(&text)
        .map_err(|e| FlagellaError::io_message(&path, format!("not a manifest: {e}")))?;
    for f in &manifest.files {
        let file = dir.join(&f.path);
        let bytes = std::fs::read(&file).map_err(|e| FlagellaError::io(&file, e))?;
        if bytes.len() as u64 != f.bytes || sha256_hex(&bytes) != f.sha256 {
            return Err(FlagellaError::io_message(
                &file,
                "differs from its manifest entry (changed or truncated)",
            ));
        }
    }
    Ok(manifest)
}
