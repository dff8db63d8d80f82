//! A JSON object whose keys keep the order they were added in, for output that people
//! read (serde_json's own map sorts its keys, and its `preserve_order` feature would change
//! every map of every crate that links it).

use serde::ser::{Serialize, SerializeMap, Serializer};

/// A JSON object whose keys keep their order.
#[derive(Debug, Clone, Default)]
pub struct Ordered(pub Vec<(String, Json)>);

/// A value in an [`Ordered`] object.
#[derive(Debug, Clone)]
pub enum Json {
    /// Any plain JSON value.
    Value(serde_json::Value),
    /// An object with ordered keys.
    Object(Ordered),
    /// A list of such objects.
    List(Vec<Ordered>),
}

impl Ordered {
    /// Adds `key: value`.
    pub fn push(&mut self, key: impl Into<String>, value: impl Serialize) {
        let v = serde_json::to_value(value).unwrap_or(serde_json::Value::Null);
        self.0.push((key.into(), Json::Value(v)));
    }

    /// Adds `key: {ordered object}`.
    pub fn push_object(&mut self, key: impl Into<String>, value: Ordered) {
        self.0.push((key.into(), Json::Object(value)));
    }
}

impl Serialize for Json {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Self::Value(v) => v.serialize(s),
            Self::Object(o) => o.serialize(s),
            Self::List(l) => l.serialize(s),
        }
    }
}

impl Serialize for Ordered {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}
