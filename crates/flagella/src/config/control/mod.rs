//! Configuration of `flagella control`: a run configuration (every section of
//! [`RunConfig`]) plus a `[control]` section ([`ControlSection`]). The file is parsed twice:
//! the `[control]` table into [`ControlSection`], the rest into [`RunConfig`], both rejecting
//! unknown keys. When `[time] duration` is absent the run lasts until the reference's last
//! time (pivot; at least 1 s) or 20 s (free).

use super::run::{RunConfig, RunProblem, Setup};
use crate::control::{
    Actuation, ClosedLoopOptions, ControllerKind, Disturbance, FreeControlOptions, LqrWeights, MotorLimits,
    PidGains, Reference,
};
use crate::{FlagellaError, Result};
use serde::Deserialize;

mod optimal;
mod section;

pub use section::{ControlSection, ControllerName};

/// The `[control]` table of a document, the rest kept aside (read as a document, so that
/// errors inside `[control]` keep their place).
#[derive(Deserialize)]
struct ControlOnly {
    #[serde(default)]
    control: Option<ControlSection>,
    #[serde(flatten)]
    rest: toml::Table,
}

/// `source` with the table `name` blanked out (spaces, newlines kept), so that the rest
/// parses alone with every position unchanged.
fn without_section(source: &str, name: &str) -> String {
    use toml::de::{DeTable, DeValue};
    let Ok(root) = DeTable::parse(source) else {
        return source.to_string();
    };
    let mut ranges = Vec::new();
    if let Some((key, value)) = root.get_ref().iter().find(|(k, _)| k.get_ref().as_ref() == name) {
        ranges.push(key.span().start.min(value.span().start)..value.span().end);
        if let DeValue::Table(table) = value.get_ref() {
            for (k, v) in table.iter() {
                ranges.push(k.span().start..v.span().end);
            }
        }
    }
    let mut bytes = source.as_bytes().to_vec();
    for range in ranges {
        for b in &mut bytes[range.start.min(source.len())..range.end.min(source.len())] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    String::from_utf8(bytes).unwrap_or_else(|_| source.to_string())
}

/// The whole `flagella control` configuration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ControlConfig {
    /// Every section of a run configuration.
    pub run: RunConfig,
    /// `[control]`.
    pub control: ControlSection,
    /// Whether `[time] duration` was given.
    pub duration_given: bool,
}

/// A validated control problem.
#[derive(Debug, Clone)]
pub struct ControlProblem {
    /// The run (robot, hydrodynamics, time, set-up).
    pub run: RunProblem,
    /// Pivot options (pivot set-up).
    pub pivot: Option<ClosedLoopOptions>,
    /// Free-swimming options (free set-up).
    pub free: Option<FreeControlOptions>,
    /// Optimal-controller options (free set-up, `controller = "optimal"`).
    pub optimal: Option<crate::control::optimal::OptimalOptions>,
    /// Hydrodynamic model of the planning model.
    pub planning_model: crate::hydro::HydroModel,
    /// The section, validated.
    pub section: ControlSection,
}

impl ControlConfig {
    /// Parses TOML (a run configuration plus `[control]`). Both parts are read from the
    /// source text itself, so every parse or type error carries its line and column.
    pub fn from_toml(source: &str) -> Result<Self> {
        let control: ControlOnly = super::from_toml_str(source)?;
        let run: RunConfig = super::from_toml_str(&without_section(source, "control"))?;
        if run.wall.is_some() {
            return Err(FlagellaError::invalid(
                "wall",
                "given",
                "`flagella control` runs without a wall (its plant models assume loads independent of the pose)",
            ));
        }
        let duration_given = control
            .rest
            .get("time")
            .and_then(|t| t.as_table())
            .is_some_and(|t| t.contains_key("duration"));
        // A configuration file without `[control]` is a run, not a control problem: say so
        // rather than run a default controller the user never chose.
        let Some(section) = control.control else {
            return Err(FlagellaError::invalid(
                "control",
                "missing",
                "a control configuration needs a [control] section, e.g. controller = \"pid\" \
                 (\"open-loop\" | \"pid\" | \"lqr\"; docs/control.md); a configuration without \
                 control runs with `flagella run`",
            ));
        };
        Ok(ControlConfig {
            run,
            control: section,
            duration_given,
        })
    }

    /// The configuration that `problem` (built from `self`) ran, as TOML: `self` with the
    /// duration actually simulated (a reference longer than the default duration extends the
    /// run), so that running the written file again reproduces the run exactly.
    pub fn used_toml(&self, problem: &ControlProblem) -> Result<String> {
        let mut used = self.clone();
        used.run.time.duration = problem.run.time.duration;
        used.to_toml_string()
    }

