//! The HTTP layer's one error type, rendered as RFC 9457 problem+json.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use morphspace_core::CoreError;
use serde::Serialize;

/// A problem+json body. `code` is stable and machine-readable; `field` names
/// the offending input where there is one.
#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq)]
pub struct Problem {
    #[serde(rename = "type")]
    pub kind: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    pub code: String,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub field: Option<String>,
}

/// An error answered to a client.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    #[error("{detail}")]
    Client {
        status: StatusCode,
        code: &'static str,
        detail: String,
        field: Option<String>,
        /// Seconds for a `Retry-After` header, when retrying later will help.
        retry_after: Option<u32>,
    },
    /// Something on our side; the cause is logged, not shown.
    #[error("internal error: {0}")]
    Internal(String),
    /// The database is unavailable (busy, read-only, full); retry later.
    #[error("storage unavailable: {0}")]
    Unavailable(String),
}

impl ApiError {
    /// A 4xx error with a code and detail.
    pub fn client(status: StatusCode, code: &'static str, detail: impl Into<String>) -> Self {
        ApiError::Client {
            status,
            code,
            detail: detail.into(),
            field: None,
            retry_after: None,
        }
    }

    /// The same error, answered with `Retry-After: secs`.
    pub fn retry_after(self, secs: u32) -> Self {
        match self {
            ApiError::Client {
                status,
                code,
                detail,
                field,
                ..
            } => ApiError::Client {
                status,
                code,
                detail,
                field,
                retry_after: Some(secs),
            },
            other => other,
        }
    }

    /// 422 naming a field.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        let field = field.into();
        let reason = reason.into();
        ApiError::Client {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            code: "invalid_field",
            detail: format!("{field}: {reason}"),
            field: Some(field),
            retry_after: None,
        }
    }

    /// 413 naming a field whose decoded size is beyond a configured bound.
    pub fn too_large(field: impl Into<String>, reason: impl Into<String>) -> Self {
        let field = field.into();
        let reason = reason.into();
        ApiError::Client {
            status: StatusCode::PAYLOAD_TOO_LARGE,
            code: "too_many_values",
            detail: format!("{field}: {reason}"),
            field: Some(field),
            retry_after: None,
        }
    }

    /// 404 for an unknown id.
    pub fn not_found(what: &str, id: &str) -> Self {
        ApiError::client(
            StatusCode::NOT_FOUND,
            "not_found",
            format!("no {what} with id `{id}`"),
        )
    }

    /// The problem body for this error.
    pub fn problem(&self) -> Problem {
        let (status, code, detail, field) = match self {
            ApiError::Client {
                status,
                code,
                detail,
                field,
                ..
            } => (*status, *code, detail.clone(), field.clone()),
            ApiError::Internal(_) => (
                StatusCode::INTERNAL_SERVER_ERROR,
                "internal",
                "an internal error occurred; it has been logged".to_string(),
                None,
            ),
            ApiError::Unavailable(_) => (
                StatusCode::SERVICE_UNAVAILABLE,
                "storage_unavailable",
                "the database is unavailable; retry later".to_string(),
                None,
            ),
        };
        Problem {
            kind: format!("urn:morphspace:problem:{code}"),
            title: status.canonical_reason().unwrap_or("Error").to_string(),
            status: status.as_u16(),
            detail,
            code: code.to_string(),
            field,
        }
    }
}

impl From<CoreError> for ApiError {
    fn from(e: CoreError) -> Self {
        match e {
            CoreError::Invalid { field, reason } => ApiError::invalid(field, reason),
            CoreError::NotApplicable { .. } => ApiError::Client {
                status: StatusCode::UNPROCESSABLE_ENTITY,
                code: "method_not_applicable",
                detail: e.to_string(),
                field: Some("method".into()),
                retry_after: None,
            },
            CoreError::Canceled => {
                ApiError::client(StatusCode::CONFLICT, "canceled", e.to_string())
            }
            CoreError::Morph { .. } => ApiError::client(
                StatusCode::UNPROCESSABLE_ENTITY,
                "morph_failed",
                e.to_string(),
            ),
            // Methods turn it into a result; reaching here is our bug.
            CoreError::BudgetExhausted => ApiError::Internal(e.to_string()),
        }
    }
}

impl From<sqlx::Error> for ApiError {
    fn from(e: sqlx::Error) -> Self {
        if is_unavailable(&e) {
            ApiError::Unavailable(e.to_string())
        } else {
            ApiError::Internal(format!("database: {e}"))
        }
    }
}

/// Busy, locked, read-only, full or closed: faults that clear by themselves.
pub fn is_unavailable(e: &sqlx::Error) -> bool {
    match e {
        sqlx::Error::PoolTimedOut | sqlx::Error::PoolClosed | sqlx::Error::Io(_) => true,
        sqlx::Error::Database(d) => {
            let m = d.message().to_ascii_lowercase();
            [
                "locked",
                "busy",
                "readonly",
                "read-only",
                "full",
                "disk i/o",
            ]
            .iter()
            .any(|k| m.contains(k))
        }
        _ => false,
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        match &self {
            ApiError::Internal(cause) => tracing::error!(%cause, "internal error"),
            ApiError::Unavailable(cause) => tracing::warn!(%cause, "storage unavailable"),
            ApiError::Client { .. } => {}
        }
        let retry = match &self {
            ApiError::Client { retry_after, .. } => *retry_after,
            ApiError::Unavailable(_) => Some(1),
            ApiError::Internal(_) => None,
        };
        let p = self.problem();
        let status = StatusCode::from_u16(p.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let mut resp = (status, serde_json::to_vec(&p).unwrap_or_default()).into_response();
        resp.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        if let Some(secs) = retry {
            resp.headers_mut()
                .insert(header::RETRY_AFTER, HeaderValue::from(secs));
        }
        resp
    }
}

/// 422 `non_finite_result` naming the input that led there, when a
/// computed object has a value that is not finite (or beyond the core's
/// value bound): a 200 with `null` or `NaN` in it would be a silent lie.
pub fn finite_result(values: &[f64], input: &str) -> ApiResult<()> {
    match values
        .iter()
        .position(|x| !x.is_finite() || x.abs() > morphspace_core::object::MAX_ABS_VALUE)
    {
        None => Ok(()),
        Some(i) => Err(ApiError::Client {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            code: "non_finite_result",
            detail: format!(
                "{input}: the result is not finite (value {i} is {}); use smaller weights or t",
                values[i]
            ),
            field: Some(input.to_string()),
            retry_after: None,
        }),
    }
}

/// Result alias of the HTTP layer.
pub type ApiResult<T> = Result<T, ApiError>;
