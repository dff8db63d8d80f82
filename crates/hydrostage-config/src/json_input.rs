//! A rocket given as JSON in the rocket file's schema, as the web page and Python's dict
//! constructor send it: read by turning it into the TOML table it stands for. (The JSON
//! *written* for a flight's summary is [`json`](crate::json).)

use crate::error::{readable, Position, RocketFileError, Source};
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
/// The JSON is not an object, nests arrays or objects more than 32 deep, holds a `null`
/// (TOML has none: leave the key out instead), or as [`parse`].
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
    if let Some(key) = too_deep(value, String::new(), 0) {
        return Err(RocketFileError {
            key: Some(readable(key)),
            message: format!(
                "arrays and objects nested more than {DEEPEST} deep; a rocket's values are \
                 numbers, strings or booleans, at most three levels down (`stage.1.dry_mass`)"
            ),
            ..bare(String::new())
        });
    }
    if let Some(key) = find_null(value, String::new()) {
        return Err(RocketFileError {
            key: Some(readable(key)),
            message: "null is not a value: leave the key out to take its default".to_owned(),
            ..bare(String::new())
        });
    }
    let table = toml::Table::try_from(past_i64_as_floats(value))
        .map_err(|e| bare(format!("cannot read the rocket as a rocket file: {e}")))?;
    let text = toml::to_string(&table)
        .map_err(|e| bare(format!("cannot read the rocket as a rocket file: {e}")))?;
    parse(&text, source).map_err(|mut e| {
        // toml's own errors carry only a position, in the TOML made here: named instead by
        // the key of that line, which is the JSON's key too (a JSON key that toml treats
        // specially, such as its private datetime marker, can fail there).
        if e.key.is_none() {
            let src = Source {
                name: source,
                text: &text,
            };
            e.key = e
                .position
                .and_then(|p| offset(&text, p))
                .and_then(|at| src.key_at(at))
                .map(readable);
        }
        e.position = None;
        e
    })
}

/// The byte offset of `p` in `text`.
fn offset(text: &str, p: Position) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(p.line.checked_sub(1)?)
        .map(str::len)
        .sum();
    let line = text.get(start..)?;
    let column = line
        .char_indices()
        .nth(p.column.checked_sub(1)?)
        .map_or(line.len(), |(i, _)| i);
    Some(start + column)
}

/// `v` with every integer above `i64::MAX` made a float: TOML's integers are `i64`, and the
/// rocket file reads such a number (`raw.rs`, `visit_u64`) as the float it is closest to, so
/// that it reaches the key's own check and message instead of failing the conversion.
fn past_i64_as_floats(v: &serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_u64() && n.as_i64().is_none() => n
            .as_f64()
            .and_then(serde_json::Number::from_f64)
            .map_or_else(|| v.clone(), Value::Number),
        Value::Array(items) => Value::Array(items.iter().map(past_i64_as_floats).collect()),
        Value::Object(map) => Value::Object(
            map.iter()
                .map(|(k, x)| (k.clone(), past_i64_as_floats(x)))
                .collect(),
        ),
        _ => v.clone(),
    }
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

/// Arrays and objects nested deeper than this are refused. No rocket-file value is nested
/// more than three deep (`stage`, a stage, its key), and toml's parser refuses the TOML of
/// more than 80 levels (`recursion limit exceeded`), an error that could name no key of the
/// JSON.
const DEEPEST: usize = 32;

/// `at.k`, or `k` at the top; `k` in quotes unless it is a bare TOML key (so that the empty
/// key shows as `""`, and `"a.b"` as one key).
fn join(at: &str, k: &str) -> String {
    let bare = !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let k = if bare {
        k.to_owned()
    } else {
        format!("\"{}\"", k.replace('\\', "\\\\").replace('"', "\\\""))
    };
    if at.is_empty() {
        k
    } else {
        format!("{at}.{k}")
    }
}

/// The dotted key of the first value in `v` nested deeper than [`DEEPEST`], `v` being at
/// `depth` (array items numbered from 1, as stages are). Recurses at most [`DEEPEST`] deep.
fn too_deep(v: &serde_json::Value, at: String, depth: usize) -> Option<String> {
    if depth > DEEPEST {
        return Some(at);
    }
    match v {
        serde_json::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| too_deep(x, join(&at, &(i + 1).to_string()), depth + 1)),
        serde_json::Value::Object(map) => map
            .iter()
            .find_map(|(k, x)| too_deep(x, join(&at, k), depth + 1)),
        _ => None,
    }
}

/// The dotted key of the first `null` in `v` (array items numbered from 1, as stages are).
fn find_null(v: &serde_json::Value, at: String) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(at),
        serde_json::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| find_null(x, join(&at, &(i + 1).to_string()))),
        serde_json::Value::Object(map) => map.iter().find_map(|(k, x)| find_null(x, join(&at, k))),
        _ => None,
    }
}
