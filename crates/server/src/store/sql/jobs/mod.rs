//! The jobs aggregate: the queue, leases fenced by attempt, progress and
//! outcomes. This file holds the row and its reading; `queue` submits,
//! `page` reads, `lease` claims and keeps, `ends` finishes, `chunks` writes
//! a batch's chunks.

mod chunks;
mod ends;
mod lease;
mod page;
mod queue;

pub(super) use chunks::*;
pub(super) use ends::*;
pub(super) use lease::*;
pub(super) use page::*;
pub(super) use queue::*;

use morphspace_core::Method;
use serde_json::value::RawValue;
use serde_json::Value;
use sqlx::QueryBuilder;

use super::{Db, CLAIM, CLAIM_SHORT, NEW_JOBS, TENANT_LOCK, UNHEX};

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
/// every insert and every end adds to in its own command (`ended.rs`; one
/// row on SQLite, one per writing connection on PostgreSQL). Counting the
/// jobs instead grew with the backlog, per submission.
fn unfinished(tenant: &str) -> String {
    format!("(SELECT COALESCE(SUM(unfinished), 0) FROM tenant_queue WHERE tenant = {tenant})")
}
