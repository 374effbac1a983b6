//! Submissions on their way to the queue.

use std::sync::Arc;

use crate::running::group::Writer;
use crate::state::AppState;
use crate::store::{JobRecord, NewJob, StoreResult, INLINE_TARGET_MAX};

/// Most submissions in one statement. One group is in flight at a time, so
/// a replica has at most this many inserts racing, as many as its pool has
/// connections (see `store::sql::transaction::RACING`).
const INSERTS_MOST: usize = 16;

/// Enqueues `job` if its tenant has fewer than `--max-queue` jobs
/// unfinished (`None`: its queue is full), once committed. Jobs with small
/// targets go with the submissions that arrive meanwhile, in one commit
/// (see `group`); a big target goes alone, so as not to hold up the
/// group behind its megabytes.
pub async fn enqueue(state: &AppState, job: NewJob) -> StoreResult<Option<JobRecord>> {
    let limit = state.config.max_queue;
    if job.target.len() > INLINE_TARGET_MAX {
        return state.store.insert_job(job, limit).await;
    }
    let store = state.store.clone();
    let writer = move || Writer {
        most: INSERTS_MOST,
        write: Arc::new(move |jobs| {
            let store = store.clone();
            Box::pin(async move { store.insert_jobs(jobs, limit).await })
        }),
    };
    state.running.inserts.write(job, writer).await?
}
