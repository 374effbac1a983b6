//! The jobs aggregate: the queue, leases fenced by attempt, progress and
//! outcomes.

use morphspace_core::Method;
use serde_json::value::RawValue;
use serde_json::Value;
use sqlx::QueryBuilder;

use super::{Db, CLAIM, CLAIM_SHORT, EMPTY_BLOB, ENDS, NEW_JOBS, PROCESSING, TENANT_LOCK, UNHEX};

use crate::clock::{now, unix_now};
use crate::problem::{ErrorCode, Problem};
use crate::store::format::{
    blob_view, from_blob, hex, options_from_doc, options_to_doc, target_blob, target_from_blob,
    to_blob,
};
use crate::store::{
    Batch, Chunk, ClaimedJob, End, JobFilter, JobPage, JobRecord, JobSpec, JobStatus, NewJob,
    Outcome, StoreError, StoreResult,
};

/// The backend's pool (this file is compiled once per backend).
type Pool = sqlx::Pool<Db>;

const COLUMNS: &str = "seq, id, space_id, status, method, progress, result, error, attempts, enqueued_at, started_at, finished_at, tenant, batch_total";

crate::store::from_row! {
    struct Row {
        seq: i64,
        id: String,
        space_id: String,
        status: String,
        method: String,
        progress: Option<String>,
        result: Option<String>,
        error: Option<String>,
        attempts: i64,
        enqueued_at: String,
        started_at: Option<String>,
        finished_at: Option<String>,
        tenant: String,
        batch_total: Option<i64>,
    }
}

fn corrupt(id: &str, what: &str) -> StoreError {
    StoreError::Corrupt(format!("job {id}: a bad {what}"))
}

fn document<T: serde::de::DeserializeOwned>(
    id: &str,
    what: &str,
    s: Option<String>,
) -> StoreResult<Option<T>> {
    s.map(|s| serde_json::from_str(&s).map_err(|_| corrupt(id, what)))
        .transpose()
}

fn method(id: &str, name: &str) -> StoreResult<Method> {
    Method::parse(name)
        .filter(|m| *m != Method::Auto)
        .ok_or_else(|| corrupt(id, "method"))
}

impl TryFrom<Row> for JobRecord {
    type Error = StoreError;

    fn try_from(r: Row) -> StoreResult<JobRecord> {
        Ok(JobRecord {
            status: JobStatus::parse(&r.status).ok_or_else(|| corrupt(&r.id, "status"))?,
            method: method(&r.id, &r.method)?,
            progress: document(&r.id, "progress", r.progress)?,
            result: document(&r.id, "result", r.result)?,
            error: document(&r.id, "error", r.error)?,
            batch_total: r.batch_total,
            // A batch's chunks are read beside the row (see `records`).
            results: r.batch_total.map(|_| vec![]),
            seq: r.seq,
            space_id: r.space_id,
            tenant: r.tenant,
            attempts: r.attempts,
            enqueued_at: r.enqueued_at,
            started_at: r.started_at,
            finished_at: r.finished_at,
            id: r.id,
        })
    }
}

/// Stored results of more than this many bytes are checked off the async
/// runtime: 7 MB (a batch of 10 000) take 25-30 ms to check, which would
/// hold up every other request on that runtime thread.
const OFF_RUNTIME_RESULT_BYTES: usize = 1 << 20;

/// Each chunk's entries, by job, in the chunks' order. Each entry is kept
/// as its text, checked but not parsed into a tree.
fn entries_by_job(
    chunks: Vec<(String, String)>,
) -> StoreResult<std::collections::HashMap<String, Vec<Box<RawValue>>>> {
    let mut by_job: std::collections::HashMap<String, Vec<Box<RawValue>>> = Default::default();
    for (id, entries) in chunks {
        let entries: Vec<Box<RawValue>> =
            serde_json::from_str(&entries).map_err(|_| corrupt(&id, "chunk of results"))?;
        by_job.entry(id).or_default().extend(entries);
    }
    Ok(by_job)
}

