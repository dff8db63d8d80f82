//! A rocket given as JSON in the rocket file's schema, as the web page and Python's dict
//! constructor send it: read into the rocket file's raw structs by [`reader`] and resolved
//! as a rocket file is. (The JSON *written* for a flight's summary is
//! [`json`](crate::json).)

mod reader;
#[cfg(test)]
mod tests;

use serde::Deserialize;

use crate::error::{RocketFileError, Source, Syntax};
use crate::raw::RawFile;
use crate::{resolve, LoadedRocket};

/// Parses and resolves a rocket given as JSON in the rocket file's schema (the same keys and
/// tables, a table being an object and `[[stage]]` an array of objects; numbers in SI or
/// strings with units, as in the TOML file): what the web page and Python's dict constructor
/// send. `source` names it in error messages.
///
/// The values are read as a rocket file's are, so the rules, and the message of a value
/// that breaks one, are the rocket file's own. Errors of shape are worded in JSON's terms
/// (`got an array; expected an object`), and every error names the full dotted key
/// (`stage.2.dry_mass`, stages and other array items numbered from 1) and no position.
///
/// # Errors
/// The JSON is not an object, holds a `null` (leave the key out instead) or a whole number
/// beyond 64 bits, a table is not an object, or as [`parse`](crate::parse).
pub fn parse_json(
    value: &serde_json::Value,
    source: &str,
) -> Result<LoadedRocket, RocketFileError> {
    let src = Source {
        name: source,
        text: "",
        syntax: Syntax::Json,
    };
    if !value.is_object() {
        return Err(src.bare(format!(
            "a rocket must be a JSON object with the rocket file's keys (`stage`, \
             `check_valve`, ...), not {}",
            reader::describe(value)
        )));
    }
    let raw = RawFile::deserialize(reader::At::root(value)).map_err(|e| match e.key {
        Some(key) => src.error(key, None, e.message),
        None => src.bare(e.message),
    })?;
    resolve::resolve(&raw, src)
}
