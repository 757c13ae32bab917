//! Errors of the library, one enum per layer, each variant carrying its data (and its
//! source, for I/O): [`ConfigError`] (parsing with its location, invalid parameters naming the
//! field and the allowed range), [`SolveError`] (singular, ill-conditioned, not converged,
//! diverged, non-finite), [`ControlError`] (unreachable, with the achievable maximum) and
//! [`IoError`] (the path and the underlying error). [`FlagellaError`] wraps them, beside
//! `Interrupted` (a computation stopped on request, [`crate::interrupt`]).

use std::sync::Arc;
use thiserror::Error;

/// Result alias for the library.
pub type Result<T, E = FlagellaError> = std::result::Result<T, E>;

/// Any error of the library.
#[derive(Debug, Error, Clone)]
pub enum FlagellaError {
    /// The input is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A numerical solve failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// A control objective cannot be met.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// Reading or writing a file failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The computation was interrupted on request ([`crate::interrupt`], Ctrl-C).
    #[error("interrupted")]
    Interrupted,
}

/// Errors in the input (configuration files, arguments).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ConfigError {
    /// The configuration could not be parsed (syntax, unknown key, wrong type).
    #[error("configuration error{}: {message}", location(*line, *column))]
    Parse {
        /// The parser's message.
        message: String,
        /// 1-based line of the offending text, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
    },
    /// A parameter is outside its allowed range (or not finite).
    #[error("invalid value for `{field}`: {value} ({allowed})")]
    InvalidParameter {
        /// Dotted path of the field, e.g. `discretization.segment_length`.
        field: String,
        /// The offending value, formatted.
        value: String,
        /// The allowed range or rule, in words.
        allowed: String,
    },
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(" at line {l}, column {c}"),
        (Some(l), None) => format!(" at line {l}"),
        _ => String::new(),
    }
}

/// Errors of the numerical solvers.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolveError {
    /// The linear system is too ill-conditioned for the forces to be trusted.
    #[error(
        "the RSS system is ill-conditioned (estimated 1-norm condition number {condition:.3e}, \
         limit {limit:.1e}); segment_length/epsilon = {ratio:.3} is too small: use segments at \
         least {min_ratio} epsilon long or a smaller epsilon"
    )]
    IllConditioned {
        /// Estimated condition number.
        condition: f64,
        /// Limit used.
        limit: f64,
        /// Smallest segment length over epsilon found in the discretisation.
        ratio: f64,
        /// Recommended smallest ratio.
        min_ratio: f64,
    },
    /// The LU factorisation found an exactly singular matrix.
    #[error("the hydrodynamic matrix is singular (zero pivot at row {row})")]
    Singular {
        /// Row of the zero pivot.
        row: usize,
    },
    /// An iterative method stopped before reaching its tolerance.
    #[error(
        "{method} did not converge: relative residual {residual:.2e} after {iterations} iterations \
         (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        /// The method, e.g. `GMRES pair solve`.
        method: String,
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
        /// Relative residual asked for.
        tolerance: f64,
    },
    /// A time integration blew up.
    #[error("{what} diverged at t = {time:.4} s (dt = {dt} s{})", limit.map_or(String::new(), |l| format!("; the scheme needs dt < {l:.4e} s")))]
    Diverged {
        /// What was integrated and by which scheme.
        what: String,
        /// Time of the failure (s).
        time: f64,
        /// Step (s).
        dt: f64,
        /// Largest stable step of the scheme, when known (s).
        limit: Option<f64>,
    },
    /// A computation produced a non-finite number.
    #[error("non-finite result in {quantity}")]
    NonFinite {
        /// What was being computed.
        quantity: String,
    },
}

/// Errors of the controllers and the inverse problems.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ControlError {
    /// A reference or target cannot be reached with the available actuation.
    #[error("unreachable: {message}")]
    Unreachable {
        /// Explanation, including the largest reachable value.
        message: String,
        /// The largest reachable value in the unit of the request (rad for a pitch), when
        /// it is known.
        achievable: Option<f64>,
    },
}

