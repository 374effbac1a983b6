//! The SQLite backend through sqlx: WAL, a busy timeout, migrations at
//! start. Split by aggregate: `spaces`, `jobs` and `idempotency` each own
//! their SQL (`store/sql/`); this file holds the connection and the write transaction
//! (`store/errors.rs` maps SQLite's result codes).

use std::str::FromStr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::SqlitePool;
use tokio::task::JoinHandle;

use super::signals::Hub;
use super::{Signal, StoreError, StoreResult};

#[path = "../sql/ended.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod ended;
// The aggregates' SQL is written once (`store/sql/`, with `$n` parameters,
// which both SQLite and PostgreSQL take) and compiled for each backend with
// that backend's `Db`, `Backend`, `EMPTY_BLOB`, `CLAIM`, `ENDS`,
// `PROCESSING`, `NEW_JOBS`, `UNHEX`, `QUEUE_ADD`, `BEGIN`, `TENANT_LOCK` and
// `BULKY_READ`.
#[path = "../sql/idempotency.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod idempotency;
#[path = "../sql/jobs/mod.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod jobs;
#[path = "../sql/spaces.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod spaces;
#[path = "../sql/store.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod store;
#[path = "../sql/transaction.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod transaction;
#[path = "../sql/webhooks.rs"]
#[allow(clippy::duplicate_mod)] // once per backend, on purpose
mod webhooks;

type Db = sqlx::Sqlite;
/// Serialises a tenant's counted inserts: nothing to do, since SQLite
/// serialises every writer (`BEGIN IMMEDIATE`).
const TENANT_LOCK: Option<&str> = None;
/// Begins a write transaction taking the write lock up front, so a writer waits for it at the start rather than failing at its first write.
const BEGIN: &str = "BEGIN IMMEDIATE";
/// SQLite copies a blob out of its page cache, whose size is bounded by
/// `cache_size`: a connection keeps nothing of a big read, and closing it
/// would only drop that cache.
const BULKY_READ: Option<usize> = None;

/// The turn of a write transaction on this database file: SQLite has one
/// writer at a time, and a writer that waits for the lock polls for it
/// (its busy handler sleeps up to 100 ms between tries), so a writer in a
/// loop of short transactions (a big space's parts of bases) retook the
/// lock before a waiting one looked again and held it off for seconds.
/// Taking turns in a fair queue in the process first gives every write its
/// turn after at most the ones queued before it. Both pools of a store
/// share it (they open one file).
fn write_turn(pool: &SqlitePool) -> Option<Arc<tokio::sync::Mutex<()>>> {
    static TURNS: std::sync::LazyLock<
        Mutex<std::collections::HashMap<std::path::PathBuf, Arc<tokio::sync::Mutex<()>>>>,
    > = std::sync::LazyLock::new(Default::default);
    let file = pool.connect_options().get_filename().to_path_buf();
    let mut turns = TURNS.lock().expect("write turns");
    Some(turns.entry(file).or_default().clone())
}
type Backend = SqliteStore;
/// An empty blob literal.
const EMPTY_BLOB: &str = "X''";
/// The rows of attempts' ends, `v`, from `$1`, a JSON array of objects
/// (see `jobs::finish_many`).
const ENDS: &str =
    "(SELECT json_extract(value, '$.id') AS id, json_extract(value, '$.attempt') AS attempt,
        json_extract(value, '$.status') AS status, json_extract(value, '$.progress') AS progress,
        json_extract(value, '$.result') AS result, json_extract(value, '$.error') AS error
    FROM json_each($1)) AS v";
