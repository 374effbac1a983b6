//! Jobs as the service follows them: a job's changes as they happen (from
//! whichever replica runs it), and cancellation.

use std::sync::Arc;

use futures_util::Stream;
use serde_json::Value;

use crate::error::{ApiError, ApiResult, ErrorCode};
use crate::state::AppState;
use crate::store::{JobRecord, JobStatus, Signal};
use crate::tenant::Tenant;

/// How long a watch waits for a signal before it looks at the job anyway
/// (signals are hints; see `store::signals`).
const EVENT_FALLBACK: std::time::Duration = std::time::Duration::from_secs(1);

/// A change of a watched job.
pub enum Change {
    /// Its status or progress changed (the row without a batch's results).
    Progress(JobRecord),
    /// It finished: the final row with every result; nothing follows.
    End(JobRecord),
}

/// The changes of the tenant's job `id`, from its state now: one each time
/// its status or progress changes, and its end. The watch looks at the job
/// when a signal says it changed, so it keeps the cadence of the job's
/// progress writes; it ends where the job can no longer be read.
pub async fn watch(
    state: Arc<AppState>,
    tenant: Tenant,
    id: String,
) -> ApiResult<impl Stream<Item = Change>> {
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
    Ok(futures_util::stream::unfold(
        init,
        move |(pending, last, done, mut signals)| {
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
                        return Some((Change::End(row), (None, Some(key), true, signals)));
                    }
                    if last.as_ref() != Some(&key) {
                        return Some((Change::Progress(row), (None, Some(key), false, signals)));
                    }
                }
            }
        },
    ))
}

/// Cancels the tenant's job `id`: the canceled row, or 409 if it had
/// already finished.
pub async fn cancel(state: &AppState, tenant: &Tenant, id: String) -> ApiResult<JobRecord> {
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
    Ok(row)
}