/// Reading or writing `path` failed.
#[derive(Debug, Error, Clone)]
#[error("i/o error on {path}: {message}")]
pub struct IoError {
    /// The path involved.
    pub path: String,
    /// What went wrong, in words.
    pub message: String,
    /// The underlying error, when there is one.
    #[source]
    pub source: Option<Arc<std::io::Error>>,
}

/// A value as an error message shows it: numbers in plain decimal when moderate, in
/// exponent form when very large or small (`1e300`, not 301 digits).
pub trait ErrorValue {
    /// The text.
    fn error_text(&self) -> String;
}

impl ErrorValue for f64 {
    fn error_text(&self) -> String {
        let a = self.abs();
        if a == 0.0 || !a.is_finite() || (1e-4..1e15).contains(&a) {
            self.to_string()
        } else {
            format!("{self:e}")
        }
    }
}

impl ErrorValue for &f64 {
    fn error_text(&self) -> String {
        (**self).error_text()
    }
}

macro_rules! plain_error_value {
    ($($t:ty),*) => {$(
        impl ErrorValue for $t {
            fn error_text(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
plain_error_value!(usize, u64, u32, i64, i32, &str, String, &String);

impl PartialEq for FlagellaError {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (FlagellaError::Config(a), FlagellaError::Config(b)) => a == b,
            (FlagellaError::Solve(a), FlagellaError::Solve(b)) => a == b,
            (FlagellaError::Control(a), FlagellaError::Control(b)) => a == b,
            // The underlying OS error is compared by its text.
            (FlagellaError::Io(a), FlagellaError::Io(b)) => a.path == b.path && a.message == b.message,
            (FlagellaError::Interrupted, FlagellaError::Interrupted) => true,
            _ => false,
        }
    }
}

impl FlagellaError {
    /// An invalid parameter `field` with `value` and the rule it breaks.
    pub fn invalid(field: impl Into<String>, value: impl ErrorValue, allowed: impl Into<String>) -> Self {
        ConfigError::InvalidParameter {
            field: field.into(),
            value: value.error_text(),
            allowed: allowed.into(),
        }
        .into()
    }

    /// A parse error without a known location.
    pub fn parse(message: impl Into<String>) -> Self {
        ConfigError::Parse {
            message: message.into(),
            line: None,
            column: None,
        }
        .into()
    }

    /// A non-finite result in `quantity`.
    pub fn non_finite(quantity: impl Into<String>) -> Self {
        SolveError::NonFinite {
            quantity: quantity.into(),
        }
        .into()
    }

    /// An unreachable objective, with the largest reachable value when known.
    pub fn unreachable(message: impl Into<String>, achievable: Option<f64>) -> Self {
        ControlError::Unreachable {
            message: message.into(),
            achievable,
        }
        .into()
    }

    /// An I/O error on `path` caused by `source`.
    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        IoError {
            path: path.display().to_string(),
            message: source.to_string(),
            source: Some(Arc::new(source)),
        }
        .into()
    }

    /// An I/O problem on `path` described by `message` (no underlying error).
    pub fn io_message(path: &std::path::Path, message: impl Into<String>) -> Self {
        IoError {
            path: path.display().to_string(),
            message: message.into(),
            source: None,
        }
        .into()
    }

    /// The dotted field path of an input error, if the error is about one field.
    pub fn field(&self) -> Option<&str> {
        match self {
            FlagellaError::Config(ConfigError::InvalidParameter { field, .. }) => Some(field),
            _ => None,
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FlagellaError::invalid(
            field,
            value,
            "must be a finite number > 0",
        ))
    }
}

/// Checks that `value` is finite and non-negative.
pub fn require_non_negative(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(FlagellaError::invalid(
            field,
            value,
            "must be a finite number >= 0",
        ))
    }
}

/// Checks that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FlagellaError::invalid(field, value, "must be a finite number"))
    }
}
