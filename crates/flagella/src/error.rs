//! Error type of the library: every invalid input names the field and the allowed range.

use thiserror::Error;

/// Result alias for the library.
pub type Result<T, E = FlagellaError> = std::result::Result<T, E>;

/// Errors raised by the library. Input errors carry the dotted path of the offending field
/// (for example `filament[1].helix_radius`) so that front ends can point at it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FlagellaError {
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
    /// The configuration could not be parsed (syntax, unknown key, wrong type).
    #[error("configuration error: {message}")]
    Parse {
        /// The parser's message (includes line and column).
        message: String,
    },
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
    /// A computation produced a non-finite number.
    #[error("non-finite result in {quantity}")]
    NonFinite {
        /// What was being computed.
        quantity: String,
    },
    /// A requested reference or target cannot be reached with the available actuation.
    #[error("unreachable: {message}")]
    Unreachable {
        /// Explanation including the largest reachable value.
        message: String,
    },
    /// Input/output failure (resume files, outputs).
    #[error("i/o error on {path}: {message}")]
    Io {
        /// The path involved.
        path: String,
        /// The underlying message.
        message: String,
    },
}

impl FlagellaError {
    /// Builds an [`FlagellaError::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        FlagellaError::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The dotted field path of an input error, if the error is about one field.
    pub fn field(&self) -> Option<&str> {
        match self {
            FlagellaError::InvalidParameter { field, .. } => Some(field),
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
