//! The SQLite dialect of the shared SQL (`store/sql/`): the names
//! those files read from their backend, each with this backend's form.
//! Both backends' `dialect.rs` define the same names; a name missing from
//! one fails that backend's build where the shared file uses it.

use std::sync::{Arc, Mutex};

use sqlx::SqlitePool;

pub(super) type Db = sqlx::Sqlite;
/// Serialises a tenant's counted inserts: nothing to do, since SQLite
/// serialises every writer (`BEGIN IMMEDIATE`).
pub(super) const TENANT_LOCK: Option<&str> = None;
/// Begins a write transaction taking the write lock up front, so a writer waits for it at the start rather than failing at its first write.
pub(super) const BEGIN: &str = "BEGIN IMMEDIATE";
/// SQLite copies a blob out of its page cache, whose size is bounded by
/// `cache_size`: a connection keeps nothing of a big read, and closing it
/// would only drop that cache.
pub(super) const BULKY_READ: Option<usize> = None;

/// The turn of a write transaction on this database file: SQLite has one
/// writer at a time, and a writer that waits for the lock polls for it
/// (its busy handler sleeps up to 100 ms between tries), so a writer in a
/// loop of short transactions (a big space's parts of bases) retook the
/// lock before a waiting one looked again and held it off for seconds.
/// Taking turns in a fair queue in the process first gives every write its
/// turn after at most the ones queued before it. Both pools of a store
/// share it (they open one file).
pub(super) fn write_turn(pool: &SqlitePool) -> Option<Arc<tokio::sync::Mutex<()>>> {
    static TURNS: std::sync::LazyLock<
        Mutex<std::collections::HashMap<std::path::PathBuf, Arc<tokio::sync::Mutex<()>>>>,
    > = std::sync::LazyLock::new(Default::default);
    let file = pool.connect_options().get_filename().to_path_buf();
    let mut turns = TURNS.lock().expect("write turns");
    Some(turns.entry(file).or_default().clone())
}
pub(super) type Backend = super::SqliteStore;
/// An empty blob literal.
pub(super) const EMPTY_BLOB: &str = "X''";
/// The rows of attempts' ends, `v`, from `$1`, a JSON array of objects
/// (see `jobs::finish_many`).
pub(super) const ENDS: &str =
    "(SELECT json_extract(value, '$.id') AS id, json_extract(value, '$.tenant') AS tenant,
        json_extract(value, '$.attempt') AS attempt,
        json_extract(value, '$.status') AS status, json_extract(value, '$.progress') AS progress,
        json_extract(value, '$.result') AS result, json_extract(value, '$.error') AS error,
        json_extract(value, '$.payload') AS payload
    FROM json_each($1)) AS v";
/// How the writes that follow from ended or inserted jobs (`ended.rs`)
/// join the statement that ends or inserts them: SQLite's `RETURNING`
/// cannot feed another statement, so they are statements of one batch.
pub(super) const WRITES_AS_CTE: bool = false;
/// The row of `tenant_queue` a connection adds to: SQLite has one writer,
/// so one row per tenant.
pub(super) const SHARD: &str = "0";
/// Whether the JSON array of event names `{events}` holds `{event}`.
pub(super) const ASKED: &str =
    "EXISTS (SELECT 1 FROM json_each({events}) AS asked WHERE asked.value = {event})";
/// The text at key `{key}` of the JSON object `{doc}`.
pub(super) const JSON_TEXT: &str = "json_extract({doc}, '$.{key}')";
/// A new delivery's id: 16 random bytes from SQLite's generator.
pub(super) const NEW_ID: &str = "'msg_' || lower(hex(randomblob(16)))";
/// The rows of new jobs, `v`, from `$1`, a JSON array of objects (see
/// `jobs::insert_many`), and the bytes of a row's hexadecimal target.
pub(super) const NEW_JOBS: &str = "(SELECT json_extract(value, '$.id') AS id, json_extract(value, '$.space_id') AS space_id,
        json_extract(value, '$.method') AS method, json_extract(value, '$.options') AS options,
        json_extract(value, '$.target') AS target, json_extract(value, '$.tenant') AS tenant,
        json_extract(value, '$.batch_total') AS batch_total,
        json_extract(value, '$.batch_invalid') AS batch_invalid, json_extract(value, '$.webhook') AS webhook,
        json_extract(value, '$.idempotency_key') AS idempotency_key
    FROM json_each($1)) AS v";
