//! The JSON body extractor: problem+json rejections, parsing off the
//! runtime.

use axum::extract::rejection::JsonRejection;
use axum::extract::{FromRef, FromRequest, Request};
use axum::http::StatusCode;

use crate::compute::{ComputePool, Cost};
use crate::error::{ApiError, ErrorCode};

/// `Json<T>` whose rejections are problem+json: 400 malformed, 415 wrong
/// content type, 413 too large, 422 wrong shape (naming the path). The body
/// is read on the runtime but parsed in the compute pool: parsing 64 MiB of
/// JSON is hundreds of milliseconds of CPU that would stall every other
/// request on that runtime thread.
pub struct ApiJson<T>(pub T);

/// Bytes of working memory a JSON body of `len` bytes may take to parse.
/// Objects stream into flat `f64`s (`codec::wire`): at most 4 bytes of f64
/// per byte of text (`0,` is 2 bytes for 8), twice that while a vector
/// grows.
pub fn json_parse_bytes(len: usize) -> usize {
    len.saturating_mul(8)
}

impl<T, S> FromRequest<S> for ApiJson<T>
where
    T: serde::de::DeserializeOwned + Send + 'static,
    S: Send + Sync,
    ComputePool: FromRef<S>,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        if !is_json(req.headers()) {
            return Err(ApiError::new(
                ErrorCode::UnsupportedMediaType,
                "send the body as `Content-Type: application/json`",
            ));
        }
        let bytes = axum::body::Bytes::from_request(req, state)
            .await
            .map_err(|rej| {
                if rej.status() == StatusCode::PAYLOAD_TOO_LARGE {
                    ApiError::new(
                        ErrorCode::PayloadTooLarge,
                        "the body exceeds the configured size limit (see --max-body)",
                    )
                } else {
                    ApiError::new(ErrorCode::BadRequest, rej.body_text())
                }
            })?;
        let cost = Cost::new(bytes.len() * 8, json_parse_bytes(bytes.len()));
        let parsed = ComputePool::from_ref(state)
            .run(cost, move |_| {
                // axum's parse tracks the path to every value, to name where
                // a body went wrong, which took half of parsing a batch of
                // numbers; plain serde_json accepts exactly what it accepts
                // (the same deserializer, trailing characters refused), so
                // the path is tracked only to explain a failure.
                let parsed = match serde_json::from_slice::<T>(&bytes) {
                    Ok(v) => Ok(axum::Json(v)),
                    Err(_) => axum::Json::<T>::from_bytes(&bytes),
                };
                (parsed, crate::http::nul::field_with_nul(&bytes))
            })
            .await?;
        let (parsed, nul) = parsed;
        if let (Ok(_), Some(field)) = (&parsed, nul) {
            return Err(ApiError::invalid(
                field,
                "a NUL character is not accepted in any text",
            ));
        }
        match parsed {
            Ok(axum::Json(v)) => Ok(ApiJson(v)),
            Err(rej) => Err(match rej {
                JsonRejection::JsonDataError(e) => ApiError::new(
                    ErrorCode::InvalidBody,
                    e.body_text().replace(
                        "Failed to deserialize the JSON body into the target type: ",
                        "",
                    ),
                ),
                JsonRejection::JsonSyntaxError(e) => {
                    ApiError::new(ErrorCode::MalformedJson, e.body_text())
                }
                other => ApiError::new(ErrorCode::BadRequest, other.body_text()),
            }),
        }
    }
}

/// `application/json` or any `application/*+json`, as axum's `Json` accepts.
fn is_json(headers: &axum::http::HeaderMap) -> bool {
    let Some(ct) = headers
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let essence = ct
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"))
}
