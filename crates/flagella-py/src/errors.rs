//! Library errors as Python exceptions: `ConfigError` (with `.field`, `.line`, `.column`,
//! `.path`; an invalid parameter also `.value` and `.allowed`), `SolveError`, `ControlError`
//! (with `.achievable`), all subclasses of `FlagellaError`; I/O errors are `OSError`, an
//! interruption `KeyboardInterrupt`.

use crate::source::ConfigSource;
use flagella::config::{field_at, field_location};
use flagella::error::{ConfigError as LibConfigError, ControlError as LibControlError};
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyOSError};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

pyo3::create_exception!(
    flagella,
    FlagellaError,
    PyException,
    "Base class of the errors of flagella."
);
pyo3::create_exception!(
    flagella,
    ConfigError,
    FlagellaError,
    "An invalid configuration: `.field` names the dotted key (e.g. `fluid.viscosity`), `.line` and `.column` its place in the TOML text (None for a dict or an absent key)."
);
pyo3::create_exception!(
    flagella,
    SolveError,
    FlagellaError,
    "A numerical solve failed (ill-conditioned, singular, diverged, non-finite)."
);
pyo3::create_exception!(
    flagella,
    ControlError,
    FlagellaError,
    "A control objective cannot be met; `.achievable` is the largest reachable value when known."
);

/// Sets the attributes of an exception instance.
fn with_attributes(py: Python<'_>, err: PyErr, attributes: &[(&str, Py<PyAny>)]) -> PyErr {
    let value = err.value(py);
    for (name, v) in attributes {
        // An attribute that cannot be set leaves the message, which says it all.
        let _ = value.setattr(*name, v.bind(py));
    }
    err
}

fn object<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    v.into_py_any(py).unwrap_or_else(|_| py.None())
}

/// The Python exception of `error`, located in `source` when there is one.
pub fn to_py(py: Python<'_>, error: flagella::FlagellaError, source: Option<&ConfigSource>) -> PyErr {
    use flagella::FlagellaError as E;
    let path = source
        .and_then(|s| s.path.as_ref())
        .map(|p| p.display().to_string());
    let user_text = source.filter(|s| !s.from_dict);
    match &error {
        E::Config(LibConfigError::InvalidParameter {
            field,
            value,
            allowed,
        }) => {
            let location = user_text.and_then(|s| field_location(&s.text, field));
            let mut message = error.to_string();
            if let Some(loc) = location {
                message += &format!(" (line {}, column {}", loc.line, loc.column);
                if let Some(p) = &path {
                    message += &format!(" of {p}");
                }
                message += ")";
            }
            with_attributes(
                py,
                ConfigError::new_err(message),
                &[
                    ("field", object(py, field.as_str())),
                    ("value", object(py, value.as_str())),
                    ("allowed", object(py, allowed.as_str())),
                    ("line", object(py, location.map(|l| l.line))),
                    ("column", object(py, location.map(|l| l.column))),
                    ("path", object(py, path.clone())),
                ],
            )
        }
        E::Config(LibConfigError::Parse {
            message,
            line,
            column,
        }) => {
            let field = match (source, line, column) {
                (Some(s), Some(l), Some(c)) => field_at(&s.text, *l, *c),
                _ => None,
            };
            // The lines of a dict's TOML are not the user's: the message names the key.
            let (line, column, text) = if user_text.is_some() {
                let mut text = error.to_string();
                if let Some(p) = &path {
                    text += &format!(" (in {p})");
                }
                (*line, *column, text)
            } else {
                (None, None, format!("configuration error: {message}"))
            };
            with_attributes(
                py,
                ConfigError::new_err(text),
                &[
                    ("field", object(py, field)),
                    ("value", py.None()),
                    ("allowed", py.None()),
                    ("line", object(py, line)),
                    ("column", object(py, column)),
                    ("path", object(py, path.clone())),
                ],
            )
        }
        E::Solve(_) => SolveError::new_err(error.to_string()),
        E::Control(LibControlError::Unreachable { achievable, .. }) => with_attributes(
            py,
            ControlError::new_err(error.to_string()),
            &[("achievable", object(py, *achievable))],
        ),
        E::Io(_) => PyOSError::new_err(error.to_string()),
        E::Interrupted => PyKeyboardInterrupt::new_err("interrupted"),
    }
}

/// Maps a library result to a Python one.
pub fn lift<T>(py: Python<'_>, result: flagella::Result<T>, source: Option<&ConfigSource>) -> PyResult<T> {
    result.map_err(|e| to_py(py, e, source))
}
