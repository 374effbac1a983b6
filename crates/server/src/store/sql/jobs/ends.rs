//! A job's end: its outcome (one or a group, in one statement), and
//! cancellation.

use super::super::ended::Ending;
use super::*;

/// Only the job's current attempt, still `processing`, can end it: a job
/// canceled meanwhile keeps its state and a stale attempt (whose lease
/// expired and was reclaimed) is refused. The job's tenant, space and
/// method, which its event tells, are read first.
pub(in super::super) async fn finish(
    pool: &Pool,
    id: &str,
    attempt: i64,
    outcome: Outcome,
) -> StoreResult<bool> {
    let job: Option<(String, String, String)> =
        sqlx::query_as("SELECT tenant, space_id, method FROM jobs WHERE id = $1")
            .bind(id)
            .fetch_optional(pool)
            .await?;
    let Some((tenant, space_id, method)) = job else {
        return Ok(false);
    };
    let end = End {
        id: id.to_string(),
        attempt,
        outcome,
        tenant,
        space_id,
        method,
    };
    Ok(finish_many(pool, std::slice::from_ref(&end)).await? == [true])
}

/// Ends `ends` in one command, each fenced as by [`finish`], with the
/// counts and the outbox they write (`ended.rs`). The ends travel as one
/// JSON array (the backend's `ENDS` reads it as rows), so the command's
/// text, and its prepared plan, is the same for any number of them.
/// Documents travel as JSON strings, stored byte for byte as they were
/// written.
///
/// Two ends of one job in one command would both match its row and
/// only one be applied; such a list (no worker sends one) is written one
/// end at a time, in order.
pub(in super::super) async fn finish_many(pool: &Pool, ends: &[End]) -> StoreResult<Vec<bool>> {
    let mut seen = std::collections::HashSet::new();
    if ends.iter().all(|e| seen.insert(e.id.as_str())) {
        let ended = update_ends(pool, ends).await?;
        return Ok(ends.iter().map(|e| ended.contains(&e.id)).collect());
    }
    let mut took = Vec::with_capacity(ends.len());
    for e in ends {
        took.push(!update_ends(pool, std::slice::from_ref(e)).await?.is_empty());
    }
    Ok(took)
}

/// An attempt's end as the row `ended.rs` writes, ended at `finished_at`.
fn ending(e: &End, finished_at: &str) -> Ending {
    let (status, documents) = match &e.outcome {
        Outcome::Succeeded { progress, result } => (
            JobStatus::Succeeded,
            (Some(progress.to_string()), Some(result.to_string()), None),
        ),
        Outcome::Failed { progress, error } => (
            JobStatus::Failed,
            (
                progress.as_ref().map(|p| p.to_string()),
                None,
                Some(problem_doc(error)),
            ),
        ),
    };
    Ending::new(
        &e.id,
        &e.tenant,
        &e.space_id,
        &e.method,
        Some(e.attempt),
        status.as_str(),
        finished_at,
        documents,
    )
}

/// The ids of the jobs that `ends`, of distinct jobs, ended.
pub(super) async fn update_ends(
    pool: &Pool,
    ends: &[End],
) -> StoreResult<std::collections::HashSet<String>> {
    if ends.is_empty() {
        return Ok(Default::default());
    }
    let finished_at = now();
    let rows: Vec<Ending> = ends.iter().map(|e| ending(e, &finished_at)).collect();
    Ok(end_jobs(pool, rows, finished_at)
        .await?
        .into_iter()
        .collect())
}

/// Ends `rows` at `finished_at` in one command of its own: the ids of the
/// jobs it ended.
async fn end_jobs(pool: &Pool, rows: Vec<Ending>, finished_at: String) -> StoreResult<Vec<String>> {
    super::super::transaction::command(pool, move |conn| {
        Box::pin(async move { super::super::ended::end(conn, &rows, finished_at, true).await })
    })
    .await
}

/// Cancels job `id` of `tenant` if it has not ended: the job, and whether
/// this call ended it. Its space and method, which its event tells, are
/// read first; a job that ends meanwhile keeps its own end.
pub(in super::super) async fn cancel(
    pool: &Pool,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<(JobRecord, bool)>> {
    let Some(job) = get(pool, id, tenant).await? else {
        return Ok(None);
    };
    if job.status.is_finished() {
        return Ok(Some((job, false)));
    }
    let finished_at = now();
    let error = Problem::new(ErrorCode::Canceled, "the job was canceled on request", None);
    let row = Ending::canceled(
        id,
        tenant,
        &job.space_id,
        job.method.as_str(),
        &finished_at,
        problem_doc(&error),
    );
    let ended = end_jobs(pool, vec![row], finished_at).await?;
    Ok(get(pool, id, tenant).await?.map(|r| (r, !ended.is_empty())))
}
