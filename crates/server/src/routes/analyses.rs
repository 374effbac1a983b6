//! `POST /v1/spaces/{id}/analyses`: enqueue an analysis job (202 + Location);
//! `POST /v1/spaces/{id}/analyze`: answer at once, for the methods whose cost
//! is bounded before they start.

use axum::extract::{Path, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Json;
use std::sync::Arc;

use morphspace_core::analysis::Options;
use morphspace_core::object::Object;
use morphspace_core::Method;
use serde::Deserialize;
use serde_json::Value;

use crate::auth::Tenant;
use crate::cache::LoadedSpace;
use crate::codec::json::decode;
use crate::codec::wire::ObjectJson;
use crate::compute::Cost;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::extract::ApiJson;
use crate::jobs::view::{job_json, result_json};
use crate::router::AppS;
use crate::state::AppState;
use crate::store::{JobSpec, NewJob, Signal};

/// Body of the submission.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubmitAnalysis {
    object: ObjectJson,
    method: Option<String>,
    options: Option<Value>,
}

/// A submission checked against its space: the object decoded, `auto`
/// resolved, the options parsed and capped.
struct Checked {
    loaded: Arc<LoadedSpace>,
    object: Object,
    method: Method,
    options: Options,
}

/// Validates the object against the space, resolves `auto` and reads the
/// options, as both routes do.
async fn check(
    state: &AppState,
    tenant: &Tenant,
    id: &str,
    body: SubmitAnalysis,
) -> ApiResult<Checked> {
    let loaded = state.tenant_space(id, tenant).await?;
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
    Ok(Checked {
        loaded,
        object,
        method,
        options,
    })
}

/// Handler of `/analyze`: the result at once (200), no job and no row.
///
/// Only for methods whose cost is known before they start: `least_squares`
/// and `projection` (one pass over the bases with the Gram matrix or M of
/// the space, both computed once per space), and `auto` where it resolves
/// to one of them. An iterative method may run for minutes and belongs in
/// the queue, where it is leased, retried and cancelable: a 422 `use_jobs`
/// says so. The computation runs in the compute pool (inline when tiny)
/// under every request limit, and stops if the client goes away.
pub async fn analyze(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let Checked {
        loaded,
        object,
        method,
        options,
    } = check(&state, &tenant, &id, body).await?;
    if method.is_iterative() {
        return Err(ApiError::of_field(
            ErrorCode::UseJobs,
            "method",
            format!(
                "`{}` is iterative, with no bound on its cost before it starts: submit it as a job, POST /v1/spaces/{id}/analyses",
                method.as_str()
            ),
        ));
    }
    let space = loaded.space.clone();
    let (n, d) = (space.base_count(), space.shape().len());
    // One pass over the bases, plus the n x n solve (and M's n morphs the
    // first time `projection` runs on the space).
    let cost = Cost::new(n * n * d + n * n * n, (n + 2) * d * 8);
    let analysis = state
        .compute
        .run(cost, move |control| {
            space.analyze(object.values(), method, &options, control)
        })
        .await??;
    Ok(Json(result_json(&analysis)).into_response())
}

/// Handler: validates the object against the space, resolves `auto`, stores
/// the job, wakes a worker.
pub async fn submit(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<SubmitAnalysis>,
) -> ApiResult<Response> {
    let Checked {
        object,
        method,
        options,
        ..
    } = check(&state, &tenant, &id, body).await?;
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