    /// The configuration as TOML (the run sections and `[control]`).
    pub fn to_toml_string(&self) -> Result<String> {
        let err = |e: toml::ser::Error| FlagellaError::parse(e.to_string());
        let mut table = toml::Table::try_from(&self.run).map_err(err)?;
        table.insert(
            "control".into(),
            toml::Value::try_from(&self.control).map_err(err)?,
        );
        toml::to_string_pretty(&table).map_err(err)
    }

    /// Validates everything.
    pub fn build(&self) -> Result<ControlProblem> {
        let c = &self.control;
        // The reference's times set the default duration: checked first.
        for (i, p) in c.reference.iter().enumerate() {
            crate::limits::require_in(
                &format!("control.reference[{i}][0]"),
                p[0],
                0.0,
                crate::limits::MAX_DURATION,
                "s",
            )?;
        }
        let mut run = self.run.clone();
        if !self.duration_given {
            run.time.duration = match run.setup {
                super::SetupName::Pivot => c.reference.last().map_or(15.0, |p| p[0]).max(1.0),
                super::SetupName::Free => 20.0,
                super::SetupName::Clamped => 15.0,
            };
        }
        let problem = run.build()?;
        use crate::limits::{require_in, MAX_DURATION, MAX_GAIN, MAX_SPIN_RATE};
        let positive = |field: &str, v: f64, high: f64, unit: &str| -> Result<f64> {
            crate::error::require_positive(field, v)?;
            require_in(field, v, 0.0, high, unit)
        };
        positive("control.max_spin_rate", c.max_spin_rate, MAX_SPIN_RATE, "rad/s")?;
        positive(
            "control.max_spin_acceleration",
            c.max_spin_acceleration,
            1e12,
            "rad/s^2",
        )?;
        if let Some(f) = c.f_max {
            positive("control.f_max", f, 1e9, "N")?;
        }
        for (name, v) in [("control.kp", c.kp), ("control.ki", c.ki), ("control.kd", c.kd)] {
            require_in(name, v, 0.0, MAX_GAIN, "")?;
        }
        for (i, v) in c.lqr_q.iter().enumerate() {
            require_in(&format!("control.lqr_q[{i}]"), *v, 0.0, MAX_GAIN, "")?;
        }
        require_in("control.lqr_r", c.lqr_r, 1.0 / MAX_GAIN, MAX_GAIN, "s^2/rad^2")?;
        let sample_period = c.sample_period.unwrap_or(problem.time.dt);
        positive("control.sample_period", sample_period, MAX_DURATION, "s")?;
        require_in("control.sensor_noise_std", c.sensor_noise_std, 0.0, 1e3, "rad")?;
        require_in("control.rate_noise_std", c.rate_noise_std, 0.0, 1e6, "rad/s")?;
        positive(
            "control.settle_tolerance",
            c.settle_tolerance,
            std::f64::consts::PI,
            "rad",
        )?;
        require_in(
            "control.paper_reference",
            c.paper_reference,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            "rad",
        )?;
        if c.identification_omegas.len() < 2
            || c.identification_omegas.len() > 64
            || c.identification_omegas
                .iter()
                .any(|w| !w.is_finite() || *w == 0.0 || w.abs() > MAX_SPIN_RATE)
        {
            return Err(FlagellaError::invalid(
                "control.identification_omegas",
                format!("{:?}", c.identification_omegas),
                "needs 2 to 64 finite, non-zero rates of at most 1e6 rad/s",
            ));
        }
        if !(4..=4096).contains(&c.identification_samples) {
            return Err(FlagellaError::invalid(
                "control.identification_samples",
                c.identification_samples,
                "must be in 4..=4096",
            ));
        }
        for (i, p) in c.reference.iter().enumerate() {
            require_in(
                &format!("control.reference[{i}][0]"),
                p[0],
                0.0,
                MAX_DURATION,
                "s",
            )?;
        }
        let actuation = match &c.pattern {
            Some(p) => Actuation { pattern: p.clone() },
            None => Actuation::default_for(problem.robot.count()).ok_or_else(|| {
                FlagellaError::invalid(
                    "control.pattern",
                    "missing",
                    format!(
                        "is required for a robot of {} flagella: one weight per flagellum in [-1, 1] \
                         (the paper's pair uses [1, -1])",
                        problem.robot.count()
                    ),
                )
            })?,
        };
        actuation.validate(problem.robot.count())?;
        let limits = MotorLimits {
            max_spin_rate: c.max_spin_rate,
            max_spin_acceleration: c.max_spin_acceleration,
            f_max: c.f_max,
        };
        let disturbance = match c.disturbance {
            None => None,
            Some([start, end, torque]) => {
                let bounded = start.is_finite() && end.is_finite() && torque.is_finite();
                if !bounded || start < 0.0 || end < start || end > MAX_DURATION || torque.abs() > 1e6 {
                    return Err(FlagellaError::invalid(
                        "control.disturbance",
                        format!("[{start}, {end}, {torque}]"),
                        "must be [t_start >= 0 s, t_end in [t_start, 1e9] s, |torque| <= 1e6 N m]",
                    ));
                }
                Some(Disturbance { start, end, torque })
            }
        };
        let reference = Reference {
            points: c.reference.iter().map(|p| (p[0], p[1])).collect(),
            interpolation: c.reference_interpolation,
        };
        let planning_model = match c.planning_model {
            Some(name) => self.run.discretization.model(name)?,
            None => problem.model,
        };
        if !c.waypoints.is_empty() && c.controller != ControllerName::Optimal {
            return Err(FlagellaError::invalid(
                "control.waypoints",
                c.waypoints.len(),
                "waypoints are followed by the optimal controller only: set controller = \"optimal\" (setup = \"free\")",
            ));
        }
        let (pivot, free, optimal) = match problem.setup {
            Setup::Pivot(_) => {
                reference.validate()?;
                let controller = match c.controller {
                    ControllerName::Optimal => {
                        return Err(FlagellaError::invalid(
                            "control.controller",
                            "optimal",
                            "the optimal controller steers the free swimmer: use setup = \"free\" (pivot: \"open-loop\", \"pid\" or \"lqr\")",
                        ))
                    }
                    ControllerName::OpenLoop => ControllerKind::OpenLoop,
                    ControllerName::Pid => ControllerKind::Pid(PidGains {
                        kp: c.kp,
                        ki: c.ki,
                        kd: c.kd,
                    }),
                    ControllerName::Lqr => {
                        if c.lqr_q[0] <= 0.0 {
                            return Err(FlagellaError::invalid(
                                "control.lqr_q[0]",
                                c.lqr_q[0],
                                "the pitch weight must be > 0",
                            ));
                        }
                        ControllerKind::Lqr(LqrWeights {
                            q_pitch: c.lqr_q[0],
                            q_rate: c.lqr_q[1],
                            q_integral: c.lqr_q[2],
                            r: c.lqr_r,
                        })
                    }
                };
                let options = ClosedLoopOptions {
                    controller,
                    reference,
                    limits,
                    feedforward: c.feedforward,
                    sample_period,
                    sensor_noise_std: c.sensor_noise_std,
                    rate_noise_std: c.rate_noise_std,
                    noise_seed: c.noise_seed,
                    disturbance,
                    settle_tolerance: c.settle_tolerance,
                    frame_every: self.run.time.vtk_every,
                    actuation,
                };
                options.validate()?;
                (Some(options), None, None)
            }
            Setup::Clamped => {
                return Err(FlagellaError::invalid(
                    "setup",
                    "clamped",
                    "control needs a robot that can move: setup = \"pivot\" or \"free\"",
                ))
            }
            Setup::Free(_) => {
                let t = c.target_direction;
                if !t.iter().all(|v| v.is_finite() && v.abs() <= 1e6) || t.iter().all(|v| *v == 0.0) {
                    return Err(FlagellaError::invalid(
                        "control.target_direction",
                        format!("{t:?}"),
                        "must be a finite, non-zero vector",
                    ));
                }
                positive("control.turn_gain", c.turn_gain, 1e6, "1/s")?;
                positive("control.roll_gain", c.roll_gain, 1e6, "1/s")?;
                require_in("control.swim_rate", c.swim_rate, 0.0, MAX_SPIN_RATE, "rad/s")?;
                positive(
                    "control.align_tolerance",
                    c.align_tolerance,
                    std::f64::consts::PI,
                    "rad",
                )?;
                let optimal =
                    optimal::options(c, &actuation, limits, sample_period, self.run.time.vtk_every)?;
                (
                    None,
                    Some(FreeControlOptions {
                        actuation,
                        target: t,
                        limits,
                        turn_gain: c.turn_gain,
                        roll_gain: c.roll_gain,
                        swim_rate: c.swim_rate,
                        align_tolerance: c.align_tolerance,
                        sample_period,
                        frame_every: self.run.time.vtk_every,
                    }),
                    optimal,
                )
            }
        };
        Ok(ControlProblem {
            run: problem,
            pivot,
            free,
            optimal,
            planning_model,
            section: c.clone(),
        })
    }
}
