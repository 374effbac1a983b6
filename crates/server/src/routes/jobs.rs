//! Jobs: read, list, cancel.

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::Value;

use crate::auth::Tenant;
use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::jobs::view::JobView;
use crate::router::AppS;
use crate::routes::{only_params, page_to, paging};
use crate::state::AppState;
use crate::store::{JobFilter, JobRecord, JobStatus, Signal};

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

/// How long an event stream waits for a signal before it looks at the job
/// anyway (signals are hints; see `store::signals`).
const EVENT_FALLBACK: std::time::Duration = std::time::Duration::from_secs(1);

/// `GET /v1/jobs/{id}/events`: server-sent events. `progress` carries the
/// job each time its status or progress changes, without a batch's results
/// (`results` null: an 8 MB batch resent at every step drew 50 MB per
/// client); `end` carries the final job with every result, after which the
/// stream closes. A comment line every 15 s keeps proxies open.
/// The stream looks at the job when a signal says it changed, from whichever
/// replica runs it, so it keeps the cadence of the job's progress writes.
pub async fn events(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Sse<impl futures_util::Stream<Item = Result<Event, std::convert::Infallible>>>> {
    // Subscribed before the first read, so no change after it is missed.
    let signals = state.store.subscribe();
    let first = state
        .store
        .job_state(&id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("job", &id))?;
    // State: (the job to send next, if any; what was sent last; finished;
    // the signals).
    let init = (
        Some(first),
        None::<(JobStatus, Option<Value>)>,
        false,
        signals,
    );
    let stream = futures_util::stream::unfold(init, move |(pending, last, done, mut signals)| {
        let state = state.clone();
        let (id, tenant) = (id.clone(), tenant.clone());
        async move {
            if done {
                return None;
            }
            let mut pending = pending;
            loop {
                let row = match pending.take() {
                    Some(r) => r,
                    None => {
                        let _ = tokio::time::timeout(EVENT_FALLBACK, async {
                            while let Some(s) = signals.recv().await {
                                if s.touches_job(&id) {
                                    return;
                                }
                            }
                            // No sender left: the store is closing.
                            std::future::pending::<()>().await
                        })
                        .await;
                        match state.store.job_state(&id, &tenant.0).await {
                            Ok(Some(r)) => r,
                            // Gone or unreadable: end the stream.
                            _ => return None,
                        }
                    }
                };
                let key = (row.status, row.progress.clone());
                if row.status.is_finished() {
                    // The results, read once, for the end.
                    let row = match state.store.job(&id, &tenant.0).await {
                        Ok(Some(r)) => r,
                        _ => return None,
                    };
                    let ev = Event::default().event("end").data(view_text(&row));
                    return Some((Ok(ev), (None, Some(key), true, signals)));
                }
                if last.as_ref() != Some(&key) {
                    let ev = Event::default().event("progress").data(view_text(&row));
                    return Some((Ok(ev), (None, Some(key), false, signals)));
                }
            }
        }
    });
    Ok(Sse::new(stream).keep_alive(KeepAlive::new().interval(std::time::Duration::from_secs(15))))
}

/// `POST /v1/jobs/{id}/cancel`: 202 with the canceled job; 409 if it had
/// already finished.
pub async fn cancel(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Response> {
    tenant_job(&state, &tenant, &id).await?;
    let (row, changed) = state
        .store
        .cancel(&id, &tenant.0)
        .await?
        .ok_or_else(|| ApiError::not_found("job", &id))?;
    if !changed {
        return Err(ApiError::new(
            ErrorCode::JobFinished,
            format!(
                "job `{id}` has already finished with status `{}`",
                row.status.as_str()
            ),
        ));
    }
    state.store.publish(Signal::Canceled(id));
    Ok((StatusCode::ACCEPTED, Json(JobView::of(&row))).into_response())
}
