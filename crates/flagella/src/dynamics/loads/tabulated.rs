//! The body-frame loads tabulated over the spin phase and interpolated.
//!
//! In the body frame the loads depend only on the flagella's phases. When every motor runs
//! at `sigma_j` times one reference schedule (`sigma_j` in `{-1, 0, +1}`: the paper's
//! counter-rotation `(w, -w)`, co-rotation, any sign pattern of equal rates, motors at rest),
//! the phases stay on one line of the phase torus, `phi_j(s) = phi_j(0) + c_j s` with
//! `c_j = -chi_j sigma_j` normalised so that the first turning flagellum has `c = +1`. Along
//! the line the loads are smooth `2 pi`-periodic functions of `s`, so `M` equispaced samples
//! and trigonometric interpolation,
//! `f(s) = sum_m f_m w_m(s)`, `w_m(s) = sin(M x / 2) cot(x / 2) / M`, `x = s - s_m` (even `M`),
//! converge spectrally. One table (built once per robot geometry) then serves every time
//! step of every run at any spin rate: the loads are linear in the rates at fixed phases.
//! Off the line the provider falls back to the direct solve.

use super::{DirectLoads, LoadProvider, PhaseResponse};
use crate::body::SpinSchedule;
use crate::{FlagellaError, Mat6, Result, Vec3};
use std::f64::consts::PI;

/// A line in the phase torus: `phi_j = offset_j + slope_j s`, `slope_j` in `{-1, 0, +1}`.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseLine {
    /// `phi_j` at `s = 0` (rad).
    pub offset: Vec<f64>,
    /// `d phi_j / d s`.
    pub slope: Vec<f64>,
    /// The flagellum whose phase is `offset + s` (slope `+1`).
    pub reference: usize,
}

impl PhaseLine {
    /// The line followed from `initial_phase` when the motors run in the sign pattern
    /// `signs` (see the module doc) and the flagella have chiralities `chirality`. `None`
    /// when no flagellum turns.
    pub fn new(initial_phase: &[f64], signs: &[f64], chirality: &[f64]) -> Option<Self> {
        let raw: Vec<f64> = signs.iter().zip(chirality).map(|(s, c)| -s * c).collect();
        let reference = raw.iter().position(|c| *c != 0.0)?;
        let flip = raw[reference];
        Some(PhaseLine {
            offset: initial_phase.to_vec(),
            slope: raw.iter().map(|c| c * flip).collect(),
            reference,
        })
    }

    /// The phases at parameter `s`.
    pub fn phase_at(&self, s: f64) -> Vec<f64> {
        self.offset
            .iter()
            .zip(&self.slope)
            .map(|(o, c)| o + c * s)
            .collect()
    }

    /// The parameter `s` of `phase` if it lies on the line (modulo `2 pi`).
    pub fn parameter(&self, phase: &[f64]) -> Option<f64> {
        if phase.len() != self.offset.len() {
            return None;
        }
        let s = phase[self.reference] - self.offset[self.reference];
        let on_line = phase.iter().zip(self.phase_at(s)).all(|(p, expected)| {
            let diff = (p - expected).rem_euclid(2.0 * PI);
            diff.min(2.0 * PI - diff) < 1e-9
        });
        on_line.then_some(s)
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
            .map(|m| direct.response(&line.phase_at(2.0 * PI * m as f64 / samples as f64)))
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

    fn interpolate(&self, s: f64, phase: &[f64]) -> Result<PhaseResponse> {
        let w = self.weights(s);
        let first = &self.table[0];
        let n = first.count();
        let mut force = vec![vec![Vec3::zeros(); n]; n];
        let mut torque = vec![vec![Vec3::zeros(); n]; n];
        let mut resistance = first.resistance.map(|_| Mat6::zeros());
        let mut head = first.head.as_ref().map(|h| super::HeadLoads {
            force: vec![Vec3::zeros(); h.force.len()],
            torque: vec![Vec3::zeros(); h.torque.len()],
            resistance: Mat6::zeros(),
        });
        let mut density = first.density.clone();
        for d in density.iter_mut() {
            for f in d.iter_mut() {
                f.iter_mut().for_each(|v| *v = Vec3::zeros());
            }
        }
        for (wm, r) in w.iter().zip(&self.table) {
            if *wm == 0.0 {
                continue;
            }
            for i in 0..n {
                for j in 0..n {
                    force[i][j] += *wm * r.force[i][j];
                    torque[i][j] += *wm * r.torque[i][j];
                }
            }
            if let (Some(acc), Some(k)) = (resistance.as_mut(), r.resistance) {
                *acc += *wm * k;
            }
            if let (Some(acc), Some(h)) = (head.as_mut(), r.head.as_ref()) {
                for j in 0..h.force.len() {
                    acc.force[j] += *wm * h.force[j];
                    acc.torque[j] += *wm * h.torque[j];
                }
                acc.resistance += *wm * h.resistance;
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
            timing: Default::default(),
            head,
        })
    }
}

impl LoadProvider for TabulatedLoads {
    fn response(&mut self, phase: &[f64]) -> Result<PhaseResponse> {
        match self.line.parameter(phase) {
            Some(s) => self.interpolate(s, phase),
            None => {
                self.fallbacks += 1;
                self.direct.response(phase)
            }
        }
    }

    fn hydro_timing(&self) -> crate::hydro::solver::HydroTiming {
        self.direct.hydro_timing()
    }

    fn set_pose(&mut self, pose: &nalgebra::Isometry3<f64>) {
        self.direct.set_pose(pose);
    }
}

/// The fastest exact provider for a run with `spin`: a table along the phase line when the
/// motors keep one sign pattern of one schedule for the whole run, the direct solve
/// otherwise (always with a wall: the loads then depend on the robot's pose too).
pub fn provider_for(
    direct: DirectLoads,
    spin: &SpinSchedule,
    samples: usize,
) -> Result<Box<dyn LoadProvider>> {
    let chirality: Vec<f64> = direct
        .robot
        .flagella
        .iter()
        .map(|f| f.design.handedness.chirality())
        .collect();
    if direct.wall.is_some() {
        return Ok(Box::new(direct));
    }
    let line = spin
        .sign_pattern()
        .and_then(|signs| PhaseLine::new(&direct.robot.initial_phases(), &signs, &chirality));
    Ok(match line {
        Some(line) => Box::new(TabulatedLoads::new(direct, line, samples)?),
        None => Box::new(direct),
    })
}
