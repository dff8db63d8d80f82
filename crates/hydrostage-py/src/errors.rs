//! Library errors as Python exceptions, with the CLI's messages.
//!
//! `str(exc)` is exactly what `hydrostage` prints after `error: `; the parts are attributes
//! too (`key`, `file`, `line`, `column`, `value`, `allowed`), `None` where unknown.

use hydrostage::studies::{ParamError, ShardError, StudyError};
use hydrostage::{SimulationError, ValidationError};
use hydrostage_config::{RecordError, RocketFileError};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    hydrostage,
    RocketError,
    PyValueError,
    "A rocket, a setting or a study that cannot be accepted: a bad rocket file or dict, a \
     value outside its range, an unknown parameter path. The message is the CLI's; the \
     attributes `key`, `file`, `line`, `column`, `value` and `allowed` hold its parts (None \
     where they do not apply)."
);

pyo3::create_exception!(
    hydrostage,
    FlightError,
    PyRuntimeError,
    "A valid rocket whose flight could not be completed within its bounds (the step limit, \
     an adaptive step that shrank to nothing) or an optimiser failure. The message is the \
     CLI's."
);

/// Sets the attributes that every `RocketError` carries.
fn rocket_error(
    message: String,
    key: Option<String>,
    file: Option<String>,
    position: Option<(usize, usize)>,
    value: Option<f64>,
    allowed: Option<String>,
) -> PyErr {
    Python::attach(|py| {
        let err = RocketError::new_err(message);
        let v = err.value(py);
        let set = || -> PyResult<()> {
            v.setattr("key", key)?;
            v.setattr("file", file)?;
            v.setattr("line", position.map(|p| p.0))?;
            v.setattr("column", position.map(|p| p.1))?;
            v.setattr("value", value)?;
            v.setattr("allowed", allowed)?;
            Ok(())
        };
        match set() {
            Ok(()) => err,
            Err(e) => e,
        }
    })
}

/// A rocket file (or dict) that was refused.
pub fn from_file(e: RocketFileError) -> PyErr {
    let message = e.to_string();
    rocket_error(
        message,
        e.key,
        Some(e.file),
        e.position.map(|p| (p.line, p.column)),
        None,
        None,
    )
}

/// A value outside its range.
pub fn from_validation(e: ValidationError) -> PyErr {
    let message = e.to_string();
    rocket_error(
        message,
        Some(e.field),
        None,
        None,
        Some(e.value),
        Some(e.allowed),
    )
}

/// A parameter path that does not parse or does not fit the rocket.
pub fn from_param(e: ParamError) -> PyErr {
    let key = match &e {
        ParamError::Unknown { input, .. } => input.clone(),
        ParamError::OutOfRange { path, .. }
        | ParamError::Missing { path, .. }
        | ParamError::Differ { path, .. } => path.clone(),
    };
    rocket_error(e.to_string(), Some(key), None, None, None, None)
}

/// A flight that could not run: invalid input is a `RocketError`, the rest `FlightError`.
pub fn from_simulation(e: SimulationError) -> PyErr {
    match e {
        SimulationError::Invalid(v) => from_validation(v),
        other => FlightError::new_err(other.to_string()),
    }
}

/// A study that could not run.
pub fn from_study(e: StudyError) -> PyErr {
    match e {
        StudyError::Param(p) => from_param(p),
        StudyError::Invalid(v) => from_validation(v),
        StudyError::Optimizer(_) => FlightError::new_err(e.to_string()),
        StudyError::Evaluation { .. } | StudyError::Stopped { .. } => {
            rocket_error(e.to_string(), None, None, None, None, None)
        }
    }
}

/// A bad argument of ours (a name the library has no parser for), named like the file's
/// errors: `key: message`.
pub fn argument(key: &str, message: String) -> PyErr {
    rocket_error(
        format!("{key}: {message}"),
        Some(key.to_owned()),
        None,
        None,
        None,
        None,
    )
}

/// A shard that is not one (`shard=(0, 3)`, `"3/x"`).
pub fn from_shard(e: ShardError) -> PyErr {
    rocket_error(
        e.to_string(),
        Some("shard".into()),
        None,
        None,
        None,
        Some("K/N or (K, N), whole numbers with 1 ≤ K ≤ N".into()),
    )
}

/// Parts that cannot be merged into one study's result.
pub fn merge(message: String) -> PyErr {
    rocket_error(message, Some("parts".into()), None, None, None, None)
}

/// A thrust record that cannot be read: the message is the CLI's (`name:line: column:
/// message`); `file` is the record's name, `line` its line (None when the error is not about
/// one) and `key` the column or header field.
pub fn from_record(e: RecordError) -> PyErr {
    let message = e.to_string();
    let line = e.line;
    let err = rocket_error(message, e.column, Some(e.name), None, None, None);
    // `column` stays None: a record's column is a header name, which is `key`.
    Python::attach(|py| match err.value(py).setattr("line", line) {
        Ok(()) => err,
        Err(e) => e,
    })
}

/// A value of record `name`, or of its processing, that the library refused: `name: message`
/// as the CLI prints it, the field as `key`.
pub fn record_validation(name: &str, e: ValidationError) -> PyErr {
    rocket_error(
        format!("{name}: {e}"),
        Some(e.field),
        Some(name.to_owned()),
        None,
        Some(e.value),
        Some(e.allowed),
    )
}