pub(super) const UNHEX: &str = "unhex(v.target)";
/// The ends' test that a job is still processing. The unary `+` keeps
/// SQLite's planner from reading every processing job by the status
/// index and scanning the ends for each: with it, each end finds its job
/// by id.
pub(super) const PROCESSING: &str = "+jobs.status = 'processing'";
/// Takes the next job: the oldest of the tenant with the fewest jobs
/// running (an expired lease counts as free), leased to `$3` until `$4`.
/// SQLite serialises writers, so the one UPDATE is the claim.
///
/// Its cost does not grow with the backlog: ranking every waiting job
/// would, and a long burst would fall behind (docs/measurements.md). Only a
/// tenant's first `$5` waiting jobs can be among the `$5` taken (each later
/// one has `$5` of its own ranked before it), so each tenant's are read by
/// `jobs_unfinished`, found one tenant after another by that index (a skip
/// scan, as PostgreSQL's `CLAIM`), and only those and the expired leases
/// are ranked: the same picks as ranking every waiting job (checked
/// against it on random queues). `INDEXED BY`, because the planner otherwise reads every
/// enqueued job by the status index to find the least tenant; the
/// repeated `status IN` is what lets it use that partial index.
/// The claim, with a filter on its candidates (the waiting jobs `w`, and
/// the processing ones taken over): none for the workers' slots, or
/// `SHORT` for the reserved one.
macro_rules! claim_sql {
    ($waiting:literal, $taken:literal) => {
        concat!(
            "WITH RECURSIVE tenants(tenant) AS (
         SELECT (SELECT tenant FROM jobs INDEXED BY jobs_unfinished
                 WHERE status IN ('enqueued', 'processing') AND status = 'enqueued'
                 ORDER BY tenant LIMIT 1)
         UNION ALL
         SELECT (SELECT j.tenant FROM jobs j INDEXED BY jobs_unfinished
                 WHERE j.status IN ('enqueued', 'processing') AND j.status = 'enqueued' AND j.tenant > t.tenant
                 ORDER BY j.tenant LIMIT 1)
         FROM tenants t WHERE t.tenant IS NOT NULL),
     running AS (
         SELECT tenant, COUNT(*) AS n FROM jobs
         WHERE status = 'processing' AND lease_expires >= $1 GROUP BY tenant),
     waiting AS (
         SELECT seq, tenant, ROW_NUMBER() OVER (PARTITION BY tenant ORDER BY seq) AS k FROM (
             SELECT j.seq, j.tenant FROM tenants t JOIN jobs j ON j.seq IN (
                 SELECT w.seq FROM jobs w INDEXED BY jobs_unfinished
                 WHERE w.status IN ('enqueued', 'processing') AND w.status = 'enqueued'
                   AND w.tenant = t.tenant AND (w.not_before IS NULL OR w.not_before <= $1)",
            $waiting,
            "
                 ORDER BY w.seq LIMIT $5)
             WHERE t.tenant IS NOT NULL
             UNION ALL
             SELECT seq, tenant FROM jobs
             WHERE status = 'processing' AND (lease_expires IS NULL OR lease_expires < $1)",
            $taken,
            ")),
     next AS (
         SELECT waiting.seq FROM waiting LEFT JOIN running ON running.tenant = waiting.tenant
         ORDER BY COALESCE(running.n, 0) + waiting.k, waiting.seq LIMIT $5)
     UPDATE jobs SET status = 'processing', started_at = $2, attempts = attempts + 1,
         lease_owner = $3, lease_expires = $4
     WHERE seq IN (SELECT seq FROM next)
     RETURNING id, space_id, method, options, target, attempts, tenant, seq, batch_total, batch_invalid"
        )
    };
}
pub(super) const CLAIM: &str = claim_sql!("", "");
/// The reserved slot's claim: only jobs whose cost is bounded before they
/// start (single least-squares or projection analyses).
pub(super) const CLAIM_SHORT: &str = claim_sql!(
    " AND w.method IN ('least_squares', 'projection') AND w.batch_total IS NULL",
    " AND method IN ('least_squares', 'projection') AND batch_total IS NULL"
);
