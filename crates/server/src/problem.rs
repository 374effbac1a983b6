//! The one table of error codes and the RFC 9457 problem body they render
//! to. HTTP errors (`error::ApiError`) and the errors stored with failed or
//! canceled jobs both come from here, so a code has one status and one
//! title wherever it appears; a test checks the table against the `enum` of
//! `code` in openapi.yaml.

use morphspace_core::CoreError;
use serde::{Deserialize, Serialize};

macro_rules! codes {
    ($($variant:ident = ($code:literal, $status:literal, $title:literal),)*) => {
        /// Every stable error code the service answers, with its HTTP status.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ErrorCode {
            $($variant,)*
        }

        impl ErrorCode {
            /// Every code, in the table's order.
            pub const ALL: &'static [ErrorCode] = &[$(ErrorCode::$variant,)*];

            /// The stable machine-readable code.
            pub fn as_str(self) -> &'static str {
                match self {
                    $(ErrorCode::$variant => $code,)*
                }
            }

            /// The HTTP status this code is answered with.
            pub fn status(self) -> u16 {
                match self {
                    $(ErrorCode::$variant => $status,)*
                }
            }

            /// The problem type's short human summary (RFC 9457, 3.1.3):
            /// the same for every problem of the code.
            pub fn title(self) -> &'static str {
                match self {
                    $(ErrorCode::$variant => $title,)*
                }
            }
        }
    };
}

codes! {
    BadRequest = ("bad_request", 400, "Bad Request"),
    MalformedJson = ("malformed_json", 400, "Bad Request"),
    Unauthorized = ("unauthorized", 401, "Unauthorized"),
    SpaceQuotaExceeded = ("space_quota_exceeded", 403, "Forbidden"),
    WebhookQuotaExceeded = ("webhook_quota_exceeded", 403, "Forbidden"),
    NotFound = ("not_found", 404, "Not Found"),
    RouteNotFound = ("route_not_found", 404, "Not Found"),
    MethodNotAllowed = ("method_not_allowed", 405, "Method Not Allowed"),
    NotAcceptable = ("not_acceptable", 406, "Not Acceptable"),
    Canceled = ("canceled", 409, "Canceled"),
    SpaceDeleted = ("space_deleted", 409, "Canceled"),
    JobFinished = ("job_finished", 409, "Conflict"),
    RequestInProgress = ("request_in_progress", 409, "Conflict"),
    PayloadTooLarge = ("payload_too_large", 413, "Payload Too Large"),
    TooManyValues = ("too_many_values", 413, "Payload Too Large"),
    TooMuchMemory = ("too_much_memory", 413, "Payload Too Large"),
    UnsupportedMediaType = ("unsupported_media_type", 415, "Unsupported Media Type"),
    InvalidBody = ("invalid_body", 422, "Unprocessable Entity"),
    InvalidField = ("invalid_field", 422, "Unprocessable Entity"),
    IdempotencyKeyReused = ("idempotency_key_reused", 422, "Unprocessable Entity"),
    MethodNotApplicable = ("method_not_applicable", 422, "Unprocessable Entity"),
    MorphFailed = ("morph_failed", 422, "Unprocessable Entity"),
    NonFiniteResult = ("non_finite_result", 422, "Unprocessable Entity"),
    UseJobs = ("use_jobs", 422, "Unprocessable Entity"),
    ComputationTooLong = ("computation_too_long", 422, "Unprocessable Entity"),
    RateLimited = ("rate_limited", 429, "Too Many Requests"),
    QueueFull = ("queue_full", 429, "Too Many Requests"),
    Internal = ("internal", 500, "Internal Server Error"),
    StorageUnavailable = ("storage_unavailable", 503, "Service Unavailable"),
    RequestTimeout = ("request_timeout", 503, "Service Unavailable"),
    ComputeBusy = ("compute_busy", 503, "Service Unavailable"),
}

impl ErrorCode {
    /// The code for a stable string, if it is one of the table's.
    pub fn parse(s: &str) -> Option<ErrorCode> {
        ErrorCode::ALL.iter().copied().find(|c| c.as_str() == s)
    }
}

/// A problem+json body. `code` is stable and machine-readable; `field` names
/// the offending input where there is one.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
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

impl Problem {
    /// The problem of `code` with `detail`, naming `field` if given.
    pub fn new(code: ErrorCode, detail: impl Into<String>, field: Option<String>) -> Problem {
        Problem {
            kind: format!("urn:morphspace:problem:{}", code.as_str()),
            title: code.title().to_string(),
            status: code.status(),
            detail: detail.into(),
            code: code.as_str().to_string(),
            field,
        }
    }
}

/// The code and the field a core error is answered with; `None` for an
/// error that never reaches a client (our bug).
pub fn core_code(e: &CoreError) -> Option<(ErrorCode, Option<String>)> {
    match e {
        CoreError::Invalid { field, .. } => Some((ErrorCode::InvalidField, Some(field.clone()))),
        CoreError::NotApplicable { .. } => {
            Some((ErrorCode::MethodNotApplicable, Some("method".into())))
        }
        CoreError::Canceled => Some((ErrorCode::Canceled, None)),
        CoreError::Morph { .. } => Some((ErrorCode::MorphFailed, None)),
        // Methods turn it into a result; reaching here is our bug.
        CoreError::BudgetExhausted => None,
    }
}

/// The problem a job that failed with `e` keeps.
pub fn core_problem(e: &CoreError) -> Problem {
    match core_code(e) {
        Some((code, field)) => Problem::new(code, e.to_string(), field),
        None => Problem::new(
            ErrorCode::Internal,
            "an internal error occurred; it has been logged",
            None,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_parse_back() {
        let mut seen = std::collections::HashSet::new();
        for &c in ErrorCode::ALL {
            assert!(seen.insert(c.as_str()), "{} twice", c.as_str());
            assert_eq!(ErrorCode::parse(c.as_str()), Some(c));
            assert!((400..600).contains(&c.status()));
        }
        assert_eq!(ErrorCode::parse("nope"), None);
    }
}
