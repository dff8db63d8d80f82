//! Reading request bodies: JSON, rockets in the rocket file's schema, study fields with
//! units. Every problem is an [`ApiError`] that names the field.

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::http::StatusCode;
use hydrostage::studies::ParamPath;
use hydrostage_config::units::{parse_quantity, Quantity};
use hydrostage_config::LoadedRocket;
use serde_json::{Map, Value};

use crate::error::ApiError;
use crate::limits::Limits;

/// What a request's rocket is called in error messages (the CLI says the file's name).
pub const SOURCE: &str = "request";

/// The body as JSON.
///
/// # Errors
/// 413 past the body limit, 400 for a body that cannot be read or is not JSON (serde's
/// message, with its line and column).
pub fn json(body: Result<Bytes, BytesRejection>) -> Result<Value, ApiError> {
    let bytes = body.map_err(|e| {
        let status = e.status();
        let message = if status == StatusCode::PAYLOAD_TOO_LARGE {
            "the request body is larger than this server accepts".to_owned()
        } else {
            format!("cannot read the request body: {}", e.body_text())
        };
        ApiError::whole(status, message)
    })?;
    serde_json::from_slice(&bytes).map_err(|e| {
        ApiError::whole(
            StatusCode::BAD_REQUEST,
            format!("the request body is not JSON: {e}"),
        )
    })
}

/// The rocket `value` (the rocket file's schema as JSON), resolved and held to the flight
/// limits.
///
/// # Errors
/// The rocket file's own error (its key and message), or a limit.
pub fn rocket(value: &Value, limits: &Limits) -> Result<LoadedRocket, ApiError> {
    stages(value, limits)?;
    let mut loaded = hydrostage_config::parse_json(value, SOURCE)?;
    hold(value, &mut loaded, limits)?;
    Ok(loaded)
}

/// Refuses a rocket `value` of more `stage` tables than [`Limits::stages`] before it is
/// read (the check after reading, in [`Limits::hold_flight`], gives the same answer).
///
/// # Errors
/// Too many stages.
pub fn stages(value: &Value, limits: &Limits) -> Result<(), ApiError> {
    match value.get("stage").and_then(Value::as_array) {
        Some(stages) if stages.len() > limits.stages => {
            Err(crate::limits::too_many_stages(stages.len(), limits.stages))
        }
        _ => Ok(()),
    }
}

/// Holds `loaded`, read from `value`, to the flight limits (a `max_steps` that `value` sets
/// itself is checked against them, not lowered).
///
/// # Errors
/// A limit.
pub fn hold(value: &Value, loaded: &mut LoadedRocket, limits: &Limits) -> Result<(), ApiError> {
    let explicit = value
        .get("simulation")
        .and_then(|s| s.get("max_steps"))
        .is_some();
    limits.hold_flight(loaded, explicit)
}

/// `value` as an object whose keys are all in `allowed`; `at` names it (`""` at the top).
///
/// # Errors
/// Not an object, or an unknown key (named, with the accepted ones).
pub fn object<'a>(
    value: &'a Value,
    at: &str,
    allowed: &[&str],
) -> Result<&'a Map<String, Value>, ApiError> {
    let Some(map) = value.as_object() else {
        let message = format!("expected a JSON object with {}", allowed.join(", "));
        return Err(if at.is_empty() {
            ApiError::whole(StatusCode::UNPROCESSABLE_ENTITY, message)
        } else {
            ApiError::field(at, message)
        });
    };
    if let Some(key) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(ApiError::field(
            join(at, key),
            format!(
                "unknown key `{key}`, expected one of {}",
                allowed
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    Ok(map)
}

/// `at.key`, or `key` at the top.
pub fn join(at: &str, key: &str) -> String {
    if at.is_empty() {
        key.to_owned()
    } else {
        format!("{at}.{key}")
    }
}

/// The value of `key`, which must be there.
///
/// # Errors
/// It is missing.
pub fn required<'a>(
    map: &'a Map<String, Value>,
    at: &str,
    key: &str,
) -> Result<&'a Value, ApiError> {
    map.get(key)
        .ok_or_else(|| ApiError::field(join(at, key), "this key is required"))
}

/// A string.
///
/// # Errors
/// Not a string.
pub fn string<'a>(value: &'a Value, field: &str) -> Result<&'a str, ApiError> {
    value
        .as_str()
        .ok_or_else(|| ApiError::field(field, format!("expected a string, not {value}")))
}

/// A whole number from `min` to `max`.
///
/// # Errors
/// Not a whole number, or out of range.
pub fn count(value: &Value, field: &str, min: u64, max: u64) -> Result<u64, ApiError> {
    match value.as_u64() {
        Some(n) if (min..=max).contains(&n) => Ok(n),
        _ => Err(ApiError::field(
            field,
            format!("{value}: expected a whole number from {min} to {max}"),
        )),
    }
}

/// A value of `kind`: a number in SI units, or a string with a unit (`"600 mL"`), as in a
/// rocket file; it must be finite.
///
/// # Errors
/// Neither, a unit of another kind, or not finite.
pub fn quantity(value: &Value, field: &str, kind: Quantity) -> Result<f64, ApiError> {
    let v = match value {
        Value::Number(n) => n.as_f64(),
        Value::String(s) => Some(parse_quantity(s, kind).map_err(|m| ApiError::field(field, m))?),
        _ => None,
    };
    match v {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(ApiError::field(
            field,
            format!("{value}: expected {}", kind.accepted()),
        )),
    }
}

/// A parameter path (`stage.1.water_volume`).
///
/// # Errors
/// Not a string or not a path (the message lists the accepted ones).
pub fn param_path(value: &Value, field: &str) -> Result<ParamPath, ApiError> {
    ParamPath::parse(string(value, field)?).map_err(|e| ApiError::field(field, e.to_string()))
}
