//! Atomic file writes: every output goes to a temporary file beside its destination, is
//! flushed to disk and renamed into place, so an interrupted run never leaves a half-written
//! file under the final name.

use crate::{FlagellaError, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary sibling of `path`: `.<name>.tmp.<pid>`.
pub fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp.{}", std::process::id()))
}

/// If `name` is the file name of a temporary file of [`write_bytes`] (`.<target>.tmp.<pid>`),
/// the target's file name and the writer's process id, so that the temporary files left by
/// a writer killed before its rename can be found and removed.
pub fn temporary_target(name: &str) -> Option<(&str, u32)> {
    let (target, pid) = name.strip_prefix('.')?.rsplit_once(".tmp.")?;
    if target.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((target, pid.parse().ok()?))
}

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename, then a best-effort
/// fsync of the directory); the temporary file is removed on failure.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary(path);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
        return result;
    }
    if let Some(parent) = path.parent() {
        if let Ok(d) = std::fs::File::open(parent) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// [`write_bytes`] with the error naming the path.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    write_bytes(path, bytes).map_err(|e| FlagellaError::io(path, e))
}

/// Pretty JSON of `value` with a trailing newline, written atomically.
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|e| io_error(path, e))? + "\n";
    write(path, text.as_bytes())
}

/// An I/O problem on `path` described by `e`.
pub fn io_error(path: &Path, e: impl std::fmt::Display) -> FlagellaError {
    FlagellaError::io_message(path, e.to_string())
}
