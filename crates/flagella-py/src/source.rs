//! Configuration inputs from Python: TOML text, a path (str or `os.PathLike`) or a dict with
//! the TOML's keys. Every form becomes TOML text parsed by the library's own `from_toml`, the
//! path the CLI takes, so a config gives the same numbers in Python and in the CLI.
//!
//! A `str` is TOML text when it is empty or holds a newline or `=`, else a path. A dict is
//! written as TOML (`None` values are left out, meaning the default); numpy arrays and
//! scalars are taken by value.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

/// Where a configuration came from, with its TOML text.
#[derive(Debug, Clone)]
pub struct ConfigSource {
    /// The TOML text (for a dict, the text written from it).
    pub text: String,
    /// The file it was read from.
    pub path: Option<PathBuf>,
    /// Whether the text was written from a dict (its lines are not the user's).
    pub from_dict: bool,
}

impl ConfigSource {
    /// TOML text given directly.
    pub fn text(text: String) -> Self {
        ConfigSource {
            text,
            path: None,
            from_dict: false,
        }
    }

    /// The configuration `obj` (None: no configuration, the defaults).
    pub fn from_py(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Self>> {
        let Some(obj) = obj.filter(|o| !o.is_none()) else {
            return Ok(None);
        };
        if let Ok(dict) = obj.cast::<PyDict>() {
            let table = table_from_dict(dict, "")?;
            let text = toml::to_string(&table).map_err(|e| {
                PyTypeError::new_err(format!("the config dict cannot be written as TOML: {e}"))
            })?;
            return Ok(Some(ConfigSource {
                text,
                path: None,
                from_dict: true,
            }));
        }
        if let Ok(s) = obj.cast::<PyString>() {
            let s = s.to_str()?;
            if s.is_empty() || s.contains('\n') || s.contains('=') {
                return Ok(Some(ConfigSource::text(s.to_string())));
            }
            return read(PathBuf::from(s)).map(Some);
        }
        if obj.hasattr("__fspath__")? {
            let path: PathBuf = obj.extract()?;
            return read(path).map(Some);
        }
        Err(PyTypeError::new_err(format!(
            "config must be TOML text, a path or a dict, not {}",
            obj.get_type().name()?
        )))
    }
}

/// Reads the config file at `path`.
fn read(path: PathBuf) -> PyResult<ConfigSource> {
    let text = std::fs::read_to_string(&path).map_err(|e| {
        let message = format!("cannot read config file {}: {e}", path.display());
        if e.kind() == std::io::ErrorKind::NotFound {
            PyFileNotFoundError::new_err(message)
        } else {
            PyOSError::new_err(message)
        }
    })?;
    Ok(ConfigSource {
        text,
        path: Some(path),
        from_dict: false,
    })
}

/// The dotted name of `key` under `prefix`.
fn joined(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

/// A dict as a TOML table; `prefix` names it in errors.
pub fn table_from_dict(dict: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    for (key, value) in dict.iter() {
        let key: String = key
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("config keys are strings (in `{prefix}`)")))?;
        if value.is_none() {
            continue;
        }
        let name = joined(prefix, &key);
        table.insert(key, to_toml(&value, &name)?);
    }
    Ok(table)
}

/// One Python value as a TOML value; `name` is its dotted key (for errors).
pub fn to_toml(value: &Bound<'_, PyAny>, name: &str) -> PyResult<toml::Value> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if value.cast::<PyInt>().is_ok() {
        let i: i64 = value
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("`{name}`: integer out of range")))?;
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = value.cast::<PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_str()?.to_string()));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        return Ok(toml::Value::Table(table_from_dict(d, name)?));
    }
    let items: Option<Vec<Bound<'_, PyAny>>> = if let Ok(l) = value.cast::<PyList>() {
        Some(l.iter().collect())
    } else if let Ok(t) = value.cast::<PyTuple>() {
        Some(t.iter().collect())
    } else {
        None
    };
    if let Some(items) = items {
        let array = items
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if v.is_none() {
                    Err(PyTypeError::new_err(format!(
                        "`{name}[{i}]`: None is not a value"
                    )))
                } else {
                    to_toml(v, &format!("{name}[{i}]"))
                }
            })
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(array));
    }
    // numpy arrays and scalars (and anything else that converts to a list or a number).
    if value.hasattr("tolist")? {
        let plain = value.call_method0("tolist")?;
        if !plain.is(value) {
            return to_toml(&plain, name);
        }
    }
    if value.hasattr("__index__")? {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
    }
    if let Ok(f) = value.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!(
        "`{name}`: a {} is not a config value (numbers, strings, booleans, lists and dicts are)",
        value.get_type().name()?
    )))
}
