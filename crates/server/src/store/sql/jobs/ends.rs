//! A job's end: its outcome (one or a group, in one statement), and
//! cancellation.

use super::*;

/// Only the job's current attempt, still `processing`, can end it: a job
/// canceled meanwhile keeps its state and a stale attempt (whose lease
/// expired and was reclaimed) is refused.
pub(in super::super) async fn finish(
    pool: &Pool,
    id: &str,
    attempt: i64,
    outcome: Outcome,
) -> StoreResult<bool> {
    let end = End {
        id: id.to_string(),
        attempt,
        outcome,
    };
    Ok(finish_many(pool, std::slice::from_ref(&end)).await? == [true])
}

/// Ends `ends` in one statement, each fenced as by [`finish`]. The ends
/// travel as one JSON array (the backend's `ENDS` reads it as rows), so
/// the statement's text, and its prepared plan, is the same for any
/// number of them. Documents travel as JSON strings, stored byte for
/// byte as they were written.
///
/// Two ends of one job in one statement would both match its row and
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

/// The ids of the jobs that `ends`, of distinct jobs, ended.
pub(super) async fn update_ends(
    pool: &Pool,
    ends: &[End],
) -> StoreResult<std::collections::HashSet<String>> {
    if ends.is_empty() {
        return Ok(Default::default());
    }
    let rows: Vec<Value> = ends
        .iter()
        .map(|e| {
            let (status, progress, result, error) = match &e.outcome {
                Outcome::Succeeded { progress, result } => (
                    JobStatus::Succeeded,
                    Some(progress.to_string()),
                    Some(result.to_string()),
                    None,
                ),
                Outcome::Failed { progress, error } => (
                    JobStatus::Failed,
                    progress.as_ref().map(|p| p.to_string()),
                    None,
                    Some(problem_doc(error)),
                ),
            };
            serde_json::json!({
                "id": e.id,
                "attempt": e.attempt,
                "status": status.as_str(),
                "progress": progress,
                "result": result,
                "error": error,
            })
        })
        .collect();
    let ended: Vec<String> = sqlx::query_scalar(&format!(
        "UPDATE jobs SET status = v.status, progress = COALESCE(v.progress, jobs.progress),
             result = v.result, error = v.error, finished_at = $2,
             lease_owner = NULL, lease_expires = NULL, target = {EMPTY_BLOB}
         FROM {ENDS}
         WHERE jobs.id = v.id AND jobs.attempts = v.attempt AND {PROCESSING}
         RETURNING jobs.id",
    ))
    .bind(Value::Array(rows).to_string())
    .bind(now())
    .fetch_all(pool)
    .await?;
    Ok(ended.into_iter().collect())
}

pub(in super::super) async fn cancel(
    pool: &Pool,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<(JobRecord, bool)>> {
    let error = Problem::new(ErrorCode::Canceled, "the job was canceled on request", None);
    let changed: Option<Row> = sqlx::query_as(&format!(
        "UPDATE jobs SET status = 'canceled', finished_at = $1, target = {EMPTY_BLOB}, error = $2
         WHERE id = $3 AND tenant = $4 AND status IN ('enqueued', 'processing') RETURNING {COLUMNS}"
    ))
    .bind(now())
    .bind(problem_doc(&error))
    .bind(id)
    .bind(tenant)
    .fetch_optional(pool)
    .await?;
    match record(pool, changed).await? {
        Some(job) => Ok(Some((job, true))),
        None => Ok(get(pool, id, tenant).await?.map(|r| (r, false))),
    }
}
