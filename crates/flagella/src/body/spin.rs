//! Motors: the spin rate of each flagellum relative to the head, constant or a time table
//! (held or interpolated linearly between rows), with the exact turned angle
//! `int_0^t omega dt` that sets the flagellum's phase.

use crate::{limits, FlagellaError, Result};

/// Most rows of a motor table.
pub const MAX_TABLE_ROWS: usize = 1_000_000;

/// How a spin table is read between its rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpinInterpolation {
    /// Hold each row's value until the next row's time.
    #[default]
    Step,
    /// Linear between rows; constant beyond the ends.
    Linear,
}

/// One motor: the spin rate `omega(t)` (rad/s) of one flagellum relative to the head.
#[derive(Debug, Clone, PartialEq)]
pub enum Motor {
    /// A constant rate.
    Constant(f64),
    /// Rows `(time, omega)` with strictly increasing times starting at 0.
    Table {
        /// Row times (s).
        times: Vec<f64>,
        /// Row rates (rad/s).
        omegas: Vec<f64>,
        /// Interpolation between rows.
        interpolation: SpinInterpolation,
    },
}

/// The key names a motor's errors refer to (they differ between the `[spin]` shorthand of
/// a pair and the `[[flagellum]]` tables).
#[derive(Debug, Clone, PartialEq)]
pub struct MotorFields {
    /// The constant rate, e.g. `spin.omega[0]` or `flagellum[2].omega`.
    pub omega: String,
    /// The table times, e.g. `spin.table_time`.
    pub table_time: String,
    /// The table rates; the row index is appended as `[r]`.
    pub table_omega: String,
}

impl MotorFields {
    /// The keys of flagellum `index` (0-based) in `[[flagellum]]` tables.
    pub fn flagellum(index: usize) -> Self {
        MotorFields {
            omega: format!("flagellum[{index}].omega"),
            table_time: format!("flagellum[{index}].table_time"),
            table_omega: format!("flagellum[{index}].table_omega"),
        }
    }
}

impl Motor {
    /// Checks finiteness and ordering, naming `fields` in errors.
    pub fn validate(&self, fields: &MotorFields) -> Result<()> {
        match self {
            Motor::Constant(w) => {
                limits::require_spin_rate(&fields.omega, *w)?;
            }
            Motor::Table { times, omegas, .. } => {
                if times.is_empty() || times.len() != omegas.len() {
                    return Err(FlagellaError::invalid(
                        fields.table_time.clone(),
                        format!("{} times, {} rates", times.len(), omegas.len()),
                        "needs one or more rows, as many times as rates",
                    ));
                }
                if times[0] != 0.0 {
                    return Err(FlagellaError::invalid(
                        fields.table_time.clone(),
                        times[0],
                        "the first time must be 0",
                    ));
                }
                if times.len() > MAX_TABLE_ROWS {
                    return Err(FlagellaError::invalid(
                        fields.table_time.clone(),
                        format!("{} rows", times.len()),
                        format!("at most {MAX_TABLE_ROWS} rows"),
                    ));
                }
                for w in times.windows(2) {
                    if w[1].is_nan() || w[1] <= w[0] || !w[1].is_finite() || w[1] > limits::MAX_DURATION {
                        return Err(FlagellaError::invalid(
                            fields.table_time.clone(),
                            format!("{} after {}", w[1], w[0]),
                            "times must be finite, strictly increasing (sorted) and at most 1e9 s",
                        ));
                    }
                }
                for (r, v) in omegas.iter().enumerate() {
                    limits::require_spin_rate(&format!("{}[{r}]", fields.table_omega), *v)?;
                }
            }
        }
        Ok(())
    }

    /// The rate at time `t` (rad/s).
    pub fn omega(&self, t: f64) -> f64 {
        match self {
            Motor::Constant(w) => *w,
            Motor::Table {
                times,
                omegas,
                interpolation,
            } => {
                let i = times.partition_point(|&ti| ti <= t).saturating_sub(1);
                match interpolation {
                    SpinInterpolation::Step => omegas[i],
                    SpinInterpolation::Linear => {
                        if i + 1 >= times.len() {
                            omegas[i]
                        } else {
                            let s = ((t - times[i]) / (times[i + 1] - times[i])).clamp(0.0, 1.0);
                            omegas[i] + s * (omegas[i + 1] - omegas[i])
                        }
                    }
                }
            }
        }
    }