/// The records of `rows`, with the results batch jobs have written so far.
async fn records(pool: &Pool, rows: Vec<Row>) -> StoreResult<Vec<JobRecord>> {
    let mut jobs: Vec<JobRecord> = rows
        .into_iter()
        .map(JobRecord::try_from)
        .collect::<StoreResult<_>>()?;
    let batches: Vec<&str> = jobs
        .iter()
        .filter(|j| j.batch_total.is_some())
        .map(|j| j.id.as_str())
        .collect();
    if batches.is_empty() {
        return Ok(jobs);
    }
    let mut q = QueryBuilder::<Db>::new("SELECT job_id, entries FROM job_chunks WHERE job_id IN (");
    let mut ids = q.separated(", ");
    for id in batches {
        ids.push_bind(id.to_string());
    }
    q.push(") ORDER BY job_id, start");
    let chunks: Vec<(String, String)> = q.build_query_as().fetch_all(pool).await?;
    let bytes: usize = chunks.iter().map(|(_, e)| e.len()).sum();
    let mut by_job = if bytes > OFF_RUNTIME_RESULT_BYTES {
        tokio::task::spawn_blocking(move || entries_by_job(chunks))
            .await
            .map_err(|e| StoreError::Internal(format!("reading results: {e}")))??
    } else {
        entries_by_job(chunks)?
    };
    for job in jobs.iter_mut().filter(|j| j.batch_total.is_some()) {
        job.results = Some(by_job.remove(&job.id).unwrap_or_default());
    }
    Ok(jobs)
}

/// The record of `row`, if any, with its results so far.
async fn record(pool: &Pool, row: Option<Row>) -> StoreResult<Option<JobRecord>> {
    Ok(match row {
        Some(row) => records(pool, vec![row]).await?.pop(),
        None => None,
    })
}

fn problem_doc(p: &Problem) -> String {
    serde_json::to_string(p).expect("a problem serialises")
}

/// The unfinished (enqueued or processing) jobs of the tenant `tenant`, an
/// SQL expression: the sum of the tenant's rows in `tenant_queue`, which
/// triggers keep on every change of a job's status or tenant (one row on
/// SQLite; one per writing connection on PostgreSQL, see
/// migrations/postgres/0009). Counting the jobs instead grew with the
/// backlog, per submission.
fn unfinished(tenant: &str) -> String {
    format!("(SELECT COALESCE(SUM(unfinished), 0) FROM tenant_queue WHERE tenant = {tenant})")
}

/// A job whose Idempotency-Key another job has is not inserted: the
/// insert returns no row, and [`keyed`] finds the job that has it.
const ON_KEY: &str = "ON CONFLICT (idempotency_key) WHERE idempotency_key IS NOT NULL DO NOTHING";

/// The job that has the (tenant-scoped) Idempotency-Key `key`.
pub(super) async fn keyed<'e, E>(executor: E, key: &str) -> StoreResult<Option<JobRecord>>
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

/// The insert, if the tenant has fewer than `$8` jobs unfinished.
fn insert_below() -> &'static str {
    static SQL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    SQL.get_or_init(|| {
        format!(
            "INSERT INTO jobs (id, space_id, status, method, options, target, enqueued_at, tenant, batch_total, batch_invalid, webhook, idempotency_key)
         SELECT $1, $2, 'enqueued', $3, $4, $5, $6, $7, $9, $10, $11, $12
         WHERE {} < $8
         {ON_KEY}
         RETURNING {COLUMNS}",
            unfinished("$7")
        )
    })
}

/// A batch job's `batch_total` column, as both inserts write it.
fn batch_total(job: &NewJob) -> Option<i64> {
    job.batch.as_ref().map(|b| b.total as i64)
}

