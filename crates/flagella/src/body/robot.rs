//! The robot: a rigid head carrying any number of rigid flagella in any layout.

use super::flagellum::{Flagellum, FlagellumDesign};
use super::head::Head;
use super::spin::{Motor, SpinSchedule};
use crate::geometry::Filament;
use crate::{FlagellaError, Result, Vec3};

/// Largest number of flagella of one robot.
pub const MAX_FLAGELLA: usize = 64;

/// A head with its flagella.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The head.
    pub head: Head,
    /// The flagella, in order (flagellum 1 first).
    pub flagella: Vec<Flagellum>,
}

impl Robot {
    /// The paper's robot (Table I): the cylindrical head and two right-handed Table I
    /// flagella with axes `d = 22 mm` apart, counter-rotating at 20.94 rad/s (200 rpm).
    pub fn paper() -> Self {
        Robot::pair(
            Head::paper(),
            &FlagellumDesign::paper(),
            22e-3,
            [0.0, 0.0],
            [Motor::Constant(20.94), Motor::Constant(-20.94)],
        )
    }

    /// The paper's layout: two flagella of the same `design` along `z_B` on the head's far
    /// face at `x_B = +d/2` (flagellum 1) and `x_B = -d/2` (flagellum 2), `y_B = 0`.
    pub fn pair(
        head: Head,
        design: &FlagellumDesign,
        spacing: f64,
        phase: [f64; 2],
        motors: [Motor; 2],
    ) -> Self {
        let height = head
            .shape
            .face_height(0.5 * spacing)
            .unwrap_or(head.shape.half_length());
        let [m1, m2] = motors;
        let flagella = [(0.5 * spacing, phase[0], m1), (-0.5 * spacing, phase[1], m2)]
            .into_iter()
            .map(|(x, phase, motor)| Flagellum {
                design: design.clone(),
                position: Vec3::new(x, 0.0, height),
                direction: Vec3::z(),
                phase,
                motor,
            })
            .collect();
        Robot { head, flagella }
    }

    /// Number of flagella.
    pub fn count(&self) -> usize {
        self.flagella.len()
    }

    /// The motors as a schedule.
    pub fn spin_schedule(&self) -> SpinSchedule {
        SpinSchedule {
            motors: self.flagella.iter().map(|f| f.motor.clone()).collect(),
        }
    }

    /// Initial phases (rad).
    pub fn initial_phases(&self) -> Vec<f64> {
        self.flagella.iter().map(|f| f.phase).collect()
    }

    /// Phases after the motors have turned by `turned[j] = int omega_j dt` (rad).
    pub fn phase_after(&self, turned: &[f64]) -> Vec<f64> {
        self.flagella
            .iter()
            .zip(turned)
            .map(|(f, t)| f.phase_after(*t))
            .collect()
    }

    /// Every flagellum discretised at `phases`, body frame.
    pub fn flagella_at(&self, phases: &[f64], segment_length: f64) -> Result<Vec<Filament>> {
        self.flagella
            .iter()
            .zip(phases)
            .enumerate()
            .map(|(j, (f, phase))| f.filament_at(*phase, segment_length, &format!("flagellum[{j}]")))
            .collect()
    }

    /// The distance between the two axes when the robot has two parallel flagella (the
    /// paper's `d`), else `None`.
    pub fn pair_spacing(&self) -> Option<f64> {
        match self.flagella.as_slice() {
            [a, b] if (a.direction - b.direction).norm() < 1e-12 => {
                let offset = a.position - b.position;
                Some((offset - offset.dot(&a.direction) * a.direction).norm())
            }
            _ => None,
        }
    }

    /// A length of the whole robot: the head's length along `z_B` plus the longest axial
    /// length of a flagellum (m).
    pub fn length(&self) -> f64 {
        let longest = self
            .flagella
            .iter()
            .fold(0.0f64, |m, f| m.max(f.design.axial_length));
        2.0 * self.head.shape.half_length() + longest
    }

