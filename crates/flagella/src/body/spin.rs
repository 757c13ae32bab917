//! Spin-rate schedules of the two flagella: constant, piecewise-constant steps, or a table
//! interpolated linearly; with the exact turned angle `int_0^t omega dt` for the geometry.

use crate::{FlagellaError, Result};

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

/// The spin rates `omega_1(t), omega_2(t)` (rad/s).
#[derive(Debug, Clone, PartialEq)]
pub enum SpinSchedule {
    /// Constant rates.
    Constant([f64; 2]),
    /// Rows `(time, [omega_1, omega_2])` with strictly increasing times, starting at 0.
    Table {
        /// Row times (s).
        times: Vec<f64>,
        /// Row rates (rad/s).
        omegas: Vec<[f64; 2]>,
        /// Interpolation between rows.
        interpolation: SpinInterpolation,
    },
}

impl SpinSchedule {
    /// Checks finiteness and ordering.
    pub fn validate(&self) -> Result<()> {
        match self {
            SpinSchedule::Constant(w) => {
                for (i, v) in w.iter().enumerate() {
                    crate::error::require_finite(&format!("spin.omega[{i}]"), *v)?;
                }
            }
            SpinSchedule::Table { times, omegas, .. } => {
                if times.is_empty() || times.len() != omegas.len() {
                    return Err(FlagellaError::invalid(
                        "spin.table_time",
                        format!("{} times, {} rows", times.len(), omegas.len()),
                        "needs one or more rows, as many times as omega rows",
                    ));
                }
                if times[0] != 0.0 {
                    return Err(FlagellaError::invalid(
                        "spin.table_time",
                        times[0],
                        "the first time must be 0",
                    ));
                }
                for w in times.windows(2) {
                    if w[1].is_nan() || w[1] <= w[0] || !w[1].is_finite() {
                        return Err(FlagellaError::invalid(
                            "spin.table_time",
                            format!("{} after {}", w[1], w[0]),
                            "times must be finite and strictly increasing (sorted)",
                        ));
                    }
                }
                for (r, row) in omegas.iter().enumerate() {
                    for (i, v) in row.iter().enumerate() {
                        crate::error::require_finite(&format!("spin.table_omega[{r}][{i}]"), *v)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The rates at time `t`.
    pub fn omega(&self, t: f64) -> [f64; 2] {
        match self {
            SpinSchedule::Constant(w) => *w,
            SpinSchedule::Table {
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
                            [0, 1].map(|j| omegas[i][j] + s * (omegas[i + 1][j] - omegas[i][j]))
                        }
                    }
                }
            }
        }
    }

    /// The angle each flagellum has turned by time `t`, `int_0^t omega dt` (rad), exactly.
    pub fn turned(&self, t: f64) -> [f64; 2] {
        match self {
            SpinSchedule::Constant(w) => [w[0] * t, w[1] * t],
            SpinSchedule::Table {
                times,
                omegas,
                interpolation,
            } => {
                let mut total = [0.0; 2];
                for i in 0..times.len() {
                    let start = times[i];
                    if start >= t {
                        break;
                    }
                    let end = times.get(i + 1).copied().unwrap_or(f64::INFINITY).min(t);
                    for j in 0..2 {
                        total[j] += match interpolation {
                            SpinInterpolation::Step => omegas[i][j] * (end - start),
                            SpinInterpolation::Linear => {
                                let w0 = omegas[i][j];
                                let w1 = self.omega(end)[j];
                                0.5 * (w0 + w1) * (end - start)
                            }
                        };
                    }
                }
                total
            }
        }
    }

    /// Largest |omega| over the schedule (rad/s).
    pub fn max_abs(&self) -> f64 {
        match self {
            SpinSchedule::Constant(w) => w[0].abs().max(w[1].abs()),
            SpinSchedule::Table { omegas, .. } => omegas.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turned_angle_integrates_the_rate() {
        let s = SpinSchedule::Table {
            times: vec![0.0, 1.0, 3.0],
            omegas: vec![[2.0, -1.0], [4.0, 0.0], [0.0, 1.0]],
            interpolation: SpinInterpolation::Linear,
        };
        // Trapezoid pieces: [0,1]: (2+4)/2 = 3; [1,3]: (4+0)/2*2 = 4; beyond: 0 * 1.
        assert!((s.turned(4.0)[0] - 7.0).abs() < 1e-12);
        assert!((s.turned(0.5)[0] - 0.5 * (2.0 + 3.0) / 2.0).abs() < 1e-12);
        let step = SpinSchedule::Table {
            times: vec![0.0, 1.0],
            omegas: vec![[2.0, -1.0], [4.0, 0.0]],
            interpolation: SpinInterpolation::Step,
        };
        assert_eq!(step.omega(0.999), [2.0, -1.0]);
        assert_eq!(step.omega(1.0), [4.0, 0.0]);
        assert!((step.turned(2.0)[0] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn unsorted_table_is_rejected() {
        let s = SpinSchedule::Table {
            times: vec![0.0, 2.0, 1.0],
            omegas: vec![[1.0, 1.0]; 3],
            interpolation: SpinInterpolation::Step,
        };
        assert_eq!(s.validate().unwrap_err().field(), Some("spin.table_time"));
    }
}
