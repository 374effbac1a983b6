//! Jobs: read, list, cancel.

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde_json::{json, Value};

use crate::app::{AppS, AppState};
use crate::auth::Tenant;
use crate::error::{ApiError, ApiResult};
use crate::routes::{only_params, page, paging};
use crate::store::sqlite::JobFilter;
use crate::store::JobRow;

/// Job statuses, in the order a job moves through them.
pub const STATUSES: &[&str] = &["enqueued", "processing", "succeeded", "failed", "canceled"];

fn parse_json(s: &Option<String>) -> Value {
    s.as_deref()
        .and_then(|s| serde_json::from_str(s).ok())
        .unwrap_or(Value::Null)
}

/// The Job view of a stored row.
pub fn job_json(row: &JobRow) -> Value {
    json!({
        "id": row.id,
        "type": "analysis",
        "space_id": row.space_id,
        "status": row.status,
        "method": row.method,
        "progress": parse_json(&row.progress),
        "result": if row.status == "succeeded" { parse_json(&row.result) } else { Value::Null },
        "error": parse_json(&row.error),
        "attempts": row.attempts,
        "enqueued_at": row.enqueued_at,
        "started_at": row.started_at,
        "finished_at": row.finished_at,
    })
}

/// `GET /v1/jobs/{id}`.
pub async fn get(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Json<Value>> {
    Ok(Json(job_json(&tenant_job(&state, &tenant, &id).await?)))
}

/// A job of the tenant, or 404 (also for another tenant's job).
async fn tenant_job(state: &AppState, tenant: &Tenant, id: &str) -> ApiResult<JobRow> {
    state
        .store
        .job(id)
        .await?
        .filter(|r| r.tenant == tenant.0)
        .ok_or_else(|| ApiError::not_found("job", id))
}

/// `GET /v1/jobs?status=&space_id=&limit=&from=`.
pub async fn list(
    State(state): AppS,
    tenant: Tenant,
    Query(q): Query<HashMap<String, String>>,
) -> ApiResult<Json<Value>> {
    only_params(&q, &["status", "space_id", "limit", "from"])?;
    let cursors = state.cursors(&tenant);
    let (limit, from) = paging(&q, &cursors)?;
    if let Some(s) = q.get("status") {
        if !STATUSES.contains(&s.as_str()) {
            return Err(ApiError::invalid(
                "status",
                format!(
                    "unknown status `{s}`; expected one of {}",
                    STATUSES.join(", ")
                ),
            ));
        }
    }
    let filter = JobFilter {
        tenant: Some(tenant.0.clone()),
        status: q.get("status").cloned(),
        space_id: q.get("space_id").cloned(),
    };
    let (rows, total) = state.store.jobs(&filter, from, limit + 1).await?;
    let seqs: Vec<i64> = rows.iter().map(|r| r.seq).collect();
    Ok(Json(page(
        rows.iter().map(job_json).collect(),
        &seqs,
        total,
        limit,
        q.get("from"),
        &cursors,
    )))
}

/// How often the event stream looks at the job.
const EVENT_POLL: std::time::Duration = std::time::Duration::from_millis(200);

/// `GET /v1/jobs/{id}/events`: server-sent events. `progress` carries the
/// job each time its status or progress changes; `end` carries the final job,
/// after which the stream closes. A comment line every 15 s keeps proxies open.
pub async fn events(
    State(state): AppS,
    tenant: Tenant,
    Path(id): Path<String>,
) -> ApiResult<Sse<impl futures_util::Stream<Item = Result<Event, std::convert::Infallible>>>> {
    let first = tenant_job(&state, &tenant, &id).await?;
    // State: (the job to send next, if any; what was sent last; finished).
    let init = (Some(first), None::<(String, Option<String>)>, false);
    let stream = futures_util::stream::unfold(init, move |(pending, last, done)| {
        let state = state.clone();
        let id = id.clone();
        async move {
            if done {
                return None;
            }
            let mut pending = pending;
            loop {
                let row = match pending.take() {
                    Some(r) => r,
                    None => {
                        tokio::time::sleep(EVENT_POLL).await;
                        match state.store.job(&id).await {
                            Ok(Some(r)) => r,
                            // Gone or unreadable: end the stream.
                            _ => return None,
                        }
                    }
                };
                let key = (row.status.clone(), row.progress.clone());
                let finished = !matches!(row.status.as_str(), "enqueued" | "processing");
                if finished {
                    let ev = Event::default()
                        .event("end")
                        .data(job_json(&row).to_string());
                    return Some((Ok(ev), (None, Some(key), true)));
                }
                if last.as_ref() != Some(&key) {
                    let ev = Event::default()
                        .event("progress")
                        .data(job_json(&row).to_string());
                    return Some((Ok(ev), (None, Some(key), false)));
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
        .cancel(&id)
        .await?
        .ok_or_else(|| ApiError::not_found("job", &id))?;
    if !changed {
        return Err(ApiError::client(
            StatusCode::CONFLICT,
            "job_finished",
            format!(
                "job `{id}` has already finished with status `{}`",
                row.status
            ),
        ));
    }
    state.signal_cancel(&id);
    Ok((StatusCode::ACCEPTED, Json(job_json(&row))).into_response())
}