    /// Range and consistency checks (fields `head.*`, `flagellum[i].*`): each flagellum's
    /// geometry and mounting, no flagellum inside the head beyond its shaft's first segment,
    /// and no two flagella closer than their filament radii at the initial phases (or, for
    /// parallel axes, axes closer than the two helix radii plus a filament radius, which
    /// would make them collide at some phase).
    pub fn validate(&self) -> Result<()> {
        self.head.validate()?;
        if self.flagella.is_empty() || self.flagella.len() > MAX_FLAGELLA {
            return Err(FlagellaError::invalid(
                "flagellum",
                format!("{} flagella", self.flagella.len()),
                format!("a robot needs 1 to {MAX_FLAGELLA} flagella"),
            ));
        }
        for (j, f) in self.flagella.iter().enumerate() {
            let field = format!("flagellum[{j}]");
            f.design.validate(&field)?;
            crate::geometry::finite_point(&format!("{field}.position"), &f.position)?;
            crate::geometry::unit_axis(&format!("{field}.direction"), &f.direction)?;
            if ((f.direction.norm() - 1.0).abs()) > 1e-9 {
                return Err(FlagellaError::invalid(
                    format!("{field}.direction"),
                    format!("[{}, {}, {}]", f.direction.x, f.direction.y, f.direction.z),
                    "must be a unit vector",
                ));
            }
            crate::limits::require_angle(&format!("{field}.phase"), f.phase)?;
            f.motor.validate(&super::spin::MotorFields::flagellum(j))?;
            // The helix (beyond the shaft) must lie outside the head.
            let probe = f.position + f.design.shaft_length.max(f.design.filament_radius) * f.direction;
            if self.head.shape.contains(&probe) {
                return Err(FlagellaError::invalid(
                    format!("{field}.position"),
                    format!("[{}, {}, {}]", f.position.x, f.position.y, f.position.z),
                    format!(
                        "the flagellum runs into the {} head: its shaft must start on or outside the \
                         head's surface and point away from it (see {field}.direction)",
                        self.head.shape.name()
                    ),
                ));
            }
        }
        for i in 0..self.flagella.len() {
            for j in i + 1..self.flagella.len() {
                self.check_clearance(i, j)?;
            }
        }
        Ok(())
    }

    /// Flagella `i < j` do not overlap (see [`validate`](Self::validate)).
    fn check_clearance(&self, i: usize, j: usize) -> Result<()> {
        let (a, b) = (&self.flagella[i], &self.flagella[j]);
        let offset = b.position - a.position;
        if (a.direction - b.direction).norm() < 1e-12 {
            let axis_distance = (offset - offset.dot(&a.direction) * a.direction).norm();
            let min = a.design.helix_radius
                + b.design.helix_radius
                + 0.5 * (a.design.filament_radius + b.design.filament_radius);
            if axis_distance <= min {
                return Err(FlagellaError::invalid(
                    format!("flagellum[{j}].position"),
                    format!("[{}, {}, {}]", b.position.x, b.position.y, b.position.z),
                    format!(
                        "its axis is {axis_distance:.4e} m from flagellum[{i}]'s (parallel axes): must \
                         exceed the two helix radii plus a filament radius, {min:.4e} m, or the helices \
                         collide as they spin"
                    ),
                ));
            }
            return Ok(());
        }
        // Axes at an angle: check the actual clearance at the initial phases.
        let step = 0.5 * a.design.filament_radius.min(b.design.filament_radius).max(1e-9);
        let segment = (a.design.helix_radius.min(b.design.helix_radius) * 0.5).max(step);
        let fa = a.filament_at(a.phase, segment, &format!("flagellum[{i}]"))?;
        let fb = b.filament_at(b.phase, segment, &format!("flagellum[{j}]"))?;
        let clearance = a.design.filament_radius + b.design.filament_radius;
        let gap = min_segment_distance(&fa, &fb) - clearance;
        if gap < 0.0 {
            return Err(FlagellaError::invalid(
                format!("flagellum[{j}].position"),
                format!("[{}, {}, {}]", b.position.x, b.position.y, b.position.z),
                format!(
                    "flagellum[{j}] overlaps flagellum[{i}] by {:.3e} m at the initial phases: move or \
                     turn it",
                    -gap
                ),
            ));
        }
        Ok(())
    }
}

/// Smallest distance between the centre-lines of two filaments (m).
pub fn min_segment_distance(a: &Filament, b: &Filament) -> f64 {
    let mut best = f64::INFINITY;
    for ka in 0..a.segment_count() {
        for kb in 0..b.segment_count() {
            best = best.min(segment_distance(
                &a.nodes[ka],
                &a.nodes[ka + 1],
                &b.nodes[kb],
                &b.nodes[kb + 1],
            ));
        }
    }
    best
}

/// Distance between the segments `p0 p1` and `q0 q1` (closest points, clamped to the
/// segments; Ericson 2005, "Real-Time Collision Detection", section 5.1.9).
pub fn segment_distance(p0: &Vec3, p1: &Vec3, q0: &Vec3, q1: &Vec3) -> f64 {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t) = if a <= f64::EPSILON && e <= f64::EPSILON {
        (0.0, 0.0)
    } else if a <= f64::EPSILON {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= f64::EPSILON {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}