/// The rows of new jobs, `v`, from `$1`, a JSON array of objects (see
/// `jobs::insert_many`), and the bytes of a row's hexadecimal target.
const NEW_JOBS: &str = "(SELECT json_extract(value, '$.id') AS id, json_extract(value, '$.space_id') AS space_id,
        json_extract(value, '$.method') AS method, json_extract(value, '$.options') AS options,
        json_extract(value, '$.target') AS target, json_extract(value, '$.tenant') AS tenant,
        json_extract(value, '$.batch_total') AS batch_total,
        json_extract(value, '$.batch_invalid') AS batch_invalid, json_extract(value, '$.webhook') AS webhook,
        json_extract(value, '$.idempotency_key') AS idempotency_key
    FROM json_each($1)) AS v";
const UNHEX: &str = "unhex(v.target)";
/// Adds to tenants' counts of unfinished jobs: `$1` a JSON array of
/// `{"t": tenant, "d": delta}`, one per tenant.
const QUEUE_ADD: &str = "INSERT INTO tenant_queue (tenant, shard, unfinished)
     SELECT json_extract(value, '$.t'), 0, json_extract(value, '$.d') FROM json_each($1) WHERE true
     ON CONFLICT (tenant, shard) DO UPDATE SET unfinished = unfinished + excluded.unfinished";
/// The ends' test that a job is still processing. The unary `+` keeps
/// SQLite's planner from reading every processing job by the status
/// index and scanning the ends for each: with it, each end finds its job
/// by id.
const PROCESSING: &str = "+jobs.status = 'processing'";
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
const CLAIM: &str = claim_sql!("", "");
/// The reserved slot's claim: only jobs whose cost is bounded before they
/// start (single least-squares or projection analyses).
const CLAIM_SHORT: &str = claim_sql!(
    " AND w.method IN ('least_squares', 'projection') AND w.batch_total IS NULL",
    " AND method IN ('least_squares', 'projection') AND batch_total IS NULL"
);

/// The log filter that keeps the driver's per-statement logs out of the
/// service's default `info` level (slow-statement warnings stay).
pub const QUIET_LOGS: &str = "sqlx=warn";

/// Durability of commits (`PRAGMA synchronous`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    /// Every commit is on disk before it returns (the default: a 202
    /// promises the job is stored).
    Full,
    /// WAL's NORMAL: the last commits may be lost on power loss.
    Normal,
}

/// How often the log is checkpointed into the database file, by a task of
/// its own (`checkpoints`).
const CHECKPOINT_EVERY: Duration = Duration::from_millis(200);
/// Longest a checkpoint waits for analyses to stop computing: the log
/// grows by at most this much writing meanwhile.
const CHECKPOINT_DEFER_MAX: Duration = Duration::from_secs(2);

/// The SQLite store.
#[derive(Debug, Clone)]
pub struct SqliteStore {
    /// The checkpointer, stopped at `close`.
    checkpointer: Arc<Mutex<Option<JoinHandle<()>>>>,
    pool: SqlitePool,
    /// For the writes a crash may lose without harm: claims, heartbeats
    /// and progress. A lost claim leaves its job enqueued, and the attempt
    /// it began can write no result (writes are fenced by attempt); and
    /// since the log is written in order, a durable commit after it (the
    /// job's result) makes it durable too. So these do not wait for the
    /// disk, which halves the flushes a job costs its worker.
    /// (`synchronous = NORMAL`: in WAL mode only a power loss can lose
    /// them.)
    relaxed: SqlitePool,
    /// One process owns the file, so a signal goes straight to it.
    signals: Hub,
    /// Analyses computing in this process (`Store::computing`).
    computing: Arc<AtomicUsize>,
}

async fn close(store: &SqliteStore) {
    let checkpointer = store.checkpointer.lock().expect("checkpointer lock").take();
    if let Some(task) = checkpointer {
        task.abort();
        let _ = task.await;
    }
    super::close_pool(&store.relaxed).await;
    super::close_pool(&store.pool).await
}

fn computing(store: &SqliteStore, started: bool) {
    if started {
        store.computing.fetch_add(1, Ordering::Relaxed);
    } else {
        store.computing.fetch_sub(1, Ordering::Relaxed);
    }
}

