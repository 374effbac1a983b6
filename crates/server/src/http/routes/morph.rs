//! `POST /v1/morph`: one two-object morph m(A, B, t) (`service::morph`).

use axum::extract::State;
use axum::response::{IntoResponse, Response};

use crate::error::ApiResult;
use crate::http::extract::ApiJson;
use crate::service;
use crate::service::morph::MorphBody;
use crate::state::AppS;

/// Handler.
pub async fn morph(State(state): AppS, ApiJson(body): ApiJson<MorphBody>) -> ApiResult<Response> {
    Ok(service::morph::morph(&state, body).await?.into_response())
}
