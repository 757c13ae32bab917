//! Physical ranges of the inputs and the bounds on the size of a problem.
//!
//! Every numeric input has a range where it makes physical sense; values outside are refused
//! before anything is computed, with the key and the range in the error, so an absurd value
//! (`1e300`, `1e-300`) never reaches the numerics, where it would overflow, underflow or
//! allocate without bound. The ranges are generous: from molecular to building scale for
//! lengths, from gases to pitch for viscosities.

use crate::{FlagellaError, Result};
use std::sync::atomic::{AtomicU64, Ordering};

/// A process-wide memory budget in bytes set by a front end (`--max-memory`); 0: none.
static MEMORY_OVERRIDE: AtomicU64 = AtomicU64::new(0);

/// Sets (or, with `None`, clears) the process-wide memory budget (bytes) that replaces the
/// machine's available memory as the default limit.
pub fn set_memory_limit(bytes: Option<u64>) {
    MEMORY_OVERRIDE.store(bytes.unwrap_or(0), Ordering::Relaxed);
}

/// The memory a computation may use (bytes): the process-wide budget if set, else 90 % of
/// the memory the operating system reports available (`MemAvailable` of `/proc/meminfo`),
/// else 8 GB.
pub fn memory_limit() -> f64 {
    match MEMORY_OVERRIDE.load(Ordering::Relaxed) {
        0 => available_memory().map_or(8e9, |b| 0.9 * b),
        b => b as f64,
    }
}

fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// `bytes` in GB, MB or kB, whichever reads best.
pub fn bytes_text(bytes: f64) -> String {
    if bytes >= 1e9 {
        format!("{:.3} GB", bytes / 1e9)
    } else if bytes >= 1e6 {
        format!("{:.3} MB", bytes / 1e6)
    } else {
        format!("{:.3} kB", bytes / 1e3)
    }
}

/// Refuses `bytes` of memory for `what` beyond `limit`, saying what to change (`advice`).
pub fn require_memory(what: &str, bytes: f64, limit: f64, key: &str, advice: &str) -> Result<()> {
    if bytes <= limit {
        return Ok(());
    }
    Err(FlagellaError::invalid(
        key,
        format!("{what} needs {}", bytes_text(bytes)),
        format!(
            "beyond the memory limit of {} (the machine's available memory, or \
             discretization.max_memory_gb / --max-memory): {advice}",
            bytes_text(limit)
        ),
    ))
}

/// Largest length of any part (m): 1 km.
pub const MAX_LENGTH: f64 = 1e3;
/// Smallest positive length of any part (m): 1 nm.
pub const MIN_LENGTH: f64 = 1e-9;
/// Largest distance of a point from the origin (m).
pub const MAX_POSITION: f64 = 1e6;
/// Viscosity range (Pa s): from gases (1e-5) to far beyond glycerin, down to 1e-9.
pub const VISCOSITY: (f64, f64) = (1e-9, 1e12);
/// Largest density (kg/m^3).
pub const MAX_DENSITY: f64 = 1e6;
/// Mass range (kg): from a bacterium (1e-15) to a tonne.
pub const MASS: (f64, f64) = (1e-18, 1e6);
/// Moment-of-inertia range (kg m^2).
pub const INERTIA: (f64, f64) = (1e-40, 1e9);
/// Largest gravitational acceleration (m/s^2).
pub const MAX_GRAVITY: f64 = 1e4;
/// Drag-factor range (dimensionless).
pub const FACTOR: (f64, f64) = (1e-6, 1e6);
/// Largest spin rate (rad/s).
pub const MAX_SPIN_RATE: f64 = 1e6;
/// Largest angle (rad) of a phase or an initial pitch.
pub const MAX_ANGLE: f64 = 1e6;
/// Shortest time step (s).
pub const MIN_TIME_STEP: f64 = 1e-9;
/// Longest duration (s).
pub const MAX_DURATION: f64 = 1e9;
/// Largest number of nodes of one filament.
pub const MAX_NODES_PER_FILAMENT: usize = 200_000;
/// Largest number of nodes of all filaments together (dense or not).
pub const MAX_NODES: usize = 2_000_000;
/// Largest controller gain or weight, in its unit.
pub const MAX_GAIN: f64 = 1e12;

/// Checks `low <= value <= high` (finite), naming `field` and the range (with `unit`).
pub fn require_in(field: &str, value: f64, low: f64, high: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(FlagellaError::invalid(
            field,
            value,
            format!("must be a finite number in [{low:e}, {high:e}] {unit}"),
        ))
    }
}

/// A positive length in `[MIN_LENGTH, MAX_LENGTH]` (m).
pub fn require_length(field: &str, value: f64) -> Result<f64> {
    require_in(field, value, MIN_LENGTH, MAX_LENGTH, "m")
}

/// A length that may be zero: `0` or in `[MIN_LENGTH, MAX_LENGTH]` (m).
pub fn require_length_or_zero(field: &str, value: f64) -> Result<f64> {
    if value == 0.0 {
        Ok(0.0)
    } else {
        require_in(field, value, MIN_LENGTH, MAX_LENGTH, "m (or 0)")
    }
}

/// A point whose components lie within `MAX_POSITION` (m) of the origin.
pub fn require_point(field: &str, p: &crate::Vec3) -> Result<()> {
    if p.iter().all(|c| c.is_finite() && c.abs() <= MAX_POSITION) {
        Ok(())
    } else {
        Err(FlagellaError::invalid(
            field,
            format!("[{}, {}, {}]", p.x, p.y, p.z),
            format!("components must be finite and within {MAX_POSITION:e} m"),
        ))
    }
}

/// A spin rate within `MAX_SPIN_RATE` (rad/s) in magnitude.
pub fn require_spin_rate(field: &str, value: f64) -> Result<f64> {
    require_in(field, value, -MAX_SPIN_RATE, MAX_SPIN_RATE, "rad/s")
}

/// An angle within `MAX_ANGLE` (rad) in magnitude.
pub fn require_angle(field: &str, value: f64) -> Result<f64> {
    require_in(field, value, -MAX_ANGLE, MAX_ANGLE, "rad")
}