/// One process: the signal is delivered here and now.
fn publish(store: &SqliteStore, signal: Signal) {
    store.signals.deliver(signal);
}

/// Checkpoints the log every `CHECKPOINT_EVERY`, passively, as SQLite's
/// automatic checkpoints do: what readers still use stays in the log, and
/// the log starts over once all of it is in the file. A failed checkpoint
/// (a full disk) is tried again at the next tick.
///
/// A tick while analyses compute is skipped, up to `CHECKPOINT_DEFER_MAX`:
/// the checkpoint after a big target's submission copies its megabytes into
/// the file, and done during the job that reads the target it took a core
/// and memory bandwidth from the job's pass (a millisecond of a 6 ms job
/// on two cores). Deferred, the same copy runs when the workers rest.
async fn checkpoints(pool: SqlitePool, computing: Arc<AtomicUsize>) {
    let mut every = tokio::time::interval(CHECKPOINT_EVERY);
    every.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    let mut last = Instant::now();
    loop {
        every.tick().await;
        if computing.load(Ordering::Relaxed) > 0 && last.elapsed() < CHECKPOINT_DEFER_MAX {
            continue;
        }
        last = Instant::now();
        if let Err(e) = sqlx::query("PRAGMA wal_checkpoint(PASSIVE)")
            .execute(&pool)
            .await
        {
            tracing::debug!(error = %e, "a checkpoint failed; trying again");
        }
    }
}

impl SqliteStore {
    /// Opens (creating if missing) the database with `synchronous = FULL`
    /// and a 10 s busy timeout, and runs the migrations.
    pub async fn open(url: &str) -> StoreResult<SqliteStore> {
        SqliteStore::open_with(url, Durability::Full, Duration::from_secs(10)).await
    }

    /// Opens the database with the given durability and busy timeout. A
    /// write that waits longer than `busy` for the lock fails as
    /// unavailable (503).
    pub async fn open_with(
        url: &str,
        durability: Durability,
        busy: Duration,
    ) -> StoreResult<SqliteStore> {
        let opts = SqliteConnectOptions::from_str(url)?
            .create_if_missing(true)
            .journal_mode(SqliteJournalMode::Wal)
            .synchronous(match durability {
                Durability::Full => SqliteSynchronous::Full,
                Durability::Normal => SqliteSynchronous::Normal,
            })
            .busy_timeout(busy)
            .foreign_keys(true)
            // No commit checkpoints (`checkpoints` does): SQLite's default
            // makes the commit that grows the log past 1000 pages copy the
            // log into the file and flush it before it returns, so a small
            // write after a big one would wait for writes it did not make.
            .pragma("wal_autocheckpoint", "0")
            // Temporary b-trees (the claim's window and IN lists, sorts,
            // an update of several rows) in memory, not in a temporary
            // file opened and deleted per statement (docs/measurements.md):
            // they hold a few rows, as the service's statements are bounded
            // by their LIMITs and pages.
            .pragma("temp_store", "memory");
        let pool = super::ping_when_idle(SqlitePoolOptions::new())
            .max_connections(8)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts.clone())
            .await?;
        super::migrations::Embedded(super::migrations::SQLITE)
            .migrator()
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?
            .run(&pool)
            .await
            .map_err(|e| StoreError::Internal(format!("migrations: {e}")))?;
        let relaxed = super::ping_when_idle(SqlitePoolOptions::new())
            .max_connections(4)
            .acquire_timeout(Duration::from_secs(15))
            .connect_with(opts.synchronous(SqliteSynchronous::Normal))
            .await?;
        let computing = Arc::new(AtomicUsize::new(0));
        let checkpointer = tokio::spawn(checkpoints(relaxed.clone(), computing.clone()));
        Ok(SqliteStore {
            checkpointer: Arc::new(Mutex::new(Some(checkpointer))),
            pool,
            relaxed,
            signals: Hub::default(),
            computing,
        })
    }
}
