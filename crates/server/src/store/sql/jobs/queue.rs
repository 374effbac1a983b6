//! Submitting jobs: one or a group, under the queue bound, at most one per
//! idempotency key.

use super::super::ended::inserting_sql;
use super::*;

/// A job whose Idempotency-Key another job has is not inserted: the
/// insert returns no row, and [`keyed`] finds the job that has it.
pub(super) const ON_KEY: &str =
    "ON CONFLICT (idempotency_key) WHERE idempotency_key IS NOT NULL DO NOTHING";

/// The job that has the (tenant-scoped) Idempotency-Key `key`.
pub(in super::super) async fn keyed<'e, E>(executor: E, key: &str) -> StoreResult<Option<JobRecord>>
where
    E: sqlx::Executor<'e, Database = Db>,
{
    let row: Option<Row> = sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM jobs WHERE idempotency_key = $1"
    ))
    .bind(key)
    .fetch_optional(executor)
    .await?;
    row.map(JobRecord::try_from).transpose()
}

/// The insert of job `$1`, if the tenant has fewer than `$8` jobs
/// unfinished, with its count (`ended.rs`): on its own (`alone`), or in a
/// transaction.
pub(super) fn insert_below(alone: bool) -> &'static str {
    static SQL: [std::sync::OnceLock<String>; 2] = [const { std::sync::OnceLock::new() }; 2];
    SQL[usize::from(alone)].get_or_init(|| {
        let insert = format!(
            "INSERT INTO jobs (id, space_id, status, method, options, target, enqueued_at, tenant, batch_total, batch_invalid, webhook, idempotency_key)
         SELECT $1, $2, 'enqueued', $3, $4, $5, $6, $7, $9, $10, $11, $12
         WHERE {} < $8
         {ON_KEY}
         RETURNING {COLUMNS}",
            unfinished("$7")
        );
        inserting_sql(&insert, COLUMNS, "$1", alone)
    })
}

/// The insert of the jobs of `$1` (the backend's `NEW_JOBS`) whose tenants
/// have fewer than `$3` unfinished, with their counts, on its own.
fn insert_many_below() -> &'static str {
    static SQL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    SQL.get_or_init(|| {
        let insert = format!(
            "INSERT INTO jobs (id, space_id, status, method, options, target, enqueued_at, tenant, batch_total, batch_invalid, webhook, idempotency_key)
             SELECT v.id, v.space_id, 'enqueued', v.method, v.options, {UNHEX}, $2, v.tenant, v.batch_total, v.batch_invalid, v.webhook, v.idempotency_key
             FROM {NEW_JOBS}
             WHERE {} < $3
             {ON_KEY}
             RETURNING {COLUMNS}",
            unfinished("v.tenant")
        );
        inserting_sql(&insert, COLUMNS, &format!("SELECT v.id FROM {NEW_JOBS}"), true)
    })
}

/// A batch job's `batch_total` column, as both inserts write it.
pub(super) fn batch_total(job: &NewJob) -> Option<i64> {
    job.batch.as_ref().map(|b| b.total as i64)
}

/// A batch job's `batch_invalid` column (its entries' problems).
pub(super) fn batch_invalid(job: &NewJob) -> Option<String> {
    job.batch
        .as_ref()
        .map(|b| serde_json::to_string(&b.invalid).expect("problems serialise"))
}

/// Targets up to `INLINE_TARGET_MAX` values are inserted by a statement
/// kept in the connection's cache, parsed and planned once: planning every
/// insert was the largest part of PostgreSQL's work per job in the queue
/// benchmark. Larger ones are not, as for bases: a cached statement keeps
/// its last bindings, so every pooled connection would keep its last large
/// target.
pub(super) const CACHED_TARGET: usize = crate::store::INLINE_TARGET_MAX;

/// Whether `target` is kept in `job_targets`, apart from its job row
/// (see migrations/sqlite/0011): above `INLINE_TARGET_MAX` values.
pub(super) fn apart(target: &[f64]) -> bool {
    target.len() > CACHED_TARGET
}

