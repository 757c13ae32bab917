//! The body-frame loads tabulated over the spin phase and interpolated.
//!
//! In the body frame the loads depend only on the two phases. When the flagella spin with
//! opposite rates (`omega_2 = -omega_1`, the tumbling and attitude-control case) the phases
//! stay on the line `phi_1 + phi_2 = const`; with equal rates on `phi_2 - phi_1 = const`.
//! Along such a line the loads are smooth `2 pi`-periodic functions of `s = phi_1`, so `M`
//! equispaced samples and trigonometric interpolation,
//! `f(s) = sum_m f_m w_m(s)`, `w_m(s) = sin(M x / 2) cot(x / 2) / M`, `x = s - s_m` (even `M`),
//! converge spectrally. One table (built once per robot geometry) then serves every time
//! step of every run at any spin rate: the loads are linear in the rates at fixed phases.
//! Off the line the provider falls back to the direct solve.

use crate::dynamics::loads::{DirectLoads, LoadProvider, PhaseResponse};
use crate::{FlagellaError, Mat6, Result, Vec3};
use std::f64::consts::PI;

/// A line in the phase torus: `phi_2 = offset + slope phi_1`, `slope = -1` or `+1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseLine {
    /// `phi_2` at `phi_1 = 0` (rad).
    pub offset: f64,
    /// `-1` (opposite rates) or `+1` (equal rates).
    pub slope: f64,
}

impl PhaseLine {
    /// The line followed by opposite spin rates from the initial phases.
    pub fn counter_rotating(initial_phase: [f64; 2]) -> Self {
        PhaseLine {
            offset: initial_phase[0] + initial_phase[1],
            slope: -1.0,
        }
    }

    /// The line followed by equal spin rates from the initial phases.
    pub fn co_rotating(initial_phase: [f64; 2]) -> Self {
        PhaseLine {
            offset: initial_phase[1] - initial_phase[0],
            slope: 1.0,
        }
    }

    fn phase_at(&self, s: f64) -> [f64; 2] {
        [s, self.offset + self.slope * s]
    }

    /// Whether `phase` lies on the line (modulo `2 pi`).
    pub fn contains(&self, phase: [f64; 2]) -> bool {
        let expected = self.offset + self.slope * phase[0];
        let diff = (phase[1] - expected).rem_euclid(2.0 * PI);
        diff.min(2.0 * PI - diff) < 1e-9
    }
}

/// Tabulated loads along a phase line, falling back to the direct solve elsewhere.
pub struct TabulatedLoads {
    direct: DirectLoads,
    line: PhaseLine,
    table: Vec<PhaseResponse>,
    fallbacks: usize,
}

impl TabulatedLoads {
    /// Builds the table with `samples` (even, >= 8) direct solves along `line`.
    pub fn new(mut direct: DirectLoads, line: PhaseLine, samples: usize) -> Result<Self> {
        if samples < 8 || samples % 2 != 0 {
            return Err(FlagellaError::invalid(
                "phase_samples",
                samples,
                "must be an even number >= 8",
            ));
        }
        let table = (0..samples)
            .map(|m| direct.response(line.phase_at(2.0 * PI * m as f64 / samples as f64)))
            .collect::<Result<Vec<_>>>()?;
        Ok(TabulatedLoads {
            direct,
            line,
            table,
            fallbacks: 0,
        })
    }

    /// How many calls fell back to the direct solve.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }

    /// The trigonometric interpolation weights at `s`.
    fn weights(&self, s: f64) -> Vec<f64> {
        let m = self.table.len();
        let h = 2.0 * PI / m as f64;
        let s = s.rem_euclid(2.0 * PI);
        let nearest = (s / h).round() as usize % m;
        let offset = s - nearest as f64 * h;
        if offset.abs() < 1e-14 {
            let mut w = vec![0.0; m];
            w[nearest] = 1.0;
            return w;
        }
        (0..m)
            .map(|j| {
                let x = s - j as f64 * h;
                (0.5 * m as f64 * x).sin() / ((0.5 * x).tan() * m as f64)
            })
            .collect()
    }

    fn interpolate(&self, phase: [f64; 2]) -> Result<PhaseResponse> {
        let w = self.weights(phase[0]);
        let first = &self.table[0];
        let mut force = [[Vec3::zeros(); 2]; 2];
        let mut torque = [[Vec3::zeros(); 2]; 2];
        let mut resistance = first.resistance.map(|_| Mat6::zeros());
        let mut density: [Vec<Vec<Vec3>>; 2] = first.density.clone();
        for d in density.iter_mut() {
            for f in d.iter_mut() {
                f.iter_mut().for_each(|v| *v = Vec3::zeros());
            }
        }
        for (wm, r) in w.iter().zip(&self.table) {
            if *wm == 0.0 {
                continue;
            }
            for i in 0..2 {
                for j in 0..2 {
                    force[i][j] += *wm * r.force[i][j];
                    torque[i][j] += *wm * r.torque[i][j];
                }
            }
            if let (Some(acc), Some(k)) = (resistance.as_mut(), r.resistance) {
                *acc += *wm * k;
            }
            for (dj, rj) in density.iter_mut().zip(&r.density) {
                for (di, ri) in dj.iter_mut().zip(rj) {
                    for (a, b) in di.iter_mut().zip(ri) {
                        *a += *wm * b;
                    }
                }
            }
        }
        Ok(PhaseResponse {
            force,
            torque,
            resistance,
            density,
            filaments: self.direct.robot.flagella_at(phase, self.direct.segment_length)?,
            condition: first.condition,
        })
    }
}

impl LoadProvider for TabulatedLoads {
    fn response(&mut self, phase: [f64; 2]) -> Result<PhaseResponse> {
        if self.line.contains(phase) {
            self.interpolate(phase)
        } else {
            self.fallbacks += 1;
            self.direct.response(phase)
        }
    }
}

/// The fastest exact provider for a run with `spin`: a table along the phase line when the
/// rates stay opposite (or equal) for the whole schedule, the direct solve otherwise.
pub fn provider_for(
    direct: DirectLoads,
    spin: &crate::body::SpinSchedule,
    samples: usize,
) -> Result<Box<dyn LoadProvider>> {
    use crate::body::SpinSchedule;
    let rows: Vec<[f64; 2]> = match spin {
        SpinSchedule::Constant(w) => vec![*w],
        SpinSchedule::Table { omegas, .. } => omegas.clone(),
    };
    let initial = direct.robot.initial_phase;
    let line = if rows.iter().all(|w| w[1] == -w[0]) {
        Some(PhaseLine::counter_rotating(initial))
    } else if rows.iter().all(|w| w[1] == w[0]) {
        Some(PhaseLine::co_rotating(initial))
    } else {
        None
    };
    Ok(match line {
        Some(line) => Box::new(TabulatedLoads::new(direct, line, samples)?),
        None => Box::new(direct),
    })
}
