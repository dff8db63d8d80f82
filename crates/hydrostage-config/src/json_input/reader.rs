//! A JSON value read as the rocket file's raw structs (`raw.rs`): a serde `Deserializer`
//! over a [`serde_json::Value`] whose every error names the full dotted key of the value it
//! is about (array items numbered from 1, as stages are: `stage.2.dry_mass`) and words it
//! in JSON's terms ("got an array; expected an object").
//!
//! The raw structs keep each leaf as a `toml::Spanned`; a JSON value has no place in a text
//! of ours, so each leaf gets the empty span `0..0` (a JSON rocket's errors carry no
//! position). A value nested inside a leaf is skipped, not walked (the leaf is an error of
//! its own, "got an object"), so a body nested hundreds deep costs no recursion here.
//!
//! Our own code rather than `serde_json::Value`'s deserializer: that one knows neither the
//! spans nor the keys, and words its errors for JSON text ("at line 1 column 40").

use std::fmt;

use serde::de::{
    self, value::BorrowedStrDeserializer, DeserializeSeed, Deserializer, Expected,
    IntoDeserializer, MapAccess, SeqAccess, Unexpected, Visitor,
};
use serde::forward_to_deserialize_any;
use serde_json::Value;
use serde_spanned::__unstable::{is_spanned, END_FIELD, START_FIELD, VALUE_FIELD};

use crate::raw::{ONE_OR_MANY, ONE_OR_MANY_IN_JSON};

/// A JSON rocket that does not fit the raw structs: the dotted key it is about (`None` for
/// the whole rocket) and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Error {
    pub key: Option<String>,
    pub message: String,
}

impl Error {
    fn new(message: impl Into<String>) -> Self {
        Self {
            key: None,
            message: message.into(),
        }
    }

    /// The error, about `key` unless it already names a deeper one (or `key` is the top).
    fn at(mut self, key: &str) -> Self {
        if self.key.is_none() && !key.is_empty() {
            self.key = Some(key.to_owned());
        }
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl de::Error for Error {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Self::new(msg.to_string())
    }

    fn invalid_type(unexp: Unexpected<'_>, exp: &dyn Expected) -> Self {
        let expected = exp.to_string();
        let expected = if expected == ONE_OR_MANY {
            ONE_OR_MANY_IN_JSON.to_owned()
        } else {
            expected
        };
        Self::new(format!("got {}; expected {expected}", unexpected(&unexp)))
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        // serde's own wording, with "key" for "field" as `parse` says it of a rocket file.
        let serde = <de::value::Error as de::Error>::unknown_field(field, expected);
        Self::new(serde.to_string().replace("unknown field", "unknown key"))
    }
}

/// What `value` is, for messages: "the number 3", "an object", ...
pub(crate) fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_owned(),
        Value::Bool(_) => "a boolean".to_owned(),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string \"{s}\""),
        Value::Array(_) => "an array".to_owned(),
        Value::Object(_) => "an object".to_owned(),
    }
}

/// What serde's `unexp` is, in the words of [`describe`].
fn unexpected(unexp: &Unexpected<'_>) -> String {
    match unexp {
        Unexpected::Bool(_) => "a boolean".to_owned(),
        Unexpected::Unsigned(n) => format!("the number {n}"),
        Unexpected::Signed(n) => format!("the number {n}"),
        Unexpected::Float(f) => format!("the number {f}"),
        Unexpected::Str(s) => format!("the string \"{s}\""),
        Unexpected::Seq => "an array".to_owned(),
        Unexpected::Map => "an object".to_owned(),
        Unexpected::Unit => "null".to_owned(),
        other => other.to_string(),
    }
}

/// `parent.part` (`part` alone at the top); a part that holds a dot or is empty is quoted,
/// as the rocket file's errors quote `uncertainty."stage.1.dry_mass"`.
fn join(parent: &str, part: &str) -> String {
    let part = if part.is_empty() || part.contains('.') {
        format!("\"{part}\"")
    } else {
        part.to_owned()
    };
    if parent.is_empty() {
        part
    } else {
        format!("{parent}.{part}")
    }
}

/// One value of the rocket and its dotted key (`""` for the rocket itself).
pub(crate) struct At<'v> {
    value: &'v Value,
    key: String,
}

impl<'v> At<'v> {
    /// The rocket `value` itself.
    pub fn root(value: &'v Value) -> Self {
        Self {
            value,
            key: String::new(),
        }
    }

    fn null(&self) -> Error {
        Error::new("null is not a value: leave the key out to take its default").at(&self.key)
    }

    /// The error for a value that is not the object a table of the rocket file is.
    fn not_an_object(&self, fields: &[&str]) -> Error {
        let keys = if fields.is_empty() {
            String::new()
        } else {
            let names: Vec<String> = fields.iter().map(|f| format!("`{f}`")).collect();
            format!(" with keys among {}", names.join(", "))
        };
        Error::new(format!(
            "got {}; expected an object{keys}",
            describe(self.value)
        ))
        .at(&self.key)
    }

    fn entries(&self) -> Option<Entries<'v>> {
        self.value.as_object().map(|map| Entries {
            iter: map.iter(),
            parent: self.key.clone(),
            pending: None,
        })
    }
}

/// The largest whole number a rocket file holds (TOML's integers are 64-bit signed).
const LARGEST_WHOLE: u64 = i64::MAX as u64;