    /// The angle turned by time `t`, `int_0^t omega dt` (rad), exactly.
    pub fn turned(&self, t: f64) -> f64 {
        match self {
            Motor::Constant(w) => w * t,
            Motor::Table {
                times,
                omegas,
                interpolation,
            } => {
                let mut total = 0.0;
                for i in 0..times.len() {
                    let start = times[i];
                    if start >= t {
                        break;
                    }
                    let end = times.get(i + 1).copied().unwrap_or(f64::INFINITY).min(t);
                    total += match interpolation {
                        SpinInterpolation::Step => omegas[i] * (end - start),
                        SpinInterpolation::Linear => 0.5 * (omegas[i] + self.omega(end)) * (end - start),
                    };
                }
                total
            }
        }
    }

    /// Largest |omega| (rad/s).
    pub fn max_abs(&self) -> f64 {
        match self {
            Motor::Constant(w) => w.abs(),
            Motor::Table { omegas, .. } => omegas.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        }
    }

    /// Whether the motor never turns.
    pub fn is_at_rest(&self) -> bool {
        self.max_abs() == 0.0
    }

    /// `Some(sign)` when this motor's schedule is exactly `sign` (`+1` or `-1`) times
    /// `other`'s (same kind, times and interpolation).
    pub fn proportion_to(&self, other: &Motor) -> Option<f64> {
        let matches = |sign: f64| match (self, other) {
            (Motor::Constant(a), Motor::Constant(b)) => *a == sign * b,
            (
                Motor::Table {
                    times: ta,
                    omegas: wa,
                    interpolation: ia,
                },
                Motor::Table {
                    times: tb,
                    omegas: wb,
                    interpolation: ib,
                },
            ) => ta == tb && ia == ib && wa.iter().zip(wb).all(|(a, b)| *a == sign * b),
            _ => false,
        };
        [1.0, -1.0].into_iter().find(|&s| matches(s))
    }
}

/// The motors of every flagellum of a robot, in flagellum order.
#[derive(Debug, Clone, PartialEq)]
pub struct SpinSchedule {
    /// One motor per flagellum.
    pub motors: Vec<Motor>,
}

impl SpinSchedule {
    /// Constant rates (rad/s), one per flagellum.
    pub fn constant(rates: &[f64]) -> Self {
        SpinSchedule {
            motors: rates.iter().map(|&w| Motor::Constant(w)).collect(),
        }
    }

    /// A table shared by all motors: row `r` holds the rates of every flagellum at
    /// `times[r]`.
    pub fn table(times: Vec<f64>, rows: &[Vec<f64>], interpolation: SpinInterpolation) -> Self {
        let n = rows.first().map_or(0, Vec::len);
        SpinSchedule {
            motors: (0..n)
                .map(|j| Motor::Table {
                    times: times.clone(),
                    omegas: rows
                        .iter()
                        .map(|row| row.get(j).copied().unwrap_or(f64::NAN))
                        .collect(),
                    interpolation,
                })
                .collect(),
        }
    }

    /// Number of motors.
    pub fn len(&self) -> usize {
        self.motors.len()
    }

    /// Whether there are no motors.
    pub fn is_empty(&self) -> bool {
        self.motors.is_empty()
    }

    /// Checks every motor (keys of the `[[flagellum]]` tables).
    pub fn validate(&self) -> Result<()> {
        for (j, m) in self.motors.iter().enumerate() {
            m.validate(&MotorFields::flagellum(j))?;
        }
        Ok(())
    }

    /// The rates at time `t` (rad/s).
    pub fn omega(&self, t: f64) -> Vec<f64> {
        self.motors.iter().map(|m| m.omega(t)).collect()
    }

    /// The angles turned by time `t` (rad).
    pub fn turned(&self, t: f64) -> Vec<f64> {
        self.motors.iter().map(|m| m.turned(t)).collect()
    }

    /// Largest |omega| over all motors and times (rad/s).
    pub fn max_abs(&self) -> f64 {
        self.motors.iter().fold(0.0, |m, motor| m.max(motor.max_abs()))
    }

    /// The sign pattern `sigma` with every motor equal to `sigma_j` times one reference motor
    /// (`sigma_j` in `{-1, 0, +1}`, `0` for a motor at rest), if the schedule has that form:
    /// then every flagellum's phase moves on one line of the phase torus. `None` otherwise
    /// (or when every motor is at rest).
    pub fn sign_pattern(&self) -> Option<Vec<f64>> {
        let reference = self.motors.iter().find(|m| !m.is_at_rest())?;
        self.motors
            .iter()
            .map(|m| {
                if m.is_at_rest() {
                    Some(0.0)
                } else {
                    m.proportion_to(reference)
                }
            })
            .collect()
    }
}
