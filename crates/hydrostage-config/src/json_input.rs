//! A rocket given as JSON in the rocket file's schema, as the web page and Python's dict
//! constructor send it: read by turning it into the TOML table it stands for. (The JSON
//! *written* for a flight's summary is [`json`](crate::json).)

use crate::error::{readable, RocketFileError};
use crate::{parse, LoadedRocket};

/// Parses and resolves a rocket given as JSON in the rocket file's schema (the same keys and
/// tables; numbers in SI or strings with units, as in the TOML file): what the web page and
/// Python's dict constructor send. `source` names it in error messages.
///
/// The JSON is turned into the TOML table it stands for and goes through [`parse`], so the
/// rules and the messages are the rocket file's own; positions are dropped (they would point
/// into the generated TOML, not into the JSON the user wrote).
///
/// # Errors
/// The JSON is not an object, holds a `null` (TOML has none: leave the key out instead), or
/// as [`parse`].
pub fn parse_json(
    value: &serde_json::Value,
    source: &str,
) -> Result<LoadedRocket, RocketFileError> {
    let bare = |message: String| RocketFileError {
        file: source.to_owned(),
        key: None,
        position: None,
        message: readable(message),
    };
    if !value.is_object() {
        return Err(bare(format!(
            "a rocket must be a JSON object with the rocket file's tables (`stage`, \
             `check_valve`, ...), not {}",
            json_kind(value)
        )));
    }
    if let Some(key) = find_null(value, String::new()) {
        return Err(RocketFileError {
            key: Some(readable(key)),
            message: "null is not a value: leave the key out to take its default".to_owned(),
            ..bare(String::new())
        });
    }
    let table = toml::Table::try_from(value)
        .map_err(|e| bare(format!("cannot read the rocket as a rocket file: {e}")))?;
    let text = toml::to_string(&table)
        .map_err(|e| bare(format!("cannot read the rocket as a rocket file: {e}")))?;
    parse(&text, source).map_err(|mut e| {
        e.position = None;
        e
    })
}

fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// The dotted key of the first `null` in `v` (array items numbered from 1, as stages are).
fn find_null(v: &serde_json::Value, at: String) -> Option<String> {
    let join = |k: &str| {
        if at.is_empty() {
            k.to_owned()
        } else {
            format!("{at}.{k}")
        }
    };
    match v {
        serde_json::Value::Null => Some(at),
        serde_json::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| find_null(x, join(&(i + 1).to_string()))),
        serde_json::Value::Object(map) => map.iter().find_map(|(k, x)| find_null(x, join(k))),
        _ => None,
    }
}
