//! What a run will cost before it starts: steps, recorded samples, snapshots, memory and
//! output bytes, estimated from the configuration and checked against limits, so that a run
//! whose outputs cannot fit is refused at once with the key to change, instead of filling
//! the memory or the disk hours later.

use super::integrator::TimeStepping;
use crate::body::Robot;
use crate::limits::{memory_limit, require_memory};
use crate::{FlagellaError, Result};
use serde::Serialize;

/// Most ParaView snapshots (files) of one run.
pub const MAX_FRAMES: usize = 10_000;
/// Most output bytes of one run (5 GB).
pub const MAX_OUTPUT_BYTES: f64 = 5e9;

/// The estimated cost of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResourceEstimate {
    /// Time steps.
    pub steps: usize,
    /// Recorded samples (time-series rows).
    pub samples: usize,
    /// ParaView snapshots.
    pub frames: usize,
    /// Nodes of all flagella.
    pub nodes: usize,
    /// Memory held by the samples and snapshots (bytes).
    pub memory_bytes: f64,
    /// Bytes of `timeseries.csv` and the ParaView files.
    pub output_bytes: f64,
}

impl ResourceEstimate {
    /// The estimate for `robot` discretised with `segment_length`, stepped by `time`, with a
    /// snapshot every `frame_every` steps (0: none).
    pub fn new(robot: &Robot, segment_length: f64, time: &TimeStepping, frame_every: usize) -> Result<Self> {
        time.validate()?;
        let nodes: usize = robot
            .flagella_at(&robot.initial_phases(), segment_length)?
            .iter()
            .map(|f| f.node_count())
            .sum();
        let steps = time.steps();
        let samples = steps / time.output_every + 2;
        let frames = steps.checked_div(frame_every).map_or(0, |f| f + 2);
        let n = robot.count() as f64;
        // A sample holds a few scalars and per-flagellum vectors; a snapshot the nodes, their
        // radii and densities. A CSV cell is ~24 bytes; a VTK node ~150 bytes with the head.
        let sample_bytes = 200.0 + 80.0 * n;
        let frame_bytes = 500.0 + 96.0 * nodes as f64;
        let columns = 40.0 + 12.0 * n;
        Ok(ResourceEstimate {
            steps,
            samples,
            frames,
            nodes,
            memory_bytes: samples as f64 * sample_bytes + frames as f64 * frame_bytes,
            output_bytes: samples as f64 * columns * 24.0 + frames as f64 * (6e3 + 150.0 * nodes as f64),
        })
    }

    /// Refuses a run beyond the limits, naming the key to change and the value that fits.
    pub fn check(&self) -> Result<()> {
        if self.frames > MAX_FRAMES {
            let every = self.steps / (MAX_FRAMES - 2) + 1;
            return Err(FlagellaError::invalid(
                "time.vtk_every",
                format!("{} ParaView frames", self.frames),
                format!("at most {MAX_FRAMES} frames per run: use vtk_every >= {every} (or 0 for none)"),
            ));
        }
        if self.output_bytes > MAX_OUTPUT_BYTES {
            let factor = (self.output_bytes / MAX_OUTPUT_BYTES).ceil();
            return Err(FlagellaError::invalid(
                "time.output_every",
                format!("about {:.2} GB of output", self.output_bytes / 1e9),
                format!(
                    "at most {:.0} GB per run: record about {factor} times fewer steps (time.output_every, \
                     time.vtk_every) or shorten time.duration",
                    MAX_OUTPUT_BYTES / 1e9
                ),
            ));
        }
        require_memory(
            &format!("recording {} samples and {} frames", self.samples, self.frames),
            self.memory_bytes,
            memory_limit(),
            "time.output_every",
            "record fewer steps (time.output_every, time.vtk_every) or shorten time.duration",
        )
    }
}
