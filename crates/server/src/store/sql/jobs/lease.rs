//! Claims and leases: the fair claim, a job's target, heartbeats and
//! progress fenced by attempt, retries and release.

use super::*;

crate::store::from_row! {
    struct Claimed {
        id: String,
        space_id: String,
        method: String,
        options: String,
        target: Vec<u8>,
        attempts: i64,
        tenant: String,
        seq: i64,
        batch_total: Option<i64>,
        batch_invalid: Option<String>,
    }
}

/// Claims (each backend's `CLAIM`) are fair across tenants: a tenant's
/// k-th waiting job ranks by the jobs it has running plus k, so one
/// tenant's queue of long jobs delays another's next job by at most one
/// job's length, not by the whole queue, and a batch takes the tenants in
/// turn. Within a tenant the order stays first in, first out.
///
/// A claimed job whose method, options or target do not read is a corrupt
/// row: it is failed with an internal error at once (running it with
/// defaults would answer a question nobody asked), and the claim looks on.
pub(in super::super) async fn claim(
    pool: &Pool,
    owner: &str,
    lease: f64,
    max: usize,
    short_only: bool,
) -> StoreResult<Vec<ClaimedJob>> {
    if max == 0 {
        return Ok(vec![]);
    }
    let sql = if short_only { CLAIM_SHORT } else { CLAIM };
    loop {
        let t = unix_now();
        let mut rows: Vec<Claimed> = sqlx::query_as(sql)
            .bind(t)
            .bind(now())
            .bind(owner)
            .bind(t + lease)
            .bind(max as i64)
            .fetch_all(pool)
            .await?;
        if rows.is_empty() {
            return Ok(vec![]);
        }
        // RETURNING keeps no order; every job of a batch starts at once,
        // so first in, first out is all the order left to keep.
        rows.sort_by_key(|c| c.seq);
        let mut claimed = Vec::with_capacity(rows.len());
        for c in rows {
            let spec = method(&c.id, &c.method).and_then(|method| {
                Ok(JobSpec {
                    method,
                    options: options_from_doc(&c.options)?,
                })
            });
            let batch = match (c.batch_total, c.batch_invalid.as_deref()) {
                (Some(total), invalid) => invalid
                    .map(serde_json::from_str)
                    .transpose()
                    .map_err(|_| corrupt(&c.id, "batch"))
                    .map(|invalid| {
                        Some(Batch {
                            total: total as usize,
                            invalid: invalid.unwrap_or_default(),
                        })
                    }),
                (None, _) => Ok(None),
            };
            // An empty target is one kept apart: no object has no values.
            // It is not read here, on the claimer's path: the worker takes
            // it from the submitter's hand-off or reads it (`target`).
            let target = if c.target.is_empty() {
                Ok(None)
            } else {
                from_blob(&c.target).map(Some)
            };
            match spec.and_then(|spec| Ok((spec, target?, batch?))) {
                Ok((spec, target, batch)) => claimed.push(ClaimedJob {
                    id: c.id,
                    space_id: c.space_id,
                    tenant: c.tenant,
                    spec,
                    target,
                    batch,
                    attempt: c.attempts,
                }),
                Err(e) => {
                    tracing::error!(job = %c.id, error = %e, "a stored job does not read; failing it");
                    finish(pool, &c.id, c.attempts, Outcome::unreadable()).await?;
                }
            }
        }
        if !claimed.is_empty() {
            return Ok(claimed);
        }
    }
}

/// A job's target kept apart from its row, if it still has one.
pub(in super::super) async fn target(pool: &Pool, id: &str) -> StoreResult<Option<Vec<f64>>> {
    let mut conn = pool.acquire().await?;
    let row = sqlx::query_as::<_, (Vec<u8>, String)>(
        "SELECT data, encoding FROM job_targets WHERE job_id = $1",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?;
    super::super::transaction::after_read(&mut conn, row.as_ref().map_or(0, |(d, _)| d.len()));
    drop(conn);
    row.map(|(data, encoding)| target_from_blob(&data, &encoding))
        .transpose()
}

/// Drops the targets kept apart of ended jobs: of job `id`, or of every
/// ended job. Only an ended job's: an attempt that lost its lease may not
/// take the target from under the attempt that took the job over.
pub(in super::super) async fn drop_targets(pool: &Pool, id: Option<&str>) -> StoreResult<u64> {
    let q = match id {
        Some(id) => sqlx::query(
            "DELETE FROM job_targets WHERE job_id = $1 AND job_id IN
                 (SELECT id FROM jobs WHERE id = $1 AND status IN ('succeeded', 'failed', 'canceled'))",
        )
        .bind(id.to_string()),
        None => sqlx::query(
            "DELETE FROM job_targets WHERE job_id IN
                 (SELECT id FROM jobs WHERE status IN ('succeeded', 'failed', 'canceled'))",
        ),
    };
    Ok(q.execute(pool).await?.rows_affected())
}

pub(in super::super) async fn heartbeat(
    pool: &Pool,
    id: &str,
    attempt: i64,
    lease: f64,
) -> StoreResult<bool> {
    let n = sqlx::query(
        "UPDATE jobs SET lease_expires = $1 WHERE id = $2 AND attempts = $3 AND status = 'processing'",
    )
    .bind(unix_now() + lease)
    .bind(id)
    .bind(attempt)
    .execute(pool)
    .await?
    .rows_affected();
    Ok(n == 1)
}

pub(in super::super) async fn set_progress(
    pool: &Pool,
    id: &str,
    attempt: i64,
    progress: &Value,
) -> StoreResult<()> {
    sqlx::query(
        "UPDATE jobs SET progress = $1 WHERE id = $2 AND attempts = $3 AND status = 'processing'",
    )
    .bind(progress.to_string())
    .bind(id)
    .bind(attempt)
    .execute(pool)
    .await?;
    Ok(())
}

pub(in super::super) async fn retry(
    pool: &Pool,
    id: &str,
    attempt: i64,
    backoff: f64,
    error: &Problem,
) -> StoreResult<bool> {
    let n = sqlx::query(
        "UPDATE jobs SET status = 'enqueued', not_before = $1, error = $2, lease_owner = NULL, lease_expires = NULL
         WHERE id = $3 AND attempts = $4 AND status = 'processing'",
    )
    .bind(unix_now() + backoff)
    .bind(problem_doc(error))
    .bind(id)
    .bind(attempt)
    .execute(pool)
    .await?
    .rows_affected();
    Ok(n == 1)
}

pub(in super::super) async fn release(pool: &Pool, owner: &str) -> StoreResult<u64> {
    Ok(sqlx::query(
        "UPDATE jobs SET status = 'enqueued', lease_owner = NULL, lease_expires = NULL
         WHERE status = 'processing' AND lease_owner = $1",
    )
    .bind(owner)
    .execute(pool)
    .await?
    .rows_affected())
}

pub(in super::super) async fn set_canceled_progress(
    pool: &Pool,
    id: &str,
    progress: &Value,
) -> StoreResult<()> {
    sqlx::query("UPDATE jobs SET progress = $1 WHERE id = $2 AND status = 'canceled'")
        .bind(progress.to_string())
        .bind(id)
        .execute(pool)
        .await?;
    Ok(())
}
