//! Library values as Python objects: JSON values as dicts, lists, floats, ints, strings
//! (the `json` module's reading of the CLI's files: a number written with a fraction or an
//! exponent is a float, else an int), tables as dicts of 1-D float64 arrays (one per CSV
//! column), 6x6 matrices as (6, 6) float64 arrays, flow fields as (nx, ny, nz, 3) arrays.

use flagella::io::Table;
use numpy::{PyArray1, PyArray2, PyArray4, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;

/// A JSON value as a Python object.
pub fn json_to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64().filter(|_| !n.is_f64()) {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64().filter(|_| !n.is_f64()) {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, json_to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// A JSON object as a dict.
pub fn json_dict<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyDict>> {
    let object = json_to_py(py, value)?;
    Ok(object.cast_into::<PyDict>()?)
}

/// A table as a dict of columns (1-D float64 arrays), in the CSV's column order.
pub fn table_to_py<'py>(py: Python<'py>, table: &Table) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    for (c, name) in table.header.iter().enumerate() {
        let column: Vec<f64> = table.rows.iter().map(|r| r[c]).collect();
        dict.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}

/// A 6x6 matrix (rows) as a (6, 6) float64 array.
pub fn matrix6_to_py<'py>(py: Python<'py>, rows: &[[f64; 6]; 6]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([6, 6])
}

/// A flow field's velocities as a float64 array of shape (nx, ny, nz, 3), indexed
/// `[i, j, k, component]` (the field stores x fastest).
pub fn grid_vectors_to_py<'py>(
    py: Python<'py>,
    field: &flagella::studies::flow::FlowField,
) -> PyResult<Bound<'py, PyArray4<f64>>> {
    let [nx, ny, nz] = field.grid.dims;
    let mut flat = Vec::with_capacity(3 * nx * ny * nz);
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                flat.extend_from_slice(field.velocity[i + nx * (j + ny * k)].as_slice());
            }
        }
    }
    PyArray1::from_vec(py, flat).reshape([nx, ny, nz, 3])
}
