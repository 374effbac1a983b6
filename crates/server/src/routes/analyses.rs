//! `POST /v1/spaces/{id}/analyses`: enqueue an analysis job (202 + Location).

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use morphspace_core::Method;
use serde::Deserialize;
use serde_json::Value;

use crate::auth::Tenant;
use crate::codec::json::decode;
use crate::codec::wire::ObjectJson;
use crate::compute::Cost;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::extract::ApiJson;
use crate::jobs::view::job_json;
use crate::router::AppS;
use crate::store::{JobSpec, NewJob, Signal};

/// Body of the submission.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubmitAnalysis {
    object: ObjectJson,
    method: Option<String>,
    options: Option<Value>,
}

/// Handler: validates the object against the space, resolves `auto`, stores
/// the job, wakes a worker.
pub async fn submit(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let loaded = state.tenant_space(&id, &tenant).await?;
    let space = &loaded.space;
    let max = state.config.max_object_values;
    let size = space.shape().len();
    let (kind, s, target) = (space.shape().kind(), space.clone(), body.object);
    let object = state
        .compute
        .run(Cost::new(size * 8, size * 16), move |_| -> ApiResult<_> {
            let object = decode(kind, target, "object", max)?;
            s.check_object(&object)
                .map_err(|e| ApiError::from(e.within("object")))?;
            Ok(object)
        })
        .await??;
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
    let mut options = crate::codec::options::parse(method, body.options.as_ref())?;
    // A server-wide cap on a job's time: one tenant's `max_seconds: 1e9`
    // would otherwise hold a worker for good. Asked beyond it is a 422; the
    // default is lowered to it.
    let cap = state.config.max_job_seconds;
    let asked = body.options.as_ref().and_then(|o| o.get("max_seconds"));
    if options.max_seconds > cap {
        if asked.is_some() {
            return Err(ApiError::invalid(
                "options.max_seconds",
                format!("at most {cap} s on this service (--max-job-seconds)"),
            ));
        }
        options.max_seconds = cap;
    }
    let job_id = uuid::Uuid::new_v4().to_string();
    let job = NewJob {
        id: job_id.clone(),
        space_id: id,
        tenant: tenant.0,
        spec: JobSpec { method, options },
        target: object.into_values(),
    };
    let full = || {
        ApiError::new(
            ErrorCode::QueueFull,
            format!(
                "{} jobs are waiting or running, the most this service accepts; retry later",
                state.config.max_queue
            ),
        )
        .retry_after(5)
    };
    let row = state
        .store
        .insert_job(job, state.config.max_queue)
        .await?
        .ok_or_else(full)?;
    state.store.publish(Signal::Enqueued);
    Ok((
        StatusCode::ACCEPTED,
        [(header::LOCATION, format!("/v1/jobs/{job_id}"))],
        Json(job_json(&row)),
    )
        .into_response())
}
