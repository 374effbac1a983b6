//! An encoded answer body and its media type.

use serde_json::Value;

use crate::error::{ApiError, ApiResult};

/// An encoded body with its media type: formats are encoded on the
/// computation's thread (PNG compression, glTF and large JSON cost as much as
/// the synthesis), and only handed to the runtime as bytes.
#[derive(Clone)]
pub struct Encoded {
    pub content_type: &'static str,
    pub bytes: Vec<u8>,
}

impl Encoded {
    /// `v` as `application/json`.
    pub fn json(v: &Value) -> ApiResult<Encoded> {
        Ok(Encoded {
            content_type: "application/json",
            bytes: serde_json::to_vec(v).map_err(|e| ApiError::Internal(e.to_string()))?,
        })
    }
}

impl axum::response::IntoResponse for Encoded {
    fn into_response(self) -> axum::response::Response {
        (
            [(axum::http::header::CONTENT_TYPE, self.content_type)],
            self.bytes,
        )
            .into_response()
    }
}
