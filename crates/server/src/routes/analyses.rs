//! `POST /v1/spaces/{id}/analyses`: enqueue an analysis job (202 + Location).

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use morphspace_core::Method;
use serde::Deserialize;
use serde_json::Value;

use crate::app::{ApiJson, AppS};
use crate::codec::json::decode;
use crate::error::{ApiError, ApiResult};
use crate::routes::jobs::job_json;

/// Body of the submission.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubmitAnalysis {
    object: Value,
    method: Option<String>,
    options: Option<Value>,
}

/// Options each method accepts; the methods of this build take none, and an
/// unknown option is refused rather than silently ignored.
fn check_options(method: Method, options: &Option<Value>) -> ApiResult<String> {
    let Some(v) = options else {
        return Ok("{}".into());
    };
    let obj = v
        .as_object()
        .ok_or_else(|| ApiError::invalid("options", "expected an object"))?;
    if let Some(k) = obj.keys().next() {
        return Err(ApiError::invalid(
            format!("options.{k}"),
            format!("unknown option for method `{method}` (it takes none)"),
        ));
    }
    Ok(v.to_string())
}

/// Handler: validates the object against the space, resolves `auto`, stores
/// the job, wakes a worker.
pub async fn submit(
    State(state): AppS,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let loaded = state.space(&id).await?;
    let space = &loaded.space;
    let object = decode(space.shape().kind(), &body.object, "object")?;
    space
        .check_object(&object)
        .map_err(|e| ApiError::from(e.within("object")))?;
    let name = body.method.as_deref().unwrap_or("auto");
    let method = Method::parse(name).ok_or_else(|| {
        ApiError::invalid(
            "method",
            format!(
                "unknown method `{name}`; expected one of {}",
                Method::NAMES.join(", ")
            ),
        )
    })?;
    let method = space.resolve_method(method)?;
    let options = check_options(method, &body.options)?;
    let job_id = uuid::Uuid::new_v4().to_string();
    let row = state
        .store
        .insert_job(&job_id, &id, method.as_str(), &options, object.values())
        .await?;
    state.wake.notify_one();
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/jobs/{job_id}"))],
        Json(job_json(&row)),
    )
        .into_response())
}
