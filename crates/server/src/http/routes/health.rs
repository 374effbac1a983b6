//! Liveness and the API description.

use axum::extract::State;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::json;

use crate::error::ApiResult;
use crate::state::AppS;

/// The committed spec, served byte for byte.
pub const OPENAPI_YAML: &str = include_str!("../../../../../openapi.yaml");

/// `GET /healthz`: liveness, the process serves (no I/O, so it stays cheap
/// for probes and serves as the trivial baseline of the HTTP benchmark).
pub async fn healthz() -> Json<serde_json::Value> {
    Json(json!({ "status": "ok" }))
}

/// `GET /readyz`: readiness, a write can take the database within a second
/// (a database that reads but cannot be written, because its write lock is
/// held or its disk is full, is not ready: every registration and job would
/// fail).
pub async fn readyz(State(state): AppS) -> ApiResult<Json<serde_json::Value>> {
    state
        .store
        .can_write(std::time::Duration::from_secs(1))
        .await?;
    Ok(Json(json!({ "status": "ok" })))
}

/// `GET /openapi.yaml`.
pub async fn openapi() -> impl IntoResponse {
    ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI_YAML)
}

/// `GET /metrics`: the counters, and the jobs of every tenant by status.
pub async fn metrics(State(state): AppS) -> ApiResult<Response> {
    let gauges = crate::metrics::Gauges {
        jobs: state.store.job_counts().await?,
        compute_running: state.compute.running(),
        derived_in_flight: state.derived.in_flight(),
    };
    let text = state.metrics.render(&gauges);
    Ok(([(header::CONTENT_TYPE, crate::metrics::CONTENT_TYPE)], text).into_response())
}
