//! JSON without `null` for a number: serde_json writes NaN and infinities as `null`, which a
//! reader takes for a missing value. Every number is checked before the JSON is made, and a
//! non-finite one is an error naming its field.

use std::fmt::Display;
use std::path::Path;

use serde::Serialize;
use serde::ser::{self, Serializer};

use crate::error::{Error, Result};

/// `value` as pretty JSON with a final newline, for the output file `path` (named in the error).
///
/// # Errors
/// A NaN or infinite number anywhere in `value` (nothing is written then).
///
/// ```
/// use boxgrasp::output::to_json_pretty;
/// assert_eq!(to_json_pretty("a.json".as_ref(), &[1.5]).unwrap(), "[\n  1.5\n]\n");
/// let e = to_json_pretty("a.json".as_ref(), &[1.0, f64::NAN]).unwrap_err().to_string();
/// assert!(e.contains("[1]"), "{e}");
/// ```
pub fn to_json_pretty<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<String> {
    let io = |message: String| Error::Io { path: path.to_path_buf(), message };
    check_finite(value).map_err(|field| {
        io(format!(
            "not written: the value at `{field}` is not a finite number (NaN or infinite), \
             which JSON cannot hold (please report it, with the command)"
        ))
    })?;
    serde_json::to_string_pretty(value)
        .map(|json| json + "\n")
        .map_err(|e| io(format!("cannot make the JSON: {e}")))
}

/// `Err(field)` naming the first NaN or infinite number in `value` (`trials[3].mass_kg`).
///
/// # Errors
/// That number's field.
pub fn check_finite<T: Serialize + ?Sized>(value: &T) -> std::result::Result<(), String> {
    let mut checker = Checker { path: Vec::new() };
    value.serialize(&mut checker).map_err(|e| e.0)
}

struct Checker {
    path: Vec<String>,
}

impl Checker {
    fn float(&self, v: f64) -> std::result::Result<(), NonFinite> {
        if v.is_finite() {
            return Ok(());
        }
        let mut field = String::new();
        for segment in &self.path {
            if !segment.starts_with('[') && !field.is_empty() {
                field.push('.');
            }
            field += segment;
        }
        Err(NonFinite(if field.is_empty() { "the value".into() } else { field }))
    }

    fn within<T: Serialize + ?Sized>(
        &mut self,
        segment: String,
        value: &T,
    ) -> std::result::Result<(), NonFinite> {
        self.path.push(segment);
        value.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
}

#[derive(Debug)]
struct NonFinite(String);

impl Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NonFinite {}

impl ser::Error for NonFinite {
    fn custom<T: Display>(message: T) -> Self {
        NonFinite(message.to_string())
    }
}

/// A sequence, tuple, map or struct being checked: its next index or key.
struct Compound<'a> {
    checker: &'a mut Checker,
    index: usize,
    key: String,
}

type Done = std::result::Result<(), NonFinite>;

impl<'a> Serializer for &'a mut Checker {
    type Ok = ();
    type Error = NonFinite;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_bool(self, _: bool) -> Done {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Done {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Done {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Done {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Done {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Done {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Done {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Done {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Done {
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Done {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Done {
        self.float(v)
    }
    fn serialize_char(self, _: char) -> Done {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Done {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Done {
        Ok(())
    }
    fn serialize_none(self) -> Done {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Done {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Done {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Done {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Done {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Done {
        self.within(variant.to_string(), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Compound<'a>, NonFinite> {
        Ok(Compound { checker: self, index: 0, key: String::new() })
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, NonFinite> {
        self.serialize_seq(None)
    }
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        let segment = format!("[{}]", self.index);
        self.index += 1;
        self.checker.within(segment, value)
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &str, value: &T) -> Done {
        self.checker.within(key.to_string(), value)
    }
}

impl ser::SerializeSeq for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        self.element(value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        self.element(value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        self.element(value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        self.element(value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Done {
        // Keys are names (JSON keys are strings); a float key is checked all the same.
        key.serialize(&mut *self.checker)?;
        self.key = serde_json::to_value(key)
            .ok()
            .and_then(|k| k.as_str().map(str::to_string))
            .unwrap_or_else(|| "?".into());
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Done {
        let key = std::mem::take(&mut self.key);
        self.field(&key, value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Done {
        self.field(key, value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_> {
    type Ok = ();
    type Error = NonFinite;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Done {
        self.field(key, value)
    }
    fn end(self) -> Done {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Trial {
        id: usize,
        box_id: Option<usize>,
        quality: f64,
    }

    #[derive(Serialize)]
    struct File {
        name: &'static str,
        #[serde(flatten)]
        extra: serde_json::Value,
        trials: Vec<Trial>,
        map: std::collections::BTreeMap<String, [f32; 2]>,
    }

    fn file(quality: f64, map_value: f32) -> File {
        File {
            name: "x",
            extra: serde_json::json!({ "a": 1.0 }),
            trials: vec![
                Trial { id: 0, box_id: None, quality: 0.5 },
                Trial { id: 1, box_id: Some(2), quality },
            ],
            map: [("k".to_string(), [0.0, map_value])].into_iter().collect(),
        }
    }

    #[test]
    fn a_non_finite_number_is_named_by_its_field_and_nothing_is_made() {
        assert_eq!(check_finite(&file(0.25, 1.0)), Ok(()));
        assert_eq!(check_finite(&file(f64::NAN, 1.0)), Err("trials[1].quality".into()));
        assert_eq!(check_finite(&file(0.0, f32::INFINITY)), Err("map.k[1]".into()));
        assert_eq!(check_finite(&f64::NEG_INFINITY), Err("the value".into()));
        let e = to_json_pretty(Path::new("r.json"), &file(f64::INFINITY, 0.0)).unwrap_err();
        assert!(e.to_string().starts_with("r.json: not written"), "{e}");
        // A true null (an absent box) stays, and a finite file has no other null.
        let json = to_json_pretty(Path::new("r.json"), &file(0.25, 1.0)).unwrap();
        assert_eq!(json.matches("null").count(), 1, "{json}");
    }
}
