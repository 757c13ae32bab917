//! Configuration of `flagella control`: a run configuration (every section of
//! [`RunConfig`]) plus a `[control]` section ([`ControlSection`]). The file is parsed twice:
//! the `[control]` table into [`ControlSection`], the rest into [`RunConfig`], both rejecting
//! unknown keys. When `[time] duration` is absent the run lasts until the reference's last
//! time (pivot; at least 1 s) or 20 s (free).

use super::run::{RunConfig, RunProblem, Setup};
use crate::control::{
    Actuation, ClosedLoopOptions, ControllerKind, Disturbance, FreeControlOptions, LqrWeights, MotorLimits,
    PidGains, Reference, ReferenceInterpolation,
};
use crate::{FlagellaError, Result};
use serde::{Deserialize, Serialize};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerName {
    /// The inverse-problem rates of the current reference (the paper's scheme).
    OpenLoop,
    /// PID with anti-windup (plus the feedforward).
    #[default]
    Pid,
    /// LQR / LQI on the linearised model (plus the feedforward).
    Lqr,
    /// Free setup: time- or energy-optimal plans on the phase-averaged planning model,
    /// applied by MPC (or open loop) to the full simulation.
    Optimal,
}

/// `[control]`: every key optional, SI units (angles in rad).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlSection {
    /// `"open-loop"`, `"pid"` (default) or `"lqr"`.
    pub controller: ControllerName,
    /// Actuation pattern: motor `j` runs at `u * pattern[j]` for the differential command
    /// `u` (entries in [-1, 1], the largest magnitude 1; 0: the motor is not driven and stays
    /// at rest). Default `[1, -1]` for two flagella (the paper's `f_1 + f_2 = 0`); required
    /// for other counts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pattern: Option<Vec<f64>>,
    /// Reference points `[time s, pitch rad]`, times non-decreasing (a repeated time is a
    /// step). Default: 5 deg at 0 s, a step to 2 deg at 8 s, a ramp to 6 deg over 14-20 s,
    /// held to 28 s (reachable at 30 rad/s: at most 8.68 deg for the paper's robot).
    #[serde(deserialize_with = "super::arrays::exact_rows")]
    pub reference: Vec<[f64; 2]>,
    /// `"linear"` (default) or `"step"`.
    pub reference_interpolation: ReferenceInterpolation,
    /// PID proportional gain (rad/s per rad). Default 2000.
    pub kp: f64,
    /// PID integral gain (rad/s per rad s). Default 850 (`k_i/k_p = k/c`, cancelling the
    /// righting pole).
    pub ki: f64,
    /// PID derivative gain on the measured rate (rad/s per rad/s). Default 0.
    pub kd: f64,
    /// LQR weights `[pitch 1/rad^2, rate s^2/rad^2, integral 1/(rad^2 s^2)]`; integral 0: no
    /// integral state. Default `[1/(0.5 deg)^2, 0, 1/(0.5 deg)^2]`.
    #[serde(deserialize_with = "super::arrays::exact")]
    pub lqr_q: [f64; 3],
    /// LQR input weight (s^2/rad^2). Default `1/(30 rad/s)^2`.
    pub lqr_r: f64,
    /// Add the inverse-problem feedforward `k sin(beta_ref)/G` (pid, lqr). Default true.
    pub feedforward: bool,
    /// Controller sample period (s). Default: `time.dt`.
    pub sample_period: Option<f64>,
    /// Pitch measurement noise, standard deviation (rad). Default 0.
    pub sensor_noise_std: f64,
    /// Pitch-rate measurement noise, standard deviation (rad/s). Default 0.
    pub rate_noise_std: f64,
    /// Noise seed. Default 1.
    pub noise_seed: u64,
    /// Disturbance torque pulse `[t_start s, t_end s, torque N m]` about `y_B`. Default none.
    #[serde(deserialize_with = "super::arrays::exact_option")]
    pub disturbance: Option<[f64; 3]>,
    /// Motor limit |omega_j| (rad/s). Default 30 (the paper's test platform, 0-30 rad/s).
    pub max_spin_rate: f64,
    /// Motor rate limit |d omega_j/dt| (rad/s^2). Default 200.
    pub max_spin_acceleration: f64,
    /// Thrust limit |f_j| (N). Default none.
    pub f_max: Option<f64>,
    /// Settling band |beta - beta_ref| (rad). Default 0.5 deg.
    pub settle_tolerance: f64,
    /// Rates of the identification of the torque and thrust slopes (rad/s). Default [10, 20.94].
    pub identification_omegas: Vec<f64>,
    /// Phases per period in the identification. Default 32.
    pub identification_samples: usize,
    /// Reference of the paper's example for the inverse-problem report (rad). Default 35 deg.
    pub paper_reference: f64,
    /// Free setup: target direction of the axis `z_B`, inertial. Default [1, 1, 1].
    #[serde(deserialize_with = "super::arrays::exact")]
    pub target_direction: [f64; 3],
    /// Free setup: tilt gain (1/s). Default 1.
    pub turn_gain: f64,
    /// Free setup: roll gain (1/s). Default 1.
    pub roll_gain: f64,
    /// Free setup: co-rotation rate once aligned (rad/s). Default 20.
    pub swim_rate: f64,
    /// Free setup: angle to the target below which it starts swimming (rad). Default 2 deg.
    pub align_tolerance: f64,
    /// Optimal controller: `"time"` (default) or `"energy"`.
    pub objective: crate::control::optimal::Objective,
    /// Optimal controller, energy objective: the manoeuvre's duration (s). Default 1.5 x
    /// the time-optimal one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizon: Option<f64>,
    /// Optimal controller: hydrodynamic model of the planning model (`"rss"`,
    /// `"rft-gray-hancock"`, `"rft-lighthill"`). Default: the run's `model`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planning_model: Option<super::hydro::ModelName>,
    /// Optimal controller: phase samples per motor of the planning model (`M^N` solves).
    /// Default 8.
    pub planning_samples: usize,
    /// Optimal controller: re-plan every sample period (MPC); false applies the first plan
    /// open loop. Default true.
    pub mpc: bool,
    /// Optimal controller: SCP iterations per MPC re-plan. Default 2.
    pub mpc_iterations: usize,
    /// Optimal controller: shortest MPC horizon, also the receding hold horizon (s).
    /// Default 0.3.
    pub min_horizon: f64,
    /// Optimal controller: longest MPC horizon (s). Default: the first plan's remaining time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mpc_horizon: Option<f64>,
    /// Optimal controller: knot spacing of the planned rates (s). Default 0.1.
    pub knot_spacing: f64,
}

