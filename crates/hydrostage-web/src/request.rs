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

/// How many arrays and objects deep, one in another, serde_json reads (its recursion limit
/// of 128 refuses the 128th).
const JSON_DEPTH: usize = 127;

/// The body as JSON.
///
/// # Errors
/// 413 past the body limit, 400 for a body that cannot be read or is not JSON (serde's
/// message, with its line and column), 422 for one that nests deeper than serde_json reads
/// (naming the dotted key where it does).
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
        let deep = e.to_string().starts_with("recursion limit exceeded");
        if let Some(key) = too_deep(&bytes, JSON_DEPTH).filter(|_| deep) {
            return ApiError::field(
                shortened(key),
                format!(
                    "arrays and objects nested more than {JSON_DEPTH} deep, deeper than this \
                     server reads; a rocket's values sit at most four keys down \
                     (`stage.1.parachute.area`)"
                ),
            );
        }
        ApiError::whole(
            StatusCode::BAD_REQUEST,
            format!("the request body is not JSON: {e}"),
        )
    })
}

/// The dotted key (array items numbered from 1) of the first value of the JSON text
/// `bytes` nested more than `limit` arrays and objects deep, if there is one before the
/// text stops being JSON. A scan of brackets, commas and keys only: serde_json stops at
/// such a value without saying where it is in the document.
fn too_deep(bytes: &[u8], limit: usize) -> Option<String> {
    enum Frame {
        Object {
            key: Option<String>,
            expect_key: bool,
        },
        Array {
            index: usize,
        },
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            open @ (b'{' | b'[') => {
                stack.push(if open == b'{' {
                    Frame::Object {
                        key: None,
                        expect_key: true,
                    }
                } else {
                    Frame::Array { index: 1 }
                });
                if stack.len() > limit {
                    let parts: Vec<String> = stack[..limit]
                        .iter()
                        .map(|f| match f {
                            Frame::Object { key, .. } => key.clone().unwrap_or_default(),
                            Frame::Array { index } => index.to_string(),
                        })
                        .collect();
                    return Some(parts.join("."));
                }
            }
            b'}' | b']' => {
                stack.pop()?;
            }
            b',' => match stack.last_mut()? {
                Frame::Array { index } => *index += 1,
                Frame::Object { expect_key, .. } => *expect_key = true,
            },
            b':' => {
                if let Some(Frame::Object { expect_key, .. }) = stack.last_mut() {
                    *expect_key = false;
                }
            }
            b'"' => {
                let start = i;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                if let Some(Frame::Object {
                    key,
                    expect_key: true,
                }) = stack.last_mut()
                {
                    *key = serde_json::from_slice(bytes.get(start..=i)?).ok();
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// `key`, cut to its first 100 characters when it is longer (a key 128 levels deep is
/// mostly the same `.a` again).
fn shortened(key: String) -> String {
    match key.char_indices().nth(100) {
        Some((cut, _)) => format!("{}…", &key[..cut]),
        None => key,
    }
}

/// The rocket `value` (the rocket file's schema as JSON), resolved and held to the flight
/// limits. Its errors name the rocket's own dotted keys (`stage.2.dry_mass`), worded in
/// JSON's terms where they are about its shape.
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

/// A value of `kind`: a number in SI units (degrees for an angle, as a bare number is in a
/// rocket file), or a string with a unit (`"600 mL"`), as in a rocket file; it must be
/// finite.
///
/// # Errors
/// Neither, a unit of another kind, or not finite.
pub fn quantity(value: &Value, field: &str, kind: Quantity) -> Result<f64, ApiError> {
    let v = match value {
        Value::Number(n) => n.as_f64().map(|x| kind.plain(x)),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `{"a": {"a": ... 1 ... }}`, `depth` objects deep.
    fn nested(depth: usize) -> String {
        format!("{}1{}", "{\"a\": ".repeat(depth), "}".repeat(depth))
    }

    /// A bare number for an angle is degrees, as in a rocket file; a length stays SI.
    #[test]
    fn a_bare_angle_is_degrees() {
        let deg = quantity(&serde_json::json!(30), "from", Quantity::Angle).unwrap();
        assert!((deg - std::f64::consts::PI / 6.0).abs() < 1e-15, "{deg}");
        let rad = quantity(&serde_json::json!("0.5 rad"), "from", Quantity::Angle).unwrap();
        assert_eq!(rad, 0.5);
        assert_eq!(
            quantity(&serde_json::json!(0.3), "from", Quantity::Length).unwrap(),
            0.3
        );
    }

    #[test]
    fn the_key_where_a_body_nests_too_deep() {
        let body = format!(
            "{{\"name\": \"x,]}}\\\"{{\", \"stage\": [{{}}, {{\"dry_mass\": {}}}]}}",
            nested(300)
        );
        assert!(serde_json::from_str::<Value>(&nested(10)).is_ok());
        assert_eq!(
            too_deep(body.as_bytes(), 5).as_deref(),
            Some("stage.2.dry_mass.a.a")
        );
        assert_eq!(too_deep(body.as_bytes(), 400), None);
        // A key with an escaped quote is read as JSON reads it.
        let body = format!("[1, {{\"a\\\"b\": [{}]}}]", nested(5));
        assert_eq!(too_deep(body.as_bytes(), 3).as_deref(), Some("2.a\"b.1"));
        // Unbalanced text stops the scan.
        assert_eq!(too_deep(b"]]]]", 1), None);
    }

    /// serde_json refuses a body exactly when the scan finds a value nested too deep, so
    /// every body it refuses for its depth is answered with a key.
    #[test]
    fn the_scan_agrees_with_serde_json_on_the_depth() {
        for depth in JSON_DEPTH - 3..=JSON_DEPTH + 3 {
            let body = nested(depth);
            let parsed = serde_json::from_str::<Value>(&body);
            assert_eq!(
                parsed.is_err(),
                too_deep(body.as_bytes(), JSON_DEPTH).is_some(),
                "{depth} deep: {parsed:?}"
            );
        }
    }
}
