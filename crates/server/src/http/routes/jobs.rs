//! Jobs: read, list, cancel.

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::Json;

use crate::error::{ApiError, ApiResult};
use crate::http::auth::Tenant;
use crate::http::routes::{only_params, page_to, paging};
use crate::jobs::view::JobView;
use crate::service;
use crate::service::jobs::Change;
use crate::state::AppS;
use crate::state::AppState;
use crate::store::{JobFilter, JobRecord, JobStatus};

/// `GET /v1/jobs/{id}`.
pub async fn get(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Response> {
    let job = tenant_job(&state, &tenant, &id).await?;
    Ok(Json(JobView::of(&job)).into_response())
}

/// A job of the tenant, or 404 (also for another tenant's job).
async fn tenant_job(state: &AppState, tenant: &Tenant, id: &str) -> ApiResult<JobRecord> {
    state
        .store
        .job(id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("job", id))
}

/// `GET /v1/jobs?status=&space_id=&limit=&from=`.
pub async fn list(
    State(state): AppS,
    tenant: Tenant,
    Query(q): Query<HashMap<String, String>>,
) -> ApiResult<Response> {
    only_params(&q, &["status", "space_id", "limit", "from"])?;
    let cursors = state.cursors(&tenant);
    let (limit, from) = paging(&q, &cursors)?;
    let status = match q.get("status") {
        None => None,
        Some(s) => Some(JobStatus::parse(s).ok_or_else(|| {
            ApiError::invalid(
                "status",
                format!(
                    "unknown status `{s}`; expected one of {}",
                    JobStatus::NAMES.join(", ")
                ),
            )
        })?),
    };
    let filter = JobFilter {
        tenant: tenant.0.clone(),
        status,
        space_id: q.get("space_id").cloned(),
    };
    let jobs = state.store.jobs(&filter, from, limit).await?;
    Ok(Json(page_to(
        jobs.jobs.iter().map(JobView::of).collect(),
        jobs.next,
        jobs.total,
        limit,
        q.get("from"),
        &cursors,
    ))
    .into_response())
}

/// A job's view as the text of an event.
fn view_text(job: &JobRecord) -> String {
    serde_json::to_string(&JobView::of(job)).expect("a job view serialises")
}

/// `GET /v1/jobs/{id}/events`: server-sent events. `progress` carries the
/// job each time its status or progress changes, without a batch's results
/// (`results` null: an 8 MB batch resent at every step drew 50 MB per
/// client); `end` carries the final job with every result, after which the
/// stream closes. A comment line every 15 s keeps proxies open.
pub async fn events(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Sse<impl futures_util::Stream<Item = Result<Event, std::convert::Infallible>>>> {
    use futures_util::StreamExt;
    let changes = service::jobs::watch(state.clone(), tenant, id).await?;
    let events = changes.map(|change| {
        Ok(match change {
            Change::Progress(row) => Event::default().event("progress").data(view_text(&row)),
            Change::End(row) => Event::default().event("end").data(view_text(&row)),
        })
    });
    Ok(Sse::new(events).keep_alive(KeepAlive::new().interval(std::time::Duration::from_secs(15))))
}

/// `POST /v1/jobs/{id}/cancel`: 202 with the canceled job; 409 if it had
/// already finished.
pub async fn cancel(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Response> {
    tenant_job(&state, &tenant, &id).await?;
    let row = service::jobs::cancel(&state, &tenant, id).await?;
    Ok((StatusCode::ACCEPTED, Json(JobView::of(&row))).into_response())
}