/// A batch job's `batch_invalid` column (its entries' problems).
fn batch_invalid(job: &NewJob) -> Option<String> {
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
const CACHED_TARGET: usize = super::super::INLINE_TARGET_MAX;

/// Whether `target` is kept in `job_targets`, apart from its job row
/// (see migrations/sqlite/0011): above `INLINE_TARGET_MAX` values.
fn apart(target: &[f64]) -> bool {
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
pub(super) async fn insert(pool: &Pool, job: NewJob, limit: i64) -> StoreResult<Option<JobRecord>> {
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
    let sql = insert_below();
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
    if limit > super::transaction::RACING && !apart(&job.target) {
        if let Some(row) = bind(
            sqlx::query_as(sql),
            &job,
            limit - super::transaction::RACING,
        )
        .fetch_optional(pool)
        .await?
        {
            return Ok(Some(row.try_into()?));
        }
    }
    let key = job.idempotency_key.clone();
    let row: Option<Row> = super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            if let Some(lock) = TENANT_LOCK {
                sqlx::query(lock)
                    .bind(&job.tenant)
                    .execute(&mut *tx)
                    .await?;
            }
            let row = bind(sqlx::query_as(sql), &job, limit)
                .fetch_optional(&mut *tx)
                .await?;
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
pub(super) async fn insert_many(
    pool: &Pool,
    jobs: Vec<NewJob>,
    limit: i64,
) -> StoreResult<Vec<StoreResult<Option<JobRecord>>>> {
    let racing = super::transaction::RACING;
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
        let inserted: StoreResult<Vec<Row>> = sqlx::query_as(&format!(
            "INSERT INTO jobs (id, space_id, status, method, options, target, enqueued_at, tenant, batch_total, batch_invalid, webhook, idempotency_key)
             SELECT v.id, v.space_id, 'enqueued', v.method, v.options, {UNHEX}, $2, v.tenant, v.batch_total, v.batch_invalid, v.webhook, v.idempotency_key
             FROM {NEW_JOBS}
             WHERE {} < $3
             {ON_KEY}
             RETURNING {COLUMNS}",
            unfinished("v.tenant")
        ))
        .bind(Value::Array(rows).to_string())
        .bind(now())
        .bind(limit - racing)
        .fetch_all(pool)
        .await
        .map_err(StoreError::from);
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

/// The row of job `id` of `tenant`.
async fn row_of(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<Row>> {
    Ok(sqlx::query_as(&format!(
        "SELECT {COLUMNS} FROM jobs WHERE id = $1 AND tenant = $2"
    ))
    .bind(id)
    .bind(tenant)
    .fetch_optional(pool)
    .await?)
}

pub(super) async fn get(pool: &Pool, id: &str, tenant: &str) -> StoreResult<Option<JobRecord>> {
    let row = row_of(pool, id, tenant).await?;
    record(pool, row).await
}

pub(super) async fn get_state(
    pool: &Pool,
    id: &str,
    tenant: &str,
) -> StoreResult<Option<JobRecord>> {
    let mut job = row_of(pool, id, tenant)
        .await?
        .map(JobRecord::try_from)
        .transpose()?;
    if let Some(j) = &mut job {
        j.results = None;
    }
    Ok(job)
}

/// Bytes of batch results a page of jobs holds at most beyond its first
/// job. Without it one page of 1000 batch jobs of 10 000 entries each read
/// 7 GB of results, and held several times that as values; a page cut
/// short by it has fewer than `limit` jobs and says where the next begins.
pub const PAGE_RESULT_BYTES: i64 = 8 << 20;

/// Bytes of the results each of the batch jobs `ids` has written.
async fn result_bytes(
    pool: &Pool,
    ids: &[&str],
) -> StoreResult<std::collections::HashMap<String, i64>> {
    let mut q = QueryBuilder::<Db>::new(
        "SELECT job_id, CAST(SUM(LENGTH(entries)) AS BIGINT) FROM job_chunks WHERE job_id IN (",
    );
    let mut list = q.separated(", ");
    for id in ids {
        list.push_bind(id.to_string());
    }
    q.push(") GROUP BY job_id");
    Ok(q.build_query_as()
        .fetch_all(pool)
        .await?
        .into_iter()
        .collect())
}

pub(super) async fn page(
    pool: &Pool,
    filter: &JobFilter,
    from: i64,
    limit: i64,
) -> StoreResult<JobPage> {
    fn filtered<'a>(q: &mut QueryBuilder<'a, Db>, f: &'a JobFilter) {
        q.push(" AND tenant = ").push_bind(&f.tenant);
        if let Some(s) = f.status {
            q.push(" AND status = ").push_bind(s.as_str());
        }
        if let Some(s) = &f.space_id {
            q.push(" AND space_id = ").push_bind(s);
        }
    }
    let mut q = QueryBuilder::new(format!("SELECT {COLUMNS} FROM jobs WHERE seq >= "));
    q.push_bind(from);
    filtered(&mut q, filter);
    // One row more than the page: its seq is where the next page begins.
    q.push(" ORDER BY seq LIMIT ").push_bind(limit + 1);
    let mut rows: Vec<Row> = q.build_query_as().fetch_all(pool).await?;
    let mut next = rows.get(limit as usize).map(|r| r.seq);
    rows.truncate(limit as usize);
    let batches: Vec<&str> = rows
        .iter()
        .filter(|r| r.batch_total.is_some())
        .map(|r| r.id.as_str())
        .collect();
    if !batches.is_empty() {
        let sizes = result_bytes(pool, &batches).await?;
        let mut sum = 0;
        let over = rows.iter().enumerate().position(|(i, r)| {
            sum += sizes.get(&r.id).copied().unwrap_or(0);
            i > 0 && sum > PAGE_RESULT_BYTES
        });
        if let Some(k) = over {
            next = Some(rows[k].seq);
            rows.truncate(k);
        }
    }
    let mut c = QueryBuilder::new("SELECT COUNT(*) FROM jobs WHERE 1 = 1");
    filtered(&mut c, filter);
    let total: i64 = c.build_query_scalar().fetch_one(pool).await?;
    Ok(JobPage {
        jobs: records(pool, rows).await?,
        next,
        total,
    })
}

pub(super) async fn counts(pool: &Pool) -> StoreResult<Vec<(JobStatus, i64)>> {
    let rows: Vec<(String, i64)> =
        sqlx::query_as("SELECT status, COUNT(*) FROM jobs GROUP BY status")
            .fetch_all(pool)
            .await?;
    rows.into_iter()
        .map(|(s, n)| {
            JobStatus::parse(&s)
                .map(|s| (s, n))
                .ok_or_else(|| StoreError::Corrupt(format!("a job status `{s}`")))
        })
        .collect()
}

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
pub(super) async fn claim(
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
pub(super) async fn target(pool: &Pool, id: &str) -> StoreResult<Option<Vec<f64>>> {
    let mut conn = pool.acquire().await?;
    let row = sqlx::query_as::<_, (Vec<u8>, String)>(
        "SELECT data, encoding FROM job_targets WHERE job_id = $1",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?;
    super::transaction::after_read(&mut conn, row.as_ref().map_or(0, |(d, _)| d.len()));
    drop(conn);
    row.map(|(data, encoding)| target_from_blob(&data, &encoding))
        .transpose()
}

/// Drops the targets kept apart of ended jobs: of job `id`, or of every
/// ended job. Only an ended job's: an attempt that lost its lease may not
/// take the target from under the attempt that took the job over.
pub(super) async fn drop_targets(pool: &Pool, id: Option<&str>) -> StoreResult<u64> {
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

pub(super) async fn heartbeat(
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

pub(super) async fn set_progress(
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

pub(super) async fn retry(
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

pub(super) async fn release(pool: &Pool, owner: &str) -> StoreResult<u64> {
    Ok(sqlx::query(
        "UPDATE jobs SET status = 'enqueued', lease_owner = NULL, lease_expires = NULL
         WHERE status = 'processing' AND lease_owner = $1",
    )
    .bind(owner)
    .execute(pool)
    .await?
    .rows_affected())
}

pub(super) async fn set_canceled_progress(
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

/// Only the job's current attempt, still `processing`, can end it: a job
/// canceled meanwhile keeps its state and a stale attempt (whose lease
/// expired and was reclaimed) is refused.
pub(super) async fn finish(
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
pub(super) async fn finish_many(pool: &Pool, ends: &[End]) -> StoreResult<Vec<bool>> {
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
async fn update_ends(pool: &Pool, ends: &[End]) -> StoreResult<std::collections::HashSet<String>> {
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

pub(super) async fn cancel(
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

pub(super) async fn chunk_spans(pool: &Pool, id: &str) -> StoreResult<Vec<(usize, usize)>> {
    let rows: Vec<(i64, i64)> =
        sqlx::query_as("SELECT start, count FROM job_chunks WHERE job_id = $1 ORDER BY start")
            .bind(id)
            .fetch_all(pool)
            .await?;
    Ok(rows
        .into_iter()
        .map(|(s, n)| (s as usize, n as usize))
        .collect())
}

/// The progress and the chunk commit together, and only while the attempt
/// owns its job: a chunk of a stale attempt would otherwise land beside
/// the current attempt's.
pub(super) async fn write_chunk(
    pool: &Pool,
    id: &str,
    attempt: i64,
    chunk: &Chunk,
    progress: &Value,
) -> StoreResult<bool> {
    let (id, progress) = (id.to_string(), progress.to_string());
    let (start, count) = (chunk.start as i64, chunk.count as i64);
    let entries = chunk.entries.clone();
    super::transaction::write(pool, move |tx| {
        Box::pin(async move {
            let owned = sqlx::query(
                "UPDATE jobs SET progress = $1 WHERE id = $2 AND attempts = $3 AND status = 'processing'",
            )
            .bind(progress)
            .bind(&id)
            .bind(attempt)
            .execute(&mut *tx)
            .await?
            .rows_affected()
                == 1;
            if owned {
                sqlx::query(
                    "INSERT INTO job_chunks (job_id, start, count, entries) VALUES ($1, $2, $3, $4)
                     ON CONFLICT (job_id, start) DO UPDATE SET count = excluded.count, entries = excluded.entries",
                )
                .bind(&id)
                .bind(start)
                .bind(count)
                .bind(entries)
                .execute(&mut *tx)
                .await?;
            }
            Ok(owned)
        })
    })
    .await
}
