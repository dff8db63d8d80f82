//! The API's errors: a 4xx (or 5xx) status with `{"error": {"field": ..., "message": ...}}`.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use hydrostage::studies::StudyError;
use hydrostage::SimulationError;
use hydrostage_config::RocketFileError;
use serde::Serialize;

/// An answer that is an error: the status, the dotted field it is about (when it is about
/// one) and the rule, worded as the command line words it.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// 400 for a body that is not JSON, 413 for one too large, 422 for a value that breaks
    /// a rule, 503 when the server is busy, 500 for a bug.
    pub status: StatusCode,
    /// The dotted field, e.g. `stage.2.pressure` (rocket keys as in the rocket file, study
    /// keys as in the request: `points`, `variables.1.lower`); `None` when it is about the
    /// whole request.
    pub field: Option<String>,
    /// What is wrong and what is accepted.
    pub message: String,
}

#[derive(Serialize)]
struct Body<'a> {
    error: Inner<'a>,
}

#[derive(Serialize)]
struct Inner<'a> {
    field: Option<&'a str>,
    message: &'a str,
}

impl ApiError {
    /// A 422 about `field`.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// An error about no field in particular.
    pub fn whole(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            field: None,
            message: message.into(),
        }
    }

    /// The same error with `prefix.` in front of its field (a rocket inside a study body is
    /// still named by its own keys: only study fields get a prefix).
    #[must_use]
    pub fn within(mut self, prefix: &str) -> Self {
        self.field = Some(match self.field {
            Some(f) => format!("{prefix}.{f}"),
            None => prefix.to_owned(),
        });
        self
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = Body {
            error: Inner {
                field: self.field.as_deref(),
                message: &self.message,
            },
        };
        (self.status, axum::Json(body)).into_response()
    }
}

impl From<RocketFileError> for ApiError {
    /// The key and the message of the rocket file's error: what `hydrostage simulate`
    /// prints after `file: ` for the same rocket written as TOML.
    fn from(e: RocketFileError) -> Self {
        Self {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            field: e.key,
            message: e.message,
        }
    }
}

impl From<SimulationError> for ApiError {
    fn from(e: SimulationError) -> Self {
        match e {
            SimulationError::Invalid(v) => {
                let field = v.field.clone();
                Self::field(field, v.to_string())
            }
            SimulationError::StepLimit { .. } => Self::field("simulation.max_steps", e.to_string()),
            SimulationError::UnstableStep { .. } | SimulationError::CoarseStep { .. } => {
                Self::field("simulation.dt", e.to_string())
            }
            SimulationError::NonFinite { .. } | SimulationError::StepSizeUnderflow { .. } => {
                Self::whole(StatusCode::UNPROCESSABLE_ENTITY, e.to_string())
            }
        }
    }
}

impl From<StudyError> for ApiError {
    fn from(e: StudyError) -> Self {
        match e {
            StudyError::Invalid(v) => Self::field(v.field.clone(), v.to_string()),
            StudyError::Param(p) => Self::whole(StatusCode::UNPROCESSABLE_ENTITY, p.to_string()),
            other => Self::whole(StatusCode::UNPROCESSABLE_ENTITY, other.to_string()),
        }
    }
}
