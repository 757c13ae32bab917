//! Every number a run writes must be finite: a NaN or an infinity in a summary would be
//! written as JSON `null` (or an empty CSV cell) and look like a result. [`check`] walks any
//! serialisable value and names the path of the first non-finite number.

use crate::error::SolveError;
use crate::Result;
use serde::ser::{self, Serialize};
use std::fmt;

/// Refuses `value` if it holds a non-finite `f64` or `f32`, naming `what` and the path.
pub fn check<T: Serialize + ?Sized>(what: &str, value: &T) -> Result<()> {
    let mut walker = Walker::default();
    match value.serialize(&mut walker) {
        Ok(()) => Ok(()),
        Err(Found(path)) => Err(SolveError::NonFinite {
            quantity: format!("{what} at `{path}` (an input outside the range the model can compute)"),
        }
        .into()),
    }
}

/// Refuses a table with a non-finite cell, naming `what`, the column and the row.
pub fn check_table(what: &str, table: &super::Table) -> Result<()> {
    for (r, row) in table.rows.iter().enumerate() {
        if let Some(c) = row.iter().position(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite {
                quantity: format!("{what}: column `{}`, row {}", table.header[c], r + 1),
            }
            .into());
        }
    }
    Ok(())
}

/// The path of the first non-finite number (the walk stops there).
#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "non-finite number at {}", self.0)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<M: fmt::Display>(msg: M) -> Self {
        Found(msg.to_string())
    }
}

/// Walks a value, keeping the path of keys and indices.
#[derive(Default)]
struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn number(&mut self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(self.path.join(".")))
        }
    }

    fn within<T: Serialize + ?Sized>(&mut self, key: String, value: &T) -> Result<(), Found> {
        self.path.push(key);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

/// Sequences, tuples, maps and structs: each element under its index or key.
struct Compound<'a> {
    walker: &'a mut Walker,
    index: usize,
    key: Option<String>,
}

macro_rules! ignore {
    ($($name:ident($($t:ty),*)),*) => {$(
        fn $name(self, $(_: $t),*) -> Result<(), Found> {
            Ok(())
        }
    )*};
}

/// The enum-variant compound serializers, walked like sequences.
macro_rules! variant_compounds {
    ($($method:ident),*) => {$(
        fn $method(self, _: &'static str, _: u32, _: &'static str, len: usize) -> Result<Compound<'a>, Found> {
            self.serialize_seq(Some(len))
        }
    )*};
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str)
    );

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Found> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.within(variant.to_string(), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Found> {
        Ok(Compound {
            walker: self,
            index: 0,
            key: None,
        })
    }
    fn serialize_tuple(self, len: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(Some(len))
    }
    fn serialize_tuple_struct(self, _: &'static str, len: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(Some(len))
    }
    variant_compounds!(serialize_tuple_variant, serialize_struct_variant);
    fn serialize_map(self, len: Option<usize>) -> Result<Compound<'a>, Found> {
        self.serialize_seq(len)
    }
    fn serialize_struct(self, _: &'static str, len: usize) -> Result<Compound<'a>, Found> {
        self.serialize_seq(Some(len))
    }
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let key = self.key.take().unwrap_or_else(|| format!("[{}]", self.index));
        self.index += 1;
        self.walker.within(key, value)
    }
}

/// The sequence-like serializers, whose elements are visited by `$method`.
macro_rules! compound {
    ($method:ident: $($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}
compound!(serialize_element: SerializeSeq, SerializeTuple);
compound!(serialize_field: SerializeTupleStruct, SerializeTupleVariant);

macro_rules! compound_named {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
                self.key = Some(key.to_string());
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}
compound_named!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        self.key = Some(
            serde_json::to_string(key)
                .unwrap_or_default()
                .trim_matches('"')
                .to_string(),
        );
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}
