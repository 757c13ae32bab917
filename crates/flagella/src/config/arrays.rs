//! Fixed-length arrays in the configuration (`[x, y, z]` points, `[w1, w2]` rates): serde's
//! own `[f64; N]` reads the first `N` entries of a longer TOML array and drops the rest
//! silently, so every fixed-length key goes through these readers, which refuse any other
//! length with the key's location.

use serde::de::Error;
use serde::{Deserialize, Deserializer};

fn exact_from<E: Error, const N: usize>(values: Vec<f64>) -> Result<[f64; N], E> {
    <[f64; N]>::try_from(values.as_slice()).map_err(|_| {
        E::custom(format!(
            "expected an array of {N} numbers, found {} numbers",
            values.len()
        ))
    })
}

/// `[f64; N]`, refusing arrays of another length.
pub fn exact<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    exact_from(Vec::<f64>::deserialize(d)?)
}

/// `Option<[f64; N]>` (absent: `None`), refusing arrays of another length.
pub fn exact_option<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Option<[f64; N]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(exact_from).transpose()
}

/// `Vec<[f64; N]>`, refusing rows of another length.
pub fn exact_rows<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<Vec<[f64; N]>, D::Error> {
    Vec::<Vec<f64>>::deserialize(d)?
        .into_iter()
        .map(exact_from)
        .collect()
}

/// `Option<Vec<[f64; N]>>`, refusing rows of another length.
pub fn exact_rows_option<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<Vec<[f64; N]>>, D::Error> {
    Option::<Vec<Vec<f64>>>::deserialize(d)?
        .map(|rows| rows.into_iter().map(exact_from).collect())
        .transpose()
}
