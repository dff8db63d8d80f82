//! Rocket files for every hydrostage front end (CLI, web, Python): the TOML format that
//! describes a rocket, the air it flies in and how the flight is run (see
//! `docs/rocket-file.md`), the same schema as JSON, and the JSON form of a flight's summary.
//!
//! Front ends share this crate so that a rocket means the same thing, and a bad value gets
//! the same message, whichever door it comes through. Parsing text is pure; [`load`] is the
//! one function that reads a file.
//!
//! Two steps, as in "config as written" vs "config resolved": `raw` parses the TOML into
//! plain serde structs that refuse unknown keys, and `resolve` turns those into the
//! library's validated types with one function, converting every unit to SI on the way
//! ([`units`]). `describe` ([`resolved_toml`]) writes a resolved rocket back as a plain-SI rocket file.
//! [`parse_json`] reads a rocket given as JSON into the same raw structs, with errors worded
//! in JSON's terms and named by their full dotted key.
//! [`partial`] says which study a shard's partial result belongs to.
//! [`parse_thrust_record`] reads a measured thrust record (the test-stand text format, or a
//! CSV with units in its header) into the library's `ThrustRecord`; [`eng::eng_motor`]
//! writes a static test's thrust curve as a RASP `.eng` motor file (for OpenRocket);
//! [`thrust::thrust_json`] is a static test's figures as JSON.
//! [`fit`] reads observed figures (`apogee_m=76.67±0.62`) and writes a fit as JSON;
//! [`montecarlo::montecarlo_json`] writes a Monte Carlo (its statistics and landing
//! dispersion) as JSON, in the key order of [`ordered::Ordered`].

pub mod compare;
mod describe;
pub mod eng;
pub mod error;
pub mod fit;
pub mod json;
mod json_input;
mod loaded;
pub mod montecarlo;
pub mod ordered;
pub mod paper;
pub mod partial;
mod raw;
mod resolve;
pub mod study;
pub mod thrust;
pub mod thrust_record;
pub mod units;

#[cfg(test)]
mod tests;

use std::path::Path;

pub use describe::resolved_toml;
pub use error::RocketFileError;
pub use fit::{fit_json, parse_observed};
pub use json_input::parse_json;
pub use loaded::LoadedRocket;
pub use thrust_record::{parse_thrust_record, RecordError};

use error::{Source, Syntax};

/// The paper's validation case (Chang & Weng, Table 1) as a rocket file.
pub const TABLE1_TOML: &str = include_str!("../../../examples/chang-weng-table1.toml");

/// Parses and resolves the rocket file `text`; `source` is the file name used in error
/// messages (its stem is the rocket's name when the file gives none).
///
/// # Errors
/// A TOML syntax error (with toml's line and column), an unknown key, a missing required
/// key, a value of the wrong type or unit, or a value the library rejects: the error names
/// the file, the dotted key (`stage.2.nozzle_area`) and what is accepted.
pub fn parse(text: &str, source: &str) -> Result<LoadedRocket, RocketFileError> {
    let src = Source {
        name: source,
        text,
        syntax: Syntax::Toml,
    };
    if let Err(e) = toml::from_str::<toml::Table>(text) {
        let mut err = src.bare(e.to_string().trim_end());
        err.position = e.span().and_then(|s| src.position(s.start));
        return Err(err);
    }
    let raw: raw::RawFile = toml::from_str(text).map_err(|e| {
        let span = e.span();
        let message = e.message().replace("unknown field", "unknown key");
        match span.as_ref().and_then(|s| src.key_at(s.start)) {
            Some(key) => src.error(key, span, message),
            None => {
                let mut err = src.bare(message);
                err.position = span.and_then(|s| src.position(s.start));
                err
            }
        }
    })?;
    resolve::resolve(&raw, src)
}

/// Reads the rocket file at `path` and parses it with [`parse`].
///
/// # Errors
/// The file cannot be read (not found, not UTF-8, ...), or as [`parse`].
pub fn load(path: &Path) -> Result<LoadedRocket, RocketFileError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| RocketFileError {
        file: name.clone(),
        key: None,
        position: None,
        message: format!("cannot read the rocket file: {e}"),
    })?;
    parse(&text, &name)
}

/// The embedded Table 1 rocket ([`TABLE1_TOML`]), parsed.
pub fn builtin_table1() -> LoadedRocket {
    // The embedded file is valid; the unit test `table1_example_is_the_library_rocket`
    // (in `tests.rs`) proves it, so this arm is never taken by users.
    match parse(TABLE1_TOML, "chang-weng-table1.toml") {
        Ok(loaded) => loaded,
        Err(e) => unreachable!("the embedded Table 1 rocket file is valid: {e}"),
    }
}