/// Enqueues `job` if its tenant has fewer than `limit` jobs unfinished,
/// exactly, across replicas.
///
/// Far below the limit (by more than `RACING` inserts) one statement
/// does it: no set of racing inserts can reach the limit from there. Near
/// it, the count and the insert are one step under the tenant's lock
/// (`TENANT_LOCK`). Taking that lock always held one tenant's submissions
/// to one flush at a time: about 300 a second here.
pub(in super::super) async fn insert(
    pool: &Pool,
    job: NewJob,
    limit: i64,
) -> StoreResult<Option<JobRecord>> {
    let bind =
        |q: sqlx::query::QueryAs<'static, Db, Row, <Db as sqlx::Database>::Arguments<'static>>,
         job: &NewJob,
         below: i64| {
            q.bind(job.id.clone())
                .bind(job.space_id.clone())
                .bind(job.spec.method.as_str())
                .bind(options_to_doc(&job.spec.options))
                .bind(if apart(&job.target) {
                    vec![]
                } else {
                    to_blob(&job.target)
                })
                .bind(now())
                .bind(job.tenant.clone())
                .bind(below)
                .bind(batch_total(job))
                .bind(batch_invalid(job))
                .bind(job.webhook.clone())
                .bind(job.idempotency_key.clone())
                .persistent(job.target.len() <= CACHED_TARGET)
        };
    // A big target goes in its own table, in the job's transaction, in the
    // smallest exact form (encoded off the runtime: a pass over MBs).
    let stored = if apart(&job.target) {
        let target = job.target.clone();
        Some(
            tokio::task::spawn_blocking(move || target_blob(&target))
                .await
                .map_err(|e| StoreError::Internal(format!("encoding a target: {e}")))?,
        )
    } else {
        None
    };
    if limit > super::super::transaction::RACING && !apart(&job.target) {
        let fast = job.clone();
        let row = super::super::transaction::command(pool, move |conn| {
            let below = limit - super::super::transaction::RACING;
            Box::pin(async move {
                // Every row, so that a batch runs to its end (a fetch of
                // one row would stop it after its first statement's).
                let rows = bind(sqlx::query_as(insert_below(true)), &fast, below)
                    .fetch_all(&mut *conn)
                    .await?;
                Ok(rows.into_iter().next())
            })
        })
        .await?;
        if let Some(row) = row {
            return Ok(Some(row.try_into()?));
        }
    }
    let key = job.idempotency_key.clone();
    let row: Option<Row> = super::super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            if let Some(lock) = TENANT_LOCK {
                sqlx::query(lock)
                    .bind(&job.tenant)
                    .execute(&mut *tx)
                    .await?;
            }
            let row = bind(sqlx::query_as(insert_below(false)), &job, limit)
                .fetch_all(&mut *tx)
                .await?
                .into_iter()
                .next();
            if let (Some(_), Some((data, encoding))) = (&row, stored) {
                sqlx::query("INSERT INTO job_targets (job_id, data, encoding) VALUES ($1, $2, $3)")
                    .bind(&job.id)
                    .bind(data)
                    .bind(encoding)
                    .persistent(false)
                    .execute(&mut *tx)
                    .await?;
            }
            Ok(row)
        })
    })
    .await?;
    match (row, key) {
        (Some(row), _) => Ok(Some(row.try_into()?)),
        // Not inserted: the tenant's queue is full, or a job has this key
        // already (committed by an earlier attempt of the same request).
        (None, Some(key)) => keyed(pool, &key).await,
        (None, None) => Ok(None),
    }
}

/// Enqueues `jobs`, each exactly as [`insert`] would. Those with small
/// targets go in one statement while their tenants are more than `RACING`
/// below `limit` (each row counts its tenant's unfinished jobs, as the
/// single insert does); the others, and any row that statement refused,
/// go one by one. The statement's rows travel as one JSON array (the
/// backend's `NEW_JOBS`), targets in hexadecimal, so its text and plan are
/// the same for any number of jobs.
///
/// `Err` as a whole only when nothing was written; otherwise each job's
/// own answer.
///
/// A caller that sends at most as many jobs at a time as a pool holds
/// connections (`jobs::group`'s writer sends one group at a time) keeps
/// within the racing inserts `RACING` allows for.
pub(in super::super) async fn insert_many(
    pool: &Pool,
    jobs: Vec<NewJob>,
    limit: i64,
) -> StoreResult<Vec<StoreResult<Option<JobRecord>>>> {
    let racing = super::super::transaction::RACING;
    let (small, single): (Vec<_>, Vec<_>) = jobs
        .into_iter()
        .enumerate()
        .partition(|(_, j)| limit > racing && !apart(&j.target));
    let mut out: Vec<StoreResult<Option<JobRecord>>> =
        (0..small.len() + single.len()).map(|_| Ok(None)).collect();
    let mut rest = single;
    if !small.is_empty() {
        let rows: Vec<Value> = small
            .iter()
            .map(|(_, j)| {
                serde_json::json!({
                    "id": j.id,
                    "space_id": j.space_id,
                    "method": j.spec.method.as_str(),
                    "options": options_to_doc(&j.spec.options),
                    "target": hex(&blob_view(&j.target)),
                    "tenant": j.tenant,
                    "batch_total": batch_total(j),
                    "batch_invalid": batch_invalid(j),
                    "webhook": j.webhook,
                    "idempotency_key": j.idempotency_key,
                })
            })
            .collect();
        let rows = Value::Array(rows).to_string();
        let inserted: StoreResult<Vec<Row>> =
            super::super::transaction::command(pool, move |conn| {
                Box::pin(async move {
                    sqlx::query_as(insert_many_below())
                        .bind(rows)
                        .bind(now())
                        .bind(limit - racing)
                        .fetch_all(&mut *conn)
                        .await
                })
            })
            .await;
        match inserted {
            Ok(rows) => {
                let mut by_id: std::collections::HashMap<String, Row> =
                    rows.into_iter().map(|r| (r.id.clone(), r)).collect();
                for (k, job) in small {
                    match by_id.remove(&job.id) {
                        Some(row) => out[k] = row.try_into().map(Some),
                        None => rest.push((k, job)),
                    }
                }
            }
            Err(e @ StoreError::Unavailable { .. }) => return Err(e),
            // One bad row fails the statement: the rows go one by one, so
            // that it fails only its own submission.
            Err(_) => rest.extend(small),
        }
    }
    // Each its own answer: a fault in one must not report as failed the
    // jobs committed before it.
    for (k, job) in rest {
        out[k] = insert(pool, job, limit).await;
    }
    Ok(out)
}
