//! The HTTP layer's one error type, rendered as RFC 9457 problem+json with
//! a code from the one table ([`ErrorCode`]).

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use morphspace_core::CoreError;

pub use crate::problem::{core_code, ErrorCode, Problem};
use crate::store::StoreError;

/// An error answered to a client.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ApiError {
    /// A problem the client can act on (a 4xx, or a 503 to retry).
    #[error("{detail}")]
    Client {
        code: ErrorCode,
        detail: String,
        field: Option<String>,
        /// Seconds for a `Retry-After` header, when retrying later will help.
        retry_after: Option<u32>,
    },
    /// Something on our side; the cause is logged, not shown.
    #[error("internal error: {0}")]
    Internal(String),
    /// The database is unavailable (busy, read-only, full); retry later.
    #[error("storage unavailable: {cause}")]
    Unavailable { cause: String, retry_after: u32 },
}

impl ApiError {
    /// An error of `code` with a detail.
    pub fn new(code: ErrorCode, detail: impl Into<String>) -> Self {
        ApiError::Client {
            code,
            detail: detail.into(),
            field: None,
            retry_after: None,
        }
    }

    /// An error of `code` naming `field`, whose detail starts with it.
    pub fn of_field(code: ErrorCode, field: impl Into<String>, reason: impl Into<String>) -> Self {
        let field = field.into();
        ApiError::Client {
            code,
            detail: format!("{field}: {}", reason.into()),
            field: Some(field),
            retry_after: None,
        }
    }

    /// The same error, answered with `Retry-After: secs`.
    pub fn retry_after(mut self, secs: u32) -> Self {
        if let ApiError::Client { retry_after, .. } = &mut self {
            *retry_after = Some(secs);
        }
        self
    }

    /// 422 `invalid_field` naming a field.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ApiError::of_field(ErrorCode::InvalidField, field, reason)
    }

    /// 413 naming a field whose decoded size is beyond a configured bound.
    pub fn too_large(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ApiError::of_field(ErrorCode::TooManyValues, field, reason)
    }

    /// 404 for an unknown id.
    pub fn not_found(what: &str, id: &str) -> Self {
        ApiError::new(ErrorCode::NotFound, format!("no {what} with id `{id}`"))
    }

    /// The problem body for this error.
    pub fn problem(&self) -> Problem {
        match self {
            ApiError::Client {
                code,
                detail,
                field,
                ..
            } => Problem::new(*code, detail.clone(), field.clone()),
            ApiError::Internal(_) => Problem::new(
                ErrorCode::Internal,
                "an internal error occurred; it has been logged",
                None,
            ),
            ApiError::Unavailable { .. } => Problem::new(
                ErrorCode::StorageUnavailable,
                "the database is unavailable; retry later",
                None,
            ),
        }
    }
}

impl From<CoreError> for ApiError {
    fn from(e: CoreError) -> Self {
        match core_code(&e) {
            Some((code, field)) => ApiError::Client {
                code,
                detail: e.to_string(),
                field,
                retry_after: None,
            },
            None => ApiError::Internal(e.to_string()),
        }
    }
}

impl From<StoreError> for ApiError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::Unavailable { retry_after, cause } => {
                ApiError::Unavailable { cause, retry_after }
            }
            other => ApiError::Internal(other.to_string()),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let retry = match &self {
            ApiError::Internal(cause) => {
                tracing::error!(%cause, "internal error");
                None
            }
            ApiError::Unavailable { cause, retry_after } => {
                tracing::warn!(%cause, "storage unavailable");
                Some(*retry_after)
            }
            ApiError::Client { retry_after, .. } => *retry_after,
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
        Some(i) => Err(ApiError::of_field(
            ErrorCode::NonFiniteResult,
            input,
            format!(
                "the result is not finite (value {i} is {}); use smaller weights or t",
                values[i]
            ),
        )),
    }
}

/// Result alias of the HTTP layer.
pub type ApiResult<T> = Result<T, ApiError>;
