//! The first value that is not finite (NaN or ±∞) anywhere in a serialisable document:
//! [`first_non_finite`] walks the document as its serialisation does, so every number a
//! results file would hold is looked at (grid values, statistics, means, ratios, the
//! annual figures), and says where that value lies.

use serde::ser::{self, Serialize};
use std::fmt;

/// One step of the way to a value: a field (or map key), or a position in a list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// A struct's field or a map's key, as the serialisation names it.
    Field(String),
    /// A position in a list or tuple (from 0).
    Index(usize),
}

/// Where a value that is not finite lies, and the value (NaN, inf or -inf).
#[derive(Clone, Debug, PartialEq)]
pub struct NonFinite {
    /// The way from the document's root to the value.
    pub path: Vec<Step>,
    /// The value itself.
    pub value: f64,
}

impl NonFinite {
    /// The field that holds the value: the path's last named step (`"horizontal_mean"` for
    /// `grids[0].horizontal_mean`, `"values"` for `grids[0].values[3]`).
    pub fn field(&self) -> &str {
        self.path
            .iter()
            .rev()
            .find_map(|s| match s {
                Step::Field(f) => Some(f.as_str()),
                Step::Index(_) => None,
            })
            .unwrap_or("")
    }

    /// The position in the list named by the path's first named step (`Some(0)` for
    /// `grids[0].mean`), `None` when the path does not start with a list.
    pub fn top_index(&self) -> Option<usize> {
        match self.path.get(1) {
            Some(Step::Index(k)) => Some(*k),
            _ => None,
        }
    }

    /// The path below the top list's entry (`mean` for `grids[0].mean`, `values[3]`).
    pub fn inner(&self) -> String {
        let skip = if self.top_index().is_some() { 2 } else { 0 };
        written(&self.path[skip.min(self.path.len())..])
    }
}

impl NonFinite {
    /// The whole path as a reader writes it: `grids[0].horizontal_mean`.
    pub fn path_text(&self) -> String {
        written(&self.path)
    }
}

impl fmt::Display for NonFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", written(&self.path), self.value)
    }
}

/// A path as a document's reader writes it: `grids[0].horizontal_mean`.
fn written(path: &[Step]) -> String {
    let mut out = String::new();
    for s in path {
        match s {
            Step::Field(name) if out.is_empty() => out.push_str(name),
            Step::Field(name) => {
                out.push('.');
                out.push_str(name);
            }
            Step::Index(k) => out.push_str(&format!("[{k}]")),
        }
    }
    out
}

/// The first value of `doc`, in the order of its serialisation, that is not finite, or
/// `None` when every number in it is finite (or it cannot be serialised).
pub fn first_non_finite<T: Serialize + ?Sized>(doc: &T) -> Option<NonFinite> {
    let mut w = Walker::default();
    match doc.serialize(&mut w) {
        Err(Stop::Found(v)) => Some(NonFinite {
            path: w.path,
            value: v,
        }),
        _ => None,
    }
}

/// The serialiser that walks a document, keeping the way to where it is.
#[derive(Default)]
struct Walker {
    path: Vec<Step>,
}

/// Why the walk stopped: a value that is not finite (the path stays in the walker), or
/// the document's own serialisation error.
#[derive(Debug)]
enum Stop {
    Found(f64),
    Other(String),
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Found(v) => write!(f, "a value is not finite ({v})"),
            Stop::Other(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Stop::Other(msg.to_string())
    }
}

impl Walker {
    fn number(&mut self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Stop::Found(v))
        }
    }

    /// Walks `value` one step down (the step `step` makes), the step put in front of the
    /// path when the walk stops there: the path is built on the way back up, so a walk that
    /// finds nothing makes no step (a grid's million values cost a check each, not a step
    /// pushed and popped each).
    fn down<T: Serialize + ?Sized>(
        &mut self,
        step: impl FnOnce() -> Step,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(&mut *self).inspect_err(|_| {
            self.path.insert(0, step());
        })
    }
}

/// A list, tuple, map or struct being walked: its walker and the next position.
struct Compound<'a> {
    w: &'a mut Walker,
    next: usize,
    key: Option<String>,
}

impl<'a> Compound<'a> {
    fn new(w: &'a mut Walker) -> Self {
        Compound {
            w,
            next: 0,
            key: None,
        }
    }

    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        self.next += 1;
        let k = self.next - 1;
        self.w.down(|| Step::Index(k), value)
    }
}

/// A map key as text: a string as it is, anything else as its JSON.
fn key_text<T: Serialize + ?Sized>(key: &T) -> String {
    match serde_json::to_value(key) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => String::from("?"),
    }
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
    }
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(f64::from(v))
    }
    fn serialize_bool(self, _: bool) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        self.down(|| Step::Field(variant.to_string()), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, Stop> {
        Ok(Compound::new(self))
    }
}

/// The compounds whose parts are positions in a list (seq, tuple, tuple struct and variant).
macro_rules! elements {
    ($($kind:ident :: $method:ident),*) => {$(
        impl ser::$kind for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
                self.element(value)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}

elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Stop> {
        self.key = Some(key_text(key));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Stop> {
        let key = self.key.take().unwrap_or_default();
        self.w.down(|| Step::Field(key), value)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

/// The compounds whose parts are named fields (struct and struct variant).
macro_rules! fields {
    ($($kind:ident),*) => {$(
        impl ser::$kind for Compound<'_> {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Stop> {
                self.w.down(|| Step::Field(key.to_string()), value)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}

fields!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Serialize;
    use std::collections::BTreeMap;

    #[derive(Serialize)]
    struct Stats {
        mean: f64,
    }

    #[derive(Serialize)]
    struct Grid {
        name: String,
        values: Vec<f64>,
        #[serde(flatten)]
        stats: Stats,
        ratio: Option<f32>,
    }

    #[derive(Serialize)]
    struct Doc {
        grids: Vec<Grid>,
        extra: BTreeMap<String, (u32, f64)>,
    }

    fn doc(values: Vec<f64>, mean: f64, ratio: Option<f32>, extra: f64) -> Doc {
        let grid = |values, mean, ratio| Grid {
            name: "g".into(),
            values,
            stats: Stats { mean },
            ratio,
        };
        Doc {
            grids: vec![grid(vec![1.0], 1.0, None), grid(values, mean, ratio)],
            extra: BTreeMap::from([("k".to_string(), (3, extra))]),
        }
    }

    #[test]
    fn a_finite_document_has_no_such_value() {
        assert_eq!(
            first_non_finite(&doc(vec![1.0, 2.0], 1.5, Some(0.5), 7.0)),
            None
        );
    }

    #[test]
    fn each_place_is_found_with_its_path() {
        let cases = [
            (
                doc(vec![1.0, f64::NAN], 1.0, None, 0.0),
                "grids[1].values[1]",
            ),
            (doc(vec![1.0], f64::INFINITY, None, 0.0), "grids[1].mean"),
            (
                doc(vec![1.0], 1.0, Some(f32::NEG_INFINITY), 0.0),
                "grids[1].ratio",
            ),
            (doc(vec![1.0], 1.0, None, f64::INFINITY), "extra.k[1]"),
        ];
        for (d, path) in cases {
            let found = first_non_finite(&d).expect(path);
            assert_eq!(written(&found.path), path);
        }
        let found = first_non_finite(&doc(vec![1.0], f64::INFINITY, None, 0.0)).unwrap();
        assert_eq!(
            (found.field(), found.top_index(), found.inner().as_str()),
            ("mean", Some(1), "mean")
        );
        assert_eq!(found.to_string(), "grids[1].mean = inf");
    }
}