impl<'de> Deserializer<'de> for At<'de> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        let key = self.key.clone();
        let result = match self.value {
            Value::Null => Err(self.null()),
            Value::Bool(b) => visitor.visit_bool(*b),
            Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
                (Some(u), _, _) if u > LARGEST_WHOLE => Err(Error::new(format!(
                    "the whole number {u} is larger than a rocket file holds (at most \
                     {LARGEST_WHOLE}); write it with an exponent, such as {:e}",
                    u as f64
                ))),
                (Some(u), _, _) => visitor.visit_u64(u),
                (None, Some(i), _) => visitor.visit_i64(i),
                (None, None, Some(f)) => visitor.visit_f64(f),
                (None, None, None) => Err(Error::new(format!("the number {n} cannot be read"))),
            },
            Value::String(s) => visitor.visit_borrowed_str(s),
            Value::Array(items) => visitor.visit_seq(Items {
                iter: items.iter().enumerate(),
                parent: self.key.clone(),
            }),
            Value::Object(_) => match self.entries() {
                Some(entries) => visitor.visit_map(entries),
                None => Err(self.not_an_object(&[])),
            },
        };
        result.map_err(|e| e.at(&key))
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        match self.value {
            Value::Null => Err(self.null()),
            _ => visitor.visit_some(self),
        }
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        if self.value.is_null() {
            return Err(self.null());
        }
        if is_spanned(name, fields) {
            return visitor.visit_map(SpannedAccess::new(self));
        }
        let key = self.key.clone();
        match self.entries() {
            Some(entries) => visitor.visit_map(entries).map_err(|e| e.at(&key)),
            None => Err(self.not_an_object(fields)),
        }
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        if self.value.is_null() {
            return Err(self.null());
        }
        let key = self.key.clone();
        match self.entries() {
            Some(entries) => visitor.visit_map(entries).map_err(|e| e.at(&key)),
            None => Err(self.not_an_object(&[])),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, Error> {
        visitor.visit_newtype_struct(self)
    }

    /// A value nobody reads (inside a leaf that is an object or an array): not walked.
    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_unit()
    }

    forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct seq tuple tuple_struct enum identifier
    }
}

/// An array's items, numbered from 1 in their keys.
struct Items<'v> {
    iter: std::iter::Enumerate<std::slice::Iter<'v, Value>>,
    parent: String,
}

impl<'de> SeqAccess<'de> for Items<'de> {
    type Error = Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, Error> {
        let Some((i, value)) = self.iter.next() else {
            return Ok(None);
        };
        let key = join(&self.parent, &(i + 1).to_string());
        seed.deserialize(At {
            value,
            key: key.clone(),
        })
        .map(Some)
        .map_err(|e| e.at(&key))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.iter.len())
    }
}

/// An object's entries.
struct Entries<'v> {
    iter: serde_json::map::Iter<'v>,
    parent: String,
    /// The value of the key last read, and its dotted key.
    pending: Option<(&'v Value, String)>,
}

impl<'de> MapAccess<'de> for Entries<'de> {
    type Error = Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, Error> {
        let Some((name, value)) = self.iter.next() else {
            return Ok(None);
        };
        let key = join(&self.parent, name);
        self.pending = Some((value, key.clone()));
        seed.deserialize(Key(name))
            .map(Some)
            .map_err(|e| e.at(&key))
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let Some((value, key)) = self.pending.take() else {
            return Err(Error::new("a value was read before its key").at(&self.parent));
        };
        seed.deserialize(At {
            value,
            key: key.clone(),
        })
        .map_err(|e| e.at(&key))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.iter.len())
    }
}

/// An object's key, as a string or a spanned string (`[simulation.mends]` keeps its
/// switches' names with their spans).
struct Key<'v>(&'v str);

impl<'de> Deserializer<'de> for Key<'de> {
    type Error = Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, Error> {
        visitor.visit_borrowed_str(self.0)
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, Error> {
        if is_spanned(name, fields) {
            visitor.visit_map(SpannedAccess::new(self))
        } else {
            visitor.visit_borrowed_str(self.0)
        }
    }

    forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// A `toml::Spanned` value as its deserializer hands it over: the span's start and end
/// (both 0) and the value.
struct SpannedAccess<D> {
    value: Option<D>,
    next: usize,
}

impl<D> SpannedAccess<D> {
    const FIELDS: [&'static str; 3] = [START_FIELD, END_FIELD, VALUE_FIELD];

    fn new(value: D) -> Self {
        Self {
            value: Some(value),
            next: 0,
        }
    }
}

impl<'de, D: Deserializer<'de, Error = Error>> MapAccess<'de> for SpannedAccess<D> {
    type Error = Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, Error> {
        match Self::FIELDS.get(self.next) {
            Some(field) => seed
                .deserialize(BorrowedStrDeserializer::<Error>::new(field))
                .map(Some),
            None => Ok(None),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, Error> {
        let field = self.next;
        self.next += 1;
        match (field, self.value.take()) {
            (2, Some(value)) => seed.deserialize(value),
            (0 | 1, value) => {
                self.value = value;
                seed.deserialize(IntoDeserializer::<Error>::into_deserializer(0usize))
            }
            _ => Err(Error::new("a spanned value was read twice")),
        }
    }
}