impl Default for ControlSection {
    fn default() -> Self {
        ControlSection {
            controller: ControllerName::Pid,
            pattern: None,
            reference: vec![
                [0.0, 5.0 * DEG],
                [8.0, 5.0 * DEG],
                [8.0, 2.0 * DEG],
                [14.0, 2.0 * DEG],
                [20.0, 6.0 * DEG],
                [28.0, 6.0 * DEG],
            ],
            reference_interpolation: ReferenceInterpolation::Linear,
            kp: 2000.0,
            ki: 850.0,
            kd: 0.0,
            lqr_q: [1.0 / (0.5 * DEG).powi(2), 0.0, 1.0 / (0.5 * DEG).powi(2)],
            lqr_r: 1.0 / 900.0,
            feedforward: true,
            sample_period: None,
            sensor_noise_std: 0.0,
            rate_noise_std: 0.0,
            noise_seed: 1,
            disturbance: None,
            max_spin_rate: 30.0,
            max_spin_acceleration: 200.0,
            f_max: None,
            settle_tolerance: 0.5 * DEG,
            identification_omegas: vec![10.0, 20.94],
            identification_samples: 32,
            paper_reference: 35.0 * DEG,
            target_direction: [1.0, 1.0, 1.0],
            turn_gain: 1.0,
            roll_gain: 1.0,
            swim_rate: 20.0,
            align_tolerance: 2.0 * DEG,
            objective: crate::control::optimal::Objective::Time,
            horizon: None,
            planning_model: None,
            planning_samples: 8,
            mpc: true,
            mpc_iterations: 2,
            min_horizon: 0.3,
            mpc_horizon: None,
            knot_spacing: 0.1,
        }
    }
}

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
                let optimal = if c.controller == ControllerName::Optimal {
                    if let Some(h) = c.horizon {
                        positive("control.horizon", h, MAX_DURATION, "s")?;
                    }
                    if !(2..=64).contains(&c.planning_samples) {
                        return Err(FlagellaError::invalid(
                            "control.planning_samples",
                            c.planning_samples,
                            "must be in 2..=64 (and planning_samples^N <= 4096)",
                        ));
                    }
                    if !(1..=100).contains(&c.mpc_iterations) {
                        return Err(FlagellaError::invalid(
                            "control.mpc_iterations",
                            c.mpc_iterations,
                            "must be in 1..=100",
                        ));
                    }
                    positive("control.min_horizon", c.min_horizon, MAX_DURATION, "s")?;
                    if let Some(h) = c.mpc_horizon {
                        positive("control.mpc_horizon", h, MAX_DURATION, "s")?;
                    }
                    positive("control.knot_spacing", c.knot_spacing, 1e3, "s")?;
                    if c.knot_spacing < 1e-3 {
                        return Err(FlagellaError::invalid(
                            "control.knot_spacing",
                            c.knot_spacing,
                            "must be in [1e-3, 1e3] s",
                        ));
                    }
                    Some(crate::control::optimal::OptimalOptions {
                        actuation: actuation.clone(),
                        target: t,
                        limits,
                        objective: c.objective,
                        horizon: c.horizon,
                        sample_period,
                        align_tolerance: c.align_tolerance,
                        mpc: c.mpc,
                        mpc_iterations: c.mpc_iterations,
                        min_horizon: c.min_horizon,
                        mpc_horizon: c.mpc_horizon,
                        sensor_noise_std: c.sensor_noise_std,
                        noise_seed: c.noise_seed,
                        plan: crate::control::optimal::PlanSettings {
                            knot_spacing: c.knot_spacing,
                            ..Default::default()
                        },
                        seed_gains: [c.turn_gain, c.roll_gain],
                        frame_every: self.run.time.vtk_every,
                    })
                } else {
                    None
                };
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_section_parses_and_names_fields() {
        let c = ControlConfig::from_toml("[control]\ncontroller = \"lqr\"\nkp = -1.0\n").unwrap();
        assert_eq!(c.build().unwrap_err().field(), Some("control.kp"));
        let c =
            ControlConfig::from_toml("[time]\ndt = 0.01\n[control]\nreference = [[0.0, 0.1], [5.0, 0.05]]\n")
                .unwrap();
        let p = c.build().unwrap();
        assert_eq!(p.run.time.duration, 5.0);
        assert!(ControlConfig::from_toml("[control]\nbogus = 1\n").is_err());
        // Type errors inside and outside [control] keep their line (defect: the key was lost).
        for (text, line) in [
            ("[head]\nmass = 0.1\n[control]\nkp = \"heavy\"\n", 4),
            ("[control]\nkp = 1.0\n[head]\nmass = \"heavy\"\n", 4),
        ] {
            match ControlConfig::from_toml(text) {
                Err(FlagellaError::Config(crate::error::ConfigError::Parse { line: l, message, .. })) => {
                    assert_eq!(l, Some(line), "{message}");
                    assert!(message.contains("heavy"), "{message}");
                }
                other => panic!("{other:?}"),
            }
        }
        assert!(ControlConfig::from_toml("[bogus]\n").is_err());
        // No [control]: an error naming the section (defect: a PID ran silently).
        let e = ControlConfig::from_toml("[head]\nmass = 0.1\n").unwrap_err();
        assert_eq!(e.field(), Some("control"), "{e}");
        assert!(e.to_string().contains("flagella run"), "{e}");
        assert!(ControlConfig::from_toml("[control]\n").is_ok());
        // The file written records the duration that ran (defect: 15 s recorded, 28 s run).
        let default = ControlConfig::default();
        let problem = default.build().unwrap();
        let used = ControlConfig::from_toml(&default.used_toml(&problem).unwrap()).unwrap();
        assert!(problem.run.time.duration > 15.0, "{}", problem.run.time.duration);
        assert_eq!(used.run.time.duration, problem.run.time.duration);
        assert_eq!(used.build().unwrap().run.time.duration, problem.run.time.duration);
        let text = ControlConfig::default().to_toml_string().unwrap();
        assert_eq!(
            ControlConfig::from_toml(&text).unwrap().control,
            ControlSection::default()
        );
    }
}
