//! `POST /v1/spaces/{id}/analyses`: enqueue an analysis job (202 + Location);
//! `POST /v1/spaces/{id}/analyze`: answer at once, for the methods whose cost
//! is bounded before they start.

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::json;

use crate::error::ApiResult;
use crate::http::auth::Tenant;
use crate::http::extract::ApiJson;
use crate::http::idempotency::{ReplayBody, ScopedKey};
use crate::jobs::view::job_json;
use crate::service;
use crate::service::analyses::{SubmitAnalysis, Submitted};
use crate::state::AppS;

/// Handler of `/analyze`: the result at once (200), no job and no row
/// (`service::analyses::analyze` says for which methods).
pub async fn analyze(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let body = service::analyses::analyze(&state, &tenant, &id, body).await?;
    Ok(([(header::CONTENT_TYPE, "application/json")], body).into_response())
}

/// Handler of `/analyses`: 202 with the job and its `Location`.
pub async fn submit(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    key: Option<axum::Extension<ScopedKey>>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let key = key.map(|k| k.0 .0);
    let Submitted { job: row, webhook } =
        service::analyses::submit(&state, tenant, id, key, body).await?;
    let mut view = job_json(&row);
    // The one-off endpoint's secret, shown in this answer only: an
    // idempotent replay of it keeps the endpoint without its secret.
    let mut replay = None;
    if let Some((url, secret)) = webhook {
        view["webhook"] = json!({"url": url});
        replay = Some(ReplayBody(view.to_string().into_bytes()));
        view["webhook"]["secret"] = json!(secret);
    }
    // The row's id: a job committed earlier under the same
    // Idempotency-Key is the answer, not the id made here.
    let mut response = (
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/jobs/{}", row.id))],
        Json(view),
    )
        .into_response();
    if let Some(r) = replay {
        response.extensions_mut().insert(r);
    }
    Ok(response)
}
